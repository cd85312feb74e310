#!/usr/bin/env bash
# The browser player and picker end to end: morph two generated closed meshes, serve the result
# with `metamorph view`, open it in Chromium (playwright-core), then pick pairs with `metamorph
# pick` and morph with the saved file. Skipped (77) without Chromium or the npm packages.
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
url_of() {  # waits for the server's address line in its log
  for _ in $(seq 100); do
    if grep -o 'http://127.0.0.1:[0-9]*[^ ]*' "$1" 2>/dev/null | head -1; then return 0; fi
    sleep 0.1
  done
  cat "$1"; return 1
}
"$cli" view "$out/morph" --port 0 > "$out/view.log" 2>&1 & pids+=($!)
player=$(url_of "$out/view.log")
[ -f "$out/morph/viewer/index.html" ] || { echo "no viewer/index.html"; exit 1; }
grep -q 'https\?://[a-z]' "$out/morph/viewer/index.html" && grep -o 'src="https\?://[^"]*' "$out/morph/viewer/index.html" && { echo "the page loads something from the network"; exit 1; }
"$cli" pick "$out/s.off" "$out/t.ply" -o "$out/pairs.txt" --folder "$out/pick" --port 0 > "$out/pick.log" 2>&1 & pids+=($!)
picker=$(url_of "$out/pick.log")
node "$here/../viewer/test/browser_test.mjs" "$player" "$picker" "$out/pairs.txt"
"$cli" morph "$out/s.off" "$out/t.ply" -o "$out/picked" --frames 2 --pairs "$out/pairs.txt" -q
echo "morph accepted the picked pairs"
