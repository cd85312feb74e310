#!/usr/bin/env bash
# Frames load into Blender (headless) with the vertex and face counts metamorph reports, in both
# PLY (binary, double coordinates) and OBJ. Skipped (77) where Blender is not installed.
set -euo pipefail
cli=$1 here=$(cd "$(dirname "$0")" && pwd)
command -v blender >/dev/null || { echo "blender not installed"; exit 77; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$cli" generate "$out/a.obj" --vertices 400 --seed 1
"$cli" generate "$out/b.off" --vertices 700 --seed 2
for format in ply obj; do
  "$cli" morph "$out/a.obj" "$out/b.off" -o "$out/$format" --frames 4 --format "$format" -q
  blender -b --factory-startup --python-exit-code 1 --python "$here/blender/import_frames.py" -- "$out/$format" \
    | grep IMPORTED
done
