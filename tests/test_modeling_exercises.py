"""The exercises where the student models a system the notebook has not: notebook 04's two
masses and springs in series, notebook 09's voice coil (its laws written in code).

Every key is derived by the package (ctrlmodels.derivation from the laws in the exercise
sets); here each is held against a hand derivation written out below, and against a
matrix-exponential step response of the state equations written out by hand.  Then the
worked-solution mechanism: locked until an answer has been checked.
"""

from __future__ import annotations

import control
import numpy as np
import pytest
import sympy

from ctrlmodels.derivation import Laws, Signal, time_signal
from ctrlmodels.exercises import ElementLaws, Exercise, Symbolic, exercise_set
from ctrlmodels.exercises.sets_systems import VOICE_COIL_CODE, VOICE_COIL_LAWS
from tests.helpers import linear_response, same

s = sympy.Symbol("s")


def symbols(names):
    return {x.name: x for x in sympy.symbols(names, positive=True)}


def step_of(expr, values, timepts):
    """The unit-step response of the transfer function ``expr`` at ``values``."""
    num, den = sympy.fraction(sympy.cancel(expr.subs(values)))
    G = control.tf([float(c) for c in sympy.Poly(num, s).all_coeffs()],
                   [float(c) for c in sympy.Poly(den, s).all_coeffs()])
    return control.step_response(G, timepts).outputs


# --------------------------------------------------------------------------- the keys


def test_two_mass_key_is_the_hand_derivation_and_the_state_equations():
    key = exercise_set("04-mass-spring-damper")["two_mass"].answer_key
    m1, m2, k1, k2, b = symbols("m1 m2 k1 k2 b").values()
    # Newton: (m1 s² + k1 + k2) X1 = F + k2 X2 and (m2 s² + b s + k2) X2 = k2 X1 (Cramer)
    hand = k2 / ((m1 * s**2 + k1 + k2) * (m2 * s**2 + b * s + k2) - k2**2)
    assert same(hand, key)
    values = {"m1": 1.5, "m2": 0.5, "k1": 40.0, "k2": 25.0, "b": 3.0}
    m1_, m2_, k1_, k2_, b_ = values.values()
    A = [[0, 1, 0, 0],                                 # states x1, v1, x2, v2
         [-(k1_ + k2_) / m1_, 0, k2_ / m1_, 0],
         [0, 0, 0, 1],
         [k2_ / m2_, 0, -k2_ / m2_, -b_ / m2_]]
    B = [0, 1 / m1_, 0, 0]
    timepts = np.linspace(0, 8, 801)
    reference = linear_response(A, B, np.zeros(4), timepts)[2]        # x2 after a unit force
    np.testing.assert_allclose(step_of(key, {symbols("m1 m2 k1 k2 b")[n]: v
                                             for n, v in values.items()}, timepts),
                               reference, rtol=0, atol=1e-8 * np.abs(reference).max())
    assert reference[-1] == pytest.approx(1 / values["k1"], rel=2e-2)  # settles at F/k1


def test_series_springs_key_is_the_mass_spring_damper_with_the_series_stiffness():
    key = exercise_set("04-mass-spring-damper")["series_springs"].answer_key
    m, b, k1, k2 = symbols("m b k1 k2").values()
    # compliances add: 1/k = 1/k1 + 1/k2
    assert same(1 / (m * s**2 + b * s + 1 / (1 / k1 + 1 / k2)), key)


def test_voice_coil_keys_are_the_hand_derivation_and_the_state_equations():
    exercises = exercise_set("09-modeling-procedure")
    full, fast = exercises["coil_laws"].answer_key, exercises["coil_fast"].answer_key
    R, L, K_f, m, k = symbols("R L K_f m k").values()
    # KVL (L s + R) I = V - K_f s X; Newton (m s² + k) X = K_f I
    assert same(K_f / ((L * s + R) * (m * s**2 + k) + K_f**2 * s), full)
    assert same((K_f / R) / (m * s**2 + (K_f**2 / R) * s + k), fast)
    values = {"R": 4.0, "L": 0.5e-3, "K_f": 5.0, "m": 0.02, "k": 2000.0}
    v = {symbols("R L K_f m k")[n]: x for n, x in values.items()}
    A = [[-values["R"] / values["L"], 0, -values["K_f"] / values["L"]],     # states i, x, v
         [0, 0, 1],
         [values["K_f"] / values["m"], -values["k"] / values["m"], 0]]
    B = [1 / values["L"], 0, 0]
    timepts = np.linspace(0, 0.05, 501)
    reference = linear_response(A, B, np.zeros(3), timepts)[1]
    np.testing.assert_allclose(step_of(full, v, timepts), reference, rtol=0,
                               atol=1e-8 * np.abs(reference).max())


# --------------------------------------------------------------------------- the checks


def test_two_mass_and_series_springs_diagnose_the_likely_slips():
    exercises = exercise_set("04-mass-spring-damper")
    pushed = exercises["two_mass"].check("k2/((m1*s^2 + k1 + k2)*(m2*s^2 + b*s + k2) - k2^2)")
    assert pushed
    wrong = exercises["two_mass"].check("(m2*s^2 + b*s + k2)/((m1*s^2 + k1 + k2)*(m2*s^2 + b*s"
                                        " + k2) - k2^2)")
    assert not wrong and "X1/F" in wrong.message
    parallel = exercises["series_springs"].check("1/(m*s^2 + b*s + k1 + k2)")
    assert not parallel and "side by side" in parallel.message
    assert exercises["series_springs"].check("1/(m s^2 + b s + k1 k2/(k1 + k2))")


def coil_laws(kvl: str, newton: str) -> Laws:
    """The laws a student writes in notebook 09's cell, with the two balances given."""
    namespace = {"sympy": sympy, "Laws": Laws, "Signal": Signal, "time_signal": time_signal}
    exec(VOICE_COIL_CODE.format(kvl=kvl, newton=newton), namespace)   # our own template
    return namespace["coil"]


def test_voice_coil_laws_written_by_the_student_are_derived_and_compared():
    ex = exercise_set("09-modeling-procedure")["coil_laws"]
    assert isinstance(ex.checker, ElementLaws)
    assert ex.check(coil_laws(**VOICE_COIL_LAWS))
    no_emf = ex.check(coil_laws("sympy.Eq(v_in, R * i + L * i.diff())",
                                VOICE_COIL_LAWS["newton"]))
    assert not no_emf and "without the back-EMF" in no_emf.message
    no_spring = ex.check(coil_laws(VOICE_COIL_LAWS["kvl"], "sympy.Eq(m * v.diff(), K_f * i)"))
    assert not no_spring and "lacks k" in no_spring.message
    unfinished = ex.check(coil_laws("...", "..."))
    assert not unfinished and "Not finished" in unfinished.message
    trivial = ex.check(coil_laws(VOICE_COIL_LAWS["kvl"], "sympy.Eq(0, 0)"))      # True
    assert not trivial and "not an equation" in trivial.message
    missing = ex.check(coil_laws(VOICE_COIL_LAWS["kvl"], "sympy.Eq(v, x.diff())"))
    assert not missing and "law missing" in missing.message
    assert ex.check("K_f/((L*s + R)*(m*s^2 + k) + K_f^2*s)")       # typed, as the quiz asks
    assert ex.check(lambda: coil_laws(**VOICE_COIL_LAWS))             # a laws() not called


def test_laws_without_the_asked_signals_are_told_so():
    check = exercise_set("09-modeling-procedure")["coil_laws"].checker
    rc = Laws((Signal("u", "V", "input"), Signal("y", "V", "output")), (),
              (sympy.Eq(time_signal("u"), time_signal("y")),), "KVL", (), ("u",))
    feedback = check.check(rc)
    assert not feedback and "no signal 'v_in'" in feedback.message
    assert not check.check(42.0) and not check.check("not an expression ((")


def test_notebook_09_cell_is_the_template_of_the_worked_solution():
    import json
    from pathlib import Path
    nb = json.loads((Path(__file__).parents[1] / "notebooks" / "09-modeling-procedure.ipynb")
                    .read_text())
    cell = next("".join(c["source"]) for c in nb["cells"]
                if "exercises[\"coil_laws\"].check(coil)" in "".join(c["source"]))
    assert len(cell.splitlines()) <= 15
    namespace = {"sympy": sympy, "exercises": exercise_set("09-modeling-procedure")}
    filled = cell.replace("...,    #", f"{VOICE_COIL_LAWS['kvl']},    #", 1) \
                 .replace("...),   #", f"{VOICE_COIL_LAWS['newton']}),   #", 1)
    exec(filled.rpartition("\n")[0], namespace)                       # the cell but its check
    assert namespace["exercises"]["coil_laws"].checker.check(namespace["coil"])


# --------------------------------------------------------------------------- worked solutions


@pytest.mark.parametrize(("set_key", "key"), [("04-mass-spring-damper", "two_mass"),
                                              ("04-mass-spring-damper", "series_springs"),
                                              ("09-modeling-procedure", "coil_laws"),
                                              ("09-modeling-procedure", "coil_fast")])
def test_new_exercises_have_a_hint_and_a_solution_that_shows_the_derived_key(set_key, key):
    ex = exercise_set(set_key)[key]
    assert ex.hint and ex.worked_solution
    assert sympy.latex(sympy.Symbol("s")) in ex.worked_solution
    assert ".solution()" in ex._repr_markdown_()


def test_solution_opens_only_after_an_answer_has_been_checked():
    ex = Exercise("tau", "τ?", Symbolic(1 / (s + 1), {}), hint="Look at the pole.",
                  solution="τ = 1 s, the inverse of the pole.")
    assert "Try **tau** first" in ex.solution().text and "Look at the pole" in str(ex.solution())
    ex.check(...)                                    # the notebook's placeholder: no attempt
    ex.check(None)
    assert "Try" in ex.solution()._repr_markdown_()
    assert not ex.check("1/s")                       # a wrong attempt opens it
    assert "τ = 1 s, the inverse of the pole." in ex.solution().text
    plain = Exercise("tau", "τ?", Symbolic(1 / (s + 1), {}), hint="h")
    assert "no worked solution" in plain.solution().text and ".solution()" not in \
        plain._repr_markdown_()
    with pytest.raises(TypeError):
        Exercise("tau", "τ?", Symbolic(1 / (s + 1), {}), solution=3)


def test_laws_template_with_dots_is_no_attempt():
    ex = Exercise("coil", "laws?", exercise_set("09-modeling-procedure")["coil_laws"].checker,
                  solution="the laws")
    ex.check(coil_laws("...", "..."))
    assert "Try" in ex.solution().text
    ex.check(coil_laws(**VOICE_COIL_LAWS))
    assert ex.solution().text.endswith("the laws")
