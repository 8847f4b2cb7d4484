// A mass on a spring and a damper to a wall, drawn in SVG (pixel units), for the
// microsims that show a mass-spring-damper.  place() moves the mass and sets the
// force arrows; the spring's zigzag stretches in proportion to the mass's shift.

// a horizontal arrow from (x, y) over dx pixels (hidden when shorter than a pixel)
function setArrow(path, x, y, dx) {
  if (!(Math.abs(dx) >= 1)) { path.style.display = "none"; return; }
  const head = Math.sign(dx) * Math.min(9, Math.abs(dx)), tip = x + dx;
  path.style.display = "";
  path.setAttribute("d", `M${x},${y}L${tip - head},${y}M${tip - head},${y - 5}L${tip},${y}`
    + `L${tip - head},${y + 5}Z`);
}

class MassSpringDamperDrawing {
  // parent: an <svg>; the wall's face at x = wall, the mass's left face at rest at
  // x = rest, the ground at y = ground [px]
  constructor(parent, { wall = 24, rest = 190, ground = 132, width = 64, height = 56,
    reach = 70, labels = true } = {}) {
    Object.assign(this, { wall, rest, ground, width, height, reach });
    const g = this.root = svg("g", { class: "mechanical", stroke: "#222", fill: "none",
      "stroke-width": 1.6 }, parent);
    for (let x = wall - 14; x < rest + width + reach + 40; x += 12) {        // ground hatching
      svg("line", { x1: x, y1: ground + 2, x2: x - 7, y2: ground + 10, "stroke-width": 0.8,
        stroke: "#777" }, g);
    }
    svg("line", { x1: wall - 14, y1: ground + 1, x2: rest + width + reach + 40, y2: ground + 1 }, g);
    for (let y = ground - 100; y < ground; y += 12) {                         // wall hatching
      svg("line", { x1: wall, y1: y, x2: wall - 10, y2: y + 10, "stroke-width": 0.8, stroke: "#777" }, g);
    }
    svg("line", { x1: wall, y1: ground - 104, x2: wall, y2: ground + 1, "stroke-width": 2.4 }, g);
    svg("line", { x1: rest, y1: ground - 112, x2: rest, y2: ground + 12, stroke: "#888",
      "stroke-dasharray": "4 3", "stroke-width": 1, class: "reference" }, g);
    if (labels) svg("text", { x: rest, y: ground - 116, "text-anchor": "middle", fill: "#555",
      stroke: "none", "font-size": 11 }, g, "x = 0");
    this.springY = ground - height + 14;
    this.damperY = ground - 16;
    this.spring = svg("path", { class: "spring" }, g);
    this.cylinder = svg("path", { class: "cylinder" }, g);
    this.piston = svg("path", { class: "piston" }, g);
    this.mass = svg("rect", { class: "mass", y: ground - height, width, height,
      fill: "#9ecae1" }, g);
    this.massLabel = svg("text", { y: ground - height / 2 + 5, "text-anchor": "middle",
      fill: "#222", stroke: "none", "font-size": 14, "font-style": "italic" }, g, "m");
    this.applied = svg("path", { class: "applied-force", stroke: "#d62728", fill: "#d62728",
      "stroke-width": 2.4 }, g);
    this.appliedLabel = svg("text", { fill: "#d62728", stroke: "none", "font-size": 11 }, g);
    this.damperArrow = svg("path", { class: "damper-force", stroke: "#6a3d9a", fill: "#6a3d9a",
      "stroke-width": 2.4 }, g);
    this.damperLabel = svg("text", { fill: "#6a3d9a", stroke: "none", "font-size": 11,
      "text-anchor": "middle" }, g, "b·v");
    // the damper's cylinder, fixed to the wall, open towards the mass
    const y = this.damperY, c0 = wall + 26, c1 = rest - 34;
    this.cylinder.setAttribute("d", `M${wall},${y}L${c0},${y}M${c1},${y - 9}L${c0},${y - 9}`
      + `L${c0},${y + 9}L${c1},${y + 9}`);
    this.cylinderEnds = [c0, c1];
    this.place(0, {});
  }

  // the mass `shift` px right of rest; `applied` and `damper` the force arrows in px
  // (signed, + to the right), `appliedText` the applied arrow's label
  place(shift, { applied = 0, damper = 0, appliedText = "" } = {}) {
    const left = this.rest + shift, y = this.springY, { wall } = this;
    // the zigzag: 2 leads of 12 px, 12 half coils spread evenly over the rest
    const coils = 12, lead = 12, span = left - wall - 2 * lead;
    let d = `M${wall},${y}L${wall + lead},${y}`;
    for (let i = 0; i < coils; i++) {
      d += `L${wall + lead + span * (i + 0.5) / coils},${y + (i % 2 ? 8 : -8)}`;
    }
    d += `L${left - lead},${y}L${left},${y}`;
    this.spring.setAttribute("d", d);
    this.spring.dataset.length = left - wall;
    const [c0, c1] = this.cylinderEnds;
    const plate = Math.min(Math.max(left - 44, c0 + 4), c1 - 2);
    this.piston.setAttribute("d", `M${plate},${this.damperY - 7}L${plate},${this.damperY + 7}`
      + `M${plate},${this.damperY}L${left},${this.damperY}`);
    this.mass.setAttribute("x", left);
    this.mass.dataset.shift = shift;
    this.massLabel.setAttribute("x", left + this.width / 2);
    const mid = this.ground - this.height / 2;
    setArrow(this.applied, left + this.width + 2, mid, applied);
    this.applied.dataset.length = applied;
    this.appliedLabel.setAttribute("x", left + this.width + 6);
    this.appliedLabel.setAttribute("y", mid - 9);
    this.appliedLabel.textContent = Math.abs(applied) >= 1 ? appliedText : "";
    const top = this.ground - this.height - 10, centre = left + this.width / 2;
    setArrow(this.damperArrow, centre, top, damper);
    this.damperArrow.dataset.length = damper;
    this.damperLabel.setAttribute("x", centre + damper / 2);
    this.damperLabel.setAttribute("y", top - 8);
    this.damperLabel.style.display = Math.abs(damper) >= 1 ? "" : "none";
  }
}
