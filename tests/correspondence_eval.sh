#!/usr/bin/env bash
# The correspondence benchmark on small ground-truth cases (issue 14):
#   checks-itself  METAMORPH MAKE_GT EVAL SHARED: the evaluator passes the true maps of generated
#                  cases and fails the reflected map and a map with a wrong vertex count, so the
#                  thresholds test below can fail;
#   thresholds     METAMORPH MAKE_GT EVAL SHARED: metamorph's automatic correspondence on the
#                  generated cases (two blobby shapes from `metamorph generate`, the cow at 1500
#                  vertices when ../shared is there) must reach a dense-map median error <= 0.03
#                  of the diagonal and preserve orientation (no reflected map).
# Exit 77 (skipped) without numpy/scipy.
set -euo pipefail
mode=$1 metamorph=$2 make_gt=$3 eval=$4 shared=$5
/usr/bin/python3 -c 'import numpy, scipy.spatial' 2>/dev/null || { echo "no numpy/scipy"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cases=()
for seed in 1 2; do
  "$metamorph" generate "$work/blobby$seed.off" --shape blobby --vertices 1500 --seed "$seed" >/dev/null
  "$make_gt" "$work/blobby$seed.off" -o "$work/blobby$seed" --seed "$seed" >/dev/null
  cases+=(--case "$work/blobby$seed")
done

if [ "$mode" = checks-itself ]; then
  /usr/bin/python3 "$eval" --use-map true_map.txt "${cases[@]}" --assert
  for kind in mirror mirror-symmetric; do
    if /usr/bin/python3 "$eval" --use-map reflected_map.txt --case "$work/blobby1/$kind" \
         --assert > "$work/reflected.txt"; then
      echo "the reflected map of $kind passed"; cat "$work/reflected.txt"; exit 1
    fi
    grep -q 'orientation < 0.9' "$work/reflected.txt" || { echo "reflection not reported"; exit 1; }
  done
  head -n 5 "$work/blobby1/bend/true_map.txt" > "$work/short_map.txt"
  cp "$work/short_map.txt" "$work/blobby1/bend/short_map.txt"
  if /usr/bin/python3 "$eval" --use-map short_map.txt --case "$work/blobby1/bend" --assert \
       > "$work/short.txt"; then
    echo "a map with 4 points passed"; exit 1
  fi
  grep -q '4 points for 1500 source vertices' "$work/short.txt" || { cat "$work/short.txt"; exit 1; }
  # The similarity case's true map, recomputed from case.json: scale * R * v + t of every source
  # vertex, up to the remeshed surface's distance from the source (< 1% of the diagonal).
  /usr/bin/python3 - "$work/blobby1/similarity" "$(dirname "$eval")" <<'PY'
import json, sys
import numpy as np
sys.path.insert(0, sys.argv[2])
import correspondence_eval as ce
case = ce.load_generated(sys.argv[1])
info = json.load(open(sys.argv[1] + '/case.json'))
R, s, t = np.array(info['rotation']), info['scale'], np.array(info['translation'])
expected = s * case['S'] @ R.T + t
err = np.linalg.norm(expected - case['truth'], axis=1).max() / ce.diagonal(case['T'])
assert 0.1 <= s <= 10 and abs(np.linalg.det(R) - 1) < 1e-12, (s, np.linalg.det(R))
assert err < 0.01, err
print('similarity truth within %.4f of the diagonal of s R v + t' % err)
PY
  # A binary with a `match` command is used automatically: a stand-in that answers with the true map.
  cat > "$work/metamorph-with-match" <<SH
#!/usr/bin/env bash
if [ "\$1 \$2" = "match --help" ]; then echo "Usage: metamorph match [OPTIONS] source target"; exit 0; fi
if [ "\$1" = match ]; then mkdir -p "\$5" && cp "\$(dirname "\$2")/true_map.txt" "\$5/source_to_target.txt"; exit; fi
exec "$metamorph" "\$@"
SH
  chmod +x "$work/metamorph-with-match"
  /usr/bin/python3 "$eval" --metamorph "$work/metamorph-with-match" --case "$work/blobby1/bend" \
    --case "$work/blobby1/similarity" --assert > "$work/match.txt" || { cat "$work/match.txt"; exit 1; }
  grep -q '^correspondence from: metamorph match$' "$work/match.txt" || { cat "$work/match.txt"; exit 1; }
  # The morph file's end positions are a map too (the runner for binaries without `match`).
  /usr/bin/python3 "$eval" --metamorph "$metamorph" --runner morph --case "$work/blobby1/bend" > "$work/morph.txt"
  grep -q '^correspondence from: metamorph morph$' "$work/morph.txt" || { cat "$work/morph.txt"; exit 1; }
  grep -q '^| blobby1/bend | 1500 ' "$work/morph.txt" || { cat "$work/morph.txt"; exit 1; }
  echo "correspondence_eval checks itself: ok"
  exit 0
fi

if [ -f "$shared/models/cow.off" ]; then
  "$make_gt" "$shared/models/cow.off" -o "$work/cow1500" --resize 1500 \
    --landmarks "$(dirname "$eval")/../examples/cow-horse.pairs" >/dev/null
  cases+=(--case "$work/cow1500")
fi
/usr/bin/python3 "$eval" --metamorph "$metamorph" "${cases[@]}" --assert
