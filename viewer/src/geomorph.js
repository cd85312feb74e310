// The geomorphs of src/frames/geomorph.cpp: the glide anchors (the Geomorph constructor, one
// replay of the log) and MotionAt (positions with the glides, memoized per frame, glide cycles
// solved by the same repeated passes).

import { orient, atLeast0, clamp01, min } from './exact.js';
import { Triangulation } from './triangulation.js';

const KIND_VRO = 0, KIND_VSO = 1;
const MAX_GLIDE_DEPTH = 512;     // geomorph.cpp kMaxGlideDepth
const CYCLE_PASSES = 8;          // geomorph.cpp kCyclePasses

// The 2D geometry of the anchors (frames/geomorph.cpp), on the flat domain array d.
/// Index into the flat `faces` of the first face whose closed triangle holds vertex p, or -1.
function faceHolding(d, faces, p) {
  for (let f = 0; f < faces.length; f += 3) {
    const a = faces[f], b = faces[f + 1], c = faces[f + 2];
    if (orient(d, a, b, p) >= 0 && orient(d, b, c, p) >= 0 && orient(d, c, a, p) >= 0) return f;
  }
  return -1;
}
/// barycentric_weights of vertex p in (a, b, c): clamped to be non-negative, summing to 1.
function barycentricWeights(d, a, b, c, p) {
  const area = (u, v, w) => (d[2 * v] - d[2 * u]) * (d[2 * w + 1] - d[2 * u + 1]) - (d[2 * v + 1] - d[2 * u + 1]) * (d[2 * w] - d[2 * u]);
  const w = [atLeast0(area(p, b, c)), atLeast0(area(a, p, c)), atLeast0(area(a, b, p))];
  const sum = w[0] + w[1] + w[2];
  if (!(sum > 0)) return [1 / 3, 1 / 3, 1 / 3];
  return [w[0] / sum, w[1] / sum, w[2] / sum];
}
/// segments_cross_properly for segments (a, b) and (c, e).
function crossProperly(d, a, b, c, e) {
  const o1 = orient(d, a, b, c), o2 = orient(d, a, b, e);
  if (o1 === 0 || o2 === 0 || o1 === o2) return false;
  const o3 = orient(d, c, e, a), o4 = orient(d, c, e, b);
  return o3 !== 0 && o4 !== 0 && o3 !== o4;
}
/// segment_crossing: the parameters along p -> q and x -> y of the crossing, clamped to [0, 1].
function segmentCrossing(d, p, q, x, y) {
  const d1x = d[2 * q] - d[2 * p], d1y = d[2 * q + 1] - d[2 * p + 1];
  const d2x = d[2 * y] - d[2 * x], d2y = d[2 * y + 1] - d[2 * x + 1];
  const pxx = d[2 * x] - d[2 * p], pxy = d[2 * x + 1] - d[2 * p + 1];
  const den = d1x * d2y - d1y * d2x;
  if (den === 0) return [0.5, 0.5];
  return [clamp01((pxx * d2y - pxy * d2x) / den), clamp01((pxx * d1y - pxy * d1x) / den)];
}

/// Glide anchors of one patch (the Geomorph constructor): per local vertex an insertion and a
/// removal anchor (begin, end, terms), in flat arrays. Null when there is none at all.
export function computeAnchors(patch, window, overlayRemoved = null) {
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
  const addBarycentric = (faces, f, p) => {
    const w = barycentricWeights(d, faces[f], faces[f + 1], faces[f + 2], p);
    for (let k = 0; k < 3; ++k) if (w[k] !== 0) addTerm(faces[f + k], w[k]);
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
      const f = faceHolding(d, host, p);
      if (f >= 0) {
        addAnchor(insertion, v, log.time[i], min(1, log.time[i] + window));
        addBarycentric(host, f, p);
      }
    }
    replay.replace(log.removed, log.removedStart[i], log.removedStart[i + 1], log.added, log.addedStart[i], log.addedStart[i + 1]);
    if (kind !== KIND_VRO) continue;
    const hole = log.added.subarray(3 * log.addedStart[i], 3 * log.addedStart[i + 1]);
    const f = faceHolding(d, hole, p);
    if (f < 0) continue;
    if (overlayRemoved && overlayRemoved[v]) {  // an overlay glide moves the surface instead
      addAnchor(removal, v, log.time[i], log.time[i]);
      addBarycentric(hole, f, p);
      continue;
    }
    addAnchor(removal, v, atLeast0(log.time[i] - window), log.time[i]);
    addBarycentric(hole, f, p);
    // The least-squares terms of spoke_crossings: the spokes in order of first appearance in the
    // star, each hole edge once.
    let denominator = 1;
    const spokes = [];
    for (const k of host) if (k !== v && !spokes.includes(k)) spokes.push(k);
    for (let h = 0; h < hole.length; h += 3)
      for (let k = 0; k < 3; ++k) {
        const a = hole[h + k], b = hole[h + (k + 1) % 3];
        if (a > b) continue;
        for (const r of spokes) {
          if (r === a || r === b || !crossProperly(d, v, r, a, b)) continue;
          const [u, cw] = segmentCrossing(d, v, r, a, b);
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

function smoothstep(x) {
  x = clamp01(x);
  return x * x * (3 - 2 * x);
}

/// MotionAt for one patch: positions of local vertices at one t with the glides, memoized, with
/// the C++ handling of glide cycles (repeated passes from the previous pass's values). Results
/// come back in this.x, this.y, this.z.
export class PatchMotion {
  constructor(patch, motion) {
    const n = patch.global.length;
    this.patch = patch;
    this.anchors = patch.anchors;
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
    // A vertex whose glides are not under way at t is its plain trajectory: it depends on no
    // other vertex, so skipping the memo gives what MotionAt gives (but at the depth limit, where
    // MotionAt flags a cycle and makes more passes).
    if (!this.anchors || (this.depth < MAX_GLIDE_DEPTH && !this.gliding(v))) return this.plain(v);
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
  /// Whether evaluate(v) at this t uses an anchor (it is the plain trajectory otherwise).
  gliding(v) {
    const A = this.anchors, t = this.motion.t, ins = A.insertion[v], out = A.removal[v];
    if (ins >= 0 && t < A.end[ins]) return true;  // (before begin: on the anchor; then the blend)
    return out >= 0 && (t >= A.end[out] || (A.end[out] > A.begin[out] && t > A.begin[out]));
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
