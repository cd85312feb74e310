// Reading a .morph file (docs/morph-file.md, src/frames/morph_file.cpp): the motion, the global
// vertices, the two input meshes and per patch its vertices, start connectivity, protected edges
// and operation log (flat typed arrays); the glide anchors are recomputed as the C++ reader does.

import { decompress as zstdDecompress } from 'fzstd';
import { computeAnchors } from './geomorph.js';

class Cursor {
  constructor(buffer) {
    this.view = new DataView(buffer);
    this.pos = 0;
  }
  u8() { const v = this.view.getUint8(this.pos); this.pos += 1; return v; }
  u32() { const v = this.view.getUint32(this.pos, true); this.pos += 4; return v; }
  i32() { const v = this.view.getInt32(this.pos, true); this.pos += 4; return v; }
  f64() { const v = this.view.getFloat64(this.pos, true); this.pos += 8; return v; }
  vec3() { return [this.f64(), this.f64(), this.f64()]; }
  faces() {
    const n = this.u32();
    const out = new Int32Array(n * 3);
    for (let i = 0; i < n * 3; ++i) out[i] = this.i32();
    return out;
  }
  mesh() {
    const nv = this.u32();
    const positions = new Float64Array(nv * 3);
    for (let i = 0; i < nv * 3; ++i) positions[i] = this.f64();
    return { positions, faces: this.faces() };
  }
}

/// \throw Error for a file without the magic, of another version, or cut short or padded. (The
/// checksum and the log are verified by `metamorph view` before it serves the file, with the C++
/// reader: in JavaScript the checksum alone would take a quarter of a second per 10 MB.)
/// Versions 2 and 3 are the image (of version 1 or 3) compressed as one zstd frame (fzstd
/// decodes it).
export function parseMorph(buffer) {
  return parseMorphImage(morphImage(buffer));
}

/// parseMorph of the image morphImage gave (an image of version 3 is no file: version 3 files
/// are compressed).
export function parseMorphImage(image) {
  try {
    return parseChecked(image);
  } catch (e) {
    if (e instanceof RangeError) throw new Error('truncated or corrupt morph file (it ends inside its data)');
    throw e;
  }
}

const isMorphFile = (buffer) => buffer.byteLength >= 20 &&
  String.fromCharCode(...new Uint8Array(buffer, 0, 8)) === 'METAMORF';

/// The file itself (version 1) or the image a version-2 or -3 file compresses (the page hands
/// its worker the image, parseMorphImage reads it, so that the file is decompressed once).
/// \throw Error as parseMorph
export function morphImage(buffer) {
  if (!isMorphFile(buffer)) throw new Error('not a metamorph morph file');
  const view = new DataView(buffer);
  const version = view.getUint32(8, true);
  if (version === 1) return buffer;
  // Version 5 (the layout of 4) holds only arap morphs, which the player cannot compute (below).
  if (version === 5) throw new Error('this morph moves on arap trajectories, which the player cannot compute yet (see them with metamorph render, or morph with --interpolation rigid to play it)');
  if (version < 2 || version > 6) throw new Error(`morph file version ${version} (this player reads 1 to 4 and 6)`);
  const size = Number(view.getBigUint64(12, true));
  let image;
  try {
    image = zstdDecompress(new Uint8Array(buffer, 20));
  } catch (e) {
    throw new Error(`corrupt or truncated morph file (the compressed data: ${e.message})`);
  }
  if (image.length !== size) throw new Error('corrupt or truncated morph file (the compressed data is damaged)');
  const inner = image.byteOffset === 0 && image.byteLength === image.buffer.byteLength
    ? image.buffer : image.slice().buffer;
  // (version 2 compresses a version-1 image, versions 3, 4 and 6 one of their own version)
  const innerVersion = version === 2 ? 1 : version;
  if (!isMorphFile(inner) || new DataView(inner).getUint32(8, true) !== innerVersion)
    throw new Error(`corrupt morph file (version ${version} holds no version-${innerVersion} image)`);
  return inner;
}

function parseChecked(buffer) {
  const c = new Cursor(buffer);
  c.pos = 8;
  const imageVersion = c.u32();  // 1, 3, 4 or 6
  if (imageVersion !== 1 && imageVersion !== 3 && imageVersion !== 4 && imageVersion !== 6) throw new Error(`corrupt morph file (an image of version ${imageVersion})`);
  const flags = c.u32();
  const morph = {
    secondPass: (flags & 1) !== 0,
    // SecondPassCriterion: smallest_angle in version 3 images with flags bit 2, else aspect_ratio
    secondPassByAngle: imageVersion >= 3 && (flags & 4) !== 0,
    geomorph: (flags & 2) !== 0,
    // FrameOptions::flat_overlay_swaps (images of version 6): flat swaps among the overlay
    // faces (overlay_swap.h)
    overlaySwaps: imageVersion >= 6,
    window: c.f64(),
    interpolation: c.u32(),
    sourcePlacement: { center: c.vec3(), size: c.f64() },
    targetPlacement: { center: c.vec3(), size: c.f64() },
    rotation: [c.f64(), c.f64(), c.f64(), c.f64()],  // w x y z
    sourceCount: c.i32(), targetCount: c.i32(), matched: c.i32(),
  };
  // Interpolation::arap (3, images of version 4): a sparse least-squares solve per frame, not ported.
  if (morph.interpolation === 3) throw new Error('this morph moves on arap trajectories, which the player cannot compute yet (see them with metamorph render, or morph with --interpolation rigid to play it)');
  if (morph.interpolation > 3) throw new Error('corrupt morph file (unknown interpolation)');
  // Flags bit 4: frames relaxed at their folds (frames/fold_relaxation.h), not ported.
  if ((flags & 16) !== 0) throw new Error('this morph relaxes its in-between folds (--relax-folds), which the player cannot compute yet (see it with metamorph render, or morph without --relax-folds to play it)');
  const n = c.u32();
  morph.source = new Float64Array(n * 3);
  morph.target = new Float64Array(n * 3);
  morph.sourceIndex = new Int32Array(n);
  morph.targetIndex = new Int32Array(n);
  for (let v = 0; v < n; ++v) {
    for (let k = 0; k < 3; ++k) morph.source[3 * v + k] = c.f64();
    for (let k = 0; k < 3; ++k) morph.target[3 * v + k] = c.f64();
    morph.sourceIndex[v] = c.i32();
    morph.targetIndex[v] = c.i32();
    c.f64(); c.f64();  // stamps (the log has the times)
  }
  morph.vertexCount = n;
  morph.sourceMesh = c.u8() ? c.mesh() : null;
  morph.targetMesh = c.u8() ? c.mesh() : null;
  const patchCount = c.u32();
  morph.patches = [];
  for (let p = 0; p < patchCount; ++p) morph.patches.push(parsePatch(c));
  const overlays = imageVersion >= 4 && (flags & 8) !== 0;
  for (const patch of morph.patches) patch.overlays = overlays ? parseOverlays(c, patch.global.length) : null;
  if (c.pos !== buffer.byteLength - 8) throw new Error('corrupt morph file (extra bytes after the patches)');
  for (const patch of morph.patches) patch.anchors = morph.geomorph ? computeAnchors(patch, morph.window, overlayRemoved(patch)) : null;
  return morph;
}

/// A patch's overlay glides (image version 4; src/frames/overlay_glide.h), flat: glide g shows
/// for begin[g] < t < end[g], replaces triangles old[oldStart[g] ..), moves points
/// [pointStart[g] ..) (vertex, or -1 for a crossing; terms [termStart[k] ..): oldTerms[k] then
/// newTerms[k] of them) and adds faces [faceStart[g] ..) (labels: vertex, or ~k for point k of g).
function parseOverlays(c, nv) {
  const count = c.u32();
  const o = { count, begin: new Float64Array(count), end: new Float64Array(count), oldStart: new Int32Array(count + 1),
              pointStart: new Int32Array(count + 1), faceStart: new Int32Array(count + 1) };
  const old = [], vertex = [], termStart = [], oldTerms = [], newTerms = [], termVertex = [], termWeight = [], faces = [];
  let longest = 0;
  for (let g = 0; g < count; ++g) {
    o.begin[g] = c.f64(); o.end[g] = c.f64();
    longest = Math.max(longest, o.end[g] - o.begin[g]);
    for (let k = c.u32(); k > 0; --k) old.push(c.i32());
    for (let k = c.u32(); k > 0; --k) {
      const v = c.i32(), a = c.u32(), b = c.u32();
      if (v < -1 || v >= nv) throw new Error('corrupt morph file (overlay vertex out of range)');
      vertex.push(v); termStart.push(termVertex.length); oldTerms.push(a); newTerms.push(b);
      for (let t = 0; t < a + b; ++t) { termVertex.push(c.i32()); termWeight.push(c.f64()); }
    }
    for (let k = 3 * c.u32(); k > 0; --k) faces.push(c.i32());
    o.oldStart[g + 1] = old.length; o.pointStart[g + 1] = vertex.length; o.faceStart[g + 1] = faces.length / 3;
  }
  Object.assign(o, { old: Int32Array.from(old), vertex: Int32Array.from(vertex), termStart: Int32Array.from(termStart),
    oldTerms: Int32Array.from(oldTerms), newTerms: Int32Array.from(newTerms), termVertex: Int32Array.from(termVertex),
    termWeight: Float64Array.from(termWeight), faces: Int32Array.from(faces), longest });
  return o;
}

/// The vertices whose removal an overlay glide smooths (compute_geomorphs: an overlay point whose
/// one old term is the vertex itself), or null.
function overlayRemoved(patch) {
  const o = patch.overlays;
  if (!o) return null;
  const out = new Uint8Array(patch.global.length);
  for (let k = 0; k < o.vertex.length; ++k) {
    const v = o.vertex[k];
    if (v >= 0 && o.oldTerms[k] === 1 && o.termVertex[o.termStart[k]] === v) out[v] = 1;
  }
  return out;
}

function parsePatch(c) {
  const nv = c.u32();
  const patch = { global: new Int32Array(nv), domain: new Float64Array(nv * 2), targetIndex: new Int32Array(nv) };
  for (let v = 0; v < nv; ++v) {
    patch.global[v] = c.i32();
    patch.domain[2 * v] = c.f64();
    patch.domain[2 * v + 1] = c.f64();
    c.i32();
    patch.targetIndex[v] = c.i32();
  }
  c.i32(); c.i32(); c.i32();
  patch.sourceFaces = c.faces();
  // The edges the second pass must not swap (MorphProblem::is_free_edge): target edges always,
  // source edges until their dissolve stamp. One table: a target edge (set last) stamps +inf.
  const ends = [], stamps = [];
  for (let e = c.u32(); e > 0; --e) { ends.push(c.i32(), c.i32()); stamps.push(c.f64()); }
  for (let e = c.u32(); e > 0; --e) { ends.push(c.i32(), c.i32()); c.f64(); stamps.push(Infinity); }
  patch.protectedEdges = new EdgeStamps(nv, ends, stamps);
  // The log, flat: operation i removes removed[removedStart[i] .. removedStart[i + 1]) and adds
  // the faces added[3 * addedStart[i] .. 3 * addedStart[i + 1]).
  const count = c.u32();
  const time = new Float64Array(count), kind = new Uint8Array(count), vertex = new Int32Array(count);
  const removedStart = new Int32Array(count + 1), addedStart = new Int32Array(count + 1);
  const removed = [], added = [];
  for (let i = 0; i < count; ++i) {
    time[i] = c.f64(); kind[i] = c.u8(); vertex[i] = c.i32();
    removedStart[i] = removed.length;
    for (let k = c.u32(); k > 0; --k) removed.push(c.i32());
    addedStart[i] = added.length / 3;
    for (let k = 3 * c.u32(); k > 0; --k) added.push(c.i32());
  }
  removedStart[count] = removed.length;
  addedStart[count] = added.length / 3;
  patch.log = { count, time, kind, vertex, removedStart, addedStart, removed: Int32Array.from(removed), added: Int32Array.from(added) };
  return patch;
}

/// Undirected edge -> stamp: per smaller end vertex its larger neighbours and their stamps, side by
/// side (compressed rows). A hash table of the same edges spent a tenth of a large frame in cache
/// misses; the rows are small and a lookup reads a few neighbouring entries.
class EdgeStamps {
  /// \pre ends holds (a, b) pairs, stamps one value per pair; a later pair of the same edge wins
  constructor(vertexCount, ends, stamps) {
    const first = new Int32Array(vertexCount + 1);
    for (let e = 0; e < stamps.length; ++e) ++first[Math.min(ends[2 * e], ends[2 * e + 1]) + 1];
    for (let v = 0; v < vertexCount; ++v) first[v + 1] += first[v];
    const fill = first.slice(0, vertexCount);
    this.first = first;
    this.other = new Int32Array(stamps.length).fill(-1);
    this.stamp = new Float64Array(stamps.length);
    for (let e = 0; e < stamps.length; ++e) {
      const a = Math.min(ends[2 * e], ends[2 * e + 1]), b = Math.max(ends[2 * e], ends[2 * e + 1]);
      let k = first[a];
      while (k < fill[a] && this.other[k] !== b) ++k;
      if (k === fill[a]) { this.other[k] = b; ++fill[a]; }
      this.stamp[k] = stamps[e];
    }
  }
  /// The stamp, or -inf for an edge not in the table.
  get(a, b) {
    if (a > b) { const x = a; a = b; b = x; }
    const other = this.other;
    for (let k = this.first[a], e = this.first[a + 1]; k < e; ++k) if (other[k] === b) return this.stamp[k];
    return -Infinity;
  }
}
