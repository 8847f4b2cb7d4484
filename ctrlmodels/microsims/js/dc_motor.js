// DC Motor Model Visualization, drawn in the browser.
// Reads PHYSICS (generated from DCMotor's and SimplifiedDCMotor's laws) and the settings
// the Python widget sends; the Python reference of every number is
// ctrlmodels.microsims.dc_motor (motor_response, readout_rows, live_labels).

const MOTOR_NAMES = ["V", "J", "Ra", "Kt"];
const MOTOR_LABELS = { V: "V<sub>a</sub>", J: "J", Ra: "R<sub>a</sub>", Kt: "K<sub>t</sub>" };
const MOTOR_ARIA = { V: "armature voltage V_a [V]", J: "load inertia J [kg·m²]",
  Ra: "armature resistance R_a [Ω]", Kt: "torque constant K_t [N·m/A]" };
const MOTOR_SHOW = { V: (v) => eng(v, "V"), J: (v) => `${formatG(v, 3)} kg·m²`,
  Ra: (v) => eng(v, "Ω"), Kt: (v) => `${formatG(v, 3)} N·m/A` };
const CIRCUIT = { left: 60, right: 300, top: 40, bottom: 200, mid: 120, r: 20 };
const ROTOR = { cx: 600, cy: 120, r: 50, arc: 62 };
const ARROW_MAX = 56;        // [px] the current arrow at the largest current of the window

function linearSlider(parent, name, [low, high], step) {
  const row = html("label", { class: "microsim-slider" }, parent);
  html("span", { class: "name" }, row).innerHTML = MOTOR_LABELS[name];
  const positions = Math.round((high - low) / step);
  const input = html("input", { type: "range", min: 0, max: positions, step: 1,
    "aria-label": MOTOR_ARIA[name], "data-name": name }, row);
  const shown = html("output", { class: "value" }, row);
  return {
    input,
    value: () => {
      const k = Number(input.value);
      return k === positions ? high : Number((low + k * step).toPrecision(12));
    },
    show(value) {
      input.value = String(Math.round((value - low) / step));
      shown.textContent = MOTOR_SHOW[name](value);
      input.setAttribute("aria-valuetext", MOTOR_SHOW[name](value));
    },
  };
}

// |Re| of the slowest stable root of a monic denominator of degree 1 or 2 [1/s]
function slowestRate(den, tolerance) {
  if (den.length === 2) return den[1];
  const { wn, zeta } = standardForm(den);
  return Math.min(...secondOrderPoles(wn, zeta, tolerance).map(([re]) => -re).filter((r) => r > 0));
}

const maxAbs = (arrays) => arrays.reduce((m, a) => a.reduce((mm, v) => Math.max(mm, Math.abs(v)), m), 0);
const minOf = (arrays) => arrays.reduce((m, a) => a.reduce((mm, v) => Math.min(mm, v), m), Infinity);

// A name with a subscript and a live value after it, as SVG text: name_sub = <value>
function liveText(parent, attrs, name, sub, key) {
  const text = svg("text", attrs, parent);
  svg("tspan", {}, text, name);
  if (sub) svg("tspan", { "baseline-shift": "sub", "font-size": "75%" }, text, sub);
  svg("tspan", {}, text, " = ");
  return svg("tspan", { "data-live": key }, text, "");
}

function render({ model, el }) {
  const S = model.get("settings_");
  const root = html("div", { class: "microsim microsim-dc" }, el);
  ownKeys(root);
  root.innerHTML = `<style>
    .microsim-dc { font: 13px sans-serif; color: #222; max-width: 740px; }
    .microsim-dc svg { display: block; width: 100%; height: auto; }
    .microsim-dc .row { display: flex; flex-wrap: wrap; gap: 8px 16px; align-items: flex-start; }
    .microsim-dc .readout-box { flex: 1 1 330px; min-width: 0; overflow-x: auto; }
    .microsim-dc table { margin: 0; border-collapse: collapse; font-size: 12.5px; }
    .microsim-dc table td { padding: 1px 8px 1px 0; vertical-align: top; text-align: left;
      white-space: nowrap; border: none; }
    .microsim-dc .zoom { flex: 1 1 300px; max-width: 360px; }
    .microsim-dc .controls { display: grid; grid-template-columns: repeat(auto-fit, minmax(300px, 1fr));
      gap: 4px 20px; margin-top: 6px; }
    .microsim-dc .microsim-slider { display: flex; align-items: center; gap: 6px; }
    .microsim-dc .microsim-slider .name { min-width: 2.2em; }
    .microsim-dc .microsim-slider input { flex: 1 1 150px; min-width: 120px; }
    .microsim-dc .microsim-slider .value { min-width: 6.5em; }
    .microsim-dc .buttons { margin-top: 6px; display: flex; flex-wrap: wrap; gap: 6px; }
    .microsim-dc button[aria-pressed="true"] { background: #dbe9f6; }
    .microsim-dc .note { font-size: 11.5px; color: #555; margin-top: 4px; }
  </style>`;

  // ------------------------------------------------------------ the drawing
  const drawing = svg("svg", { class: "drawing", viewBox: "0 0 720 262", role: "img",
    "aria-label": "Armature circuit with live values, and the rotor turning with its load" }, root);
  const C = CIRCUIT, k = { stroke: "#222", "stroke-width": 1.6, fill: "none" };
  const zig = [145, 152.5, 160, 167.5, 175, 182.5, 190, 197.5, 205]
    .map((x, i) => `L${x},${C.top + [0, -7, 7, -7, 7, -7, 7, -7, 0][i]}`).join("");
  svg("path", { ...k, class: "wire", d: `M${C.left},${C.mid - C.r} V${C.top} H145 ${zig} H220` }, drawing);
  svg("path", { ...k, class: "wire", d: `M280,${C.top} H${C.right} V${C.mid - C.r}` +
    `M${C.right},${C.mid + C.r} V${C.bottom} H${C.left} V${C.mid + C.r}` }, drawing);
  const coil = svg("path", { ...k, d: `M220,${C.top}` + [0, 1, 2, 3].map((i) =>
    `A7.5,9 0 0 1 ${235 + 15 * i},${C.top}`).join("") }, drawing);
  const plainWire = svg("path", { ...k, d: `M220,${C.top} H280` }, drawing);
  for (const [x, name] of [[C.left, "source"], [C.right, "back-emf"]]) {
    svg("circle", { ...k, cx: x, cy: C.mid, r: C.r, "data-element": name }, drawing);
    svg("text", { x, y: C.mid - 4, "text-anchor": "middle", "font-size": 14,
      "data-terminal": `${name}-plus` }, drawing, "+");
    svg("text", { x, y: C.mid + 14, "text-anchor": "middle", "font-size": 14,
      "data-terminal": `${name}-minus` }, drawing, "−");
  }
  const label = (x, y, text, attrs = {}) => {
    const t = svg("text", { x, y, "text-anchor": "middle", "font-size": 12, ...attrs }, drawing);
    t.innerHTML = text;
    return t;
  };
  label(175, C.top - 14, "R<tspan baseline-shift='sub' font-size='75%'>a</tspan>");
  const laNeglected = svg("tspan", {}, label(250, C.top - 14,
    "L<tspan baseline-shift='sub' font-size='75%'>a</tspan>"));     // " neglected" or ""
  const live = {
    v_a: liveText(drawing, { x: C.left + 28, y: C.mid + 4, "font-size": 12 }, "v", "a", "v_a"),
    e_b: liveText(drawing, { x: C.right - 28, y: C.mid + 4, "font-size": 12, "text-anchor": "end" },
      "e", "b", "e_b"),
    i_a: liveText(drawing, { x: 104, y: C.top + 22, "font-size": 12, "text-anchor": "middle",
      fill: "#d62728" }, "i", "a", "i_a"),
  };
  label(C.right - 28, C.mid + 20, "(K<tspan baseline-shift='sub' font-size='75%'>e</tspan>ω)",
    { "text-anchor": "end", "font-size": 11, fill: "#555" });
  const current = svg("g", { class: "current-arrow", stroke: "#d62728", fill: "#d62728" }, drawing);
  const currentLine = svg("line", { "stroke-width": 3, y1: C.top, y2: C.top }, current);
  const currentHead = svg("polygon", { stroke: "none" }, current);

  // the rotor: motor box, shaft, load disk with its angle, damper
  const R = ROTOR;
  svg("line", { x1: C.right + C.r, x2: 380, y1: C.mid, y2: C.mid, stroke: "#999",
    "stroke-dasharray": "4 3" }, drawing);
  svg("rect", { x: 380, y: R.cy - 30, width: 70, height: 60, fill: "#ddd", stroke: "#222" }, drawing);
  label(415, R.cy + 5, "M", { "font-size": 16 });
  svg("line", { x1: 450, x2: R.cx - R.r, y1: R.cy, y2: R.cy, stroke: "#555", "stroke-width": 6 }, drawing);
  svg("circle", { cx: R.cx, cy: R.cy, r: R.r, fill: "#c6dbef", stroke: "#222", "stroke-width": 1.4 }, drawing);
  const indicator = svg("line", { class: "indicator", x1: R.cx, y1: R.cy, stroke: "#08306b",
    "stroke-width": 4, "stroke-linecap": "round" }, drawing);
  svg("circle", { cx: R.cx, cy: R.cy, r: 4, fill: "#08306b" }, drawing);
  const d0 = R.cx + R.r;
  svg("path", { ...k, d: `M${d0},${R.cy} H672 M672,${R.cy - 10} H692 V${R.cy + 10} H672` +
    `M682,${R.cy - 6} V${R.cy + 6} M682,${R.cy} H704 M704,${R.cy - 16} V${R.cy + 16}` }, drawing);
  label(688, R.cy - 18, "B");
  label(R.cx + 52, R.cy - R.r - 8, "load J");
  const rotation = svg("g", { class: "rotation", stroke: "#08306b", fill: "none", "stroke-width": 1.6 }, drawing);
  const rotationArc = svg("path", {}, rotation);
  const rotationHead = svg("polygon", { fill: "#08306b", stroke: "none" }, rotation);
  live.tau = liveText(drawing, { x: 415, y: R.cy + 48, "font-size": 12, "text-anchor": "middle" },
    "τ", "", "tau");
  live.omega = liveText(drawing, { x: R.cx, y: R.cy + R.r + 22, "font-size": 12, "text-anchor": "middle" },
    "ω", "", "omega");
  live.theta = liveText(drawing, { x: R.cx, y: R.cy + R.r + 38, "font-size": 12, "text-anchor": "middle" },
    "θ", "", "theta");
  label(180, 226, "armature circuit", { fill: "#555" });
  label(560, 226, "rotor, load and friction", { fill: "#555" });
  live.P_elec = liveText(drawing, { x: 350, y: 252, "font-size": 12, "text-anchor": "end" },
    "P", "elec", "P_elec");
  label(372, 252, "→");
  live.P_mech = liveText(drawing, { x: 394, y: 252, "font-size": 12, "text-anchor": "start" },
    "P", "mech", "P_mech");

  // ------------------------------------------------------------ readouts and the zoom
  const row = html("div", { class: "row" }, root);
  // the table in a box of its own: the book's theme styles tables that are flex items
  const table = html("table", { class: "readouts" }, html("div", { class: "readout-box" }, row));
  const cells = S.readout_labels.map((text) => {
    const tr = html("tr", {}, table);
    html("td", {}, tr).innerHTML = text;
    return html("td", { class: "readout" }, tr);
  });
  const zoomSvg = svg("svg", { class: "zoom", viewBox: "0 0 340 226", role: "img",
    "aria-label": "Armature current over the electrical time scale" }, row);
  const zoom = new Axes(zoomSvg, { left: 58, top: 22, width: 266, height: 150,
    title: `i_a [A] over the first ${S.zoom_tau_e} τe` });
  const zoomCurve = zoom.curve({ stroke: "#d62728", class: "zoom-i_a" });
  const tauMark = svg("line", { stroke: "#555", "stroke-dasharray": "3 3", class: "tau-e" }, zoom.overlay);
  const tauText = svg("text", { "font-size": 10, fill: "#555" }, zoom.overlay, "τe");

  // ------------------------------------------------------------ the four plots
  const plots = svg("svg", { class: "plots", viewBox: "0 0 720 306", role: "img",
    "aria-label": "Current, speed, voltage and torque over time" }, root);
  const box = (left, top, title) => new Axes(plots, { left, top, width: 280, height: 96, title });
  const axes = { i_a: box(62, 22, "armature current i_a [A]"), omega: box(422, 22, "speed ω [rad/s]"),
    v_a: box(62, 168, "armature voltage v_a [V]"), torque: box(422, 168, "torque [N·m]") };
  const curves = {
    i_a: axes.i_a.curve({ stroke: "#d62728", class: "i_a" }),
    omega: axes.omega.curve({ stroke: "#1f77b4", class: "omega" }),
    v_a: axes.v_a.curve({ stroke: "#2ca02c", class: "v_a" }),
    tau_L: axes.torque.curve({ stroke: "#555", "stroke-dasharray": "5 4", "stroke-width": 1.4,
      class: "tau_L" }),
    torque: axes.torque.curve({ stroke: "#9467bd", class: "torque" }),
  };
  const legend = svg("g", { "font-size": 10 }, plots);
  [["motor τ = K_t i_a", "#9467bd", "none"], ["load τ_L", "#555", "5 4"]].forEach(([text, color, dash], i) => {
    svg("line", { x1: 560, x2: 580, y1: 178 + 13 * i, y2: 178 + 13 * i, stroke: color,
      "stroke-width": 2, "stroke-dasharray": dash }, legend);
    svg("text", { x: 584, y: 181.5 + 13 * i }, legend, text);
  });
  const cursors = Object.fromEntries(Object.entries(axes).map(([n, a]) =>
    [n, svg("line", { stroke: "#222", "stroke-width": 1, class: "cursor" }, a.overlay)]));

  // ------------------------------------------------------------ controls
  const controls = html("div", { class: "controls" }, root);
  const sliders = Object.fromEntries(MOTOR_NAMES.map((n) =>
    [n, linearSlider(controls, n, S.ranges[n], S.steps[n])]));
  const buttons = html("div", { class: "buttons" }, root);
  const button = (action, text, title) => html("button", { type: "button", "data-action": action,
    title }, buttons, text);
  const voltageButton = button("voltage", "Apply step voltage", "The voltage step from rest at t = 0, played from the start");
  const loadButton = button("load", "Apply load torque step",
    `The voltage step, then a ${S.load_torque} N·m load at half the window, played from the load step`);
  const laButton = button("inductance", "include L_a", "Include or neglect the armature inductance");
  const playButton = button("play", "▶ Play", "Play or pause the response");
  const timeRow = html("label", { class: "microsim-slider" }, root);
  html("span", { class: "name" }, timeRow, "time");
  const timeInput = html("input", { type: "range", min: 0, max: S.points - 1, step: 1,
    "aria-label": "time shown [s]", "data-name": "time" }, timeRow);
  const timeShown = html("output", { class: "value" }, timeRow);
  html("div", { class: "note" }, root, `Playing at 1/${formatG(1 / S.rate, 3)} of real time: ` +
    `one second on screen is ${formatG(S.rate, 3)} s of the motor's time, and the rotor turns by ` +
    `the model's angle θ(t). Kₑ = Kₜ, L_a = ${eng(S.La, "H")}, B = ${formatG(S.B, 3)} N·m·s/rad.`);

  // ------------------------------------------------------------ the response
  const params = () => Object.fromEntries(MOTOR_NAMES.map((n) => [n, model.get(n)]));
  const motorParams = (p) => ({ Ra: p.Ra, La: S.La, Kt: p.Kt, Ke: p.Kt, J: p.J, B: S.B });

  // from rest: V at t = 0, in the load scenario the load torque from the middle sample on
  function respond(p, includeLa, scenario, keptSpan) {
    const mp = motorParams(p);
    const sys = includeLa ? PHYSICS.full(mp) : PHYSICS.simple(mp);
    const den = (includeLa ? PHYSICS.fullTf(mp) : PHYSICS.simpleTf(mp)).den;
    const needed = 10 / slowestRate(den, S.tolerance);
    const span = keptSpan && needed <= keptSpan && keptSpan <= 3 * needed ? keptSpan : niceCeiling(needed);
    const points = S.points, h = span / (points - 1), n = sys.A.length;
    const loadIndex = scenario === "load" ? (points - 1) / 2 : null;
    const input = (k) => [p.V, loadIndex !== null && k >= loadIndex ? S.load_torque : 0];
    const rest = new Array(n).fill(0);
    const first = simulate(sys, input(0), rest, h, loadIndex === null ? points : loadIndex + 1);
    const y = first.y.map(() => new Float64Array(points)), states = new Float64Array(n * points);
    const t = Float64Array.from({ length: points }, (_, i) => i * h);
    const copy = (run, from) => {
      run.y.forEach((out, i) => y[i].set(out, from));
      states.set(run.states, from * n);
    };
    copy(first, 0);
    if (loadIndex !== null) {
      const x = Array.from(first.states.subarray(loadIndex * n, loadIndex * n + n));
      copy(simulate(sys, input(loadIndex), x, h, points - loadIndex), loadIndex);
    }
    // La/Ra and the chapter's tau_m = J Ra/(Ra B + Kt Ke), not the torque signal tau_m
    const electricalTimeConstant = PHYSICS.electricalTimeConstant(mp);
    const motorTimeConstant = 1 / PHYSICS.simpleTf(mp).den[1];
    const zoomSpan = niceCeiling(S.zoom_tau_e * electricalTimeConstant);
    const zoomRun = simulate(sys, [p.V, 0], rest, zoomSpan / (S.zoom_points - 1), S.zoom_points);
    const tauL = Float64Array.from(t, (_, i) => input(i)[1]);
    return { p, sys, n, h, t, span, input, states, includeLa, electricalTimeConstant,
      motorTimeConstant, tauL,
      loadTime: loadIndex === null ? null : t[loadIndex],
      i_a: y[0], omega: y[1], theta: y[2], e_b: y[3], tau_m: y[4],
      zoomT: zoomRun.t, zoomI: zoomRun.y[0], zoomSpan };
  }

  // inputs and outputs at any time t of the window: one exact step from the sample before
  function sample(r, t) {
    const k = Math.min(Math.floor(t / r.h), r.t.length - 1);
    const u = r.input(k);
    const x = stateAt(r.sys, u, Array.from(r.states.subarray(k * r.n, k * r.n + r.n)), t - k * r.h);
    const [i_a, omega, theta, e_b, tau_m] = r.sys.C.map((row, i) =>
      row.reduce((s, c, j) => s + c * x[j], 0) + r.sys.D[i].reduce((s, d, j) => s + d * u[j], 0));
    const power = PHYSICS.power(motorParams(r.p), u[0], i_a, omega);
    return { v_a: u[0], tau_L: u[1], i_a, omega, theta, e_b, tau_m,
      P_elec: power.electrical, P_mech: power.converted };   // the flows the labels name
  }

  let r = null, time = 0, playing = false, anchor = null, frameId = null;

  function limits(arrays) {
    const hi = maxAbs(arrays), top = hi > 0 ? niceCeiling(1.1 * hi) : 1;
    return [minOf(arrays) < -1e-9 * top ? -top : -0.05 * top, top];
  }

  function recompute() {
    r = respond(params(), model.get("include_La"), model.get("scenario"), r && r.span);
    time = playing ? Math.min(time, r.span) : r.span;
    anchor = null;
    const [scale, unit] = timeUnit(r.span);
    const series = { i_a: [r.i_a], omega: [r.omega], v_a: [r.t.map(() => r.p.V)],
      torque: [r.tau_m, r.tauL] };
    for (const [name, ax] of Object.entries(axes)) {
      ax.setLimits([0, r.span], limits(series[name]), { xscale: scale });
      ax.xlabel.textContent = name === "v_a" || name === "torque" ? `time t [${unit}]` : "";
    }
    setCurve(curves.i_a, r.t, r.i_a);
    setCurve(curves.omega, r.t, r.omega);
    setCurve(curves.v_a, r.t, series.v_a[0]);
    setCurve(curves.torque, r.t, r.tau_m);
    setCurve(curves.tau_L, r.t, r.tauL);
    curves.tau_L.style.display = r.loadTime === null ? "none" : "";
    const [zscale, zunit] = timeUnit(r.zoomSpan);
    zoom.setLimits([0, r.zoomSpan], limits([r.zoomI]), { xscale: zscale });
    zoom.xlabel.textContent = `time t [${zunit}]`;
    setCurve(zoomCurve, r.zoomT, r.zoomI);
    const [tx] = zoom.toPx(r.electricalTimeConstant, 0);
    setAttributes(tauMark, { x1: tx, x2: tx, y1: zoom.top, y2: zoom.top + zoom.height });
    tauText.setAttribute("x", tx + 3);
    tauText.setAttribute("y", zoom.top + 12);
    coil.style.display = r.includeLa ? "" : "none";
    plainWire.style.display = r.includeLa ? "none" : "";
    laNeglected.textContent = r.includeLa ? "" : " neglected";
    laButton.setAttribute("aria-pressed", String(r.includeLa));
    for (const n of MOTOR_NAMES) sliders[n].show(r.p[n]);
    r.currentScale = maxAbs([r.i_a, r.zoomI]);
    Object.assign(root.dataset, { span: r.span, zoomSpan: r.zoomSpan, includeLa: r.includeLa,
      scenario: model.get("scenario"), loadTime: r.loadTime ?? "" });
    for (const n of MOTOR_NAMES) root.dataset[n] = r.p[n];
    show(time);
  }

  function show(t) {
    const s = sample(r, t), fix = (v) => v + 0;          // no "-0" on the page
    for (const key of Object.keys(s)) s[key] = fix(s[key]);
    const ratio = r.electricalTimeConstant / r.motorTimeConstant;
    const values = [
      `${formatG(t, 4)} s`,
      `${eng(s.v_a, "V")}, ${eng(s.i_a, "A")}, ${eng(s.e_b, "V")}`,
      `${eng(s.tau_m, "N·m")}, ${eng(s.tau_L, "N·m")}`,
      `${formatG(s.omega, 4)} rad/s, ${formatG(s.theta, 4)} rad`,
      eng(s.P_elec, "W"),
      eng(s.P_mech, "W"),
      eng(r.electricalTimeConstant, "s") + (r.includeLa ? "" : " (neglected)"),
      eng(r.motorTimeConstant, "s"),
      `${ratio <= S.fair ? "fair" : "not fair"}: τe/τm = ${formatG(ratio, 3)}`,
    ];
    values.forEach((v, i) => { cells[i].textContent = v; });
    const texts = { v_a: eng(s.v_a, "V"), i_a: eng(s.i_a, "A"), e_b: eng(s.e_b, "V"),
      tau: eng(s.tau_m, "N·m"), omega: `${formatG(s.omega, 4)} rad/s`,
      theta: `${formatG(s.theta, 4)} rad`, P_elec: eng(s.P_elec, "W"), P_mech: eng(s.P_mech, "W") };
    for (const [key, text] of Object.entries(texts)) live[key].textContent = text;

    // the current flows clockwise for i_a > 0: out of the source's + terminal, to the
    // right along the top wire; the arrow points that way, its length ∝ |i_a|
    const length = r.currentScale > 0 ? ARROW_MAX * Math.abs(s.i_a) / r.currentScale : 0;
    const direction = length < 0.5 ? "none" : s.i_a > 0 ? "right" : "left";
    current.style.display = direction === "none" ? "none" : "";
    current.dataset.direction = direction;
    if (direction !== "none") {
      const sign = direction === "right" ? 1 : -1, centre = 104;
      const tail = centre - sign * length / 2, tip = centre + sign * length / 2;
      currentLine.setAttribute("x1", tail);
      currentLine.setAttribute("x2", tip);
      currentHead.setAttribute("points", `${tip},${C.top} ${tip - sign * 9},${C.top - 6} ${tip - sign * 9},${C.top + 6}`);
      Object.assign(current.dataset, { tail, tip });
    }

    // the rotor: θ counter-clockwise on the screen, the arc arrow the way ω turns it
    const angle = s.theta;
    indicator.setAttribute("x2", R.cx + (R.r - 6) * Math.cos(angle));
    indicator.setAttribute("y2", R.cy - (R.r - 6) * Math.sin(angle));
    const turning = Math.abs(s.omega) > 1e-9 * Math.max(1, maxAbs([r.omega]));
    rotation.style.display = turning ? "" : "none";
    rotation.dataset.direction = !turning ? "none" : s.omega > 0 ? "ccw" : "cw";
    const [a0, a1] = s.omega > 0 ? [100, 160] : [160, 100];   // degrees, tail to head
    const at = (a) => [R.cx + R.arc * Math.cos(a * Math.PI / 180), R.cy - R.arc * Math.sin(a * Math.PI / 180)];
    const [x0, y0] = at(a0), [x1, y1] = at(a1), sweep = s.omega > 0 ? 0 : 1;
    rotationArc.setAttribute("d", `M${x0},${y0} A${R.arc},${R.arc} 0 0 ${sweep} ${x1},${y1}`);
    const rad = a1 * Math.PI / 180, dir = s.omega > 0 ? 1 : -1;
    const tx = -Math.sin(rad) * dir, ty = -Math.cos(rad) * dir;      // tangent, screen axes
    rotationHead.setAttribute("points", `${x1 + 8 * tx},${y1 + 8 * ty} ${x1 - 5 * ty},${y1 + 5 * tx} ${x1 + 5 * ty},${y1 - 5 * tx}`);

    const [scale] = timeUnit(r.span);
    for (const [name, ax] of Object.entries(axes)) {
      const [px] = ax.toPx(t, 0);
      setAttributes(cursors[name], { x1: px, x2: px, y1: ax.top, y2: ax.top + ax.height });
    }
    timeInput.value = String(Math.round(t / r.h));
    timeShown.textContent = `${formatG(t / scale, 4)} of ${formatG(r.span / scale, 4)} ${timeUnit(r.span)[1]}`;
    timeInput.setAttribute("aria-valuetext", `${formatG(t, 4)} s`);
    Object.assign(root.dataset, { time: t, angle, omega: s.omega, current: s.i_a });
  }

  // ------------------------------------------------------------ playing
  function frame(stamp) {
    frameId = null;
    if (!playing) return;
    if (anchor === null) anchor = { stamp, time };
    time = Math.min(anchor.time + (stamp - anchor.stamp) / 1000 * S.rate, r.span);
    root.dataset.clock = stamp;              // the frame's performance.now() time [ms]
    show(time);
    if (time >= r.span) pause();
    else frameId = requestAnimationFrame(frame);
  }
  function play(from) {
    time = from;
    anchor = null;
    playing = true;
    playButton.setAttribute("aria-pressed", "true");
    playButton.textContent = "❚❚ Pause";
    root.dataset.playing = "true";
    show(time);
    if (frameId === null) frameId = requestAnimationFrame(frame);
  }
  function pause() {
    playing = false;
    if (frameId !== null) cancelAnimationFrame(frameId);
    frameId = null;
    playButton.setAttribute("aria-pressed", "false");
    playButton.textContent = "▶ Play";
    root.dataset.playing = "false";
  }

  const { set, redraw } = ownWrites(model, () => recompute(), { settled: () => announce() });
  for (const n of MOTOR_NAMES) sliders[n].input.addEventListener("input", () => set({ [n]: sliders[n].value() }));
  laButton.addEventListener("click", () => set({ include_La: !model.get("include_La") }));
  voltageButton.addEventListener("click", () => { set({ scenario: "voltage" }); play(0); });
  loadButton.addEventListener("click", () => { set({ scenario: "load" }); play(r.loadTime); });
  playButton.addEventListener("click", () => {
    if (playing) pause();
    else play(time >= r.span ? 0 : time);
  });
  timeInput.addEventListener("input", () => {
    pause();
    time = Math.min(Number(timeInput.value) * r.h, r.span);
    show(time);
  });
  const traits = [...MOTOR_NAMES, "include_La", "scenario"];
  for (const n of traits) model.on(`change:${n}`, redraw);
  pause();
  recompute();
  const announce = readoutAnnouncer(root, table);    // once the moves pause
  return () => {
    pause();
    for (const n of traits) model.off(`change:${n}`, redraw);
  };
}

export default { render };
