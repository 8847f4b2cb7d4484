// Plots and drawings as SVG.  Curves are paths in data coordinates (SI units) under
// one transform per axes, so what the page shows is the data itself, to the last bit.

const SVG_NS = "http://www.w3.org/2000/svg";

function svg(tag, attrs = {}, parent = null, text = null) {
  const el = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
  if (text !== null) el.textContent = text;
  if (parent) parent.appendChild(el);
  return el;
}

// set each attribute of `values` on el (a view moves its elements, it does not remake them)
function setAttributes(el, values) {
  for (const [k, v] of Object.entries(values)) el.setAttribute(k, v);
  return el;
}

function html(tag, attrs = {}, parent = null, text = null) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
  if (text !== null) el.textContent = text;
  if (parent) parent.appendChild(el);
  return el;
}

// The keys pressed in a microsim are its own: JupyterLab's notebook would otherwise take
// the arrow keys of a slider (to move between cells) and the Enter of a button.
function ownKeys(root) {
  root.setAttribute("data-lm-suppress-shortcuts", "true");
  root.addEventListener("keydown", (event) => event.stopPropagation());
}

// A view's writes to its model: set(values) sets them and draws at once, and sends them
// to the kernel (when there is one) once the moves pause for `pause` ms, all in one
// message: a message per move keeps the kernel busy, and JupyterLab's toolbar redraws its
// busy/idle indicator twice per move (measured: 4 to 8 ms of every move). redraw is for
// the model's change events, and draws only for a change from elsewhere (Python), not for
// the view's own move a second time.
const SYNC_PAUSE = 200;   // [ms]

function ownWrites(model, draw, { pause = SYNC_PAUSE, settled = () => {} } = {}) {
  let own = false, pending = null;
  const send = () => {
    pending = null;
    model.save_changes();
    settled();
  };
  return {
    set(values) {
      own = true;
      try {
        for (const [key, value] of Object.entries(values)) model.set(key, value);
      } finally {
        own = false;
      }
      draw();
      clearTimeout(pending);
      pending = setTimeout(send, pause);
    },
    redraw() { if (!own) draw(); },
  };
}

// A polite live region in root for screen readers: announce() puts there the rows of the
// readouts table (label cell, value cell) that changed since it last spoke, as
// "label: value. label: value." (a value still COMPUTING waits for the next call).
// The views call it once the moves pause, not on every move.
const COMPUTING = "computing…";       // a readout's text while its value is being computed
const VISUALLY_HIDDEN = "position:absolute;width:1px;height:1px;overflow:hidden;"
  + "clip-path:inset(50%);white-space:nowrap";
function readoutAnnouncer(root, table) {
  const region = html("div", { role: "status", "aria-live": "polite", class: "announce",
    style: VISUALLY_HIDDEN }, root);
  const rows = () => [...table.rows].map((tr) => [tr.cells[0].textContent, tr.cells[1].textContent]);
  let said = rows();
  return function announce() {
    const now = rows(), changed = now.filter(([label, value], i) =>
      value !== COMPUTING && (said[i][0] !== label || said[i][1] !== value));
    said = now.map((row, i) => (row[1] === COMPUTING ? said[i] : row));
    if (changed.length) region.textContent = changed.map(([l, v]) => `${l}: ${v}.`).join(" ");
  };
}

let uniqueId = 0;
const nextId = (stem) => `${stem}-${Date.now().toString(36)}-${uniqueId++}`;

// about `count` round tick values (1, 2, 5 times 10^k apart) covering [lo, hi]
function niceTicks(lo, hi, count = 5) {
  const raw = (hi - lo) / count, power = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * power).find((s) => s >= raw);
  const ticks = [];
  for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) {
    ticks.push(Math.abs(v) < 1e-12 * step ? 0 : v);
  }
  return ticks;
}

// An axes box at (left, top) of size width × height [px] in `parent` (an <svg>)
class Axes {
  constructor(parent, { left, top, width, height, xlabel = "", ylabel = "", title = "",
    labelGap = 44 }) {
    Object.assign(this, { left, top, width, height });
    this.root = svg("g", { class: "axes" }, parent);
    svg("rect", { x: left, y: top, width, height, fill: "white", stroke: "#444" }, this.root);
    this.grid = svg("g", { stroke: "#ddd", "stroke-width": 1 }, this.root);
    this.ticks = svg("g", { "font-size": 11, fill: "#222" }, this.root);
    const clip = nextId("clip");
    const clipPath = svg("clipPath", { id: clip }, svg("defs", {}, this.root));
    svg("rect", { x: left, y: top, width, height }, clipPath);
    this.clipped = svg("g", { "clip-path": `url(#${clip})` }, this.root);
    this.data = svg("g", { class: "data" }, this.clipped);       // data coordinates
    this.overlay = svg("g", {}, this.clipped);                     // pixel coordinates
    this.xlabel = svg("text", { x: left + width / 2, y: top + height + 32, "text-anchor": "middle",
      "font-size": 12 }, this.root, xlabel);
    this.ylabel = svg("text", { transform: `translate(${left - labelGap},${top + height / 2}) rotate(-90)`,
      "text-anchor": "middle", "font-size": 12 }, this.root, ylabel);
    if (title) svg("text", { x: left, y: top - 6, "font-size": 12 }, this.root, title);
  }

  // limits in data units; tick labels are value / xscale (a display unit) via `format`
  setLimits([x0, x1], [y0, y1], { xscale = 1, yscale = 1, format = (v) => formatG(v, 4),
    xticks = null, yticks = null } = {}) {
    this.xlim = [x0, x1];
    this.ylim = [y0, y1];
    const xs = xticks ?? niceTicks(x0 / xscale, x1 / xscale).map((t) => t * xscale);
    const ys = yticks ?? niceTicks(y0 / yscale, y1 / yscale, 4).map((t) => t * yscale);
    const labels = [...xs.map((v) => format(v / xscale)), ...ys.map((v) => format(v / yscale))];
    // most moves keep the limits (a slider that changes no scale): nothing to redraw then
    const key = JSON.stringify([x0, x1, y0, y1, xs, ys, labels]);
    if (key === this.limitsKey) return;
    this.limitsKey = key;
    const sx = this.width / (x1 - x0), sy = -this.height / (y1 - y0);
    this.data.setAttribute("transform",
      `matrix(${sx} 0 0 ${sy} ${this.left - sx * x0} ${this.top + this.height - sy * y0})`);
    const grid = [], ticks = [];
    xs.forEach((v, i) => {
      const [px] = this.toPx(v, y0);
      grid.push(svg("line", { x1: px, x2: px, y1: this.top, y2: this.top + this.height }));
      ticks.push(svg("text", { x: px, y: this.top + this.height + 14, "text-anchor": "middle" },
        null, labels[i]));
    });
    ys.forEach((v, i) => {
      const [, py] = this.toPx(x0, v);
      grid.push(svg("line", { x1: this.left, x2: this.left + this.width, y1: py, y2: py }));
      ticks.push(svg("text", { x: this.left - 5, y: py + 4, "text-anchor": "end" }, null,
        labels[xs.length + i]));
    });
    this.grid.replaceChildren(...grid);
    this.ticks.replaceChildren(...ticks);
  }

  toPx(x, y) {
    const [x0, x1] = this.xlim, [y0, y1] = this.ylim;
    return [this.left + (x - x0) / (x1 - x0) * this.width,
      this.top + this.height - (y - y0) / (y1 - y0) * this.height];
  }

  // a path drawn in data coordinates; set its points with setCurve
  curve(attrs = {}) {
    return svg("path", { fill: "none", "stroke-width": 2, "vector-effect": "non-scaling-stroke",
      "stroke-linejoin": "round", ...attrs }, this.data);
  }
}

// the points (xs[i], ys[i]) as a path, numbers written in full (shortest exact form)
function setCurve(path, xs, ys) {
  let d = "";
  for (let i = 0; i < xs.length; i++) d += `${i ? "L" : "M"}${xs[i]} ${ys[i]}`;
  path.setAttribute("d", d);
}

// the numbers of a path written by setCurve, as [xs, ys] (for tests and benchmarks)
function readCurve(path) {
  const d = path.getAttribute("d") || "";
  const xs = [], ys = [];
  for (const m of d.matchAll(/[ML]([^ ML]+) ([^ML]+)/g)) { xs.push(Number(m[1])); ys.push(Number(m[2])); }
  return [xs, ys];
}

// Model time played from 0 to span() [s] at `speed` model seconds per second of the
// page's clock: show(t) once a frame, t from the frame's own time stamp (a late frame
// shows the time it is painted at); the span is read each frame (a move may change it).
class Playback {
  constructor(show, speed, span) {
    Object.assign(this, { show, speed, span, start: null, request: null });
  }

  get playing() { return this.start !== null; }

  play() {
    this.start = performance.now();
    if (this.request === null) this.request = requestAnimationFrame((now) => this.frame(now));
  }

  stop() {
    this.start = null;
    if (this.request !== null) cancelAnimationFrame(this.request);
    this.request = null;
  }

  frame(now) {
    this.request = null;
    if (this.start === null) return;
    const span = this.span(), t = Math.min((now - this.start) / 1000 * this.speed, span);
    if (t >= span) this.start = null;
    this.show(t);
    if (this.start !== null) this.request = requestAnimationFrame((next) => this.frame(next));
  }
}
