// Numbers as the Python views print them (tests compare the two at many values).

// Python's format(x, f".{digits}g"), rounding half to even as Python does (on the exact
// binary value: toExponential(99) shows it to 100 digits)
function formatG(x, digits) {
  if (!Number.isFinite(x)) return Number.isNaN(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  if (x === 0) return Object.is(x, -0) ? "-0" : "0";
  const [full, exp] = Math.abs(x).toExponential(99).split("e");
  const all = full.replace(".", "");
  let kept = all.slice(0, digits), exponent = Number(exp);
  const next = all[digits], rest = /[1-9]/.test(all.slice(digits + 1));
  const up = next > "5" || (next === "5" && (rest || Number(kept.at(-1)) % 2 === 1));
  if (up) {
    const carried = String(BigInt(kept) + 1n);
    if (carried.length > digits) exponent += 1;
    kept = carried.slice(0, digits);
  }
  const sign = x < 0 ? "-" : "";
  const strip = (s) => (s.includes(".") ? s.replace(/0+$/, "").replace(/\.$/, "") : s);
  if (exponent >= -4 && exponent < digits) {
    const padded = exponent < 0 ? "0".repeat(-exponent) + kept : kept;
    const point = exponent < 0 ? 1 : exponent + 1;
    return sign + strip(`${padded.slice(0, point)}.${padded.slice(point)}`);
  }
  const mantissa = strip(`${kept[0]}.${kept.slice(1)}`);
  return `${sign}${mantissa}e${exponent < 0 ? "-" : "+"}${String(Math.abs(exponent)).padStart(2, "0")}`;
}

// _view.eng: 1e-5, "F" -> "10 µF", three significant figures with an SI prefix
const PREFIXES = [[1e6, "M"], [1e3, "k"], [1, ""], [1e-3, "m"], [1e-6, "µ"], [1e-9, "n"]];
function eng(value, unit) {
  if (!Number.isFinite(value)) return "∞";
  for (const [factor, prefix] of PREFIXES) {
    if (Math.abs(value) >= factor) return `${formatG(value / factor, 3)} ${prefix}${unit}`;
  }
  return `${formatG(value, 3)} ${unit}`;
}

// rlc_explorer.format_pole: "-500 − j866" for a pole [re, im]
function formatPole([re, im]) {
  if (Math.abs(im) < 1e-12 * Math.max(Math.abs(re), 1)) return formatG(re, 4);
  return `${formatG(re, 4)} ${im > 0 ? "+" : "−"} j${formatG(Math.abs(im), 4)}`;
}

// _view.time_unit: [scale, label] to show times up to span [s]
const timeUnit = (span) => (span <= 2e-3 ? [1e-6, "µs"] : span <= 2 ? [1e-3, "ms"] : [1, "s"]);

// a short tick label: 3 significant figures, k or M for thousands and millions
function compact(v) {
  const a = Math.abs(v);
  if (a >= 1e6) return `${formatG(v / 1e6, 3)}M`;
  if (a >= 1e4) return `${formatG(v / 1e3, 3)}k`;
  return formatG(v, 3);
}
