#!/usr/bin/env bash
# Stretched, bent and remeshed copies of a head and a quadruped: is the automatic correspondence
# right, and does it warn exactly when it is not? (issue 14, "honest"; docs/correspondence-eval.md,
# "Stretched, bent and remeshed copies"). Makes the 49 make_ground_truth cases and the one
# numpy-made case (venus stretched along her own x and z, same mesh, turned) in WORK, then runs
# bench/correspondence_eval.py on them: one row per case with its "unsure" column and, at the end,
# how many maps were confidently wrong (dense median > 0.1 without the warning) and how many
# right maps were needlessly flagged. ~7 minutes.
#
#   bench/stretched_copies.sh build/app/metamorph build/bench/make_ground_truth WORK [MODELS]
#
# MODELS: ../shared/models (venus.off, max-planck.obj); the quadrupeds come from Debian's
# libcgal-dev data.tar.gz.
set -euo pipefail
metamorph=$1 make_gt=$2 work=$3 models=${4:-$(dirname "$0")/../../shared/models}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C "$work" data/meshes/camel.off data/meshes/bull.off
gt() { nice -n 15 "$make_gt" "$@" --force > /dev/null; }
cases=()
for m in "venus:$models/venus.off" "maxplanck:$models/max-planck.obj" \
         "camel:$work/data/meshes/camel.off" "bull:$work/data/meshes/bull.off"; do
  n=${m%%:*} f=${m#*:}
  gt "$f" -o "$work/gt/$n" --resize 3000 --cases stretch,bend,remesh-half --seed 3
  gt "$f" -o "$work/gt/$n-mid" --resize 3000 --cases stretch --stretch 1,1.5,1 --seed 5
  gt "$f" -o "$work/gt/$n-3axis" --resize 3000 --cases stretch --stretch 1.25,1,0.85 --seed 7
  gt "$f" -o "$work/gt/$n-short" --resize 3000 --cases stretch --stretch 1,1,1.5 --seed 9
  gt "$f" -o "$work/gt/$n-swap" --resize 3000 --cases stretch --stretch 0.85,1.25,1 --seed 11
  gt "$f" -o "$work/gt/$n-swap-same" --resize 3000 --cases stretch --stretch 0.85,1.25,1 --seed 11 --same-mesh
  gt "$f" -o "$work/gt/$n-same" --resize 3000 --cases stretch,bend --seed 13 --same-mesh
done
gt "$models/venus.off" -o "$work/gt/venusfull-3axis" --cases stretch --stretch 1.25,1,0.85 --seed 7
gt "$models/venus.off" -o "$work/gt/venusfull-swap" --cases stretch --stretch 0.85,1.25,1 --seed 11
gt "$models/venus.off" -o "$work/gt/venusfull-swap-same" --cases stretch --stretch 0.85,1.25,1 --seed 11 --same-mesh
for s in 1 2 3 4 5 6; do
  gt "$models/venus.off" -o "$work/gt/venus-swap-s$s" --cases stretch --stretch 0.85,1.25,1 --seed $s --same-mesh
done
for d in "$work"/gt/*; do cases+=(--case "$d"); done
# The case the stage of 1051e5a matched wrong without a warning: x * 1.25, z * 0.85 in venus.off's
# own coordinates (3 degrees off her principal axes), then this rotation; the same mesh, so the
# true map is the identity (14 vertices as landmarks).
/usr/bin/python3 - "$models/venus.off" "$work/venus_aniso.off" "$work/venus_identity.pairs" <<'PY'
import sys
import numpy as np
src, out, pairs = sys.argv[1:4]
tok = open(src).read().split()
nv, nf = int(tok[1]), int(tok[2])
v = np.array(tok[4:4 + 3 * nv], float).reshape(nv, 3)
r = np.array([[0.970696, 0.074407, -0.2285], [0.176394, -0.866362, 0.467228],
              [-0.163199, -0.493843, -0.854099]])
u, _, vt = np.linalg.svd(r)  # the rounded matrix made orthonormal again
w = v @ np.diag([1.25, 1.0, 0.85]) @ (u @ vt).T
faces = np.array(tok[4 + 3 * nv:4 + 3 * nv + 4 * nf]).reshape(nf, 4)
assert (faces[:, 0] == '3').all(), 'venus.off: not all triangles'
with open(out, 'w') as f:
    f.write('OFF\n%d %d 0\n' % (nv, nf))
    f.writelines('%.9g %.9g %.9g\n' % tuple(p) for p in w)
    f.writelines(' '.join(row) + '\n' for row in faces)
with open(pairs, 'w') as f:
    f.writelines('%d %d\n' % (i, i) for i in
                 (1, 50001, 29502, 31149, 28443, 31005, 46934, 48672, 14920, 6963, 3845, 47194,
                  14634, 74))
PY
nice -n 15 /usr/bin/python3 "$here/correspondence_eval.py" --metamorph "$metamorph" "${cases[@]}" \
  --pair "$models/venus.off" "$work/venus_aniso.off" "$work/venus_identity.pairs" --work "$work/eval"
