// Generic numerics of linear time-invariant models, for the microsims' views.
//
// Nothing here knows a chapter formula: a view gets its model's matrices and
// transfer-function coefficients from code that sympy generated from the model's
// laws (see ctrlmodels/microsims/_codegen.py), and this file turns them into
// responses, poles and metrics.  The Python reference of every function is named
// beside it; tests/test_browser_physics.py runs both on the same inputs.

// ---------------------------------------------------------------- small dense matrices
const zeros = (rows, cols) => Array.from({ length: rows }, () => new Array(cols).fill(0));
const identity = (n) => zeros(n, n).map((row, i) => { row[i] = 1; return row; });
const matmul = (a, b) => a.map((row) => b[0].map((_, j) =>
  row.reduce((sum, v, k) => sum + v * b[k][j], 0)));
const matvec = (a, x) => a.map((row) => row.reduce((sum, v, k) => sum + v * x[k], 0));
const combine = (a, b, beta) => a.map((row, i) => row.map((v, j) => v + beta * b[i][j]));

// A⁻¹B by Gaussian elimination with partial pivoting (A square, B a matrix)
function solve(A, B) {
  const n = A.length, m = B[0].length;
  const M = A.map((row, i) => [...row, ...B[i]]);
  for (let c = 0; c < n; c++) {
    let p = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(M[r][c]) > Math.abs(M[p][c])) p = r;
    if (M[p][c] === 0) throw new Error("singular matrix");
    [M[c], M[p]] = [M[p], M[c]];
    for (let r = 0; r < n; r++) {
      if (r === c) continue;
      const f = M[r][c] / M[c][c];
      if (f !== 0) for (let k = c; k < n + m; k++) M[r][k] -= f * M[c][k];
    }
  }
  return M.map((row, i) => row.slice(n).map((v) => v / M[i][i]));
}

// e^M by scaling and squaring with the [6/6] Padé approximant (|M|/2^s <= 1/2),
// on flat arrays: a bisection calls it fifty times per slider move (Python: scipy.linalg.expm)
const PADE6 = [1, 1 / 2, 5 / 44, 1 / 66, 1 / 792, 1 / 15840, 1 / 665280];
function multiplyFlat(a, b, n, out) {
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < n; j++) {
      let v = 0;
      for (let k = 0; k < n; k++) v += a[i * n + k] * b[k * n + j];
      out[i * n + j] = v;
    }
  }
  return out;
}
function expm(M) {
  const n = M.length;
  const norm = Math.max(...M.map((row) => row.reduce((s, v) => s + Math.abs(v), 0)));
  const s = norm > 0.5 ? Math.ceil(Math.log2(norm / 0.5)) : 0;
  const X = Float64Array.from(M.flat(), (v) => v / 2 ** s);
  let power = new Float64Array(n * n), next = new Float64Array(n * n);
  const N = new Float64Array(n * n), D = new Float64Array(n * n);
  for (let i = 0; i < n; i++) power[i * n + i] = N[i * n + i] = D[i * n + i] = 1;
  for (let k = 1; k < PADE6.length; k++) {
    multiplyFlat(power, X, n, next);
    [power, next] = [next, power];
    const c = PADE6[k], sign = k % 2 ? -1 : 1;
    for (let i = 0; i < n * n; i++) { N[i] += c * power[i]; D[i] += sign * c * power[i]; }
  }
  const rows = (F) => Array.from({ length: n }, (_, i) => Array.from(F.subarray(i * n, i * n + n)));
  let E = Float64Array.from(solve(rows(D), rows(N)).flat());
  let work = new Float64Array(n * n);
  for (let i = 0; i < s; i++) { multiplyFlat(E, E, n, work); [E, work] = [work, E]; }
  return rows(E);
}

// ---------------------------------------------------------------- state-space responses
// A model is {A, B, C, D} (arrays of rows), as ctrlmodels' LumpedModel.ss() gives them.

// x[k+1] = Phi x[k] + Gamma u over a step h [s], exact for an input held constant
function discretize({ A, B }, h) {
  const n = A.length, m = B[0].length;
  const M = zeros(n + m, n + m);
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < n; j++) M[i][j] = A[i][j] * h;
    for (let j = 0; j < m; j++) M[i][n + j] = B[i][j] * h;
  }
  const E = expm(M);
  return { Phi: E.slice(0, n).map((r) => r.slice(0, n)), Gamma: E.slice(0, n).map((r) => r.slice(n)) };
}

// Outputs at t = 0, h, ..., (points - 1) h from state x0 with the inputs u held
// (u = 0 and x0 = B·I is the response to impulses I).  Returns {t, y: [per output],
// states: the state at t[k] in states[k n ... k n + n - 1]}.
// Plain loops over flat arrays: this runs on every slider move.
function simulate(sys, u, x0, h, points) {
  const { Phi, Gamma } = discretize(sys, h);
  const n = x0.length, p = sys.C.length;
  const phi = Float64Array.from(Phi.flat()), C = Float64Array.from(sys.C.flat());
  const forced = Float64Array.from(matvec(Gamma, u)), direct = matvec(sys.D, u);
  const t = new Float64Array(points);
  const y = sys.C.map(() => new Float64Array(points));
  const states = new Float64Array(n * points);
  states.set(x0);
  for (let k = 0; k < points; k++) {
    t[k] = k * h;
    const at = k * n;
    for (let i = 0; i < p; i++) {
      let v = direct[i];
      for (let j = 0; j < n; j++) v += C[i * n + j] * states[at + j];
      y[i][k] = v;
    }
    if (k + 1 === points) break;
    for (let i = 0; i < n; i++) {
      let v = forced[i];
      for (let j = 0; j < n; j++) v += phi[i * n + j] * states[at + j];
      states[at + n + i] = v;
    }
  }
  return { t, y, states };
}

// the state at time t [s] from x0 with u held: one exact step
function stateAt(sys, u, x0, t) {
  const { Phi, Gamma } = discretize(sys, t);
  return matvec(Phi, x0).map((v, i) => v + matvec(Gamma, u)[i]);
}

// steady-state output per unit of each input, -C A⁻¹ B + D (Python: LumpedModel.dc_gain)
function dcGain(sys) {
  const AinvB = solve(sys.A, sys.B);
  return sys.C.map((row, i) => sys.B[0].map((_, j) =>
    sys.D[i][j] - row.reduce((s, c, k) => s + c * AinvB[k][j], 0)));
}

// ---------------------------------------------------------------- second-order standard form
// (Python: ctrlmodels.analysis, whose conventions these follow)
const DAMPING_CLASSES = ["undamped", "underdamped", "critically damped", "overdamped"];

function classifyDamping(zeta, tolerance) {          // analysis.classify_damping
  if (!(zeta >= 0)) throw new Error(`zeta must be >= 0, got ${zeta}`);
  if (zeta === 0) return "undamped";
  if (Math.abs(zeta - 1) <= tolerance) return "critically damped";
  return zeta < 1 ? "underdamped" : "overdamped";
}

// wn and zeta of a monic s² + a1 s + a0 (a0 > 0)       LumpedModel's SecondOrder.wn, .zeta
const standardForm = ([, a1, a0]) => ({ wn: Math.sqrt(a0), zeta: a1 / (2 * Math.sqrt(a0)) });

// the roots, slowest first, a double root exact   analysis.second_order_poles
function secondOrderPoles(wn, zeta, tolerance) {
  const regime = classifyDamping(zeta, tolerance), sigma = zeta * wn;
  if (regime === "critically damped") return [[-wn, 0], [-wn, 0]];
  if (zeta < 1) {
    const wd = wn * Math.sqrt(1 - zeta ** 2);
    return [[-sigma + 0, -wd], [-sigma + 0, wd]];
  }
  const fast = -sigma - wn * Math.sqrt(zeta ** 2 - 1);
  return [[wn ** 2 / fast, 0], [fast, 0]];
}

// a span [s] that shows a second-order response well: ten time constants of the
// slowest pole, at most ten damped periods          analysis.time_window
function timeWindow(wn, zeta, tolerance, periods = 10, timeConstants = 10) {
  const regime = classifyDamping(zeta, tolerance);
  if (regime === "critically damped" || regime === "overdamped") {
    const slow = wn / (zeta + Math.sqrt(Math.max(zeta ** 2 - 1, 0)));
    return timeConstants / slow;
  }
  const wd = wn * Math.sqrt(1 - zeta ** 2);
  const span = periods * 2 * Math.PI / wd;
  return zeta === 0 ? span : Math.min(span, timeConstants / (zeta * wn));
}

// the smallest of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times 10^k >= x > 0   _view.nice_ceiling
const NICE_MANTISSAS = [1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10];
function niceCeiling(x) {
  const exponent = Math.floor(Math.log10(x));
  for (const mantissa of NICE_MANTISSAS) {
    const candidate = mantissa * Number(`1e${exponent}`);   // 10^k as Python's 10.0**k
    if (candidate >= x * (1 - 1e-12)) return candidate;
  }
  return Number(`1e${exponent + 1}`);
}

// ---------------------------------------------------------------- step metrics
// the root of f on [a, b], where f changes sign, to 1e-13 of b: regula falsi with the
// Illinois rule (a few evaluations of the exact solution, each a matrix exponential)
function bisect(f, a, b) {
  let fa = f(a), fb = f(b), side = 0;
  if (fa === 0) return a;
  if (fb === 0) return b;
  for (let i = 0; i < 100 && b - a > 1e-13 * Math.abs(b); i++) {
    let c = (a * fb - b * fa) / (fb - fa);
    if (!(c > a && c < b)) c = (a + b) / 2;
    const fc = f(c);
    if (fc === 0) return c;
    if ((fc > 0) === (fb > 0)) {
      b = c; fb = fc;
      if (side === 1) fa /= 2;
      side = 1;
    } else {
      a = c; fa = fc;
      if (side === -1) fb /= 2;
      side = -1;
    }
    if (i % 8 === 7) {                 // a safeguard: halve the bracket now and then
      const m = (a + b) / 2, fm = f(m);
      if (fm === 0) return m;
      if ((fm > 0) === (fb > 0)) { b = m; fb = fm; } else { a = m; fa = fm; }
    }
  }
  return (a + b) / 2;
}

// Peak time, peak, overshoot [%] and settling time [s] of output `out`'s step response
// to inputs u from rest, for a stable model with these poles (settling: the last time
// outside ±band of the final value).  The response and its derivative (the impulse
// response C e^{At} B u) are sampled finely enough to see every extremum; the peak
// and the last exit from the band are then found by bisection on the exact solution.
// (Python: analysis.second_order_metrics, for the models it covers.)
const MAX_SAMPLES = 50000;
// The samples stepMetrics takes for these poles: {slowest, wd [rad/s], h [s], points}
function metricsGrid(poles, band) {
  const slowest = Math.min(...poles.map(([re]) => Math.abs(re)));
  const wd = Math.max(...poles.map(([, im]) => Math.abs(im)));
  // long enough to settle and to show the first extrema (a period can be longer)
  const oscillation = wd > 0 ? 4 * Math.PI / wd : 0;
  const horizon = slowest > 0 ? Math.max(Math.log(1e3 / band) / slowest, oscillation)
    : 5 * oscillation;
  // 16 samples per period, but at most MAX_SAMPLES (then at least 4.6 per period over the
  // horizon of the lightest damping: R = 1 Ω, L = 1 H, C = 0.1 µF takes 3900 periods to settle)
  const h = Math.max(Math.min(horizon / 4000, wd > 0 ? Math.PI / (8 * wd) : Infinity),
    horizon / MAX_SAMPLES);
  return { slowest, wd, h, points: Math.ceil(horizon / h) + 1 };
}
function stepMetrics(sys, u, out, poles, band) {
  const n = sys.A.length, rest = new Array(n).fill(0), free = u.map(() => 0);
  const direct = sys.D[out].reduce((s, d, j) => s + d * u[j], 0);
  const final = dcGain(sys)[out].reduce((s, g, j) => s + g * u[j], 0);
  const { slowest, wd, h, points } = metricsGrid(poles, band);
  const perPeriod = wd > 0 ? 2 * Math.PI / (wd * h) : Infinity;
  const Bu = matvec(sys.B, u);
  const step = simulate(sys, u, rest, h, points), response = step.y[out];
  const impulse = simulate(sys, free, Bu, h, points), slope = impulse.y[out];
  // exact values between samples: one short step from the sample before t
  const between = (run, input, t) => {
    const k = Math.min(Math.floor(t / h), points - 1);
    const x = stateAt(sys, input, Array.from(run.states.subarray(k * n, k * n + n)), t - k * h);
    return matvec(sys.C, x)[out];
  };
  const y = (t) => between(step, u, t) + direct;
  const g = (t) => between(impulse, free, t);
  const limit = band * Math.abs(final);
  const beyond = (t) => Math.abs(y(t) - final) - limit;
  // the derivative changes sign between samples k and k + 1: an extremum there
  const turns = (k) => (slope[k] > 0 && slope[k + 1] <= 0) || (slope[k] < 0 && slope[k + 1] >= 0);
  const extremum = (k) => (slope[k + 1] === 0 ? (k + 1) * h : bisect(g, k * h, (k + 1) * h));

  let peakTime = null, peak = final, overshoot = 0;
  if (wd > 0) {
    let k = 0;
    while (k + 1 < points && !turns(k)) k++;
    if (k + 1 < points) {
      peakTime = extremum(k);
      peak = y(peakTime);
      overshoot = Math.max(0, 100 * (peak - final) / final);
    }
  }
  if (slowest === 0) return { final, peakTime, peak, overshoot, settling: Infinity };
  let kOut = points - 1;                   // the last sample outside the band
  while (kOut >= 0 && Math.abs(response[kOut] - final) <= limit) kOut--;
  let last = kOut * h, lastIndex = kOut;      // the last time outside, in sample interval
  // The extrema after it may still leave the band between two samples inside it: a
  // sample is within cos(π/perPeriod) of its extremum.  The extrema of a stable
  // response decay, so those outside are the first of these candidates: a bisection
  // over them finds the last one (a few refinements, however many periods are left).
  const reach = limit * Math.cos(Math.PI / Math.min(perPeriod, 1e9));
  const candidates = [];
  for (let k = Math.max(kOut, 0); k + 1 < points; k++) {
    if (!turns(k)) continue;
    if (Math.max(Math.abs(response[k] - final), Math.abs(response[k + 1] - final)) < reach) break;
    candidates.push(k);
  }
  let lo = 0, hi = candidates.length;          // candidates[0, lo) outside, [hi, ...) inside
  while (lo < hi) {
    const mid = (lo + hi) >> 1, t = extremum(candidates[mid]);
    if (beyond(t) > 0) lo = mid + 1; else hi = mid;
  }
  if (lo > 0) {
    const k = candidates[lo - 1], t = extremum(k);
    if (t > last) { last = t; lastIndex = k; }
  }
  const settling = kOut < 0 ? 0 : bisect(beyond, last, (lastIndex + 1) * h);
  return { final, peakTime, peak, overshoot, settling };
}
