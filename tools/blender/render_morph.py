"""Render a metamorph frame sequence to PNG images with Blender's Workbench engine (headless).

    blender -b --factory-startup --python-exit-code 1 --python tools/blender/render_morph.py -- \\
        OUTDIR IMAGEDIR [--size 640x480] [--frames 0,3,6] [--background 2a2c33]
        [--transparent]

Imports the sequence as one animated object (import_morph.py), turns it Y-up to Blender's Z-up
(most mesh files are Y-up; --up z keeps it), frames the camera on each frame's own bounding box
(the inputs may differ in size, even a hundredfold: every frame fills its image, and `metamorph
render` says the size in a contact sheet's labels when it changes), and writes
IMAGEDIR/img_NNNN.png for every frame (or the listed 0-based frame indices). `metamorph render`
calls this and encodes the images with ffmpeg. The background is exactly the sRGB colour given
(Standard view transform, no dither), so a contact sheet can fill around its cells with it.
Why Workbench: it is Blender's fast, deterministic, GPU-free-capable preview renderer (studio
lighting, no sampling noise), and Blender is already what artists take the frames into.
"""
import math
import os
import sys

import bpy
from mathutils import Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import import_morph  # noqa: E402


def make_camera(scene):
    data = bpy.data.cameras.new("metamorph camera")
    data.lens = 50
    camera = bpy.data.objects.new("metamorph camera", data)
    scene.collection.objects.link(camera)
    scene.camera = camera
    return camera


def world_matrix(obj):
    """The object's placement under its parent, computed here: Blender does not update the
    matrix_world of an object hidden at the last depsgraph update (every frame but the first), so
    it would still be the file's Y-up placement, and the camera would look past the shape."""
    local = obj.matrix_parent_inverse @ obj.matrix_basis
    return world_matrix(obj.parent) @ local if obj.parent else obj.matrix_basis


def frame_camera(camera, obj, margin=1.08):
    """A three-quarter view from the front right, above, at the nearest distance at which all eight
    corners of the object's bounding box lie inside the view (a fixed multiple of the diagonal
    crops tall or wide frames: a box's projection can be as long as its diagonal)."""
    corners = [world_matrix(obj) @ Vector(c) for c in obj.bound_box]
    lo = Vector(map(min, *corners))
    hi = Vector(map(max, *corners))
    center, size = (lo + hi) / 2, max((hi - lo).length, 1e-12)
    direction = Vector((1.0, -1.6, 0.8)).normalized()
    camera.location = center + direction * size
    camera.rotation_euler = (center - camera.location).to_track_quat("-Z", "Y").to_euler()
    rotation = camera.rotation_euler.to_matrix()
    right, up = rotation.col[0], rotation.col[1]
    scene = bpy.context.scene
    aspect = scene.render.resolution_x / scene.render.resolution_y
    tan_half = math.tan(camera.data.angle / 2)  # the wider side's half angle (sensor fit AUTO)
    tan_x, tan_y = (tan_half, tan_half / aspect) if aspect >= 1 else (tan_half * aspect, tan_half)
    # A corner c (relative to the centre) is seen at depth D - c.direction; it fits when its
    # sideways offsets are within tan * depth, so D is the largest of those bounds over the corners.
    distance = max(max((c - center).dot(direction) + abs((c - center).dot(right)) / tan_x,
                       (c - center).dot(direction) + abs((c - center).dot(up)) / tan_y)
                   for c in corners)
    camera.location = center + direction * distance * margin
    camera.data.clip_start, camera.data.clip_end = size / 100, size * 100


def srgb_to_linear(c):
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def main(argv):
    folder, images = argv[0], argv[1]
    size = argv[argv.index("--size") + 1] if "--size" in argv else "640x480"
    picked = None
    if "--frames" in argv:
        picked = {int(i) for i in argv[argv.index("--frames") + 1].split(",")}
    background = argv[argv.index("--background") + 1] if "--background" in argv else "2a2c33"
    width, height = (int(x) for x in size.split("x"))
    bpy.ops.wm.read_factory_settings(use_empty=True)
    parent, frames = import_morph.import_sequence(folder)
    if not ("--up" in argv and argv[argv.index("--up") + 1] == "z"):
        parent.rotation_euler = (math.pi / 2, 0.0, 0.0)  # Y-up files to Blender's Z-up
    scene = bpy.context.scene
    bpy.context.view_layer.update()
    camera = make_camera(scene)
    world = bpy.data.worlds.new("metamorph")
    world.color = tuple(srgb_to_linear(int(background[i:i + 2], 16) / 255) for i in (0, 2, 4))
    scene.view_settings.view_transform = "Standard"  # the background pixel is the colour given
    scene.render.dither_intensity = 0.0
    scene.world = world
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "SINGLE"
    scene.display.shading.single_color = (0.85, 0.78, 0.64)
    scene.display.shading.show_cavity = True
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    if "--transparent" in argv:  # a contact sheet puts the cells on the background itself
        scene.render.film_transparent = True
        scene.render.image_settings.color_mode = "RGBA"
    os.makedirs(images, exist_ok=True)
    count = 0
    for index, frame in enumerate(range(scene.frame_start, scene.frame_end + 1)):
        if picked is not None and index not in picked:
            continue
        scene.frame_set(frame)
        frame_camera(camera, frames[index])
        scene.render.filepath = os.path.join(images, f"img_{count:04d}.png")
        bpy.ops.render.render(write_still=True)
        count += 1
    print(f"METAMORPH_RENDERED {count}")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:])
