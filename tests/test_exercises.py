"""The self-check exercises: every key accepted in every form, wrong answers told why.

The chapter's five self-check questions are pinned to numbers worked by hand
in this file, not to the models.  The quizzes as a reader of the website meets
them are tested in ``test_quiz_pages.py``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
import subprocess
import sys
import time

import pint
import pytest
import sympy

from ctrlmodels.exercises import (SET_KEYS, Choice, Exercise, ExerciseSet, Feedback, Numeric,
                                  Symbolic, all_sets, exercise_set)
from ctrlmodels.exercises import symbolic

ureg = pint.get_application_registry()
SECTION_KEYS = [key for key in SET_KEYS if key != "12-self-check"]
EXERCISES = [pytest.param(s.key, e.key, id=f"{s.key}/{e.key}") for s in all_sets() for e in s]
NUMERIC = [p for p in EXERCISES if isinstance(exercise_set(p.values[0])[p.values[1]].checker,
                                              Numeric)]
SYMBOLIC = [p for p in EXERCISES if isinstance(exercise_set(p.values[0])[p.values[1]].checker,
                                               Symbolic)]
CHOICE = [p for p in EXERCISES if isinstance(exercise_set(p.values[0])[p.values[1]].checker,
                                             Choice)]


def exercise(set_key: str, key: str) -> Exercise:
    return exercise_set(set_key)[key]


def pint_unit(unit: str) -> str:
    """The chapter's typography spelled for pint (as a student would type it)."""
    for glyph, spelling in {"·": "*", "²": "**2", "Ω": "ohm", "°C": "degC", "°": "deg"}.items():
        unit = unit.replace(glyph, spelling)
    return unit


# --------------------------------------------------------------------------- the catalogue


def test_every_notebook_has_a_set_in_reading_order():
    assert SET_KEYS == ("01-first-order-circuits", "02-series-rlc", "03-op-amp-circuits",
                        "04-mass-spring-damper", "05-rotational-systems",
                        "06-pendulum-linearization", "07-gears-and-levers", "08-dc-motors",
                        "09-modeling-procedure", "10-fluid-thermal", "11-analogous-systems",
                        "12-self-check")
    assert [s.key for s in all_sets()] == list(SET_KEYS)


@pytest.mark.parametrize("key", SECTION_KEYS)
def test_section_sets_mix_three_to_seven_numeric_symbolic_and_conceptual(key):
    s = exercise_set(key)
    assert 3 <= len(s) <= 7                 # five, and two where the student models
    kinds = {next(k for k in (Numeric, Symbolic, Choice) if isinstance(e.checker, k))
             for e in s}                    # ElementLaws is a Symbolic
    assert kinds == {Numeric, Symbolic, Choice}


def test_unknown_set_is_refused_with_the_list():
    with pytest.raises(KeyError, match="02-series-rlc"):
        exercise_set("13-control-design")


def test_set_found_by_notebook_file_name():
    assert exercise_set("notebooks/02-series-rlc.ipynb") is exercise_set("02-series-rlc")


def test_set_lookup_by_key_and_position_and_points():
    s = exercise_set("12-self-check")
    assert s["tau"] is s[0] and "tau" in s and list(s)[0] is s[0]
    assert s.max_points == sum(e.points for e in s) == len(s)
    with pytest.raises(KeyError, match="tau"):
        s["no-such-exercise"]


@pytest.mark.integration
def test_importing_the_package_builds_nothing_and_loads_no_display_libraries():
    code = ("import sys, time, ctrlmodels\n"
            "before = set(sys.modules)\n"
            "import ctrlmodels.exercises as ex\n"
            "new = {m.split('.')[0] for m in set(sys.modules) - before}\n"
            "print(sorted(new & {'pint', 'jupyterquiz', 'ipywidgets', 'matplotlib', 'IPython'}),"
            " ex.catalog.exercise_set.cache_info().currsize)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["[]", "0"]


# --------------------------------------------------------------------------- the key, in every form


def numeric_forms(ex: Exercise) -> list:
    check = ex.checker
    key, unit = check.key, pint_unit(check.unit)
    forms = [key, repr(key), f"  {key!r}  "]
    if unit:
        quantity = ureg.Quantity(key, unit)
        base = quantity.to_base_units()
        forms += [quantity, f"{key!r} {unit}", f"{key!r}{unit}", f"{base.magnitude!r} {base.units}"]
    else:
        forms += [ureg.Quantity(key, ""), f"{100 * key!r} %"]
    return forms


@pytest.mark.parametrize(("set_key", "key"), NUMERIC)
def test_numeric_key_accepted_as_number_quantity_and_string(set_key, key):
    ex = exercise(set_key, key)
    for form in numeric_forms(ex):
        feedback = ex.check(form)
        assert feedback.correct, (form, feedback.message)
        assert feedback.points == ex.points == feedback.max_points


@pytest.mark.parametrize(("set_key", "key"), NUMERIC)
def test_numeric_key_accepted_just_inside_the_tolerance_and_not_outside(set_key, key):
    ex = exercise(set_key, key)
    rtol = ex.checker.rtol
    assert ex.check(ex.answer_key * (1 + 0.9 * rtol))
    assert not ex.check(ex.answer_key * (1 + 1.5 * rtol))


def symbolic_forms(ex: Exercise) -> list:
    key = ex.checker.key
    s = ex.checker.symbols["s"]
    num, den = sympy.fraction(sympy.cancel(key))
    lead = sympy.Poly(den, s).LC()
    monic = f"({sympy.sstr(sympy.expand(num / lead))})/({sympy.sstr(sympy.expand(den / lead))})"
    typed = sympy.sstr(key).replace("**", "^").replace("*", " ")
    return [key, sympy.sstr(key), monic, sympy.sstr(sympy.factor(key)), typed,
            f"G(s) = {sympy.sstr(key)}"]


@pytest.mark.parametrize(("set_key", "key"), SYMBOLIC)
def test_symbolic_key_accepted_as_expression_and_rearranged_strings(set_key, key):
    ex = exercise(set_key, key)
    for form in symbolic_forms(ex):
        feedback = ex.check(form)
        assert feedback.correct, (form, feedback.message)


def test_the_exact_screen_shows_a_difference_only_where_there_is_one():
    """``_nonzero_somewhere`` may answer True only for an expression that is not 0 for
    all values: its values at the probes, worked by hand, and zeros in disguise."""
    R, C, s = (sympy.Symbol(n, positive=True) for n in ("R", "C", "s"))
    # the probes: s (the only symbol) = 7/3, then 20/5 = 4; C, R, s (sorted) = 7/3, 11/8, 15/13
    assert symbolic._probe({s}, 0) == {s: sympy.Rational(7, 3)}
    assert symbolic._probe({R, C, s}, 0) == {C: sympy.Rational(7, 3), R: sympy.Rational(11, 8),
                                             s: sympy.Rational(15, 13)}
    assert symbolic._nonzero_somewhere(s - sympy.Rational(7, 3))     # 0 at 7/3, 5/3 at 4
    assert not symbolic._nonzero_somewhere((s - sympy.Rational(7, 3)) * (s - 4))   # 0 at both
    zeros = [(s**2 - 1) / (s - 1) - (s + 1),
             1 / (R * C * s + 1) - (1 / (R * C)) / (s + 1 / (R * C)),
             sympy.sqrt(R) ** 2 - R, sympy.exp(s) * sympy.exp(-s) - 1,
             1 / (s - sympy.Rational(7, 3)) + 1 / (sympy.Rational(7, 3) - s)]   # a pole at 7/3
    for zero in zeros:
        assert not symbolic._nonzero_somewhere(zero), zero
    # not rational at either probe (√(10/3) - 1, √5 - 1): not shown; the exact comparison
    # decides, and finds them different
    assert not symbolic._nonzero_somewhere(sympy.sqrt(s + 1) - 1)
    assert not symbolic._same(sympy.sqrt(s + 1), sympy.Integer(1))
    assert symbolic._nonzero_somewhere(sympy.sqrt(s) - 1)                   # √4 - 1 = 1
    assert symbolic._nonzero_somewhere(1 / (R * C * s + 1) - 1 / (R * C * s))


def test_rc_transfer_function_accepted_in_the_forms_students_write():
    ex = exercise("01-first-order-circuits", "tf")
    for form in ("1/(1 + R*C*s)", "(1/(R*C))/(s + 1/(R*C))", "1/(R C s + 1)",
                 "1/(s*R*C + 1.0)", "(R*C)^-1/(s + 1/(R*C))", "1 / (R·C·s + 1)"):
        assert ex.check(form), form


def test_symbolic_key_accepted_with_plain_symbols_of_the_same_names():
    ex = exercise("01-first-order-circuits", "tf")
    R, C, s = sympy.symbols("R C s")          # no assumptions: matched by name
    assert ex.check(1 / (R * C * s + 1))


@pytest.mark.parametrize(("set_key", "key"), CHOICE)
def test_choice_key_accepted_as_text_letter_and_index(set_key, key):
    ex = exercise(set_key, key)
    check = ex.checker
    index = check.options.index(check.key)
    letter = "ABCDEFGH"[index]
    for form in (check.key, check.key.upper(), f"  {check.key}. ", letter, letter.lower(),
                 f"({letter.lower()})", index):
        assert ex.check(form), form


# --------------------------------------------------------------------------- wrong answers


@pytest.mark.parametrize(("set_key", "key"), NUMERIC)
def test_numeric_wrong_answer_rejected_with_a_message(set_key, key):
    ex = exercise(set_key, key)
    feedback = ex.check(ex.answer_key * 1.37)
    assert not feedback and feedback.points == 0 and feedback.message


@pytest.mark.parametrize(("set_key", "key"), NUMERIC)
def test_numeric_named_alternatives_are_wrong_and_named(set_key, key):
    check = exercise(set_key, key).checker
    for name, value in check.alternatives.items():
        feedback = check.check(value)
        assert not feedback
        formula = re.sub(r" \([^()]*\)$", "", name)        # "formula (comment)"
        assert f"that is what {formula} gives" in feedback.message


@pytest.mark.parametrize(("set_key", "key"), SYMBOLIC)
def test_symbolic_wrong_answers_rejected(set_key, key):
    ex = exercise(set_key, key)
    s = ex.checker.symbols["s"]
    for wrong in (ex.answer_key + 1, ex.answer_key * s, 1 / ex.answer_key, -ex.answer_key):
        feedback = ex.check(sympy.sstr(wrong))
        assert not feedback, wrong
        assert feedback.message
    for name, value in ex.checker.alternatives.items():
        feedback = ex.checker.check(sympy.sstr(value))
        assert not feedback and name in feedback.message


@pytest.mark.parametrize(("set_key", "key"), CHOICE)
def test_choice_wrong_options_rejected_with_their_explanation(set_key, key):
    check = exercise(set_key, key).checker
    for option in check.options:
        if option == check.key:
            continue
        feedback = check.check(option)
        assert not feedback
        assert check.explanations.get(option, "that is not the answer") in feedback.message


# a guard against a check that hangs (a tower of powers, a huge expansion), not a claim
# about speed: a check returns in milliseconds, and an unbounded one never would
HANG_SECONDS = 10

GARBAGE = [None, ..., [1, 2], (1,), {"a": 1}, set(), "", "   ", "banana", "1 banana", "1,5",
           b"1 ms", object(), float("nan"), float("inf"), 1j, True, "__import__('os')",
           "1e999", "10**10**10 s", "(" * 300, "x" * 5000, sympy.Symbol("zz"),
           sympy.Eq(sympy.Symbol("a"), 1)]


@pytest.mark.parametrize(("set_key", "key"), EXERCISES)
def test_garbage_gets_feedback_never_an_exception(set_key, key):
    ex = exercise(set_key, key)
    for garbage in GARBAGE:
        start = time.perf_counter()
        feedback = ex.check(garbage)
        assert isinstance(feedback, Feedback)
        assert not feedback.correct, garbage
        assert feedback.message and feedback.points == 0
        assert time.perf_counter() - start < HANG_SECONDS


def test_an_answer_whose_conversion_raises_gets_feedback():
    class Hostile:
        def __float__(self):
            raise RuntimeError("boom")

        def __str__(self):
            raise RuntimeError("boom")

    for s in all_sets():
        for ex in s:
            assert not ex.check(Hostile())


# --------------------------------------------------------------------------- the promised feedback


def test_power_of_ten_is_named_with_the_prefix():
    tau = exercise("12-self-check", "tau")                  # asked in ms
    message = tau.check(0.001).message                      # the value in s
    assert "off by a factor 10^-3 — check your units/prefixes" in message
    assert "the value in s" in message
    assert "10^3" in tau.check("1 s").message


def test_rad_per_second_against_hertz():
    wn = exercise("12-self-check", "wn")                    # 5 rad/s
    assert "Hz" in wn.check(5 / (2 * math.pi)).message
    assert "2π" in wn.check(5 / (2 * math.pi)).message
    assert "2π" in wn.check(ureg.Quantity(5, "Hz")).message  # pint alone would read 5 rad/s
    assert wn.check("0.7958 Hz")                            # f_n in Hz is the same frequency
    assert wn.check(ureg.Quantity(47.75, "rpm"))


def test_degrees_against_radians():
    validity = exercise("06-pendulum-linearization", "validity")     # asked in degrees
    in_radians = ureg.Quantity(validity.answer_key, "deg").to("rad").magnitude
    assert "radians" in validity.check(in_radians).message
    assert validity.check(f"{in_radians} rad")


def test_named_wrong_formula():
    zeta = exercise("12-self-check", "zeta")
    # ζ = b/(2km) = 4/(2·50·2) = 0.02
    assert "that is what ζ = b/(2km) gives" in zeta.check(0.02).message


def test_sign_error():
    assert "wrong sign" in exercise("12-self-check", "pole").check(1000).message
    # G = -R_f/R_in = -330/22 = -15
    assert "wrong sign" in exercise("03-op-amp-circuits", "amp_gain").check(15).message


def test_wrong_dimension_is_explained_and_the_reciprocal_spotted():
    message = exercise("12-self-check", "tau").check("1000 1/s").message
    assert "dimension" in message and "reciprocal" in message


def test_symbolic_feedback():
    tf = exercise("01-first-order-circuits", "tf")
    assert "reciprocal" in tf.check("R*C*s + 1").message
    assert "wrong sign" in tf.check("-1/(R*C*s + 1)").message
    assert "missing a factor of 1/2" in tf.check("2/(R*C*s + 1)").message
    assert "missing a factor of R" in tf.check("1/(R*(R*C*s + 1))").message
    assert "denominator (poles) differ" in tf.check("1/(R*s + 1)").message
    assert "contains symbols that do not belong: x" in tf.check("1/(x*s + 1)").message
    assert "contains symbols that do not belong: x" in tf.check(
        1 / (sympy.Symbol("x") * sympy.Symbol("s") + 1)).message
    assert "R*C*s" in tf.check("1/(RCs + 1)").message      # the product spelled out
    assert "V_R/V_in" in tf.check("R*C*s/(R*C*s + 1)").message


def test_choice_feedback_explains_the_chosen_option():
    spring = exercise("12-self-check", "spring_analog")
    assert "mass" in spring.check("inductor").message
    assert "damper" in spring.check("A").message


def test_wrong_answer_carries_the_hint_and_points_scale():
    ex = Exercise("tau", "τ?", Numeric(1.0, "ms"), points=2, hint="τ = RC.")
    assert ex.check("1 ms").points == 2 and ex.check("1 ms").max_points == 2
    wrong = ex.check("2 ms")
    assert wrong.points == 0 and wrong.max_points == 2 and "τ = RC." in wrong.message


@pytest.mark.parametrize("blank", [..., None])
def test_no_answer_yet_gets_no_hint(blank):
    ex = Exercise("tau", "τ?", Numeric(1.0, "ms"), hint="τ = RC.")
    feedback = ex.check(blank)
    assert not feedback and "No answer given yet" in feedback.message
    assert "τ = RC." not in feedback.message and "Hint" not in feedback.message
    assert "τ = RC." in ex.check("2 ms").message                  # a wrong answer has it
    assert "τ = RC." not in ex.check("1 ms").message              # a right one does not


@pytest.mark.parametrize(("set_key", "key"), EXERCISES)
def test_the_notebook_placeholder_gets_no_hint(set_key, key):
    ex = exercise(set_key, key)
    assert ex.hint                                                # every exercise has one
    assert ex.hint not in ex.check(...).message                   # the notebook's `answer = ...`
    assert ex.hint in ex.check(GARBAGE[7]).message                # "banana": an attempt


def test_feedback_renders_and_is_truthy():
    right, wrong = exercise("12-self-check", "tau").check("1 ms"), exercise(
        "12-self-check", "tau").check("2 ms")
    assert bool(right) and not bool(wrong)
    assert right._repr_markdown_().startswith("✅") and wrong._repr_markdown_().startswith("❌")
    with pytest.raises(dataclasses.FrozenInstanceError):
        right.correct = False


def test_exercise_markdown_says_how_to_answer():
    for s in all_sets():
        assert s.title in s._repr_markdown_()
        for ex in s:
            text = ex._repr_markdown_()
            assert ex.prompt in text and ".check(" in text
            if isinstance(ex.checker, Choice):
                assert f"A. {ex.checker.options[0]}" in text


# --------------------------------------------------------------------------- unsafe input


UNSAFE = ["__import__('os').system('touch {marker}')",
          "exec(\"open('{marker}', 'w')\")",
          "open('{marker}', 'w')",
          "().__class__.__bases__[0].__subclasses__()",
          "s.__class__", "lambda: 0", "R if R else C", "[R for R in C]", "R; C", "R\nimport os",
          "9**9**9**9", "s**999999999", "2**(2**(2**10))", "R@C", "'{marker}'", "R.C"]


@pytest.mark.parametrize("text", UNSAFE)
def test_unsafe_symbolic_strings_are_refused_and_do_nothing(text, tmp_path):
    marker = tmp_path / "pwned"
    tf = exercise("01-first-order-circuits", "tf")
    start = time.perf_counter()
    feedback = tf.check(text.format(marker=marker))
    assert isinstance(feedback, Feedback) and not feedback
    assert time.perf_counter() - start < HANG_SECONDS
    assert not marker.exists()


# --------------------------------------------------------------------------- the chapter's numbers


def test_self_check_rc_time_constant_and_pole():
    # τ = RC = 10e3 Ω · 0.1e-6 F = 1e-3 s = 1 ms; the pole is -1/τ = -1000 rad/s
    tau, pole = exercise("12-self-check", "tau"), exercise("12-self-check", "pole")
    assert ureg.Quantity(tau.answer_key, pint_unit(tau.checker.unit)).to("ms").magnitude \
        == pytest.approx(1.0, rel=1e-12)
    assert ureg.Quantity(pole.answer_key, pole.checker.unit).to("rad/s").magnitude \
        == pytest.approx(-1000.0, rel=1e-12)
    assert tau.check("1 ms") and pole.check(-1000)


def test_self_check_mass_spring_damper():
    # ω_n = √(k/m) = √(50/2) = 5 rad/s; ζ = b/(2√(km)) = 4/(2·√100) = 0.2 < 1: underdamped
    s = exercise_set("12-self-check")
    assert s["wn"].answer_key == pytest.approx(5.0, rel=1e-12)
    assert s["wn"].checker.unit == "rad/s"
    assert s["zeta"].answer_key == pytest.approx(0.2, rel=1e-12)
    assert s["damping"].answer_key == "underdamped"
    assert s["damping"].check("underdamped") and not s["damping"].check("overdamped")


def test_self_check_back_emf():
    # e_b = K_e ω = 0.05 V·s/rad · 100 rad/s = 5 V
    e_b = exercise("12-self-check", "back_emf")
    assert e_b.answer_key == pytest.approx(5.0, rel=1e-12) and e_b.checker.unit == "V"
    assert e_b.check("5 V") and e_b.check(ureg.Quantity(5000, "mV"))


def test_self_check_spring_is_a_capacitor_and_La_is_neglected_for_its_speed():
    s = exercise_set("12-self-check")
    assert s["spring_analog"].answer_key == "capacitor"
    assert "time constant" in s["neglect_La"].answer_key
    assert not s["neglect_La"].check("Real motors have no armature inductance")


# --------------------------------------------------------------------------- the quiz format


def validate_quiz_question(q: dict) -> None:
    """jupyterquiz's JSON schema (README and js/*.js of jupyterquiz 2.9)."""
    assert set(q) <= {"question", "type", "answers", "precision", "code", "answer_cols"}
    assert isinstance(q["question"], str) and q["question"]
    assert q["type"] in ("numeric", "many_choice", "multiple_choice")
    assert isinstance(q["answers"], list) and q["answers"]
    json.dumps(q, allow_nan=False)
    if q["type"] == "numeric":
        kinds = [a["type"] for a in q["answers"]]
        assert set(kinds) <= {"value", "range", "default"} and kinds.count("default") <= 1
        assert any(a.get("correct") for a in q["answers"])
        for a in q["answers"]:
            if a["type"] == "range":
                low, high = a["range"]
                assert set(a) <= {"type", "range", "correct", "feedback"}
                assert low < high and isinstance(a["correct"], bool)
            elif a["type"] == "value":
                assert isinstance(a["value"], (int, float)) and isinstance(a["correct"], bool)
            else:
                assert isinstance(a["feedback"], str)
    else:
        for a in q["answers"]:
            assert set(a) <= {"answer", "correct", "feedback", "code"}
            assert isinstance(a["answer"], str) and a["answer"]
            assert isinstance(a["correct"], bool) and isinstance(a.get("feedback", ""), str)
        assert sum(a["correct"] for a in q["answers"]) == 1


@pytest.mark.parametrize(("set_key", "key"), EXERCISES)
def test_to_quiz_validates_against_jupyterquiz(set_key, key):
    ex = exercise(set_key, key)
    q = ex.to_quiz()
    validate_quiz_question(q)
    if isinstance(ex.checker, Numeric):
        right = [a for a in q["answers"] if a.get("correct")]
        assert len(right) == 1 and right[0] is q["answers"][0]   # first match wins in the JS
        low, high = right[0]["range"]
        assert low <= ex.answer_key < high
        assert ex.checker.unit in q["question"]
    if isinstance(ex.checker, Symbolic | Choice):
        assert len(q["answers"]) >= 3


def test_numeric_quiz_feedback_matches_the_python_check():
    q = exercise("12-self-check", "zeta").to_quiz()
    named = [a for a in q["answers"] if a["type"] == "range" and a["range"][0] <= 0.02 <
             a["range"][1]]
    assert named and "ζ = b/(2km)" in named[0]["feedback"] and not named[0]["correct"]


# --------------------------------------------------------------------------- the building blocks


def test_checks_refuse_bad_definitions():
    with pytest.raises(ValueError, match="unit"):
        Numeric(1.0, "parsecs per fortnight squared banana")
    with pytest.raises(ValueError, match="atol"):
        Numeric(0.0, "s")
    with pytest.raises(ValueError, match="rtol"):
        Numeric(1.0, "s", rtol=0)
    with pytest.raises(ValueError, match="correct"):
        Choice("d", ["a", "b"])
    with pytest.raises(ValueError, match="differ"):
        Choice("a", ["a", "A"])
    with pytest.raises(TypeError):
        Symbolic("1/s", {})
    with pytest.raises(ValueError, match="x"):
        Symbolic(sympy.Symbol("x") / sympy.Symbol("s"), {})
    with pytest.raises(ValueError, match="points"):
        Exercise("k", "prompt", Numeric(1.0, "s"), points=0)
    with pytest.raises(ValueError, match="differ"):
        ExerciseSet("k", "t", [Exercise("a", "p", Numeric(1.0, "s"))] * 2)


def test_numeric_expected_as_a_quantity_is_converted():
    check = Numeric(ureg.Quantity(1e-3, "s"), "ms")
    assert check.key == pytest.approx(1.0) and check.key_text == "1 ms"


def test_exercises_are_immutable():
    ex = exercise("12-self-check", "tau")
    with pytest.raises(AttributeError):
        ex.points = 100
    with pytest.raises(TypeError):
        ex.checker.alternatives["ζ = b/(2km)"] = 1.0
