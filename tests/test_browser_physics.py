"""What the microsims' views evaluate in the browser, run in Node.js against Python.

The JavaScript the views load is the physics sympy prints from the models' laws
(``ctrlmodels/microsims/_codegen.py``) and one library of generic numerics
(``js/lti.js``, ``js/format.js``).  Here each piece is compared, over many inputs,
with an independent Python computation: scipy's matrix exponential, the closed
forms and root brackets of ``ctrlmodels.analysis``, Python's own number formatting,
and the models' ``ss()``/``coefficients()`` (numpy through sympy's lambdify, a
different printer from the one the browser gets).
"""

from __future__ import annotations


import numpy as np
import pytest
import scipy.linalg

import ctrlmodels
from ctrlmodels import analysis
from ctrlmodels.lumped import LumpedModel
from ctrlmodels.microsims._browser import JS, LIBRARY
from ctrlmodels.microsims._codegen import constants, state_space_js, transfer_function_js
from ctrlmodels.microsims._view import eng, nice_ceiling, time_unit
from ctrlmodels.microsims.rlc_explorer import format_pole

from helpers import run_node

LIBRARY_JS = "\n".join((JS / name).read_text() for name in LIBRARY)
SEED = 17          # each test draws its own cases, whichever worker runs it


def library(body: str, payload, physics: str = ""):
    return run_node(physics + LIBRARY_JS.replace("const SVG_NS", "const _SVG_NS") + body,
                    payload)


def test_number_formats_are_pythons():
    rng = np.random.default_rng(SEED)
    values = np.concatenate([10.0 ** rng.uniform(-11, 8, 400), -(10.0 ** rng.uniform(-9, 7, 100)),
                             [0.0, 1.0, 9.9995, 99.95, 1000.0, 1e4, 0.0001, 0.00009999, 123456.7,
                              2.5, 0.125, 1e-5, 3.14159e-5]])
    values = [float(v) for v in values]
    seen = library("output(INPUT.map((v) => [formatG(v, 4), formatG(v, 3), eng(v, 'F'), "
                   "timeUnit(Math.abs(v))]));", values)
    for v, (g4, g3, engineering, unit) in zip(values, seen, strict=True):
        assert g4 == format(v, ".4g") and g3 == format(v, ".3g"), v
        assert engineering == eng(v, "F"), v
        assert tuple(unit) == time_unit(abs(v)), v
    poles = [[-500.0, -866.0254], [-3.0, 0.0], [-1e-3, 2.5e4], [-1234.5, 1e-20]]
    assert library("output(INPUT.map(formatPole));", poles) == \
        [format_pole(complex(*p)) for p in poles]


def test_round_ceilings_are_pythons():
    rng = np.random.default_rng(SEED)
    values = [float(v) for v in 10.0 ** rng.uniform(-7, 4, 300)] + [0.01, 0.0008, 1.2, 5e-5]
    assert library("output(INPUT.map(niceCeiling));", values) == \
        [nice_ceiling(v) for v in values]


def test_matrix_exponential_is_scipys():
    rng = np.random.default_rng(SEED)
    matrices = []
    for n in (1, 2, 3, 4, 5):
        for scale in (1e-3, 1.0, 30.0):
            matrices.append((rng.normal(size=(n, n)) * scale).tolist())
    # the steps the views take: R = 1 Ω, L = 1 H, C = 0.1 µF over 1/16 period; a stiff circuit
    matrices.append((np.array([[0.0, 1e7], [-1.0, -1.0]]) * 1.24e-4).tolist())
    matrices.append((np.array([[-1e6, 0.0], [0.0, -10.0]]) * 1.25e-3).tolist())
    seen = library("output(INPUT.map(expm));", matrices)
    for M, E in zip(matrices, seen, strict=True):
        expected = scipy.linalg.expm(np.array(M))
        scale = max(np.max(np.abs(expected)), 1e-300)
        assert np.allclose(E, expected, rtol=1e-10, atol=1e-12 * scale), M


def test_damping_poles_and_time_windows_are_the_analysis_modules():
    rng = np.random.default_rng(SEED)
    cases = [(float(wn), float(z)) for wn, z in
             zip(10.0 ** rng.uniform(-2, 6, 300), np.concatenate(
                 [rng.uniform(0, 3, 290), [0.0, 1.0, 1 + 1e-7, 1 - 1e-7, 1 + 2e-6, 50.0, 1e-5,
                                           0.999, 1.001, 2.0]]), strict=True)]
    seen = library("output(INPUT.map(([wn, z]) => [classifyDamping(z, 1e-6), "
                   "secondOrderPoles(wn, z, 1e-6), timeWindow(wn, z, 1e-6)]));", cases)
    for (wn, zeta), (regime, poles, window) in zip(cases, seen, strict=True):
        assert regime == analysis.classify_damping(zeta), (wn, zeta)
        expected = analysis.second_order_poles(wn, zeta)
        np.testing.assert_allclose(np.array(poles) @ [1, 1j], expected, rtol=1e-12,
                                   atol=1e-12 * wn)
        assert window == pytest.approx(analysis.time_window(wn, zeta), rel=1e-12)


def test_step_metrics_are_the_exact_ones():
    """On the standard second-order system, against root brackets of its closed form."""
    rng = np.random.default_rng(SEED)
    cases = [(float(wn), float(z)) for wn, z in zip(
        10.0 ** rng.uniform(-1, 5, 120),
        np.concatenate([rng.uniform(0.02, 3, 110), [1.0, 1e-3, 0.9976, 1.021, 5.0, 0.05, 0.7,
                                                    0.3, 1.5, 20.0]]), strict=True)]
    cases.append((91778.0412035339, 5.0))       # stiff: fast pole 9.1e5, slow 9.3e3 rad/s
    seen = library("""
output(INPUT.map(([wn, z]) => {
  const sys = { A: [[0, 1], [-wn * wn, -2 * z * wn]], B: [[0], [wn * wn]], C: [[1, 0]], D: [[0]] };
  return stepMetrics(sys, [1], 0, secondOrderPoles(wn, z, 1e-6), 0.02);
}));""", cases)
    for (wn, zeta), m in zip(cases, seen, strict=True):
        expected = analysis.second_order_metrics(wn, zeta)
        assert m["final"] == pytest.approx(1, rel=1e-12)
        # a stiff system's states carry ~1e-10 of rounding after a thousand steps
        assert m["settling"] == pytest.approx(expected.settling_time, rel=1e-7), (wn, zeta)
        if analysis.classify_damping(zeta) == "underdamped":
            # near critical damping the extremum is a zero of e^(-45)·sin(wd t): 1e-9 of it
            assert m["peakTime"] == pytest.approx(expected.peak_time, rel=1e-7), (wn, zeta)
            assert m["overshoot"] == pytest.approx(expected.overshoot, abs=1e-7), (wn, zeta)
        else:
            assert m["peakTime"] is None and m["overshoot"] == 0, (wn, zeta)


MODELS = [m for m in (getattr(ctrlmodels, n) for n in ctrlmodels.__all__)
          if isinstance(m, type) and issubclass(m, LumpedModel)]


def random_model(model_class, rng):
    """The model at random parameter values its rules allow (positive ones log-uniform)."""
    for _ in range(50):
        values = {name: float(10.0 ** rng.uniform(-2, 2)) for name in model_class.parameters()}
        try:
            return model_class(**values)
        except ValueError:
            continue
    raise AssertionError(f"no valid random {model_class.__name__}")


@pytest.mark.parametrize("model_class", MODELS, ids=lambda m: m.__name__)
@pytest.mark.filterwarnings("ignore:T_amb = .* colder than any room:UserWarning")
def test_printed_physics_evaluates_to_the_models_numbers(model_class):
    rng = np.random.default_rng(SEED)
    outputs = model_class.outputs()
    physics = constants("PHYSICS", ss=state_space_js(model_class, outputs), tf=transfer_function_js(
        model_class, model_class.default_input, model_class.default_output))
    models = [random_model(model_class, rng) for _ in range(20)]
    seen = library("output(INPUT.map((p) => [PHYSICS.ss(p), PHYSICS.tf(p)]));",
                   [m.values() for m in models], physics=physics)
    for model, (ss, tf) in zip(models, seen, strict=True):
        expected = model.ss(outputs)
        for name in "ABCD":
            np.testing.assert_allclose(np.array(ss[name], float).reshape(
                getattr(expected, name).shape), getattr(expected, name), rtol=1e-12, atol=1e-300,
                err_msg=f"{model!r} {name}")
        num, den = model.coefficients()
        np.testing.assert_allclose(tf["num"], num, rtol=1e-12, err_msg=repr(model))
        np.testing.assert_allclose(tf["den"], den, rtol=1e-12, err_msg=repr(model))


def test_printed_motor_power_is_v_i_in_and_torque_times_speed_converted():
    """The DC motor microsim's power labels: P_elec = v_a·i_a and P_mech = Kt·i_a·ω,
    worked by hand at 24 V, 3 A, 150 rad/s, Kt = 0.05 N·m/A (72 W in, 22.5 W converted),
    and the model's own DCMotor.power at random states."""
    from ctrlmodels import DCMotor
    from ctrlmodels.microsims.dc_motor import _power_js

    rng = np.random.default_rng(SEED)
    motor = DCMotor(Ra=2.0, La=0.005, Kt=0.05, Ke=0.05, J=0.01, B=1e-3)
    states = [(24.0, 3.0, 150.0)] + [tuple(float(v) for v in rng.uniform(-30, 30, 3))
                                     for _ in range(20)]
    seen = library("output(INPUT.states.map(([v, i, w]) => PHYSICS.power(INPUT.p, v, i, w)));",
                   {"p": motor.values(), "states": states},
                   physics=constants("PHYSICS", power=_power_js()))
    assert seen[0] == pytest.approx({"electrical": 72.0, "converted": 22.5}, rel=1e-15)
    for (v, i, w), shown in zip(states, seen, strict=True):
        expected = motor.power(v, i, w)
        assert shown["electrical"] == pytest.approx(float(expected["electrical"]), rel=1e-15)
        assert shown["converted"] == pytest.approx(float(expected["converted"]), rel=1e-15)


def test_a_view_draws_every_move_and_tells_the_kernel_once_the_moves_pause():
    """``ownWrites``: each move sets the model and draws at once; the kernel hears of the
    moves in one ``save_changes`` after they pause (not one message per move, which keeps
    JupyterLab's kernel indicator redrawing), and then ``settled`` runs (where the views
    announce their readouts); the view's own change events draw nothing twice, a change
    from Python draws."""
    seen = library("""
const log = [];
const model = { values: {}, listeners: [],
  set(k, v) { this.values[k] = v; this.listeners.forEach((f) => f()); },
  save_changes() { log.push(["save", { ...this.values }]); } };
const { set, redraw } = ownWrites(model, () => log.push(["draw"]),
  { pause: 50, settled: () => log.push(["settled"]) });
model.listeners.push(redraw);
const wait = (ms) => new Promise((done) => setTimeout(done, ms));
for (const R of [1, 2, 3]) set({ R });
await wait(0);                              // timers ordered: this one fires first
for (const R of [4, 5]) set({ R });
log.push(["paused?"]);
await wait(60);                             // after the last move's 50 ms
log.push(["paused"]);
redraw();                                   // a change from the kernel
output(log);
""", None)
    assert seen == [["draw"]] * 5 + [["paused?"], ["save", {"R": 5}], ["settled"], ["paused"],
                                     ["draw"]]
