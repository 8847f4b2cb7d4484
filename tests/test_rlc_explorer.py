"""The RLC Circuit Response Explorer, driven from Python.

Expected numbers come from the chapter's closed forms written out here and
from a numerical integration of the circuit's differential equation.
"""

import io
import itertools
import math

import numpy as np
import pytest
from PIL import Image
from scipy.integrate import solve_ivp

from ctrlmodels.microsims import RLCExplorer, rlc_step_response
from ctrlmodels.microsims._view import REGIME_COLORS, fast_png, nice_ceiling
from ctrlmodels.microsims.rlc_explorer import RANGES

CORNERS = list(itertools.product(RANGES["R"], RANGES["L"], RANGES["C"]))


def closed_form(R, L, C):
    wn = 1 / math.sqrt(L * C)
    zeta = R / 2 * math.sqrt(C / L)
    return wn, zeta


def integrate_rlc(R, L, C, timepts):
    """v_C of L C v'' + R C v' + v = 1 (unit step), from rest."""
    def rhs(t, y):
        v, dv = y
        return [dv, (1 - v - R * C * dv) / (L * C)]
    sol = solve_ivp(rhs, (0, timepts[-1]), [0, 0], t_eval=timepts, method="Radau",
                    rtol=1e-10, atol=1e-12)
    return sol.y[0]


@pytest.fixture(scope="module")
def explorer():
    return RLCExplorer()


@pytest.mark.parametrize("R, L, C", CORNERS)
def test_readouts_at_slider_corners(explorer, R, L, C):
    explorer.update(R=R, L=L, C=C)
    wn, zeta = closed_form(R, L, C)
    readouts = explorer.readouts
    assert readouts["wn"] == pytest.approx(wn, rel=1e-9)
    assert readouts["zeta"] == pytest.approx(zeta, rel=1e-9)
    assert readouts["damping"] == ("underdamped" if R < 2 * math.sqrt(L / C) else "overdamped")
    expected_poles = np.sort_complex(np.roots([1, 2 * zeta * wn, wn**2]))
    assert np.allclose(np.sort_complex(readouts["poles"]), expected_poles, rtol=1e-6)


@pytest.mark.parametrize("R, L, C", CORNERS)
def test_plotted_response_matches_integrated_circuit(explorer, R, L, C):
    explorer.update(R=R, L=L, C=C)
    t_shown, v_shown = explorer.lines["response"].get_data()
    span = explorer.readouts["span"]
    timepts = np.asarray(t_shown) * span / t_shown[-1]       # undo the display unit
    expected = integrate_rlc(R, L, C, timepts)
    assert np.allclose(v_shown, expected, atol=2e-5)


def test_plot_shows_enough_of_the_response(explorer):
    # the window covers at least 4 envelope time constants or 10 periods, whichever is less
    for R, L, C in CORNERS:
        explorer.update(R=R, L=L, C=C)
        wn, zeta = closed_form(R, L, C)
        span = explorer.readouts["span"]
        if zeta < 1:
            wd = wn * math.sqrt(1 - zeta**2)
            assert span >= min(4 / (zeta * wn), 10 * 2 * math.pi / wd) * 0.999
        else:
            slow = wn * (zeta - math.sqrt(zeta**2 - 1))
            assert span >= 4 / slow


def test_critical_resistance_is_critically_damped(explorer):
    L, C = 0.1, 10e-6
    explorer.update(R=2 * math.sqrt(L / C), L=L, C=C)
    assert explorer.readouts["damping"] == "critically damped"
    assert explorer.lines["response"].get_color() == REGIME_COLORS["critically damped"]
    assert len(explorer.lines["peak"].get_xdata()) == 0


def test_smallest_resistance_marks_peak_and_overshoot(explorer):
    R, L, C = 1.0, 0.1, 10e-6
    explorer.update(R=R, L=L, C=C)
    wn, zeta = closed_form(R, L, C)
    wd = wn * math.sqrt(1 - zeta**2)
    readouts = explorer.readouts
    assert readouts["damping"] == "underdamped"
    assert readouts["peak_time"] == pytest.approx(math.pi / wd, rel=1e-9)
    assert readouts["overshoot"] == pytest.approx(
        100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)), rel=1e-9)
    x, y = explorer.lines["peak"].get_data()
    scale = readouts["span"] / explorer.lines["response"].get_xdata()[-1]
    assert x[0] * scale == pytest.approx(math.pi / wd, rel=1e-9)
    assert y[0] == pytest.approx(1 + readouts["overshoot"] / 100, rel=1e-9)
    assert explorer.lines["response"].get_color() == REGIME_COLORS["underdamped"]


def test_settling_marker_is_last_exit_from_the_band(explorer):
    R, L, C = 60.0, 0.1, 10e-6
    explorer.update(R=R, L=L, C=C)
    ts = explorer.readouts["settling_time"]
    timepts = np.linspace(0, explorer.readouts["span"], 200001)
    v = integrate_rlc(R, L, C, timepts)
    outside = np.abs(v - 1) > 0.02
    last_exit = timepts[np.nonzero(outside)[0][-1]]
    assert ts == pytest.approx(last_exit, abs=2 * timepts[1])
    x = explorer.lines["settling"].get_xdata()
    scale = explorer.readouts["span"] / explorer.lines["response"].get_xdata()[-1]
    assert x[0] * scale == pytest.approx(ts, rel=1e-12)


def test_overdamped_is_blue_without_peak(explorer):
    explorer.update(R=1000, L=0.001, C=100e-6)
    assert explorer.readouts["damping"] == "overdamped"
    assert explorer.lines["response"].get_color() == REGIME_COLORS["overdamped"]
    assert len(explorer.lines["peak"].get_xdata()) == 0


def test_pole_markers_are_poles_over_wn(explorer):
    R, L, C = 100.0, 0.1, 10e-6
    explorer.update(R=R, L=L, C=C)
    wn, zeta = closed_form(R, L, C)
    x, y = explorer.lines["poles"].get_data()
    assert sorted(x) == pytest.approx([-zeta, -zeta], rel=1e-9)
    assert sorted(y) == pytest.approx([-math.sqrt(1 - zeta**2), math.sqrt(1 - zeta**2)], rel=1e-9)


def test_sliders_drive_the_readouts(explorer):
    explorer.reset()
    explorer.sliders["C"].value = 1.0          # µF
    wn, zeta = closed_form(100.0, 0.1, 1e-6)
    assert explorer.readouts["C"] == pytest.approx(1e-6)
    assert explorer.readouts["wn"] == pytest.approx(wn, rel=1e-9)
    assert f"{wn:.4g} rad/s" in explorer.readout_html.value
    assert "1 µF" in explorer.schematic_html.value


def test_reset_button_restores_defaults(explorer):
    explorer.update(R=7.0, L=0.5, C=50e-6)
    explorer.reset_button.click()
    assert (explorer.readouts["R"], explorer.readouts["L"], explorer.readouts["C"]) == \
        pytest.approx((100.0, 0.1, 10e-6))


def test_updates_in_place_without_new_figure(explorer):
    fig, line, n_lines = explorer.fig, explorer.lines["response"], len(explorer.ax.lines)
    explorer.update(R=300.0)
    explorer.update(R=3.0)
    assert explorer.fig is fig
    assert explorer.lines["response"] is line
    assert len(explorer.ax.lines) == n_lines


def test_a_move_on_the_same_axes_sends_only_the_curves():
    explorer = RLCExplorer()
    background = explorer.blitter.background.value
    explorer.update(R=120.0)                    # same time axis as the default
    assert explorer.readouts["span"] == RLCExplorer().readouts["span"]
    assert explorer.blitter.background.value == background
    explorer.update(L=1.0)                      # slower: the time axis grows, axes redrawn
    assert explorer.blitter.background.value != background


def test_pole_toggle_hides_the_s_plane(explorer):
    explorer.pole_toggle.value = False
    assert not explorer.pole_ax.get_visible()
    explorer.pole_toggle.value = True
    assert explorer.pole_ax.get_visible()


@pytest.mark.parametrize("values, match", [
    ({"R": 0.5}, "R must be between 1 and 1000"),
    ({"L": 2.0}, "L must be between 0.001 and 1"),
    ({"C": 1e-3}, "C must be between 1e-07 and 0.0001"),
])
def test_out_of_range_values_are_refused(explorer, values, match):
    with pytest.raises(ValueError, match=match):
        explorer.update(**values)


def test_unknown_control_is_refused(explorer):
    with pytest.raises(TypeError, match="takes R, L, C"):
        explorer.update(k=3)


def test_display_bundle_has_live_and_static_views(explorer):
    bundle = explorer._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert "<svg" in bundle["text/html"] and "data:image/png;base64," in bundle["text/html"]
    assert bundle["text/plain"].startswith("RLC Circuit Response Explorer")


def test_response_function_needs_no_widgets():
    from ctrlmodels import SeriesRLC
    response = rlc_step_response(SeriesRLC(R=100, L=0.1, C=10e-6))
    assert response.v_C[0] == 0
    assert response.span == nice_ceiling(response.span)


def test_fast_png_decodes_to_the_same_pixels():
    rng = np.random.default_rng(0)
    rgba = rng.integers(0, 256, size=(37, 53, 4), dtype=np.uint8)
    decoded = np.asarray(Image.open(io.BytesIO(fast_png(rgba))).convert("RGBA"))
    assert np.array_equal(decoded, rgba)
