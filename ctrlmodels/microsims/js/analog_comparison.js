// Analogous Systems Comparison, drawn in the browser.
// Reads PHYSICS (generated from the laws of MassSpringDamper, SeriesRLC and ParallelRLC,
// and b, k solved from ωn, ζ) and the settings the Python widget sends (the analogies'
// parameter mappings among them); the Python reference of every number is
// ctrlmodels.microsims.analog_comparison.

const PLOT = { width: 700, height: 250 };
const BAR = { x: 0, top: 30, height: 120, width: 22 };

function linearSlider(parent, name, label, unit, [low, high], step) {
  const row = html("label", { class: "microsim-slider" }, parent);
  html("span", { class: "name" }, row, `${label} `);
  const positions = Math.round((high - low) / step);
  const input = html("input", { type: "range", min: 0, max: positions, step: 1,
    "aria-label": unit ? `${label} [${unit}]` : label, "data-name": name }, row);
  const shown = html("output", { class: "value" }, row);
  const text = (value) => `${formatG(value, 3)}${unit ? ` ${unit}` : ""}`;
  return {
    input,
    value: () => (Number(input.value) === positions ? high
      : Number((low + Number(input.value) * step).toPrecision(12))),
    show(value) {
      input.value = String(Math.round((value - low) / step));
      shown.textContent = text(value);
      input.setAttribute("aria-valuetext", text(value));
    },
  };
}

const peakOf = (a) => a.reduce((m, v) => Math.max(m, Math.abs(v)), 0);
const limitOf = (a) => niceCeiling(peakOf(a) > 0 ? 1.1 * peakOf(a) : 1);
const valueText = (v, unit) => (v === Infinity ? "∞ (open)" : `${formatG(v, 4)} ${unit}`);
const SUPERSCRIPT = "⁰¹²³⁴⁵⁶⁷⁸⁹";

// analog_comparison.polynomial_text: [1, 2, 25] -> "s² + 2 s + 25"
function polynomialText(c) {
  const n = c.length - 1, terms = [];
  c.forEach((a, k) => {
    if (a === 0) return;
    const power = n - k;
    const s = power === 0 ? "" : power === 1 ? "s"
      : `s${[...String(power)].map((d) => SUPERSCRIPT[d]).join("")}`;
    terms.push(`${a === 1 && s ? "" : formatG(a, 4)} ${s}`.trim());
  });
  return terms.join(" + ").replaceAll("+ -", "− ") || "0";
}
const tfText = ({ num, den }) => `${polynomialText(num)} / (${polynomialText(den)})`;

let radioGroups = 0;

function render({ model, el }) {
  const S = model.get("settings_");
  const root = html("div", { class: "microsim microsim-analog" }, el);
  ownKeys(root);
  root.innerHTML = `<style>
    .microsim-analog { font: 13px sans-serif; color: #222; }
    .microsim-analog .row { display: flex; flex-wrap: wrap; gap: 8px; align-items: flex-start; }
    .microsim-analog .drawing { flex: 1 1 280px; max-width: 330px; }
    .microsim-analog .circuit { flex: 1 1 340px; display: flex; align-items: center; gap: 6px; }
    .microsim-analog .schematic-box { flex: 1 1 240px; }
    .microsim-analog .schematic { width: 100%; max-width: 320px; height: auto; }
    .microsim-analog .plot { width: 100%; max-width: 720px; height: auto; }
    .microsim-analog .controls { flex: 1 1 280px; display: flex; flex-direction: column; gap: 4px; }
    .microsim-analog .panel { flex: 1 1 320px; font-size: 12px; }
    .microsim-analog table td { padding: 1px 8px 1px 0; vertical-align: top; }
    .microsim-analog .microsim-slider { display: flex; align-items: center; gap: 6px; }
    .microsim-analog .microsim-slider input { width: 170px; }
    .microsim-analog .microsim-slider .value { min-width: 5em; }
    .microsim-analog fieldset { border: 1px solid #ccc; padding: 2px 8px; margin: 0; }
    .microsim-analog legend { font-size: 12px; padding: 0 4px; margin: 0; }
    .microsim-analog table { margin: 4px 0; text-align: left; }
    .microsim-analog button { margin: 2px 6px 2px 0; }
    .microsim-analog button[aria-pressed="true"] { background: #dbe9f6; }
    .microsim-analog .note { font-size: 11px; color: #555; }
    .microsim-analog .clock { font-variant-numeric: tabular-nums; font-size: 12px; }
  </style>`;
  const top = html("div", { class: "row" }, root);
  const left = html("div", { class: "drawing" }, top);
  html("div", {}, left, "Mechanical: m = 1 kg on a spring and a damper");
  const picture = svg("svg", { viewBox: "0 0 340 160", width: "100%", role: "img",
    "aria-label": "The mass on its spring and damper, moving with the response" }, left);
  const drawing = new MassSpringDamperDrawing(picture, { wall: 20, rest: 160, ground: 140, reach: 60 });
  const right = html("div", { class: "circuit" }, top);
  const schematicBox = html("div", { class: "schematic-box" }, right);
  const barBox = svg("svg", { viewBox: "0 0 70 180", width: 70, role: "img",
    "aria-label": "The circuit's analog of the position as a moving bar" }, right);
  svg("rect", { x: 24, y: BAR.top, width: BAR.width, height: BAR.height, fill: "none", stroke: "#444" }, barBox);
  svg("line", { x1: 18, x2: 52, y1: BAR.top + BAR.height / 2, y2: BAR.top + BAR.height / 2,
    stroke: "#888" }, barBox);
  const bar = svg("rect", { x: 26, width: BAR.width - 4, fill: "#ff7f0e", class: "bar" }, barBox);
  const barLabel = svg("text", { x: 35, y: 18, "text-anchor": "middle", "font-size": 11 }, barBox);
  const barScale = svg("text", { x: 35, y: BAR.top + BAR.height + 16, "text-anchor": "middle",
    "font-size": 10 }, barBox);

  const plot = svg("svg", { class: "plot", viewBox: `0 0 ${PLOT.width} ${PLOT.height}`, role: "img",
    "aria-label": "The mechanical and the electrical response, overlaid" }, root);
  const axes = new Axes(plot, { left: 64, top: 22, width: 420, height: 180,
    title: "the two responses, overlaid" });
  const zero = svg("line", { class: "zero", stroke: "#888", "stroke-width": 1,
    "vector-effect": "non-scaling-stroke" }, axes.data);
  const mechanical = axes.curve({ stroke: "#1f77b4", "stroke-width": 6, "stroke-opacity": 0.5,
    class: "mechanical" });
  const electrical = axes.curve({ stroke: "#d62728", "stroke-width": 1.8, "stroke-dasharray": "6 4",
    class: "electrical" });
  const cursor = svg("line", { stroke: "black", "stroke-width": 0.8, class: "cursor" }, axes.overlay);
  const legend = svg("g", { "font-size": 11 }, plot);
  svg("line", { x1: 496, x2: 520, y1: 40, y2: 40, stroke: "#1f77b4", "stroke-width": 6,
    "stroke-opacity": 0.5 }, legend);
  svg("text", { x: 524, y: 44 }, legend, "mechanical: x [m]");
  svg("line", { x1: 496, x2: 520, y1: 60, y2: 60, stroke: "#d62728", "stroke-width": 1.8,
    "stroke-dasharray": "6 4" }, legend);
  const electricalLegend = svg("text", { x: 524, y: 64 }, legend);

  const lower = html("div", { class: "row" }, root);
  const controls = html("div", { class: "controls" }, lower);
  const fieldset = html("fieldset", {}, controls);
  html("legend", {}, fieldset, "analogy");
  const group = `analogy-${radioGroups++}`;
  const radios = Object.fromEntries(Object.entries(S.analogies).map(([key, a]) => {
    const label = html("label", { style: "display:block" }, fieldset);
    const input = html("input", { type: "radio", name: group, value: key, "data-name": "analogy" }, label);
    label.append(` ${a.name}`);
    return [key, input];
  }));
  const sliders = {
    wn: linearSlider(controls, "wn", "ωn", "rad/s", S.ranges.wn, S.steps.wn),
    zeta: linearSlider(controls, "zeta", "ζ", "", S.ranges.zeta, S.steps.zeta),
  };
  const buttons = html("div", {}, controls);
  const stepButton = html("button", { type: "button", "data-action": "step",
    title: "A unit step into both: 1 N of force, 1 V or 1 A of source" }, buttons, "Step both");
  const impulseButton = html("button", { type: "button", "data-action": "impulse",
    title: "A unit impulse into both" }, buttons, "Impulse both");
  const toggles = html("div", {}, controls);
  const showMechanical = html("button", { type: "button", "data-action": "show-mechanical" },
    toggles, "mechanical curve");
  const showElectrical = html("button", { type: "button", "data-action": "show-electrical" },
    toggles, "electrical curve");
  const clock = html("div", { class: "clock" }, controls);
  html("div", { class: "note" }, controls, S.speed_note);
  const panel = html("div", { class: "panel" }, lower);
  const mappingBox = html("div", {}, panel);
  const table = html("table", { class: "readouts" }, panel);
  const rows = S.analogies["force-voltage"].readout_labels.map(() => {
    const tr = html("tr", {}, table);
    return [html("td", {}, tr), html("td", { class: "readout" }, tr)];
  });

  let r = null, shownTime = Infinity, shownAnalogy = null, slots = [];

  function compute() {
    const analogy = model.get("analogy"), excitation = model.get("excitation"), A = S.analogies[analogy];
    const wn = model.get("wn"), zeta = model.get("zeta");
    const mech = PHYSICS.mechanical({ wn, zeta, m: S.mass });
    // the electrical values by the correspondence: a parameter or its reciprocal
    const elec = Object.fromEntries(Object.entries(A.mapping).map(([name, [source, reciprocal]]) =>
      [name, reciprocal ? 1 / mech[source] : mech[source]]));
    const systems = { mechanical: PHYSICS.ssMechanical(mech), electrical: PHYSICS[`ss${A.circuit}`](elec) };
    const tfs = { mechanical: PHYSICS.tfMechanical(mech), electrical: PHYSICS[`tf${A.circuit}`](elec) };
    const forms = { mechanical: standardForm(tfs.mechanical.den), electrical: standardForm(tfs.electrical.den) };
    const needed = timeWindow(forms.mechanical.wn, forms.mechanical.zeta, S.tolerance);
    const span = r && needed <= r.span && r.span <= 3 * needed ? r.span : niceCeiling(needed);
    const h = span / (S.points - 1);
    const start = (sys) => (excitation === "impulse"
      ? { u: [0], x0: sys.B.map((row) => row[0]) } : { u: [1], x0: sys.B.map(() => 0) });
    const inputs = { mechanical: start(systems.mechanical), electrical: start(systems.electrical) };
    const runs = Object.fromEntries(Object.entries(systems).map(([k, sys]) =>
      [k, simulate(sys, inputs[k].u, inputs[k].x0, h, S.points)]));
    const yLimit = limitOf([...runs.mechanical.y[0], ...runs.electrical.y[0]]);
    const barLimit = limitOf(runs.electrical.y[1]);
    return { analogy, excitation, A, wn, zeta, mech, elec, systems, tfs, forms, span, inputs, runs,
      yLimit, barLimit };
  }

  function draw() {
    r = compute();
    const { A, span, runs, mech, elec, forms } = r;
    if (shownAnalogy !== r.analogy) {
      schematicBox.innerHTML = A.schematic;
      slots = [...schematicBox.querySelectorAll("[data-value]")];   // once per schematic
      mappingBox.innerHTML = `<b>${A.name} analogy</b>${A.mapping_html}`;
      shownAnalogy = r.analogy;
    }
    radios[r.analogy].checked = true;
    const [scale, unit] = timeUnit(span);
    axes.setLimits([0, span], [-r.yLimit, r.yLimit], { xscale: scale });
    axes.xlabel.textContent = `time t [${unit}]`;
    setCurve(mechanical, runs.mechanical.t, runs.mechanical.y[0]);
    setCurve(electrical, runs.electrical.t, runs.electrical.y[0]);
    setAttributes(zero, { x1: 0, x2: span, y1: 0, y2: 0 });
    electricalLegend.textContent = `electrical: ${A.curve_label}`;
    mechanical.style.display = model.get("show_mechanical") ? "" : "none";
    electrical.style.display = model.get("show_electrical") ? "" : "none";
    showMechanical.setAttribute("aria-pressed", String(model.get("show_mechanical")));
    showElectrical.setAttribute("aria-pressed", String(model.get("show_electrical")));
    barLabel.textContent = A.bar_label;
    barScale.textContent = `±${formatG(r.barLimit, 3)}`;
    for (const slot of slots) {
      const name = slot.dataset.value, units = { R: "Ω", L: "H", C: "F" };
      slot.textContent = elec[name] === Infinity ? "∞" : eng(elec[name], units[name]);
    }
    const values = [
      A.name,
      `m = ${formatG(mech.m, 4)} kg, b = ${formatG(mech.b, 4)} N·s/m, k = ${formatG(mech.k, 4)} N/m`,
      `R = ${valueText(elec.R, "Ω")}, L = ${formatG(elec.L, 4)} H, C = ${formatG(elec.C, 4)} F`,
      `${formatG(forms.mechanical.wn, 4)} rad/s (mechanical), ${formatG(forms.electrical.wn, 4)} rad/s (electrical)`,
      `${formatG(forms.mechanical.zeta, 4)} (mechanical), ${formatG(forms.electrical.zeta, 4)} (electrical)`,
      tfText(r.tfs.mechanical),
      tfText(r.tfs.electrical),
      A.bar_name,
    ];
    rows.forEach(([label, cell], i) => { label.textContent = A.readout_labels[i]; cell.textContent = values[i]; });
    sliders.wn.show(r.wn);
    sliders.zeta.show(r.zeta);
    Object.assign(root.dataset, { wn: r.wn, zeta: r.zeta, analogy: r.analogy, excitation: r.excitation,
      span, yLimit: r.yLimit, barLimit: r.barLimit, reach: drawing.reach });
    show(Math.min(shownTime, span));
  }

  // the frame at model time t [s]: both systems' exact states there
  function show(t) {
    shownTime = t;
    const out = (k) => {
      const sys = r.systems[k], { u, x0 } = r.inputs[k], state = stateAt(sys, u, x0, t);
      return sys.C.map((row, i) => row.reduce((s, c, j) => s + c * state[j], 0)
        + sys.D[i].reduce((s, d, j) => s + d * u[j], 0));
    };
    const [x] = out("mechanical"), [y, barValue] = out("electrical");
    const pushed = r.excitation === "step" || t < 0.15;
    drawing.place(x / r.yLimit * drawing.reach, { applied: pushed ? 40 : 0,
      appliedText: r.excitation === "step" ? "f = 1 N" : "impulse 1 N·s" });
    const height = barValue / r.barLimit * BAR.height / 2, middle = BAR.top + BAR.height / 2;
    bar.setAttribute("y", Math.min(middle, middle - height));
    bar.setAttribute("height", Math.abs(height));
    const [px] = axes.toPx(t, 0);
    setAttributes(cursor, { x1: px, x2: px, y1: axes.top, y2: axes.top + axes.height });
    clock.textContent = `t = ${formatG(t, 3)} s: x = ${eng(x, "m")}, ${r.A.bar_label.split(" ")[0]} = ${formatG(barValue, 3)}`
      + `${pushed ? `; input ${r.A.input}${r.excitation === "step" ? " step" : " impulse"}` : ""}`;
    Object.assign(root.dataset, { time: t, x, y, bar: barValue, barHeight: height,
      shift: x / r.yLimit * drawing.reach, playing: player.playing ? "true" : "false" });
  }

  const player = new Playback(show, S.speed, () => r.span);
  function play() {
    player.play();
    show(0);
  }

  const { set, redraw } = ownWrites(model, () => draw(), { settled: () => announce() });
  for (const n of ["wn", "zeta"]) sliders[n].input.addEventListener("input", () => set({ [n]: sliders[n].value() }));
  for (const [key, input] of Object.entries(radios)) {
    input.addEventListener("change", () => { if (input.checked) set({ analogy: key }); });
  }
  stepButton.addEventListener("click", () => { set({ excitation: "step" }); play(); });
  impulseButton.addEventListener("click", () => { set({ excitation: "impulse" }); play(); });
  showMechanical.addEventListener("click", () => set({ show_mechanical: !model.get("show_mechanical") }));
  showElectrical.addEventListener("click", () => set({ show_electrical: !model.get("show_electrical") }));
  const replay = () => { draw(); play(); };
  const traits = ["wn", "zeta", "analogy", "show_mechanical", "show_electrical"];
  for (const n of traits) model.on(`change:${n}`, redraw);
  model.on("change:excitation", replay);
  draw();
  const announce = readoutAnnouncer(root, table);    // once the moves pause
  return () => {
    player.stop();
    for (const n of traits) model.off(`change:${n}`, redraw);
    model.off("change:excitation", replay);
  };
}

export default { render };
