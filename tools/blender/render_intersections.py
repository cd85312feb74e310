"""Render one metamorph frame with its self-intersecting triangles highlighted (Blender Workbench,
headless), to see what kind of intersection a frame has (docs/trajectories.md, "Which triangles
intersect").

    blender -b --factory-startup --python-exit-code 1 --python tools/blender/render_intersections.py -- \\
        FRAME_FILE EVAL_JSON FRAME_INDEX OUT.png [--size 800x600] [--view front|back|side|top]

EVAL_JSON is the output of `metamorph eval DIR --intersecting-faces`; FRAME_INDEX the 0-based
index into its per_frame list, whose intersecting_faces are face indices of FRAME_FILE. The two
triangles of every intersecting pair are red (what kind they are is the JSON's
self_intersection_kinds).
The view is framed like render_morph.py's (the frame's own bounding box, Y-up turned to Z-up).
"""
import json
import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import import_morph  # noqa: E402
import render_morph  # noqa: E402

VIEWS = {"front": (1.0, -1.6, 0.8), "back": (-1.0, 1.6, 0.8), "side": (1.6, 0.3, 0.5),
         "top": (0.2, -0.4, 1.6)}


def material(name, colour):
    m = bpy.data.materials.new(name)
    m.diffuse_color = (*colour, 1.0)
    return m


def main(argv):
    frame_file, eval_json, index, out = argv[0], argv[1], int(argv[2]), argv[3]
    size = argv[argv.index("--size") + 1] if "--size" in argv else "800x600"
    view = argv[argv.index("--view") + 1] if "--view" in argv else "front"
    width, height = (int(x) for x in size.split("x"))
    with open(eval_json) as f:
        row = json.load(f)["per_frame"][index]
    if "intersecting_faces" not in row:
        raise RuntimeError(f"{eval_json}: no intersecting_faces (run metamorph eval --intersecting-faces)")
    bpy.ops.wm.read_factory_settings(use_empty=True)
    obj = import_morph.import_one(os.path.abspath(frame_file))
    if len(obj.data.polygons) != row["faces"]:
        raise RuntimeError(f"{frame_file}: Blender read {len(obj.data.polygons)} faces, eval {row['faces']}")
    obj.rotation_euler = (math.pi / 2, 0.0, 0.0)
    obj.data.materials.append(material("surface", (0.85, 0.78, 0.64)))
    obj.data.materials.append(material("intersecting", (0.9, 0.1, 0.05)))
    for a, b in row["intersecting_faces"]:
        obj.data.polygons[a].material_index = 1
        obj.data.polygons[b].material_index = 1
    scene = bpy.context.scene
    bpy.context.view_layer.update()
    camera = render_morph.make_camera(scene)
    world = bpy.data.worlds.new("metamorph")
    world.color = (0.023, 0.025, 0.033)
    scene.world = world
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "MATERIAL"
    scene.display.shading.show_cavity = True
    scene.display.shading.show_backface_culling = False
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    render_morph.frame_camera(camera, obj)
    # Re-aim from the asked side at the same distance (frame_camera looks from the front right).
    center = sum((obj.matrix_world @ v.co for v in obj.data.vertices), start=obj.location * 0) / len(obj.data.vertices)
    from mathutils import Vector
    distance = (camera.location - center).length
    camera.location = center + Vector(VIEWS[view]).normalized() * distance
    camera.rotation_euler = (center - camera.location).to_track_quat("-Z", "Y").to_euler()
    scene.render.filepath = os.path.abspath(out)
    bpy.ops.render.render(write_still=True)
    print(f"METAMORPH_RENDERED {out}: {len(row['intersecting_faces'])} pairs")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:])
