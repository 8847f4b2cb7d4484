"""The tables notebook 11 shows: every law translated, and the transfer functions compared."""

import dataclasses

import pytest
import sympy

from ctrlmodels import MassSpringDamper, ParallelRLC, SeriesRLC, analog
from ctrlmodels.derivation import parameter_symbols, t, time_signal
from ctrlmodels.analogies import (follows_from, law_table, laws_table, tf_comparison_table,
                                  translate_law)



def f(name):
    return time_signal(name)            # name(t), with the package's time symbol


@pytest.mark.parametrize("target, analogy", [(SeriesRLC, "force-voltage"),
                                             (ParallelRLC, "force-current")])
def test_law_table_has_a_row_for_every_law(target, analogy):
    table = law_table(MassSpringDamper, target, analogy)
    body = [line for line in table.splitlines() if line.startswith("| conservation")
            or line.startswith("| element")]
    # Newton's law, and the spring, damper and v = dx/dt laws
    assert [line.split("|")[1].strip() for line in body] == ["conservation"] + ["element"] * 3


def test_law_table_shows_the_spring_and_damper_laws_renamed():
    table = law_table(MassSpringDamper, SeriesRLC, "force-voltage")
    assert r"$v_{C} = \frac{q}{C}$" in table          # spring f_k = k x, k -> 1/C, x -> q
    assert "$v_{R} = R i$" in table                    # damper f_b = b v, b -> R, v -> i
    assert r"$i = \frac{d}{d t} q$" in table           # v = dx/dt


def test_translated_laws_are_the_circuit_laws_written_by_hand():
    # compared as text: the circuit's symbols carry its own assumptions (R >= 0 ...)
    spring, damper, _ = MassSpringDamper.laws().element_laws
    assert str(translate_law(spring, MassSpringDamper, ParallelRLC, "force-current")) == \
        "Eq(i_L(t), lambda(t)/L)"
    assert str(translate_law(damper, MassSpringDamper, ParallelRLC, "force-current")) == \
        "Eq(i_R(t), v(t)/R)"
    L = parameter_symbols(SeriesRLC)["L"]
    newton = MassSpringDamper.laws().conservation_laws[0]
    kvl = translate_law(newton, MassSpringDamper, SeriesRLC, "force-voltage")
    assert sympy.simplify((kvl.lhs - kvl.rhs)
                          - (L * f("i").diff(t) - f("v_in") + f("v_R") + f("v_C"))) == 0


def test_translation_back_returns_the_original_law():
    newton = MassSpringDamper.laws().conservation_laws[0]
    there = translate_law(newton, MassSpringDamper, SeriesRLC, "force-voltage")
    assert translate_law(there, SeriesRLC, MassSpringDamper, "force-voltage") == newton


def test_newton_follows_from_the_analog_circuit_and_not_from_the_other():
    newton = MassSpringDamper.laws().conservation_laws[0]
    assert follows_from(translate_law(newton, MassSpringDamper, SeriesRLC, "force-voltage"),
                        SeriesRLC)
    assert follows_from(translate_law(newton, MassSpringDamper, ParallelRLC, "force-current"),
                        ParallelRLC)
    assert not follows_from(translate_law(newton, MassSpringDamper, SeriesRLC,
                                          "force-voltage"), ParallelRLC)


def test_tf_comparison_lists_every_output_and_finds_them_identical():
    msd = MassSpringDamper(m=2.0, b=4.0, k=50.0)
    table = tf_comparison_table(msd, analog(msd, SeriesRLC, "force-voltage"), "force-voltage")
    rows = table.splitlines()[2:]
    assert [r.split("|")[1].strip() for r in rows] == ["$x/f$", "$v/f$", "$f_{b}/f$",
                                                       "$f_{k}/f$"]
    assert all(r.rstrip(" |").endswith("True") for r in rows)
    # X/F = 1/(m s² + b s + k) divided by m = 2: 0.5 / (s² + 2 s + 25)
    assert "| $x/f$ | $q/v_{in}$ | 0.5 | 1, 2, 25 | True |" in rows


def test_tf_comparison_finds_a_circuit_that_is_not_the_analog():
    msd = MassSpringDamper(m=2.0, b=4.0, k=50.0)
    wrong = dataclasses.replace(analog(msd, SeriesRLC, "force-voltage"), L=3.0)
    rows = tf_comparison_table(msd, wrong, "force-voltage").splitlines()[2:]
    assert all(r.rstrip(" |").endswith("False") for r in rows)


def test_laws_table_has_one_row_per_model_with_its_conservation_law():
    table = laws_table([MassSpringDamper, SeriesRLC])
    rows = table.splitlines()[2:]
    assert len(rows) == 2
    assert "Newton" in rows[0] and "Kirchhoff's voltage law" in rows[1]
    assert r"$f_{k} = k x$" in rows[0] and r"$v_{L} = L \frac{d}{d t} i$" in rows[1]
