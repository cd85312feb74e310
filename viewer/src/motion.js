// The interpolation of src/transform/morph_problem.h (MorphProblem::motion_frame, position_at):
// linear, normalized and rigid, in Eigen's operation order (its slerp, toRotationMatrix and the
// 3 x 3 product as GCC compiles them here: SSE2, no FMA), so the doubles are the C++ ones; sin,
// acos and pow rounded correctly (libm.js), as glibc's are but for about one argument in 1000.

import { sin, acos, pow } from './libm.js';

const EPSILON = 2.220446049250313e-16;  // NumTraits<double>::epsilon()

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
    const theta = acos(absD);
    const sinTheta = sin(theta);
    scale0 = sin((1 - t) * theta) / sinTheta;
    scale1 = sin(t * theta) / sinTheta;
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
export class Motion {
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
    const size = pow(m.sourcePlacement.size, 1 - t) * pow(m.targetPlacement.size, t);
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
