// Triangulation (src/transform/triangulation.cpp) for replaying the operation log and the
// per-frame second pass: the same flat arrays, the same LIFO triangle ids and vertex incidences,
// so a replay makes the triangle ids the log names and find_edge finds the same side of an edge.

/// Triangulation (src/transform/triangulation.cpp) in flat typed arrays: per triangle its
/// vertices V[3t..3t+2] counter-clockwise and neighbours N[3t + i] across edge (v[i+1], v[i+2]),
/// -1 on the boundary; the same LIFO id allocation and vertex incidences, so a replay makes the
/// same ids and find_edge finds the same side of an edge.
export class Triangulation {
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
export function quad(tr, e, out) {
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
