"""RLC Circuit Response Explorer: every control, and the page against the Python model at
200 and more parameter points (random slider positions, the corners, critical damping)."""

from __future__ import annotations

import math

import numpy as np

from ctrlmodels import SeriesRLC, analysis
from ctrlmodels.microsims.rlc_explorer import (DEFAULTS, RANGES, REGIME_COLORS, REGIME_DASHES,
                                               STEPS_PER_DECADE, Y_TOP, readout_rows,
                                               rlc_step_response)

from .common import close_to_reference, evaluate, install

NAMES = ("R", "L", "C")
POSITIONS = {n: round(math.log10(RANGES[n][1] / RANGES[n][0]) * STEPS_PER_DECADE) for n in NAMES}
RANDOM_POINTS = 200

# one pass over many settings in the page; returns what it shows after each
# (the step metrics of light damping are computed once the page is idle: waited for)
OBSERVE_JS = """
async ([root, settings]) => {
 const seen = [];
 for (const setting of settings) {
  const m = window.__microsim;
  for (const [name, position] of Object.entries(setting.slide || {})) m.slide(root, name, position);
  if (setting.click) m.click(root, setting.click);
  const pending = root.dataset.metrics === "pending";
  const waiting = m.cells(root).slice(-3);
  for (let waited = 0; root.dataset.metrics === "pending" && waited < 5000; waited += 5) {
    await new Promise((done) => setTimeout(done, 5));       // (a view that never finishes
  }                                                          // fails on its cells, not hangs)
  const response = root.querySelector("path.response");
  const peak = root.querySelector("path.peak"), settling = root.querySelector("line.settling");
  seen.push({
    values: Object.fromEntries(["R", "L", "C"].map((n) => [n, Number(root.dataset[n])])),
    span: Number(root.dataset.span),
    curve: m.curve(response),
    damping: response.dataset.damping,
    color: response.getAttribute("stroke"),
    dashes: response.getAttribute("stroke-dasharray"),
    cells: m.cells(root),
    poles: [...root.querySelectorAll(".poles path")].map(
      (p) => [Number(p.dataset.re), Number(p.dataset.im)]),
    peak: peak.style.display === "none" ? null : [Number(peak.dataset.t), Number(peak.dataset.y)],
    settling: settling.style.display === "none" ? null : Number(settling.dataset.t),
    critical_enabled: !root.querySelector('button[data-action="critical"]').disabled,
    pending, waiting,
  });
 }
 return seen;
}
"""


def settings_to_try(rng: np.random.Generator) -> list[dict]:
    corners = [{"slide": {"R": r, "L": ell, "C": c}} for r in (0, POSITIONS["R"])
               for ell in (0, POSITIONS["L"]) for c in (0, POSITIONS["C"])]
    randoms = [{"slide": {n: int(rng.integers(0, POSITIONS[n] + 1)) for n in NAMES}}
               for _ in range(RANDOM_POINTS)]
    # critical damping at several L, C (its button), then a slider step either side
    critical = []
    for ell, c in ((50, 100), (100, 150), (0, POSITIONS["C"]), (120, 30)):
        critical += [{"slide": {"L": ell, "C": c}, "click": "critical"}]
    return corners + randoms + critical + [{"click": "reset"}]


def check_observation(seen: dict, full_scale: float) -> None:
    values = seen["values"]
    model = SeriesRLC(**values)
    r = rlc_step_response(model, span=seen["span"])
    where = f"at R = {values['R']!r} Ω, L = {values['L']!r} H, C = {values['C']!r} F"
    assert seen["span"] >= analysis.time_window(r.wn, r.zeta) * (1 - 1e-12), where
    t, v = seen["curve"]
    close_to_reference(t, r.timepts, r.span, f"time axis {where}")
    close_to_reference(v, r.v_C, full_scale, f"v_C {where}")
    assert seen["cells"] == [value for _, value in readout_rows(r)], where
    assert seen["damping"] == r.damping, where
    assert seen["color"] == REGIME_COLORS[r.damping], where
    dashes = REGIME_DASHES[r.damping]
    assert (seen["dashes"] == "none") == (dashes is None), where
    np.testing.assert_allclose(np.array(seen["poles"]) @ [1, 1j], r.poles,
                               rtol=1e-9, atol=1e-9 * r.wn, err_msg=where)
    m = r.metrics
    if r.damping in ("underdamped", "undamped") and m.peak_time <= r.span:
        assert seen["peak"] is not None, where
        assert math.isclose(seen["peak"][0], m.peak_time, rel_tol=1e-9), where
        assert math.isclose(seen["peak"][1], m.peak, rel_tol=1e-9), where
    else:
        assert seen["peak"] is None, where
    if math.isfinite(m.settling_time) and m.settling_time <= r.span:
        assert math.isclose(seen["settling"], m.settling_time, rel_tol=1e-9), where
    else:
        assert seen["settling"] is None, where
    critical_R = 2 * math.sqrt(model.L / model.C)
    assert seen["critical_enabled"] == (RANGES["R"][0] <= critical_R <= RANGES["R"][1]), where


def check(page, root) -> int:
    """Drive every control of the explorer in ``root``; return the points compared."""
    install(page)
    handle = root.element_handle()
    rng = np.random.default_rng(20261217)
    settings = settings_to_try(rng)
    seen = evaluate(page, OBSERVE_JS, [handle, settings])
    full_scale = Y_TOP + 0.05
    for setting, observation in zip(settings, seen, strict=True):
        check_observation(observation, full_scale)
        if setting.get("click") == "critical" and observation["critical_enabled"]:
            assert observation["damping"] == "critically damped", observation["values"]
    assert seen[-1]["values"] == DEFAULTS, "Reset puts R, L and C back"
    # the lightest damping (R low, L high, C low: ζ = 1.6e-4) waits for the idle page, and
    # says so; the defaults (ζ = 0.16) are computed with the move
    lightest = seen[settings.index({"slide": {"R": 0, "L": POSITIONS["L"], "C": 0}})]
    assert lightest["pending"] and lightest["waiting"] == ["computing…"] * 3, lightest["values"]
    assert not seen[-1]["pending"]
    check_keyboard_and_toggle(page, root)
    return len(seen)


def check_keyboard_and_toggle(page, root) -> None:
    """The sliders answer the arrow keys one step at a time; the pole toggle hides and
    shows the inset; everything is reachable with the keyboard."""
    r_slider = root.locator('input[data-name="R"]')
    before = float(_value(root, "R"))
    r_slider.focus()
    page.keyboard.press("ArrowRight")
    after = float(_value(root, "R"))
    assert math.isclose(math.log10(after / before), 1 / STEPS_PER_DECADE, rel_tol=1e-6)
    toggle = root.locator('button[data-action="poles"]')
    toggle.focus()
    page.keyboard.press("Enter")
    assert toggle.get_attribute("aria-pressed") == "false"
    assert not root.locator(".poles").is_visible()
    page.keyboard.press("Space")
    assert toggle.get_attribute("aria-pressed") == "true"
    assert root.locator(".poles").is_visible()
    reset = root.locator('button[data-action="reset"]')
    reset.focus()
    page.keyboard.press("Enter")
    assert float(_value(root, "R")) == DEFAULTS["R"]


def _value(root, name: str) -> float:
    """A parameter's exact value, as the view holds it (its root's data set)."""
    return float(root.evaluate(f"el => el.dataset.{name}"))
