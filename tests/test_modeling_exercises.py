"""The exercises where the student models a system the notebook has not: notebook 04's two
masses and springs in series, notebook 09's voice coil (its laws written in code), and the
two of every other notebook (ctrlmodels.exercises.new_systems).

Every key is derived by the package (ctrlmodels.derivation from the laws in the exercise
sets); here each is held against a hand derivation written out below, and against a
matrix-exponential step response of the state equations written out by hand.  Then the
worked-solution mechanism: locked until an answer has been checked.
"""

from __future__ import annotations

import control
import numpy as np
import pytest
import scipy.integrate
import sympy

from ctrlmodels.derivation import Laws, Signal, time_signal, transfer_function
from ctrlmodels.exercises import SET_KEYS, ElementLaws, Exercise, Symbolic, exercise_set
from ctrlmodels.exercises._build import collected
from ctrlmodels.exercises.new_systems import spring_pendulum_laws
from ctrlmodels.exercises.sets_systems import VOICE_COIL_CODE, VOICE_COIL_LAWS
from tests.helpers import linear_response, same, step_of

s = sympy.Symbol("s")


def symbols(names):
    return {x.name: x for x in sympy.symbols(names, positive=True)}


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


# ----------------------------------------------- the systems of ctrlmodels.exercises.new_systems
# Each key against a hand derivation (written out here) and against the step response of the
# state equations written out by hand (a matrix exponential), or for the pendulum against an
# integration of the nonlinear equation of motion; each number against the hand-worked value.


def key_of(set_key, key):
    return exercise_set(set_key)[key].answer_key


def at(expr, values):
    """``expr`` with the parameters named in ``values`` (positive symbols) set."""
    return expr.subs({sympy.Symbol(n, positive=True): v for n, v in values.items()})


def assert_step_matches_state_equations(key, values, A, B, output, timepts):
    """The unit-step response of the key at ``values`` is row ``output`` of x' = A x + B."""
    reference = linear_response(A, B, np.zeros(len(B)), timepts)[output]
    np.testing.assert_allclose(step_of(at(key, values), {}, timepts), reference, rtol=0,
                               atol=1e-8 * np.abs(reference).max())


def test_loaded_rc_key_and_time_constant():
    key = key_of("01-first-order-circuits", "loaded_tf")
    R1, R2, C = symbols("R1 R2 C").values()
    # KCL: (Vin - Vc)/R1 = C s Vc + Vc/R2
    assert same(R2 / (R1 * R2 * C * s + R1 + R2), key)
    v = {"R1": 4.7e3, "R2": 10e3, "C": 10e-6}
    assert_step_matches_state_equations(
        key, v, [[-(1 / v["R1"] + 1 / v["R2"]) / v["C"]]], [1 / (v["R1"] * v["C"])], 0,
        np.linspace(0, 0.2, 201))
    tau = exercise_set("01-first-order-circuits")["loaded_tau"]
    assert tau.answer_key == pytest.approx(10e-6 * 4.7e3 * 10e3 / 14.7e3 * 1e3, rel=1e-12)
    assert tau.check("32 ms") and tau.check("0.03197 s") and tau.check(31.97)
    forgot = tau.check("47 ms")
    assert not forgot and "load forgotten" in forgot.message


def test_resistor_across_the_capacitor_key_and_damping_ratio():
    key = key_of("02-series-rlc", "parallel_r_tf")
    L, R, C = symbols("L R C").values()
    # I_L = (C s + 1/R) Vc and L s I_L = Vin - Vc
    assert same(1 / (L * s * (C * s + 1 / R) + 1), key)
    v = {"L": 0.1, "R": 200.0, "C": 10e-6}
    A = [[0, -1 / v["L"]], [1 / v["C"], -1 / (v["R"] * v["C"])]]         # states i_L, v_C
    assert_step_matches_state_equations(key, v, A, [1 / v["L"], 0], 1, np.linspace(0, 0.1, 401))
    zeta = exercise_set("02-series-rlc")["parallel_r_zeta"]
    assert zeta.answer_key == pytest.approx(1 / (2 * 200) * (0.1 / 10e-6) ** 0.5, rel=1e-12)
    series = zeta.check(200 / 2 * (10e-6 / 0.1) ** 0.5)                   # 1.0
    assert not series and "series RLC" in series.message


def test_pi_stage_key_and_output_jump():
    key = key_of("03-op-amp-circuits", "pi_tf")
    R1, R2, C = symbols("R1 R2 C").values()
    assert same(-(R2 + 1 / (C * s)) / R1, key)                            # -Z_f/Z_in
    timepts = np.linspace(0, 0.05, 51)
    # after a unit step: v_out(t) = -(R2/R1 + t/(R1 C)), the capacitor charging at 1/(R1 C)
    np.testing.assert_allclose(step_of(at(key, {"R1": 10e3, "R2": 47e3, "C": 1e-6}), {},
                                       timepts), -(4.7 + timepts / 10e-3), rtol=1e-9)
    jump = exercise_set("03-op-amp-circuits")["pi_jump"]
    assert jump.answer_key == pytest.approx(-47e3 / 10e3 * 0.5, rel=1e-12)
    assert not jump.check(2.35)                                           # the sign lost


def test_flexible_shaft_key_and_torsional_frequency():
    key = key_of("05-rotational-systems", "shaft_tf")
    J1, J2, K, B = symbols("J1 J2 K B").values()
    # (J1 s² + K) Θ1 - K Θ2 = T and -K Θ1 + (J2 s² + B s + K) Θ2 = 0 (Cramer)
    assert same(K / ((J1 * s**2 + K) * (J2 * s**2 + B * s + K) - K**2), key)
    v = {"J1": 0.01, "J2": 0.04, "K": 100.0, "B": 0.5}
    A = [[0, 1, 0, 0], [-v["K"] / v["J1"], 0, v["K"] / v["J1"], 0],     # θ1, ω1, θ2, ω2
         [0, 0, 0, 1], [v["K"] / v["J2"], 0, -v["K"] / v["J2"], -v["B"] / v["J2"]]]
    assert_step_matches_state_equations(key, v, A, [0, 1 / v["J1"], 0, 0], 2,
                                        np.linspace(0, 1, 401))
    wn = exercise_set("05-rotational-systems")["shaft_wn"]
    assert wn.answer_key == pytest.approx((100 * (0.01 + 0.04) / (0.01 * 0.04)) ** 0.5,
                                          rel=1e-9)
    alone = wn.check((100 / 0.01) ** 0.5)
    assert not alone and "first inertia alone" in alone.message


def nonlinear_spring_pendulum(values, about, torque, timepts):
    """φ(t) of m L² θ'' = τ - B θ' - k (θ - about) - m g L sin θ, θ = about + φ, from rest."""
    m, L, g, k, B = (values[n] for n in ("m", "L", "g", "k", "B"))

    def rhs(_, y):
        phi, omega = y
        return [omega, (torque - B * omega - k * phi - m * g * L * np.sin(about + phi))
                / (m * L**2)]

    solved = scipy.integrate.solve_ivp(rhs, (0, timepts[-1]), [0, 0], t_eval=timepts,
                                       rtol=1e-10, atol=1e-14)
    return solved.y[0]


@pytest.mark.parametrize(("key", "about"), [("spring_tf", 0.0), (None, np.pi)])
def test_spring_pendulum_linear_model_follows_the_nonlinear_pendulum(key, about):
    m, L, g, k, B = symbols("m L g k B").values()
    G = key_of("06-pendulum-linearization", key) if key else \
        transfer_function(spring_pendulum_laws(sympy.pi), "tau", "phi")
    sign = 1 if about == 0 else -1                   # gravity restores hanging, topples upright
    assert same(1 / (m * L**2 * s**2 + B * s + k + sign * m * g * L), G)
    values = {"m": 0.5, "L": 0.4, "g": 9.81, "k": 3.0, "B": 0.05}      # k > m g L = 1.962
    timepts = np.linspace(0, 4, 401)
    torque = 1e-3                                    # [N·m]: a swing of about 0.03°
    linear = torque * step_of(at(G, values), {}, timepts)
    exact = nonlinear_spring_pendulum(values, about, torque, timepts)
    np.testing.assert_allclose(linear, exact, rtol=0, atol=2e-3 * np.abs(exact).max())


def test_upright_spring_pendulum_needs_k_above_mgL():
    k_min = exercise_set("06-pendulum-linearization")["upright_k"]
    assert k_min.answer_key == pytest.approx(0.5 * 9.81 * 0.4, rel=1e-12)
    G = transfer_function(spring_pendulum_laws(sympy.pi), "tau", "phi")
    for k, stable in ((0.9 * k_min.answer_key, False), (1.1 * k_min.answer_key, True)):
        poles = sympy.Poly(sympy.fraction(at(G, {"m": 0.5, "L": 0.4, "g": 9.81, "k": k,
                                                 "B": 0.05}))[1], s).nroots()
        assert all(sympy.re(p) < 0 for p in poles) is stable
    assert not k_min.check(0.5 * 9.81)                                    # m g, the arm lost


def test_geared_spring_load_key_and_settled_angle():
    key = key_of("07-gears-and-levers", "geared_load_tf")
    J_m, J_L, B_L, K_L, N = symbols("J_m J_L B_L K_L N").values()
    # energy: ½ J_m (N ω_L)² + ½ J_L ω_L² gives the inertia N² J_m + J_L at the load, on which
    # the gears put the torque N T_m
    assert same(N / ((N**2 * J_m + J_L) * s**2 + B_L * s + K_L), key)
    angle = exercise_set("07-gears-and-levers")["geared_load_angle"]
    assert angle.answer_key == pytest.approx(np.degrees(5 * 0.5 / 20), rel=1e-12)
    assert angle.check("0.125 rad")
    divided = angle.check(np.degrees(0.5 / (5 * 20)))
    assert not divided and "divided by N" in divided.message


def test_geared_motor_key_is_the_package_dc_motor_with_the_load_reflected():
    from ctrlmodels import DCMotor

    key = key_of("08-dc-motors", "geared_motor_tf")
    Ra, La, Kt, Ke, J_m, B_m, J_L, N = symbols("Ra La Kt Ke J_m B_m J_L N").values()
    assert same((Kt / N) / ((La * s + Ra) * ((J_m + J_L / N**2) * s + B_m) + Kt * Ke), key)
    v = {"Ra": 2.0, "La": 1e-3, "Kt": 0.05, "Ke": 0.05, "J_m": 1e-4, "B_m": 1e-5,
         "J_L": 4e-4, "N": 4.0}
    motor = DCMotor(Ra=v["Ra"], La=v["La"], Kt=v["Kt"], Ke=v["Ke"],
                    J=v["J_m"] + v["J_L"] / v["N"] ** 2, B=v["B_m"])
    timepts = np.linspace(0, 0.5, 201)
    np.testing.assert_allclose(step_of(at(key, v), {}, timepts),
                               control.step_response(motor.tf(), timepts).outputs / v["N"],
                               rtol=0, atol=1e-9 * motor.dc_gain() / v["N"])
    speed = exercise_set("08-dc-motors")["geared_speed"]
    omega_m = 0.05 * 12 / (2 * 1e-5 + 0.05 * 0.05)                       # [rad/s]
    assert speed.answer_key == pytest.approx(omega_m / 4 * 60 / (2 * np.pi), rel=1e-12)
    motor_speed = speed.check(f"{omega_m:.6g} rad/s")
    assert not motor_speed and "not divided by N" in motor_speed.message


def test_two_tanks_keys_and_the_slower_time_constant():
    from ctrlmodels import LiquidTank

    free = key_of("10-fluid-thermal", "cascade_tf")
    A1, A2, R1, R2 = symbols("A1 A2 R1 R2").values()
    assert same(R2 / ((A1 * R1 * s + 1) * (A2 * R2 * s + 1)), free)
    v = {"A1": 1.5, "A2": 0.5, "R1": 200.0, "R2": 80.0}
    first, second = LiquidTank(A=v["A1"], R=v["R1"]), LiquidTank(A=v["A2"], R=v["R2"])
    cascade = first.tf("q_out") * second.tf()                            # the package's tanks
    timepts = np.linspace(0, 1500, 301)
    np.testing.assert_allclose(step_of(at(free, v), {}, timepts),
                               control.step_response(cascade, timepts).outputs, rtol=0,
                               atol=1e-9 * v["R2"])
    joined_tau = exercise_set("10-fluid-thermal")["joined_tau"]
    # A1 = A2 = 1, R1 = R2 = 100: 10⁴ s² + 300 s + 1, the slower root (-300 + √50000)/2·10⁴
    assert joined_tau.answer_key == pytest.approx(2e4 / (300 - 50000**0.5), rel=1e-12)
    A = [[-1 / 100, 1 / 100], [1 / 100, -2 / 100]]      # h1, h2 with the pipe (h1 - h2)/R1
    timepts = np.linspace(0, 3000, 301)
    reference = linear_response(A, [1, 0], np.zeros(2), timepts)[1]
    # the late approach to the final level decays with the slower time constant
    gap = 100.0 - reference                                               # h2 → R2·q_in = 100
    rate = -np.polyfit(timepts[200:], np.log(gap[200:]), 1)[0]
    assert 1 / rate == pytest.approx(joined_tau.answer_key, rel=1e-3)


def test_maxwell_impedance_and_its_force_voltage_circuit():
    m, b, k = symbols("m b k").values()
    Z_m = key_of("11-analogous-systems", "maxwell_impedance")
    assert same(m * s + 1 / (1 / b + s / k), Z_m)              # the chain's mobilities add
    v = {"m": 0.5, "b": 4.0, "k": 200.0}
    A = [[0, 1, 0], [-v["k"] / v["m"], 0, v["k"] / v["m"]],      # x, v, x_j (the joint)
         [v["k"] / v["b"], 0, -v["k"] / v["b"]]]
    assert_step_matches_state_equations(1 / Z_m, v, A, [0, 1 / v["m"], 0], 1,
                                        np.linspace(0, 2, 401))
    R, L, C = symbols("R L C").values()
    Z = key_of("11-analogous-systems", "maxwell_circuit")
    assert same(L * s + 1 / (1 / R + C * s), Z)                # L in series with R ∥ C
    series = exercise_set("11-analogous-systems")["maxwell_circuit"].check("L*s + R + 1/(C*s)")
    assert not series and "series RLC" in series.message


def test_rc_ladder_key_and_the_slower_time_constant():
    R1, C1, R2, C2 = symbols("R1 C1 R2 C2").values()
    key = key_of("12-self-check", "ladder_tf")
    # KCL: C1 s V1 = (Vin - V1)/R1 - (V1 - V2)/R2 and C2 s V2 = (V1 - V2)/R2
    assert same(1 / (R1 * C1 * R2 * C2 * s**2 + (R1 * C1 + R2 * C2 + R1 * C2) * s + 1), key)
    v = {"R1": 10e3, "C1": 1e-6, "R2": 22e3, "C2": 0.47e-6}
    A = [[-(1 / v["R1"] + 1 / v["R2"]) / v["C1"], 1 / (v["R2"] * v["C1"])],
         [1 / (v["R2"] * v["C2"]), -1 / (v["R2"] * v["C2"])]]
    assert_step_matches_state_equations(key, v, A, [1 / (v["R1"] * v["C1"]), 0], 1,
                                        np.linspace(0, 0.1, 201))
    tau = exercise_set("12-self-check")["ladder_tau"]
    assert tau.answer_key == pytest.approx(2 * 10 / (3 - 5**0.5), rel=1e-12)   # [ms], RC = 10
    product = tau.check("10 ms")
    assert not product and "one section" in product.message


NEW_SYSTEMS = [(set_key, e.key) for set_key in SET_KEYS for e in exercise_set(set_key)
               if e.worked_solution]


@pytest.mark.parametrize(("set_key", "key"), NEW_SYSTEMS)
def test_each_named_slip_is_diagnosed_by_its_name(set_key, key):
    checker = exercise_set(set_key)[key].checker
    for name, value in checker.alternatives.items():
        feedback = checker.check(value)
        formula, _, note = name.partition(" (")     # a number's message puts the note after
        assert not feedback and formula in feedback.message \
            and note.removesuffix(")") in feedback.message, (name, feedback.message)


@pytest.mark.parametrize(("set_key", "key"), NEW_SYSTEMS)
def test_worked_solution_shows_the_derived_key(set_key, key):
    ex = exercise_set(set_key)[key]
    assert ex.hint and ".solution()" in ex._repr_markdown_()
    if isinstance(ex.checker, Symbolic):
        assert sympy.latex(collected(ex.answer_key)) in ex.worked_solution \
            or sympy.latex(ex.answer_key) in ex.worked_solution
    else:
        assert f"{ex.answer_key:.4g}" in ex.worked_solution


def test_every_section_notebook_has_two_systems_to_model():
    for set_key in SET_KEYS:
        assert len([k for s_, k in NEW_SYSTEMS if s_ == set_key]) >= 2, set_key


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


def test_voice_coil_hint_points_at_the_balances_without_writing_them():
    ex = exercise_set("09-modeling-procedure")["coil_laws"]
    assert "Kirchhoff's voltage law" in ex.hint and "Newton" in ex.hint
    assert "=" not in ex.hint and "$" not in ex.hint      # no equation, no formula
    for term in ("di/dt", "dv/dt", "R i", "K_f i", "K_f v", "k x"):
        assert term not in ex.hint
    assert ex.hint not in ex.check(coil_laws("...", "...")).message   # unfinished: no hint
    no_emf = ex.check(coil_laws("sympy.Eq(v_in, R * i + L * i.diff())",
                                VOICE_COIL_LAWS["newton"]))
    assert ex.hint in no_emf.message                                  # a wrong attempt: hint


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
    before = ex.solution().text
    assert "Try **tau** first" in before and "hint is under the exercise" in before
    assert "Look at the pole" not in before          # the hint is opened, not printed
    assert "Look at the pole" in ex._repr_markdown_()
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
