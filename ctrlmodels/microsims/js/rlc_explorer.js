// RLC Circuit Response Explorer, drawn in the browser.
// Reads PHYSICS (generated from SeriesRLC's laws) and the settings the Python widget
// sends; the Python reference of every number is ctrlmodels.microsims.rlc_explorer.

const POINTS = 801;                   // samples of the plotted response (as Python's)
// Step metrics over more samples than this (light damping, which takes thousands of
// periods to settle: up to 50 000 samples, 15 to 30 ms) wait until the page is idle, so
// that a slider dragged there still draws every move; the readouts say COMPUTING meanwhile.
const LIVE_METRICS_SAMPLES = 10000;
const METRIC_ROW = 5;                 // overshoot, peak time, settling time: the last rows
const whenIdle = window.requestIdleCallback
  ? (f) => { const id = requestIdleCallback(f, { timeout: 300 }); return () => cancelIdleCallback(id); }
  : (f) => { const id = setTimeout(f, 50); return () => clearTimeout(id); };
const PLOT = { width: 560, height: 320 };

function logSlider(parent, name, unit, [low, high], steps) {
  const row = html("label", { class: "microsim-slider" }, parent);
  html("span", { class: "name" }, row, `${name} `);
  const lo = Math.log10(low), positions = Math.round((Math.log10(high) - lo) * steps);
  const input = html("input", { type: "range", min: 0, max: positions, step: 1,
    "aria-label": `${name} [${unit}]`, "data-name": name }, row);
  const shown = html("output", { class: "value" }, row);
  return {
    input,
    value: () => (Number(input.value) === positions ? high : 10 ** (lo + Number(input.value) / steps)),
    show(value) {
      input.value = String(Math.round((Math.log10(value) - lo) * steps));
      shown.textContent = eng(value, unit);
      input.setAttribute("aria-valuetext", eng(value, unit));
    },
  };
}

function render({ model, el }) {
  const S = model.get("settings_");
  const names = ["R", "L", "C"], units = { R: "Ω", L: "H", C: "F" };
  const root = html("div", { class: "microsim microsim-rlc" }, el);
  ownKeys(root);
  root.innerHTML = `<style>
    .microsim-rlc { font: 13px sans-serif; color: #222; }
    .microsim-rlc .row { display: flex; flex-wrap: wrap; gap: 12px; align-items: flex-start; }
    .microsim-rlc .plot { flex: 1 1 55%; min-width: 340px; max-width: 640px; height: auto; }
    .microsim-rlc .panel { flex: 1 1 40%; min-width: 260px; }
    .microsim-rlc .schematic { width: 100%; max-width: 360px; }
    .microsim-rlc table td { padding: 1px 8px 1px 0; vertical-align: top; }
    .microsim-rlc .controls { display: flex; flex-wrap: wrap; gap: 6px 24px; margin-top: 6px; }
    .microsim-rlc .microsim-slider { display: flex; align-items: center; gap: 6px; }
    .microsim-rlc .microsim-slider input { width: 200px; }
    .microsim-rlc .microsim-slider .value { min-width: 5em; }
    .microsim-rlc button { margin-right: 6px; }
    .microsim-rlc button[aria-pressed="true"] { background: #dbe9f6; }
    .microsim-rlc .note { font-size: 11px; color: #555; }
  </style>`;
  const row = html("div", { class: "row" }, root);
  const plot = svg("svg", { class: "plot",
    viewBox: `0 0 ${PLOT.width} ${PLOT.height}`, role: "img",
    "aria-label": "Step response of the capacitor voltage" }, row);
  const panel = html("div", { class: "panel" }, row);
  panel.insertAdjacentHTML("beforeend", S.schematic);
  const table = html("table", { class: "readouts" }, panel);
  const cells = S.readout_labels.map((label) => {
    const tr = html("tr", {}, table);
    html("td", {}, tr, label);
    return html("td", { class: "readout" }, tr);
  });
  html("div", { class: "note" }, panel, S.critical_note);
  // the schematic's value labels, found once (a search per move cost 0.2 ms)
  const slots = Object.fromEntries(names.map((n) => [n, [...panel.querySelectorAll(`[data-value="${n}"]`)]]));
  const controls = html("div", { class: "controls" }, root);
  const sliders = Object.fromEntries(names.map((n) =>
    [n, logSlider(html("div", {}, controls), n, units[n], S.ranges[n], S.steps_per_decade)]));
  const buttons = html("div", {}, controls);
  const reset = html("button", { type: "button", "data-action": "reset",
    title: "Back to R = 100 Ω, L = 0.1 H, C = 10 µF" }, buttons, "Reset");
  const critical = html("button", { type: "button", "data-action": "critical" }, buttons,
    "Critical R");
  const poleToggle = html("button", { type: "button", "data-action": "poles" }, buttons,
    "s-plane poles");

  // the plot: response axes, and the s-plane inset (rad/s) beside it
  const main = new Axes(plot, { left: 58, top: 22, width: 300, height: 250,
    ylabel: "capacitor voltage v_C [V]", title: "Step response of the capacitor voltage" });
  const inset = new Axes(plot, { left: 420, top: 60, width: 130, height: 130, labelGap: 34,
    xlabel: "Re s [rad/s]", ylabel: "Im s [rad/s]", title: "poles on the s-plane" });
  const band = svg("rect", { fill: "#d9d9d9" }, main.data);
  const reference = main.curve({ stroke: "#4d4d4d", "stroke-width": 1, "stroke-dasharray": "5 4",
    class: "reference" });
  const response = main.curve({ "stroke-width": 2.2, class: "response" });
  const peakMarker = svg("path", { d: "M-6,-9 L6,-9 L0,0 Z", fill: "black", class: "peak" },
    main.overlay);
  const settlingLine = svg("line", { stroke: "black", "stroke-dasharray": "2 3",
    "stroke-width": 1.4, class: "settling" }, main.overlay);
  const legend = svg("g", { "font-size": 10 }, plot);
  const regimes = Object.keys(S.colors);
  regimes.forEach((name, i) => {
    const y = 36 + 13 * i;
    svg("line", { x1: 250, x2: 272, y1: y, y2: y, stroke: S.colors[name], "stroke-width": 2.2,
      "stroke-dasharray": (S.dashes[name] || []).map((d) => d * 1.33).join(" ") || "none" }, legend);
    svg("text", { x: 276, y: y + 3.5 }, legend, name);
  });
  const poleMarks = svg("g", { class: "poles", "stroke-width": 2.2 }, inset.overlay);
  const axisLines = svg("g", { stroke: "#888", "stroke-width": 0.8 }, inset.overlay);
  svg("line", {}, axisLines);                  // the real axis and the imaginary axis
  svg("line", {}, axisLines);

  let span = null;                       // the time axis, kept while it shows the response well
  let shown = {};

  let cancelMetrics = () => {};
  // the peak marker, the settling line and their readouts; metrics null: being computed
  function showMetrics(metrics, damping, span) {
    root.dataset.metrics = metrics ? "shown" : "pending";
    const oscillates = damping === "underdamped" || damping === "undamped";
    const peakShown = metrics !== null && oscillates && metrics.peakTime !== null
      && metrics.peakTime <= span;
    peakMarker.style.display = peakShown ? "" : "none";
    if (peakShown) {
      const [px, py] = main.toPx(metrics.peakTime, metrics.peak);
      peakMarker.setAttribute("transform", `translate(${px},${py})`);
      Object.assign(peakMarker.dataset, { t: metrics.peakTime, y: metrics.peak });
    }
    const settles = metrics !== null && Number.isFinite(metrics.settling) && metrics.settling <= span;
    settlingLine.style.display = settles ? "" : "none";
    if (settles) {
      const [px] = main.toPx(metrics.settling, 0);
      setAttributes(settlingLine, { x1: px, x2: px, y1: main.top, y2: main.top + main.height });
      settlingLine.dataset.t = metrics.settling;
    }
    const values = metrics === null ? Array(3).fill(COMPUTING) : [
      `${metrics.overshoot.toFixed(2)} %`,
      metrics.peakTime === null || !oscillates ? "none" : eng(metrics.peakTime, "s"),
      eng(metrics.settling, "s"),
    ];
    values.forEach((v, i) => { cells[METRIC_ROW + i].textContent = v; });
  }

  function draw() {
    const p = Object.fromEntries(names.map((n) => [n, model.get(n)]));
    const sys = PHYSICS.ss(p);
    const { wn, zeta } = standardForm(PHYSICS.tf(p).den);
    const damping = classifyDamping(zeta, S.tolerance);
    const poles = secondOrderPoles(wn, zeta, S.tolerance);
    const needed = timeWindow(wn, zeta, S.tolerance);
    if (!(span && needed <= span && span <= 3 * needed)) span = niceCeiling(needed);
    const { t, y } = simulate(sys, [1], [0, 0], span / (POINTS - 1), POINTS);
    const color = S.colors[damping];

    const [scale, unit] = timeUnit(span);
    if (shown.span !== span) {
      main.setLimits([0, span], [-0.05, S.y_top], { xscale: scale });
      main.xlabel.textContent = `time t [${unit}]`;
      band.setAttribute("x", 0);
      band.setAttribute("width", span);
      band.setAttribute("y", 1 - S.band);
      band.setAttribute("height", 2 * S.band);
      setCurve(reference, [0, span], [1, 1]);
    }
    setCurve(response, t, y[0]);
    response.setAttribute("stroke", color);
    response.setAttribute("stroke-dasharray",
      (S.dashes[damping] || []).map((d) => d * 1.33).join(" ") || "none");
    response.dataset.damping = damping;
    cancelMetrics();
    const metricsOf = () => stepMetrics(sys, [1], 0, poles, S.band);
    if (metricsGrid(poles, S.band).points <= LIVE_METRICS_SAMPLES) {
      showMetrics(metricsOf(), damping, span);
    } else {
      showMetrics(null, damping, span);
      cancelMetrics = whenIdle(() => {
        cancelMetrics = () => {};
        showMetrics(metricsOf(), damping, span);
        announce();
      });
    }

    // the s-plane inset, in rad/s, square, with the poles where they are
    inset.root.style.display = model.get("show_poles") ? "" : "none";
    poleToggle.setAttribute("aria-pressed", String(model.get("show_poles")));
    // a square box from -R to 0.3 R across and ±0.65 R up and down, holding every pole
    const reach = 1.15 * Math.max(...poles.map(([re, im]) => Math.max(Math.abs(re), Math.abs(im) / 0.65)));
    inset.setLimits([-reach, 0.3 * reach], [-0.65 * reach, 0.65 * reach], { format: compact,
      xticks: niceTicks(-reach, 0.3 * reach, 2), yticks: niceTicks(-0.65 * reach, 0.65 * reach, 2) });
    const [ox, oy] = inset.toPx(0, 0);
    setAttributes(axisLines.children[0], { x1: inset.left, x2: inset.left + inset.width, y1: oy, y2: oy });
    setAttributes(axisLines.children[1], { x1: ox, x2: ox, y1: inset.top, y2: inset.top + inset.height });
    while (poleMarks.children.length < poles.length) svg("path", {}, poleMarks);
    while (poleMarks.children.length > poles.length) poleMarks.lastChild.remove();
    poles.forEach(([re, im], i) => {
      const [px, py] = inset.toPx(re, im);
      setAttributes(poleMarks.children[i], { stroke: color, "data-re": re, "data-im": im,
        d: `M${px - 5},${py - 5}L${px + 5},${py + 5}M${px - 5},${py + 5}L${px + 5},${py - 5}` });
    });

    // the panel
    const values = [
      `${eng(p.R, "Ω")}, ${eng(p.L, "H")}, ${eng(p.C, "F")}`,
      `${formatG(wn, 4)} rad/s`,
      formatG(zeta, 4),
      damping,
      poles.map(formatPole).join("; "),
    ];
    values.forEach((v, i) => { cells[i].textContent = v; });
    cells[3].style.color = color;
    cells[3].style.fontWeight = "bold";
    for (const n of names) {
      sliders[n].show(p[n]);
      for (const slot of slots[n]) slot.textContent = eng(p[n], units[n]);
    }
    const criticalR = PHYSICS.criticalR(p);
    const [low, high] = S.ranges.R;
    critical.disabled = !(criticalR >= low && criticalR <= high);
    critical.title = `R = 2√(L/C) = ${eng(criticalR, "Ω")}`
      + (critical.disabled ? ", beyond the R slider's range: change L or C" : "");
    shown = { span };
    root.dataset.span = span;                 // exact values, for tests and benchmarks
    for (const n of names) root.dataset[n] = p[n];
  }

  const { set, redraw } = ownWrites(model, () => draw(), { settled: () => announce() });
  for (const n of names) sliders[n].input.addEventListener("input", () => set({ [n]: sliders[n].value() }));
  reset.addEventListener("click", () => set({ ...S.defaults }));
  critical.addEventListener("click", () => {
    const p = Object.fromEntries(names.map((n) => [n, model.get(n)]));
    set({ R: PHYSICS.criticalR(p) });
  });
  poleToggle.addEventListener("click", () => set({ show_poles: !model.get("show_poles") }));
  for (const n of [...names, "show_poles"]) model.on(`change:${n}`, redraw);
  draw();
  const announce = readoutAnnouncer(root, table);    // once the moves pause
  return () => {
    cancelMetrics();
    for (const n of [...names, "show_poles"]) model.off(`change:${n}`, redraw);
  };
}

export default { render };
