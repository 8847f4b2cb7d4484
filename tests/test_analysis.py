"""Closed-form step responses and metrics, checked against independent routes.

Independent references used here:

* the exact solution (matrix exponential) of the ODE x'' + 2 zeta wn x' + wn^2 x = wn^2,
  and ``scipy.integrate.solve_ivp``'s event times on the normalized ODE;
* ``control.step_info`` (python-control's own numerical metrics) on a fine grid;
* ``control.step_response`` of the transfer function itself, for the closed-form
  step of a general proper first- or second-order ``step_of``;
* textbook closed forms written out below: overshoot 100 exp(-zeta pi/sqrt(1-zeta^2)),
  peak time pi/wd, first-order rise tau ln 9 and settling tau ln 50, the
  undamped rise (arccos 0.1 - arccos 0.9)/wn, and the critically damped levels
  1 - (1 + x) e^-x = p solved with the Lambert W function.
"""

from __future__ import annotations

import functools
import math

import control
import numpy as np
import pytest
from helpers import linear_response
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.special import lambertw

from ctrlmodels.analysis import (
    DAMPING_CLASSES,
    StepMetrics,
    classify_damping,
    first_order_metrics,
    first_order_step,
    second_order_metrics,
    second_order_step,
    step_of,
    time_window,
)

BAND = 0.02

# ---------------------------------------------------------------- damping classes


@pytest.mark.parametrize(("zeta", "expected"), [
    (0.0, "undamped"),
    (1e-12, "underdamped"),
    (0.5, "underdamped"),
    (0.999, "underdamped"),
    (1.0, "critically damped"),
    (1.0 + 1e-9, "critically damped"),
    (1.0 - 1e-9, "critically damped"),
    (1.001, "overdamped"),
    (1.5, "overdamped"),
    (200.0, "overdamped"),
])
def test_classify_damping(zeta, expected):
    assert classify_damping(zeta) == expected


def test_damping_classes_are_the_four_regimes():
    assert set(DAMPING_CLASSES) == {"undamped", "underdamped", "critically damped", "overdamped"}


@pytest.mark.parametrize("zeta", [-0.1, -1.0, -1e-300, math.nan, -math.inf])
def test_classify_damping_refuses_bad_zeta(zeta):
    with pytest.raises(ValueError, match="zeta must be >= 0"):
        classify_damping(zeta)


# ---------------------------------------------------------------- second-order step


def integrate_second_order(wn, zeta, timepts):
    """x'' + 2 zeta wn x' + wn^2 x = wn^2, x(0) = x'(0) = 0, solved exactly
    (``helpers.linear_response``: the matrix exponential of the ODE's state matrix)."""
    A = [[0.0, 1.0], [-wn**2, -2 * zeta * wn]]
    return linear_response(A, [0.0, wn**2], [0.0, 0.0], timepts)[0]


ZETAS = [0.0, 0.2, 0.7, 1.0 - 1e-4, 1.0 - 1e-8, 1.0, 1.0 + 1e-8, 1.0 + 1e-4, 3.0, 200.0]


@pytest.mark.parametrize("zeta", ZETAS)
def test_second_order_step_matches_ode_integration(zeta):
    wn = 2.0
    # about 20 time constants of the slowest pole (3 periods when undamped)
    timepts = np.linspace(0, 20 / wn * max(1.0, 2 * zeta), 801)
    expected = integrate_second_order(wn, zeta, timepts)
    np.testing.assert_allclose(second_order_step(wn, zeta, timepts), expected,
                               rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("zeta", [200.0, 1e4, 1e6, 1e8])
def test_heavily_overdamped_step_matches_the_two_pole_closed_form(zeta):
    # y = 1 - (p2 e^{p1 t} - p1 e^{p2 t})/(p2 - p1) with the real poles
    # p1 = -wn/(zeta + sqrt(zeta^2 - 1)) (slow) and p2 = -wn (zeta + sqrt(zeta^2 - 1)),
    # written without the cancellation of -zeta wn + wn sqrt(zeta^2 - 1)
    wn = 3.0
    root = zeta + math.sqrt(zeta**2 - 1)
    p1, p2 = -wn / root, -wn * root
    timepts = np.array([0.5, 1.0, 2.0, 5.0]) / -p1
    expected = 1 - (p2 * np.exp(p1 * timepts) - p1 * np.exp(p2 * timepts)) / (p2 - p1)
    y = second_order_step(wn, zeta, timepts)
    assert np.all(np.isfinite(y))
    np.testing.assert_allclose(y, expected, rtol=1e-9)


@pytest.mark.parametrize("zeta", [0.0, 0.3, 1.0, 5.0, 1e3, 1e8])
def test_second_order_step_starts_at_zero(zeta):
    assert second_order_step(10.0, zeta, [0.0])[0] == pytest.approx(0.0, abs=1e-15)


def slowest_decay_rate(wn, zeta):
    """|real part| of the slowest pole [1/s]."""
    return zeta * wn if zeta < 1 else wn / (zeta + math.sqrt(zeta**2 - 1))


@pytest.mark.parametrize("zeta", [0.3, 1.0, 5.0, 1e3, 1e8])
def test_second_order_step_ends_at_one(zeta):
    wn = 10.0
    late = 50 / slowest_decay_rate(wn, zeta)
    assert second_order_step(wn, zeta, [late])[0] == pytest.approx(1.0, rel=1e-12, abs=0)


@pytest.mark.parametrize("zeta", [200.0, 1e4, 1e8])
def test_second_order_step_never_overflows_or_goes_nan_on_long_horizons(zeta):
    timepts = np.linspace(0, 1e3 / slowest_decay_rate(1.0, zeta), 1001)
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        y = second_order_step(1.0, zeta, timepts)
    assert np.all(np.isfinite(y))
    assert np.all((y >= 0) & (y <= 1 + 1e-12))


def test_undamped_step_is_one_minus_cosine():
    wn = 5.0
    t = np.linspace(0, 4, 97)
    np.testing.assert_allclose(second_order_step(wn, 0.0, t), 1 - np.cos(wn * t),
                               rtol=1e-12, atol=1e-14)


def test_second_order_step_refuses_bad_zeta():
    with pytest.raises(ValueError, match="zeta must be >= 0"):
        second_order_step(1.0, -0.5, [0.0, 1.0])


# ---------------------------------------------------------------- first-order step


@pytest.mark.parametrize("tau", [1e-6, 1e-3, 1.0, 250.0])
def test_first_order_step_is_one_minus_exponential(tau):
    t = np.linspace(0, 8 * tau, 81)
    np.testing.assert_allclose(first_order_step(tau, t), 1 - np.exp(-t / tau),
                               rtol=1e-12, atol=1e-15)


def test_first_order_step_reaches_63_percent_at_one_time_constant():
    assert first_order_step(0.002, [0.002])[0] == pytest.approx(1 - 1 / math.e, rel=1e-12, abs=0)


# ---------------------------------------------------------------- second-order metrics


def standard_second_order(wn, zeta):
    return control.tf([wn**2], [1, 2 * zeta * wn, wn**2])


def step_info(wn, zeta, t_end, n=20_001):
    return control.step_info(standard_second_order(wn, zeta),
                             timepts=np.linspace(0, t_end, n),
                             SettlingTimeThreshold=BAND, RiseTimeLimits=(0.1, 0.9))


UNDERDAMPED = [0.05, 0.2, 0.5, 0.7, 0.9, 0.99]


@pytest.mark.parametrize("zeta", UNDERDAMPED)
def test_overshoot_is_textbook_formula(zeta):
    expected = 100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    assert second_order_metrics(7.0, zeta).overshoot == pytest.approx(expected, rel=1e-12, abs=0)


@pytest.mark.parametrize("zeta", UNDERDAMPED)
def test_peak_is_one_plus_overshoot_fraction(zeta):
    expected = 1 + math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    assert second_order_metrics(7.0, zeta).peak == pytest.approx(expected, rel=1e-12, abs=0)


@pytest.mark.parametrize("zeta", UNDERDAMPED)
def test_peak_time_is_pi_over_wd(zeta):
    wn = 7.0
    wd = wn * math.sqrt(1 - zeta**2)
    assert second_order_metrics(wn, zeta).peak_time == pytest.approx(math.pi / wd, rel=1e-12, abs=0)


@pytest.mark.parametrize("zeta", UNDERDAMPED + [1.0, 1.5, 3.0, 20.0])
def test_rise_time_matches_python_control(zeta):
    wn = 4.0
    info = step_info(wn, zeta, t_end=8 / wn * max(1.0, 2 * zeta))
    assert second_order_metrics(wn, zeta).rise_time == pytest.approx(info["RiseTime"],
                                                                      rel=1e-2, abs=0)


@pytest.mark.parametrize("zeta", UNDERDAMPED + [1.0, 1.5, 3.0, 20.0])
def test_settling_time_matches_python_control(zeta):
    wn = 4.0
    # long enough for the 2 % band: 4/(zeta wn) underdamped, 4/|slow pole| otherwise
    t_end = 3 * 4 / (wn * min(zeta, 1.0)) * max(1.0, 2 * zeta)
    info = step_info(wn, zeta, t_end=t_end)
    assert second_order_metrics(wn, zeta).settling_time == pytest.approx(info["SettlingTime"],
                                                                         rel=1e-2, abs=0)


@pytest.mark.parametrize("zeta", UNDERDAMPED)
def test_overshoot_matches_python_control(zeta):
    wn = 4.0
    info = step_info(wn, zeta, t_end=2 * math.pi / (wn * math.sqrt(1 - zeta**2)))
    assert second_order_metrics(wn, zeta).overshoot == pytest.approx(info["Overshoot"],
                                                                     rel=1e-4, abs=1e-6)


@pytest.mark.parametrize("zeta", [1.0, 1.5, 3.0])
def test_no_overshoot_without_oscillation(zeta):
    metrics = second_order_metrics(4.0, zeta)
    assert (metrics.overshoot, metrics.peak_time, metrics.peak) == (0.0, None, 1.0)


@pytest.mark.parametrize("wn", [1e-3, 1.0, 2e4, 1e9])
def test_undamped_metrics(wn):
    metrics = second_order_metrics(wn, 0.0)
    # y = 1 - cos(wn t): 10 % at arccos(0.9)/wn, 90 % at arccos(0.1)/wn
    expected_rise = (math.acos(0.1) - math.acos(0.9)) / wn
    assert metrics.settling_time == math.inf
    assert metrics.overshoot == pytest.approx(100.0, rel=1e-12, abs=0)
    assert metrics.peak == pytest.approx(2.0, rel=1e-12, abs=0)
    assert metrics.peak_time == pytest.approx(math.pi / wn, rel=1e-12, abs=0)
    assert metrics.rise_time == pytest.approx(expected_rise, rel=1e-9, abs=0)


@functools.cache
def ode_crossings(zeta, levels, tau_end):
    """Times wn*t at which the integrated normalized ODE x'' + 2 zeta x' + x = 1 crosses levels."""
    def rhs(_tau, state):
        return [state[1], 1 - state[0] - 2 * zeta * state[1]]

    events = [lambda _tau, state, lv=lv: state[0] - lv for lv in levels]
    sol = solve_ivp(rhs, (0, tau_end), [0.0, 0.0], method="DOP853", events=events,
                    rtol=1e-13, atol=1e-15)
    assert sol.success
    return [times for times in sol.t_events]


MANY_ZETAS = [0.05, 0.3, 0.7, 0.99, 1.0, 1.3, 4.0]


@pytest.mark.parametrize("zeta", MANY_ZETAS)
@pytest.mark.parametrize("wn", [1e-3, 1.0, 1e9])
def test_rise_time_matches_ode_event_times(wn, zeta):
    # time scales as 1/wn, so integrate in wn*t and divide by wn
    at_10, at_90 = ode_crossings(zeta, (0.1, 0.9), tau_end=20 * max(1.0, 2 * zeta))
    expected = (at_90[0] - at_10[0]) / wn
    assert second_order_metrics(wn, zeta).rise_time == pytest.approx(expected, rel=1e-8, abs=0)


@pytest.mark.parametrize("zeta", MANY_ZETAS)
@pytest.mark.parametrize("wn", [1e-3, 1.0, 1e9])
def test_settling_time_is_the_last_ode_band_crossing(wn, zeta):
    low, high = ode_crossings(zeta, (1 - BAND, 1 + BAND),
                              tau_end=12 / min(zeta, 1.0) * max(1.0, 2 * zeta))
    expected = max(np.concatenate([low, high])) / wn
    assert second_order_metrics(wn, zeta).settling_time == pytest.approx(expected, rel=1e-8, abs=0)


def critical_crossing(level):
    """Time wn*t at which 1 - (1 + x) e^-x = level: x = -1 - W_-1(-(1 - level)/e)."""
    return float(-1 - lambertw(-(1 - level) / math.e, k=-1).real)


@pytest.mark.parametrize("wn", [1e-3, 1.0, 2e4, 1e9])
def test_critically_damped_rise_time_from_lambert_w(wn):
    expected = (critical_crossing(0.9) - critical_crossing(0.1)) / wn
    assert second_order_metrics(wn, 1.0).rise_time == pytest.approx(expected, rel=1e-9, abs=0)


@pytest.mark.parametrize("wn", [1e-3, 1.0, 2e4, 1e9])
def test_critically_damped_settling_time_from_lambert_w(wn):
    expected = critical_crossing(1 - BAND) / wn
    assert second_order_metrics(wn, 1.0).settling_time == pytest.approx(expected, rel=1e-9, abs=0)


def test_critically_damped_settling_is_the_textbook_5_8_over_wn():
    # the figure usually quoted for zeta = 1 and a 2 % band
    assert second_order_metrics(1.0, 1.0).settling_time == pytest.approx(5.834, rel=1e-3, abs=0)


def test_metrics_refuse_bad_zeta():
    with pytest.raises(ValueError, match="zeta must be >= 0"):
        second_order_metrics(1.0, -0.2)


def test_metrics_are_step_metrics():
    assert isinstance(second_order_metrics(1.0, 0.5), StepMetrics)


# ---------------------------------------------------------------- settling is the last exit


def outside_band(wn, zeta, times):
    return np.abs(second_order_step(wn, zeta, times) - 1) - BAND


@settings(max_examples=150, deadline=None)
@given(wn=st.floats(min_value=1e-2, max_value=1e4),
       zeta=st.floats(min_value=1e-2, max_value=50.0))
def test_settling_time_is_the_last_exit_from_the_band(wn, zeta):
    ts = second_order_metrics(wn, zeta).settling_time
    # just before: outside the band; just after: inside
    assert outside_band(wn, zeta, [ts * (1 - 1e-6)])[0] > 0
    assert outside_band(wn, zeta, [ts * (1 + 1e-6)])[0] <= 0
    # and it stays inside: at the later extrema (multiples of pi/wd) and on a grid
    # up to 30 time constants of the slowest pole
    if zeta < 1:
        wd = wn * math.sqrt(1 - zeta**2)
        slowest = zeta * wn
        extrema = np.arange(math.ceil(ts * wd / math.pi), 200) * math.pi / wd
    else:
        slowest = wn * (zeta - math.sqrt(zeta**2 - 1))
        extrema = np.array([])
    later = np.concatenate([extrema, np.linspace(ts * (1 + 1e-6), ts + 30 / slowest, 2001)])
    assert np.all(outside_band(wn, zeta, later[later > ts]) <= 1e-12)


# ---------------------------------------------------------------- first-order metrics


@pytest.mark.parametrize("tau", [1e-3, 0.5, 40.0])
def test_first_order_rise_time_is_tau_ln_9(tau):
    assert first_order_metrics(tau).rise_time == pytest.approx(tau * math.log(9), rel=1e-12, abs=0)


@pytest.mark.parametrize("tau", [1e-3, 0.5, 40.0])
def test_first_order_settling_time_is_tau_ln_50(tau):
    assert first_order_metrics(tau).settling_time == pytest.approx(tau * math.log(50),
                                                                   rel=1e-12, abs=0)


def test_first_order_has_no_overshoot():
    metrics = first_order_metrics(0.1)
    assert (metrics.overshoot, metrics.peak_time, metrics.peak) == (0.0, None, 1.0)


@pytest.mark.parametrize("tau", [1e-3, 0.5])
def test_first_order_metrics_match_python_control(tau):
    info = control.step_info(control.tf([1], [tau, 1]), timepts=np.linspace(0, 8 * tau, 20_001),
                             SettlingTimeThreshold=BAND, RiseTimeLimits=(0.1, 0.9))
    metrics = first_order_metrics(tau)
    assert (metrics.rise_time, metrics.settling_time) == pytest.approx(
        (info["RiseTime"], info["SettlingTime"]), rel=1e-3, abs=0)


# ---------------------------------------------------------------- time window


@pytest.mark.parametrize("zeta", [0.0, 0.01, 0.5, 1.0, 1.0 + 1e-9, 2.0, 200.0, 1e6, 1e8])
@pytest.mark.parametrize("wn", [1e-2, 1.0, 1e5])
def test_time_window_is_positive_and_finite(wn, zeta):
    span = time_window(wn, zeta)
    assert math.isfinite(span)
    assert span > 0


@pytest.mark.parametrize("zeta", [0.5, 2.0, 200.0])
def test_time_window_shows_the_response_settle(zeta):
    wn = 3.0
    span = time_window(wn, zeta)
    assert span > second_order_metrics(wn, zeta).settling_time


def test_time_window_shows_ten_periods_when_undamped():
    wn = 3.0
    assert time_window(wn, 0.0) == pytest.approx(10 * 2 * math.pi / wn, rel=1e-12, abs=0)


def test_time_window_refuses_bad_zeta():
    with pytest.raises(ValueError, match="zeta must be >= 0"):
        time_window(1.0, math.nan)


# ---------------------------------------------------------------- step of a proper tf

# (numerator, monic denominator, span [s]); biproper cases jump by n2 (or n1) at t = 0
STEP_OF_CASES = [
    pytest.param([3.0], [1.0, 2.0], 5.0, id="first-order"),
    pytest.param([0.5, 3.0], [1.0, 2.0], 5.0, id="first-order-biproper"),
    pytest.param([2.0, 0.0], [1.0, 2.0], 5.0, id="first-order-high-pass"),
    pytest.param([-1.0, 4.0], [1.0, 0.5], 20.0, id="first-order-biproper-nonminimum"),
    pytest.param([1.5], [1.0, 0.0], 5.0, id="integrator"),
    pytest.param([2.0, 1.5], [1.0, 0.0], 5.0, id="integrator-biproper"),
    pytest.param([4.0], [1.0, 0.0, 4.0], 20.0, id="undamped"),
    pytest.param([4.0], [1.0, 1.0, 4.0], 20.0, id="underdamped"),
    pytest.param([4.0], [1.0, 4.0, 4.0], 10.0, id="critical"),              # a1² = 4 a0
    pytest.param([4.0], [1.0, 10.0, 4.0], 30.0, id="overdamped"),
    pytest.param([4.0], [1.0, 1e3, 4.0], 2e3, id="heavily-overdamped"),     # zeta = 250
    pytest.param([1.0, 4.0], [1.0, 1.0, 4.0], 20.0, id="underdamped-with-zero"),
    pytest.param([3.0, 0.0], [1.0, 10.0, 4.0], 30.0, id="overdamped-derivative"),
    pytest.param([5.0, 0.0], [1.0, 0.0, 9.0], 10.0, id="undamped-derivative"),
    pytest.param([2.0, 1.0, 4.0], [1.0, 1.0, 4.0], 20.0, id="underdamped-biproper"),
    pytest.param([2.0, -3.0, 4.0], [1.0, 4.0, 4.0], 10.0, id="critical-biproper"),
    pytest.param([2.0, -3.0, 4.0], [1.0, 10.0, 4.0], 30.0, id="overdamped-biproper"),
    pytest.param([2.0, -3.0, 4.0], [1.0, 0.0, 4.0], 20.0, id="undamped-biproper"),
    pytest.param([0.5, 0.0, 0.0], [1.0, 1.0, 4.0], 20.0, id="underdamped-s2"),
    pytest.param([0.0, 0.0, 4.0], [1.0, 1.0, 4.0], 20.0, id="leading-zeros"),
    pytest.param([1e6], [1.0, 2000.0, 5.02e4], 0.4, id="dc-motor"),         # ctrlmodels.DCMotor
]


@pytest.mark.parametrize(("num", "den", "span"), STEP_OF_CASES)
def test_step_of_matches_python_control(num, den, span):
    timepts = np.linspace(0, span, 1001)
    expected = control.step_response(control.tf(num, den), timepts).outputs
    np.testing.assert_allclose(step_of(num, den, timepts), expected, rtol=1e-9,
                               atol=1e-12 * np.max(np.abs(expected)))


@pytest.mark.parametrize(("num", "den", "span"), STEP_OF_CASES)
def test_step_of_starts_at_the_high_frequency_gain(num, den, span):
    # initial value theorem: y(0+) = lim s->inf s G(s)/s, the numerator's s^n coefficient
    # (0 when strictly proper)
    padded = [0.0] * (len(den) - len(num)) + list(num)
    assert step_of(num, den, [0.0])[0] == pytest.approx(padded[0], rel=1e-12, abs=1e-15)


@pytest.mark.parametrize(("num", "den"), [
    ([3.0], [2.0, 1.0]),                    # not monic
    ([1.0, 2.0, 3.0], [1.0, 2.0]),          # improper
    ([1.0], [1.0, 2.0, 3.0, 4.0]),          # third order
    ([1.0], [1.0]),                         # zeroth order
])
def test_step_of_refuses_what_it_cannot_do(num, den):
    with pytest.raises(ValueError, match="monic first- or second-order denominator"):
        step_of(num, den, [0.0, 1.0])


@pytest.mark.parametrize("den", [[1.0, 1.0, 0.0], [1.0, 2.0, -3.0]])
def test_step_of_refuses_a_second_order_denominator_without_a0_above_zero(den):
    with pytest.raises(ValueError, match="a0 > 0"):
        step_of([1.0], den, [0.0, 1.0])
