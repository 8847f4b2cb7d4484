"""Fluid and thermal models: the chapter's equations, hand numbers and integrated ODEs.

Independent references used here:

* the chapter's tank law A dh/dt = q_in - h/R and its transfer function
  H/Q_in = R/(ARs + 1), tau = AR, written out below and integrated with
  ``scipy.integrate.solve_ivp``; the outflow q_out = h/R gives
  Q_out/Q_in = 1/(ARs + 1);
* hand numbers: A = 2 m², R = 50 s/m² gives tau = 100 s and a steady level
  of 50 m per m³/s of inflow;
* the turbulent outlet q_out = k_v sqrt(h): its linearization checked
  against a central finite difference of the outflow and, for small inflow
  steps, against the nonlinear simulation (the error of the linear model is
  second order in the step, so it shrinks with the step);
* the fluid elements' impedances ΔP/q: R, 1/(sC), sI (the chapter's table);
* the chapter's thermal law C_th dT/dt = q_in - (T - T_amb)/R_th and
  (T - T_amb)/Q_in = R_th/(R_th C_th s + 1), integrated in absolute
  temperatures with ``solve_ivp``; 0 °C = 273.15 K.
"""

from __future__ import annotations

import math
import re
import warnings

import control
import numpy as np
import pint
import pytest
import sympy
from scipy.integrate import solve_ivp

from helpers import approx, assert_response_matches, same
from ctrlmodels import fluid
from ctrlmodels.fluid import LiquidTank, TurbulentTank
from ctrlmodels.thermal import ThermalMass

ureg = pint.get_application_registry()

S_POINTS = [1j, 4j, 0.3 + 2j, -1 + 4.5j, 30j, -7 + 0.5j, 0.5, 100 - 3j, 1e-3j, -0.02 + 0.01j]


def assert_frequency_response(G, expected, rtol=1e-10):
    for point in S_POINTS:
        assert complex(G(point)) == approx(complex(expected(point)), rtol), point


def integrate(rhs, x0, timepts, rtol=1e-12, atol=1e-15):
    # max_step: DOP853's interpolant between long steps is less accurate than its steps
    sol = solve_ivp(rhs, (timepts[0], timepts[-1]), x0, method="DOP853", t_eval=timepts,
                    rtol=rtol, atol=atol, max_step=timepts[1] - timepts[0])
    assert sol.success
    return sol.y


s = sympy.Symbol("s")

# ================================================================ laminar tank

A_, R_ = (sympy.Symbol(n, positive=True) for n in ("A", "R"))
TANK = LiquidTank(A=2.0, R=50.0)
TANK_CASES = [
    pytest.param(dict(A=2.0, R=50.0), id="hand"),           # tau = 100 s
    pytest.param(dict(A=0.05, R=2e3), id="narrow"),         # tau = 100 s, gain 2000
    pytest.param(dict(A=10.0, R=0.3), id="wide"),           # tau = 3 s
]
# A s H = Q_in - H/R: H/Q_in = R/(ARs + 1), Q_out = H/R
TANK_FORMS = {
    "h": lambda s, A, R: R / (A * R * s + 1),
    "q_out": lambda s, A, R: 1 / (A * R * s + 1),
}


def tank_ode(timepts, A, R, q_in=1.0, h0=0.0):
    # A dh/dt = q_in - h/R
    y = integrate(lambda t, z: [(q_in - z[0] / R) / A], [h0], timepts)
    return {"h": y[0], "q_out": y[0] / R}


def test_tank_derivation_result_is_the_chapters_transfer_function():
    assert same(R_ / (A_ * R_ * s + 1), TANK.derive().result)


@pytest.mark.parametrize(("output", "expected"), [
    ("h", R_ / (A_ * R_ * s + 1)),
    ("q_out", 1 / (A_ * R_ * s + 1)),
])
def test_tank_tf_symbolic_is_the_closed_form(output, expected):
    assert same(expected, TANK.tf_symbolic(output))


@pytest.mark.parametrize("values", TANK_CASES)
@pytest.mark.parametrize("output", list(TANK_FORMS))
def test_tank_tf_is_the_closed_form(values, output):
    G = LiquidTank(**values).tf(output)
    assert_frequency_response(G, lambda s: TANK_FORMS[output](s, **values))


@pytest.mark.parametrize("values", TANK_CASES)
@pytest.mark.parametrize("output", list(TANK_FORMS))
def test_tank_ss_is_the_closed_form(values, output):
    G = LiquidTank(**values).ss(output)
    assert_frequency_response(G, lambda s: TANK_FORMS[output](s, **values), rtol=1e-9)


def test_tank_signals_are_named():
    G = TANK.ss(["h", "q_out"])
    assert (G.state_labels, G.input_labels, G.output_labels) == (["h"], ["q_in"], ["h", "q_out"])


def test_tank_default_output_is_the_level():
    assert TANK.tf().output_labels == ["h"]


@pytest.mark.parametrize("values", TANK_CASES)
@pytest.mark.parametrize("output", list(TANK_FORMS))
def test_tank_step_response_matches_conservation_of_volume(values, output):
    timepts = np.linspace(0, 6 * values["A"] * values["R"], 301)
    expected = tank_ode(timepts, **values)[output]
    response = LiquidTank(**values).step_response(timepts, output)
    assert_response_matches(response.outputs, expected)


def test_tank_initial_response_drains_exponentially():
    # q_in = 0: h = h0 exp(-t/(AR))
    timepts = np.linspace(0, 500, 201)
    response = TANK.initial_response(timepts, h=0.8)
    np.testing.assert_allclose(response.outputs, 0.8 * np.exp(-timepts / 100.0), rtol=1e-6,
                               atol=1e-12)


def test_tank_hand_numbers_time_constant_is_100_s():
    # tau = A R = 2 m² * 50 s/m² = 100 s
    assert TANK.tau == approx(100.0, 1e-12)
    assert TANK.pole == approx(-0.01, 1e-12)


def test_tank_hand_numbers_steady_level_is_50_q():
    # at rest q_out = q_in, so h = R q_in = 50 q_in
    assert TANK.dc_gain() == approx(50.0, 1e-12)
    timepts = np.linspace(0, 2000, 2001)           # 20 time constants
    response = control.forced_response(TANK.tf(), timepts, np.full_like(timepts, 0.004))
    assert response.outputs[-1] == approx(50 * 0.004, 1e-8)


def test_tank_hand_numbers_level_after_one_time_constant():
    # h(tau) = R q (1 - 1/e)
    response = TANK.step_response(np.linspace(0, 100, 1001))
    assert response.outputs[-1] == approx(50 * (1 - math.exp(-1)), 1e-7)


def test_tank_outflow_equals_inflow_at_rest():
    assert TANK.dc_gain("q_out") == approx(1.0, 1e-12)


@pytest.mark.parametrize(("A", "R"), [(2.0, 50.0), (0.01, 1e4), (30.0, 0.2)])
def test_tank_time_constant_is_ar_and_gain_is_r(A, R):
    tank = LiquidTank(A=A, R=R)
    assert (tank.tau, tank.dc_gain()) == (approx(A * R, 1e-12), approx(R, 1e-12))


def test_tank_with_units():
    # 2 m² = 20000 cm²; 50 s/m² = 0.005 s/cm²
    tank = LiquidTank(A=20000 * ureg.cm**2, R=0.005 * ureg("s/cm**2"))
    assert tank.tau == approx(100.0, 1e-12)


# ================================================================ turbulent tank

TURBULENT = TurbulentTank(A=1.0, k_v=0.02)
H0_VALUES = [0.25, 1.0, 4.0]


@pytest.mark.parametrize("h", [0.0, 0.25, 1.0, 2.0, 9.0])
def test_turbulent_outflow_is_k_v_sqrt_h(h):
    assert TURBULENT.outflow(h) == pytest.approx(0.02 * math.sqrt(h), rel=1e-15, abs=0)


@pytest.mark.parametrize("h0", H0_VALUES)
def test_turbulent_equilibrium_inflow_is_the_outflow(h0):
    # dh/dt = 0 <=> q_in = k_v sqrt(h0)
    assert TURBULENT.equilibrium_inflow(h0) == approx(0.02 * math.sqrt(h0), 1e-15)


@pytest.mark.parametrize("h0", H0_VALUES)
def test_turbulent_equilibrium_inflow_holds_the_level(h0):
    timepts = np.linspace(0, 500, 101)
    response = TURBULENT.simulate(h0, timepts, TURBULENT.equilibrium_inflow(h0))
    np.testing.assert_allclose(response.outputs, h0, rtol=1e-9, atol=0)


@pytest.mark.parametrize("h0", H0_VALUES)
def test_turbulent_linearization_is_the_inverse_outflow_slope(h0):
    # R = dh/dq_out = 1/(dq_out/dh), slope by a central difference (error ~ dh²)
    dh = 1e-5 * h0
    slope = (TURBULENT.outflow(h0 + dh) - TURBULENT.outflow(h0 - dh)) / (2 * dh)
    assert TURBULENT.linearize(h0).R == approx(1 / slope, 1e-8)


@pytest.mark.parametrize("h0", H0_VALUES)
def test_turbulent_linearization_keeps_the_area(h0):
    assert TURBULENT.linearize(h0).A == 1.0


def test_turbulent_linearization_hand_number():
    # R = 2 sqrt(h0)/k_v = 2 * 2 / 0.02 = 200 s/m² at h0 = 4 m; tau = A R = 200 s
    linear = TURBULENT.linearize(4.0)
    assert (linear.R, linear.tau) == (approx(200.0, 1e-12), approx(200.0, 1e-12))


def linearization_error(h0, fraction):
    """Largest |nonlinear - linear| level deviation after an inflow step of fraction·q0."""
    q0 = TURBULENT.equilibrium_inflow(h0)
    linear = TURBULENT.linearize(h0)
    timepts = np.linspace(0, 8 * linear.tau, 401)
    dq = fraction * q0
    nonlinear = TURBULENT.simulate(h0, timepts, q0 + dq).outputs - h0
    predicted = dq * linear.step_response(timepts).outputs
    return np.max(np.abs(nonlinear - predicted)), np.max(np.abs(predicted))


@pytest.mark.parametrize("h0", H0_VALUES)
def test_turbulent_linear_model_predicts_a_small_step(h0):
    # a 0.1 % inflow step: the level deviation is right to about 0.05 % of itself
    error, size = linearization_error(h0, 1e-3)
    assert error <= 1e-3 * size


@pytest.mark.parametrize("h0", H0_VALUES)
def test_turbulent_linearization_error_shrinks_with_the_step(h0):
    # the neglected term is second order: 10x smaller step, ~100x smaller error
    errors = [linearization_error(h0, fraction)[0] for fraction in (1e-1, 1e-2, 1e-3)]
    assert errors[1] < errors[0] / 50
    assert errors[2] < errors[1] / 50


def test_turbulent_steady_level_after_a_step_is_the_nonlinear_equilibrium():
    # q = k_v sqrt(h): from h0 = 1 m, a 10 % inflow step settles at 1.1² = 1.21 m
    q0 = TURBULENT.equilibrium_inflow(1.0)
    timepts = np.linspace(0, 4000, 201)           # 20 time constants of 200 s
    response = TURBULENT.simulate(1.0, timepts, 1.1 * q0)
    assert response.outputs[-1] == approx(1.21, 1e-6)


def test_turbulent_tank_drains_in_finite_time():
    # q_in = 0: A dh/dt = -k_v sqrt(h) gives sqrt(h) = sqrt(h0) - k_v t/(2A), empty at
    # t = 2 A sqrt(h0)/k_v = 100 s from h0 = 1 m
    timepts = np.linspace(0, 90, 91)
    response = TURBULENT.simulate(1.0, timepts, 0.0)
    np.testing.assert_allclose(response.outputs, (1 - 0.01 * timepts) ** 2, rtol=1e-7, atol=1e-10)


def test_turbulent_simulate_takes_an_inflow_function():
    # A dh/dt = q(t) - k_v sqrt(h), integrated here with the same q(t)
    timepts = np.linspace(0, 300, 301)
    inflow = lambda t: 0.02 * (1 + 0.5 * math.sin(0.05 * t))        # noqa: E731
    expected = integrate(lambda t, z: [inflow(t) - 0.02 * math.sqrt(z[0])], [1.0], timepts)[0]
    response = TURBULENT.simulate(1.0, timepts, inflow)
    np.testing.assert_allclose(response.outputs, expected, rtol=1e-7)


@pytest.mark.parametrize(("method", "args", "message"), [
    ("linearize", (0.0,), r"h0 must be > 0 \[m\], got 0\.0"),
    ("linearize", (-1.0,), r"h0 must be > 0 \[m\], got -1\.0"),
    ("equilibrium_inflow", (math.nan,), r"h0 must be finite \[m\], got nan"),
    ("simulate", (-0.5, [0.0, 1.0], 0.0), r"h0 must be >= 0 \[m\], got -0\.5"),
])
def test_turbulent_methods_refuse_a_bad_level(method, args, message):
    with pytest.raises(ValueError, match=message):
        getattr(TURBULENT, method)(*args)


def test_turbulent_level_may_be_a_quantity():
    # 400 cm = 4 m: R = 2 sqrt(4)/0.02
    assert TURBULENT.linearize(400 * ureg.cm).R == approx(200.0, 1e-12)


# ================================================================ fluid elements


@pytest.mark.parametrize("value", [1.0, 3.5e7, 2e-4])
def test_fluid_resistance_impedance_is_r(value):
    Z = fluid.resistance(value)
    for point in S_POINTS:
        assert Z(point) == approx(value, 1e-12)


@pytest.mark.parametrize("value", [1.0, 3e-9, 0.2])
def test_fluid_capacitance_impedance_is_one_over_sc(value):
    Z = fluid.capacitance(value)
    for point in S_POINTS:
        assert Z(point) == approx(1 / (point * value), 1e-12)


@pytest.mark.parametrize("value", [1.0, 4e5, 0.03])
def test_fluid_inertance_impedance_is_si(value):
    Z = fluid.inertance(value)
    for point in S_POINTS:
        assert Z(point) == approx(point * value, 1e-12)


def test_fluid_elements_combine_like_circuit_elements():
    # a pipe (R + sI) feeding a tank C: the tank in parallel is Z = (R + sI)/(1 + sC(R + sI))
    R, C, I = 2e5, 1e-6, 3e4
    Z = (fluid.resistance(R) + fluid.inertance(I)) | fluid.capacitance(C)
    for point in S_POINTS:
        pipe = R + point * I
        assert Z(point) == approx(pipe / (1 + point * C * pipe), 1e-10)


@pytest.mark.parametrize(("element", "name", "unit"), [
    (fluid.resistance, "R", "Pa*s/m**3"),
    (fluid.capacitance, "C", "m**3/Pa"),
    (fluid.inertance, "I", "Pa*s**2/m**3"),
])
@pytest.mark.parametrize(("value", "error", "message"), [
    (0.0, ValueError, r"must be > 0 \[{unit}\], got 0\.0"),
    (-2.0, ValueError, r"must be > 0 \[{unit}\], got -2\.0"),
    (math.inf, ValueError, r"must be finite \[{unit}\], got inf"),
    ("1", TypeError, r"must be a real number in \[{unit}\], got '1'"),
    (True, TypeError, r"must be a real number in \[{unit}\], got True"),
    (1.0 * ureg.ohm, ValueError, r"must be a quantity in {unit}"),
])
def test_fluid_element_refuses_bad_value(element, name, unit, value, error, message):
    with pytest.raises(error, match=f"{name} " + message.format(unit=re.escape(unit))):
        element(value)


@pytest.mark.parametrize(("element", "quantity", "at_1j"), [
    (fluid.resistance, 2 * ureg("kPa*s/L"), 2e6),                   # 1 L = 1e-3 m³: R = 2e6
    (fluid.capacitance, 3 * ureg("L/kPa"), 1 / (1j * 3e-6)),         # C = 3e-6, Z = 1/(jC)
    (fluid.inertance, 5 * ureg("bar*s**2/m**3"), 1j * 5e5),          # 1 bar = 1e5 Pa, Z = jI
])
def test_fluid_element_converts_quantity(element, quantity, at_1j):
    assert element(quantity)(1j) == approx(at_1j, 1e-12)


# ================================================================ thermal mass

C_th_, R_th_ = (sympy.Symbol(n, positive=True) for n in ("C_th", "R_th"))
BODY = ThermalMass(C_th=500.0, R_th=2.0, T_amb=293.15)
THERMAL_CASES = [
    pytest.param(dict(C_th=500.0, R_th=2.0), id="body"),         # tau = 1000 s
    pytest.param(dict(C_th=8.0, R_th=0.5), id="heatsink"),       # tau = 4 s (electronics)
    pytest.param(dict(C_th=2e7, R_th=5e-3), id="building"),      # tau = 1e5 s, about a day
]
# C_th s Θ = Q_in - Θ/R_th with Θ = T - T_amb
THERMAL_FORMS = {
    "theta": lambda s, C_th, R_th: R_th / (R_th * C_th * s + 1),
    "q_loss": lambda s, C_th, R_th: 1 / (R_th * C_th * s + 1),
}


def thermal_ode(timepts, C_th, R_th, T_amb, q_in=1.0):
    # C_th dT/dt = q_in - (T - T_amb)/R_th, in absolute temperature, from T = T_amb;
    # rtol only: the rise is a small difference of two large temperatures
    y = integrate(lambda t, z: [(q_in - (z[0] - T_amb) / R_th) / C_th], [T_amb], timepts,
                  atol=1e-12 * T_amb)
    return y[0]


def test_thermal_derivation_result_is_the_chapters_transfer_function():
    assert same(R_th_ / (R_th_ * C_th_ * s + 1), BODY.derive().result)


@pytest.mark.parametrize(("output", "expected"), [
    ("theta", R_th_ / (R_th_ * C_th_ * s + 1)),
    ("q_loss", 1 / (R_th_ * C_th_ * s + 1)),
])
def test_thermal_tf_symbolic_is_the_closed_form(output, expected):
    assert same(expected, BODY.tf_symbolic(output))


@pytest.mark.parametrize("values", THERMAL_CASES)
@pytest.mark.parametrize("output", list(THERMAL_FORMS))
def test_thermal_tf_is_the_closed_form(values, output):
    G = ThermalMass(**values).tf(output)
    assert_frequency_response(G, lambda s: THERMAL_FORMS[output](s, **values))


@pytest.mark.parametrize("values", THERMAL_CASES)
def test_thermal_ss_is_the_closed_form(values):
    G = ThermalMass(**values).ss()
    assert_frequency_response(G, lambda s: THERMAL_FORMS["theta"](s, **values), rtol=1e-9)


def test_thermal_signals_are_named():
    G = BODY.ss(["theta", "q_loss"])
    assert (G.state_labels, G.input_labels, G.output_labels) == (
        ["theta"], ["q_in"], ["theta", "q_loss"])


@pytest.mark.parametrize("values", THERMAL_CASES)
@pytest.mark.parametrize("T_amb", [293.15, 250.0])
def test_thermal_step_response_matches_the_energy_balance(values, T_amb):
    tau = values["C_th"] * values["R_th"]
    timepts = np.linspace(0, 6 * tau, 301)
    heat = 40.0                                    # [W]
    temperature = thermal_ode(timepts, **values, T_amb=T_amb, q_in=heat)
    response = ThermalMass(**values, T_amb=T_amb).step_response(timepts)
    assert_response_matches(heat * response.outputs, temperature - T_amb, rtol=1e-6, atol=1e-8)


def test_thermal_step_response_in_absolute_temperature():
    # temperature() turns the simulated rise into the integrated absolute temperature
    timepts = np.linspace(0, 5000, 251)
    temperature = thermal_ode(timepts, 500.0, 2.0, 293.15, q_in=10.0)
    rise = 10.0 * BODY.step_response(timepts).outputs
    np.testing.assert_allclose(BODY.temperature(rise), temperature, rtol=1e-10)


@pytest.mark.parametrize(("C_th", "R_th"), [(500.0, 2.0), (8.0, 0.5), (2e7, 5e-3)])
def test_thermal_time_constant_is_r_th_c_th_and_gain_r_th(C_th, R_th):
    body = ThermalMass(C_th=C_th, R_th=R_th)
    assert (body.tau, body.dc_gain()) == (approx(R_th * C_th, 1e-12), approx(R_th, 1e-12))


def test_thermal_hand_numbers():
    # C_th = 500 J/K, R_th = 2 K/W: tau = 1000 s; 10 W holds the body 20 K above ambient
    assert BODY.tau == approx(1000.0, 1e-12)
    assert 10.0 * BODY.dc_gain() == approx(20.0, 1e-12)


def test_thermal_heat_lost_equals_heat_input_at_rest():
    assert BODY.dc_gain("q_loss") == approx(1.0, 1e-12)


def test_thermal_rise_does_not_depend_on_the_ambient():
    cold, warm = ThermalMass(C_th=500.0, R_th=2.0, T_amb=250.0), ThermalMass(
        C_th=500.0, R_th=2.0, T_amb=320.0)
    for output in THERMAL_FORMS:
        for a, b in zip(cold.coefficients(output), warm.coefficients(output), strict=True):
            np.testing.assert_allclose(a, b, rtol=1e-15, atol=0)


@pytest.mark.parametrize(("T_amb", "rise", "kelvin"), [
    (293.15, 20.0, 313.15),
    (250.0, 0.0, 250.0),
    (300.0, -5.5, 294.5),
])
def test_thermal_temperature_is_ambient_plus_rise(T_amb, rise, kelvin):
    assert ThermalMass(C_th=1.0, R_th=1.0, T_amb=T_amb).temperature(rise) == approx(kelvin, 1e-14)


@pytest.mark.parametrize(("T_amb", "rise", "celsius"), [
    (293.15, 20.0, 40.0),                          # 20 °C + 20 K
    (273.15, 0.0, 0.0),
    (373.15, -100.0, 0.0),
    (253.15, 5.0, -15.0),
])
def test_thermal_celsius_subtracts_273_15(T_amb, rise, celsius):
    result = ThermalMass(C_th=1.0, R_th=1.0, T_amb=T_amb).celsius(rise)
    assert result == pytest.approx(celsius, rel=1e-12, abs=1e-12)


def test_thermal_conversions_take_arrays():
    rise = np.array([0.0, 10.0, 26.85])
    np.testing.assert_allclose(BODY.celsius(rise), [20.0, 30.0, 46.85], rtol=1e-12)


def test_thermal_default_ambient_is_20_celsius():
    assert ThermalMass(C_th=1.0, R_th=1.0).T_amb == approx(293.15, 1e-15)


def test_thermal_ambient_in_celsius_given_as_kelvin_warns():
    with pytest.warns(UserWarning, match=r"T_amb = 20 K .*20 °C.*293\.15"):
        ThermalMass(C_th=500.0, R_th=2.0, T_amb=20.0)


@pytest.mark.parametrize("T_amb", [150.0, 200.0, 293.15, 400.0])
def test_thermal_plausible_ambient_does_not_warn(T_amb):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ThermalMass(C_th=500.0, R_th=2.0, T_amb=T_amb)


def test_thermal_warning_points_at_the_callers_line():
    with pytest.warns(UserWarning) as record:
        ThermalMass(C_th=500.0, R_th=2.0, T_amb=25.0)
    assert record[0].filename == __file__


def test_thermal_ambient_in_degc_is_converted_to_kelvin():
    body = ThermalMass(C_th=500.0, R_th=2.0, T_amb=ureg.Quantity(20, "degC"))
    assert body.T_amb == approx(293.15, 1e-12)


def test_thermal_ambient_in_degc_does_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        body = ThermalMass(C_th=500.0, R_th=2.0, T_amb=ureg.Quantity(-40, "degC"))
    assert body.T_amb == approx(233.15, 1e-12)


def test_thermal_ambient_in_fahrenheit_is_converted():
    # 68 °F = 20 °C
    body = ThermalMass(C_th=500.0, R_th=2.0, T_amb=ureg.Quantity(68, "degF"))
    assert body.T_amb == approx(293.15, 1e-12)


def test_thermal_resistance_in_delta_degc_per_watt_is_kelvin_per_watt():
    # a temperature difference of 1 °C is 1 K
    body = ThermalMass(C_th=500.0, R_th=2.0 * ureg("delta_degC/W"))
    assert body.R_th == approx(2.0, 1e-12)


def test_thermal_capacitance_in_kilojoule_per_delta_degc():
    body = ThermalMass(C_th=0.5 * ureg("kJ/delta_degC"), R_th=2.0)
    assert body.C_th == approx(500.0, 1e-12)


def test_thermal_ambient_below_absolute_zero_is_refused():
    with pytest.raises(ValueError, match=r"T_amb must be > 0 \[K\], got -173\.15"):
        ThermalMass(C_th=1.0, R_th=1.0, T_amb=ureg.Quantity(-446.3, "degC"))
