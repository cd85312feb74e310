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
# tools/blender/import_morph.py: one animated object, each frame visible on its own scene frame
# only, with the counts stats.json reports; a folder without frames is an error (non-zero exit).
importer=$here/../tools/blender/import_morph.py
for format in ply obj; do
  blender -b --factory-startup --python-exit-code 1 --python "$importer" -- "$out/$format" --report \
      --save "$out/$format.blend" > "$out/$format.log" 2>&1 || { cat "$out/$format.log"; exit 1; }
  grep '^METAMORPH_REPORT ' "$out/$format.log" | sed 's/^METAMORPH_REPORT //' > "$out/$format.json"
  /usr/bin/python3 - "$out/$format.json" "$out/$format/stats.json" <<'PY'
import json, sys
report, stats = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
expected = [(f["vertices"], f["faces"]) for f in stats["frames"]]
assert report["objects"] == len(expected), (report["objects"], len(expected))
seen = []
for row in report["frames"]:
    assert len(row["visible"]) == 1, row          # exactly one frame visible at a time
    seen.append((row["vertices"][0], row["faces"][0]))
assert seen == expected, (seen, expected)
print("import_morph ok:", len(seen), "frames")
PY
  [ -s "$out/$format.blend" ] || { echo "no .blend saved"; exit 1; }
done
mkdir -p "$out/empty"
if blender -b --factory-startup --python-exit-code 1 --python "$importer" -- "$out/empty" > "$out/empty.log" 2>&1; then
  echo "importing a folder without frames should fail"; exit 1
fi
grep -q "no frame_NNNN" "$out/empty.log" || { cat "$out/empty.log"; exit 1; }
