# Blender's stock glTF importer on a metamorph morph.glb (headless): one mesh object per frame,
# named frame_NNNN, with the vertex and triangle counts stats.json reports, and one animation
# under which exactly that frame's object has scale 1 in the middle of its time step (every other
# object 0). Run by tests/gltf_test.sh:
#   blender -b --factory-startup --python-exit-code 1 --python import_glb.py -- FILE.glb STATS.json SECONDS_PER_FRAME
import json
import sys

# Debian's Blender 3.4 importer uses numpy.bool, which Debian's numpy (1.24) no longer has; the
# alias has to exist before the importer is loaded.
import numpy
numpy.bool = bool

import bpy

glb, stats_file, step = sys.argv[sys.argv.index("--") + 1:][:3]
step = float(step)
bpy.ops.wm.read_factory_settings(use_empty=True)
result = bpy.ops.import_scene.gltf(filepath=glb)
assert result == {"FINISHED"}, result

stats = json.load(open(stats_file))
frames = stats["frames"]
meshes = sorted((o for o in bpy.data.objects if o.type == "MESH"), key=lambda o: o.name)
names = ["frame_%04d" % i for i in range(len(frames))]
assert [o.name for o in meshes] == names, ([o.name for o in meshes][:5], len(meshes), len(names))
for o, f in zip(meshes, frames):
    counts = (len(o.data.vertices), len(o.data.polygons))
    assert counts == (f["vertices"], f["faces"]), (o.name, counts, f)
    assert all(len(p.vertices) == 3 for p in o.data.polygons), o.name

# The animation: the importer turns it into one action per object (scale curves, CONSTANT
# interpolation for STEP); evaluate them at the middle of each frame's step, in scene frames.
fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
actions = {o.name: o.animation_data.action for o in meshes if o.animation_data and o.animation_data.action}
assert len(actions) == len(meshes), ("objects without an animation", len(actions), len(meshes))

def scale_at(o, scene_frame):
    curves = [c for c in actions[o.name].fcurves if c.data_path == "scale"]
    assert len(curves) == 3, (o.name, [c.data_path for c in actions[o.name].fcurves])
    return tuple(round(c.evaluate(scene_frame), 6) for c in sorted(curves, key=lambda c: c.array_index))

for i in range(len(frames)):
    scene_frame = (i + 0.5) * step * fps
    shown = [o.name for o in meshes if scale_at(o, scene_frame) != (0.0, 0.0, 0.0)]
    assert shown == [names[i]], (scene_frame, shown, names[i])
    assert scale_at(meshes[i], scene_frame) == (1.0, 1.0, 1.0), scale_at(meshes[i], scene_frame)
print("BLENDER_GLB ok: %d mesh objects with the reported counts, %d actions, one shown per step"
      % (len(meshes), len(actions)))
