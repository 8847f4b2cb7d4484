"""DC Motor Model Visualization: every control, and the page against the Python model at
200 and more parameter points (random slider positions with La on and off and both
scenarios, the corners), the current's arrow, the rotor's angle while playing, the
zoomed current and the keyboard."""

from __future__ import annotations

import itertools
import json
import math
import time

import numpy as np

from ctrlmodels.microsims.dc_motor import (DEFAULTS, PLAYBACK_RATE, RANGES, STEPS, live_labels,
                                           motor, motor_response, needed_span, readout_rows)

from .common import close_to_reference, evaluate, install

NAMES = ("V", "J", "Ra", "Kt")
POSITIONS = {n: round((RANGES[n][1] - RANGES[n][0]) / STEPS[n]) for n in NAMES}
RANDOM_POINTS = 200
CURVES = ("i_a", "omega", "v_a", "torque", "tau_L", "zoom-i_a")

# one pass over many settings in the page; returns what it shows after each
OBSERVE_JS = """
([root, settings]) => settings.map((setting) => {
  const m = window.__microsim;
  if (setting.La !== undefined && (root.dataset.includeLa === "true") !== setting.La) {
    m.click(root, "inductance");
  }
  if (setting.click) m.click(root, setting.click);
  for (const [name, position] of Object.entries(setting.slide || {})) m.slide(root, name, position);
  const arrow = root.querySelector(".current-arrow"), line = arrow.querySelector("line");
  const indicator = root.querySelector(".indicator");
  const terminal = (name) =>
    Number(root.querySelector(`[data-terminal="${name}"]`).getAttribute("y"));
  const d = root.dataset;
  return {
    values: Object.fromEntries(["V", "J", "Ra", "Kt"].map((n) => [n, Number(d[n])])),
    include_La: d.includeLa === "true", scenario: d.scenario, span: Number(d.span),
    zoom_span: Number(d.zoomSpan), time: Number(d.time), angle: Number(d.angle),
    curves: Object.fromEntries(CURVES.map((c) => [c, m.curve(root.querySelector(`path.${c}`))])),
    tau_L_shown: root.querySelector("path.tau_L").style.display !== "none",
    cells: m.cells(root),
    live: Object.fromEntries([...root.querySelectorAll("[data-live]")].map(
      (t) => [t.dataset.live, t.textContent])),
    arrow: { direction: arrow.dataset.direction, shown: arrow.style.display !== "none",
      x1: Number(line.getAttribute("x1")), x2: Number(line.getAttribute("x2")),
      y: Number(line.getAttribute("y1")) },
    plus_above: terminal("source-plus") < terminal("source-minus"),
    top_wire: root.querySelector("path.wire").getAttribute("d"),
    indicator: ["x1", "y1", "x2", "y2"].map((a) => Number(indicator.getAttribute(a))),
    rotation: root.querySelector(".rotation").dataset.direction,
    la_pressed: root.querySelector('button[data-action="inductance"]').getAttribute("aria-pressed"),
  };
})
""".replace("CURVES", json.dumps(CURVES))


def settings_to_try(rng: np.random.Generator) -> list[dict]:
    corners = [{"slide": dict(zip(NAMES, c, strict=True)), "La": la, "click": sc}
               for c in itertools_product([(0, POSITIONS[n]) for n in NAMES])
               for la in (True, False) for sc in ("voltage", "load")]
    randoms = []
    for k in range(RANDOM_POINTS):
        setting = {"slide": {n: int(rng.integers(0, POSITIONS[n] + 1)) for n in NAMES},
                   "La": bool(rng.integers(2))}
        if k % 3 == 0:
            setting["click"] = ("voltage", "load")[int(rng.integers(2))]
        if k % 4 == 1:                               # a time in the window, by its slider
            setting["slide"]["time"] = int(rng.integers(0, 801))
        randoms.append(setting)
    return corners + randoms


def itertools_product(ranges):
    return itertools.product(*ranges)


def drawn_angle(indicator) -> float:
    """The rotor indicator's angle [rad], counter-clockwise on the screen."""
    x1, y1, x2, y2 = indicator
    return math.atan2(y1 - y2, x2 - x1)


def wrapped(a: float) -> float:
    return math.remainder(a, 2 * math.pi)


def check_observation(seen: dict) -> None:
    v = seen["values"]
    model = motor(**v)
    where = (f"at V = {v['V']!r} V, J = {v['J']!r}, Ra = {v['Ra']!r}, Kt = {v['Kt']!r}, "
             f"La {'on' if seen['include_La'] else 'off'}, {seen['scenario']}, "
             f"t = {seen['time']!r}")
    r = motor_response(model, v["V"], seen["include_La"], seen["scenario"], span=seen["span"])
    needed = needed_span(r.plant)
    assert needed * (1 - 1e-12) <= seen["span"] <= 3 * needed, where
    assert seen["zoom_span"] == r.zoom_span, where
    assert seen["la_pressed"] == str(seen["include_La"]).lower(), where
    reference = {"i_a": r.i_a, "omega": r.omega, "v_a": r.v_a, "torque": r.torque,
                 "tau_L": r.tau_L, "zoom-i_a": r.zoom_i_a}
    scale = {"torque": max(np.abs(r.torque).max(), np.abs(r.tau_L).max()),
             "tau_L": max(np.abs(r.torque).max(), np.abs(r.tau_L).max()),
             "zoom-i_a": np.abs(r.zoom_i_a).max()}
    for name in CURVES:
        t, y = seen["curves"][name]
        times = r.zoom_timepts if name == "zoom-i_a" else r.timepts
        close_to_reference(t, times, times[-1], f"time axis of {name} {where}")
        full = max(scale.get(name, np.abs(reference[name]).max()), 1e-9)
        close_to_reference(y, reference[name], full, f"{name} {where}")
    assert seen["tau_L_shown"] == (seen["scenario"] == "load"), where
    t = seen["time"]
    assert seen["cells"] == [value for _, value in readout_rows(r, t)], where
    assert seen["live"] == live_labels(r, t), where
    s = r.at(t)
    # the current's arrow: with the source's + on top the current leaves it upwards and
    # flows clockwise, so along the top wire it points right for i_a > 0, left for i_a < 0
    assert seen["plus_above"], where
    assert seen["top_wire"].startswith("M60,100 V40 H"), where
    arrow = seen["arrow"]
    scale_i = max(np.abs(r.i_a).max(), np.abs(r.zoom_i_a).max())
    if scale_i > 0 and 56 * abs(s["i_a"]) / scale_i >= 0.5:
        assert arrow["shown"] and arrow["y"] == 40, where
        assert arrow["direction"] == ("right" if s["i_a"] > 0 else "left"), where
        assert np.sign(arrow["x2"] - arrow["x1"]) == np.sign(s["i_a"]), where
    else:
        assert not arrow["shown"] and arrow["direction"] == "none", where
    # the rotor: drawn at the model's angle θ(t)
    # (to 1e-10 of the angle turned: θ reaches 4e5 rad, and the page's matrix exponential
    # and scipy's differ in the last bits, summed over 800 steps)
    tolerance = 1e-10 * abs(s["theta"]) + 1e-9
    assert abs(wrapped(drawn_angle(seen["indicator"]) - s["theta"])) < tolerance, where
    assert abs(seen["angle"] - s["theta"]) < tolerance, where
    if seen["rotation"] != "none":
        assert seen["rotation"] == ("ccw" if s["omega"] > 0 else "cw"), where


def check_surge(page, root) -> None:
    """At the default motor the zoomed current rises from 0, peaks and decays with La; it
    jumps to V/Ra and only decays without; the La toggle switches between the two."""
    handle = root.element_handle()
    page.evaluate("([root]) => { const m = window.__microsim;"
                  " for (const [n, k] of Object.entries(%s)) m.slide(root, n, k); }"
                  % {n: round((DEFAULTS[n] - RANGES[n][0]) / STEPS[n]) for n in NAMES}, [handle])
    curves = {}
    for include in (True, False):
        if (root.evaluate("el => el.dataset.includeLa") == "true") != include:
            root.locator('button[data-action="inductance"]').click()
        _, y = page.evaluate("([root]) => window.__microsim.curve("
                             "root.querySelector('path.zoom-i_a'))", [handle])
        curves[include] = np.array(y)
    full, simple = curves[True], curves[False]
    peak = int(np.argmax(full))
    assert full[0] == 0 and 0 < peak < len(full) - 1 and full[-1] < full[peak], "no surge"
    assert math.isclose(simple[0], DEFAULTS["V"] / DEFAULTS["Ra"], rel_tol=1e-9)
    assert np.all(np.diff(simple) < 0)
    assert np.abs(full - simple).max() > 0.5 * simple[0], "the La toggle changes the zoom"


PLAY_JS = """
async ([root, frames]) => {
  const out = [];
  await new Promise((done) => {
    const step = (stamp) => {
      const i = root.querySelector(".indicator");
      out.push({ stamp, now: performance.now(), time: Number(root.dataset.time),
        clock: Number(root.dataset.clock), playing: root.dataset.playing,
        indicator: ["x1", "y1", "x2", "y2"].map((a) => Number(i.getAttribute(a))) });
      if (out.length < frames) requestAnimationFrame(step); else done();
    };
    requestAnimationFrame(step);
  });
  return out;
}
"""


def check_playing(page, root, slide: dict, button: str) -> int:
    """Play: the model time shown advances PLAYBACK_RATE model seconds per on-screen
    second, and the drawn angle by ω(t)·PLAYBACK_RATE per on-screen second."""
    handle = root.element_handle()
    page.evaluate("([root, slide]) => { for (const [n, k] of Object.entries(slide))"
                  " window.__microsim.slide(root, n, k); }", [handle, slide])
    root.locator(f'button[data-action="{button}"]').click()
    frames = evaluate(page, PLAY_JS, [handle, 90])
    root.locator('button[data-action="play"]').click()          # pause
    assert root.evaluate("el => el.dataset.playing") == "false"
    d = root.evaluate("el => ({...el.dataset})")
    v = {n: float(d[n]) for n in NAMES}
    r = motor_response(motor(**v), v["V"], d["includeLa"] == "true", d["scenario"],
                       span=float(d["span"]))
    frames = [f for f in frames if f["playing"] == "true"]
    assert len(frames) > 10, f"the animation plays: {len(frames)} frames"
    pairs = 0
    for a, b in itertools.pairwise(frames):
        dt_screen = (b["clock"] - a["clock"]) / 1000
        assert math.isclose(b["time"] - a["time"], PLAYBACK_RATE * dt_screen, abs_tol=1e-9)
        assert abs(b["stamp"] - b["clock"]) < 1e-6 and b["now"] >= b["clock"]
        if dt_screen > 0:
            # Simpson's rule over the frame: the mean of ω(t) times the model time passed
            w = [r.at(t)["omega"] for t in (a["time"], (a["time"] + b["time"]) / 2, b["time"])]
            expected = (w[0] + 4 * w[1] + w[2]) / 6 * PLAYBACK_RATE * dt_screen
            turned = wrapped(drawn_angle(b["indicator"]) - drawn_angle(a["indicator"]))
            if abs(expected) < 0.9 * math.pi:      # a slow frame may turn it more than π
                pairs += 1
                assert abs(turned - expected) <= 1e-6 * abs(expected) + 1e-9, (a, b, turned)
        theta = r.at(b["time"])["theta"]
        assert abs(wrapped(drawn_angle(b["indicator"]) - theta)) < 1e-10 * abs(theta) + 1e-9
    assert pairs >= 10, f"only {pairs} frames turned the rotor less than π"
    elapsed = (frames[-1]["now"] - frames[0]["now"]) / 1000
    shown = frames[-1]["time"] - frames[0]["time"]
    # against the wall clock, within how late a frame's callback ran after its stamp
    late = max(f["now"] - f["stamp"] for f in frames) / 1000
    assert abs(shown - PLAYBACK_RATE * elapsed) <= PLAYBACK_RATE * (0.02 * elapsed + late), \
        (shown, elapsed, late)
    return len(frames)


def check_keyboard(page, root) -> None:
    """Every control answers the keyboard."""
    v = root.locator('input[data-name="V"]')
    before = float(root.evaluate("el => el.dataset.V"))
    v.focus()
    page.keyboard.press("ArrowLeft")
    assert float(root.evaluate("el => el.dataset.V")) == before - STEPS["V"]
    toggle = root.locator('button[data-action="inductance"]')
    state = toggle.get_attribute("aria-pressed")
    toggle.focus()
    page.keyboard.press("Enter")
    assert toggle.get_attribute("aria-pressed") != state
    page.keyboard.press("Space")
    assert toggle.get_attribute("aria-pressed") == state
    root.locator('button[data-action="load"]').focus()
    page.keyboard.press("Enter")
    assert root.evaluate("el => el.dataset.scenario") == "load"
    assert root.evaluate("el => el.dataset.playing") == "true"
    play = root.locator('button[data-action="play"]')
    play.focus()
    page.keyboard.press("Space")
    assert root.evaluate("el => el.dataset.playing") == "false"
    time_slider = root.locator('input[data-name="time"]')
    time_slider.focus()
    page.keyboard.press("Home")
    assert float(root.evaluate("el => el.dataset.time")) == 0.0
    page.keyboard.press("ArrowRight")
    assert math.isclose(float(root.evaluate("el => el.dataset.time")),
                        float(root.evaluate("el => el.dataset.span")) / 800, rel_tol=1e-12)
    root.locator('button[data-action="voltage"]').focus()
    pressed = time.monotonic()
    page.keyboard.press("Enter")
    assert root.evaluate("el => el.dataset.scenario") == "voltage"
    shown = float(root.evaluate("el => el.dataset.time"))        # played again from 0
    assert shown <= PLAYBACK_RATE * (time.monotonic() - pressed) + 1e-3, shown


def check(page, root) -> int:
    """Drive every control of the microsim in ``root``; return the points compared."""
    install(page)
    handle = root.element_handle()
    rng = np.random.default_rng(20261218)
    settings = settings_to_try(rng)
    seen = []
    for start in range(0, len(settings), 40):      # in batches: no frame runs inside one
        seen += evaluate(page, OBSERVE_JS, [handle, settings[start:start + 40]])
        root.locator('button[data-action="play"]').evaluate(
            "b => { if (b.getAttribute('aria-pressed') === 'true') b.click(); }")
    for observation in seen:
        check_observation(observation)
    combos = {(s["include_La"], s["scenario"]) for s in seen}
    assert len(combos) == 4, combos
    check_surge(page, root)
    check_playing(page, root, {n: round((DEFAULTS[n] - RANGES[n][0]) / STEPS[n]) for n in NAMES},
                  "voltage")
    check_playing(page, root, {"V": POSITIONS["V"], "J": 0, "Ra": 0, "Kt": 0}, "load")  # 400 rad/s
    check_keyboard(page, root)
    return len(seen)
