#!/usr/bin/env bash
# The browser player and picker end to end: morph two generated closed meshes, serve the result
# with `metamorph view`, open it in Chromium (playwright-core): the player's meshes must equal
# `metamorph extract`'s frames on several small morphs (viewer/test/frames_test.mjs; with
# METAMORPH_VIEWER_SHOTS=DIR it also writes the screenshots of docs/viewer.md there), then the
# controls; then pick pairs with `metamorph pick` and morph with the saved file. Skipped (77)
# without Chromium or the npm packages.
set -euo pipefail
cli=$1 here=$(cd "$(dirname "$0")" && pwd)
[ -x /usr/bin/chromium ] || { echo "no /usr/bin/chromium"; exit 77; }
[ -d "$here/../viewer/node_modules/playwright-core" ] || { echo "no playwright-core (npm ci in viewer/)"; exit 77; }
out=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$out"; }
trap cleanup EXIT
"$cli" generate "$out/s.off" --vertices 1500 --seed 3 --shape blobby
"$cli" generate "$out/t.ply" --vertices 2000 --seed 4 --shape ellipsoid
"$cli" morph "$out/s.off" "$out/t.ply" -o "$out/morph" --frames 4 -q

# The frames the player must show exactly: small morphs served beside the main one (files under
# the served folder), each frame extracted at a few t. Disks and closed meshes, with and without
# pairs, geomorphs on and off, every interpolation, the second pass on and off, open meshes with
# several boundary loops and of genus 1.
cases=$out/morph/cases refs=$out/refs
mkdir -p "$cases" "$refs"
"$cli" generate "$out/d1.off" --vertices 300 --seed 5 --shape disk
"$cli" generate "$out/d2.off" --vertices 400 --seed 6 --shape disk
"$cli" generate "$out/c1.off" --vertices 500 --seed 7 --shape blobby
"$cli" generate "$out/c2.off" --vertices 600 --seed 8 --shape spiky
morph_case() {  # NAME SOURCE TARGET OPTIONS...
  local name=$1 s=$2 t=$3; shift 3
  "$cli" morph "$s" "$t" -o "$cases/$name" --frames 1 -q "$@"
}
morph_case disk-linear "$out/d1.off" "$out/d2.off" --interpolation linear
morph_case disk-rigid-plain "$out/d1.off" "$out/d2.off" --interpolation rigid --no-geomorph --no-second-pass
morph_case closed-linear-plain "$out/c1.off" "$out/c2.off" --interpolation linear --no-geomorph \
  --save-layout "$out/layout"
morph_case closed-pairs-normalized "$out/c1.off" "$out/c2.off" --interpolation normalized \
  --pairs "$out/layout/pairs.txt"
morph_case closed-pairs-rigid "$out/c1.off" "$out/c2.off" --interpolation rigid --pairs "$out/layout/pairs.txt"
# Genus 1: one patch with two copies of every loop vertex (not the single-disk shortcut).
"$cli" generate "$out/g1.off" --vertices 400 --seed 9 --shape torus
"$cli" generate "$out/g2.off" --vertices 500 --seed 10 --shape torus
morph_case genus-linear "$out/g1.off" "$out/g2.off" --interpolation linear
# Open meshes with several boundary loops, of genus 0 and of genus 1 (one patch with the rims and
# the holes' arcs cut open; the player draws the same triangles as for any other layout).
"$cli" generate "$out/h1.off" --vertices 500 --seed 13 --shape blobby --holes 2
"$cli" generate "$out/h2.off" --vertices 600 --seed 14 --shape sphere --holes 2
morph_case holed-sphere "$out/h1.off" "$out/h2.off"
"$cli" generate "$out/og1.off" --vertices 500 --seed 11 --shape torus --holes 1
"$cli" generate "$out/og2.off" --vertices 600 --seed 12 --shape torus --holes 1
morph_case open-genus-linear "$out/og1.off" "$out/og2.off" --interpolation linear
cp "$out/morph/morph.morph" "$cases/main.morph"  # blobby -> ellipsoid, automatic (rigid), geomorphs
# The same morph with vertex glides only (no overlay glides' section: flags bit 3 clear) as an old
# (version 1, uncompressed) file: the image that version 4 compresses after its 20-byte header
# (docs/morph-file.md), made a version-1 image (version 1, flags bit 2 cleared: the
# aspect-ratio second pass) with its checksum recomputed; the page must still read it, and
# replay the old pass.
"$cli" morph "$out/s.off" "$out/t.ply" -o "$out/vertex-glides" --frames 1 -q --no-overlay-glides
tail -c +21 "$out/vertex-glides/morph.morph" | zstd -dcq | /usr/bin/python3 -c '
import struct, sys
b = bytearray(sys.stdin.buffer.read()[:-8])
b[8:12] = struct.pack("<I", 1)
b[12] &= ~4
h = 1469598103934665603
for x in b:
    h = ((h ^ x) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
sys.stdout.buffer.write(bytes(b) + struct.pack("<Q", h))' > "$cases/main-v1.morph"
[ "$(head -c 12 "$cases/main-v1.morph" | od -An -tx1 | tr -d ' \n')" = 4d4554414d4f524601000000 ] \
  || { echo "main-v1.morph is not a version-1 file"; exit 1; }
{
  echo '{"screenshot": "closed-pairs-rigid", "cases": ['
  sep=
  for m in main.morph main-v1.morph disk-linear disk-rigid-plain closed-linear-plain closed-pairs-normalized closed-pairs-rigid genus-linear holed-sphere open-genus-linear; do
    file=$cases/$m; url=../cases/$m
    [ -d "$file" ] && file=$file/morph.morph url=$url/morph.morph
    exact=false  # linear interpolation has no transcendental function: bit for bit
    case $m in *linear*) exact=true ;; esac
    printf '%s{"name": "%s", "morph": "%s", "bitIdentical": %s, "frames": [' "$sep" "${m%.morph}" "$url" "$exact"
    fsep=
    for t in 0 0.13 0.5 0.71 1; do
      "$cli" extract "$file" --at "$t" -o "$refs/${m%.morph}-$t.ply"
      printf '%s{"t": %s, "ply": "%s"}' "$fsep" "$t" "$refs/${m%.morph}-$t.ply"
      fsep=', '
    done
    echo ']}'
    sep=', '
  done
  echo ']}'
} > "$out/cases.json"
. "$here/lib/server_url.sh"
"$cli" view "$out/morph" --port 0 > "$out/view.log" 2>&1 & pids+=($!)
player=$(url_of "$out/view.log")
[ -f "$out/morph/viewer/index.html" ] || { echo "no viewer/index.html"; exit 1; }
grep -q 'https\?://[a-z]' "$out/morph/viewer/index.html" && grep -o 'src="https\?://[^"]*' "$out/morph/viewer/index.html" && { echo "the page loads something from the network"; exit 1; }
"$cli" pick "$out/s.off" "$out/t.ply" -o "$out/pairs.txt" --folder "$out/pick" --port 0 > "$out/pick.log" 2>&1 & pids+=($!)
picker=$(url_of "$out/pick.log")
node "$here/../viewer/test/libm_test.mjs"
node "$here/../viewer/test/frames_test.mjs" "$player" "$out/cases.json"
node "$here/../viewer/test/browser_test.mjs" "$player" "$picker" "$out/pairs.txt"
"$cli" morph "$out/s.off" "$out/t.ply" -o "$out/picked" --frames 2 --pairs "$out/pairs.txt" -q
echo "morph accepted the picked pairs"
