"""The 180/π diagnosis only where the answer is an angle, worded by the unit asked: for an
answer in degrees a value 180/π too large was converted twice and one π/180 too small is
in radians; for an answer in radians the mirror cases."""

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


# Hand-worked numbers: 1 rad = 57.2958°, so 30° = 0.5236 rad, and 30° taken for radians and
# converted again is 30 × 57.2958 = 1718.9°.


def test_degrees_converted_twice_for_an_answer_in_degrees():
    message = Numeric(30.0, "°").check(1718.9).message
    assert "converted to degrees twice?" in message
    assert "that is the angle in degrees" not in message


def test_radians_for_an_answer_in_degrees():
    message = Numeric(30.0, "°").check(0.5236).message
    assert "that is the angle in radians, but the answer is asked in °" in message


def test_degrees_for_an_answer_in_radians():
    # 0.5236 rad answered in degrees: 30°
    message = Numeric(0.5236, "rad").check(30.0).message
    assert "that is the angle in degrees, but the answer is asked in rad" in message


def test_radians_converted_twice_for_an_answer_in_radians():
    # 0.5236 rad taken for degrees and converted again: 0.5236 × π/180 = 0.009139 rad
    message = Numeric(0.5236, "rad").check(0.009139).message
    assert "converted to radians twice?" in message
    assert "that is the angle in radians" not in message


def test_notebook_06_validity_limit_converted_twice():
    # θ₀²/16 = 0.01 gives θ₀ = 0.4 rad = 22.92°; converted once more, 22.92 × 57.30 = 1313°
    validity = exercise_set("06-pendulum-linearization")["validity"]
    message = validity.check(1313).message
    assert "converted to degrees twice?" in message
    assert "that is the angle in degrees" not in message
    assert "that is the angle in radians" in validity.check(0.4).message


def test_notebook_07_load_angle_converted_twice():
    # θ_L = N T_m/K_L = 5 × 0.5/20 = 0.125 rad = 7.162°; converted again, 410.4°
    angle = exercise_set("07-gears-and-levers")["geared_load_angle"]
    message = angle.check(410.4).message
    assert "converted to degrees twice?" in message
    assert "that is the angle in degrees" not in message


def test_the_quiz_of_an_answer_in_degrees_says_converted_twice():
    page = json.dumps(exercise_set("06-pendulum-linearization")["validity"].to_quiz(),
                      ensure_ascii=False)
    assert "converted to degrees twice?" in page
    assert "that is the angle in degrees" not in page


def test_the_self_check_quiz_gives_no_angle_feedback_for_the_pole():
    question = exercise_set("12-self-check")["pole"].to_quiz()
    page = json.dumps(question, ensure_ascii=False)
    assert "angle" not in page
    assert "wrong sign" in page                       # the diagnoses that do apply remain
