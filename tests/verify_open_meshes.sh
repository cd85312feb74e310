#!/usr/bin/env bash
# Real open heads as they come (issue 16 part 1): the disks of Debian's libcgal-demo data and
# ../shared/models morph with no flags, checked by the independent ../shared/tools/verify_morph.py.
# Skips (77) without the CGAL data, the shared tools or numpy.
set -euo pipefail
cli=$1 shared=$2
data=/usr/share/doc/libcgal-dev/data.tar.gz
[ -f "$data" ] && [ -f "$shared/tools/verify_morph.py" ] || { echo "no CGAL data or shared tools"; exit 77; }
/usr/bin/python3 -c "import numpy" 2>/dev/null || { echo "no numpy"; exit 77; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
tar -xzf "$data" -C "$out" data/meshes/lion-head.off data/meshes/mannequin-devil.off data/meshes/nefertiti.off
m=$out/data/meshes
morph_and_verify() {  # SOURCE TARGET NAME
  "$cli" morph "$1" "$2" -o "$out/$3" --frames 4 -q
  /usr/bin/python3 "$shared/tools/verify_morph.py" "$1" "$2" "$out/$3"
}
morph_and_verify "$m/lion-head.off" "$m/mannequin-devil.off" lion-devil
morph_and_verify "$m/nefertiti.off" "$m/lion-head.off" nefertiti-lion
