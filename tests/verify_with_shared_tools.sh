#!/usr/bin/env bash
# Morphs the real head pair and real closed pairs with the CLI (with and without --pairs, several
# formats) and checks the output with the independent ../shared/tools/verify_morph.py.
set -euo pipefail
cli=$1 shared=$2
models=$shared/models tools=$shared/tools
[ -f "$models/face.obj" ] && [ -f "$models/mannequin-devil.off" ] || { echo "no shared models"; exit 77; }
/usr/bin/python3 -c "import numpy" 2>/dev/null || { echo "no numpy"; exit 77; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$cli" morph "$models/face.obj" "$models/mannequin-devil.off" -o "$out/auto" --frames 20 -q
/usr/bin/python3 "$tools/verify_morph.py" "$models/face.obj" "$models/mannequin-devil.off" "$out/auto"
# Pairs: boundary vertices of both neck loops in the same cyclic order, taken from the first run's
# automatic corners (stats.json) so the test does not hard-code indices.
/usr/bin/python3 - "$out/auto/stats.json" > "$out/pairs.txt" <<'PY'
import json, sys
for s, t in json.load(open(sys.argv[1]))["corners"][:3]:
    print(s, t)
PY
"$cli" morph "$models/mannequin-devil.off" "$models/face.obj" -o "$out/pairs" --frames 10 --format obj --pcf split -q \
  --pairs <(awk '{print $2, $1}' "$out/pairs.txt")
/usr/bin/python3 "$tools/verify_morph.py" "$models/mannequin-devil.off" "$models/face.obj" "$out/pairs"
# Closed pairs (the paper's kinds): automatic features, and the hand-picked pairs in examples/.
examples=$(dirname "$0")/../examples
"$cli" morph "$models/cow.off" "$models/horse.off" -o "$out/cow" --frames 20 -q
/usr/bin/python3 "$tools/verify_morph.py" "$models/cow.off" "$models/horse.off" "$out/cow"
"$cli" morph "$models/pig.off" "$models/triceratops.off" -o "$out/pig" --frames 10 --format off -q \
  --pairs "$examples/pig-triceratops.pairs" --pcf linear
/usr/bin/python3 "$tools/verify_morph.py" "$models/pig.off" "$models/triceratops.off" "$out/pig"
# Where the morph sends each source vertex, read by the independent landmark checker: with the
# hand-picked pairs given, every landmark must land exactly on its partner.
"$cli" extract "$out/pig/morph.morph" --source-to-target -o "$out/pig-map.txt"
cmp "$out/pig-map.txt" "$out/pig/source_to_target.txt"
/usr/bin/python3 "$tools/correspondence_error.py" "$out/pig/source_to_target.txt" "$models/triceratops.off" \
  "$examples/pig-triceratops.pairs" | tee "$out/pig-errors.txt" | tail -1
grep -q '^median 0.000 max 0.000 ' "$out/pig-errors.txt"
"$cli" morph "$models/max-planck.obj" "$models/venus.off" -o "$out/venus" --frames 4 -q \
  --pairs "$examples/max-planck-venus.pairs"
/usr/bin/python3 "$tools/verify_morph.py" "$models/max-planck.obj" "$models/venus.off" "$out/venus"
