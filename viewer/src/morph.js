// Rebuilding the frame of a .morph file at any time t exactly as `metamorph extract --at t` does:
// the same vertices in the same order, the same triangles. The modules port the C++ frame path
// line by line, in the same operation order, so that doubles round the same way:
//   exact.js          core/predicates.h (exact orient2d), std::min / max / clamp
//   libm.js           sin, acos, pow rounded correctly (glibc's are, but for ~1 argument in 1000)
//   triangulation.js  src/transform/triangulation.cpp (replace, find_edge, quad, flip)
//   motion.js         src/transform/morph_problem.h (motion_frame, position_at: Eigen's order)
//   geomorph.js       src/frames/geomorph.cpp (the glide anchors, MotionAt)
//   morph_file.js     src/frames/morph_file.cpp (the reader)
//   morph.js          src/frames/second_pass_edge_swap.cpp, transform_context.cpp
//                     (triangle_quality), overlay_swap.cpp and frame_builder.cpp (FrameBuilder,
//                     SurfaceFrameBuilder)
// So the frames are bit-identical to the files' but where glibc's sin / acos / pow are not
// correctly rounded (the rigid slerp, the normalized size): then by an ulp (docs/viewer.md).

import { orient, min, max, clamp01 } from './exact.js';
import { Triangulation, quad } from './triangulation.js';
import { Motion } from './motion.js';
import { PatchMotion } from './geomorph.js';
export { parseMorph, parseMorphImage, morphImage } from './morph_file.js';

const NARROW = 0.35;             // second_pass_edge_swap.cpp kNarrowAspect
const NARROW_ANGLE = 0.015;      // kNarrowAngle
const PROTECTED_FLATNESS = 0.1;  // second_pass_edge_swap.h kProtectedFlatness
const OVERLAY_FLATNESS = 0.1;    // overlay_swap.h kOverlayFlatness
const OVERLAY_SWAPS_PER_FACE = 4; // overlay_swap.cpp kSwapsPerFace
const QUALITY_SCALE = 36 / Math.sqrt(3);

/// smallest_angle_quality (second_pass_edge_swap.cpp): 1 - cos of the smallest angle.
function smallestAngleQuality(P, a, b, c) {
  a *= 3; b *= 3; c *= 3;
  const abx = P[b] - P[a], aby = P[b + 1] - P[a + 1], abz = P[b + 2] - P[a + 2];
  const bcx = P[c] - P[b], bcy = P[c + 1] - P[b + 1], bcz = P[c + 2] - P[b + 2];
  const cax = P[a] - P[c], cay = P[a + 1] - P[c + 1], caz = P[a + 2] - P[c + 2];
  const lab = Math.sqrt((abx * abx + aby * aby) + abz * abz);
  const lbc = Math.sqrt((bcx * bcx + bcy * bcy) + bcz * bcz);
  const lca = Math.sqrt((cax * cax + cay * cay) + caz * caz);
  if (!(lab > 0 && lbc > 0 && lca > 0)) return 0;
  const atA = -((abx * cax + aby * cay) + abz * caz) / (lab * lca);
  const atB = -((abx * bcx + aby * bcy) + abz * bcz) / (lab * lbc);
  const atC = -((bcx * cax + bcy * cay) + bcz * caz) / (lbc * lca);
  return 1 - max(max(atA, atB), atC);
}

/// is_flat_swap (second_pass_edge_swap.cpp) of diagonal (p, q) to (x, y).
function isFlatSwap(P, x, p, y, q, flatness) {
  x *= 3; p *= 3; y *= 3; q *= 3;
  const ox = P[q] - P[p], oy = P[q + 1] - P[p + 1], oz = P[q + 2] - P[p + 2];
  const nx = P[y] - P[x], ny = P[y + 1] - P[x + 1], nz = P[y + 2] - P[x + 2];
  const cx = oy * nz - oz * ny, cy = oz * nx - ox * nz, cz = ox * ny - oy * nx;
  const dx = P[x] - P[p], dy = P[x + 1] - P[p + 1], dz = P[x + 2] - P[p + 2];
  const height = Math.abs((dx * cx + dy * cy) + dz * cz);
  return height <= flatness * (Math.sqrt((nx * nx + ny * ny) + nz * nz) * Math.sqrt((cx * cx + cy * cy) + cz * cz));
}

/// is_consistent_swap (overlay_swap.cpp): (x, p, y), (x, y, q) face the way (x, p, q), (q, p, y) do.
function isConsistentSwap(P, x, p, y, q) {
  x *= 3; p *= 3; y *= 3; q *= 3;
  const px = P[p] - P[x], py = P[p + 1] - P[x + 1], pz = P[p + 2] - P[x + 2];
  const qx = P[q] - P[x], qy = P[q + 1] - P[x + 1], qz = P[q + 2] - P[x + 2];
  const yx = P[y] - P[x], yy = P[y + 1] - P[x + 1], yz = P[y + 2] - P[x + 2];
  const ux = P[p] - P[q], uy = P[p + 1] - P[q + 1], uz = P[p + 2] - P[q + 2];
  const wx = P[y] - P[q], wy = P[y + 1] - P[q + 1], wz = P[y + 2] - P[q + 2];
  const ax = py * qz - pz * qy, ay = pz * qx - px * qz, az = px * qy - py * qx;
  const bx = uy * wz - uz * wy, by = uz * wx - ux * wz, bz = ux * wy - uy * wx;
  const ox = ax + bx, oy = ay + by, oz = az + bz;
  const n1x = py * yz - pz * yy, n1y = pz * yx - px * yz, n1z = px * yy - py * yx;
  const n2x = yy * qz - yz * qy, n2y = yz * qx - yx * qz, n2z = yx * qy - yy * qx;
  return ((n1x * n2x + n1y * n2y) + n1z * n2z) > 0 && ((n1x * ox + n1y * oy) + n1z * oz) > 0 &&
         ((n2x * ox + n2y * oy) + n2z * oz) > 0;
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
    // Overlay glides (FrameBuilder::frame_at): the triangles they replace (frozen for the second
    // pass, not output), the vertices only they show, their points' positions at t.
    const o = patch.overlays && patch.overlays.count > 0 ? patch.overlays : null;
    this.overlays = o;
    this.frozen = new Uint8Array(most + 8);
    this.shown = new Uint8Array(n);
    this.active = [];
    this.pointValue = new Float64Array(o ? 3 * o.vertex.length : 0);
    this.pointCrossing = new Int32Array(o ? o.vertex.length : 0);
    this.crossings = new Float64Array(o ? 3 * o.vertex.length : 0);
    this.crossingCount = 0;
    this.maxExtraFaces = o ? o.faces.length / 3 : 0;
    // The shown overlay faces by label (>= 0 a vertex, ~k point k of the glides), after the
    // flat swaps (swap_flat_overlay_edges).
    this.overlayFaces = new Int32Array(3 * this.maxExtraFaces);
    this.overlayQuality = new Float64Array(this.maxExtraFaces);
    this.overlayCount = 0;
    this.overlaySwaps = 0;
    this.scratch = new Float64Array(12);
    this.maxExtraVertices = o ? o.vertex.length : 0;
  }

  /// FrameBuilder::active_glides: the glides with begin < t < end, in stamp order.
  activeGlides(t) {
    const o = this.overlays, active = this.active;
    active.length = 0;
    if (!o || !(t > 0 && t < 1)) return;
    let lo = 0, hi = o.count;  // upper_bound: the first glide with end > t
    while (lo < hi) { const mid = (lo + hi) >> 1; if (t < o.end[mid]) hi = mid; else lo = mid + 1; }
    for (let g = lo; g < o.count && o.end[g] - o.longest < t; ++g) if (o.begin[g] < t) active.push(g);
  }

  /// The glides' points at t (from the positions before any is moved), then the vertices among
  /// them moved and the crossings listed.
  placeOverlayPoints(t) {
    const o = this.overlays, P = this.positions, V = this.pointValue;
    for (const g of this.active) {
      let x = (t - o.begin[g]) / (o.end[g] - o.begin[g]);
      x = clamp01(x);
      const l = x * x * (3 - 2 * x);
      for (let k = o.pointStart[g]; k < o.pointStart[g + 1]; ++k) {
        let ax = 0, ay = 0, az = 0, bx = 0, by = 0, bz = 0;
        let j = o.termStart[k];
        for (const e = j + o.oldTerms[k]; j < e; ++j) {
          const w = o.termWeight[j], v = 3 * o.termVertex[j];
          ax = ax + w * P[v]; ay = ay + w * P[v + 1]; az = az + w * P[v + 2];
        }
        for (const e = j + o.newTerms[k]; j < e; ++j) {
          const w = o.termWeight[j], v = 3 * o.termVertex[j];
          bx = bx + w * P[v]; by = by + w * P[v + 1]; bz = bz + w * P[v + 2];
        }
        V[3 * k] = (1 - l) * ax + l * bx; V[3 * k + 1] = (1 - l) * ay + l * by; V[3 * k + 2] = (1 - l) * az + l * bz;
      }
    }
    let crossings = 0;
    const C = this.crossings;
    for (const g of this.active)
      for (let k = o.pointStart[g]; k < o.pointStart[g + 1]; ++k) {
        const v = o.vertex[k];
        if (v >= 0) { P[3 * v] = V[3 * k]; P[3 * v + 1] = V[3 * k + 1]; P[3 * v + 2] = V[3 * k + 2]; continue; }
        this.pointCrossing[k] = crossings;
        C[3 * crossings] = V[3 * k]; C[3 * crossings + 1] = V[3 * k + 1]; C[3 * crossings + 2] = V[3 * k + 2];
        ++crossings;
      }
    this.crossingCount = crossings;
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
    const o = this.overlays;
    if (o) {
      for (const g of this.active) {  // the previous frame's marks
        for (let j = o.oldStart[g]; j < o.oldStart[g + 1]; ++j) this.frozen[o.old[j]] = 0;
        for (let k = o.pointStart[g]; k < o.pointStart[g + 1]; ++k) if (o.vertex[k] >= 0) this.shown[o.vertex[k]] = 0;
      }
      this.activeGlides(t);
      for (const g of this.active) {
        for (let j = o.oldStart[g]; j < o.oldStart[g + 1]; ++j) this.frozen[o.old[j]] = 1;
        for (let k = o.pointStart[g]; k < o.pointStart[g + 1]; ++k) {
          const v = o.vertex[k];
          if (v < 0 || vt[v] >= 0) continue;
          this.shown[v] = 1;
          m.position(v); P[3 * v] = m.x; P[3 * v + 1] = m.y; P[3 * v + 2] = m.z;
        }
      }
    }
    this.swaps = secondPass ? this.secondPass(t) : 0;
    this.crossingCount = 0;
    this.overlayCount = 0;
    this.overlaySwaps = 0;
    if (o && this.active.length > 0) {
      this.placeOverlayPoints(t);
      const F = this.overlayFaces;
      let n = 0;
      for (const g of this.active)
        for (let f = o.faceStart[g]; f < o.faceStart[g + 1]; ++f, ++n)
          for (let j = 0; j < 3; ++j) {
            const label = o.faces[3 * f + j];
            F[3 * n + j] = label >= 0 ? label : ~(o.pointStart[g] + ~label);
          }
      this.overlayCount = n;
      if (secondPass && this.morph.secondPassByAngle && this.morph.overlaySwaps) this.overlaySwaps = this.overlaySwap();
    }
  }

  /// swap_flat_overlay_edges (overlay_swap.cpp) on this.overlayFaces.
  overlaySwap() {
    const n = this.overlayCount;
    if (n < 2) return 0;
    const F = this.overlayFaces, Q = this.overlayQuality, W = this.scratch;
    const P = this.positions, V = this.pointValue, fr = this.frame;
    const shift = this.overlays.vertex.length, span = this.shown.length + shift;
    const key = (a, b) => (a + shift) * span + (b + shift);
    const load = (slot, label) => {
      const S = label >= 0 ? P : V, i = 3 * (label >= 0 ? label : ~label);
      W[3 * slot] = S[i]; W[3 * slot + 1] = S[i + 1]; W[3 * slot + 2] = S[i + 2];
    };
    const faceQuality = (f) => {
      load(0, F[3 * f]); load(1, F[3 * f + 1]); load(2, F[3 * f + 2]);
      return smallestAngleQuality(W, 0, 1, 2);
    };
    const faceOf = new Map();
    const index = (f) => { for (let k = 0; k < 3; ++k) faceOf.set(key(F[3 * f + k], F[3 * f + (k + 1) % 3]), f); };
    const unindex = (f) => { for (let k = 0; k < 3; ++k) faceOf.delete(key(F[3 * f + k], F[3 * f + (k + 1) % 3])); };
    for (let f = 0; f < n; ++f) { index(f); Q[f] = faceQuality(f); }
    let swaps = 0;
    // Edge (a, b) of f = (a, b, x) against g = (b, a, y): to (x, a, y), (x, y, b).
    const attempt = (f, i) => {
      const a = F[3 * f + i], b = F[3 * f + (i + 1) % 3], x = F[3 * f + (i + 2) % 3];
      const g = faceOf.get(key(b, a));
      if (g === undefined) return false;
      const before = min(Q[f], Q[g]);
      if (before >= NARROW_ANGLE) return false;
      const j = F[3 * g] === b ? 0 : F[3 * g + 1] === b ? 1 : 2;
      const y = F[3 * g + (j + 2) % 3];
      if (faceOf.has(key(x, y)) || faceOf.has(key(y, x))) return false;
      load(0, x); load(1, a); load(2, y); load(3, b);
      const after = min(smallestAngleQuality(W, 0, 1, 2), smallestAngleQuality(W, 0, 2, 3));
      if (!(after > before * (1 + 1e-9) + 1e-15)) return false;
      if (!isConsistentSwap(W, 0, 1, 2, 3) || !isFlatSwap(W, 0, 1, 2, 3, OVERLAY_FLATNESS)) return false;
      if (x >= 0 && y >= 0 && fr.findEdge(x, y) >= 0) return false;
      unindex(f); unindex(g);
      F[3 * f] = x; F[3 * f + 1] = a; F[3 * f + 2] = y;
      F[3 * g] = x; F[3 * g + 1] = y; F[3 * g + 2] = b;
      index(f); index(g);
      Q[f] = faceQuality(f); Q[g] = faceQuality(g);
      ++swaps;
      return true;
    };
    for (let f = 0; f < n; ++f) {
      let done = 0;
      for (let i = 0; i < 3 && done < OVERLAY_SWAPS_PER_FACE; ++i)
        if (attempt(f, i)) { ++done; i = -1; }
    }
    return swaps;
  }

  /// second_pass_edge_swap on this.frame at t.
  secondPass(t) {
    const byAngle = this.morph.secondPassByAngle;
    if (byAngle && !(t > 0 && t < 1)) return 0;
    const quality = byAngle ? smallestAngleQuality : triangleQuality;
    const narrow = byAngle ? NARROW_ANGLE : NARROW;
    const fr = this.frame, P = this.positions, Q = this.quality, V = fr.V, N = fr.N;
    const capacity = fr.size, patch = this.patch;
    for (let tri = 0; tri < capacity; ++tri)
      Q[tri] = fr.alive[tri] ? quality(P, V[3 * tri], V[3 * tri + 1], V[3 * tri + 2]) : 1;
    const stack = this.stack, k = this.k;
    let top = 0, swaps = 0;
    const edges = patch.protectedEdges;
    const d = patch.domain;
    const frozen = this.active.length > 0 ? this.frozen : null;
    const attempt = (e) => {
      quad(fr, e, k);
      if (k.other < 0 || min(Q[k.tri], Q[k.other]) >= narrow) return;
      if (frozen && (frozen[k.tri] || frozen[k.other])) return;  // an overlay glide's
      // is_flip_ok, then is_free_edge (C++ asks them the other way round; all the tests are
      // pure, and the table lookup is a cache miss that most candidates need not pay).
      if (!(orient(d, k.x, k.p, k.y) > 0 && orient(d, k.x, k.y, k.q) > 0)) return;
      const free = edges.get(k.p, k.q) <= t;
      if (!free && !byAngle) return;
      const before = min(quality(P, k.x, k.p, k.q), quality(P, k.q, k.p, k.y));
      const after = min(quality(P, k.x, k.p, k.y), quality(P, k.x, k.y, k.q));
      if (!(after > before * (1 + 1e-9) + 1e-15)) return;  // flip_improves
      if (!free && !isFlatSwap(P, k.x, k.p, k.y, k.q, PROTECTED_FLATNESS)) return;
      const { x, p, y, q } = k;
      fr.flip(k.tri, k.other, x, p, y, q);
      Q[k.other] = quality(P, x, p, y);
      Q[k.tri] = quality(P, x, y, q);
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
        if (nb > tri && min(Q[tri], Q[nb]) < narrow) attempt(3 * tri + i);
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
    // One patch whose local ids are the global ones (a disk pair): is_single_disk in
    // multi_patch_transformation.h. A genus-g pair is one patch with two copies of each loop vertex.
    const first = morph.patches[0];
    this.singleDisk = morph.patches.length === 1 && first.global.length === morph.vertexCount &&
                      first.global.every((g, i) => g === i);
    let maxFaces = 0, extraVertices = 0;
    for (const p of this.patches) { maxFaces += p.maxFaces + p.maxExtraFaces; extraVertices += p.maxExtraVertices; }
    let maxVertices = morph.vertexCount + extraVertices;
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
    const m = this.morph, single = this.singleDisk;
    this.motion.reset(t);
    const present = this.present, G = this.globalPositions;
    present.fill(0);
    let swaps = 0;
    for (const pf of this.patches) {
      pf.build(t, m.secondPass);
      swaps += pf.swaps;
      const global = pf.patch.global, vt = pf.frame.vt, P = pf.positions, shown = pf.shown;
      for (let v = 0; v < vt.length; ++v) {
        if (vt[v] < 0 && !shown[v]) continue;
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
    // Crossings of the overlay glides last, patch by patch (SurfaceFrameBuilder's global ids
    // nv + i).
    let crossings = count;
    for (const pf of this.patches) {
      pf.crossingBase = crossings;
      out.set(pf.crossings.subarray(0, 3 * pf.crossingCount), 3 * crossings);
      crossings += pf.crossingCount;
    }
    this.vertices = crossings;
    let faces = 0;
    const F = this.frameFaces;
    for (const pf of this.patches) {
      const fr = pf.frame, global = pf.patch.global, V = fr.V, frozen = pf.active.length > 0 ? pf.frozen : null;
      for (let tri = 0; tri < fr.size; ++tri) {
        if (!fr.alive[tri] || (frozen && frozen[tri])) continue;
        for (let j = 0; j < 3; ++j) F[3 * faces + j] = indexOf[single ? V[3 * tri + j] : global[V[3 * tri + j]]];
        ++faces;
      }
      const L = pf.overlayFaces;
      for (let f = 0; f < pf.overlayCount; ++f, ++faces)
        for (let j = 0; j < 3; ++j) {
          const label = L[3 * f + j];
          F[3 * faces + j] = label >= 0 ? indexOf[single ? label : global[label]]
                                        : pf.crossingBase + pf.pointCrossing[~label];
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
