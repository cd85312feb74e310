#!/usr/bin/env bash
# metamorph render: Blender's Workbench renders the frames headlessly, ffmpeg encodes an MP4 with
# one video frame per morph frame, a GIF, and a PNG contact sheet of k labelled frames. Bad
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
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$out/m.mp4")
[ "$frames" = 7 ] || { echo "mp4 has $frames frames, expected 7"; exit 1; }
[ -s "$out/m.gif" ] || { echo "no gif"; exit 1; }
# Contact sheets of K = 4 (one row), 7 (4 + 3, the last row centred) and 5 of 7 frames: columns x
# rows cells of 200 x (150 + a 28-pixel label band), every cell shows a mesh (not the bare
# background) and a light label, and no pixel of the sheet is black (no empty cell).
check_sheet() {  # K columns rows [folder]
  "$cli" render "${4:-$out/m}" -o "$out/sheet$1.png" --sheet "$1" --size 200x150 > /dev/null
  local size
  size=$(ffprobe -v error -show_entries stream=width,height -of csv=p=0 "$out/sheet$1.png")
  [ "$size" = "$((200 * $2)),$((178 * $3))" ] ||
    { echo "sheet of $1 is $size, expected $2 x 200 by $3 x 178"; exit 1; }
  ffmpeg -loglevel error -i "$out/sheet$1.png" -f rawvideo -pix_fmt rgb24 "$out/sheet$1.rgb"
  /usr/bin/python3 - "$out/sheet$1.rgb" "$1" "$2" "$3" <<'PY'
import sys
raw, (cells, columns, rows) = open(sys.argv[1], 'rb').read(), map(int, sys.argv[2:])
width, cell_w, cell_h, image_h = 200 * columns, 200, 178, 150
pixel = lambda x, y: raw[3 * (y * width + x):3 * (y * width + x) + 3]
background = pixel(0, 0)
assert background == bytes.fromhex('2a2c33'), f'background {background.hex()}'
black = sum(1 for i in range(0, len(raw), 3) if max(raw[i:i + 3]) < 12)
assert black == 0, f'{black} black pixels: an empty cell?'
for i in range(cells):
    row, column = divmod(i, columns)
    in_row = min(columns, cells - row * columns)
    x0, y0 = (columns - in_row) * cell_w // 2 + column * cell_w, row * cell_h
    image = [pixel(x, y) for x in range(x0, x0 + cell_w, 2) for y in range(y0, y0 + image_h, 2)]
    mesh = sum(1 for p in image if p != background) / len(image)
    assert mesh > 0.1, f'cell {i} shows no mesh ({mesh:.3f} of it is not background)'
    band = [pixel(x, y) for x in range(x0, x0 + cell_w) for y in range(y0 + image_h, y0 + cell_h)]
    assert sum(1 for p in band if min(p) > 180) > 30, f'cell {i} has no label'
PY
}
check_sheet 4 4 1
check_sheet 7 4 2
# Inputs of very different size and place (the target 40 times larger, far up the Y axis, like
# max-planck -> venus): every cell is framed on its own frame, so each still shows a mesh.
"$cli" generate "$out/big.off" --vertices 800 --seed 6 --shape ellipsoid
/usr/bin/python3 - "$out/big.off" <<'PY'
import sys
lines = open(sys.argv[1]).read().split('\n')
count = int(lines[1].split()[0])
for i in range(2, 2 + count):
    x, y, z = map(float, lines[i].split())
    lines[i] = f'{40 * x} {40 * y + 300} {40 * z}'
open(sys.argv[1], 'w').write('\n'.join(lines))
PY
"$cli" morph "$out/s.off" "$out/big.off" -o "$out/big" --frames 6 -q
check_sheet 5 5 1 "$out/big"
if "$cli" render "$out/m" -o "$out/m.avi" 2> "$out/err"; then echo "accepted .avi"; exit 1; fi
mkdir "$out/empty"
if "$cli" render "$out/empty" -o "$out/e.mp4" 2> "$out/err"; then echo "rendered an empty folder"; exit 1; fi
[ "$(wc -l < "$out/err")" = 1 ] || { cat "$out/err"; exit 1; }
[ ! -e "$out/e.mp4" ] || { echo "left an output behind"; exit 1; }
[ -z "${KEEP_SHEET:-}" ] || cp "$out/sheet5.png" "$KEEP_SHEET"
echo "render ok"
