"""The Analogous Systems Comparison from Python: its reference responses and the widget.

The two curves must coincide to numerical precision; each is checked against an
integration of its own differential equation written out here.  What the browser draws
and plays is checked against the same reference in tests/browser (microsims/analog.py).
"""

import base64
import html
import io
import itertools
import json
import math
import re

import numpy as np
import pytest
from PIL import Image
from scipy.integrate import solve_ivp

from ctrlmodels.microsims import AnalogComparison, analog_responses
from ctrlmodels.microsims.analog_comparison import MASS, RANGES, polynomial_text, readout_rows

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
    """Node voltage v and flux linkage λ = L i_L of a parallel RLC after a unit current
    step (KCL)."""
    def rhs(t, y):
        v, i_L = y
        return [(1.0 - v / R - i_L) / C, v / L]
    sol = solve_ivp(rhs, (0, timepts[-1]), [0.0, 0.0], t_eval=timepts, method="DOP853",
                    rtol=1e-11, atol=1e-13)
    return sol.y[0], L * sol.y[1]


def integrate_series_rlc(R, L, C, timepts):
    """Charge q of a series RLC after a unit voltage step (KVL: L q'' + R q' + q/C = 1)."""
    sol = solve_ivp(lambda t, y: [y[1], (1.0 - R * y[1] - y[0] / C) / L], (0, timepts[-1]),
                    [0.0, 0.0], t_eval=timepts, method="DOP853", rtol=1e-11, atol=1e-13)
    return sol.y[0]


@pytest.mark.parametrize("analogy", ["force-voltage", "force-current"])
@pytest.mark.parametrize("wn, zeta", CORNERS)
def test_curves_coincide_and_match_integration(analogy, wn, zeta):
    r = analog_responses(wn, zeta, analogy, "step")
    assert np.allclose(r.x, r.y, rtol=1e-12, atol=1e-15)
    expected = integrate_mass(wn, zeta, r.timepts)
    assert np.allclose(r.x, expected, atol=1e-7 * max(1, np.abs(expected).max()))
    R, L, C = r.electrical.R, r.electrical.L, r.electrical.C
    if analogy == "force-voltage":
        q = integrate_series_rlc(R, L, C, r.timepts)
        assert np.allclose(r.y, q, atol=1e-7 * max(1, np.abs(q).max()))
        assert np.allclose(r.bar, q / C, atol=1e-7 * max(1, np.abs(q / C).max()))   # v_C = q/C
    else:
        v, flux = integrate_parallel_rlc(R, L, C, r.timepts)
        assert np.allclose(r.y, flux, atol=1e-7 * max(1, np.abs(flux).max()))
        assert np.allclose(r.bar, flux, atol=1e-7 * max(1, np.abs(flux).max()))


def test_the_bar_moves_with_the_mass_in_both_analogies():
    # force-current: the bar is λ (in phase with x), not the node voltage v, which is
    # the analog of the velocity and peaks a quarter period earlier
    r = analog_responses(4.0, 0.0, "force-current", "step")
    v, _ = integrate_parallel_rlc(r.electrical.R, r.electrical.L, r.electrical.C, r.timepts)
    assert np.allclose(r.bar, r.x, atol=1e-9)
    assert np.corrcoef(r.bar - r.bar.mean(), v)[0, 1] == pytest.approx(0, abs=0.05)
    assert dict(readout_rows(r))["moving bar"].startswith("flux linkage λ")
    fv = analog_responses(4.0, 0.0, "force-voltage", "step")
    assert np.allclose(fv.bar, 16.0 * fv.x, atol=1e-9)             # v_C = k x, k = 16 N/m


@pytest.mark.parametrize("analogy, expected", [
    ("force-voltage", lambda m, b, k: {"L": m, "R": b, "C": 1 / k}),
    ("force-current", lambda m, b, k: {"C": m, "R": 1 / b, "L": 1 / k}),
])
def test_component_values_follow_the_chapter_mapping(analogy, expected):
    r = AnalogComparison(wn=8.0, zeta=0.5, analogy=analogy).readouts
    m, b, k = MASS, 2 * 0.5 * 8.0 * MASS, 64.0 * MASS
    assert (r["m"], r["b"], r["k"]) == pytest.approx((m, b, k))
    for name, value in expected(m, b, k).items():
        assert r[name] == pytest.approx(value, rel=1e-12)
    assert r["wn_electrical"] == pytest.approx(8.0, rel=1e-12)
    assert r["zeta_electrical"] == pytest.approx(0.5, rel=1e-12)


def test_impulse_into_both():
    r = analog_responses(4.0, 0.1, "force-voltage", "impulse")
    expected = integrate_mass(4.0, 0.1, r.timepts, impulse=True)
    assert np.allclose(r.x, expected, atol=1e-8)
    assert np.allclose(r.y, expected, atol=1e-8)


def test_undamped_force_current_analog_leaves_the_resistor_out():
    # b = 0 maps to 1/R = 0: an open resistor, and the LC tank still matches the mass
    r = analog_responses(2.0, 0.0, "force-current")
    assert r.mechanical.b == 0 and r.electrical.R == math.inf
    assert np.allclose(r.y, integrate_mass(2.0, 0.0, r.timepts), atol=1e-8)
    assert dict(readout_rows(r))["electrical"] == "R = ∞ (open), L = 0.25 H, C = 1 F"


def test_hand_worked_default_panel():
    # m = 1 kg, ωn = 5 rad/s, ζ = 0.2: b = 2ζωn m = 2 N·s/m, k = ωn² m = 25 N/m;
    # series RLC R = 2 Ω, L = 1 H, C = 1/25 F; X/F = Q/V_in = 1/(s² + 2 s + 25)
    assert AnalogComparison().readout_rows() == [
        ("analogy", "force-voltage (impedance)"),
        ("mechanical", "m = 1 kg, b = 2 N·s/m, k = 25 N/m"),
        ("electrical", "R = 2 Ω, L = 1 H, C = 0.04 F"),
        ("ωn", "5 rad/s (mechanical), 5 rad/s (electrical)"),
        ("ζ", "0.2 (mechanical), 0.2 (electrical)"),
        ("X(s)/F(s)", "1 / (s² + 2 s + 25)"), ("Q(s)/V_in(s)", "1 / (s² + 2 s + 25)"),
        ("moving bar", "capacitor voltage v_C = q/C (∝ charge q)")]


def test_polynomial_text():
    assert polynomial_text([1.0, 0.0, 4.0]) == "s² + 4"
    assert polynomial_text([2.5, -1.0, 1.0]) == "2.5 s² − 1 s + 1"
    assert polynomial_text([1.0]) == "1"


def test_update_and_switches():
    sim = AnalogComparison()
    sim.update(wn=3.0, zeta=0.3)
    sim.set_analogy("force-current")
    rows = dict(sim.readout_rows())
    assert rows["analogy"] == "force-current (mobility)"
    assert rows["Λ(s)/I_s(s)"] == rows["X(s)/F(s)"] == "1 / (s² + 1.8 s + 9)"
    sim.apply("impulse")
    assert sim.readouts["excitation"] == "impulse"
    sim.show_electrical = False
    assert sim.state_values() == {"wn": 3.0, "zeta": 0.3, "analogy": "force-current",
                                  "excitation": "impulse", "show_mechanical": True,
                                  "show_electrical": False}
    assert AnalogComparison(**sim.state_values()).state_values() == sim.state_values()
    sim.reset()
    assert (sim.wn, sim.zeta) == (5.0, 0.2)


@pytest.mark.parametrize("call, error, match", [
    (lambda s: s.update(wn=30.0), ValueError, "wn must be between 1 and 20 rad/s"),
    (lambda s: s.update(zeta=-0.1), ValueError, "zeta must be between 0 and 2"),
    (lambda s: s.update(m=1.0), TypeError, "update\\(\\) takes wn, zeta"),
    (lambda s: s.set_analogy("voltage-force"), ValueError,
     "analogy must be one of force-voltage, force-current, got 'voltage-force'"),
    (lambda s: s.apply("ramp"), ValueError, "excitation must be one of step, impulse"),
])
def test_bad_controls_are_refused(call, error, match):
    sim = AnalogComparison()
    with pytest.raises(error, match=match):
        call(sim)
    assert (sim.wn, sim.zeta, sim.analogy, sim.excitation) == (5.0, 0.2, "force-voltage", "step")


def test_display_bundle_has_the_live_widget_and_a_picture_with_alt_text():
    sim = AnalogComparison(zeta=0.0, analogy="force-current")
    data, _ = sim._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in data
    assert data["text/plain"].startswith("Analogous Systems Comparison (force-current)")
    img = re.fullmatch(r'<img class="microsim-static" alt="([^"]+)" data-microsim="([^"]+)" '
                       r'style="max-width:100%" src="data:image/png;base64,([^"]+)"/>',
                       data["text/html"])
    assert img, data["text/html"][:300]
    alt, description, png = (html.unescape(g) for g in img.groups())
    assert "parallel RLC" in alt and "ζ = 0" in alt and "flux linkage" in alt
    assert json.loads(description)["values"] == {
        "wn": 5.0, "zeta": 0.0, "analogy": "force-current", "excitation": "step",
        "show_mechanical": True, "show_electrical": True}
    assert Image.open(io.BytesIO(base64.b64decode(png))).size[0] > 500


def test_the_view_gets_the_physics_from_the_laws():
    esm = AnalogComparison()._esm
    assert "mechanical: ({wn, zeta, m}) => ({m, b: 2*m*wn*zeta, k: m*Math.pow(wn, 2)})" in esm
    assert "ssParallel: ({R, L, C}) => ({A: [[-1/(C*R), -1/C], [1/L, 0]]" in esm
    assert "class MassSpringDamperDrawing" in esm and "requestAnimationFrame" in esm
