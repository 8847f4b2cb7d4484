// Mass-Spring-Damper Simulator, drawn in the browser.
// Reads PHYSICS (generated from MassSpringDamper's laws: outputs x, v and the damper
// force f_b) and the settings the Python widget sends; the Python reference of every
// number is ctrlmodels.microsims.msd_simulator.

const PLOT = { width: 380, height: 330 };

function linearSlider(parent, name, unit, [low, high], step) {
  const row = html("label", { class: "microsim-slider" }, parent);
  html("span", { class: "name" }, row, `${name} `);
  const positions = Math.round((high - low) / step);
  const input = html("input", { type: "range", min: 0, max: positions, step: 1,
    "aria-label": `${name} [${unit}]`, "data-name": name }, row);
  const shown = html("output", { class: "value" }, row);
  return {
    input,
    value: () => (Number(input.value) === positions ? high
      : Number((low + Number(input.value) * step).toPrecision(12))),
    show(value) {
      input.value = String(Math.round((value - low) / step));
      shown.textContent = `${formatG(value, 3)} ${unit}`;
      input.setAttribute("aria-valuetext", `${formatG(value, 3)} ${unit}`);
    },
  };
}

// the largest magnitude of an array, and a round axis limit above it (or `fallback`)
const peak = (a) => a.reduce((m, v) => Math.max(m, Math.abs(v)), 0);
const axisLimit = (a, fallback) => niceCeiling(peak(a) > 0 ? 1.05 * peak(a) : fallback);
const dashes = (S, regime) => (S.dashes[regime] || []).map((d) => d * 1.33).join(" ") || "none";

function render({ model, el }) {
  const S = model.get("settings_");
  const names = ["m", "b", "k"], units = { m: "kg", b: "N·s/m", k: "N/m" };
  const root = html("div", { class: "microsim microsim-msd" }, el);
  ownKeys(root);
  root.innerHTML = `<style>
    .microsim-msd { font: 13px sans-serif; color: #222; }
    .microsim-msd .row { display: flex; flex-wrap: wrap; gap: 8px; align-items: flex-start; }
    .microsim-msd .drawing { flex: 1 1 300px; max-width: 420px; height: auto; }
    .microsim-msd .plot { flex: 1 1 320px; max-width: 460px; height: auto; }
    .microsim-msd .controls { flex: 1 1 300px; display: flex; flex-direction: column; gap: 4px; }
    .microsim-msd .panel { flex: 1 1 280px; }
    .microsim-msd table td { padding: 1px 8px 1px 0; vertical-align: top; }
    .microsim-msd .microsim-slider { display: flex; align-items: center; gap: 6px; }
    .microsim-msd .microsim-slider .name { min-width: 1.2em; font-style: italic; }
    .microsim-msd .microsim-slider input { width: 180px; }
    .microsim-msd .microsim-slider .value { min-width: 6em; }
    .microsim-msd button { margin: 2px 6px 2px 0; }
    .microsim-msd .note { font-size: 11px; color: #555; }
    .microsim-msd .clock { font-variant-numeric: tabular-nums; white-space: pre-line; }
  </style>`;
  const row = html("div", { class: "row" }, root);
  const left = html("div", { class: "drawing" }, row);
  const picture = svg("svg", { viewBox: "0 0 390 180", role: "img", width: "100%",
    "aria-label": "The mass on its spring and damper, moving as the model says" }, left);
  const drawing = new MassSpringDamperDrawing(picture, { wall: 22, rest: 176, ground: 150 });
  const clock = html("div", { class: "clock" }, left);
  html("div", { class: "note" }, left, S.speed_note);
  const plot = svg("svg", { class: "plot", viewBox: `0 0 ${PLOT.width} ${PLOT.height}`,
    role: "img", "aria-label": "Position and velocity of the mass against time" }, row);
  const xAxes = new Axes(plot, { left: 64, top: 22, width: 300, height: 170,
    ylabel: "position x [m]", title: "position x(t)" });
  const vAxes = new Axes(plot, { left: 64, top: 222, width: 300, height: 70, labelGap: 52,
    ylabel: "v [m/s]", title: "velocity v(t)" });
  const position = xAxes.curve({ "stroke-width": 2.2, class: "position" });
  const velocity = vAxes.curve({ "stroke-width": 1.6, class: "velocity" });
  const cursors = [xAxes, vAxes].map((axes) => ({
    line: svg("line", { stroke: "black", "stroke-width": 0.8, class: "cursor" }, axes.overlay),
    dot: svg("circle", { r: 3.5, fill: "black", class: "cursor-dot" }, axes.overlay),
  }));

  const lower = html("div", { class: "row" }, root);
  const controls = html("div", { class: "controls" }, lower);
  const sliders = Object.fromEntries(names.map((n) =>
    [n, linearSlider(controls, n, units[n], S.ranges[n], S.steps[n])]));
  const buttons = html("div", {}, controls);
  const button = (action, text, title) => html("button", { type: "button", "data-action": action,
    title }, buttons, text);
  const stepButton = button("step", "Step force", `Apply a constant ${S.step_force} N from t = 0`);
  const impulseButton = button("impulse", "Impulse", `Strike the mass with ${S.impulse} N·s at t = 0`);
  const resetButton = button("reset", "Reset position", "The mass back at rest at x = 0, no force");
  const critical = button("critical", "Critical b", "");
  const panel = html("div", { class: "panel" }, lower);
  const table = html("table", { class: "readouts" }, panel);
  const cells = S.readout_labels.map((label) => {
    const tr = html("tr", {}, table);
    html("td", {}, tr, label);
    return html("td", { class: "readout" }, tr);
  });
  html("div", { class: "note" }, panel, S.critical_note);

  let r = null;                // the response shown: system, input, samples, limits
  let shownTime = 0;           // [s] the model time of the frame shown

  const parameters = () => Object.fromEntries(names.map((n) => [n, model.get(n)]));

  function compute() {
    const p = parameters(), excitation = model.get("excitation");
    const sys = PHYSICS.ss(p);
    const { wn, zeta } = standardForm(PHYSICS.tf(p).den);
    const damping = classifyDamping(zeta, S.tolerance);
    const poles = secondOrderPoles(wn, zeta, S.tolerance);
    const needed = timeWindow(wn, zeta, S.tolerance);
    const span = r && needed <= r.span && r.span <= 3 * needed ? r.span : niceCeiling(needed);
    const u = [excitation === "step" ? S.step_force : 0];
    const x0 = excitation === "impulse" ? sys.B.map((row) => row[0] * S.impulse) : [0, 0];
    const run = simulate(sys, u, x0, span / (S.points - 1), S.points);
    const [x, v, fb] = run.y;
    const xLimit = axisLimit(x, 2 * S.step_force * dcGain(sys)[0][0]);
    const vLimit = axisLimit(v, xLimit * wn);
    const forceScale = S.force_px / Math.max(S.step_force, peak(fb));      // px per N
    const wd = Math.max(...poles.map(([, im]) => Math.abs(im)));
    return { p, excitation, sys, u, x0, wn, zeta, damping, span, run, xLimit, vLimit,
      forceScale, period: (damping === "underdamped" || damping === "undamped") ? 2 * Math.PI / wd : null };
  }

  function draw() {
    r = compute();
    const { p, damping, span, run } = r;
    const [scale, unit] = timeUnit(span);
    xAxes.setLimits([0, span], [-r.xLimit, r.xLimit], { xscale: scale });
    vAxes.setLimits([0, span], [-r.vLimit, r.vLimit], { xscale: scale });
    vAxes.xlabel.textContent = `time t [${unit}]`;
    for (const [path, y] of [[position, run.y[0]], [velocity, run.y[1]]]) {
      setCurve(path, run.t, y);
      path.setAttribute("stroke", S.colors[damping]);
      path.setAttribute("stroke-dasharray", dashes(S, damping));
      path.dataset.damping = damping;
    }
    const inputs = { step: `step force ${S.step_force} N`, impulse: `impulse ${S.impulse} N·s`,
      rest: "none (at rest)" };
    const values = [
      `${formatG(p.m, 3)} kg, ${formatG(p.b, 3)} N·s/m, ${formatG(p.k, 3)} N/m`,
      `${formatG(r.wn, 4)} rad/s`,
      formatG(r.zeta, 4),
      damping,
      r.period === null ? "none (no oscillation)" : `${formatG(r.period, 4)} s`,
      inputs[r.excitation],
      eng(S.step_force * dcGain(r.sys)[0][0], "m"),
    ];
    values.forEach((v, i) => { cells[i].textContent = v; });
    cells[3].style.color = S.colors[damping];
    cells[3].style.fontWeight = "bold";
    for (const n of names) sliders[n].show(p[n]);
    const criticalB = PHYSICS.criticalB(p);
    const [low, high] = S.ranges.b, slack = 1e-9 * (high - low);   // as Python's Parameter
    critical.disabled = !(criticalB >= low - slack && criticalB <= high + slack);
    critical.title = `b = 2√(km) = ${formatG(criticalB, 4)} N·s/m`
      + (critical.disabled ? ", beyond the b slider's range: change m or k" : "");
    Object.assign(root.dataset, { span, xLimit: r.xLimit, vLimit: r.vLimit,
      excitation: r.excitation, forceScale: r.forceScale, reach: drawing.reach, ...p });
    show(Math.min(shownTime, span));
  }

  // the frame at model time t [s]: the exact state there, the mass, arrows and cursors
  function show(t) {
    shownTime = t;
    const state = stateAt(r.sys, r.u, r.x0, t);
    const [x, v, fb] = r.sys.C.map((row, i) => row.reduce((s, c, j) => s + c * state[j], 0)
      + r.sys.D[i].reduce((s, d, j) => s + d * r.u[j], 0));
    const impulseShown = r.excitation === "impulse" && t < S.impulse_shown;
    const applied = r.excitation === "step" || impulseShown ? S.step_force * r.forceScale : 0;
    drawing.place(x / r.xLimit * drawing.reach, { applied, damper: -fb * r.forceScale,
      appliedText: r.excitation === "step" ? `f = ${S.step_force} N` : `impulse ${S.impulse} N·s` });
    for (const [{ line, dot }, axes, y] of [[cursors[0], xAxes, x], [cursors[1], vAxes, v]]) {
      const [px, py] = axes.toPx(t, y);
      setAttributes(line, { x1: px, x2: px, y1: axes.top, y2: axes.top + axes.height });
      dot.setAttribute("cx", px);
      dot.setAttribute("cy", py);
    }
    clock.textContent = `t = ${formatG(t, 3)} s,  x = ${eng(x, "m")},  v = ${eng(v, "m/s")}\n`
      + `damper force b·v = ${eng(fb, "N")}`;
    Object.assign(root.dataset, { time: t, x, v, fb, playing: player.playing ? "true" : "false" });
  }

  const player = new Playback(show, S.speed, () => r.span);
  function play() {
    shownTime = 0;
    player.play();
  }

  const { set, redraw } = ownWrites(model, () => draw(), { settled: () => announce() });
  for (const n of names) sliders[n].input.addEventListener("input", () => set({ [n]: sliders[n].value() }));
  stepButton.addEventListener("click", () => { set({ excitation: "step" }); play(); show(0); });
  impulseButton.addEventListener("click", () => { set({ excitation: "impulse" }); play(); show(0); });
  resetButton.addEventListener("click", () => { player.stop(); shownTime = 0; set({ excitation: "rest" }); });
  critical.addEventListener("click", () => {          // 2√(km) may be 20 + 1 ulp: clamp
    const [low, high] = S.ranges.b;
    set({ b: Math.min(Math.max(PHYSICS.criticalB(parameters()), low), high) });
  });
  const replay = () => { draw(); if (model.get("excitation") === "rest") player.stop(); else play(); };
  for (const n of names) model.on(`change:${n}`, redraw);
  model.on("change:excitation", replay);
  shownTime = Infinity;                 // a new view shows the whole motion's last frame
  draw();
  const announce = readoutAnnouncer(root, table);    // once the moves pause
  return () => {
    player.stop();
    for (const n of names) model.off(`change:${n}`, redraw);
    model.off("change:excitation", replay);
  };
}

export default { render };
