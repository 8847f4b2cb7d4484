"""Mass-Spring-Damper Simulator: every control, the page against the Python model at 200
and more parameter points (random slider positions and excitations, the corners,
critical damping by its button, Reset), and the motion on screen against the clock:
real time, so the on-screen period is 2π/ωd at a light and at a heavy mass."""

from __future__ import annotations

import math

import numpy as np
from playwright.sync_api import expect

from ctrlmodels import MassSpringDamper, analysis
from ctrlmodels.microsims.msd_simulator import (POINTS, RANGES, REGIME_COLORS,
                                                REGIME_DASHES, SPEED, STEP_FORCE, STEPS,
                                                msd_response, readout_rows)

from .common import STRETCH, close_to_reference, evaluate, install, sample_frames

NAMES = ("m", "b", "k")
POSITIONS = {n: round((RANGES[n][1] - RANGES[n][0]) / STEPS[n]) for n in NAMES}
RANDOM_POINTS = 200

# one pass over many settings in the page; returns what it shows after each
OBSERVE_JS = """
([root, settings]) => settings.map((setting) => {
  const m = window.__microsim;
  for (const [name, position] of Object.entries(setting.slide || {})) m.slide(root, name, position);
  if (setting.click) m.click(root, setting.click);
  const x = root.querySelector("path.position"), v = root.querySelector("path.velocity");
  const mass = root.querySelector("rect.mass"), spring = root.querySelector("path.spring");
  const d = root.dataset;
  return {
    values: Object.fromEntries(["m", "b", "k"].map((n) => [n, Number(d[n])])),
    excitation: d.excitation, span: Number(d.span), time: Number(d.time),
    xLimit: Number(d.xLimit), vLimit: Number(d.vLimit), reach: Number(d.reach),
    forceScale: Number(d.forceScale), x: Number(d.x), v: Number(d.v), fb: Number(d.fb),
    position: m.curve(x), velocity: m.curve(v),
    damping: x.dataset.damping, colors: [x.getAttribute("stroke"), v.getAttribute("stroke")],
    dashes: x.getAttribute("stroke-dasharray"),
    cells: m.cells(root),
    shift: Number(mass.dataset.shift), springLength: Number(spring.dataset.length),
    damperArrow: Number(root.querySelector("path.damper-force").dataset.length),
    appliedArrow: Number(root.querySelector("path.applied-force").dataset.length),
    critical_enabled: !root.querySelector('button[data-action="critical"]').disabled,
  };
})
"""

# what a frame shows while it plays
FRAME_RECORD = """{ stamp, now: performance.now(), time: Number(d.time), x: Number(d.x),
      v: Number(d.v), fb: Number(d.fb), playing: d.playing === "true",
      shift: Number(root.querySelector("rect.mass").dataset.shift),
      damper: Number(root.querySelector("path.damper-force").dataset.length) }"""


def settings_to_try(rng: np.random.Generator) -> list[dict]:
    corners = [{"slide": {"m": m, "b": b, "k": k}, "click": click} for m in (0, POSITIONS["m"])
               for b in (0, POSITIONS["b"]) for k in (0, POSITIONS["k"])
               for click in ("step", "impulse")]
    clicks = ["step", "impulse", "reset", None]
    randoms = [{"slide": {n: int(rng.integers(0, POSITIONS[n] + 1)) for n in NAMES},
                "click": clicks[int(rng.integers(0, 4))]} for _ in range(RANDOM_POINTS)]
    # critical damping by its button at several m, k; m = 2, k = 50 has b = 20 on the slider
    critical = [{"slide": {"m": m, "k": k}, "click": "critical"}
                for m, k in ((15, 40), (0, 0), (30, 7), (5, 90), (25, 20), (95, 0), (0, 190))]
    critical.append({"slide": {"m": 50, "k": 150}, "click": "critical"})   # 2√(km) > 20: off
    on_grid = [{"slide": {"m": 15, "k": 40, "b": POSITIONS["b"]}, "click": "step"}]
    return corners + randoms + critical + on_grid + [{"click": "reset"}]


def check_observation(seen: dict) -> None:
    values = seen["values"]
    model = MassSpringDamper(**values)
    r = msd_response(model, seen["excitation"], span=seen["span"], points=POINTS)
    where = f"at m = {values['m']!r} kg, b = {values['b']!r} N·s/m, k = {values['k']!r} N/m, " \
            f"{seen['excitation']}"
    assert seen["span"] >= analysis.time_window(r.wn, r.zeta) * (1 - 1e-12), where
    assert seen["xLimit"] >= np.abs(r.x).max() and seen["vLimit"] >= np.abs(r.v).max(), where
    t, x = seen["position"]
    t_v, v = seen["velocity"]
    close_to_reference(t, r.timepts, r.span, f"time axis {where}")
    close_to_reference(t_v, r.timepts, r.span, f"time axis of v {where}")
    close_to_reference(x, r.x, seen["xLimit"], f"x {where}")
    close_to_reference(v, r.v, seen["vLimit"], f"v {where}")
    assert seen["cells"] == [value for _, value in readout_rows(r)], where
    assert seen["damping"] == r.damping, where
    assert seen["colors"] == [REGIME_COLORS[r.damping]] * 2, where
    assert (seen["dashes"] == "none") == (REGIME_DASHES[r.damping] is None), where
    critical_b = 2 * math.sqrt(model.k * model.m)
    low, high = RANGES["b"]
    slack = 1e-9 * (high - low)
    assert seen["critical_enabled"] == (low - slack <= critical_b <= high + slack), where
    check_frame(seen, model, where)


def check_frame(seen: dict, model: MassSpringDamper, where: str) -> None:
    """The frame shown at its model time: the state, the mass's shift in proportion to x,
    the spring stretched by that shift, the damper's arrow -b·v, the applied force's."""
    at = msd_response(model, seen["excitation"], span=seen["time"], points=2)
    scale = seen["xLimit"]
    assert abs(seen["x"] - at.x[-1]) <= 1e-7 * scale, f"x at t = {seen['time']} {where}"
    assert abs(seen["v"] - at.v[-1]) <= 1e-7 * seen["vLimit"], f"v at t = {seen['time']} {where}"
    assert math.isclose(seen["fb"], model.b * seen["v"], rel_tol=1e-9, abs_tol=1e-12), where
    shift = seen["x"] / scale * seen["reach"]
    assert math.isclose(seen["shift"], shift, rel_tol=1e-9, abs_tol=1e-9), where
    rest_length = seen["springLength"] - seen["shift"]
    assert math.isclose(rest_length, REST_LENGTH, rel_tol=1e-9), where
    assert math.isclose(seen["damperArrow"], -model.b * seen["v"] * seen["forceScale"],
                        rel_tol=1e-9, abs_tol=1e-9), where
    pushed = seen["excitation"] == "step" or (seen["excitation"] == "impulse" and seen["time"] == 0)
    assert math.isclose(seen["appliedArrow"], STEP_FORCE * seen["forceScale"] if pushed else 0,
                        rel_tol=1e-12), where


REST_LENGTH = 176 - 22          # [px] the spring at rest: mass face minus wall, as drawn


def check(page, root) -> int:
    """Drive every control of the simulator in ``root``; return the points compared."""
    install(page)
    handle = root.element_handle()
    rng = np.random.default_rng(20261217)
    settings = settings_to_try(rng)
    seen = evaluate(page, OBSERVE_JS, [handle, settings])
    for setting, observation in zip(settings, seen, strict=True):
        check_observation(observation)
        if setting.get("click") == "critical" and observation["critical_enabled"]:
            assert observation["damping"] == "critically damped", observation["values"]
    assert sum(s.get("click") == "critical" and o["critical_enabled"]
               for s, o in zip(settings, seen, strict=True)) == 7
    on_grid = seen[-2]
    assert on_grid["values"] == {"m": 2.0, "b": 20.0, "k": 50.0}
    assert on_grid["damping"] == "critically damped", "ζ = 1 is on the slider grid"
    assert seen[-1]["excitation"] == "rest" and seen[-1]["x"] == 0
    check_real_time(page, root, handle)
    check_keyboard(page, root)
    return len(seen)


def check_real_time(page, root, handle) -> None:
    """While it plays, model time runs at SPEED × the page's clock, the frames show the
    exact motion, and the drawn mass's maxima are 2π/ωd apart on screen, at m = 1 kg
    and m = 8 kg (k = 100 N/m, b = 0.5 N·s/m)."""
    periods = {}
    for m_position, seconds in ((5, 2.6), (75, 6.2)):
        evaluate(page, OBSERVE_JS, [handle, [{"slide": {"m": m_position, "b": 5, "k": 90}}]])
        values = {n: float(root.evaluate(f"el => el.dataset.{n}")) for n in NAMES}
        model = MassSpringDamper(**values)
        assert (values["b"], values["k"]) == (0.5, 100.0), values
        least = math.ceil(8 * seconds) + 2          # 8 a second: 5 a period at m = 1 kg
        samples = sample_frames(page, handle, "step", seconds, FRAME_RECORD, least)
        playing = [s for s in samples if s["playing"] and s["time"] > 0]
        assert len(playing) >= least - 2, f"{len(playing)} frames in {STRETCH} × {seconds} s"
        stamps = np.array([s["stamp"] for s in playing]) / 1000
        times = np.array([s["time"] for s in playing])
        slope = np.polyfit(stamps, times, 1)[0]
        assert abs(slope - SPEED) <= 1e-6, f"model time runs at {slope} × the page's clock"
        lag = np.array([s["now"] for s in playing]) / 1000 - stamps
        assert np.median(lag) < 0.05, f"frames drawn {np.median(lag):.3f} s late"
        reference = STEP_FORCE / model.k * analysis.second_order_step(model.wn, model.zeta, times)
        assert np.max(np.abs([s["x"] for s in playing] - reference)) <= 1e-9 * reference.max()
        force_scale = float(root.evaluate("el => el.dataset.forceScale"))
        for s in playing:
            assert math.isclose(s["damper"], -s["fb"] * force_scale, rel_tol=1e-9, abs_tol=1e-9)
            if abs(s["v"]) > 1e-3:
                assert np.sign(s["damper"]) == -np.sign(s["v"]), "the damper's arrow opposes v"
        reach = float(root.evaluate("el => el.dataset.reach"))
        x_limit = float(root.evaluate("el => el.dataset.xLimit"))
        shift = np.array([s["shift"] for s in playing])
        assert np.allclose(shift, reference / x_limit * reach, rtol=0, atol=1e-9 * reach), \
            "the drawn mass is where the model's x is"
        # the drawn mass's maxima, each bracketed by the frames either side of it, against
        # the step response's maxima at odd multiples of π/ωd, on the page's clock
        start = stamps[0] - times[0] / SPEED
        brackets = [(stamps[i - 1], stamps[i + 1]) for i in range(1, len(shift) - 1)
                    if shift[i] > shift[i - 1] and shift[i] >= shift[i + 1]]
        # maxima n = 0, 1, 2, ... of the model at (2n + 1) π/ωd, over the whole recording
        count = math.ceil(times[-1] / model.damped_period) + 1
        peaks = start + np.arange(1, 2 * count + 1, 2) * math.pi / model.wd / SPEED
        matched = [[n for n, p in enumerate(peaks) if a <= p <= b] for a, b in brackets]
        assert len(brackets) >= 3 and all(len(m) == 1 for m in matched), \
            f"drawn maxima between {brackets}, the model's at {peaks}"
        # the on-screen period: the bracket centres against their maxima's numbers (a busy
        # machine's frame gap may skip a maximum: its number is then missing, not shifted)
        numbers = np.array([m[0] for m in matched])
        centres = np.array([(a + b) / 2 for a, b in brackets])
        on_screen = float(np.polyfit(numbers, centres, 1)[0])
        width = max(b - a for a, b in brackets)
        assert abs(on_screen - model.damped_period / SPEED) <= width / (numbers[-1] - numbers[0]), \
            f"on-screen period {on_screen:.4f} s, 2π/ωd = {model.damped_period:.4f} s"
        periods[values["m"]] = on_screen
    assert periods[8.0] > 2.5 * periods[1.0], "the heavier mass swings slower on screen"


def check_keyboard(page, root) -> None:
    """Sliders answer the arrow keys one step at a time; the buttons answer Enter and Space."""
    slider = root.locator('input[data-name="m"]')
    before = _value(root, "m")
    slider.focus()
    page.keyboard.press("ArrowRight")
    assert math.isclose(_value(root, "m"), before + STEPS["m"], rel_tol=1e-9)
    page.keyboard.press("ArrowLeft")
    assert _value(root, "m") == before
    for action, key, excitation in (("impulse", "Enter", "impulse"), ("reset", "Space", "rest"),
                                    ("step", "Space", "step")):
        button = root.locator(f'button[data-action="{action}"]')
        button.focus()
        expect(button).to_be_focused()
        page.keyboard.press(key)
        # the click follows the key (Space's on its keyup): waited for, since in JupyterLab
        # the excitation was not yet set when the press returned in two whole runs of four
        # on 2026-12-22, under load (which key, not recorded; the cause not found)
        expect(root).to_have_attribute("data-excitation", excitation, timeout=5000)
    assert root.evaluate("el => el.dataset.playing") == "true", "Step plays the motion"


def _value(root, name: str) -> float:
    return float(root.evaluate(f"el => el.dataset.{name}"))
