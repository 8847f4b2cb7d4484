"""The Analogous Systems Comparison, driven from Python.

The two curves must coincide to numerical precision; each is checked
against an integration of its own differential equation written out here.
"""

import itertools
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ctrlmodels.microsims import AnalogComparison, analog_responses
from ctrlmodels.microsims.analog_comparison import FRAMES, MASS, RANGES

CORNERS = list(itertools.product(RANGES["wn"], RANGES["zeta"]))


def integrate_mass(wn, zeta, timepts, impulse=False):
    """x of m x'' + b x' + k x = f for a unit step force, or a unit impulse (v(0+) = 1/m)."""
    m, b, k = MASS, 2 * zeta * wn * MASS, wn**2 * MASS
    force = 0.0 if impulse else 1.0
    sol = solve_ivp(lambda t, y: [y[1], (force - b * y[1] - k * y[0]) / m], (0, timepts[-1]),
                    [0.0, 1.0 / m if impulse else 0.0], t_eval=timepts, method="DOP853",
                    rtol=1e-11, atol=1e-13)
    return sol.y[0]


def integrate_parallel_rlc(R, L, C, timepts):
    """Flux linkage λ = L i_L of a parallel RLC after a unit current step (KCL)."""
    def rhs(t, y):
        v, i_L = y
        return [(1.0 - v / R - i_L) / C, v / L]
    sol = solve_ivp(rhs, (0, timepts[-1]), [0.0, 0.0], t_eval=timepts, method="DOP853",
                    rtol=1e-11, atol=1e-13)
    return L * sol.y[1]


def integrate_series_rlc(R, L, C, timepts):
    """Charge q of a series RLC after a unit voltage step (KVL: L q'' + R q' + q/C = 1)."""
    sol = solve_ivp(lambda t, y: [y[1], (1.0 - R * y[1] - y[0] / C) / L], (0, timepts[-1]),
                    [0.0, 0.0], t_eval=timepts, method="DOP853", rtol=1e-11, atol=1e-13)
    return sol.y[0]


@pytest.fixture(scope="module")
def sim():
    return AnalogComparison()


@pytest.mark.parametrize("analogy", ["force-voltage", "force-current"])
@pytest.mark.parametrize("wn, zeta", CORNERS)
def test_curves_coincide_and_match_integration(sim, analogy, wn, zeta):
    sim.set_analogy(analogy)
    sim.update(wn=wn, zeta=zeta)
    sim.apply("step")
    r = sim.response_data
    x_line = sim.lines["mechanical"].get_ydata()
    y_line = sim.lines["electrical"].get_ydata()
    assert np.allclose(x_line, y_line, rtol=1e-12, atol=1e-15)
    expected = integrate_mass(wn, zeta, r.timepts)
    assert np.allclose(x_line, expected, atol=1e-7 * max(1, np.abs(expected).max()))
    R, L, C = r.electrical.R, r.electrical.L, r.electrical.C
    circuit = (integrate_series_rlc if analogy == "force-voltage" else integrate_parallel_rlc)(
        R, L, C, r.timepts)
    assert np.allclose(y_line, circuit, atol=1e-7 * max(1, np.abs(circuit).max()))


@pytest.mark.parametrize("analogy, expected", [
    ("force-voltage", lambda m, b, k: {"L": m, "R": b, "C": 1 / k}),
    ("force-current", lambda m, b, k: {"C": m, "R": 1 / b, "L": 1 / k}),
])
def test_component_values_follow_the_chapter_mapping(sim, analogy, expected):
    sim.set_analogy(analogy)
    sim.update(wn=8.0, zeta=0.5)
    r = sim.readouts
    m, b, k = MASS, 2 * 0.5 * 8.0 * MASS, 64.0 * MASS
    assert (r["m"], r["b"], r["k"]) == pytest.approx((m, b, k))
    for name, value in expected(m, b, k).items():
        assert r[name] == pytest.approx(value, rel=1e-12)
    assert r["wn_electrical"] == pytest.approx(8.0, rel=1e-12)
    assert r["zeta_electrical"] == pytest.approx(0.5, rel=1e-12)


def test_switching_analogy_keeps_the_response(sim):
    sim.update(wn=3.0, zeta=0.3)
    sim.set_analogy("force-voltage")
    voltage = sim.lines["electrical"].get_ydata().copy()
    sim.analogy_buttons.value = "force-current"            # the radio buttons
    assert sim.readouts["analogy"] == "force-current"
    assert np.allclose(sim.lines["electrical"].get_ydata(), voltage, rtol=1e-12, atol=1e-15)
    assert "force-current" in sim.panel_html.value


def test_impulse_button_applies_an_impulse_to_both(sim):
    sim.update(wn=4.0, zeta=0.1)
    sim.impulse_button.click()
    r = sim.response_data
    expected = integrate_mass(4.0, 0.1, r.timepts, impulse=True)
    assert np.allclose(sim.lines["mechanical"].get_ydata(), expected, atol=1e-8)
    assert np.allclose(sim.lines["electrical"].get_ydata(), expected, atol=1e-8)
    assert sim.play.playing


def test_toggles_hide_each_curve(sim):
    sim.show_electrical.value = False
    assert not sim.lines["electrical"].get_visible()
    assert sim.lines["mechanical"].get_visible()
    sim.show_electrical.value = True
    sim.show_mechanical.value = False
    assert not sim.lines["mechanical"].get_visible()
    sim.show_mechanical.value = True


@pytest.mark.parametrize("frame", [0, 40, FRAMES - 1])
def test_animation_frame_moves_mass_and_bar(sim, frame):
    sim.set_analogy("force-voltage")
    sim.update(wn=5.0, zeta=0.2)
    sim.apply("step")
    sim.frame_slider.value = frame
    r = sim.readouts
    t = frame * r["span"] / (FRAMES - 1)
    x = integrate_mass(5.0, 0.2, np.array([0.0, t]))[-1] if t else 0.0
    assert r["x"] == pytest.approx(x, abs=1e-8)
    # series RLC: capacitor voltage = q/C = k x for the mapped circuit
    assert r["capacitor_voltage"] == pytest.approx(25.0 * x, abs=1e-7)
    assert sim.bar.get_height() == pytest.approx(r["capacitor_voltage"])


def test_panel_shows_identical_transfer_functions(sim):
    sim.set_analogy("force-voltage")
    sim.update(wn=5.0, zeta=0.2)
    html = sim.panel_html.value
    # 1/(m s² + b s + k) with m = 1 kg, b = 2ζωn = 2 N·s/m, k = ωn² = 25 N/m
    denominator = "<i>s</i><sup>2</sup> + 2 <i>s</i> + 25"
    assert html.count(f"border-top:1px solid'>{denominator}</span>") == 2
    assert "$" not in html and "\\frac" not in html       # HTML, nothing left for MathJax


@pytest.mark.parametrize("call, error, match", [
    (lambda s: s.update(wn=30.0), ValueError, "wn must be between 1 and 20"),
    (lambda s: s.update(zeta=-0.1), ValueError, "zeta must be between 0 and 2"),
    (lambda s: s.update(m=1.0), TypeError, "update\\(\\) takes wn, zeta"),
    (lambda s: s.set_analogy("voltage-force"), ValueError, "analogy must be one of"),
    (lambda s: s.apply("ramp"), ValueError, "excitation must be one of"),
])
def test_bad_controls_are_refused(sim, call, error, match):
    with pytest.raises(error, match=match):
        call(sim)


def test_static_view_has_picture_and_animation(sim):
    html = sim.static_html()
    assert "data:image/png;base64," in html and "<script" in html


def test_undamped_force_current_analog_leaves_the_resistor_out():
    # b = 0 maps to 1/R = 0: an open resistor, and the LC tank still matches the mass
    r = analog_responses(2.0, 0.0, "force-current")
    assert r.mechanical.b == 0
    assert r.electrical.R == math.inf
    expected = integrate_mass(2.0, 0.0, r.timepts)
    assert np.allclose(r.y, expected, atol=1e-8)
