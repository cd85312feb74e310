#!/usr/bin/env bash
# morph.glb in independent readers. usage: gltf_test.sh MODE METAMORPH WORK_DIR [SHARED_DIR]
#   setup     writes the files into WORK_DIR: a closed pair (plain; compressed by extract), a
#             disk pair, a timed (--fps 10) compressed morph, and with SHARED_DIR/models
#             cow -> horse and max-planck -> venus with their examples/*.pairs
#   validate  the Khronos validator (npm gltf-validator): no errors, no warnings
#   three     three.js's stock GLTFLoader in Chromium plays every file and shows exactly the
#             frames of `metamorph extract --at t`
#   blender   Blender's stock glTF importer: one mesh object per frame and the animation
# A mode whose tools are missing exits 77 (skipped). GLTF_SCREENSHOTS=DIR keeps three's pictures.
set -euo pipefail
mode=$1 cli=$2 work=$3 shared=${4:-}
here=$(cd "$(dirname "$0")" && pwd)
viewer=$here/../viewer
skip() { echo "skipped: $1"; exit 77; }

if [ "$mode" = setup ]; then
  rm -rf "$work"
  mkdir -p "$work"
  cd "$work"
  "$cli" generate s.off --vertices 800 --seed 3 --shape blobby
  "$cli" generate t.ply --vertices 1100 --seed 4 --shape ellipsoid
  "$cli" generate da.obj --vertices 500 --seed 5
  "$cli" generate db.off --vertices 700 --seed 6
  # cases: NAME INTERVALS SECONDS_PER_FRAME (the three and blender checks read this list)
  "$cli" morph s.off t.ply -o closed --frames 6 --format glb -q
  "$cli" extract closed/morph.morph --frames 6 --glb-compress -o closed/morph-meshopt.glb
  echo "closed 6 $(awk 'BEGIN { printf "%.17g", 2 / 7 }')" > cases
  "$cli" morph da.obj db.off -o disk --frames 4 --format glb,ply -q
  echo "disk 4 0.4" >> cases
  "$cli" morph s.off t.ply -o timed --frames 5 --format glb --fps 10 --glb-compress -q
  echo "timed 5 0.1" >> cases
  if [ -n "$shared" ] && [ -d "$shared/models" ]; then
    "$cli" morph "$shared/models/cow.off" "$shared/models/horse.off" -o cow-horse --frames 6 \
      --format glb --pairs "$here/../examples/cow-horse.pairs" -q
    echo "cow-horse 6 $(awk 'BEGIN { printf "%.17g", 2 / 7 }')" >> cases
    "$cli" morph "$shared/models/max-planck.obj" "$shared/models/venus.off" -o max-planck-venus \
      --frames 4 --format glb --pairs "$here/../examples/max-planck-venus.pairs" -q
    echo "max-planck-venus 4 0.4" >> cases
  else
    echo "no shared models: generated meshes only"
  fi
  ls -l ./*/morph*.glb
  exit 0
fi

[ -f "$work/cases" ] || { echo "no $work/cases: run the setup mode first"; exit 1; }
case $mode in
  validate)
    command -v node >/dev/null || skip "no node"
    [ -d "$viewer/node_modules/gltf-validator" ] || skip "no gltf-validator (npm ci in viewer/)"
    node "$viewer/test/gltf_validate.mjs" "$work"/*/morph*.glb
    ;;
  three)
    command -v node >/dev/null || skip "no node"
    [ -x /usr/bin/chromium ] || skip "no /usr/bin/chromium"
    [ -d "$viewer/node_modules/playwright-core" ] || skip "no playwright-core (npm ci in viewer/)"
    [ -d "$viewer/node_modules/three" ] || skip "no three (npm ci in viewer/)"
    groups=()  # one browser for every case
    while read -r name intervals step; do
      check=all
      [ "$(stat -c %s "$work/$name/morph.glb")" -gt 3000000 ] && check=3  # big ones: 3 frames
      groups+=(--morph "$work/$name/morph.morph" --frames "$intervals" --step "$step"
               --check "$check" "$work/$name"/morph*.glb)
    done < "$work/cases"
    node "$viewer/test/gltf_three.mjs" --cli "$cli" \
      ${GLTF_SCREENSHOTS:+--screenshot "$GLTF_SCREENSHOTS/"} "${groups[@]}"
    ;;
  blender)
    command -v blender >/dev/null || skip "no blender"
    while read -r name intervals step; do
      # Blender 3.4's importer has no EXT_meshopt_compression: plain files only.
      grep -q EXT_meshopt_compression "$work/$name/morph.glb" && continue
      blender -b --factory-startup --python-exit-code 1 --python "$here/blender/import_glb.py" -- \
        "$work/$name/morph.glb" "$work/$name/stats.json" "$step" > "$work/$name-blender.log" 2>&1 \
        || { cat "$work/$name-blender.log"; exit 1; }
      grep "^BLENDER_GLB" "$work/$name-blender.log" | sed "s|^|$name: |"
    done < "$work/cases"
    ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac
