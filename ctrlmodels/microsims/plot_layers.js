// The SVG layers of a microsim's plot (the kernel's `value`), and the look-ahead:
// the pictures and readouts the kernel has already drawn for one step either way
// of the slider last moved.  When the student moves that slider by one step, the
// browser shows the step at once, without waiting for the kernel; the kernel's own
// picture of it, when it arrives, is the same.  Anything else waits for the kernel.

const REF = "IPY_MODEL_";

// same value up to rounding: the browser's slider and Python may differ in the last bits
const same = (a, b) => Math.abs(a - b) <= 1e-9 * Math.max(Math.abs(a), Math.abs(b));

async function render({ model, el }) {
  let shown = null;
  const show = (html) => {
    if (html !== shown) {
      el.innerHTML = html;
      shown = html;
    }
  };
  show(model.get("value"));
  model.on("change:value", () => show(model.get("value")));
  // a HiDPI screen: ask for a background with as many pixels (at most 3 per CSS pixel)
  const ratio = Math.min(3, Math.max(1, Math.round(4 * (window.devicePixelRatio || 1)) / 4));
  if (ratio !== model.get("pixel_ratio")) {
    model.set("pixel_ratio", ratio);
    model.save_changes();
  }

  // the widgets named in `sliders` and `readouts` ("IPY_MODEL_<id>")
  const widget = (ref) => model.widget_manager.get_model(ref.slice(REF.length));
  let sliders, readouts;
  try {
    [sliders, readouts] = await Promise.all(
      ["sliders", "readouts"].map((name) => Promise.all(model.get(name).map(widget))));
  } catch (error) {        // a front end that cannot look widgets up: the kernel draws all
    console.warn("microsim: no look-ahead here,", error);
    return;
  }
  // what the kernel shows now, the picture a look-ahead starts from
  const now = () => model.get("value") + readouts.map((r) => r.get("value")).join("");

  const moved = sliders.map((slider, index) => () => {
    const ahead = model.get("ahead");
    if (!ahead || ahead.base !== now()) return;        // drawn for another picture
    const value = slider.get("value");
    const step = ahead.steps.find((s) => s.slider === index && same(s.value, value));
    if (!step) return;
    show(step.layers);
    step.readouts.forEach((html, i) => readouts[i].set("value", html));
  });
  sliders.forEach((slider, i) => slider.on("change:value", moved[i]));
  return () => sliders.forEach((slider, i) => slider.off("change:value", moved[i]));
}

export default { render };
