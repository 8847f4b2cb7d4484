"""Electrical models: numbers from the chapter, hand closed forms, integrated ODEs.

Step responses are checked against the exact solution (the matrix exponential,
``helpers.affine_response``) of the circuit equations written out below (KVL with
the element laws), which shares nothing with the package's sympy derivation.
"""

from __future__ import annotations

import dataclasses
import math

import control
import numpy as np
import pint
import pytest
import sympy
from scipy.integrate import solve_ivp

from helpers import affine_response, approx
from ctrlmodels.electrical import (
    ActiveLowPass,
    Differentiator,
    FilteredDifferentiator,
    Impedance,
    Integrator,
    InvertingAmplifier,
    InvertingStage,
    OpAmpPID,
    RCCircuit,
    RLCircuit,
    SeriesRLC,
)
from ctrlmodels.derivation import s as s_symbol

ureg = pint.get_application_registry()

S_POINTS = [1j, 100j, 1.3e3j, 1e5j, -50 + 300j, 2e3 - 10j, 0.5, -3e4 + 1j]


def assert_frequency_response(G, expected, rtol=1e-10):
    for point in S_POINTS:
        assert complex(G(point)) == approx(complex(expected(point)), rtol), point


def assert_ss_frequency_response(G, expected, rtol=1e-9):
    # C (sI - A)^-1 B + D loses digits where its two terms nearly cancel (v_L at low
    # frequency), so allow an absolute error relative to the largest gain as well
    values = [complex(expected(point)) for point in S_POINTS]
    scale = max(abs(v) for v in values)
    for point, value in zip(S_POINTS, values, strict=True):
        assert complex(G(point)) == pytest.approx(value, rel=rtol, abs=1e-12 * scale), point


# ---------------------------------------------------------------- circuits under test

RC_VALUES = dict(R=10e3, C=0.1e-6)
RL_VALUES = dict(R=100.0, L=0.5)
RLC_VALUES = [
    dict(R=100.0, L=0.1, C=10e-6),      # zeta = 0.5
    dict(R=0.0, L=0.1, C=10e-6),        # undamped
    dict(R=200.0, L=0.1, C=10e-6),      # R = 2 sqrt(L/C): critically damped
    dict(R=1e3, L=0.1, C=10e-6),        # zeta = 5
    dict(R=20.0, L=1e-3, C=1e-6),       # zeta = 0.316, wn = 31.6 krad/s
]
RLC_IDS = ["zeta0.5", "undamped", "critical", "zeta5", "fast"]

# hand-derived transfer functions of every output, as functions of s and the values
RC_FORMS = {
    "v_C": lambda s, R, C: 1 / (R * C * s + 1),
    "v_R": lambda s, R, C: R * C * s / (R * C * s + 1),
    "i": lambda s, R, C: C * s / (R * C * s + 1),
}
RL_FORMS = {
    "v_R": lambda s, R, L: 1 / (L / R * s + 1),
    "v_L": lambda s, R, L: L * s / (L * s + R),
    "i": lambda s, R, L: 1 / (L * s + R),
}
RLC_FORMS = {
    "v_C": lambda s, R, L, C: (1 / (L * C)) / (s**2 + R / L * s + 1 / (L * C)),
    "v_R": lambda s, R, L, C: R * C * s / (L * C * s**2 + R * C * s + 1),
    "v_L": lambda s, R, L, C: L * C * s**2 / (L * C * s**2 + R * C * s + 1),
    "i": lambda s, R, L, C: C * s / (L * C * s**2 + R * C * s + 1),
    "q": lambda s, R, L, C: 1 / (L * s**2 + R * s + 1 / C),     # charge: Q = C V_C
}


def all_outputs():
    cases = [pytest.param(RCCircuit, RC_VALUES, out, form, id=f"RC-{out}")
             for out, form in RC_FORMS.items()]
    cases += [pytest.param(RLCircuit, RL_VALUES, out, form, id=f"RL-{out}")
              for out, form in RL_FORMS.items()]
    cases += [pytest.param(SeriesRLC, values, out, form, id=f"RLC-{case}-{out}")
              for values, case in zip(RLC_VALUES, RLC_IDS, strict=True)
              for out, form in RLC_FORMS.items()]
    return cases


OUTPUTS = all_outputs()


@pytest.mark.parametrize(("cls", "values", "output", "form"), OUTPUTS)
def test_tf_is_the_closed_form(cls, values, output, form):
    G = cls(**values).tf(output)
    assert_frequency_response(G, lambda s: form(s, **values))


@pytest.mark.parametrize(("cls", "values", "output", "form"), OUTPUTS)
def test_tf_names_its_signals(cls, values, output, form):
    G = cls(**values).tf(output)
    assert (G.input_labels, G.output_labels) == (["v_in"], [output])


@pytest.mark.parametrize(("cls", "values", "output", "form"), OUTPUTS)
def test_ss_is_the_closed_form(cls, values, output, form):
    G = cls(**values).ss(output)
    assert_ss_frequency_response(G, lambda s: form(s, **values))


# v_R of the undamped circuit (R = 0) is identically zero: python-control stores 0/1
WITH_POLES = [case for case in OUTPUTS if case.id != "RLC-undamped-v_R"]


@pytest.mark.parametrize(("cls", "values", "output", "form"), WITH_POLES)
def test_ss_has_the_poles_of_tf(cls, values, output, form):
    model = cls(**values)
    # a double pole (critical damping) is only determined to about sqrt(eps)
    rtol = 1e-7 if case_is_critical(cls, values) else 1e-9
    np.testing.assert_allclose(np.sort_complex(model.ss(output).poles()),
                               np.sort_complex(model.tf(output).poles()), rtol=rtol, atol=0)


def case_is_critical(cls, values):
    return cls is SeriesRLC and values["R"] == 2 * math.sqrt(values["L"] / values["C"])


@pytest.mark.parametrize(("cls", "states"), [
    (RCCircuit, ["v_C"]), (RLCircuit, ["i"]), (SeriesRLC, ["v_C", "i"]),
])
def test_ss_names_states_inputs_and_outputs(cls, states):
    model = cls(**{name: 1.0 for name in cls.parameters()})
    outputs = list(cls.outputs())
    G = model.ss(outputs)
    assert G.state_labels == states
    assert G.input_labels == ["v_in"]
    assert G.output_labels == outputs


@pytest.mark.parametrize(("cls", "expected"), [
    (RCCircuit, ("v_R", "v_C", "i")),
    (RLCircuit, ("v_R", "v_L", "i")),
    (SeriesRLC, ("v_R", "v_L", "v_C", "i", "q")),
])
def test_output_options(cls, expected):
    assert set(cls.outputs()) == set(expected)


@pytest.mark.parametrize(("cls", "expected"), [
    (RCCircuit, "v_C"), (RLCircuit, "v_R"), (SeriesRLC, "v_C"),
])
def test_default_output_is_the_chapters(cls, expected):
    model = cls(**{name: 1.0 for name in cls.parameters()})
    assert model.tf().output_labels == [expected]
    assert model.ss().output_labels == [expected]


@pytest.mark.parametrize("cls", [RCCircuit, RLCircuit, SeriesRLC])
def test_unknown_output_is_refused(cls):
    model = cls(**{name: 1.0 for name in cls.parameters()})
    with pytest.raises(ValueError, match="output must be one of .*got 'v_x'"):
        model.tf("v_x")
    with pytest.raises(ValueError, match="output must be one of .*got 'v_x'"):
        model.ss(["v_x"])


# ---------------------------------------------------------------- step responses vs the ODE


def integrate(rhs, x0, timepts, outputs):
    # the laws written out here are linear with constant inputs: solved exactly by the
    # matrix exponential (helpers.affine_response)
    y = affine_response(rhs, x0, timepts)
    return {name: f(y) for name, f in outputs.items()}


def rc_ode(timepts, R, C, v_in=1.0):
    # KVL v_in = R i + v_C with i = C dv_C/dt
    return integrate(lambda t, x: [(v_in - x[0]) / (R * C)], [0.0], timepts, {
        "v_C": lambda y: y[0], "v_R": lambda y: v_in - y[0], "i": lambda y: (v_in - y[0]) / R})


def rl_ode(timepts, R, L, v_in=1.0):
    # KVL v_in = R i + L di/dt
    return integrate(lambda t, x: [(v_in - R * x[0]) / L], [0.0], timepts, {
        "i": lambda y: y[0], "v_R": lambda y: R * y[0], "v_L": lambda y: v_in - R * y[0]})


def rlc_ode(timepts, R, L, C, v_in=1.0):
    # KVL v_in = R i + L di/dt + v_C with i = C dv_C/dt; state (v_C, i)
    return integrate(lambda t, x: [x[1] / C, (v_in - R * x[1] - x[0]) / L], [0.0, 0.0], timepts, {
        "v_C": lambda y: y[0], "i": lambda y: y[1], "v_R": lambda y: R * y[1],
        "v_L": lambda y: v_in - R * y[1] - y[0], "q": lambda y: C * y[0]})


ODES = {RCCircuit: rc_ode, RLCircuit: rl_ode, SeriesRLC: rlc_ode}


def horizon(cls, values):
    """A span of several time constants, worked out from the parameters."""
    if cls is RCCircuit:
        return 6 * values["R"] * values["C"]
    if cls is RLCircuit:
        return 6 * values["L"] / values["R"]
    # RLC: a few periods 2 pi sqrt(LC), or the slow pole when overdamped
    wn = 1 / math.sqrt(values["L"] * values["C"])
    zeta = values["R"] / 2 * math.sqrt(values["C"] / values["L"])
    return 6 / wn * max(1.0, 2 * zeta) + 4 * math.pi / wn


def assert_step_matches(actual, expected):
    scale = np.max(np.abs(expected))
    np.testing.assert_allclose(actual, expected, rtol=1e-6, atol=1e-9 * scale)


@pytest.mark.parametrize(("cls", "values", "output", "form"), OUTPUTS)
def test_step_response_of_tf_matches_the_circuit_ode(cls, values, output, form):
    timepts = np.linspace(0, horizon(cls, values), 301)
    expected = ODES[cls](timepts, **values)[output]
    response = control.step_response(cls(**values).tf(output), timepts)
    assert_step_matches(response.outputs, expected)


@pytest.mark.parametrize(("cls", "values"), [
    pytest.param(RCCircuit, RC_VALUES, id="RC"),
    pytest.param(RLCircuit, RL_VALUES, id="RL"),
    *(pytest.param(SeriesRLC, v, id=f"RLC-{i}") for v, i in zip(RLC_VALUES, RLC_IDS,
                                                                  strict=True)),
])
def test_step_response_of_ss_matches_the_circuit_ode(cls, values):
    timepts = np.linspace(0, horizon(cls, values), 301)
    outputs = list(cls.outputs())
    expected = ODES[cls](timepts, **values)
    response = control.step_response(cls(**values).ss(outputs), timepts, squeeze=False)
    for row, name in enumerate(outputs):
        assert_step_matches(response.outputs[row, 0], expected[name])


# ---------------------------------------------------------------- RC: the chapter's numbers


def test_rc_self_check_time_constant_is_1_ms():
    # R = 10 kOhm, C = 0.1 uF: tau = RC = 1e4 * 1e-7 s = 1 ms
    assert RCCircuit(R=10e3, C=0.1e-6).tau == approx(1e-3, 1e-12)


def test_rc_self_check_pole_is_minus_1000():
    rc = RCCircuit(R=10e3, C=0.1e-6)
    assert rc.pole == approx(-1000.0, 1e-12)
    np.testing.assert_allclose(rc.poles(), [-1000.0], rtol=1e-12)


def test_rc_self_check_with_units():
    rc = RCCircuit(R=10 * ureg.kohm, C=0.1 * ureg.uF)
    assert rc.tau == approx(1e-3, 1e-12)


def test_rc_cutoff_frequency_is_one_over_rc():
    assert RCCircuit(R=10e3, C=0.1e-6).cutoff_frequency == approx(1000.0, 1e-12)


def test_rc_is_a_low_pass_minus_3_db_at_cutoff():
    G = RCCircuit(R=10e3, C=0.1e-6).tf()
    assert abs(complex(G(1000j))) == approx(1 / math.sqrt(2), 1e-12)


@pytest.mark.parametrize(("R", "C"), [(1.0, 1.0), (4.7e3, 22e-9), (1e6, 1e-3)])
def test_rc_time_constant_is_rc(R, C):
    assert RCCircuit(R=R, C=C).tau == approx(R * C, 1e-12)


@pytest.mark.parametrize(("R", "L"), [(100.0, 0.5), (1.0, 1.0), (4.7, 2e-3)])
def test_rl_time_constant_is_l_over_r(R, L):
    rl = RLCircuit(R=R, L=L)
    assert rl.tau == approx(L / R, 1e-12)
    assert rl.pole == approx(-R / L, 1e-12)
    np.testing.assert_allclose(rl.poles(), [-R / L], rtol=1e-12)


@pytest.mark.parametrize(("cls", "values", "output", "expected"), [
    (RCCircuit, RC_VALUES, "v_C", 1.0),
    (RCCircuit, RC_VALUES, "v_R", 0.0),
    (RCCircuit, RC_VALUES, "i", 0.0),                  # a capacitor blocks DC
    (RLCircuit, RL_VALUES, "v_R", 1.0),
    (RLCircuit, RL_VALUES, "v_L", 0.0),
    (RLCircuit, RL_VALUES, "i", 1 / 100.0),            # the inductor is a short: i = v/R
    (SeriesRLC, RLC_VALUES[0], "v_C", 1.0),
    (SeriesRLC, RLC_VALUES[0], "v_R", 0.0),
    (SeriesRLC, RLC_VALUES[0], "v_L", 0.0),
    (SeriesRLC, RLC_VALUES[0], "i", 0.0),
])
def test_dc_gain(cls, values, output, expected):
    assert cls(**values).dc_gain(output) == pytest.approx(expected, rel=1e-12, abs=1e-15)


def test_dc_gain_default_output():
    assert RLCircuit(**RL_VALUES).dc_gain() == approx(1.0, 1e-12)


@pytest.mark.parametrize(("cls", "values"), [(RCCircuit, RC_VALUES), (RLCircuit, RL_VALUES)])
def test_first_order_step_metrics(cls, values):
    model = cls(**values)
    tau = values["R"] * values["C"] if cls is RCCircuit else values["L"] / values["R"]
    metrics = model.step_metrics()
    assert metrics.rise_time == approx(tau * math.log(9), 1e-12)
    assert metrics.settling_time == approx(tau * math.log(50), 1e-12)


# ---------------------------------------------------------------- RLC: the chapter's table


def chapter_wn(R, L, C):
    return 1 / math.sqrt(L * C)


def chapter_zeta(R, L, C):
    return R / 2 * math.sqrt(C / L)


@pytest.mark.parametrize(("L", "C"), [(0.1, 10e-6), (1e-3, 1e-6), (1.0, 100e-6), (0.5, 0.1e-6)])
@pytest.mark.parametrize(("factor", "expected"), [
    (2.0, "critically damped"),       # R = 2 sqrt(L/C)
    (3.0, "overdamped"),              # R > 2 sqrt(L/C)
    (2.1, "overdamped"),
    (1.0, "underdamped"),             # R < 2 sqrt(L/C)
    (1.9, "underdamped"),
    (0.0, "undamped"),                # R = 0
])
def test_damping_table(L, C, factor, expected):
    rlc = SeriesRLC(R=factor * math.sqrt(L / C), L=L, C=C)
    assert rlc.damping == expected


RLC_NUMBERS = [(100.0, 0.1, 10e-6), (0.0, 0.1, 10e-6), (200.0, 0.1, 10e-6), (1e3, 0.1, 10e-6),
               (20.0, 1e-3, 1e-6), (5.0, 1.0, 100e-6), (1.0, 1e-3, 0.1e-6)]


@pytest.mark.parametrize(("R", "L", "C"), RLC_NUMBERS)
def test_natural_frequency_is_one_over_sqrt_lc(R, L, C):
    assert SeriesRLC(R=R, L=L, C=C).wn == approx(1 / math.sqrt(L * C), 1e-12)


@pytest.mark.parametrize(("R", "L", "C"), RLC_NUMBERS)
def test_damping_ratio_is_r_over_2_sqrt_c_over_l(R, L, C):
    assert SeriesRLC(R=R, L=L, C=C).zeta == pytest.approx(R / 2 * math.sqrt(C / L),
                                                           rel=1e-12, abs=1e-15)


def test_chapter_docstring_example_numbers():
    # R = 100, L = 0.1, C = 10 uF: wn = 1/sqrt(1e-6) = 1000 rad/s, zeta = 50 sqrt(1e-4) = 0.5
    rlc = SeriesRLC(R=100.0, L=0.1, C=10e-6)
    assert (rlc.wn, rlc.zeta) == (approx(1000.0, 1e-12), approx(0.5, 1e-12))


@pytest.mark.parametrize(("R", "L", "C"), RLC_NUMBERS)
def test_poles_are_minus_zeta_wn_plus_minus_j_wd(R, L, C):
    wn, zeta = chapter_wn(R, L, C), chapter_zeta(R, L, C)
    root = np.sqrt(complex(1 - zeta**2))            # imaginary when overdamped
    expected = [-zeta * wn + 1j * wn * root, -zeta * wn - 1j * wn * root]
    poles = SeriesRLC(R=R, L=L, C=C).poles()
    # a double pole (critical damping) is only found to ~sqrt(eps)
    np.testing.assert_allclose(np.sort_complex(poles), np.sort_complex(expected),
                               rtol=1e-7 if zeta == 1 else 1e-10, atol=0)


@pytest.mark.parametrize(("R", "L", "C"), [(100.0, 0.1, 10e-6), (0.0, 0.1, 10e-6),
                                           (20.0, 1e-3, 1e-6), (5.0, 1.0, 100e-6)])
def test_damped_frequency_and_period(R, L, C):
    wn, zeta = chapter_wn(R, L, C), chapter_zeta(R, L, C)
    wd = wn * math.sqrt(1 - zeta**2)
    rlc = SeriesRLC(R=R, L=L, C=C)
    assert rlc.wd == approx(wd, 1e-12)
    assert rlc.damped_period == approx(2 * math.pi / wd, 1e-12)


@pytest.mark.parametrize("R", [200.0, 1e3])
def test_no_damped_period_without_oscillation(R):
    rlc = SeriesRLC(R=R, L=0.1, C=10e-6)
    assert (rlc.wd, rlc.damped_period) == (0.0, math.inf)


@pytest.mark.parametrize(("wn", "zeta", "L"), [(1000.0, 0.5, 0.1), (31.6e3, 0.0, 1e-3),
                                                (10.0, 1.0, 2.0), (500.0, 7.0, 0.05)])
def test_from_wn_zeta_components(wn, zeta, L):
    # wn^2 = 1/(LC) and 2 zeta wn = R/L
    rlc = SeriesRLC.from_wn_zeta(wn=wn, zeta=zeta, L=L)
    assert rlc.L == L
    assert rlc.C == approx(1 / (wn**2 * L), 1e-12)
    assert rlc.R == pytest.approx(2 * zeta * wn * L, rel=1e-12, abs=0)


@pytest.mark.parametrize(("wn", "zeta", "L"), [(1000.0, 0.5, 0.1), (31.6e3, 0.0, 1e-3),
                                                (10.0, 1.0, 2.0), (500.0, 7.0, 0.05)])
def test_from_wn_zeta_round_trip(wn, zeta, L):
    rlc = SeriesRLC.from_wn_zeta(wn=wn, zeta=zeta, L=L)
    assert rlc.wn == approx(wn, 1e-12)
    assert rlc.zeta == pytest.approx(zeta, rel=1e-12, abs=1e-15)


@pytest.mark.parametrize(("R", "L", "C"), [(100.0, 0.1, 10e-6), (20.0, 1e-3, 1e-6),
                                           (200.0, 0.1, 10e-6), (1e3, 0.1, 10e-6)])
def test_rlc_step_metrics_match_python_control(R, L, C):
    rlc = SeriesRLC(R=R, L=L, C=C)
    wn, zeta = chapter_wn(R, L, C), chapter_zeta(R, L, C)
    t_end = 12 / (wn * min(zeta, 1.0)) * max(1.0, 2 * zeta)
    info = control.step_info(rlc.tf(), timepts=np.linspace(0, t_end, 20_001),
                             SettlingTimeThreshold=0.02, RiseTimeLimits=(0.1, 0.9))
    metrics = rlc.step_metrics()
    assert metrics.rise_time == approx(info["RiseTime"], 1e-2)
    assert metrics.settling_time == approx(info["SettlingTime"], 1e-2)
    assert metrics.overshoot == pytest.approx(info["Overshoot"], rel=1e-3, abs=1e-6)


def test_replace_gives_a_new_circuit():
    rlc = SeriesRLC(R=100.0, L=0.1, C=10e-6)
    stiffer = dataclasses.replace(rlc, R=0.0)
    assert stiffer.damping == "undamped"
    assert rlc.damping == "underdamped"


# ---------------------------------------------------------------- impedances


def test_impedance_elements():
    R, L, C = 220.0, 3e-3, 4.7e-6
    for point in S_POINTS:
        assert Impedance.resistor(R)(point) == approx(R, 1e-12)
        assert Impedance.inductor(L)(point) == approx(point * L, 1e-12)
        assert Impedance.capacitor(C)(point) == approx(1 / (point * C), 1e-12)


def test_series_impedance_adds():
    R, L, C = 220.0, 3e-3, 4.7e-6
    Z = Impedance.resistor(R) + Impedance.inductor(L) + Impedance.capacitor(C)
    for point in S_POINTS:
        assert Z(point) == approx(R + point * L + 1 / (point * C), 1e-10)


def test_parallel_rc_impedance():
    R, C = 1e3, 1e-6
    Z = Impedance.resistor(R) | Impedance.capacitor(C)
    for point in S_POINTS:
        assert Z(point) == approx(R / (1 + point * R * C), 1e-10)


def test_parallel_of_series_branch():
    R, L, C = 50.0, 10e-3, 2e-6
    Z = (Impedance.resistor(R) + Impedance.inductor(L)) | Impedance.capacitor(C)
    for point in S_POINTS:
        Z1, Z2 = R + point * L, 1 / (point * C)
        assert Z(point) == approx(Z1 * Z2 / (Z1 + Z2), 1e-10)


def test_two_equal_resistors_in_parallel_halve():
    assert (Impedance.resistor(1e3) | Impedance.resistor(1e3))(0.0) == approx(500.0, 1e-12)


def test_impedance_tf_is_z_of_s():
    R, L = 10.0, 0.2
    G = (Impedance.resistor(R) + Impedance.inductor(L)).tf()
    assert (G.input_labels, G.output_labels) == (["i"], ["v"])
    assert_frequency_response(G, lambda s: R + s * L)


def test_impedance_tf_of_a_capacitor_has_a_pole_at_zero():
    G = Impedance.capacitor(1e-6).tf()
    np.testing.assert_allclose(G.poles(), [0.0], atol=1e-12)
    assert_frequency_response(G, lambda s: 1 / (s * 1e-6))


def test_symbolic_impedance_cannot_give_a_numeric_tf():
    with pytest.raises(TypeError, match="symbolic parameters"):
        Impedance.resistor(sympy.Symbol("R", positive=True)).tf()


def test_impedance_latex():
    assert Impedance.inductor(2.0)._repr_latex_().startswith("$Z(s) = ")


# ---------------------------------------------------------------- op-amp stages


@pytest.mark.parametrize(("R_in", "R_f"), [(10e3, 47e3), (1e3, 1e3), (22e3, 4.7e3)])
def test_inverting_amplifier(R_in, R_f):
    amp = InvertingAmplifier(R_in=R_in, R_f=R_f)
    assert amp.gain == approx(-R_f / R_in, 1e-12)
    assert_frequency_response(amp.tf(), lambda s: -R_f / R_in)


@pytest.mark.parametrize(("R", "C"), [(100e3, 1e-6), (10e3, 47e-9)])
def test_integrator(R, C):
    integrator = Integrator(R=R, C=C)
    assert integrator.Ki == approx(1 / (R * C), 1e-12)
    assert_frequency_response(integrator.tf(), lambda s: -1 / (R * C * s))


@pytest.mark.parametrize(("R", "C"), [(10e3, 1e-6), (1e3, 47e-9)])
def test_differentiator(R, C):
    differentiator = Differentiator(R=R, C=C)
    assert differentiator.Kd == approx(R * C, 1e-12)
    assert_frequency_response(differentiator.tf(), lambda s: -R * C * s)


@pytest.mark.parametrize(("R", "C", "R_s"), [(10e3, 1e-6, 100.0), (1e3, 47e-9, 1e3)])
def test_filtered_differentiator(R, C, R_s):
    # Z_in = R_s + 1/(Cs), Z_f = R
    stage = FilteredDifferentiator(R=R, C=C, R_s=R_s)
    assert stage.Kd == approx(R * C, 1e-12)
    assert stage.tau_f == approx(R_s * C, 1e-12)
    assert_frequency_response(stage.tf(), lambda s: -R * C * s / (R_s * C * s + 1))


@pytest.mark.parametrize(("R_in", "R_f", "C_f"), [(10e3, 100e3, 10e-9), (1e3, 2.2e3, 1e-6)])
def test_active_low_pass(R_in, R_f, C_f):
    lp = ActiveLowPass(R_in=R_in, R_f=R_f, C_f=C_f)
    tau = R_f * C_f
    assert lp.dc_gain() == approx(-R_f / R_in, 1e-12)
    assert lp.tau == approx(tau, 1e-12)
    assert lp.cutoff_frequency == approx(1 / tau, 1e-12)
    assert_frequency_response(lp.tf(), lambda s: -(R_f / R_in) / (tau * s + 1))


# ---------------------------------------------------------------- op-amp circuits answer like
# the lumped models: dc_gain(), poles(), step_response()

OPAMP_CIRCUITS = [
    InvertingAmplifier(R_in=1e3, R_f=2e3), Integrator(R=1e3, C=1e-6),
    Differentiator(R=1e3, C=1e-6), FilteredDifferentiator(R=1e3, C=1e-6, R_s=10.0),
    ActiveLowPass(R_in=1e3, R_f=2e3, C_f=1e-6), OpAmpPID.from_gains(Kp=2.0, Ki=5.0, Kd=0.1,
                                                                    tau_f=0.001)]


@pytest.mark.parametrize("circuit", OPAMP_CIRCUITS, ids=lambda c: type(c).__name__)
def test_opamp_circuits_share_the_lumped_models_methods(circuit):
    for name in ("dc_gain", "poles", "step_response"):
        assert getattr(type(circuit), name) is getattr(RCCircuit, name), name


@pytest.mark.parametrize(("circuit", "expected"), [
    (InvertingAmplifier(R_in=1e3, R_f=2e3), -2.0),           # -R_f/R_in
    (Integrator(R=1e3, C=1e-6), -math.inf),                 # -1/(RCs): runs off downwards
    (Differentiator(R=1e3, C=1e-6), 0.0),                    # -RCs
    (FilteredDifferentiator(R=1e3, C=1e-6, R_s=10.0), 0.0),
    (ActiveLowPass(R_in=1e3, R_f=2e3, C_f=1e-6), -2.0),       # -(R_f/R_in)/(R_f C_f s + 1)
    (OpAmpPID.from_gains(Kp=2.0, Ki=5.0, Kd=0.1, tau_f=0.001), math.inf),   # Ki/s
], ids=lambda c: type(c).__name__ if not isinstance(c, float) else "")
def test_opamp_dc_gain_is_a_method(circuit, expected):
    assert circuit.dc_gain() == expected
    assert circuit.dc_gain("v_out" if not isinstance(circuit, OpAmpPID) else "u") == expected


@pytest.mark.parametrize(("circuit", "expected"), [
    (InvertingAmplifier(R_in=1e3, R_f=2e3), []),
    (Integrator(R=1e3, C=1e-6), [0.0]),
    (Differentiator(R=1e3, C=1e-6), []),
    (FilteredDifferentiator(R=1e3, C=1e-6, R_s=10.0), [-1 / (10.0 * 1e-6)]),  # -1/(R_s C)
    (ActiveLowPass(R_in=1e3, R_f=2e3, C_f=1e-6), [-1 / (2e3 * 1e-6)]),        # -1/(R_f C_f)
    (OpAmpPID.from_gains(Kp=2.0, Ki=5.0, Kd=0.1, tau_f=0.001), [0.0, -1 / 0.001]),
], ids=lambda c: type(c).__name__ if not isinstance(c, list) else "")
def test_opamp_poles_are_the_hand_formula(circuit, expected):
    poles = circuit.poles()
    assert isinstance(poles, np.ndarray)
    assert len(poles) == len(expected)
    for pole, value in zip(poles, expected, strict=True):         # slowest first
        assert pole == pytest.approx(value, rel=1e-12, abs=1e-9)


def opamp_ode(rhs, v_out, timepts, n_states=1):
    """v_out(t) from rest for a unit step in, by scipy's solve_ivp (tight tolerances)."""
    sol = solve_ivp(rhs, (0, timepts[-1]), [0.0] * n_states, t_eval=timepts, rtol=1e-10,
                    atol=1e-13, method="LSODA")
    return v_out(sol.y)


@pytest.mark.parametrize(("R_in", "R_f", "C_f"), [(10e3, 100e3, 10e-9), (1e3, 2.2e3, 1e-6)])
def test_active_low_pass_step_response_is_the_integrated_kcl(R_in, R_f, C_f):
    # KCL at the virtual ground: v_in/R_in + v_out/R_f + C_f dv_out/dt = 0, v_in = 1 V
    lp = ActiveLowPass(R_in=R_in, R_f=R_f, C_f=C_f)
    tau = R_f * C_f
    timepts = np.linspace(0, 6 * tau, 301)
    response = lp.step_response(timepts)
    assert isinstance(response, control.TimeResponseData)
    assert response.output_labels == ["v_out"]
    expected = opamp_ode(lambda t, x: [-(1.0 / R_in + x[0] / R_f) / C_f], lambda y: y[0],
                         timepts)
    assert np.max(np.abs(response.outputs - expected)) < 1e-8 * R_f / R_in
    closed = -(R_f / R_in) * -np.expm1(-timepts / tau)
    assert np.max(np.abs(response.outputs - closed)) < 1e-9 * R_f / R_in
    assert lp.poles()[0] == approx(-1 / (R_f * C_f), 1e-12)


def test_integrator_step_response_is_a_ramp():
    # C dv_out/dt = -v_in/R: a unit step gives v_out = -t/(RC)
    R, C = 100e3, 1e-6
    timepts = np.linspace(0, 2.0, 201)
    response = Integrator(R=R, C=C).step_response(timepts)
    expected = opamp_ode(lambda t, x: [-1.0 / (R * C)], lambda y: y[0], timepts)
    assert np.max(np.abs(response.outputs - expected)) < 1e-9
    assert response.outputs[-1] == approx(-2.0 / (R * C), 1e-9)


def test_filtered_differentiator_step_response_is_the_integrated_circuit():
    # input branch R_s + C to the virtual ground: C dv_C/dt = (v_in - v_C)/R_s and
    # v_out = -R (v_in - v_C)/R_s; a unit step gives -(R/R_s) e^(-t/(R_s C))
    R, C, R_s = 10e3, 1e-6, 100.0
    stage = FilteredDifferentiator(R=R, C=C, R_s=R_s)
    timepts = np.linspace(0, 8 * R_s * C, 401)
    response = stage.step_response(timepts)
    expected = opamp_ode(lambda t, x: [(1.0 - x[0]) / (R_s * C)],
                         lambda y: -R * (1.0 - y[0]) / R_s, timepts)
    assert np.max(np.abs(response.outputs - expected)) < 1e-7 * R / R_s


def test_ideal_differentiator_step_response_is_refused():
    with pytest.raises(ValueError, match="Differentiator: the transfer function is improper"):
        Differentiator(R=1e3, C=1e-6).step_response()


def test_opamp_signals_are_checked_like_a_lumped_models():
    lp = ActiveLowPass(R_in=1e3, R_f=2e3, C_f=1e-6)
    assert lp.tf("v_out", "v_in").den[0][0].tolist() == lp.tf().den[0][0].tolist()
    with pytest.raises(ValueError, match="output must be v_out, got 'i'"):
        lp.step_response(output="i")
    with pytest.raises(ValueError, match="input must be v_in, got 'e'"):
        lp.dc_gain(input="e")


@pytest.mark.parametrize("circuit", [
    InvertingAmplifier(R_in=1e3, R_f=2e3), Integrator(R=1e3, C=1e-6),
    Differentiator(R=1e3, C=1e-6), FilteredDifferentiator(R=1e3, C=1e-6, R_s=10.0),
    ActiveLowPass(R_in=1e3, R_f=2e3, C_f=1e-6),
], ids=lambda c: type(c).__name__)
def test_opamp_tf_names_its_signals(circuit):
    G = circuit.tf()
    assert (G.input_labels, G.output_labels) == (["v_in"], ["v_out"])


def test_general_inverting_stage_numeric():
    Z_in = Impedance.resistor(1e3) + Impedance.capacitor(1e-6)
    Z_f = Impedance.resistor(10e3) | Impedance.capacitor(1e-8)
    stage = InvertingStage(Z_in=Z_in, Z_f=Z_f)
    assert_frequency_response(
        stage.tf(), lambda s: -(10e3 / (1 + s * 10e3 * 1e-8)) / (1e3 + 1 / (s * 1e-6)))



# ---------------------------------------------------------------- the general stage answers like
# the named circuits: dc_gain(), poles(), step_response()

def test_inverting_stage_shares_the_lumped_models_methods():
    for name in ("dc_gain", "poles", "step_response"):
        assert getattr(InvertingStage, name) is getattr(RCCircuit, name), name


def lowpass_stage():
    # Z_in = R1 = 10 kΩ, Z_f = R2 ∥ C with R2 = 47 kΩ, C = 100 nF
    return InvertingStage(Z_in=Impedance.resistor(10e3),
                          Z_f=Impedance.resistor(47e3) | Impedance.capacitor(100e-9))


def test_inverting_stage_pole_and_dc_gain_by_hand():
    # G = -(R2/R1)/(R2 C s + 1): pole -1/(R2 C) = -1/(47e3 · 100e-9 s) = -1/4.7 ms,
    # DC gain -R2/R1 = -47/10
    stage = lowpass_stage()
    np.testing.assert_allclose(stage.poles(), [-212.76595744680850], rtol=1e-12)
    assert stage.dc_gain() == approx(-4.7, 1e-12)
    assert stage.dc_gain("v_out", "v_in") == stage.dc_gain()


def test_inverting_stage_step_response_is_the_integrated_kcl():
    # KCL at the virtual ground: v_in/R1 + v_out/R2 + C dv_out/dt = 0, v_in = 1 V
    R1, R2, C = 10e3, 47e3, 100e-9
    timepts = np.linspace(0, 6 * R2 * C, 301)
    response = lowpass_stage().step_response(timepts)
    assert isinstance(response, control.TimeResponseData)
    assert response.output_labels == ["v_out"]
    expected = opamp_ode(lambda t, x: [-(1.0 / R1 + x[0] / R2) / C], lambda y: y[0], timepts)
    assert np.max(np.abs(response.outputs - expected)) < 1e-8 * R2 / R1
    closed = -(R2 / R1) * -np.expm1(-timepts / (R2 * C))
    assert np.max(np.abs(response.outputs - closed)) < 1e-9 * R2 / R1


def test_band_pass_stage_poles_dc_gain_and_step_response():
    # Z_in = R1 + 1/(C1 s), Z_f = R2 ∥ C2: G = -R2 C1 s/((R1 C1 s + 1)(R2 C2 s + 1)),
    # poles -1/(R1 C1) = -1000 and -1/(R2 C2) = -10 000 rad/s, no DC gain
    R1, C1, R2, C2 = 1e3, 1e-6, 10e3, 10e-9
    stage = InvertingStage(Z_in=Impedance.resistor(R1) + Impedance.capacitor(C1),
                           Z_f=Impedance.resistor(R2) | Impedance.capacitor(C2))
    poles = stage.poles()
    assert [p.real for p in poles] == [approx(-1000.0, 1e-12), approx(-10000.0, 1e-12)]
    assert not np.any(poles.imag)
    assert stage.dc_gain() == 0.0
    # states v_C1 and v_out; the input branch carries i = (v_in - v_C1)/R1 = C1 dv_C1/dt,
    # the feedback branch the same i = -(v_out/R2 + C2 dv_out/dt)
    def rhs(t, x):
        i = (1.0 - x[0]) / R1
        return [i / C1, -(i + x[1] / R2) / C2]

    timepts = np.linspace(0, 8 * R1 * C1, 801)
    expected = opamp_ode(rhs, lambda y: y[1], timepts, n_states=2)
    response = stage.step_response(timepts)
    assert np.max(np.abs(response.outputs - expected)) < 1e-7 * R2 / R1


def test_integrating_stage_dc_gain_runs_off_and_pole_is_at_zero():
    # Z_in = R, Z_f = 1/(Cs): G = -1/(RCs)
    stage = InvertingStage(Impedance.resistor(100e3), Impedance.capacitor(1e-6))
    assert stage.dc_gain() == -math.inf
    np.testing.assert_allclose(stage.poles(), [0.0], atol=1e-12)


def test_improper_stage_has_no_poles_and_refuses_a_step_response():
    # Z_in = 1/(Cs), Z_f = sL: G = -LC s², no poles, zero DC gain, an impulse in its step
    stage = InvertingStage(Impedance.capacitor(1e-6), Impedance.inductor(0.1))
    assert stage.poles().size == 0
    assert stage.dc_gain() == 0.0
    with pytest.raises(ValueError, match="InvertingStage: the transfer function is improper"):
        stage.step_response()


def test_inverting_stage_checks_its_signals_like_a_lumped_model():
    with pytest.raises(ValueError, match="input must be v_in, got 'e'"):
        lowpass_stage().dc_gain(input="e")
    with pytest.raises(ValueError, match="output must be v_out, got 'i'"):
        lowpass_stage().step_response(output="i")


R_SYMBOL, C_SYMBOL = sympy.symbols("R C_f", positive=True)
NOT_NUMERIC = [
    (InvertingStage(Impedance.resistor(R_SYMBOL), Impedance.resistor(1e3)),
     TypeError, "Z_in has symbolic parameters R; give numbers"),
    (InvertingStage(Impedance.resistor(1e3), Impedance.capacitor(C_SYMBOL)),
     TypeError, "Z_f has symbolic parameters C_f; give numbers"),
    (InvertingStage(Impedance.resistor(1e3), Impedance(sympy.Function("Z")(s_symbol))),
     ValueError, "Z_f must be a rational function of s with real coefficients"),
    (InvertingStage(Impedance(sympy.sqrt(s_symbol)), Impedance.resistor(1e3)),
     ValueError, "Z_in must be a rational function of s"),
    (InvertingStage(Impedance.resistor(1e3), Impedance(sympy.exp(-s_symbol))),
     ValueError, "Z_f must be a rational function of s"),
    (InvertingStage(Impedance.resistor(1e3), Impedance(sympy.I * s_symbol)),
     ValueError, "Z_f must be a rational function of s with real coefficients"),
]


@pytest.mark.parametrize("method", ["tf", "coefficients", "dc_gain", "poles", "step_response"])
@pytest.mark.parametrize(("stage", "error", "message"), NOT_NUMERIC,
                         ids=["symbolic-Z_in", "symbolic-Z_f", "undefined", "sqrt", "delay",
                              "complex"])
def test_numeric_methods_name_the_impedance_they_cannot_use(stage, error, message, method):
    with pytest.raises(error, match=message):
        getattr(stage, method)()


def test_symbolic_stage_still_derives():
    stage = InvertingStage(Impedance.resistor(R_SYMBOL), Impedance.capacitor(C_SYMBOL))
    expected = -1 / (R_SYMBOL * C_SYMBOL * s_symbol)
    assert sympy.simplify(stage.tf_symbolic() - expected) == 0
    assert sympy.simplify(stage.derive().result - expected) == 0


@pytest.mark.parametrize(("Z_in", "Z_f", "error", "message"), [
    (10e3, Impedance.resistor(1e3), TypeError, "Z_in must be an Impedance .* got float"),
    (Impedance.resistor(1e3), "R", TypeError, "Z_f must be an Impedance .* got str"),
    (Impedance(0), Impedance.resistor(1e3), ValueError, r"Z_in must not be zero \[Ω\]"),
])
def test_inverting_stage_rejects_what_is_not_an_impedance(Z_in, Z_f, error, message):
    with pytest.raises(error, match=message):
        InvertingStage(Z_in, Z_f)


PID_PARTS = dict(R_p_in=10e3, R_p_f=20e3, R_i=100e3, C_i=2e-6, R_d=47e3, C_d=1e-6, R_ds=1e3)


def pid_gains(R_p_in, R_p_f, R_i, C_i, R_d, C_d, R_ds):
    # P: -R_p_f/R_p_in; I: -1/(R_i C_i s); D: -R_d C_d s/(R_ds C_d s + 1); the summer inverts
    return dict(Kp=R_p_f / R_p_in, Ki=1 / (R_i * C_i), Kd=R_d * C_d, tau_f=R_ds * C_d)


def test_pid_gains_from_components():
    pid = OpAmpPID(**PID_PARTS)
    expected = pid_gains(**PID_PARTS)
    for name, value in expected.items():
        assert getattr(pid, name) == approx(value, 1e-12), name


def test_pid_tf_is_the_textbook_pid():
    g = pid_gains(**PID_PARTS)
    G = OpAmpPID(**PID_PARTS).tf()
    assert (G.input_labels, G.output_labels) == (["e"], ["u"])
    assert_frequency_response(
        G, lambda s: g["Kp"] + g["Ki"] / s + g["Kd"] * s / (g["tau_f"] * s + 1))


GAIN_SETS = [dict(Kp=2.0, Ki=5.0, Kd=0.1, tau_f=1e-3), dict(Kp=0.5, Ki=200.0, Kd=1e-3, tau_f=1e-5)]


@pytest.mark.parametrize("gains", GAIN_SETS)
def test_from_gains_round_trip(gains):
    pid = OpAmpPID.from_gains(**gains)
    for name, value in gains.items():
        assert getattr(pid, name) == approx(value, 1e-12), name


@pytest.mark.parametrize("gains", GAIN_SETS)
def test_from_gains_components(gains):
    R = 22e3
    pid = OpAmpPID.from_gains(**gains, R=R)
    expected = dict(R_p_in=R, R_p_f=gains["Kp"] * R, R_i=R, C_i=1 / (gains["Ki"] * R),
                    R_d=gains["Kd"] * R / gains["tau_f"], C_d=gains["tau_f"] / R, R_ds=R)
    assert pid.values() == {k: approx(v, 1e-12) for k, v in expected.items()}


@pytest.mark.parametrize("gains", GAIN_SETS)
def test_from_gains_tf(gains):
    G = OpAmpPID.from_gains(**gains).tf()
    assert_frequency_response(
        G, lambda s: gains["Kp"] + gains["Ki"] / s + gains["Kd"] * s / (gains["tau_f"] * s + 1))


def test_pid_stages():
    stages = OpAmpPID(**PID_PARTS).stages()
    assert stages == {
        "P": InvertingAmplifier(R_in=10e3, R_f=20e3),
        "I": Integrator(R=100e3, C=2e-6),
        "D": FilteredDifferentiator(R=47e3, C=1e-6, R_s=1e3),
    }
