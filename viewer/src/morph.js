// Reading a .morph file (docs/morph-file.md) and rebuilding the frame at any time t exactly as
// `metamorph extract --at t` does: the same vertices in the same order, the same triangles. This
// is a line-by-line port of the C++ frame path, kept in the same operation order so that doubles
// round the same way:
//   src/transform/triangulation.cpp   Triangulation (replace, find_edge, quad, is_flip_ok, flip)
//   src/frames/geomorph.cpp           the glide anchors and MotionAt (memo, cycle passes)
//   src/transform/morph_problem.h     position_at / motion_frame (Eigen's slerp and products)
//   src/frames/second_pass_edge_swap.cpp and transform_context.{h,cpp} (triangle_quality)
//   src/frames/frame_builder.cpp      FrameBuilder / SurfaceFrameBuilder (output order)
// The exact 2D orientation is Shewchuk's adaptive predicate (npm robust-predicates; the C++ uses
// a static filter and CGAL's exact predicate: both give the exact sign). Only Math.acos, sin and
// pow (the rigid slerp, the normalized size) can differ from glibc by an ulp: see docs/viewer.md.

import { orient2d as robustOrient2d } from 'robust-predicates';

const KIND_VRO = 0, KIND_VSO = 1;
const NARROW = 0.35;             // second_pass_edge_swap.cpp kNarrow
const MAX_GLIDE_DEPTH = 512;     // geomorph.cpp kMaxGlideDepth
const CYCLE_PASSES = 8;          // geomorph.cpp kCyclePasses
const QUALITY_SCALE = 36 / Math.sqrt(3);
const EPSILON = 2.220446049250313e-16;  // NumTraits<double>::epsilon()

/// Exact sign of the signed area of (a, b, c) in the flat 2D array d: +1 counter-clockwise.
/// (robust-predicates' y axis points down, so its sign is the opposite.)
function orient(d, a, b, c) {
  const r = robustOrient2d(d[2 * a], d[2 * a + 1], d[2 * b], d[2 * b + 1], d[2 * c], d[2 * c + 1]);
  return r < 0 ? 1 : r > 0 ? -1 : 0;
}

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

export function parseMorph(buffer) {
  const c = new Cursor(buffer);
  const magic = String.fromCharCode(...new Uint8Array(buffer, 0, 8));
  if (magic !== 'METAMORF') throw new Error('not a metamorph morph file');
  c.pos = 8;
  const version = c.u32();
  if (version !== 1) throw new Error(`morph file version ${version} (this player reads 1)`);
  const flags = c.u32();
  const morph = {
    secondPass: (flags & 1) !== 0,
    geomorph: (flags & 2) !== 0,
    window: c.f64(),
    interpolation: c.u32(),
    sourcePlacement: { center: c.vec3(), size: c.f64() },
    targetPlacement: { center: c.vec3(), size: c.f64() },
    rotation: [c.f64(), c.f64(), c.f64(), c.f64()],  // w x y z
    sourceCount: c.i32(), targetCount: c.i32(), matched: c.i32(),
  };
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
  for (const patch of morph.patches) patch.anchors = morph.geomorph ? computeAnchors(patch, morph.window) : null;
  return morph;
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

/// Triangulation (src/transform/triangulation.cpp) in flat typed arrays: per triangle its
/// vertices V[3t..3t+2] counter-clockwise and neighbours N[3t + i] across edge (v[i+1], v[i+2]),
/// -1 on the boundary; the same LIFO id allocation and vertex incidences, so a replay makes the
/// same ids and find_edge finds the same side of an edge.
class Triangulation {
  constructor(vertexCount, capacity) {
    this.V = new Int32Array(3 * capacity);
    this.N = new Int32Array(3 * capacity);
    this.alive = new Uint8Array(capacity);
    this.freeList = new Int32Array(capacity);
    this.freeCount = 0;
    this.size = 0;  // triangle_capacity()
    this.vt = new Int32Array(vertexCount).fill(-1);  // vertex_triangle_
    this.border = [];
    this.ids = [];
  }

  /// The constructor of the C++ class: adjacency of a triangulated disk.
  static fromFaces(vertexCount, faces, capacity) {
    const tr = new Triangulation(vertexCount, Math.max(capacity, faces.length / 3));
    const n = vertexCount, V = tr.V, N = tr.N;
    const offset = new Int32Array(n + 1);
    for (let k = 0; k < faces.length; ++k) ++offset[faces[k] + 1];
    for (let v = 0; v < n; ++v) offset[v + 1] += offset[v];
    const fill = offset.slice(0, n);
    const code = new Int32Array(offset[n]);
    for (let f = 0; f < faces.length / 3; ++f) {
      const t = tr.allocate();
      for (let i = 0; i < 3; ++i) { V[3 * t + i] = faces[3 * f + i]; N[3 * t + i] = -1; }
      for (let i = 0; i < 3; ++i) {
        code[fill[V[3 * t + (i === 2 ? 0 : i + 1)]]++] = 3 * t + i;
        tr.vt[V[3 * t + i]] = t;
      }
    }
    const edgeEnd = (cd) => V[3 * ((cd / 3) | 0) + (cd % 3 === 0 ? 2 : cd % 3 - 1)];
    for (let a = 0; a < n; ++a)
      for (let k = offset[a]; k < offset[a + 1]; ++k) {
        const cd = code[k], b = edgeEnd(cd);
        if (b < a) continue;
        for (let j = offset[b]; j < offset[b + 1]; ++j)
          if (edgeEnd(code[j]) === a) {
            N[cd] = (code[j] / 3) | 0;
            N[code[j]] = (cd / 3) | 0;
            break;
          }
      }
    return tr;
  }

  copyFrom(o) {
    if (this.alive.length < o.alive.length) {
      this.V = new Int32Array(o.V.length); this.N = new Int32Array(o.N.length);
      this.alive = new Uint8Array(o.alive.length); this.freeList = new Int32Array(o.freeList.length);
    }
    this.V.set(o.V.subarray(0, 3 * o.size));
    this.N.set(o.N.subarray(0, 3 * o.size));
    this.alive.set(o.alive.subarray(0, o.size));
    this.freeList.set(o.freeList.subarray(0, o.freeCount));
    this.freeCount = o.freeCount;
    this.size = o.size;
    this.vt.set(o.vt);
  }

  grow() {
    const cap = Math.max(16, 2 * this.alive.length);
    const V = new Int32Array(3 * cap), N = new Int32Array(3 * cap), alive = new Uint8Array(cap), free = new Int32Array(cap);
    V.set(this.V); N.set(this.N); alive.set(this.alive); free.set(this.freeList);
    this.V = V; this.N = N; this.alive = alive; this.freeList = free;
  }

  allocate() {
    if (this.freeCount > 0) {
      const t = this.freeList[--this.freeCount];
      this.alive[t] = 1;
      return t;
    }
    if (this.size === this.alive.length) this.grow();
    this.alive[this.size] = 1;
    return this.size++;
  }

  /// Triangulation::replace: removes old[oldBegin..oldEnd), adds faces[3*fBegin .. 3*fEnd);
  /// the new ids are in this.ids.
  replace(old, oldBegin, oldEnd, faces, fBegin, fEnd) {
    const V = this.V, N = this.N, vt = this.vt, border = this.border, ids = this.ids;
    border.length = 0;
    ids.length = 0;
    const isOld = (t) => { for (let k = oldBegin; k < oldEnd; ++k) if (old[k] === t) return true; return false; };
    for (let k = oldBegin; k < oldEnd; ++k) {
      const t = old[k];
      if (t < 0 || t >= this.size || !this.alive[t]) throw new Error(`replace() of a dead or unknown triangle ${t}`);
      for (let i = 0; i < 3; ++i) {
        const nb = N[3 * t + i];
        if (nb < 0 || !isOld(nb)) border.push(V[3 * t + (i === 2 ? 0 : i + 1)], V[3 * t + (i === 0 ? 2 : i - 1)], nb);
      }
      for (let i = 0; i < 3; ++i) vt[V[3 * t + i]] = -1;
    }
    for (let k = oldBegin; k < oldEnd; ++k) {
      this.alive[old[k]] = 0;
      if (this.freeCount === this.freeList.length) this.grow();
      this.freeList[this.freeCount++] = old[k];
    }
    for (let f = fBegin; f < fEnd; ++f) {
      const t = this.allocate();
      for (let i = 0; i < 3; ++i) { this.V[3 * t + i] = faces[3 * f + i]; this.N[3 * t + i] = -2; }
      ids.push(t);
    }
    this.link(ids, border);
  }

  /// The adjacency and incidence half of replace().
  link(ids, border) {
    const V = this.V, N = this.N, vt = this.vt;
    for (let k = 0; k < ids.length; ++k) {
      const t = ids[k];
      for (let i = 0; i < 3; ++i) {
        if (N[3 * t + i] !== -2) continue;
        const a = V[3 * t + (i === 2 ? 0 : i + 1)], b = V[3 * t + (i === 0 ? 2 : i - 1)];
        let linked = false;
        for (let e = 0; e < border.length; e += 3)
          if (border[e] === a && border[e + 1] === b) {
            const out = border[e + 2];
            N[3 * t + i] = out;
            if (out >= 0)
              for (let j = 0; j < 3; ++j)
                if (V[3 * out + (j === 2 ? 0 : j + 1)] === b && V[3 * out + (j === 0 ? 2 : j - 1)] === a) N[3 * out + j] = t;
            linked = true;
            break;
          }
        if (linked) continue;
        for (let m = 0; m < ids.length && !linked; ++m) {
          if (m === k) continue;
          const o = ids[m];
          for (let j = 0; j < 3; ++j)
            if (V[3 * o + (j === 2 ? 0 : j + 1)] === b && V[3 * o + (j === 0 ? 2 : j - 1)] === a) {
              N[3 * t + i] = o;
              N[3 * o + j] = t;
              linked = true;
              break;
            }
        }
        if (!linked) N[3 * t + i] = -1;  // a new domain-boundary edge
      }
      for (let i = 0; i < 3; ++i) vt[V[3 * t + i]] = t;
    }
    for (let e = 0; e < border.length; e += 3) {
      const out = border[e + 2];
      if (out < 0) continue;
      if (vt[border[e]] < 0) vt[border[e]] = out;
      if (vt[border[e + 1]] < 0) vt[border[e + 1]] = out;
    }
  }

  /// Triangulation::flip of the edge (p, q) between tri = (x, p, q) and other = (y, q, p): what
  /// replace({tri, other}, {(x, p, y), (x, y, q)}) does, written out (the second pass flips a
  /// thousand edges per frame on large morphs). The ids come back LIFO: (x, p, y) takes `other`,
  /// (x, y, q) takes `tri`; the incidences end as replace() leaves them.
  flip(tri, other, x, p, y, q) {
    const V = this.V, N = this.N, vt = this.vt;
    // The outside neighbours across the four sides of the quadrilateral.
    const across = (t, a, b) => {  // neighbour of t across its directed edge (a, b)
      for (let i = 0; i < 3; ++i)
        if (V[3 * t + (i === 2 ? 0 : i + 1)] === a && V[3 * t + (i === 0 ? 2 : i - 1)] === b) return N[3 * t + i];
      throw new Error('flip: not an edge of the triangle');
    };
    const xp = across(tri, x, p), qx = across(tri, q, x), py = across(other, p, y), yq = across(other, y, q);
    // (the free list: tri and other pushed, then popped in reverse: no net change)
    const A = other, B = tri;
    V[3 * A] = x; V[3 * A + 1] = p; V[3 * A + 2] = y;
    N[3 * A] = py; N[3 * A + 1] = B; N[3 * A + 2] = xp;   // across (p, y), (y, x), (x, p)
    V[3 * B] = x; V[3 * B + 1] = y; V[3 * B + 2] = q;
    N[3 * B] = yq; N[3 * B + 1] = qx; N[3 * B + 2] = A;   // across (y, q), (q, x), (x, y)
    const relink = (out, a, b, t) => {  // the outside triangle's side (b, a) now faces t
      if (out < 0) return;
      for (let j = 0; j < 3; ++j)
        if (V[3 * out + (j === 2 ? 0 : j + 1)] === b && V[3 * out + (j === 0 ? 2 : j - 1)] === a) N[3 * out + j] = t;
    };
    relink(py, p, y, A);
    relink(xp, x, p, A);
    relink(yq, y, q, B);
    relink(qx, q, x, B);
    vt[p] = A; vt[x] = B; vt[y] = B; vt[q] = B;
  }

  /// Triangulation::find_edge: the edge (a, b) as 3 * tri + i, or -1.
  findEdge(a, b) {
    const V = this.V, N = this.N;
    const t0 = this.vt[a];
    if (t0 < 0) return -1;
    let i = 0, found = -1;
    const check = (t) => {
      i = V[3 * t] === a ? 0 : V[3 * t + 1] === a ? 1 : 2;
      if (V[3 * t + (i === 2 ? 0 : i + 1)] === b) found = 3 * t + (i === 0 ? 2 : i - 1);
      else if (V[3 * t + (i === 0 ? 2 : i - 1)] === b) found = 3 * t + (i === 2 ? 0 : i + 1);
    };
    let t = t0;
    for (let guard = 0; guard <= this.size; ++guard) {
      check(t);
      if (found >= 0) return found;
      t = N[3 * t + (i === 2 ? 0 : i + 1)];
      if (t === t0) return -1;
      if (t < 0) break;
    }
    t = t0;
    check(t);
    for (let guard = 0; guard <= this.size; ++guard) {
      t = N[3 * t + (i === 0 ? 2 : i - 1)];
      if (t < 0) return -1;
      check(t);
      if (found >= 0) return found;
    }
    throw new Error('find_edge: vertex star does not close');
  }
}

/// The quadrilateral (x, p, y, q) of edge e = 3 * tri + i (Triangulation::quad) into out.
function quad(tr, e, out) {
  const tri = (e / 3) | 0, i = e - 3 * tri, V = tr.V;
  out.tri = tri;
  out.x = V[e];
  out.p = V[3 * tri + (i === 2 ? 0 : i + 1)];
  out.q = V[3 * tri + (i === 0 ? 2 : i - 1)];
  out.other = tr.N[e];
  out.y = -1;
  if (out.other >= 0)
    for (let k = 0; k < 3; ++k) {
      const v = V[3 * out.other + k];
      if (v !== out.p && v !== out.q) out.y = v;
    }
}

/// Glide anchors of one patch (the Geomorph constructor): per local vertex an insertion and a
/// removal anchor (begin, end, terms), in flat arrays. Null when there is none at all.
function computeAnchors(patch, window) {
  const n = patch.global.length, d = patch.domain, log = patch.log;
  const insertion = new Int32Array(n).fill(-1), removal = new Int32Array(n).fill(-1);
  const begin = [], end = [], first = [], termCount = [], termVertex = [], termWeight = [];
  const replay = Triangulation.fromFaces(n, patch.sourceFaces, 16);
  window = atLeast0(window);
  const addAnchor = (slot, v, b, e) => {
    slot[v] = begin.length;
    begin.push(b); end.push(e); first.push(termVertex.length); termCount.push(0);
  };
  const addTerm = (v, w) => { termVertex.push(v); termWeight.push(w); ++termCount[termCount.length - 1]; };
  const inClosed = (a, b, c, p) => orient(d, a, b, p) >= 0 && orient(d, b, c, p) >= 0 && orient(d, c, a, p) >= 0;
  const holding = (faces, p) => {  // index into faces (flat) of the first face holding p, or -1
    for (let f = 0; f < faces.length; f += 3) if (inClosed(faces[f], faces[f + 1], faces[f + 2], p)) return f;
    return -1;
  };
  const area = (u, v, w) => (d[2 * v] - d[2 * u]) * (d[2 * w + 1] - d[2 * u + 1]) - (d[2 * v + 1] - d[2 * u + 1]) * (d[2 * w] - d[2 * u]);
  const barycentric = (a, b, c, p) => {  // barycentric_weights
    const w = [atLeast0(area(p, b, c)), atLeast0(area(a, p, c)), atLeast0(area(a, b, p))];
    const sum = w[0] + w[1] + w[2];
    if (!(sum > 0)) return [1 / 3, 1 / 3, 1 / 3];
    return [w[0] / sum, w[1] / sum, w[2] / sum];
  };
  const crossProperly = (a, b, c, e) => {
    const o1 = orient(d, a, b, c), o2 = orient(d, a, b, e);
    if (o1 === 0 || o2 === 0 || o1 === o2) return false;
    const o3 = orient(d, c, e, a), o4 = orient(d, c, e, b);
    return o3 !== 0 && o4 !== 0 && o3 !== o4;
  };
  const crossing = (p, q, x, y) => {  // segment_crossing
    const d1x = d[2 * q] - d[2 * p], d1y = d[2 * q + 1] - d[2 * p + 1];
    const d2x = d[2 * y] - d[2 * x], d2y = d[2 * y + 1] - d[2 * x + 1];
    const pxx = d[2 * x] - d[2 * p], pxy = d[2 * x + 1] - d[2 * p + 1];
    const den = d1x * d2y - d1y * d2x;
    if (den === 0) return [0.5, 0.5];
    return [clamp01((pxx * d2y - pxy * d2x) / den), clamp01((pxx * d1y - pxy * d1x) / den)];
  };
  const host = [];
  for (let i = 0; i < log.count; ++i) {
    const v = log.vertex[i], p = v < 0 ? 0 : v, kind = log.kind[i];
    host.length = 0;
    for (let k = log.removedStart[i]; k < log.removedStart[i + 1]; ++k) {
      const t = log.removed[k];
      host.push(replay.V[3 * t], replay.V[3 * t + 1], replay.V[3 * t + 2]);
    }
    if (kind === KIND_VSO) {
      const f = holding(host, p);
      if (f >= 0) {
        addAnchor(insertion, v, log.time[i], min(1, log.time[i] + window));
        const w = barycentric(host[f], host[f + 1], host[f + 2], p);
        for (let k = 0; k < 3; ++k) if (w[k] !== 0) addTerm(host[f + k], w[k]);
      }
    }
    replay.replace(log.removed, log.removedStart[i], log.removedStart[i + 1], log.added, log.addedStart[i], log.addedStart[i + 1]);
    if (kind !== KIND_VRO) continue;
    const hole = log.added.subarray(3 * log.addedStart[i], 3 * log.addedStart[i + 1]);
    const f = holding(hole, p);
    if (f < 0) continue;
    addAnchor(removal, v, atLeast0(log.time[i] - window), log.time[i]);
    let denominator = 1;
    const w = barycentric(hole[f], hole[f + 1], hole[f + 2], p);
    for (let k = 0; k < 3; ++k) if (w[k] !== 0) addTerm(hole[f + k], w[k]);
    // spoke_crossings: the spokes in order of first appearance in the star, each hole edge once.
    const spokes = [];
    for (const k of host) if (k !== v && !spokes.includes(k)) spokes.push(k);
    for (let h = 0; h < hole.length; h += 3)
      for (let k = 0; k < 3; ++k) {
        const a = hole[h + k], b = hole[h + (k + 1) % 3];
        if (a > b) continue;
        for (const r of spokes) {
          if (r === a || r === b || !crossProperly(v, r, a, b)) continue;
          const [u, cw] = crossing(v, r, a, b);
          addTerm(a, (1 - u) * (1 - cw));
          addTerm(b, (1 - u) * cw);
          addTerm(r, -(1 - u) * u);
          denominator += (1 - u) * (1 - u);
        }
      }
    const last = begin.length - 1;
    for (let k = 0; k < termCount[last]; ++k) termWeight[first[last] + k] /= denominator;
  }
  if (begin.length === 0) return null;  // Geomorph::empty(): MotionAt uses plain trajectories
  return {
    insertion, removal, begin: Float64Array.from(begin), end: Float64Array.from(end),
    first: Int32Array.from(first), termCount: Int32Array.from(termCount),
    termVertex: Int32Array.from(termVertex), termWeight: Float64Array.from(termWeight),
  };
}

/// Eigen's Quaternion::slerp(t, other) from the identity, then toRotationMatrix() (row major).
function slerpMatrix(q, t) {
  const [qw, qx, qy, qz] = q;
  const one = 1 - EPSILON;
  const d = qw;  // dot(identity, q): the other coefficients are multiplied by 0
  const absD = Math.abs(d);
  let scale0, scale1;
  if (absD >= one) {
    scale0 = 1 - t;
    scale1 = t;
  } else {
    const theta = Math.acos(absD);
    const sinTheta = Math.sin(theta);
    scale0 = Math.sin((1 - t) * theta) / sinTheta;
    scale1 = Math.sin(t * theta) / sinTheta;
  }
  if (d < 0) scale1 = -scale1;
  return rotationMatrix(scale0 * 1 + scale1 * qw, scale0 * 0 + scale1 * qx, scale0 * 0 + scale1 * qy, scale0 * 0 + scale1 * qz);
}

/// Eigen's QuaternionBase::toRotationMatrix, row major.
function rotationMatrix(w, x, y, z) {
  const tx = 2 * x, ty = 2 * y, tz = 2 * z;
  const twx = tx * w, twy = ty * w, twz = tz * w;
  const txx = tx * x, txy = ty * x, txz = tz * x;
  const tyy = ty * y, tyz = tz * y, tzz = tz * z;
  return Float64Array.of(1 - (tyy + tzz), txy - twz, txz + twy,
                         txy + twz, 1 - (txx + tzz), tyz - twx,
                         txz - twy, tyz + twx, 1 - (txx + tyy));
}

/// MorphProblem::MotionFrame and position_at for the whole surface (all patches share them).
/// The parts of position_at that do not depend on t (each vertex's source shape and its turned
/// target shape) are computed once, with the same operations, so the values are the same.
class Motion {
  constructor(morph) {
    this.morph = morph;
    this.t = 0;
    this.u = 1;  // 1 - t
    this.scaled = new Float64Array(9);  // size * turn, coefficient by coefficient (row major)
    this.center = new Float64Array(3);
    if (morph.interpolation === 0) return;
    const n = morph.vertexCount, s = morph.source, e = morph.target;
    const cs = morph.sourcePlacement.center, ss = morph.sourcePlacement.size;
    const ct = morph.targetPlacement.center, st = morph.targetPlacement.size;
    const [w, x, y, z] = morph.rotation;
    const B = rotationMatrix(w, -x, -y, -z);  // rotation.conjugate().toRotationMatrix()
    this.sourceShape = new Float64Array(3 * n);
    this.targetShape = new Float64Array(3 * n);
    for (let i = 0; i < 3 * n; i += 3) {
      for (let k = 0; k < 3; ++k) this.sourceShape[i + k] = (s[i + k] - cs[k]) / ss;
      const ex = (e[i] - ct[0]) / st, ey = (e[i + 1] - ct[1]) / st, ez = (e[i + 2] - ct[2]) / st;
      // Matrix3d * Vector3d with SSE2 packets: rows 0 and 1 sum (a0 + a1) + a2, row 2 a0 + (a1 + a2).
      this.targetShape[i] = (B[0] * ex + B[1] * ey) + B[2] * ez;
      this.targetShape[i + 1] = (B[3] * ex + B[4] * ey) + B[5] * ez;
      this.targetShape[i + 2] = B[6] * ex + (B[7] * ey + B[8] * ez);
    }
  }
  reset(t) {
    const m = this.morph;
    this.t = t;
    this.u = 1 - t;
    if (m.interpolation === 0 || t <= 0 || t >= 1) return;
    const turn = slerpMatrix(m.rotation, t);
    const size = Math.pow(m.sourcePlacement.size, 1 - t) * Math.pow(m.targetPlacement.size, t);
    // size * (turn * shape): Eigen evaluates it as (size * turn) * shape.
    for (let k = 0; k < 9; ++k) this.scaled[k] = size * turn[k];
    for (let k = 0; k < 3; ++k) this.center[k] = (1 - t) * m.sourcePlacement.center[k] + t * m.targetPlacement.center[k];
  }
  /// The plain trajectory of global vertex g into out[o..o+2], in Eigen's operation order.
  position(g, out, o) {
    const m = this.morph, t = this.t, u = this.u, i = 3 * g;
    if (t <= 0) { const s = m.source; out[o] = s[i]; out[o + 1] = s[i + 1]; out[o + 2] = s[i + 2]; return; }
    if (t >= 1) { const e = m.target; out[o] = e[i]; out[o + 1] = e[i + 1]; out[o + 2] = e[i + 2]; return; }
    if (m.interpolation === 0) {
      const s = m.source, e = m.target;
      out[o] = u * s[i] + t * e[i];
      out[o + 1] = u * s[i + 1] + t * e[i + 1];
      out[o + 2] = u * s[i + 2] + t * e[i + 2];
      return;
    }
    const S = this.sourceShape, E = this.targetShape;
    const hx = u * S[i] + t * E[i], hy = u * S[i + 1] + t * E[i + 1], hz = u * S[i + 2] + t * E[i + 2];
    const K = this.scaled, c = this.center;
    out[o] = c[0] + ((K[0] * hx + K[1] * hy) + K[2] * hz);
    out[o + 1] = c[1] + ((K[3] * hx + K[4] * hy) + K[5] * hz);
    out[o + 2] = c[2] + (K[6] * hx + (K[7] * hy + K[8] * hz));
  }
}

// std::max(0.0, x), std::clamp(x, 0.0, 1.0) and std::min exactly (signed zeros and NaN as in C++).
function atLeast0(x) { return 0 < x ? x : 0; }
function clamp01(x) { return x < 0 ? 0 : 1 < x ? 1 : x; }
function min(a, b) { return b < a ? b : a; }

function smoothstep(x) {
  x = clamp01(x);
  return x * x * (3 - 2 * x);
}

/// MotionAt for one patch: positions of local vertices at one t with the glides, memoized, with
/// the C++ handling of glide cycles (repeated passes from the previous pass's values). Results
/// come back in this.x, this.y, this.z.
class PatchMotion {
  constructor(patch, motion) {
    const n = patch.global.length;
    this.patch = patch;
    this.anchors = patch.anchors;
    this.glides = new Uint8Array(n);
    if (this.anchors) for (let v = 0; v < n; ++v) this.glides[v] = this.anchors.insertion[v] >= 0 || this.anchors.removal[v] >= 0 ? 1 : 0;
    this.motion = motion;
    this.epochOf = new Uint32Array(n);
    this.state = new Uint8Array(n);
    this.hasValue = new Uint8Array(n);
    this.value = new Float64Array(3 * n);
    this.epoch = 1;
    this.depth = 0;
    this.cycle = false;
    this.touched = new Int32Array(n);  // (resolved at most once per pass)
    this.touchedCount = 0;
    this.own = new Float64Array(3);
    this.x = 0; this.y = 0; this.z = 0;
  }
  reset() { this.epoch += 1; }
  memo(v) {
    if (this.epochOf[v] !== this.epoch) {
      this.epochOf[v] = this.epoch; this.state[v] = 0; this.hasValue[v] = 0;
      this.value[3 * v] = 0; this.value[3 * v + 1] = 0; this.value[3 * v + 2] = 0;
    }
  }
  plain(v) {
    this.motion.position(this.patch.global[v], this.own, 0);
    this.x = this.own[0]; this.y = this.own[1]; this.z = this.own[2];
  }
  position(v) {
    // A vertex without glides is its plain trajectory: nothing it depends on can be in progress,
    // so skipping the memo gives what MotionAt gives.
    if (!this.anchors || this.glides[v] === 0) return this.plain(v);
    this.memo(v);
    const val = this.value;
    if (this.state[v] === 2) { this.x = val[3 * v]; this.y = val[3 * v + 1]; this.z = val[3 * v + 2]; return; }
    if (this.state[v] === 1 || this.depth >= MAX_GLIDE_DEPTH) {
      this.cycle = true;
      if (this.hasValue[v]) { this.x = val[3 * v]; this.y = val[3 * v + 1]; this.z = val[3 * v + 2]; return; }
      return this.plain(v);
    }
    if (this.depth > 0) return this.resolve(v);
    for (let pass = 0; ; ++pass) {
      this.cycle = false;
      this.touchedCount = 0;
      this.resolve(v);
      if (!this.cycle || pass + 1 === CYCLE_PASSES) return;
      for (let k = 0; k < this.touchedCount; ++k) { const u = this.touched[k]; this.memo(u); this.state[u] = 0; }
    }
  }
  resolve(v) {
    this.memo(v);
    this.state[v] = 1;
    this.touched[this.touchedCount++] = v;
    ++this.depth;
    this.evaluate(v);
    --this.depth;
    this.memo(v);
    this.state[v] = 2;
    this.value[3 * v] = this.x; this.value[3 * v + 1] = this.y; this.value[3 * v + 2] = this.z;
    this.hasValue[v] = 1;
  }
  /// The point of anchor a (a sum of weight * position, from zero) into this.x/y/z.
  anchorPoint(a) {
    const A = this.anchors;
    let x = 0, y = 0, z = 0;
    for (let k = A.first[a], e = A.first[a] + A.termCount[a]; k < e; ++k) {
      const w = A.termWeight[k];
      this.position(A.termVertex[k]);
      x = x + w * this.x; y = y + w * this.y; z = z + w * this.z;
    }
    this.x = x; this.y = y; this.z = z;
  }
  evaluate(v) {
    this.plain(v);
    const A = this.anchors, t = this.motion.t;
    const ins = A.insertion[v], out = A.removal[v];
    if (ins >= 0 && t < A.begin[ins]) return this.anchorPoint(ins);
    if (out >= 0 && t >= A.end[out]) return this.anchorPoint(out);
    let px = this.x, py = this.y, pz = this.z;
    if (ins >= 0 && t < A.end[ins]) {
      const onOwn = smoothstep((t - A.begin[ins]) / (A.end[ins] - A.begin[ins]));
      this.anchorPoint(ins);
      const a = 1 - onOwn;
      px = px + a * (this.x - px); py = py + a * (this.y - py); pz = pz + a * (this.z - pz);
    }
    if (out >= 0 && A.end[out] > A.begin[out]) {
      let onSurface = 0;
      if (t > A.begin[out]) onSurface = smoothstep((t - A.begin[out]) / (A.end[out] - A.begin[out]));
      if (onSurface > 0) {
        this.anchorPoint(out);
        px = px + onSurface * (this.x - px); py = py + onSurface * (this.y - py); pz = pz + onSurface * (this.z - pz);
      }
    }
    this.x = px; this.y = py; this.z = pz;
  }
}

/// triangle_quality (transform_context.cpp) of the triangle (a, b, c) of flat positions P.
function triangleQuality(P, a, b, c) {
  a *= 3; b *= 3; c *= 3;
  const ux = P[b] - P[a], uy = P[b + 1] - P[a + 1], uz = P[b + 2] - P[a + 2];
  const wx = P[c] - P[a], wy = P[c + 1] - P[a + 1], wz = P[c + 2] - P[a + 2];
  const cx = uy * wz - uz * wy, cy = uz * wx - ux * wz, cz = ux * wy - uy * wx;
  const area2 = Math.sqrt((cx * cx + cy * cy) + cz * cz);
  const vx = P[c] - P[b], vy = P[c + 1] - P[b + 1], vz = P[c + 2] - P[b + 2];
  const rx = P[a] - P[c], ry = P[a + 1] - P[c + 1], rz = P[a + 2] - P[c + 2];
  const perimeter = Math.sqrt((ux * ux + uy * uy) + uz * uz) + Math.sqrt((vx * vx + vy * vy) + vz * vz) +
                    Math.sqrt((rx * rx + ry * ry) + rz * rz);
  if (perimeter <= 0) return 0;
  return area2 * 0.5 / (perimeter * perimeter) * QUALITY_SCALE;
}

/// FrameBuilder for one patch: the connectivity at t (the log replayed), positions, and the
/// per-frame SecondPassEdgeSwap on a copy.
class PatchFrames {
  constructor(morph, patch, motion) {
    const n = patch.global.length, log = patch.log;
    this.morph = morph;
    this.patch = patch;
    let alive = patch.sourceFaces.length / 3, most = alive;
    for (let i = 0; i < log.count; ++i) {
      alive += log.addedStart[i + 1] - log.addedStart[i] - (log.removedStart[i + 1] - log.removedStart[i]);
      most = Math.max(most, alive);
    }
    this.maxFaces = most;
    this.initial = Triangulation.fromFaces(n, patch.sourceFaces, most + 8);
    this.replay = new Triangulation(n, most + 8);
    this.replay.copyFrom(this.initial);
    this.frame = new Triangulation(n, most + 8);
    this.applied = 0;
    this.motion = new PatchMotion(patch, motion);
    this.positions = new Float64Array(3 * n);
    this.quality = new Float64Array(most + 8);
    this.stack = new Int32Array(2 * 4 * 80);  // (a drain pushes at most 4 edges per attempt)
    this.k = { x: 0, p: 0, y: 0, q: 0, tri: 0, other: 0 };
    this.swaps = 0;
  }

  /// connectivity_at(t): every operation stamped <= t applied.
  advance(t) {
    const log = this.patch.log;
    let end = this.applied;
    // (upper_bound: the first operation stamped > t)
    let lo = 0, hi = log.count;
    while (lo < hi) { const mid = (lo + hi) >> 1; if (t < log.time[mid]) hi = mid; else lo = mid + 1; }
    end = lo;
    if (end < this.applied) { this.replay.copyFrom(this.initial); this.applied = 0; }
    for (; this.applied < end; ++this.applied) {
      const i = this.applied;
      this.replay.replace(log.removed, log.removedStart[i], log.removedStart[i + 1], log.added, log.addedStart[i], log.addedStart[i + 1]);
    }
  }

  /// FrameBuilder::frame_at without the output ordering: this.frame and this.positions.
  build(t, secondPass) {
    this.advance(t);
    const fr = this.frame;
    fr.copyFrom(this.replay);
    const m = this.motion, P = this.positions, vt = fr.vt;
    m.reset();
    for (let v = 0; v < vt.length; ++v)
      if (vt[v] >= 0) { m.position(v); P[3 * v] = m.x; P[3 * v + 1] = m.y; P[3 * v + 2] = m.z; }
    this.swaps = secondPass ? this.secondPass(t) : 0;
  }

  /// second_pass_edge_swap on this.frame at t.
  secondPass(t) {
    const fr = this.frame, P = this.positions, Q = this.quality, V = fr.V, N = fr.N;
    const capacity = fr.size, patch = this.patch, nv = patch.global.length;
    for (let tri = 0; tri < capacity; ++tri)
      Q[tri] = fr.alive[tri] ? triangleQuality(P, V[3 * tri], V[3 * tri + 1], V[3 * tri + 2]) : 1;
    const stack = this.stack, k = this.k;
    let top = 0, swaps = 0;
    const edges = patch.protectedEdges;
    const d = patch.domain;
    const attempt = (e) => {
      quad(fr, e, k);
      if (k.other < 0 || min(Q[k.tri], Q[k.other]) >= NARROW) return;
      // is_flip_ok, then is_free_edge (C++ asks them the other way round; both are pure, and
      // the table lookup is a cache miss that most candidates need not pay).
      if (!(orient(d, k.x, k.p, k.y) > 0 && orient(d, k.x, k.y, k.q) > 0)) return;
      if (!(edges.get(k.p, k.q) <= t)) return;
      const before = min(triangleQuality(P, k.x, k.p, k.q), triangleQuality(P, k.q, k.p, k.y));
      const after = min(triangleQuality(P, k.x, k.p, k.y), triangleQuality(P, k.x, k.y, k.q));
      if (!(after > before * (1 + 1e-9) + 1e-15)) return;  // flip_improves
      const { x, p, y, q } = k;
      fr.flip(k.tri, k.other, x, p, y, q);
      Q[k.other] = triangleQuality(P, x, p, y);
      Q[k.tri] = triangleQuality(P, x, y, q);
      ++swaps;
      // The four sides, tried again last first: (x, p), (p, y), (y, q), (q, x).
      stack[top++] = q; stack[top++] = x; stack[top++] = y; stack[top++] = q;
      stack[top++] = p; stack[top++] = y; stack[top++] = x; stack[top++] = p;
    };
    const drain = (budget) => {
      for (let attempts = 0; top > 0 && attempts < budget; ++attempts) {
        const q = stack[--top], p = stack[--top];
        const e = fr.findEdge(p, q);
        if (e >= 0) attempt(e);
      }
      top = 0;
    };
    for (let tri = 0; tri < capacity; ++tri)
      for (let i = 0; i < 3; ++i) {
        if (!fr.alive[tri]) break;
        const nb = N[3 * tri + i];
        if (nb > tri && min(Q[tri], Q[nb]) < NARROW) attempt(3 * tri + i);
        if (top > 0) drain(64);
      }
    return swaps;
  }
}

/// The morph at time t: the frame `metamorph extract --at t` writes (SurfaceFrameBuilder), as
/// flat arrays in its vertex order, plus float copies for display.
export class MorphPlayer {
  constructor(morph) {
    this.morph = morph;
    this.motion = new Motion(morph);
    this.patches = morph.patches.map((p) => new PatchFrames(morph, p, this.motion));
    let maxFaces = 0;
    for (const p of this.patches) maxFaces += p.maxFaces;
    let maxVertices = morph.vertexCount;
    for (const end of [morph.sourceMesh, morph.targetMesh])
      if (end) { maxVertices = Math.max(maxVertices, end.positions.length / 3); maxFaces = Math.max(maxFaces, end.faces.length / 3); }
    this.framePositions = new Float64Array(3 * maxVertices);  // the exact frame
    this.frameFaces = new Int32Array(3 * maxFaces);
    this.positions = new Float32Array(3 * maxVertices);  // for display
    this.index = new Uint32Array(3 * maxFaces);
    this.present = new Uint8Array(morph.vertexCount);
    this.globalPositions = new Float64Array(3 * morph.vertexCount);
    this.indexOf = new Int32Array(morph.vertexCount);
    this.order = new Int32Array(morph.vertexCount);
    this.vertices = 0;
    this.faces = 0;
    this.swaps = 0;
    this.box = { min: [0, 0, 0], max: [0, 0, 0] };
  }

  /// {positions, faces} of the current frame (copies, flat; faces index positions).
  mesh() {
    return { positions: Array.from(this.framePositions.subarray(0, 3 * this.vertices)),
             faces: Array.from(this.frameFaces.subarray(0, 3 * this.faces)) };
  }

  /// The frame at t as {positions, faces} (typed copies).
  frameAt(t) {
    this.update(t);
    return { positions: this.framePositions.slice(0, 3 * this.vertices), faces: this.frameFaces.slice(0, 3 * this.faces) };
  }

  /// Builds the frame at t; returns the counts (the connectivity may change with every t: the
  /// second pass runs per frame).
  update(t) {
    if (!(t >= 0 && t <= 1)) throw new Error('frame time must lie in [0, 1]');
    const m = this.morph;
    const end = t === 0 ? m.sourceMesh : t === 1 ? m.targetMesh : null;
    if (end) this.copyEnd(end);
    else this.assemble(t);
    this.toDisplay();
    return { vertices: this.vertices, faces: this.faces, changed: true, swaps: this.swaps };
  }

  copyEnd(end) {  // the input mesh itself, as SurfaceFrameBuilder returns it
    this.framePositions.set(end.positions);
    this.frameFaces.set(end.faces);
    this.vertices = end.positions.length / 3;
    this.faces = end.faces.length / 3;
    this.swaps = 0;
  }

  /// SurfaceFrameBuilder::frame_at (and FrameBuilder's output order for one patch).
  assemble(t) {
    const m = this.morph, single = this.patches.length === 1;
    this.motion.reset(t);
    const present = this.present, G = this.globalPositions;
    present.fill(0);
    let swaps = 0;
    for (const pf of this.patches) {
      pf.build(t, m.secondPass);
      swaps += pf.swaps;
      const global = pf.patch.global, vt = pf.frame.vt, P = pf.positions;
      for (let v = 0; v < vt.length; ++v) {
        if (vt[v] < 0) continue;
        const g = single ? v : global[v];
        present[g] = 1;
        G[3 * g] = P[3 * v]; G[3 * g + 1] = P[3 * v + 1]; G[3 * g + 2] = P[3 * v + 2];
      }
    }
    this.swaps = swaps;
    let count = 0;
    const order = this.order;
    for (let g = 0; g < present.length; ++g) if (present[g]) order[count++] = g;
    if (t === 1) {
      const rank = single ? this.patches[0].patch.targetIndex : m.targetIndex;
      const ids = Array.from(order.subarray(0, count)).sort((a, b) => rank[a] - rank[b]);
      order.set(ids);
    }
    const indexOf = this.indexOf, out = this.framePositions;
    for (let i = 0; i < count; ++i) {
      const g = order[i];
      indexOf[g] = i;
      out[3 * i] = G[3 * g]; out[3 * i + 1] = G[3 * g + 1]; out[3 * i + 2] = G[3 * g + 2];
    }
    this.vertices = count;
    let faces = 0;
    const F = this.frameFaces;
    for (const pf of this.patches) {
      const fr = pf.frame, global = pf.patch.global, V = fr.V;
      for (let tri = 0; tri < fr.size; ++tri) {
        if (!fr.alive[tri]) continue;
        for (let j = 0; j < 3; ++j) F[3 * faces + j] = indexOf[single ? V[3 * tri + j] : global[V[3 * tri + j]]];
        ++faces;
      }
    }
    this.faces = faces;
  }

  toDisplay() {
    const n = 3 * this.vertices, P = this.framePositions, D = this.positions;
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < n; i += 3)
      for (let k = 0; k < 3; ++k) {
        const x = P[i + k];
        D[i + k] = x;
        if (x < lo[k]) lo[k] = x;
        if (x > hi[k]) hi[k] = x;
      }
    this.index.set(this.frameFaces.subarray(0, 3 * this.faces));
    this.box = { min: lo, max: hi };
  }
}
