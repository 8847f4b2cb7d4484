"""Every answer key of every exercise set against a computation made outside the package.

The keys are computed by the models (``ctrlmodels.exercises``); here each numeric key is
held against a number worked by hand from the prompt's values (the textbook formula and its
arithmetic in the comment), each choice key against the option a hand reasoning picks, and
each symbolic key against an expression written out from the element laws.  The keys of the
exercises on systems the notebooks do not model are checked the same way in
``test_modeling_exercises.py``, and the chapter's self-check questions in
``test_exercises.py`` (``test_self_check_*``): :data:`CHECKED_ELSEWHERE` names those tests,
and :func:`test_every_exercise_has_an_independent_check` fails for an exercise that is in
none of the tables, so that a new exercise needs its own check.
"""

from __future__ import annotations

import importlib
import inspect
import math

import pytest
import sympy

from ctrlmodels.exercises import Choice, Numeric, Symbolic, all_sets, exercise_set
from tests.helpers import same

PI = math.pi

# (set, exercise) -> (the key worked by hand, in the unit asked; that unit)
NUMERIC = {
    # τ = RC = 4.7e3 Ω × 10e-6 F = 0.047 s = 47 ms
    ("01-first-order-circuits", "tau"): (47.0, "ms"),
    # ω_c = 1/(RC) = 1/0.047 s = 21.2766 rad/s
    ("01-first-order-circuits", "cutoff"): (1 / 0.047, "rad/s"),
    # τ = L/R = 0.5 H / 250 Ω = 0.002 s
    ("01-first-order-circuits", "rl_tau"): (0.002, "s"),
    # ω_n = 1/√(LC) = 1/√(0.1 × 10e-6) = 1/√1e-6 = 1000 rad/s
    ("02-series-rlc", "wn"): (1000.0, "rad/s"),
    # ζ = (R/2)√(C/L) = 20 × √(1e-4) = 0.2
    ("02-series-rlc", "zeta"): (0.2, ""),
    # ζ = 1: R = 2√(L/C) = 2 × √(1e4) = 200 Ω
    ("02-series-rlc", "R_critical"): (200.0, "Ω"),
    # G = -R_f/R_in = -330/22 = -15
    ("03-op-amp-circuits", "amp_gain"): (-15.0, "V/V"),
    # at DC the capacitor is open: G = -R_f/R_in = -120/15 = -8
    ("03-op-amp-circuits", "lowpass_gain"): (-8.0, "V/V"),
    # ω_c = 1/(R_f C_f) = 1/(120e3 × 22e-9) = 1/2.64e-3 s = 378.788 rad/s
    ("03-op-amp-circuits", "lowpass_cutoff"): (1 / 2.64e-3, "rad/s"),
    # ω_n = √(k/m) = √(200/0.5) = √400 = 20 rad/s
    ("04-mass-spring-damper", "wn"): (20.0, "rad/s"),
    # ζ = b/(2√(km)) = 10/(2 × √100) = 0.5
    ("04-mass-spring-damper", "zeta"): (0.5, ""),
    # x = F/k = 10 N / 200 N/m = 0.05 m = 50 mm
    ("04-mass-spring-damper", "static"): (50.0, "mm"),
    # ω_n = √(K/J) = √(2/0.02) = 10 rad/s
    ("05-rotational-systems", "wn"): (10.0, "rad/s"),
    # ζ = B/(2√(KJ)) = 0.1/(2 × √0.04) = 0.1/0.4 = 0.25
    ("05-rotational-systems", "zeta"): (0.25, ""),
    # J = m r² = 0.5 × 0.2² = 0.02 kg·m²
    ("05-rotational-systems", "inertia"): (0.02, "kg·m²"),
    # T = 2π√(L/g) = 2π × √(0.6/9.81) = 2π × 0.247310 = 1.55389 s
    ("06-pendulum-linearization", "period"): (2 * PI * math.sqrt(0.6 / 9.81), "s"),
    # ω₂ = ω₁/N = 300/(60/20) = 100 rad/s
    ("07-gears-and-levers", "speed"): (100.0, "rad/s"),
    # N = 3 × 4 = 12: J/N² = 0.72/144 = 0.005 kg·m²
    ("07-gears-and-levers", "reflected"): (0.005, "kg·m²"),
    # F_in l_in = F_out l_out: F_in = 240 × 0.15/0.8 = 45 N
    ("07-gears-and-levers", "lever"): (45.0, "N"),
    # e_b = K_e ω = 0.05 × 2000 × 2π/60 = 10.472 V
    ("08-dc-motors", "back_emf"): (0.05 * 2000 * 2 * PI / 60, "V"),
    # at rest e_b = 0: i_a = 12/2 = 6 A, τ = K_t i_a = 0.05 × 6 = 0.3 N·m
    ("08-dc-motors", "stall_torque"): (0.3, "N·m"),
    # τ_m = J R_a/(R_a B + K_t K_e) = 1e-4 × 2/(2e-5 + 2.5e-3) = 2e-4/2.52e-3 s = 79.365 ms
    ("08-dc-motors", "motor_time_constant"): (2e-4 / 2.52e-3 * 1e3, "ms"),
    # J = J_m + m r²/N² = 1e-4 + 5 × 4e-4/16 = 1e-4 + 1.25e-4 = 2.25e-4 kg·m²
    ("09-modeling-procedure", "J_eq"): (2.25e-4, "kg·m²"),
    # B = B_m + b r²/N² = 1e-5 + 5 × 4e-4/16 = 1.35e-4; ω = K_t V/(R_a B + K_t K_e)
    # = 0.6/(1.35e-4 + 2.5e-3) = 227.704 rad/s; v = (r/N) ω = 0.005 × 227.704 = 1.13852 m/s
    ("09-modeling-procedure", "speed"): (0.005 * 0.6 / 2.635e-3 * 1e3, "mm/s"),
    # τ = A R = 2.5 × 480 = 1200 s = 20 min
    ("10-fluid-thermal", "tank_tau"): (20.0, "min"),
    # q = k_v √h: R = dh/dq = 2√h₀/k_v = 2 × 0.8/5e-3 = 320 s/m²
    ("10-fluid-thermal", "linear_R"): (320.0, "s/m²"),
    # T = T_amb + R_th q = 25 + 4 × 6 = 49 °C
    ("10-fluid-thermal", "steady_temperature"): (49.0, "°C"),
    # k ↔ 1/C: C = 1/200 F = 5 mF
    ("11-analogous-systems", "fv_capacitance"): (5.0, "mF"),
    # b ↔ 1/R: R = 1/2 = 0.5 Ω
    ("11-analogous-systems", "fc_resistance"): (0.5, "Ω"),
    # the analog has the same ω_n = √(k/m) = √(200/0.5) = 20 rad/s
    ("11-analogous-systems", "same_wn"): (20.0, "rad/s"),
}

# T/T₀ = 1 + θ²/16 + 11θ⁴/3072 = 1.01 is a quadratic in u = θ²:
# u = (-1/16 + √(1/256 + 4 × 11/3072 × 0.01))/(2 × 11/3072) = 0.158573, θ = 0.39821 rad
# = 22.816° (the next term of the series, 173θ⁶/737280, moves it by about 1e-5)
_A, _B = 11 / 3072, 1 / 16
NUMERIC[("06-pendulum-linearization", "validity")] = (
    math.degrees(math.sqrt((-_B + math.sqrt(_B**2 + 4 * _A * 0.01)) / (2 * _A))), "°")

# (set, exercise) -> the option a hand reasoning picks
CHOICE = {
    # |G| = 1 at DC, → 0 for large s
    ("01-first-order-circuits", "filter"): "low-pass",
    # ζ = 0.2 < 1
    ("02-series-rlc", "damping"): "underdamped",
    # |G(jω)| = RCω grows without bound
    ("03-op-amp-circuits", "differentiator"):
        "Its gain grows without bound with frequency, so it amplifies high-frequency noise",
    # b = 20: ζ = 20/(2 × √100) = 1
    ("04-mass-spring-damper", "more_damping"): "critically damped",
    # a torque per angular velocity
    ("05-rotational-systems", "units_B"): "N·m·s/rad",
    # ω_n² = m g L/(m L²) = g/L
    ("06-pendulum-linearization", "mass"): "It stays the same",
    # sin θ < θ weakens the restoring torque
    ("06-pendulum-linearization", "large_swing"): "longer",
    # J_L/N² with N = 10
    ("07-gears-and-levers", "reduction"): "100 times smaller",
    # the field circuit's pole and the rotor's
    ("08-dc-motors", "field_order"): "second",
    # the carriage's speed needs the states i_a and ω only (x is their integral)
    ("09-modeling-procedure", "order"): "second",
    # one loop (KVL), two bodies (Newton)
    ("09-modeling-procedure", "laws"): "KVL (armature) and Newton's laws (rotor, mass)",
    # A dh/dt = q like C dv/dt = i
    ("10-fluid-thermal", "tank_analog"): "capacitor",
    # v ↔ voltage: ½ m v² ↔ ½ C v²
    ("11-analogous-systems", "fc_mass"): "capacitor",
}

# (set, exercise) -> the transfer function written out from the laws; the arguments are
# the exercise's symbols, by name
SYMBOLIC = {
    # KVL: V_in = R C s V_C + V_C
    ("01-first-order-circuits", "tf"): lambda R, C, s: 1 / (R * C * s + 1),
    # V_C = V_in/(sC)/(R + sL + 1/(sC))
    ("02-series-rlc", "tf"): lambda R, L, C, s: (1 / (C * s)) / (R + L * s + 1 / (C * s)),
    # -Z_f/Z_in = -(1/(sC))/R
    ("03-op-amp-circuits", "integrator_tf"): lambda R, C, s: -1 / (R * C * s),
    # m s² X = F - b s X - k X
    ("04-mass-spring-damper", "tf"): lambda m, b, k, s: 1 / (m * s**2 + b * s + k),
    # J s² Θ = T - B s Θ - K Θ
    ("05-rotational-systems", "tf"): lambda J, B, K, s: 1 / (J * s**2 + B * s + K),
    # m L² s² Θ = T - B s Θ - m g L Θ
    ("06-pendulum-linearization", "tf"): lambda m, L, B, g, s: 1 / (m * L**2 * s**2 + B * s
                                                                    + m * g * L),
    # the motor sees J_m + J_L/N², no friction, no spring
    ("07-gears-and-levers", "tf"): lambda J_m, J_L, N, s: 1 / ((J_m + J_L / N**2) * s**2),
    # L_a = 0: V_a = R_a I + K_e Ω, (J s + B) Ω = K_t I
    ("08-dc-motors", "tf"): lambda Ra, Kt, Ke, J, B, s: (Kt / Ra) / (J * s + B + Kt * Ke / Ra),
    # x = (r/N) θ, θ = ω/s, ω/V_a as for the motor above
    ("09-modeling-procedure", "tf"): lambda Ra, Kt, Ke, J, B, r, N, s:
        (r / N) * Kt / (s * (Ra * (J * s + B) + Kt * Ke)),
    # A s H = Q_in - H/R
    ("10-fluid-thermal", "tank_tf"): lambda A, R, s: R / (A * R * s + 1),
    # L s² Q + R s Q + Q/C = V_in
    ("11-analogous-systems", "charge_tf"): lambda R, L, C, s: 1 / (L * s**2 + R * s + 1 / C),
}

# (set, exercise) -> "module::test" that holds the key against an independent computation
_MODELING = "tests.test_modeling_exercises::"
_SELF_CHECK = "tests.test_exercises::"
CHECKED_ELSEWHERE = {
    ("01-first-order-circuits", "loaded_tf"): _MODELING + "test_loaded_rc_key_and_time_constant",
    ("01-first-order-circuits", "loaded_tau"): _MODELING + "test_loaded_rc_key_and_time_constant",
    ("02-series-rlc", "parallel_r_tf"):
        _MODELING + "test_resistor_across_the_capacitor_key_and_damping_ratio",
    ("02-series-rlc", "parallel_r_zeta"):
        _MODELING + "test_resistor_across_the_capacitor_key_and_damping_ratio",
    ("03-op-amp-circuits", "pi_tf"): _MODELING + "test_pi_stage_key_and_output_jump",
    ("03-op-amp-circuits", "pi_jump"): _MODELING + "test_pi_stage_key_and_output_jump",
    ("04-mass-spring-damper", "two_mass"):
        _MODELING + "test_two_mass_key_is_the_hand_derivation_and_the_state_equations",
    ("04-mass-spring-damper", "series_springs"):
        _MODELING + "test_series_springs_key_is_the_mass_spring_damper_with_the_series_stiffness",
    ("05-rotational-systems", "shaft_tf"):
        _MODELING + "test_flexible_shaft_key_and_torsional_frequency",
    ("05-rotational-systems", "shaft_wn"):
        _MODELING + "test_flexible_shaft_key_and_torsional_frequency",
    ("06-pendulum-linearization", "spring_tf"):
        _MODELING + "test_spring_pendulum_linear_model_follows_the_nonlinear_pendulum",
    ("06-pendulum-linearization", "upright_k"):
        _MODELING + "test_upright_spring_pendulum_needs_k_above_mgL",
    ("07-gears-and-levers", "geared_load_tf"):
        _MODELING + "test_geared_spring_load_key_and_settled_angle",
    ("07-gears-and-levers", "geared_load_angle"):
        _MODELING + "test_geared_spring_load_key_and_settled_angle",
    ("08-dc-motors", "geared_motor_tf"):
        _MODELING + "test_geared_motor_key_is_the_package_dc_motor_with_the_load_reflected",
    ("08-dc-motors", "geared_speed"):
        _MODELING + "test_geared_motor_key_is_the_package_dc_motor_with_the_load_reflected",
    ("09-modeling-procedure", "coil_laws"):
        _MODELING + "test_voice_coil_keys_are_the_hand_derivation_and_the_state_equations",
    ("09-modeling-procedure", "coil_fast"):
        _MODELING + "test_voice_coil_keys_are_the_hand_derivation_and_the_state_equations",
    ("10-fluid-thermal", "cascade_tf"):
        _MODELING + "test_two_tanks_keys_and_the_slower_time_constant",
    ("10-fluid-thermal", "joined_tau"):
        _MODELING + "test_two_tanks_keys_and_the_slower_time_constant",
    ("11-analogous-systems", "maxwell_impedance"):
        _MODELING + "test_maxwell_impedance_and_its_force_voltage_circuit",
    ("11-analogous-systems", "maxwell_circuit"):
        _MODELING + "test_maxwell_impedance_and_its_force_voltage_circuit",
    ("12-self-check", "tau"): _SELF_CHECK + "test_self_check_rc_time_constant_and_pole",
    ("12-self-check", "pole"): _SELF_CHECK + "test_self_check_rc_time_constant_and_pole",
    ("12-self-check", "wn"): _SELF_CHECK + "test_self_check_mass_spring_damper",
    ("12-self-check", "zeta"): _SELF_CHECK + "test_self_check_mass_spring_damper",
    ("12-self-check", "damping"): _SELF_CHECK + "test_self_check_mass_spring_damper",
    ("12-self-check", "back_emf"): _SELF_CHECK + "test_self_check_back_emf",
    ("12-self-check", "spring_analog"):
        _SELF_CHECK + "test_self_check_spring_is_a_capacitor_and_La_is_neglected_for_its_speed",
    ("12-self-check", "neglect_La"):
        _SELF_CHECK + "test_self_check_spring_is_a_capacitor_and_La_is_neglected_for_its_speed",
    ("12-self-check", "ladder_tf"): _MODELING + "test_rc_ladder_key_and_the_slower_time_constant",
    ("12-self-check", "ladder_tau"): _MODELING + "test_rc_ladder_key_and_the_slower_time_constant",
}

TABLES = {Numeric: NUMERIC, Choice: CHOICE, Symbolic: SYMBOLIC}


def exercise(set_key: str, key: str):
    return exercise_set(set_key)[key]


# --------------------------------------------------------------------------- coverage


def test_every_exercise_has_an_independent_check():
    every = {(s.key, e.key) for s in all_sets() for e in s}
    tabled = set(NUMERIC) | set(CHOICE) | set(SYMBOLIC) | set(CHECKED_ELSEWHERE)
    assert every - tabled == set(), "exercises without an independent check of their key"
    assert tabled - every == set(), "checks of exercises that no longer exist"
    assert not set(CHECKED_ELSEWHERE) & (set(NUMERIC) | set(CHOICE) | set(SYMBOLIC))


@pytest.mark.parametrize(("set_key", "key"), sorted({**NUMERIC, **CHOICE, **SYMBOLIC}))
def test_each_table_holds_the_kind_of_check_the_exercise_has(set_key, key):
    checker = exercise(set_key, key).checker
    kind = next(k for k in (Numeric, Choice, Symbolic) if isinstance(checker, k))
    assert (set_key, key) in TABLES[kind]


@pytest.mark.parametrize(("set_key", "key"), sorted(CHECKED_ELSEWHERE))
def test_the_check_elsewhere_exists_and_names_the_exercise(set_key, key):
    module, name = CHECKED_ELSEWHERE[(set_key, key)].split("::")
    test = getattr(importlib.import_module(module), name)
    source = inspect.getsource(test)
    assert f'"{key}"' in source and f'"{set_key}"' in source


# --------------------------------------------------------------------------- the keys


@pytest.mark.parametrize(("set_key", "key"), sorted(NUMERIC))
def test_numeric_key_is_the_hand_worked_number(set_key, key):
    checker = exercise(set_key, key).checker
    expected, unit = NUMERIC[(set_key, key)]
    assert checker.unit == unit
    assert checker.key == pytest.approx(expected, rel=1e-9 if key != "validity" else 1e-4)


@pytest.mark.parametrize(("set_key", "key"), sorted(CHOICE))
def test_choice_key_is_the_option_reasoned_by_hand(set_key, key):
    check = exercise(set_key, key).checker
    assert check.key == CHOICE[(set_key, key)]
    assert check.key in check.options


@pytest.mark.parametrize(("set_key", "key"), sorted(SYMBOLIC))
def test_symbolic_key_is_the_hand_written_expression(set_key, key):
    check = exercise(set_key, key).checker
    hand = SYMBOLIC[(set_key, key)]
    names = list(inspect.signature(hand).parameters)
    assert set(names) == set(check.symbols)
    expected = hand(*(check.symbols[n] for n in names))
    assert isinstance(expected, sympy.Expr) and same(expected, check.key), check.key
