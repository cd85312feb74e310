#!/usr/bin/env bash
# Do correct feature pairs lay out? (docs/layout.md) For every MESH[:PAIRS:SIDE] given, the
# ground-truth cases of bench/make_ground_truth (landmarks: that side of the PAIRS file, else 8
# farthest points) are morphed with their true landmark pairs as --pairs, and with RANDOM extra
# correct sets (k = 5, 8, 12 source vertices by farthest-point sampling from a random start among
# a random 30 % of the vertices, each paired with the target vertex nearest its true image); each
# morph is checked with SHARED/tools/verify_morph.py. One line per run, then the counts.
#   bench/layout_pairs.sh METAMORPH MAKE_GT SHARED WORK [--random N] MESH[:PAIRS:SIDE]...
# e.g. bench/layout_pairs.sh build/app/metamorph build/bench/make_ground_truth ../shared /tmp/lp \
#        --random 2 ../shared/models/cow.off:examples/cow-horse.pairs:source ../shared/models/pig.off
set -euo pipefail
metamorph=$1 make_gt=$2 shared=$3 work=$4
shift 4
random=0
if [ "${1:-}" = --random ]; then random=$2; shift 2; fi
verify=$shared/tools/verify_morph.py
mkdir -p "$work/cases" "$work/random"

run() {  # run NAME SOURCE TARGET PAIRS
  local out=$work/out
  rm -rf "$out"
  if ! "$metamorph" morph "$2" "$3" --pairs "$4" -o "$out" --frames 2 --threads 1 \
       > "$work/log" 2>&1; then
    echo "FAILED $1: $(tail -n 1 "$work/log")"
  elif ! /usr/bin/python3 "$verify" "$2" "$3" "$out" > "$work/verify"; then
    echo "NOT VERIFIED $1: $(cut -c1-200 "$work/verify")"
  else
    echo "ok $1 (steiner $(/usr/bin/python3 -c 'import json, sys
s = json.load(open(sys.argv[1]))["steiner_vertices"]; print(s["source"], s["target"])' \
      "$out/stats.json"))"
  fi
}

for spec in "$@"; do
  IFS=: read -r mesh pairs side <<< "$spec"
  name=$(basename "${mesh%.*}")${pairs:+-$(basename "${pairs%.*}")}
  args=()
  [ -n "${pairs:-}" ] && args=(--landmarks "$pairs" --landmark-side "$side")
  "$make_gt" "$mesh" -o "$work/cases/$name" --force "${args[@]}" > /dev/null 2>> "$work/notes"
  for case in "$work/cases/$name"/*/; do
    case=${case%/}
    grep -qv '^#' "$case/landmarks.pairs" || continue  # the mirror case has no landmarks
    source=$(ls "$case"/source.*) target=$(ls "$case"/target.*)
    run "$name/$(basename "$case")" "$source" "$target" "$case/landmarks.pairs"
    [ "$random" -gt 0 ] && [ -f "$case/true_map.txt" ] || continue
    /usr/bin/python3 - "$source" "$target" "$case/true_map.txt" "$work/random/p" "$random" <<'PY'
import sys
import numpy as np
def vertices(path):  # OFF or OBJ positions
    with open(path) as f:
        lines = [l.split() for l in f if l.strip() and not l.startswith('#')]
    if path.endswith('.obj'):
        return np.array([[float(x) for x in l[1:4]] for l in lines if l[0] == 'v'])
    n = int(lines[1][0])
    return np.array([[float(x) for x in l[:3]] for l in lines[2:2 + n]])
S, T, truth = vertices(sys.argv[1]), vertices(sys.argv[2]), np.loadtxt(sys.argv[3])
rng = np.random.default_rng(len(S) * 7919 + len(T))
for trial in range(int(sys.argv[5])):
    k = (5, 8, 12)[trial % 3]
    subset = rng.choice(len(S), max(len(S) * 3 // 10, 50), replace=False)
    chosen = [int(subset[rng.integers(len(subset))])]
    d = np.linalg.norm(S[subset] - S[chosen[0]], axis=1)
    for _ in range(k - 1):
        chosen.append(int(subset[int(np.argmax(d))]))
        d = np.minimum(d, np.linalg.norm(S[subset] - S[chosen[-1]], axis=1))
    partners = [int(np.argmin(np.linalg.norm(T - truth[i], axis=1))) for i in chosen]
    with open('%s%d.pairs' % (sys.argv[4], trial), 'w') as f:
        f.writelines('%d %d\n' % (s, t) for s, t in zip(chosen, partners)
                     if partners.count(t) == 1)
PY
    for ((trial = 0; trial < random; ++trial)); do
      run "$name/$(basename "$case")/random$trial" "$source" "$target" "$work/random/p$trial.pairs"
    done
  done
done | tee "$work/results.txt"
echo "$(grep -c '^ok' "$work/results.txt") of $(wc -l < "$work/results.txt") laid out and verified"
