// sin, acos and pow rounded correctly (to the nearest double), for the interpolation's few
// transcendental values per frame (the rigid slerp's angle and weights, the normalized size).
// The C++ frames take glibc's, which are correctly rounded in all but about one case in a
// thousand (measured here against mpmath); V8's Math.sin / acos / pow differ from glibc's in 3 to
// 10 % of arguments. Computing the value to ~106 bits (double-double arithmetic: Dekker's exact
// sum and product) and rounding once makes the page's frames bit-identical to the files' for all
// but those rare arguments (docs/viewer.md). Only for arguments the frames use: sin on [0, pi/2],
// acos on [0, 1], pow with x > 0 finite and y in [0, 1].

// A double-double is [hi, lo] with hi = fl(hi + lo).
const SPLITTER = 134217729;  // 2^27 + 1
const LN2 = [0.6931471805599453, 2.3190468138462996e-17];

function quickTwoSum(a, b) { const s = a + b; return [s, b - (s - a)]; }
function twoSum(a, b) { const s = a + b, v = s - a; return [s, (a - (s - v)) + (b - v)]; }
function twoProd(a, b) {
  const p = a * b;
  let c = SPLITTER * a; const ah = c - (c - a), al = a - ah;
  c = SPLITTER * b; const bh = c - (c - b), bl = b - bh;
  return [p, ((ah * bh - p) + ah * bl + al * bh) + al * bl];
}
function add(x, y) { const [s, e] = twoSum(x[0], y[0]); return quickTwoSum(s, e + x[1] + y[1]); }
function neg(x) { return [-x[0], -x[1]]; }
function mul(x, y) { const [p, e] = twoProd(x[0], y[0]); return quickTwoSum(p, e + x[0] * y[1] + x[1] * y[0]); }
function div(x, y) {
  const q1 = x[0] / y[0];
  let r = add(x, neg(mul([q1, 0], y)));
  const q2 = r[0] / y[0];
  r = add(r, neg(mul([q2, 0], y)));
  const q3 = r[0] / y[0];
  return add(quickTwoSum(q1, q2), [q3, 0]);
}
function sqrt(x) {  // one Newton step from the double root
  if (x[0] <= 0) return [0, 0];
  const s = Math.sqrt(x[0]);
  return add([s, 0], div(add(x, neg(twoProd(s, s))), [2 * s, 0]));
}

/// sin (odd = 1) or cos (odd = 0) of a double-double |x| <= 2 by its Taylor series.
function series(x, odd) {
  const x2 = mul(x, x);
  let term = odd ? x : [1, 0], sum = term;
  for (let m = 1; m < 30; ++m) {
    term = neg(div(mul(term, x2), [odd ? 2 * m * (2 * m + 1) : (2 * m - 1) * (2 * m), 0]));
    sum = add(sum, term);
    if (Math.abs(term[0]) < 1e-36 * Math.abs(sum[0])) break;
  }
  return sum;
}
const sinDD = (x) => series(x, 1), cosDD = (x) => series(x, 0);

/// exp of a double-double: exp(k ln 2 + r) = 2^k exp(r), |r| <= ln 2 / 2, by its Taylor series.
function expDD(x) {
  const k = Math.round(x[0] / LN2[0]);
  const r = add(x, neg(mul([k, 0], LN2)));
  let term = [1, 0], sum = term;
  for (let n = 1; n < 60; ++n) {
    term = div(mul(term, r), [n, 0]);
    sum = add(sum, term);
    if (Math.abs(term[0]) < 1e-36 * Math.abs(sum[0])) break;
  }
  const scale = 2 ** k;  // exact (the sizes involved are far from overflow)
  return [sum[0] * scale, sum[1] * scale];
}

/// sin(x) rounded correctly, for 0 <= x <= pi / 2.
export function sin(x) {
  return x === 0 ? x : sinDD([x, 0])[0];
}

/// acos(a) rounded correctly, for 0 <= a <= 1: one Newton step from Math.acos in double-double.
export function acos(a) {
  if (a === 1) return 0;
  const t0 = Math.acos(a);
  if (a < 0.7) {  // cos(t) = a, with sin(t) > 0.7
    return add([t0, 0], div(add(cosDD([t0, 0]), [-a, 0]), sinDD([t0, 0])))[0];
  }
  // sin(t) = s = sqrt((1 - a)(1 + a)), with cos(t) >= 0.7 (1 - a is exact here)
  const s = sqrt(mul([1 - a, 0], twoSum(1, a)));
  return add([t0, 0], div(add(s, neg(sinDD([t0, 0]))), cosDD([t0, 0])))[0];
}

/// pow(x, y) rounded correctly, for finite x > 0 and 0 <= y <= 1: exp(y ln x) in double-double.
export function pow(x, y) {
  if (y === 0 || x === 1) return 1;
  if (y === 1) return x;
  const l0 = Math.log(x);
  const ln = add([l0, 0], add(mul([x, 0], expDD([-l0, 0])), [-1, 0]));  // one Newton step
  return expDD(mul(ln, [y, 0]))[0];
}
