"""Analogous systems: the current-driven circuits, the correspondences and the chapter's tables.

Independent references used here:

* the circuit laws written out below: KCL at the top node of the parallel
  RC and RLC circuits, i_s = v/R + i_L + C dv/dt with L di_L/dt = v and the
  flux linkage λ = L i_L, solved exactly (``helpers.affine_response``), and
  their transfer functions by hand, V/I = R/(RCs + 1) and
  Λ/I = 1/(Cs² + s/R + 1/L); the series RLC charge q = C v_C, so
  Q/V = 1/(Ls² + Rs + 1/C);
* the chapter's analogy tables: force-voltage F ↔ v, velocity ↔ i,
  x ↔ q, m ↔ L, b ↔ R, k ↔ 1/C; force-current F ↔ i, velocity ↔ v, x ↔ λ,
  m ↔ C, b ↔ 1/R, k ↔ 1/L; and the fluid and thermal tables (tank A ↔ C,
  temperature ↔ voltage, heat flow ↔ current);
* the chapter's energy-storage/dissipation table;
* Newton's law m x'' + b x' + k x = F solved the same way, which
  both analogies must reproduce ("Which Analogy to Use?": both are valid);
* property tests (hypothesis): for random parameters over six decades, a
  model and its analog have equal transfer functions between corresponding
  signals, and mapping there and back returns the parameters.
"""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from helpers import affine_response, approx, assert_response_matches, same
from ctrlmodels.analogies import (
    ANALOGIES,
    CORRESPONDENCES,
    ROLES,
    analog,
    analog_signal,
    correspondence,
    energy_table,
    mapping_rows,
    mapping_table,
)
from ctrlmodels.electrical import ParallelRC, ParallelRLC, SeriesRLC
from ctrlmodels.fluid import LiquidTank
from ctrlmodels.mechanical import MassSpringDamper, RotationalSystem
from ctrlmodels.thermal import ThermalMass

S_POINTS = [1j, 4j, 0.3 + 2j, -1 + 4.5j, 30j, -7 + 0.5j, 0.5, 100 - 3j]


def assert_frequency_response(G, expected, rtol=1e-10):
    for point in S_POINTS:
        assert complex(G(point)) == approx(complex(expected(point)), rtol), point


def integrate(rhs, x0, timepts, outputs):
    # the laws written out here are linear with constant inputs: solved exactly by the
    # matrix exponential (helpers.affine_response)
    y = affine_response(rhs, x0, timepts)
    return {name: f(y) for name, f in outputs.items()}


s = sympy.Symbol("s")
R_, L_, C_ = (sympy.Symbol(n, positive=True) for n in ("R", "L", "C"))
R0_ = sympy.Symbol("R", nonnegative=True)               # the series RLC allows R = 0

# ================================================================ the current-driven circuits

PRC_VALUES = [dict(R=1e3, C=1e-6), dict(R=50.0, C=2.0), dict(R=0.2, C=4e-3)]
PRLC_VALUES = [
    dict(R=50.0, L=0.1, C=10e-6),          # zeta = 1/(2R) sqrt(L/C) = 1: critically damped
    dict(R=1e3, L=0.1, C=10e-6),           # zeta = 0.05
    dict(R=5.0, L=0.1, C=10e-6),           # zeta = 10
    dict(R=0.25, L=0.02, C=2.0),           # the chapter's mass-spring-damper, force-current
]
PRLC_IDS = ["critical", "zeta0.05", "zeta10", "msd"]

# KCL at the top node: I_s = V/R + I_C, I_C = sCV
PRC_FORMS = {
    "v": lambda s, R, C: R / (R * C * s + 1),
    "i_R": lambda s, R, C: 1 / (R * C * s + 1),
    "i_C": lambda s, R, C: R * C * s / (R * C * s + 1),
}
# KCL: I_s = V/R + V/(sL) + sCV; Λ = L I_L = V/s
PRLC_FORMS = {
    "v": lambda s, R, L, C: s / (C * s**2 + s / R + 1 / L),
    "lambda": lambda s, R, L, C: 1 / (C * s**2 + s / R + 1 / L),
    "i_R": lambda s, R, L, C: (s / R) / (C * s**2 + s / R + 1 / L),
    "i_L": lambda s, R, L, C: (1 / L) / (C * s**2 + s / R + 1 / L),
    "i_C": lambda s, R, L, C: C * s**2 / (C * s**2 + s / R + 1 / L),
}
PRC_SYMBOLIC = {name: form(s, R_, C_) for name, form in PRC_FORMS.items()}
PRLC_SYMBOLIC = {name: form(s, R_, L_, C_) for name, form in PRLC_FORMS.items()}


def prc_ode(timepts, R, C, i_s=1.0):
    # C dv/dt = i_s - v/R
    return integrate(lambda t, x: [(i_s - x[0] / R) / C], [0.0], timepts, {
        "v": lambda y: y[0], "i_R": lambda y: y[0] / R, "i_C": lambda y: i_s - y[0] / R})


def prlc_ode(timepts, R, L, C, i_s=1.0):
    # C dv/dt = i_s - v/R - i_L, L di_L/dt = v; state (v, i_L)
    return integrate(lambda t, x: [(i_s - x[0] / R - x[1]) / C, x[0] / L], [0.0, 0.0], timepts, {
        "v": lambda y: y[0], "i_L": lambda y: y[1], "i_R": lambda y: y[0] / R,
        "i_C": lambda y: i_s - y[0] / R - y[1], "lambda": lambda y: L * y[1]})


def prlc_horizon(R, L, C):
    wn = 1 / math.sqrt(L * C)
    zeta = 1 / (2 * R) * math.sqrt(L / C)
    return 6 / wn * max(1.0, 2 * zeta) + 4 * math.pi / wn


@pytest.mark.parametrize(("output", "expected"), list(PRC_SYMBOLIC.items()))
def test_parallel_rc_derivation_result_is_the_closed_form(output, expected):
    assert same(expected, ParallelRC(R=1.0, C=1.0).derive(output).result)


@pytest.mark.parametrize(("output", "expected"), list(PRLC_SYMBOLIC.items()))
def test_parallel_rlc_derivation_result_is_the_closed_form(output, expected):
    assert same(expected, ParallelRLC(R=1.0, L=1.0, C=1.0).derive(output).result)


def test_parallel_rc_default_derivation_is_the_node_voltage():
    assert same(R_ / (R_ * C_ * s + 1), ParallelRC(R=1.0, C=1.0).derive().result)


def test_parallel_rlc_default_output_is_the_node_voltage():
    assert ParallelRLC(R=1.0, L=1.0, C=1.0).tf().output_labels == ["v"]


@pytest.mark.parametrize("values", PRC_VALUES)
@pytest.mark.parametrize("output", list(PRC_FORMS))
def test_parallel_rc_tf_is_the_closed_form(values, output):
    G = ParallelRC(**values).tf(output)
    assert_frequency_response(G, lambda s: PRC_FORMS[output](s, **values))


@pytest.mark.parametrize("values", PRLC_VALUES, ids=PRLC_IDS)
@pytest.mark.parametrize("output", list(PRLC_FORMS))
def test_parallel_rlc_tf_is_the_closed_form(values, output):
    G = ParallelRLC(**values).tf(output)
    assert_frequency_response(G, lambda s: PRLC_FORMS[output](s, **values))


@pytest.mark.parametrize("values", PRC_VALUES)
@pytest.mark.parametrize("output", list(PRC_FORMS))
def test_parallel_rc_step_response_matches_kcl(values, output):
    timepts = np.linspace(0, 6 * values["R"] * values["C"], 301)
    expected = prc_ode(timepts, **values)[output]
    response = ParallelRC(**values).step_response(timepts, output)
    assert_response_matches(response.outputs, expected)


@pytest.mark.parametrize("values", PRLC_VALUES, ids=PRLC_IDS)
@pytest.mark.parametrize("output", list(PRLC_FORMS))
def test_parallel_rlc_step_response_of_tf_matches_kcl(values, output):
    timepts = np.linspace(0, prlc_horizon(**values), 301)
    expected = prlc_ode(timepts, **values)[output]
    response = ParallelRLC(**values).step_response(timepts, output)
    assert_response_matches(response.outputs, expected)


@pytest.mark.parametrize("values", PRLC_VALUES, ids=PRLC_IDS)
def test_parallel_rlc_step_response_of_ss_matches_kcl(values):
    timepts = np.linspace(0, prlc_horizon(**values), 301)
    outputs = list(PRLC_FORMS)
    expected = prlc_ode(timepts, **values)
    response = control.step_response(ParallelRLC(**values).ss(outputs), timepts, squeeze=False)
    for row, name in enumerate(outputs):
        assert_response_matches(response.outputs[row, 0], expected[name])


def test_parallel_rlc_states_are_the_node_voltage_and_inductor_current():
    G = ParallelRLC(R=1.0, L=1.0, C=1.0).ss(["v", "lambda"])
    assert (G.state_labels, G.input_labels) == (["v", "i_L"], ["i_s"])


@pytest.mark.parametrize(("R", "L", "C"), [(50.0, 0.1, 10e-6), (1e3, 0.1, 10e-6), (5.0, 1.0, 1.0)])
def test_parallel_rlc_wn_and_zeta(R, L, C):
    # C s² + s/R + 1/L = C (s² + 2 zeta wn s + wn²): wn = 1/sqrt(LC), zeta = sqrt(L/C)/(2R)
    rlc = ParallelRLC(R=R, L=L, C=C)
    assert rlc.wn == approx(1 / math.sqrt(L * C), 1e-12)
    assert rlc.zeta == approx(math.sqrt(L / C) / (2 * R), 1e-12)


def test_parallel_rc_dc_gain_and_time_constant():
    # at DC the capacitor is open: v = R i_s; tau = RC = 1 ms
    rc = ParallelRC(R=1e3, C=1e-6)
    assert (rc.dc_gain(), rc.tau) == (approx(1e3, 1e-12), approx(1e-3, 1e-12))


def test_parallel_rlc_inductor_takes_all_the_dc_current():
    rlc = ParallelRLC(R=50.0, L=0.1, C=10e-6)
    assert rlc.dc_gain("i_L") == approx(1.0, 1e-12)
    assert rlc.dc_gain("v") == 0.0


# ---------------------------------------------------------------- series RLC: the charge

RLC_VALUES = [dict(R=100.0, L=0.1, C=10e-6), dict(R=0.0, L=0.1, C=10e-6),
              dict(R=1e3, L=0.1, C=10e-6)]


def charge_form(s, R, L, C):
    # q = C v_C: Q/V = C/(LCs² + RCs + 1) = 1/(Ls² + Rs + 1/C)
    return 1 / (L * s**2 + R * s + 1 / C)


def test_series_rlc_charge_derivation_is_the_closed_form():
    assert same(charge_form(s, R0_, L_, C_), SeriesRLC(R=1.0, L=1.0, C=1.0).derive("q").result)


@pytest.mark.parametrize("values", RLC_VALUES)
def test_series_rlc_charge_tf_is_the_closed_form(values):
    G = SeriesRLC(**values).tf("q")
    assert_frequency_response(G, lambda s: charge_form(s, **values))


@pytest.mark.parametrize("values", RLC_VALUES)
def test_series_rlc_charge_step_response_matches_kvl(values):
    # KVL v_in = R i + L di/dt + q/C with i = dq/dt; state (q, i)
    R, L, C = values["R"], values["L"], values["C"]
    wn = 1 / math.sqrt(L * C)
    timepts = np.linspace(0, 6 / wn * max(1.0, R * math.sqrt(C / L)) + 4 * math.pi / wn, 301)
    expected = integrate(lambda t, x: [x[1], (1.0 - R * x[1] - x[0] / C) / L], [0.0, 0.0],
                         timepts, {"q": lambda y: y[0]})["q"]
    response = SeriesRLC(**values).step_response(timepts, "q")
    assert_response_matches(response.outputs, expected)


def test_series_rlc_charge_at_rest_is_c_times_v():
    assert SeriesRLC(R=100.0, L=0.1, C=10e-6).dc_gain("q") == approx(10e-6, 1e-12)


# ================================================================ the correspondences

# random values over six decades, log-uniform
DECADES = st.floats(min_value=-3.0, max_value=3.0).map(lambda e: 10.0**e)
AMBIENT = st.floats(min_value=150.0, max_value=400.0)          # [K], no °C-as-K warning


def values_of(cls):
    return st.fixed_dictionaries({name: AMBIENT if name == "T_amb" else DECADES
                                  for name in cls.parameters()})


CASES = [pytest.param(c, id=f"{c.source.__name__}-{c.target.__name__}-{c.analogy}")
         for c in CORRESPONDENCES]
DIRECTIONS = [pytest.param(c.source, c.target, c.analogy,
                           id=f"{c.source.__name__}-to-{c.target.__name__}")
              for c in CORRESPONDENCES] + [
              pytest.param(c.target, c.source, c.analogy,
                           id=f"{c.target.__name__}-to-{c.source.__name__}")
              for c in CORRESPONDENCES]
PROPERTY = settings(max_examples=50, deadline=None)


def signal_pairs(source, target, analogy):
    """(source output, target output) for every mapped signal that is not an input."""
    return [(sig, analog_signal(source, target, sig, analogy))
            for sig in source.outputs()
            if sig in _mapped_signals(source, target, analogy)]


def _mapped_signals(source, target, analogy):
    c, backwards = correspondence(source, target, analogy)
    return set(c.signals.values()) if backwards else set(c.signals)


def assert_same_tf(original, output, image, image_output, rtol=1e-9):
    num, den = original.coefficients(output)
    image_num, image_den = image.coefficients(image_output)
    np.testing.assert_allclose(image_num, num, rtol=rtol, atol=0)
    np.testing.assert_allclose(image_den, den, rtol=rtol, atol=0)
    G, H = original.tf(output), image.tf(image_output)
    for point in (1j, -0.5 + 3j, 20.0 + 0.1j):
        assert complex(H(point)) == approx(complex(G(point)), rtol), (output, point)


def test_analogies_are_the_chapters_three():
    assert set(ANALOGIES) == {"force-voltage", "force-current", "potential-voltage"}


@pytest.mark.parametrize(("source", "target", "analogy"), DIRECTIONS)
def test_every_output_signal_of_a_pair_is_mapped(source, target, analogy):
    # the correspondence names signals that both models really have
    c, backwards = correspondence(source, target, analogy)
    mapping = {v: k for k, v in c.signals.items()} if backwards else c.signals
    assert set(mapping) <= set(source.laws().inputs + source.outputs())
    assert set(mapping.values()) <= set(target.laws().inputs + target.outputs())


@pytest.mark.parametrize(("source", "target", "analogy"), DIRECTIONS)
def test_input_maps_to_input(source, target, analogy):
    assert analog_signal(source, target, source.default_input, analogy) == target.default_input


@pytest.mark.parametrize(("source", "target", "analogy"), DIRECTIONS)
def test_every_parameter_is_mapped(source, target, analogy):
    # every parameter of the analog comes from the original (T_amb is not dynamic)
    c, backwards = correspondence(source, target, analogy)
    image = {t for t, _ in c.parameters.values()} if not backwards else set(c.parameters)
    assert image == set(target.parameters()) - {"T_amb"}


@pytest.mark.parametrize(("source", "target", "analogy"), DIRECTIONS)
@PROPERTY
@given(data=st.data())
def test_analog_has_the_same_transfer_function_for_every_signal_pair(source, target, analogy,
                                                                      data):
    model = source(**data.draw(values_of(source)))
    image = analog(model, target, analogy)
    pairs = signal_pairs(source, target, analogy)
    assert pairs
    for output, image_output in pairs:
        assert_same_tf(model, output, image, image_output)


@pytest.mark.parametrize(("source", "target", "analogy"), DIRECTIONS)
@PROPERTY
@given(data=st.data())
def test_analog_has_the_same_poles(source, target, analogy, data):
    model = source(**data.draw(values_of(source)))
    image = analog(model, target, analogy)
    np.testing.assert_allclose(np.sort_complex(image.poles()), np.sort_complex(model.poles()),
                               rtol=1e-6, atol=0)


@pytest.mark.parametrize(("source", "target", "analogy"), DIRECTIONS)
@PROPERTY
@given(data=st.data())
def test_round_trip_returns_the_parameters(source, target, analogy, data):
    values = data.draw(values_of(source))
    back = analog(analog(source(**values), target, analogy), source, analogy)
    assert type(back) is source
    # ThermalMass's ambient has no electrical analog: only the mapped values come back
    for name in set(values) - {"T_amb"}:
        assert getattr(back, name) == approx(values[name], 1e-12), name


@pytest.mark.parametrize(("source", "target", "analogy"), DIRECTIONS)
def test_analog_is_an_instance_of_the_target(source, target, analogy):
    model = source(**{name: 300.0 if name == "T_amb" else 2.0 for name in source.parameters()})
    assert type(analog(model, target, analogy)) is target


# ---------------------------------------------------------------- both conventions, one response


def newton(timepts, m, b, k, force=1.0):
    # m x'' + b x' + k x = F, state (x, v)
    return integrate(lambda t, z: [z[1], (force - b * z[1] - k * z[0]) / m], [0.0, 0.0], timepts,
                     {"x": lambda y: y[0], "v": lambda y: y[1]})


def msd_horizon(m, b, k):
    wn, zeta = math.sqrt(k / m), b / (2 * math.sqrt(k * m))
    return 6 / wn * max(1.0, 2 * zeta) + 4 * math.pi / wn


def position_responses(m, b, k, timepts):
    msd = MassSpringDamper(m=m, b=b, k=k)
    series = analog(msd, SeriesRLC, "force-voltage")
    parallel = analog(msd, ParallelRLC, "force-current")
    return {
        "force-voltage": series.step_response(
            timepts, analog_signal(MassSpringDamper, SeriesRLC, "x", "force-voltage")).outputs,
        "force-current": parallel.step_response(
            timepts, analog_signal(MassSpringDamper, ParallelRLC, "x", "force-current")).outputs,
    }


@pytest.mark.parametrize(("m", "b", "k"), [(2.0, 4.0, 50.0), (1.0, 4.0, 4.0), (0.5, 10.0, 8.0),
                                           (1e-3, 0.05, 1e3)])
def test_both_analogies_give_newtons_position(m, b, k):
    timepts = np.linspace(0, msd_horizon(m, b, k), 301)
    expected = newton(timepts, m, b, k)["x"]
    for x in position_responses(m, b, k, timepts).values():
        assert_response_matches(x, expected)


@PROPERTY
@given(m=DECADES, b=DECADES, k=DECADES)
def test_both_analogies_give_the_same_position_response(m, b, k):
    timepts = np.linspace(0, msd_horizon(m, b, k), 201)
    responses = position_responses(m, b, k, timepts)
    assert_response_matches(responses["force-current"], responses["force-voltage"],
                            rtol=1e-7, atol=1e-9)


def test_force_current_velocity_is_the_node_voltage():
    # "node voltages correspond to velocities, which are the natural state variables"
    assert analog_signal(MassSpringDamper, ParallelRLC, "v", "force-current") == "v"
    assert "v" in ParallelRLC.laws().states


# ---------------------------------------------------------------- the chapter's tables, by hand


def test_force_voltage_mass_spring_damper_components():
    # m <-> L, b <-> R, k <-> 1/C: m = 2, b = 4, k = 50 gives L = 2, R = 4, C = 1/50
    rlc = analog(MassSpringDamper(m=2.0, b=4.0, k=50.0), SeriesRLC, "force-voltage")
    assert (rlc.L, rlc.R, rlc.C) == (approx(2.0, 1e-15), approx(4.0, 1e-15), approx(0.02, 1e-15))


def test_force_current_mass_spring_damper_components():
    # m <-> C, b <-> 1/R, k <-> 1/L: C = 2, R = 1/4, L = 1/50
    rlc = analog(MassSpringDamper(m=2.0, b=4.0, k=50.0), ParallelRLC, "force-current")
    assert (rlc.C, rlc.R, rlc.L) == (approx(2.0, 1e-15), approx(0.25, 1e-15),
                                     approx(0.02, 1e-15))


def test_default_analogy_is_force_voltage():
    assert analog(MassSpringDamper(m=2.0, b=4.0, k=50.0), SeriesRLC) == SeriesRLC(
        R=4.0, L=2.0, C=0.02)


@pytest.mark.parametrize("target", [SeriesRLC, ParallelRLC])
def test_analog_of_the_chapters_self_check_has_wn_5_and_zeta_0_2(target):
    analogy = "force-voltage" if target is SeriesRLC else "force-current"
    circuit = analog(MassSpringDamper(m=2.0, b=4.0, k=50.0), target, analogy)
    # wn = sqrt(k/m) = 5 rad/s, zeta = b/(2 sqrt(km)) = 0.2, whichever the convention
    assert (circuit.wn, circuit.zeta) == (approx(5.0, 1e-12), approx(0.2, 1e-12))


def test_force_voltage_rotational_components():
    # J <-> L, B <-> R, K <-> 1/C
    rlc = analog(RotationalSystem(J=0.01, B=0.1, K=4.0), SeriesRLC, "force-voltage")
    assert (rlc.L, rlc.R, rlc.C) == (approx(0.01, 1e-15), approx(0.1, 1e-15),
                                     approx(0.25, 1e-15))


def test_force_current_rotational_components():
    # J <-> C, B <-> 1/R, K <-> 1/L
    rlc = analog(RotationalSystem(J=0.01, B=0.1, K=4.0), ParallelRLC, "force-current")
    assert (rlc.C, rlc.R, rlc.L) == (approx(0.01, 1e-15), approx(10.0, 1e-15),
                                     approx(0.25, 1e-15))


def test_series_rlc_back_to_mechanics():
    # L -> m, R -> b, C -> 1/k: R = 100, L = 0.1, C = 10 uF is m = 0.1, b = 100, k = 1e5
    msd = analog(SeriesRLC(R=100.0, L=0.1, C=10e-6), MassSpringDamper, "force-voltage")
    assert (msd.m, msd.b, msd.k) == (approx(0.1, 1e-15), approx(100.0, 1e-15),
                                     approx(1e5, 1e-12))


def test_parallel_rlc_back_to_mechanics():
    # C -> m, 1/R -> b, 1/L -> k
    msd = analog(ParallelRLC(R=50.0, L=0.1, C=10e-6), MassSpringDamper, "force-current")
    assert (msd.m, msd.b, msd.k) == (approx(10e-6, 1e-15), approx(0.02, 1e-15),
                                     approx(10.0, 1e-15))


def test_tank_area_is_the_capacitance():
    # the chapter's fluid table: tank capacitance C = A; outlet resistance R
    rc = analog(LiquidTank(A=2.0, R=50.0), ParallelRC, "potential-voltage")
    assert (rc.C, rc.R) == (2.0, 50.0)
    assert rc.tau == approx(100.0, 1e-12)             # tau = AR = RC


def test_thermal_capacitance_and_resistance_are_c_and_r():
    rc = analog(ThermalMass(C_th=500.0, R_th=2.0), ParallelRC, "potential-voltage")
    assert (rc.C, rc.R) == (500.0, 2.0)


def test_parallel_rc_back_to_a_tank():
    tank = analog(ParallelRC(R=50.0, C=2.0), LiquidTank, "potential-voltage")
    assert (tank.A, tank.R) == (2.0, 50.0)


def test_parallel_rc_back_to_a_thermal_mass_at_the_default_ambient():
    body = analog(ParallelRC(R=2.0, C=500.0), ThermalMass, "potential-voltage")
    assert (body.C_th, body.R_th, body.T_amb) == (500.0, 2.0, approx(293.15, 1e-15))


UNDAMPED = MassSpringDamper(m=2.0, b=0.0, k=50.0)


def test_no_damper_is_an_open_resistor_under_force_current():
    # b <-> 1/R: b = 0 is R = inf, the resistor left out
    assert analog(UNDAMPED, ParallelRLC, "force-current").R == math.inf


def test_no_damper_force_current_analog_is_the_undamped_oscillator():
    # X/F = 1/(m s² + k), poles ±j sqrt(k/m) = ±5j
    lc = analog(UNDAMPED, ParallelRLC, "force-current")
    assert_frequency_response(lc.tf("lambda"), lambda s: 1 / (2.0 * s**2 + 50.0))
    assert lc.damping == "undamped"
    np.testing.assert_allclose(np.sort_complex(lc.poles()), [-5j, 5j], rtol=1e-12, atol=1e-12)


def test_open_resistor_carries_no_current():
    lc = analog(UNDAMPED, ParallelRLC, "force-current")
    num, _ = lc.coefficients("i_R")
    assert not np.any(num)


@pytest.mark.parametrize(("target", "analogy"), [(SeriesRLC, "force-voltage"),
                                                 (ParallelRLC, "force-current")])
def test_no_damper_round_trip_returns_b_0(target, analogy):
    assert analog(analog(UNDAMPED, target, analogy), MassSpringDamper, analogy) == UNDAMPED


@pytest.mark.parametrize(("target", "analogy", "message"), [
    (SeriesRLC, "force-voltage", r"C must be finite \[farad\], got inf"),     # C = 1/k
    (ParallelRLC, "force-current", r"L must be finite \[henry\], got inf"),   # L = 1/k
])
def test_no_spring_has_no_circuit_analog(target, analogy, message):
    with pytest.raises(ValueError, match=message):
        analog(MassSpringDamper(m=2.0, b=4.0, k=0.0), target, analogy)


@pytest.mark.parametrize(("source", "target", "analogy", "signal", "expected"), [
    (MassSpringDamper, SeriesRLC, "force-voltage", "f", "v_in"),         # force <-> voltage
    (MassSpringDamper, SeriesRLC, "force-voltage", "v", "i"),            # velocity <-> current
    (MassSpringDamper, SeriesRLC, "force-voltage", "x", "q"),            # displacement <-> charge
    (SeriesRLC, MassSpringDamper, "force-voltage", "q", "x"),
    (MassSpringDamper, ParallelRLC, "force-current", "f", "i_s"),        # force <-> current
    (MassSpringDamper, ParallelRLC, "force-current", "v", "v"),          # velocity <-> voltage
    (MassSpringDamper, ParallelRLC, "force-current", "x", "lambda"),     # x <-> flux linkage
    (ParallelRLC, MassSpringDamper, "force-current", "lambda", "x"),
    (RotationalSystem, SeriesRLC, "force-voltage", "tau", "v_in"),
    (RotationalSystem, SeriesRLC, "force-voltage", "omega", "i"),
    (RotationalSystem, ParallelRLC, "force-current", "theta", "lambda"),
    (LiquidTank, ParallelRC, "potential-voltage", "h", "v"),             # head <-> voltage
    (LiquidTank, ParallelRC, "potential-voltage", "q_in", "i_s"),        # flow <-> current
    (ThermalMass, ParallelRC, "potential-voltage", "theta", "v"),        # temperature <-> voltage
    (ThermalMass, ParallelRC, "potential-voltage", "q_in", "i_s"),       # heat flow <-> current
    (ParallelRC, ThermalMass, "potential-voltage", "i_R", "q_loss"),
])
def test_analog_signal_is_the_chapters(source, target, analogy, signal, expected):
    assert analog_signal(source, target, signal, analogy) == expected


# ---------------------------------------------------------------- refusals


@pytest.mark.parametrize("name", ["voltage-force", "impedance", "Force-Voltage", ""])
def test_unknown_analogy_is_refused_with_the_valid_names(name):
    message = (r"analogy must be one of force-voltage, force-current, potential-voltage, "
               rf"got '{name}'")
    with pytest.raises(ValueError, match=message):
        analog(MassSpringDamper(m=2.0, b=4.0, k=50.0), SeriesRLC, name)


@pytest.mark.parametrize(("model", "target", "analogy"), [
    (LiquidTank(A=2.0, R=50.0), SeriesRLC, "force-voltage"),
    (MassSpringDamper(m=2.0, b=4.0, k=50.0), ParallelRLC, "force-voltage"),   # wrong analogy
    (MassSpringDamper(m=2.0, b=4.0, k=50.0), SeriesRLC, "force-current"),
    (MassSpringDamper(m=2.0, b=4.0, k=50.0), RotationalSystem, "force-voltage"),
    (ThermalMass(C_th=1.0, R_th=1.0), LiquidTank, "potential-voltage"),
])
def test_pair_without_a_correspondence_is_refused(model, target, analogy):
    message = rf"no {analogy} analogy between {type(model).__name__} and {target.__name__}"
    with pytest.raises(ValueError, match=message):
        analog(model, target, analogy)


def test_refusal_lists_the_known_pairs():
    with pytest.raises(ValueError, match=r"known pairs: .*MassSpringDamper ↔ SeriesRLC "
                                         r"\(force-voltage\)"):
        correspondence(LiquidTank, SeriesRLC, "force-voltage")


@pytest.mark.parametrize(("source", "target", "analogy", "signal"), [
    (MassSpringDamper, SeriesRLC, "force-voltage", "theta"),
    (MassSpringDamper, SeriesRLC, "force-voltage", "q"),        # the target's signal
    (SeriesRLC, MassSpringDamper, "force-voltage", "v_L"),      # no mechanical counterpart
    (LiquidTank, ParallelRC, "potential-voltage", "theta"),
])
def test_unknown_signal_is_refused(source, target, analogy, signal):
    with pytest.raises(ValueError, match=rf"signal must be one of .*got '{signal}'"):
        analog_signal(source, target, signal, analogy)


def test_analog_signal_refuses_an_unknown_analogy():
    with pytest.raises(ValueError, match="analogy must be one of"):
        analog_signal(MassSpringDamper, SeriesRLC, "x", "mobility")


# ---------------------------------------------------------------- generated tables


def table_rows(markdown: str) -> list[list[str]]:
    """The body rows of a markdown table, as lists of stripped cells."""
    lines = markdown.strip().splitlines()
    assert set(lines[1].replace("|", "").strip()) <= {"-"}, "second line is the rule"
    return [[cell.strip() for cell in line.strip().strip("|").split("|")] for line in lines[2:]]


def row_starting(rows, start):
    found = [row for row in rows if row[0].startswith(start)]
    assert len(found) == 1, (start, rows)
    return found[0]


@pytest.mark.parametrize(("left", "right"), [
    ("$m$", "$L$"),          # mass <-> inductance
    ("$b$", "$R$"),          # damping <-> resistance
    ("$k$", "$1/C$"),        # stiffness <-> 1/capacitance
])
def test_force_voltage_table_parameter_rows(left, right):
    rows = table_rows(mapping_table(MassSpringDamper, SeriesRLC, "force-voltage"))
    assert row_starting(rows, left)[1].startswith(right)


@pytest.mark.parametrize(("left", "right"), [
    ("$m$", "$C$"),          # mass <-> capacitance
    ("$b$", "$1/R$"),        # damping <-> 1/resistance
    ("$k$", "$1/L$"),        # stiffness <-> 1/inductance
])
def test_force_current_table_parameter_rows(left, right):
    rows = table_rows(mapping_table(MassSpringDamper, ParallelRLC, "force-current"))
    assert row_starting(rows, left)[1].startswith(right)


@pytest.mark.parametrize(("analogy", "target", "symbol", "word"), [
    ("force-voltage", SeriesRLC, "x", "charge"),
    ("force-voltage", SeriesRLC, "v", "current"),
    ("force-voltage", SeriesRLC, "f", "voltage"),
    ("force-current", ParallelRLC, "x", "flux linkage"),
    ("force-current", ParallelRLC, "v", "voltage"),
    ("force-current", ParallelRLC, "f", "current"),
])
def test_mapping_table_signal_rows(analogy, target, symbol, word):
    rows = table_rows(mapping_table(MassSpringDamper, target, analogy))
    matches = [row for row in rows if row[0].endswith(f"${symbol}$")]
    assert len(matches) == 1
    assert word in matches[0][1]


@pytest.mark.parametrize(("symbol", "unit"), [("$m$", "[kg]"), ("$b$", "[N·s/m]"),
                                              ("$k$", "[N/m]")])
def test_mapping_table_gives_the_mechanical_units(symbol, unit):
    rows = table_rows(mapping_table(MassSpringDamper, SeriesRLC, "force-voltage"))
    assert row_starting(rows, symbol)[0].endswith(unit)


@pytest.mark.parametrize(("symbol", "unit"), [("$L$", "[H]"), ("$R$", "[Ω]"), ("$1/C$", "[1/F]")])
def test_mapping_table_gives_the_electrical_units(symbol, unit):
    rows = table_rows(mapping_table(MassSpringDamper, SeriesRLC, "force-voltage"))
    assert any(row[1] == f"{symbol} {unit}" for row in rows), rows


def test_mapping_table_reciprocal_unit_backwards():
    # C [F] maps to 1/k, whose unit is 1/(N/m)
    rows = table_rows(mapping_table(SeriesRLC, MassSpringDamper, "force-voltage"))
    assert row_starting(rows, "$C$")[1] == "$1/k$ [1/(N/m)]"


def test_mapping_table_header_names_both_models_and_the_analogy():
    header = mapping_table(MassSpringDamper, SeriesRLC, "force-voltage").splitlines()[0]
    assert "MassSpringDamper" in header and "SeriesRLC" in header and "force-voltage" in header


def test_mapping_table_tank_area_row():
    rows = table_rows(mapping_table(LiquidTank, ParallelRC, "potential-voltage"))
    assert row_starting(rows, "$A$")[1].startswith("$C$")


@pytest.mark.parametrize("case", CASES)
def test_mapping_rows_are_the_tables_rows(case):
    # one row per signal and per parameter of the correspondence
    rows = mapping_rows(case.source, case.target, case.analogy)
    assert len(rows) == len(case.signals) + len(case.parameters)
    assert [list(row) for row in rows] == table_rows(
        mapping_table(case.source, case.target, case.analogy))


def energy_rows():
    return {row[0]: row[1:] for row in table_rows(energy_table())}


@pytest.mark.parametrize(("system", "storage_1", "storage_2", "dissipation"), [
    # the chapter's table: Inductor (L), Capacitor (C), Resistor (R); Mass (m),
    # Spring (1/k), Damper (b); Inertia (J), Torsion spring (1/K), Rot. damper (B);
    # Tank (A), Resistance; Thermal: —, Capacitance (C_th), Resistance (R_th)
    ("Electrical", "$L$", "$C$", "$R$"),
    ("Mass-spring-damper", "$m$", "$1/k$", "$b$"),
    ("Rotational", "$J$", "$1/K$", "$B$"),
    ("Liquid tank", None, "$A$", "$R$"),
    ("Thermal mass", "—", "$C_{th}$", "$R_{th}$"),
])
def test_energy_table_rows_are_the_chapters(system, storage_1, storage_2, dissipation):
    rows = energy_rows()
    found = [name for name in rows if name.startswith(system)]
    assert len(found) == 1, rows
    cells = rows[found[0]]
    # the tank model has no inertance, so its first storage column is not checked
    for cell, expected in zip(cells, (storage_1, storage_2, dissipation), strict=True):
        if expected is not None:
            assert cell.split(" ↔ ")[0] == expected, (system, cells)


@pytest.mark.parametrize(("system", "electrical"), [
    ("Mass-spring-damper", ("$L$", "$C$", "$R$")),
    ("Rotational", ("$L$", "$C$", "$R$")),
    ("Liquid tank", (None, "$C$", "$R$")),
    ("Thermal mass", (None, "$C$", "$R$")),
])
def test_energy_table_pairs_each_element_with_its_electrical_analog(system, electrical):
    rows = energy_rows()
    cells = next(cells for name, cells in rows.items() if name.startswith(system))
    for cell, expected in zip(cells, electrical, strict=True):
        if expected is not None:
            assert cell.split(" ↔ ")[1] == expected, (system, cells)


def test_energy_table_has_the_five_systems():
    assert len(energy_rows()) == 5


@pytest.mark.parametrize("case", [c for c in CASES if c.values[0].analogy != "force-current"])
def test_roles_agree_with_the_electrical_element(case):
    # under force-voltage and potential-voltage an element keeps its role: a mass
    # stores energy like an inductor, a tank like a capacitor, a damper dissipates
    c = case
    for name, (element, _) in c.parameters.items():
        assert ROLES[c.source][name] == ROLES[SeriesRLC][element], name
