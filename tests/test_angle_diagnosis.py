"""The 180/π diagnosis ("the angle in degrees") only where the answer is an angle."""

import json
import math

import pytest

from ctrlmodels.exercises import Numeric, exercise_set

DEGREES_PER_RADIAN = 180 / math.pi      # written out, not taken from the package


@pytest.mark.parametrize("factor", [DEGREES_PER_RADIAN, 1 / DEGREES_PER_RADIAN])
def test_a_pole_off_by_180_over_pi_is_not_called_an_angle(factor):
    pole = Numeric(-1000.0, "rad/s")                 # the RC pole of self-check question 2
    message = pole.check(-1000.0 * factor).message
    assert "angle" not in message
    assert "degrees" not in message and "radians" not in message


@pytest.mark.parametrize("unit", ["rad/s", "1/s", "N·m/rad"])
def test_no_angle_diagnosis_for_rates_and_stiffnesses(unit):
    value = Numeric(5.0, unit)
    assert "angle" not in value.check(5.0 * DEGREES_PER_RADIAN).message


def test_an_angle_in_radians_given_in_degrees_is_still_diagnosed():
    amplitude = Numeric(0.5, "rad")
    message = amplitude.check(0.5 * DEGREES_PER_RADIAN).message
    assert "the angle in degrees" in message


def test_an_angle_in_degrees_given_in_radians_is_still_diagnosed():
    amplitude = Numeric(30.0, "deg")
    assert "the angle in radians" in amplitude.check(30.0 / DEGREES_PER_RADIAN).message


def test_the_self_check_quiz_gives_no_angle_feedback_for_the_pole():
    question = exercise_set("12-self-check")["pole"].to_quiz()
    page = json.dumps(question, ensure_ascii=False)
    assert "angle" not in page
    assert "wrong sign" in page                       # the diagnoses that do apply remain
