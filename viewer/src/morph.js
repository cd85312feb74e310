// Reading a .morph file (docs/morph-file.md) and replaying it at any time t: the connectivity by
// the operation log, the positions by the interpolation and the geomorph glides. This mirrors
// src/frames/{morph_file,frame_builder,geomorph}.cpp for display; the files metamorph writes
// (and `metamorph extract`) are the exact reference. The per-frame second pass is not replayed.

const KINDS = ['vro', 'vso', 'eso_refine', 'eso_vro', 'eso_first_pass'];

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
  for (let p = 0; p < patchCount; ++p) {
    const nv = c.u32();
    const patch = { global: new Int32Array(nv), domain: new Float64Array(nv * 2) };
    for (let v = 0; v < nv; ++v) {
      patch.global[v] = c.i32();
      patch.domain[2 * v] = c.f64();
      patch.domain[2 * v + 1] = c.f64();
      c.i32(); c.i32();
    }
    c.i32(); c.i32(); c.i32();
    patch.sourceFaces = c.faces();
    for (let e = c.u32(); e > 0; --e) { c.i32(); c.i32(); c.f64(); }
    for (let e = c.u32(); e > 0; --e) { c.i32(); c.i32(); c.f64(); }
    const ops = c.u32();
    patch.ops = [];
    for (let i = 0; i < ops; ++i) {
      const time = c.f64(), kind = KINDS[c.u8()], vertex = c.i32();
      const removed = new Int32Array(c.u32());
      for (let k = 0; k < removed.length; ++k) removed[k] = c.i32();
      patch.ops.push({ time, kind, vertex, removed, added: c.faces() });
    }
    morph.patches.push(patch);
  }
  for (const patch of morph.patches) computeAnchors(morph, patch);
  return morph;
}

/// The triangulation of one patch as flat arrays with the C++ id allocation (LIFO free list),
/// so the triangle ids the log names are the ids here.
class Replay {
  constructor(patch) {
    this.patch = patch;
    this.reset();
  }
  reset() {
    const f = this.patch.sourceFaces;
    this.tris = Array.from(f);
    this.alive = new Array(f.length / 3).fill(1);
    this.free = [];
    this.applied = 0;
  }
  apply(op) {
    for (const t of op.removed) { this.alive[t] = 0; this.free.push(t); }
    for (let k = 0; k < op.added.length; k += 3) {
      let t;
      if (this.free.length) t = this.free.pop();
      else { t = this.alive.length; this.alive.push(0); }
      this.alive[t] = 1;
      this.tris[3 * t] = op.added[k]; this.tris[3 * t + 1] = op.added[k + 1]; this.tris[3 * t + 2] = op.added[k + 2];
    }
  }
  triangle(t) { return [this.tris[3 * t], this.tris[3 * t + 1], this.tris[3 * t + 2]]; }
  /// Applies every operation stamped <= t (replaying from the start when t went back).
  advance(t) {
    const ops = this.patch.ops;
    if (this.applied > 0 && ops[this.applied - 1].time > t) this.reset();
    while (this.applied < ops.length && ops[this.applied].time <= t) this.apply(ops[this.applied++]);
  }
}

function orient(ax, ay, bx, by, cx, cy) { return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax); }

function barycentric(d, f, px, py) {
  const ax = d[2 * f[0]], ay = d[2 * f[0] + 1], bx = d[2 * f[1]], by = d[2 * f[1] + 1];
  const cx = d[2 * f[2]], cy = d[2 * f[2] + 1];
  const w = [Math.max(0, orient(px, py, bx, by, cx, cy)), Math.max(0, orient(ax, ay, px, py, cx, cy)),
             Math.max(0, orient(ax, ay, bx, by, px, py))];
  const s = w[0] + w[1] + w[2];
  return s > 0 ? w.map((x) => x / s) : [1 / 3, 1 / 3, 1 / 3];
}

function holding(d, faces, px, py) {
  for (const f of faces) {
    const ax = d[2 * f[0]], ay = d[2 * f[0] + 1], bx = d[2 * f[1]], by = d[2 * f[1] + 1];
    const cx = d[2 * f[2]], cy = d[2 * f[2] + 1];
    const eps = -1e-15;
    if (orient(ax, ay, bx, by, px, py) >= eps && orient(bx, by, cx, cy, px, py) >= eps &&
        orient(cx, cy, ax, ay, px, py) >= eps) return f;
  }
  return null;
}

function crossing(d, p, q, x, y) {
  const d1x = d[2 * q] - d[2 * p], d1y = d[2 * q + 1] - d[2 * p + 1];
  const d2x = d[2 * y] - d[2 * x], d2y = d[2 * y + 1] - d[2 * x + 1];
  const pxx = d[2 * x] - d[2 * p], pxy = d[2 * x + 1] - d[2 * p + 1];
  const den = d1x * d2y - d1y * d2x;
  if (den === 0) return null;
  const u = (pxx * d2y - pxy * d2x) / den, w = (pxx * d1y - pxy * d1x) / den;
  return u > 0 && u < 1 && w > 0 && w < 1 ? [u, w] : null;
}

/// The geomorph anchors (src/frames/geomorph.cpp): where each inserted vertex starts and where
/// each removed one ends, as affine combinations of patch vertices.
function computeAnchors(morph, patch) {
  patch.insertion = new Map();
  patch.removal = new Map();
  if (!morph.geomorph) return;
  const d = patch.domain, w = morph.window;
  const replay = new Replay(patch);
  for (const op of patch.ops) {
    const v = op.vertex;
    let star = null;
    if (op.kind === 'vso' || op.kind === 'vro') star = Array.from(op.removed, (t) => replay.triangle(t));
    if (op.kind === 'vso') {
      const f = holding(d, star, d[2 * v], d[2 * v + 1]);
      if (f) {
        const b = barycentric(d, f, d[2 * v], d[2 * v + 1]);
        patch.insertion.set(v, { begin: op.time, end: Math.min(1, op.time + w), terms: f.map((u, k) => [u, b[k]]) });
      }
    }
    replay.apply(op);
    if (op.kind !== 'vro') continue;
    const hole = [];
    for (let k = 0; k < op.added.length; k += 3) hole.push([op.added[k], op.added[k + 1], op.added[k + 2]]);
    const f = holding(d, hole, d[2 * v], d[2 * v + 1]);
    if (!f) continue;
    const b = barycentric(d, f, d[2 * v], d[2 * v + 1]);
    const terms = f.map((u, k) => [u, b[k]]);
    const spokes = [...new Set(star.flat())].filter((u) => u !== v);
    let denominator = 1;
    for (const face of hole) for (let k = 0; k < 3; ++k) {
      const a = face[k], bb = face[(k + 1) % 3];
      if (a > bb) continue;
      for (const r of spokes) {
        if (r === a || r === bb) continue;
        const c = crossing(d, v, r, a, bb);
        if (!c) continue;
        const [u, al] = c;
        terms.push([a, (1 - u) * (1 - al)], [bb, (1 - u) * al], [r, -(1 - u) * u]);
        denominator += (1 - u) * (1 - u);
      }
    }
    for (const t of terms) t[1] /= denominator;
    patch.removal.set(v, { begin: Math.max(0, op.time - w), end: op.time, terms });
  }
}

function slerpIdentity(q, t) {
  // slerp(identity, q, t) for a unit quaternion q = [w, x, y, z] (shortest arc).
  let [w, x, y, z] = q;
  if (w < 0) { w = -w; x = -x; y = -y; z = -z; }
  const angle = Math.acos(Math.min(1, w));
  if (angle < 1e-12) return [1, 0, 0, 0];
  const s = Math.sin(t * angle) / Math.sin(angle);
  return [Math.cos(t * angle), x * s, y * s, z * s];
}

function rotate(q, v) {
  const [w, x, y, z] = q;
  const [vx, vy, vz] = v;
  const tx = 2 * (y * vz - z * vy), ty = 2 * (z * vx - x * vz), tz = 2 * (x * vy - y * vx);
  return [vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz), vz + w * tz + (x * ty - y * tx)];
}

/// Flat arrays of one patch's anchors (no per-frame allocation): for local vertex v,
/// insBegin/insEnd (NaN: none) and terms insFirst[v] .. insFirst[v + 1] in insVertex/insWeight;
/// the same for removals.
function flattenAnchors(patch) {
  const n = patch.global.length;
  const flat = (map) => {
    const begin = new Float64Array(n).fill(NaN), end = new Float64Array(n).fill(NaN);
    const first = new Int32Array(n + 1);
    let count = 0;
    for (let v = 0; v < n; ++v) { first[v] = count; const a = map.get(v); if (a) count += a.terms.length; }
    first[n] = count;
    const vertex = new Int32Array(count), weight = new Float64Array(count);
    for (let v = 0; v < n; ++v) {
      const a = map.get(v);
      if (!a) continue;
      begin[v] = a.begin; end[v] = a.end;
      a.terms.forEach(([u, w], k) => { vertex[first[v] + k] = u; weight[first[v] + k] = w; });
    }
    return { begin, end, first, vertex, weight };
  };
  patch.ins = flat(patch.insertion);
  patch.rem = flat(patch.removal);
}

/// The morph at time t: positions of every global vertex and the faces of every patch.
export class MorphPlayer {
  constructor(morph) {
    this.morph = morph;
    this.replays = morph.patches.map((p) => new Replay(p));
    this.positions = new Float32Array(morph.vertexCount * 3);
    let maxFaces = 0;
    for (const p of morph.patches) {
      let alive = p.sourceFaces.length / 3, most = alive;
      for (const op of p.ops) { alive += op.added.length / 3 - op.removed.length; most = Math.max(most, alive); }
      maxFaces += most;
      if (!p.ins) flattenAnchors(p);
      p.memo = new Float64Array(3 * p.global.length);
      p.stamp = new Int32Array(p.global.length);  // == this.epoch: memo valid (-epoch: in progress)
    }
    this.index = new Uint32Array(maxFaces * 3);
    this.present = new Uint8Array(morph.vertexCount);
    this.epoch = 0;
    this.faces = 0;
    this.vertices = 0;
    this.box = { min: [0, 0, 0], max: [0, 0, 0] };
    this.own3 = new Float64Array(3);
  }

  /// The plain trajectory of global vertex g into out[0..2].
  own(g, t, out) {
    const m = this.morph, s = m.source, e = m.target;
    if (t <= 0 || t >= 1 || m.interpolation === 0) {
      const a = t <= 0 ? 0 : t >= 1 ? 1 : t;
      for (let k = 0; k < 3; ++k) out[k] = (1 - a) * s[3 * g + k] + a * e[3 * g + k];
      return;
    }
    const ps = m.sourcePlacement, pt = m.targetPlacement;
    const back = this.back;
    const tgt = rotate(back, [0, 1, 2].map((k) => (e[3 * g + k] - pt.center[k]) / pt.size));
    const size = this.size;
    const shape = [0, 1, 2].map((k) => (1 - t) * (s[3 * g + k] - ps.center[k]) / ps.size + t * tgt[k]);
    const turned = rotate(this.turn, shape);
    for (let k = 0; k < 3; ++k) out[k] = (1 - t) * ps.center[k] + t * pt.center[k] + size * turned[k];
  }

  /// Position of local vertex v of patch p at t, with glides, memoized for this update.
  position(p, v, t, depth) {
    const patch = this.morph.patches[p], memo = patch.memo, stamp = patch.stamp;
    if (stamp[v] === this.epoch) return memo.subarray(3 * v, 3 * v + 3);
    const out = memo.subarray(3 * v, 3 * v + 3);
    this.own(patch.global[v], t, out);
    if (stamp[v] === -this.epoch || depth > 64) return out;  // a cycle: the plain trajectory
    stamp[v] = -this.epoch;
    const smooth = (x) => { x = Math.min(1, Math.max(0, x)); return x * x * (3 - 2 * x); };
    const point = (a) => {
      let x = 0, y = 0, z = 0;
      for (let k = a.first[v]; k < a.first[v + 1]; ++k) {
        const q = this.position(p, a.vertex[k], t, depth + 1), w = a.weight[k];
        x += w * q[0]; y += w * q[1]; z += w * q[2];
      }
      return [x, y, z];
    };
    const ins = patch.ins, rem = patch.rem;
    const ib = ins.begin[v], ie = ins.end[v], rb = rem.begin[v], re = rem.end[v];
    let px = out[0], py = out[1], pz = out[2];
    if (ib === ib && t < ib) [px, py, pz] = point(ins);
    else if (rb === rb && t >= re) [px, py, pz] = point(rem);
    else {
      if (ib === ib && t < ie) {
        const a = 1 - smooth((t - ib) / (ie - ib)), q = point(ins);
        px += a * (q[0] - px); py += a * (q[1] - py); pz += a * (q[2] - pz);
      }
      if (rb === rb && re > rb && t > rb) {
        const b = smooth((t - rb) / (re - rb)), q = point(rem);
        px += b * (q[0] - px); py += b * (q[1] - py); pz += b * (q[2] - pz);
      }
    }
    out[0] = px; out[1] = py; out[2] = pz;
    stamp[v] = this.epoch;
    return out;
  }

  /// Fills this.positions (and this.index when the connectivity changed) for time t; returns
  /// the counts and whether the faces changed.
  update(t) {
    const m = this.morph;
    this.turn = slerpIdentity(m.rotation, t);
    this.back = [m.rotation[0], -m.rotation[1], -m.rotation[2], -m.rotation[3]];
    this.size = Math.pow(m.sourcePlacement.size, 1 - t) * Math.pow(m.targetPlacement.size, t);
    let changed = this.lastT === undefined;
    for (const replay of this.replays) {
      const before = replay.applied;
      replay.advance(t);
      if (replay.applied !== before) changed = true;
    }
    this.lastT = t;
    if (changed) {
      this.present.fill(0);
      let faces = 0;
      for (let p = 0; p < m.patches.length; ++p) {
        const replay = this.replays[p], patch = m.patches[p];
        const tris = replay.tris, alive = replay.alive, n = tris.length / 3;
        for (let k = 0; k < n; ++k) {
          if (!alive[k]) continue;
          for (let j = 0; j < 3; ++j) {
            const g = patch.global[tris[3 * k + j]];
            this.index[3 * faces + j] = g;
            this.present[g] = 1;
          }
          ++faces;
        }
      }
      this.faces = faces;
    }
    this.epoch += 1;
    const done = new Uint8Array(m.vertexCount);
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    let vertices = 0;
    const glides = m.geomorph;
    for (let p = 0; p < m.patches.length; ++p) {
      const patch = m.patches[p], ins = patch.ins, rem = patch.rem;
      for (let v = 0; v < patch.global.length; ++v) {
        const g = patch.global[v];
        if (!this.present[g] || done[g]) continue;
        done[g] = 1;
        ++vertices;
        let q;
        if (glides && (ins.begin[v] === ins.begin[v] || rem.begin[v] === rem.begin[v])) q = this.position(p, v, t, 0);
        else { this.own(g, t, this.own3); q = this.own3; }
        for (let k = 0; k < 3; ++k) {
          this.positions[3 * g + k] = q[k];
          if (q[k] < lo[k]) lo[k] = q[k];
          if (q[k] > hi[k]) hi[k] = q[k];
        }
      }
    }
    this.vertices = vertices;
    this.box = { min: lo, max: hi };
    return { vertices, faces: this.faces, changed };
  }
}
