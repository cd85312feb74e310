// Comparing a frame of the player (window.metamorph.mesh() or MorphPlayer.mesh()) with the PLY
// `metamorph extract --at t` writes: binary little-endian PLY with double x y z and uchar/int
// triangle lists, as metamorph writes it.
import { readFileSync } from 'node:fs';

export function readPly(file) {
  const buf = readFileSync(file);
  const end = buf.indexOf('end_header\n') + 'end_header\n'.length;
  const header = buf.subarray(0, end).toString();
  if (!/format binary_little_endian/.test(header) || !/property double x/.test(header))
    throw new Error(`${file}: not a binary PLY with double coordinates`);
  const nv = Number(header.match(/element vertex (\d+)/)[1]), nf = Number(header.match(/element face (\d+)/)[1]);
  const view = new DataView(buf.buffer, buf.byteOffset + end);
  const positions = new Float64Array(3 * nv);
  let o = 0;
  for (let i = 0; i < 3 * nv; ++i, o += 8) positions[i] = view.getFloat64(o, true);
  const faces = new Int32Array(3 * nf);
  for (let f = 0; f < nf; ++f) {
    if (view.getUint8(o) !== 3) throw new Error(`${file}: face ${f} is not a triangle`);
    o += 1;
    for (let k = 0; k < 3; ++k, o += 4) faces[3 * f + k] = view.getInt32(o, true);
  }
  return { positions, faces };
}

/// Differences between a frame `got` ({positions, faces}, flat) and the reference `want`: the
/// counts, the first differing face, and the largest coordinate difference relative to the
/// reference's bounding-box diagonal (and how many coordinates differ at all).
export function compareFrames(got, want) {
  const report = { vertices: [got.positions.length / 3, want.positions.length / 3],
                   faces: [got.faces.length / 3, want.faces.length / 3],
                   firstFaceDiff: -1, maxRelative: 0, coordinatesDiffering: 0 };
  for (let i = 0; i < Math.min(got.faces.length, want.faces.length); ++i)
    if (got.faces[i] !== want.faces[i]) { report.firstFaceDiff = Math.floor(i / 3); break; }
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < want.positions.length; ++i) {
    lo[i % 3] = Math.min(lo[i % 3], want.positions[i]);
    hi[i % 3] = Math.max(hi[i % 3], want.positions[i]);
  }
  const diagonal = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
  const n = Math.min(got.positions.length, want.positions.length);
  for (let i = 0; i < n; ++i) {
    const d = Math.abs(got.positions[i] - want.positions[i]);
    if (!(d === 0 && Object.is(got.positions[i], want.positions[i]))) ++report.coordinatesDiffering;
    if (!(d / diagonal <= report.maxRelative)) report.maxRelative = Number.isNaN(d) ? Infinity : d / diagonal;
  }
  report.same = report.vertices[0] === report.vertices[1] && report.faces[0] === report.faces[1] &&
                report.firstFaceDiff < 0;
  return report;
}
