"""The Mass-Spring-Damper Simulator, driven from Python.

Expected numbers come from the chapter's formulas written out here and from
a numerical integration of m x'' + b x' + k x = F.
"""

import itertools
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ctrlmodels import MassSpringDamper
from ctrlmodels.microsims import MSDSimulator, msd_response
from ctrlmodels.microsims.msd_simulator import FRAMES, IMPULSE, RANGES, STEP_FORCE

CORNERS = list(itertools.product(RANGES["m"], RANGES["b"], RANGES["k"]))


def integrate(m, b, k, timepts, force=0.0, x0=0.0, v0=0.0):
    def rhs(t, y):
        return [y[1], (force - b * y[1] - k * y[0]) / m]
    sol = solve_ivp(rhs, (0, timepts[-1]), [x0, v0], t_eval=timepts, method="DOP853",
                    rtol=1e-11, atol=1e-13)
    return sol.y


@pytest.fixture(scope="module")
def sim():
    return MSDSimulator()


@pytest.mark.parametrize("m, b, k", CORNERS)
def test_readouts_at_slider_ends(sim, m, b, k):
    sim.update(m=m, b=b, k=k)
    r = sim.readouts
    wn, zeta = math.sqrt(k / m), b / (2 * math.sqrt(k * m))
    assert r["wn"] == pytest.approx(wn, rel=1e-12)
    assert r["zeta"] == pytest.approx(zeta, rel=1e-12, abs=1e-15)
    expected = ("undamped" if b == 0 else "critically damped" if math.isclose(zeta, 1)
                else "underdamped" if zeta < 1 else "overdamped")   # m=0.5, b=20, k=200: ζ = 1
    assert r["damping"] == expected
    if zeta < 1 and not math.isclose(zeta, 1):
        assert r["period"] == pytest.approx(2 * math.pi / (wn * math.sqrt(1 - zeta**2)), rel=1e-12)
    else:
        assert r["period"] is None


@pytest.mark.parametrize("m, b, k", CORNERS)
@pytest.mark.parametrize("excitation", ["step", "impulse"])
def test_plotted_responses_match_integration(sim, m, b, k, excitation):
    sim.update(m=m, b=b, k=k)
    sim.apply(excitation)
    t_shown, x_shown = sim.lines["position"].get_data()
    _, v_shown = sim.lines["velocity"].get_data()
    timepts = np.asarray(t_shown) * sim.readouts["span"] / t_shown[-1]
    if excitation == "step":
        x, v = integrate(m, b, k, timepts, force=STEP_FORCE)
    else:                                   # an impulse I from rest gives v(0+) = I/m
        x, v = integrate(m, b, k, timepts, v0=IMPULSE / m)
    assert np.allclose(x_shown, x, atol=1e-6 * max(1, np.abs(x).max()))
    assert np.allclose(v_shown, v, atol=1e-6 * max(1, np.abs(v).max()))


def test_chapter_self_check_numbers(sim):
    sim.update(m=2.0, b=4.0, k=50.0)
    assert sim.readouts["wn"] == pytest.approx(5.0)
    assert sim.readouts["zeta"] == pytest.approx(0.2)
    assert sim.readouts["damping"] == "underdamped"
    assert "5 rad/s" in sim.readout_html.value and "0.2" in sim.readout_html.value


def test_step_button_applies_the_step_and_plays(sim):
    sim.reset()
    sim.step_button.click()
    assert sim.readouts["excitation"] == "step"
    assert sim.play.playing and sim.play.value == 0
    assert sim.drawing.arrow.get_visible()


def test_impulse_button_applies_the_impulse(sim):
    sim.update(m=2.0, b=4.0, k=50.0)
    sim.impulse_button.click()
    assert sim.readouts["excitation"] == "impulse"
    _, v = sim.lines["velocity"].get_data()
    assert v[0] == pytest.approx(IMPULSE / 2.0)


def test_reset_button_puts_the_mass_at_rest(sim):
    sim.step_button.click()
    sim.reset_button.click()
    _, x = sim.lines["position"].get_data()
    assert sim.readouts["excitation"] == "rest"
    assert np.all(np.asarray(x) == 0)
    assert sim.drawing.mass.get_x() == 0
    assert not sim.play.playing


@pytest.mark.parametrize("frame", [0, 1, 17, 60, FRAMES - 1])
def test_animation_frames_follow_the_response(sim, frame):
    m, b, k = 2.0, 1.0, 40.0
    sim.update(m=m, b=b, k=k)
    sim.apply("step")
    sim.frame_slider.value = frame                 # what the Play control moves
    span = sim.readouts["span"]
    t = frame * span / (FRAMES - 1)
    x_expected = integrate(m, b, k, np.array([0, t]), force=STEP_FORCE)[0][-1] if t else 0.0
    assert sim.readouts["time"] == pytest.approx(t, rel=1e-12, abs=1e-12)
    assert sim.readouts["x"] == pytest.approx(x_expected, abs=1e-7)
    assert sim.drawing.mass.get_x() == pytest.approx(sim.drawing_shift(x_expected), abs=1e-6)
    spring_x, _ = sim.drawing.spring.get_data()
    assert spring_x[-1] == pytest.approx(sim.drawing.mass.get_x())   # spring ends at the mass
    assert sim.cursors[0].get_xdata()[0] * span / sim.lines["position"].get_xdata()[-1] == \
        pytest.approx(t, rel=1e-12, abs=1e-12)


def test_spring_stretches_in_proportion_to_displacement(sim):
    sim.update(m=2.0, b=4.0, k=50.0)
    sim.apply("step")
    lengths = []
    for frame in (10, 40, 90):
        sim.show_frame(frame)
        spring_x, _ = sim.drawing.spring.get_data()
        lengths.append((spring_x[-1] - spring_x[0], sim.readouts["x"]))
    (l0, x0), (l1, x1), (l2, x2) = lengths
    assert (l1 - l0) / (x1 - x0) == pytest.approx((l2 - l0) / (x2 - x0), rel=1e-9)


def test_updates_in_place(sim):
    fig, line = sim.fig, sim.lines["position"]
    sim.update(k=120.0)
    sim.show_frame(5)
    assert sim.fig is fig and sim.lines["position"] is line


@pytest.mark.parametrize("values, match", [
    ({"m": 0.4}, "m must be between 0.5 and 10"),
    ({"b": -1.0}, "b must be between 0 and 20"),
    ({"k": 250.0}, "k must be between 10 and 200"),
])
def test_out_of_range_values_are_refused(sim, values, match):
    with pytest.raises(ValueError, match=match):
        sim.update(**values)


def test_bad_frame_and_excitation_are_refused(sim):
    with pytest.raises(ValueError, match="frame must be between 0 and"):
        sim.show_frame(FRAMES)
    with pytest.raises(ValueError, match="excitation must be one of step, impulse, got .ramp."):
        sim.apply("ramp")
    with pytest.raises(TypeError, match="takes m, b, k"):
        sim.update(R=3)


def test_static_view_has_picture_and_kernel_free_animation(sim):
    html = sim.static_html()
    assert "data:image/png;base64," in html
    assert "<script" in html and "anim" in html


def test_response_function_needs_no_widgets():
    r = msd_response(MassSpringDamper(m=1.0, b=0.0, k=100.0), "impulse")
    assert r.damping == "undamped"
    assert r.period == pytest.approx(2 * math.pi / 10.0)
    assert r.x[0] == 0 and r.v[0] == pytest.approx(IMPULSE)
