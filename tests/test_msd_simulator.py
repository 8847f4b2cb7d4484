"""The Mass-Spring-Damper Simulator from Python: its reference response and the widget.

Expected numbers come from the chapter's formulas written out here and from a numerical
integration of m x'' + b x' + k x = F.  What the browser draws and plays is checked
against the same reference in tests/browser (microsims/msd.py).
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

from ctrlmodels import MassSpringDamper
from ctrlmodels.microsims import MSDSimulator, msd_response
from ctrlmodels.microsims.msd_simulator import IMPULSE, RANGES, STEP_FORCE, readout_rows

CORNERS = list(itertools.product(RANGES["m"], RANGES["b"], RANGES["k"]))


def integrate(m, b, k, timepts, force=0.0, x0=0.0, v0=0.0):
    def rhs(t, y):
        return [y[1], (force - b * y[1] - k * y[0]) / m]
    sol = solve_ivp(rhs, (0, timepts[-1]), [x0, v0], t_eval=timepts, method="DOP853",
                    rtol=1e-11, atol=1e-13)
    return sol.y


@pytest.mark.parametrize("m, b, k", CORNERS)
def test_readouts_at_slider_corners(m, b, k):
    r = MSDSimulator(m=m, b=b, k=k).readouts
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
    assert r["static_deflection"] == pytest.approx(STEP_FORCE / k)


@pytest.mark.parametrize("m, b, k", CORNERS)
@pytest.mark.parametrize("excitation", ["step", "impulse"])
def test_response_matches_integration(m, b, k, excitation):
    r = msd_response(MassSpringDamper(m=m, b=b, k=k), excitation)
    if excitation == "step":
        x, v = integrate(m, b, k, r.timepts, force=STEP_FORCE)
    else:                                   # an impulse I from rest gives v(0+) = I/m
        x, v = integrate(m, b, k, r.timepts, v0=IMPULSE / m)
    assert np.allclose(r.x, x, atol=1e-6 * max(1, np.abs(x).max()))
    assert np.allclose(r.v, v, atol=1e-6 * max(1, np.abs(v).max()))


def test_rest_is_no_motion_and_bad_excitation_is_refused():
    r = msd_response(MassSpringDamper(m=1.0, b=0.0, k=100.0), "rest")
    assert not r.x.any() and not r.v.any()
    with pytest.raises(ValueError, match="excitation must be one of rest, step, impulse"):
        msd_response(MassSpringDamper(m=1.0, b=0.0, k=100.0), "ramp")


def test_undamped_impulse_from_the_closed_form():
    # m = 1 kg, k = 100 N/m, b = 0: x = (I/(m wn)) sin(wn t), wn = 10 rad/s
    r = msd_response(MassSpringDamper(m=1.0, b=0.0, k=100.0), "impulse")
    assert r.damping == "undamped"
    assert r.period == pytest.approx(2 * math.pi / 10.0)
    assert np.allclose(r.x, IMPULSE / 10 * np.sin(10 * r.timepts), atol=1e-12)
    assert np.allclose(r.v, IMPULSE * np.cos(10 * r.timepts), atol=1e-11)


def test_hand_worked_default_panel():
    # m = 2 kg, b = 4 N·s/m, k = 50 N/m: wn = 5 rad/s, zeta = 4/(2·10) = 0.2,
    # wd = 5·sqrt(0.96) = 4.899 rad/s, T = 2π/wd = 1.283 s, F/k = 10/50 m = 200 mm
    assert MSDSimulator().readout_rows() == [
        ("m, b, k", "2 kg, 4 N·s/m, 50 N/m"), ("ωn = √(k/m)", "5 rad/s"),
        ("ζ = b/(2√(km))", "0.2"), ("damping", "underdamped"),
        ("period T = 2π/ωd", "1.283 s"), ("input", "step force 10 N"),
        ("static deflection F/k", "200 mm")]


def test_update_reset_and_buttons():
    sim = MSDSimulator()
    sim.update(m=8.0, k=200.0)
    assert sim.readouts["wn"] == pytest.approx(5.0)
    rows = dict(sim.readout_rows())
    assert rows["m, b, k"] == "8 kg, 4 N·s/m, 200 N/m"
    assert rows["static deflection F/k"] == "50 mm"
    sim.apply("impulse")
    assert sim.excitation == "impulse" and dict(sim.readout_rows())["input"] == "impulse 2 N·s"
    sim.reset_position()
    assert dict(sim.readout_rows())["input"] == "none (at rest)"
    assert not sim.response_data.x.any()
    sim.reset()
    assert (sim.m, sim.b, sim.k) == (2.0, 4.0, 50.0)


def test_critical_b_reaches_critical_damping():
    # 2 sqrt(k m) at m = 2 kg, k = 50 N/m is 20 N·s/m, the b slider's end
    sim = MSDSimulator(b=20.0)
    assert sim.readouts["damping"] == "critically damped"
    assert dict(sim.readout_rows())["period T = 2π/ωd"] == "none (no oscillation)"
    assert "criticalB: ({m, b, k}) => (2*Math.sqrt(k)*Math.sqrt(m))" in MSDSimulator.physics()


@pytest.mark.parametrize("values, match", [
    ({"m": 0.4}, "m must be between 0.5 and 10 kg on this microsim, got 0.4"),
    ({"b": -1.0}, "b must be between 0 and 20 N·s/m"),
    ({"k": 250.0}, "k must be between 10 and 200 N/m"),
    ({"k": float("nan")}, "k must be between"),
])
def test_out_of_range_values_are_refused_and_nothing_is_set(values, match):
    sim = MSDSimulator()
    with pytest.raises(ValueError, match=re.escape(match) if "got" in match else match):
        sim.update(**{"k": 60.0, **values} if "k" not in values else {"m": 5.0, **values})
    assert (sim.m, sim.k) == (2.0, 50.0)              # checked before any is set
    with pytest.raises(ValueError, match=match):
        MSDSimulator(**values)


def test_bad_names_and_excitations_are_refused():
    with pytest.raises(TypeError, match="update\\(\\) takes m, b, k; got 'R'"):
        MSDSimulator().update(R=3)
    with pytest.raises(ValueError, match="excitation must be one of step, impulse, got 'ramp'"):
        MSDSimulator().apply("ramp")
    with pytest.raises(ValueError, match="excitation must be one of rest, step, impulse"):
        MSDSimulator(excitation="ramp")


def test_display_bundle_has_the_live_widget_and_a_picture_with_alt_text():
    sim = MSDSimulator(m=1.0, b=0.0, k=100.0, excitation="impulse")
    data, _ = sim._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in data
    assert data["text/plain"].startswith("Mass-Spring-Damper Simulator: m = 1 kg, b = 0 N·s/m")
    img = re.fullmatch(r'<img class="microsim-static" alt="([^"]+)" data-microsim="([^"]+)" '
                       r'style="max-width:100%" src="data:image/png;base64,([^"]+)"/>',
                       data["text/html"])
    assert img, data["text/html"][:300]
    alt, description, png = (html.unescape(g) for g in img.groups())
    assert "an impulse of 2 N·s" in alt and "undamped" in alt and "0.6283 s" in alt
    assert json.loads(description) == {
        "class": "ctrlmodels.microsims.msd_simulator.MSDSimulator",
        "values": {"m": 1.0, "b": 0.0, "k": 100.0, "excitation": "impulse"}}
    assert MSDSimulator(**json.loads(description)["values"]).excitation == "impulse"
    assert Image.open(io.BytesIO(base64.b64decode(png))).size[0] > 500


def test_the_view_gets_the_physics_from_the_laws_and_plays_in_real_time():
    sim = MSDSimulator()
    esm = sim._esm
    assert "A: [[0, 1], [-k/m, -b/m]]" in esm            # sympy's printing of the laws
    assert "class MassSpringDamperDrawing" in esm and "requestAnimationFrame" in esm
    assert sim.settings_["speed"] == 1.0
    assert sim.settings_["readout_labels"] == [label for label, _ in readout_rows(
        sim.response_data)]
