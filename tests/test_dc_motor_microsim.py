"""The DC Motor Model Visualization, driven from Python.

Expected numbers come from a numerical integration of the armature and rotor
equations written out here, and from the chapter's formulas.
"""

import itertools
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ctrlmodels.microsims import DCMotorSimulator, motor_response
from ctrlmodels.microsims.dc_motor import B, FRAMES, LA, LOAD_TORQUE, RANGES, motor

CORNERS = list(itertools.product(RANGES["J"], RANGES["Ra"], RANGES["Kt"]))


def integrate(V, J, Ra, Kt, timepts, include_La=True, load_time=None):
    """i_a, ω, θ of the motor (Ke = Kt) from rest after a V-volt step at t = 0."""
    def tau_L(t):
        return LOAD_TORQUE if load_time is not None and t >= load_time else 0.0

    if include_La:
        def rhs(t, y):
            i, w, _ = y
            return [(V - Ra * i - Kt * w) / LA, (Kt * i - B * w - tau_L(t)) / J, w]
        y0 = [0.0, 0.0, 0.0]
    else:
        def rhs(t, y):
            w = y[1]
            i = (V - Kt * w) / Ra
            return [0.0, (Kt * i - B * w - tau_L(t)) / J, w]
        y0 = [0.0, 0.0, 0.0]
    pieces = [(0, load_time), (load_time, timepts[-1])] if load_time else [(0, timepts[-1])]
    out, y = [], y0
    for start, stop in pieces:
        mask = (timepts >= start) & (timepts <= stop) if stop == timepts[-1] else \
            (timepts >= start) & (timepts < stop)
        sol = solve_ivp(rhs, (start, stop), y, t_eval=timepts[mask], method="Radau",
                        rtol=1e-10, atol=1e-12, dense_output=True)
        out.append(sol.y)
        y = sol.sol(stop)
    i, w, theta = np.hstack(out)
    if not include_La:
        i = (V - Kt * w) / Ra
    return i, w, theta


@pytest.fixture(scope="module")
def sim():
    return DCMotorSimulator()


@pytest.mark.parametrize("J, Ra, Kt", CORNERS)
@pytest.mark.parametrize("include_La", [True, False])
def test_plotted_signals_match_integration(sim, J, Ra, Kt, include_La):
    sim.set_inductance(include_La)
    sim.update(V=24.0, J=J, Ra=Ra, Kt=Kt)
    sim.apply("voltage")
    r = sim.response_data
    i, w, theta = integrate(24.0, J, Ra, Kt, r.timepts, include_La)
    assert np.allclose(r.i_a, i, atol=1e-6 * np.abs(i).max())
    assert np.allclose(r.omega, w, atol=1e-6 * np.abs(w).max())
    assert np.allclose(r.theta, theta, rtol=1e-3, atol=1e-3 * np.abs(theta).max())
    assert np.array_equal(sim.lines["i_a"].get_ydata(), r.i_a)
    assert np.array_equal(sim.lines["omega"].get_ydata(), r.omega)


def test_load_torque_step_matches_integration(sim):
    sim.set_inductance(True)
    sim.update(V=12.0, J=0.01, Ra=1.0, Kt=0.05)
    sim.load_button.click()
    r = sim.response_data
    assert r.load_time == pytest.approx(r.span / 2)
    i, w, _ = integrate(12.0, 0.01, 1.0, 0.05, r.timepts, True, r.load_time)
    assert np.allclose(r.i_a, i, atol=1e-5 * np.abs(i).max())
    assert np.allclose(r.omega, w, atol=1e-5 * np.abs(w).max())
    # steady state after the load: motor torque balances friction plus load
    assert r.torque[-1] == pytest.approx(B * r.omega[-1] + LOAD_TORQUE, rel=1e-2)  # 5 tau_m on


def test_voltage_button_restarts_the_animation(sim):
    sim.voltage_button.click()
    assert sim.readouts["scenario"] == "voltage"
    assert sim.play.playing and sim.play.value == 0


def test_la_toggle_switches_to_the_simplified_model(sim):
    sim.update(V=12.0, J=0.01, Ra=1.0, Kt=0.05)
    sim.la_toggle.value = False
    r = sim.response_data
    assert not sim.readouts["include_La"]
    assert r.i_a[0] == pytest.approx(12.0 / 1.0)          # no inductance: i jumps to V/Ra
    sim.la_toggle.value = True
    assert sim.response_data.i_a[0] == 0.0                 # inductance: current starts at 0


@pytest.mark.parametrize("frame", [0, 30, 60, FRAMES - 1])
def test_frame_readouts_follow_the_response(sim, frame):
    V, J, Ra, Kt = 12.0, 0.005, 2.0, 0.08
    sim.set_inductance(True)
    sim.update(V=V, J=J, Ra=Ra, Kt=Kt)
    sim.apply("voltage")
    sim.frame_slider.value = frame
    r = sim.readouts
    t = frame * r["span"] / (FRAMES - 1)
    assert r["time"] == pytest.approx(t, abs=1e-12)
    i, w, _ = integrate(V, J, Ra, Kt, np.array([0.0, t])) if t else ([0.0], [0.0], [0.0])
    assert r["i_a"] == pytest.approx(i[-1], abs=1e-6)
    assert r["omega"] == pytest.approx(w[-1], abs=1e-5)
    assert r["e_b"] == pytest.approx(Kt * w[-1], abs=1e-6)          # e_b = Ke ω, Ke = Kt
    assert r["torque"] == pytest.approx(Kt * i[-1], abs=1e-7)
    assert r["P_elec"] == pytest.approx(V * i[-1], abs=1e-5)
    assert r["P_mech"] == pytest.approx(Kt * i[-1] * w[-1], abs=1e-5)


def test_rotor_indicator_turns_with_the_angle(sim):
    sim.update(V=6.0, J=0.05, Ra=2.0, Kt=0.05)
    sim.apply("voltage")
    sim.show_frame(50)
    r = sim.readouts
    x, y = sim.drawing.indicator.get_data()
    angle = math.atan2(x[1] - x[0], y[1] - y[0])
    shown = r["angle_scale"] * r["theta"]
    assert angle == pytest.approx(math.remainder(shown, 2 * math.pi), abs=1e-9)
    assert r["angle_scale"] <= 1


def test_time_constants_in_the_readouts(sim):
    sim.update(V=12.0, J=0.02, Ra=1.5, Kt=0.04)
    r = sim.readouts
    assert r["tau_e"] == pytest.approx(LA / 1.5)
    assert r["tau_m"] == pytest.approx(0.02 * 1.5 / (1.5 * B + 0.04 * 0.04))
    assert "τ<sub>m</sub>" in sim.readout_html.value


@pytest.mark.parametrize("name, low, high", [(n, *RANGES[n]) for n in RANGES])
def test_slider_ends_give_finite_responses(sim, name, low, high):
    for value in (low, high):
        sim.update(**{name: value})
        r = sim.response_data
        assert np.all(np.isfinite(r.i_a)) and np.all(np.isfinite(r.omega))


@pytest.mark.parametrize("values, match", [
    ({"V": -1.0}, "V must be between 0 and 24"),
    ({"J": 0.2}, "J must be between 0.001 and 0.1"),
    ({"Ra": 0.1}, "Ra must be between 0.5 and 5"),
    ({"Kt": 0.5}, "Kt must be between 0.01 and 0.1"),
])
def test_out_of_range_values_are_refused(sim, values, match):
    with pytest.raises(ValueError, match=match):
        sim.update(**values)


def test_bad_controls_are_refused(sim):
    with pytest.raises(TypeError, match="takes V, J, Ra, Kt"):
        sim.update(m=1.0)
    with pytest.raises(ValueError, match="scenario must be one of"):
        sim.apply("ramp")
    with pytest.raises(ValueError, match="frame must be between"):
        sim.show_frame(-1)


def test_static_view_has_picture_and_animation(sim):
    html = sim.static_html()
    assert "data:image/png;base64," in html and "<script" in html


def test_response_function_needs_no_widgets():
    r = motor_response(motor(V=12.0, J=0.01, Ra=1.0, Kt=0.05), 12.0)
    steady = 0.05 * 12.0 / (1.0 * B + 0.05 * 0.05)
    assert r.omega[-1] == pytest.approx(steady, rel=1e-3)
