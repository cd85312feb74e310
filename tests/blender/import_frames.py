# Blender as a real client: imports every frame of a metamorph output folder and checks that the
# vertex and face counts Blender sees match stats.json. Run by tests/blender_import.sh.
import json
import bpy, sys, os
d = sys.argv[sys.argv.index('--') + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
results = []
for name in sorted(os.listdir(d)):
    if not name.startswith('frame_'): continue
    path = os.path.join(d, name)
    before = set(bpy.data.objects)
    if name.endswith('.ply'):
        bpy.ops.import_mesh.ply(filepath=path)
    elif name.endswith('.obj'):
        bpy.ops.wm.obj_import(filepath=path)
    new = [o for o in bpy.data.objects if o not in before]
    assert len(new) == 1, (name, len(new))
    me = new[0].data
    results.append((name, len(me.vertices), len(me.polygons)))
stats = json.load(open(os.path.join(d, 'stats.json')))
expected = [(f['vertices'], f['faces']) for f in stats['frames']]
seen = [(v, f) for _, v, f in results]
for r in results: print('IMPORTED', *r)
assert seen == expected, (seen, expected)
assert len(seen) >= 2
