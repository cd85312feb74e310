"""Import a metamorph frame sequence into Blender as one animated object.

Every frame_NNNN.ply / .obj of an output folder becomes one mesh object under an empty named
after the folder; each is visible (viewport and render) only on its own scene frame, with
constant keyframes, so playing the timeline plays the morph and artists can render it with
their own materials. Coordinates are kept as metamorph wrote them (no axis conversion).

Headless:
    blender -b --factory-startup --python-exit-code 1 --python tools/blender/import_morph.py -- \\
        OUTDIR [--start 1] [--save morph.blend] [--report]
--report prints one line "METAMORPH_REPORT {json}" with, per scene frame, the visible objects and
their vertex and face counts (what the tests check). Without --python-exit-code an exception in
this script still exits 0, so always pass it.

From the UI: run this file in the Text Editor; "File > Import > metamorph frame sequence" then
imports a folder.
"""
import json
import os
import re
import sys

import bpy

FRAME_FILE = re.compile(r"^frame_(\d{4})\.(ply|obj)$")


def frame_files(folder):
    if not os.path.isdir(folder):
        raise RuntimeError(f"{folder}: not a folder")
    files = sorted(f for f in os.listdir(folder) if FRAME_FILE.match(f))
    if not files:
        raise RuntimeError(f"{folder}: no frame_NNNN.ply or frame_NNNN.obj files (a metamorph output folder?)")
    return files


def import_one(path):
    """Imports one mesh file; returns the one new object (Blender reports success even for a
    missing file, so what arrived is counted)."""
    before = set(bpy.data.objects)
    if path.endswith(".ply"):
        bpy.ops.import_mesh.ply(filepath=path)
    else:
        bpy.ops.wm.obj_import(filepath=path, forward_axis="Y", up_axis="Z")
    new = [o for o in bpy.data.objects if o not in before]
    if len(new) != 1:
        raise RuntimeError(f"{path}: Blender imported {len(new)} objects instead of 1")
    return new[0]


def key_visibility(obj, frame):
    """Visible on `frame` only: constant keys just before, on and just after it."""
    for attr in ("hide_viewport", "hide_render"):
        for at, hidden in ((frame - 1, True), (frame, False), (frame + 1, True)):
            setattr(obj, attr, hidden)
            obj.keyframe_insert(attr, frame=at)
    for curve in obj.animation_data.action.fcurves:
        for point in curve.keyframe_points:
            point.interpolation = "CONSTANT"


def import_sequence(folder, start_frame=1):
    files = frame_files(folder)
    scene = bpy.context.scene
    name = os.path.basename(os.path.normpath(folder)) or "metamorph"
    parent = bpy.data.objects.new(name, None)
    scene.collection.objects.link(parent)
    frames = []
    for index, file in enumerate(files):
        obj = import_one(os.path.join(folder, file))
        obj.name = f"{name}_{index:04d}"
        obj.parent = parent
        key_visibility(obj, start_frame + index)
        frames.append(obj)
    scene.frame_start = start_frame
    scene.frame_end = start_frame + len(files) - 1
    scene.frame_set(start_frame)
    return parent, frames


def report(parent, frames):
    scene = bpy.context.scene
    rows = []
    for frame in range(scene.frame_start, scene.frame_end + 1):
        scene.frame_set(frame)
        visible = [o for o in frames if not o.hide_viewport and not o.hide_render]
        rows.append({"frame": frame, "visible": [o.name for o in visible],
                     "vertices": [len(o.data.vertices) for o in visible],
                     "faces": [len(o.data.polygons) for o in visible]})
    print("METAMORPH_REPORT " + json.dumps({"objects": len(frames), "parent": parent.name, "frames": rows}))


class ImportMetamorphSequence(bpy.types.Operator):
    """Import a metamorph output folder as one animated object"""
    bl_idname = "import_scene.metamorph_sequence"
    bl_label = "metamorph frame sequence"
    directory: bpy.props.StringProperty(subtype="DIR_PATH")

    def execute(self, context):
        try:
            import_sequence(self.directory)
        except RuntimeError as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        return {"FINISHED"}

    def invoke(self, context, event):
        context.window_manager.fileselect_add(self)
        return {"RUNNING_MODAL"}


def menu_entry(self, context):
    self.layout.operator(ImportMetamorphSequence.bl_idname, text="metamorph frame sequence")


def main(argv):
    folder = argv[0]
    start = int(argv[argv.index("--start") + 1]) if "--start" in argv else 1
    bpy.ops.wm.read_factory_settings(use_empty=True)
    parent, frames = import_sequence(folder, start)
    if "--report" in argv:
        report(parent, frames)
    if "--save" in argv:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(argv[argv.index("--save") + 1]))
    print(f"imported {len(frames)} frames of {folder} as '{parent.name}'")


if __name__ == "__main__":
    if "--" in sys.argv:
        main(sys.argv[sys.argv.index("--") + 1:])
    else:  # run from Blender's Text Editor: offer the importer in the File > Import menu
        bpy.utils.register_class(ImportMetamorphSequence)
        bpy.types.TOPBAR_MT_file_import.append(menu_entry)
