"""The RLC Circuit Response Explorer from Python: its reference response and the widget.

Expected numbers come from the chapter's closed forms written out here and from the
exact solution (matrix exponential) of the circuit's differential equation.  What the
browser draws is checked against the same reference in tests/browser (microsims/rlc.py)
and tests/test_browser_physics.py.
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
from helpers import linear_response
from PIL import Image

from ctrlmodels import SeriesRLC
from ctrlmodels.microsims import RLCExplorer, rlc_step_response
from ctrlmodels.microsims._view import nice_ceiling
from ctrlmodels.microsims.rlc_explorer import RANGES, readout_rows, schematic_template

CORNERS = list(itertools.product(RANGES["R"], RANGES["L"], RANGES["C"]))


def closed_form(R, L, C):
    return 1 / math.sqrt(L * C), R / 2 * math.sqrt(C / L)


def integrate_rlc(R, L, C, timepts):
    """v_C of L C v'' + R C v' + v = 1 (unit step), from rest, solved exactly
    (``helpers.linear_response``) at increasing ``timepts`` from t = 0."""
    A = [[0.0, 1.0], [-1 / (L * C), -R / L]]
    return linear_response(A, [0.0, 1 / (L * C)], [0.0, 0.0], timepts, t0=0.0)[0]


@pytest.mark.parametrize("R, L, C", CORNERS)
def test_response_and_readouts_at_the_slider_corners(R, L, C):
    r = rlc_step_response(SeriesRLC(R=R, L=L, C=C))
    wn, zeta = closed_form(R, L, C)
    assert r.wn == pytest.approx(wn, rel=1e-9)
    assert r.zeta == pytest.approx(zeta, rel=1e-9)
    assert r.damping == ("underdamped" if R < 2 * math.sqrt(L / C) else "overdamped")
    expected_poles = np.sort_complex(np.roots([1, 2 * zeta * wn, wn**2]))
    assert np.allclose(np.sort_complex(r.poles), expected_poles, rtol=1e-6)
    assert np.allclose(r.v_C, integrate_rlc(R, L, C, r.timepts), atol=2e-5)


def test_the_span_shows_enough_of_the_response():
    # at least 4 envelope time constants or 10 periods, whichever is less
    for R, L, C in CORNERS:
        r = rlc_step_response(SeriesRLC(R=R, L=L, C=C))
        wn, zeta = closed_form(R, L, C)
        if zeta < 1:
            wd = wn * math.sqrt(1 - zeta**2)
            assert r.span >= min(4 / (zeta * wn), 10 * 2 * math.pi / wd) * 0.999
        else:
            assert r.span >= 4 / (wn * (zeta - math.sqrt(zeta**2 - 1)))
        assert r.span == nice_ceiling(r.span)


def test_smallest_resistance_peak_and_overshoot():
    R, L, C = 1.0, 0.1, 10e-6
    r = rlc_step_response(SeriesRLC(R=R, L=L, C=C))
    wn, zeta = closed_form(R, L, C)
    wd = wn * math.sqrt(1 - zeta**2)
    assert r.metrics.peak_time == pytest.approx(math.pi / wd, rel=1e-9)
    assert r.metrics.overshoot == pytest.approx(
        100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)), rel=1e-9)


def test_settling_time_is_the_last_exit_from_the_band():
    R, L, C = 60.0, 0.1, 10e-6
    r = rlc_step_response(SeriesRLC(R=R, L=L, C=C))
    timepts = np.linspace(0, r.span, 200001)
    v = integrate_rlc(R, L, C, timepts)
    last_exit = timepts[np.nonzero(np.abs(v - 1) > 0.02)[0][-1]]
    assert r.metrics.settling_time == pytest.approx(last_exit, abs=2 * timepts[1])


def test_readouts_follow_the_parameters():
    explorer = RLCExplorer()
    explorer.update(C=1e-6)
    wn, zeta = closed_form(100.0, 0.1, 1e-6)
    assert explorer.readouts["wn"] == pytest.approx(wn, rel=1e-9)
    assert explorer.readouts["zeta"] == pytest.approx(zeta, rel=1e-9)
    rows = dict(explorer.readout_rows())
    assert rows["ωn = 1/√(LC)"] == f"{wn:.4g} rad/s"
    assert rows["R, L, C"] == "100 Ω, 100 mH, 1 µF"
    explorer.reset()
    assert (explorer.R, explorer.L, explorer.C) == (100.0, 0.1, 10e-6)


def test_hand_worked_default_panel():
    # R = 100 Ω, L = 0.1 H, C = 10 µF: wn = 1/sqrt(1e-6) = 1000 rad/s, zeta = 50·sqrt(1e-4) = 0.5,
    # poles -500 ± j866.0, overshoot exp(-0.5π/sqrt(0.75)) = 16.30 %, peak at π/866.0 = 3.628 ms
    assert readout_rows(rlc_step_response(SeriesRLC(R=100, L=0.1, C=10e-6))) == [
        ("R, L, C", "100 Ω, 100 mH, 10 µF"), ("ωn = 1/√(LC)", "1000 rad/s"),
        ("ζ = (R/2)·√(C/L)", "0.5"), ("damping", "underdamped"),
        ("poles [rad/s]", "-500 − j866; -500 + j866"), ("overshoot", "16.30 %"),
        ("peak time", "3.63 ms"), ("settling time (2 %)", "8.08 ms")]


@pytest.mark.parametrize("values, match", [
    ({"R": 0.5}, "R must be between 1 and 1000 Ω on this microsim, got 0.5"),
    ({"L": 2.0}, "L must be between 0.001 and 1 H"),
    ({"C": 1e-3}, "C must be between 1e-07 and 0.0001 F"),
    ({"R": float("nan")}, "R must be between"),
])
def test_out_of_range_values_are_refused_and_nothing_is_set(values, match):
    explorer = RLCExplorer()
    with pytest.raises(ValueError, match=re.escape(match)):
        explorer.update(**{"R": 7.0, "L": 0.5, **values})
    assert (explorer.R, explorer.L) == (100.0, 0.1)       # all checked before any is set
    with pytest.raises(ValueError, match=match):
        RLCExplorer(**values)


def test_unknown_parameter_is_refused():
    with pytest.raises(TypeError, match="update\\(\\) takes R, L, C; got 'k'"):
        RLCExplorer().update(k=3)
    with pytest.raises(TypeError, match="takes R, L, C; got k"):
        RLCExplorer(k=3)


def test_display_bundle_has_the_live_widget_and_a_picture_with_alt_text():
    explorer = RLCExplorer(R=50.0)
    data, _ = explorer._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in data
    assert data["text/plain"].startswith("RLC Circuit Response Explorer: R = 50 Ω")
    img = re.fullmatch(r'<img class="microsim-static" alt="([^"]+)" data-microsim="([^"]+)" '
                       r'style="max-width:100%" src="data:image/png;base64,([^"]+)"/>',
                       data["text/html"])
    assert img, data["text/html"][:300]
    alt, description, png = img.groups()
    assert "R = 50 Ω" in html.unescape(alt) and "underdamped" in html.unescape(alt)
    assert json.loads(html.unescape(description)) == {
        "class": "ctrlmodels.microsims.rlc_explorer.RLCExplorer",
        "values": {"R": 50.0, "L": 0.1, "C": 1e-05}}
    assert Image.open(io.BytesIO(base64.b64decode(png))).size[0] > 500


def test_the_view_gets_the_physics_from_the_laws_not_a_copy():
    module = RLCExplorer()._esm
    assert "ss: ({R, L, C}) => ({A: [[0, 1/C], [-1/L, -R/L]]" in module    # SeriesRLC's laws
    assert "criticalR: ({R, L, C}) => (2*Math.sqrt(L)/Math.sqrt(C))" in module
    script = module[module.index("// ---- rlc_explorer.js"):]
    assert "Math.sqrt" not in script and "/ (2" not in script     # no formula typed in the view


def test_schematic_has_room_for_its_labels_and_slots_for_the_values():
    svg = schematic_template()
    for name in "RLC":
        assert f'<tspan data-value="{name}"></tspan>' in svg
    x, _, w, _ = map(float, re.search(r'viewBox="([^"]+)"', svg).group(1).split())
    # the source's label ends at x = -21.6 (anchor end): 14 characters of 13 px need ~85 units
    assert x <= -21.6 - 85
    assert x + w >= 98.1 + 80           # "L = 100 mH" starts at x = 98.1
