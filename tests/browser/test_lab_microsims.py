"""The microsims in a real browser: JupyterLab (started as the README says) in headless
Chromium, each microsim notebook run, every slider, button and toggle used.

After each action the test checks that the plot changed as the student sees it
(a hash of a screenshot of the ``.microsim-plot`` element, the browser's composite
of its PNG background and the inline SVG layers over it, differs from the one
before) and that the
readouts show the right numbers, computed here from the ctrlmodels model with the
slider values read back from the page (noUiSlider's ``aria-valuetext``).  The
widgets answer asynchronously, through the kernel, so each check is retried until
it holds or a few seconds pass.  A screenshot of each microsim goes to
``test-artifacts/lab-<notebook>.png``.

(Notebook 05, rotational systems, has no microsim.)
"""

from __future__ import annotations

import math
import re
import time

import control
import numpy as np
import pytest

import labdriver as lab_driver
from browser import artifact
from ctrlmodels import DCMotor, MassSpringDamper, ParallelRLC, SeriesRLC
from ctrlmodels.microsims._view import eng
from ctrlmodels.microsims.dc_motor import B, LA, LOAD_TORQUE
from labdriver import (button, microsim, play_button, plot_digest, press_slider, readout,
                       settle_plot, slider_value, wait_plot_change)

RETRY_S = 10.0          # how long a readout may take to catch up with the page


@pytest.fixture(scope="module")
def lab():
    notebooks = [lab_driver.NOTEBOOKS / name for name in
                 ("02-series-rlc.ipynb", "04-mass-spring-damper.ipynb", "08-dc-motors.ipynb",
                  "11-analogous-systems.ipynb")]
    with lab_driver.lab_server(notebooks) as server:
        yield server


@pytest.fixture
def open_microsim(lab, browser):
    """``open_microsim(notebook)``: run the notebook in a fresh page; return the microsim's
    output area.  Afterwards: a screenshot, no relevant page errors, kernels shut down."""
    opened = []

    def open_(notebook: str):
        context = browser.new_context(viewport={"width": 1400, "height": 1400})
        page = context.new_page()
        errors = lab_driver.PageErrors(page, lab)
        opened.append((notebook, context, page, errors))
        lab_driver.open_and_run(page, lab, notebook)
        sim = microsim(page)
        sim.scroll_into_view_if_needed()
        return sim

    yield open_
    for notebook, context, page, errors in opened:
        try:
            if page.locator(lab_driver.PLOT).count():
                microsim(page).screenshot(path=artifact(f"lab-{notebook.removesuffix('.ipynb')}.png"))
            assert errors.relevant() == [], f"errors on the page of {notebook}"
        finally:
            context.close()
            lab_driver.shutdown_kernels(lab)


# ---------------------------------------------------------------------- helpers
def eventually(check, *args, timeout: float = RETRY_S):
    """Call ``check(*args)`` until it neither raises AssertionError nor returns False;
    its result.  After ``timeout`` seconds the last failure stands."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            result = check(*args)
            assert result is not False, f"{check.__name__}{args} is False"
            return result
        except AssertionError:
            if time.monotonic() > deadline:
                raise
        time.sleep(0.05)


def assert_readouts(sim, expected: dict[str, str]) -> None:
    """Each readout row whose label starts with a key shows exactly that value."""
    shown = {label: readout(sim, label).first.inner_text().strip() for label in expected}
    assert shown == expected


def readout_numbers(sim, label: str) -> list[float]:
    """The numbers in a readout cell, in order."""
    text = readout(sim, label).first.inner_text().replace("−", "-")
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?", text)]


def close(shown: list[float], expected, rel: float = 2e-3, abs_: float = 1e-9) -> bool:
    return len(shown) == len(expected) and all(
        math.isclose(a, b, rel_tol=rel, abs_tol=abs_) for a, b in zip(shown, expected, strict=True))


def act(sim, action, *args) -> None:
    """Do ``action(*args)`` and wait until the plot's pixels change (from what they were
    once the previous change had settled), then until the plot settles again."""
    settle_plot(sim)
    before = plot_digest(sim)
    action(*args)
    wait_plot_change(sim, before)


def is_active(locator) -> bool:
    return "mod-active" in (locator.get_attribute("class") or "")


def frame_is(sim, frame: int) -> bool:
    return slider_value(sim, "frame") == frame


def pause(sim) -> None:
    """Pause the animation if a button started it (a plot that changes by itself would
    pass every "the plot changed" check)."""
    if play_button(sim, "pause").count():
        play_button(sim, "pause").click()
        eventually(lambda: play_button(sim, "play").count() == 1)
    settle_plot(sim)


def check_player(sim, last_frame: int = 120) -> None:
    """The frame slider, and play, pause, stop and repeat of the Play widget."""
    pause(sim)
    if frame_is(sim, last_frame):                               # the animation ran to its end
        act(sim, press_slider, sim, "frame", "Home")
    act(sim, press_slider, sim, "frame", "End")
    assert frame_is(sim, last_frame)
    act(sim, play_button(sim, "stop").click)
    assert frame_is(sim, 0)
    act(sim, play_button(sim, "play").click)                   # plays: the frames advance
    eventually(lambda: slider_value(sim, "frame") > 0)
    play_button(sim, "pause").click()
    eventually(lambda: play_button(sim, "play").count() == 1)
    assert 0 < slider_value(sim, "frame") < last_frame
    repeat = play_button(sim, "retweet")
    repeat.click()
    assert is_active(repeat)
    repeat.click()
    assert not is_active(repeat)


# ---------------------------------------------------------------------- RLC explorer
RLC_SLIDERS = ("R [Ω]", "L [H]", "C [µF]")


def rlc_readouts(sim) -> dict[str, str]:
    """What the RLC explorer's panel should show for its sliders (log sliders: 10**x)."""
    R, L, C_uF = (10 ** slider_value(sim, name) for name in RLC_SLIDERS)
    model = SeriesRLC(R=R, L=L, C=C_uF * 1e-6)
    m = model.step_metrics()
    return {"R, L, C": f"{eng(R, 'Ω')}, {eng(L, 'H')}, {eng(C_uF * 1e-6, 'F')}",
            "ωn": f"{model.wn:.4g} rad/s", "ζ": f"{model.zeta:.4g}", "damping": model.damping,
            "overshoot": f"{m.overshoot:.2f} %",
            "peak time": "none" if m.peak_time is None else eng(m.peak_time, "s"),
            "settling time": eng(m.settling_time, "s")}


def check_rlc(sim) -> None:
    assert_readouts(sim, rlc_readouts(sim))


def test_rlc_explorer(open_microsim):
    sim = open_microsim("02-series-rlc.ipynb")
    eventually(check_rlc, sim)
    for name, key, times in [("R [Ω]", "ArrowRight", 3), ("L [H]", "ArrowLeft", 2),
                             ("C [µF]", "ArrowRight", 1), ("R [Ω]", "End", 1)]:
        before = slider_value(sim, name)
        act(sim, press_slider, sim, name, key, times)
        assert slider_value(sim, name) > before if key != "ArrowLeft" else \
            slider_value(sim, name) < before
        eventually(check_rlc, sim)
    assert readout(sim, "damping").inner_text() == "overdamped"      # R = 1 kΩ: ζ = 5

    act(sim, button(sim, "Reset").click)                       # back to 100 Ω, 0.1 H, 10 µF
    assert [round(slider_value(sim, name), 6) for name in RLC_SLIDERS] == [2, -1, 1]
    eventually(check_rlc, sim)
    assert readout(sim, "ζ").inner_text() == "0.5"

    toggle = button(sim, "s-plane poles")
    assert is_active(toggle)
    act(sim, toggle.click)                                     # the pole plot goes away
    assert not is_active(toggle)
    act(sim, toggle.click)
    assert is_active(toggle)



def test_a_one_step_move_is_shown_before_the_kernel_answers(lab, browser):
    """The look-ahead in the browser: after a one-step move of R, the kernel's answers
    to the page are held back; one more step still shows the right plot and readouts,
    which the kernel drew ahead.  Then the held answers go through."""
    held, queue = [False], []

    def route(ws):                   # the page's kernel websocket, through this test
        server = ws.connect_to_server()

        def to_page(message):
            if held[0]:
                queue.append((ws, message))
            else:
                ws.send(message)
        server.on_message(to_page)

    context = browser.new_context(viewport={"width": 1400, "height": 1400})
    try:
        page = context.new_page()
        page.route_web_socket(re.compile(r".*/api/kernels/.*/channels.*"), route)
        lab_driver.open_and_run(page, lab, "02-series-rlc.ipynb")
        sim = microsim(page)
        sim.scroll_into_view_if_needed()
        act(sim, press_slider, sim, "R [Ω]", "ArrowRight")     # the kernel draws this one
        eventually(check_rlc, sim)
        lab_driver.wait_idle(page)
        settle_plot(sim)
        before, readouts = plot_digest(sim), rlc_readouts(sim)
        held[0] = True
        press_slider(sim, "R [Ω]", "ArrowRight")
        wait_plot_change(sim, before)
        eventually(check_rlc, sim)
        assert rlc_readouts(sim) != readouts
        deadline = time.monotonic() + RETRY_S     # the kernel did answer: it was held back
        while not any("microsim-layers" in str(m) for _, m in queue):
            assert time.monotonic() < deadline, "the kernel's picture never came"
            page.wait_for_timeout(50)
        held[0] = False
        for ws, message in queue:
            ws.send(message)
        eventually(check_rlc, sim)
        lab_driver.wait_idle(page)
    finally:
        context.close()
        lab_driver.shutdown_kernels(lab)


def test_the_driver_fails_naming_what_it_waited_for(lab, browser):
    """The driver runs cells by command id, not by menu label; a command JupyterLab does
    not have fails in the time given, with its id in the message."""
    page = browser.new_page()
    try:
        page.goto(f"{lab.base}/doc/tree/02-series-rlc.ipynb?token={lab.token}")
        with pytest.raises(AssertionError, match=r"gave up after 2 s waiting for JupyterLab's "
                                                 r"command 'notebook:no-such-command'"):
            lab_driver.run_command(page, "notebook:no-such-command", timeout=2_000)
        assert page.evaluate("() => window.jupyterapp.commands.hasCommand("
                             "'notebook:run-all-cells')")
    finally:
        page.close()
        lab_driver.shutdown_kernels(lab)


def test_a_hidpi_screen_gets_a_sharp_background(lab, browser):
    """On a screen of 2 device pixels per CSS pixel the browser asks for, and shows, a
    background PNG of twice the plot's size in each direction."""
    context = browser.new_context(viewport={"width": 1400, "height": 1400},
                                  device_scale_factor=2)
    try:
        page = context.new_page()
        lab_driver.open_and_run(page, lab, "02-series-rlc.ipynb")
        image = microsim(page).locator(f"{lab_driver.PLOT} img")
        page.wait_for_function("img => img.naturalWidth === 2 * img.clientWidth "
                               "&& img.naturalHeight === 2 * img.clientHeight",
                               arg=image.element_handle(), timeout=RETRY_S * 1e3)
    finally:
        context.close()
        lab_driver.shutdown_kernels(lab)

# ---------------------------------------------------------------------- mass-spring-damper
def check_msd(sim, excitation: str) -> None:
    m, b, k = (slider_value(sim, name) for name in ("m [kg]", "b [N·s/m]", "k [N/m]"))
    model = MassSpringDamper(m=m, b=b, k=k)
    oscillates = model.damping in ("underdamped", "undamped")
    assert_readouts(sim, {
        "m, b, k": f"{m:.3g} kg, {b:.3g} N·s/m, {k:.3g} N/m",
        "ωn": f"{model.wn:.4g} rad/s", "ζ": f"{model.zeta:.4g}", "damping": model.damping,
        "period": f"{model.damped_period:.4g} s" if oscillates else "none (no oscillation)",
        "input": excitation, "static deflection": eng(10.0 / k, "m")})


def test_mass_spring_damper(open_microsim):
    sim = open_microsim("04-mass-spring-damper.ipynb")
    step = "step force 10 N"
    eventually(check_msd, sim, step)
    for name, key, times, damping in [
            ("m [kg]", "ArrowRight", 2, None), ("b [N·s/m]", "ArrowLeft", 5, None),
            ("k [N/m]", "ArrowRight", 3, None), ("b [N·s/m]", "Home", 1, "undamped"),
            ("b [N·s/m]", "End", 1, "underdamped"), ("m [kg]", "Home", 1, "overdamped")]:
        act(sim, press_slider, sim, name, key, times)
        eventually(check_msd, sim, step)
        assert damping is None or readout(sim, "damping").inner_text() == damping
    for name, shown in [("Impulse", "impulse 2 N·s"), ("Reset position", "none (at rest)"),
                        ("Step force", step)]:
        act(sim, button(sim, name).click)
        eventually(check_msd, sim, shown)
    check_player(sim)


# ---------------------------------------------------------------------- DC motor
MOTOR_SLIDERS = {"V": "V_a [V]", "J": "J [kg·m²]", "Ra": "R_a [Ω]", "Kt": "K_t [N·m/A]"}


def check_motor(sim, include_La: bool = True, load: bool = False,
                span: float | None = None) -> float:
    """The DC motor's readouts against the model at the time t the panel shows: from rest,
    a V step at 0 and, with ``load``, a load-torque step at half the plotted ``span``
    (by default t: the last frame).  Returns t."""
    values = {name: slider_value(sim, label) for name, label in MOTOR_SLIDERS.items()}
    V = values.pop("V")
    model = DCMotor(La=LA, B=B, Ke=values["Kt"], **values)
    effect = model.inductance_effect(warn=False)
    assert_readouts(sim, {
        "τe": f"{1e3 * LA / model.Ra:.3g} ms" + ("" if include_La else " (neglected)"),
        "τm": f"{model.tau_m:.4g} s",
        "neglecting": ("fair" if effect.fair else "not fair")
        + f": τe/τm = {effect.ratio:.3g}, step error {100 * effect.step_error:.2g} %"})
    [t] = readout_numbers(sim, "t")
    timepts = np.linspace(0.0, t, 4001)
    load_at = (span or t) / 2
    inputs = {"v_a": np.full_like(timepts, V),
              "tau_L": np.where(timepts >= load_at, LOAD_TORQUE, 0.0) * load}
    system = (model if include_La else model.simplified()).ss(("i_a", "omega"))
    response = control.forced_response(system, timepts,
                                       np.array([inputs[name] for name in system.input_labels]))
    i_a, omega = response.outputs[:, -1]
    torque = model.Kt * i_a
    assert close(readout_numbers(sim, "va, ia, eb"), [V, i_a, model.Ke * omega])
    assert close(readout_numbers(sim, "τ = Kt ia"), [torque, inputs["tau_L"][-1]])
    assert close(readout_numbers(sim, "ω, θ")[:1], [omega])
    assert close(readout_numbers(sim, "Pelec"), [V * i_a])
    assert close(readout_numbers(sim, "Pmech"), [torque * omega])
    return t


def test_dc_motor(open_microsim):
    sim = open_microsim("08-dc-motors.ipynb")
    eventually(check_motor, sim)
    for name, key, times in [("V", "ArrowLeft", 4), ("J", "ArrowRight", 5),
                             ("Ra", "ArrowRight", 6), ("Kt", "ArrowRight", 10),
                             ("J", "Home", 1), ("Ra", "Home", 1), ("Kt", "End", 1)]:
        act(sim, press_slider, sim, MOTOR_SLIDERS[name], key, times)
        eventually(check_motor, sim)
    assert readout(sim, "neglecting").inner_text().startswith("not fair")   # τe/τm ≈ 0.2

    toggle = button(sim, "include L_a")
    act(sim, toggle.click)
    assert not is_active(toggle)
    eventually(check_motor, sim, False)
    act(sim, toggle.click)
    eventually(check_motor, sim, True)

    for name, load in [("Load-torque step", True), ("Step voltage", False)]:
        act(sim, button(sim, name).click)                     # plays from the start ...
        press_slider(sim, "frame", "End")                     # ... to the last frame: t = span
        span = eventually(check_motor, sim, True, load)
        assert frame_is(sim, 120)
        act(sim, press_slider, sim, "frame", "ArrowLeft", 30)
        eventually(check_motor, sim, True, load, span)
        assert readout(sim, "t").inner_text() == f"{0.75 * span:.4g} s"    # frame 90 of 120
    check_player(sim)


# ---------------------------------------------------------------------- analog comparison
def check_analog(sim, analogy: str) -> None:
    """The panel for the sliders: m = 1 kg, b = 2ζωn, k = ωn²; the electrical analog by
    the analogy's rules (force-voltage R = b, L = m, C = 1/k; force-current R = 1/b,
    L = 1/k, C = m)."""
    wn, zeta = 10 ** slider_value(sim, "ω_n [rad/s]"), slider_value(sim, "ζ")
    mech = MassSpringDamper(m=1.0, b=2 * zeta * wn, k=wn**2)
    if analogy == "force-voltage":
        elec, title = SeriesRLC(R=mech.b, L=mech.m, C=1 / mech.k), "impedance"
    else:
        elec, title = ParallelRLC(R=1 / mech.b, L=1 / mech.k, C=mech.m), "mobility"
    assert_readouts(sim, {
        "mechanical": f"m = {mech.m:.4g} kg, b = {mech.b:.4g} N·s/m, k = {mech.k:.4g} N/m",
        "electrical": f"R = {elec.R:.4g} Ω, L = {elec.L:.4g} H, C = {elec.C:.4g} F",
        "ωn": f"{mech.wn:.4g} rad/s (mechanical), {elec.wn:.4g} rad/s (electrical)",
        "ζ": f"{mech.zeta:.4g} (mechanical), {elec.zeta:.4g} (electrical)"})
    shown = sim.locator(".widget-html-content > b", has_text="analogy").inner_text()
    assert shown == f"{analogy} ({title}) analogy"


def test_analog_comparison(open_microsim):
    sim = open_microsim("11-analogous-systems.ipynb")
    eventually(check_analog, sim, "force-voltage")
    for analogy, option in [("force-voltage", None), ("force-current", "Force-current (mobility)"),
                            ("force-voltage", "Force-voltage (impedance)")]:
        if option:
            act(sim, sim.get_by_label(option).check)
            eventually(check_analog, sim, analogy)
        for name, key, times in [("ω_n [rad/s]", "ArrowRight", 4), ("ζ", "ArrowRight", 15),
                                 ("ω_n [rad/s]", "ArrowLeft", 2), ("ζ", "ArrowLeft", 10)]:
            act(sim, press_slider, sim, name, key, times)
            eventually(check_analog, sim, analogy)
    for name in ("Impulse both", "Step both"):
        act(sim, button(sim, name).click)                      # plays from the start
        assert not frame_is(sim, 120)
    pause(sim)
    for name in ("mechanical x(t)", "electrical"):
        toggle = button(sim, name)
        act(sim, toggle.click)                                 # hides that curve
        assert not is_active(toggle)
        act(sim, toggle.click)
        assert is_active(toggle)
    check_player(sim)
