#!/usr/bin/env bash
# metamorph render: Blender's Workbench renders the frames headlessly, ffmpeg encodes an MP4 with
# one video frame per morph frame, a GIF, and a PNG contact sheet of k frames side by side. Bad
# requests fail with one line and leave nothing behind. Skipped (77) without blender or ffmpeg.
set -euo pipefail
cli=$1
command -v blender >/dev/null && command -v ffmpeg >/dev/null || { echo "no blender or ffmpeg"; exit 77; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$cli" generate "$out/s.off" --vertices 600 --seed 5 --shape blobby
"$cli" generate "$out/t.ply" --vertices 800 --seed 6 --shape ellipsoid
"$cli" morph "$out/s.off" "$out/t.ply" -o "$out/m" --frames 6 -q
"$cli" render "$out/m" -o "$out/m.mp4" --size 320x240
"$cli" render "$out/m" -o "$out/m.gif" --size 160x120
"$cli" render "$out/m" -o "$out/sheet.png" --sheet 4 --size 200x150
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$out/m.mp4")
[ "$frames" = 7 ] || { echo "mp4 has $frames frames, expected 7"; exit 1; }
size=$(ffprobe -v error -show_entries stream=width,height -of csv=p=0 "$out/sheet.png")
[ "$size" = "800,150" ] || { echo "contact sheet is $size, expected 4 x 200 by 150"; exit 1; }
[ -s "$out/m.gif" ] || { echo "no gif"; exit 1; }
# The pictures are not empty: the sheet has more than a handful of colours.
/usr/bin/python3 - "$out/sheet.png" <<'PY'
import sys, zlib, struct
data = open(sys.argv[1], 'rb').read()
chunks, pos = [], 8
while pos < len(data):
    n, kind = struct.unpack('>I4s', data[pos:pos + 8]); chunks.append((kind, data[pos + 8:pos + 8 + n])); pos += 12 + n
raw = zlib.decompress(b''.join(c for k, c in chunks if k == b'IDAT'))
assert len(set(raw)) > 40, 'the contact sheet looks blank'
PY
if "$cli" render "$out/m" -o "$out/m.avi" 2> "$out/err"; then echo "accepted .avi"; exit 1; fi
mkdir "$out/empty"
if "$cli" render "$out/empty" -o "$out/e.mp4" 2> "$out/err"; then echo "rendered an empty folder"; exit 1; fi
[ "$(wc -l < "$out/err")" = 1 ] || { cat "$out/err"; exit 1; }
[ ! -e "$out/e.mp4" ] || { echo "left an output behind"; exit 1; }
echo "render ok"
