#!/usr/bin/env bash
# Correct feature pairs must lay out (issue 14, what the automatic correspondence hands the
# layout): ground-truth cases from bench/make_ground_truth (a remeshed copy, a rotated and scaled
# copy, a bent copy, a knee-tilted copy) are morphed with their *true* landmark pairs as --pairs,
# and every morph must pass the independent checker (../shared/tools/verify_morph.py: exact end
# frames, clean manifold frames, vertex bounds).
#   layout_landmarks.sh METAMORPH MAKE_GT SHARED EXAMPLES
# Generated meshes and Debian's libcgal-demo dino always; with SHARED the cow with its hand-picked landmarks (the side of
# examples/cow-horse.pairs), three of whose cases failed before the layout made room next to
# paths that run back along a feature's ring. Exit 77 (skipped) without SHARED's checker.
set -euo pipefail
metamorph=$1 make_gt=$2 shared=$3 examples=$4
verify=$shared/tools/verify_morph.py
[ -f "$verify" ] || { echo "no $verify"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
kinds=(remesh-half similarity bend joint)

folders=()
for seed in 3 4; do
  "$metamorph" generate "$work/blobby$seed.off" --shape blobby --vertices 1200 --seed "$seed" \
    >/dev/null
  "$make_gt" "$work/blobby$seed.off" -o "$work/blobby$seed" --seed "$seed" --cases "${kinds[@]}" \
    >/dev/null
  folders+=("$work/blobby$seed")
done
# Debian's libcgal-demo dino (scripts/setup installs it) with farthest-point landmarks: its
# half-vertex remeshed copy failed the same way.
cgal_data=/usr/share/doc/libcgal-dev/data.tar.gz
if [ -f "$cgal_data" ]; then
  tar -xzf "$cgal_data" -C "$work" --strip-components=2 data/meshes/dino.off
  "$make_gt" "$work/dino.off" -o "$work/dino" --cases remesh-half >/dev/null
  dino_folder=$work/dino
fi
if [ -f "$shared/models/cow.off" ]; then
  "$make_gt" "$shared/models/cow.off" -o "$work/cow" --landmarks "$examples/cow-horse.pairs" \
    --landmark-side source --cases "${kinds[@]}" >/dev/null
  folders+=("$work/cow")
fi

cases=()
for folder in "${folders[@]}"; do
  for kind in "${kinds[@]}"; do cases+=("$folder/$kind"); done
done
if [ -n "${dino_folder:-}" ]; then cases+=("$dino_folder/remesh-half"); fi

failed=0 count=0
for case in "${cases[@]}"; do
  pairs=$(grep -cv '^#' "$case/landmarks.pairs" || true)
  [ "$pairs" -ge 4 ] || { echo "$case: only $pairs landmarks"; exit 1; }
  count=$((count + 1))
  out=$work/out
  rm -rf "$out"
  if ! "$metamorph" morph "$case"/source.* "$case"/target.* --pairs "$case/landmarks.pairs" \
       -o "$out" --frames 2 > "$work/log" 2>&1; then
    echo "FAILED $case: $(tail -n 1 "$work/log")"
    failed=$((failed + 1))
    continue
  fi
  if ! /usr/bin/python3 "$verify" "$case"/source.* "$case"/target.* "$out" > "$work/verify"; then
    echo "NOT VERIFIED $case: $(cut -c1-300 "$work/verify")"
    failed=$((failed + 1))
    continue
  fi
  echo "ok $case ($pairs pairs)"
done
echo "$((count - failed)) of $count cases laid out and verified"
[ "$failed" -eq 0 ]
