// Numbers as the Python views print them (tests compare the two at many values).

// Python's format(x, f".{digits}g")
function formatG(x, digits) {
  if (!Number.isFinite(x)) return Number.isNaN(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  if (x === 0) return Object.is(x, -0) ? "-0" : "0";
  const [mantissa, exp] = x.toExponential(digits - 1).split("e");
  const exponent = Number(exp);
  const strip = (s) => (s.includes(".") ? s.replace(/0+$/, "").replace(/\.$/, "") : s);
  if (exponent >= -4 && exponent < digits) return strip(x.toFixed(digits - 1 - exponent));
  const sign = exponent < 0 ? "-" : "+";
  return `${strip(mantissa)}e${sign}${String(Math.abs(exponent)).padStart(2, "0")}`;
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
