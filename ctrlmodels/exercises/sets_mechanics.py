"""Exercise sets of the mechanical section: mass-spring-damper, rotation, pendulum, gears.

Every key is computed by a ctrlmodels model; the wrong formulas offered as
alternatives are evaluated on the same parameter values.
"""

from __future__ import annotations

import dataclasses
import math

import sympy

from . import new_systems
from ..analysis import DAMPING_CLASSES
from ..derivation import Laws, Signal, time_signal, transfer_function
from ..mechanical import GearTrain, Lever, MassSpringDamper, Pendulum, RotationalSystem
from ._build import Q, chapter_unit, collected, positive_symbols
from .choice import Choice
from .exercise import Exercise, ExerciseSet
from .numeric import Numeric
from .symbolic import Symbolic


def two_mass_laws() -> Laws:
    """Two masses: m1, pushed by f, on a spring k1 to the wall; a spring k2 couples it to
    m2, which has a damper b to ground.  Positions from rest, to the right."""
    m1, m2, k1, k2, b = positive_symbols("m1 m2 k1 k2 b").values()
    f, x1, v1, x2, v2 = (time_signal(n) for n in ("f", "x1", "v1", "x2", "v2"))
    return Laws(
        signals=(Signal("f", "N", "force on mass 1"), Signal("x1", "m", "position of mass 1"),
                 Signal("v1", "m/s", "velocity of mass 1"),
                 Signal("x2", "m", "position of mass 2"),
                 Signal("v2", "m/s", "velocity of mass 2")),
        element_laws=(sympy.Eq(v1, x1.diff()), sympy.Eq(v2, x2.diff())),
        conservation_laws=(sympy.Eq(m1 * v1.diff(), f - k1 * x1 - k2 * (x1 - x2)),
                           sympy.Eq(m2 * v2.diff(), k2 * (x1 - x2) - b * v2)),
        conservation_name="Newton's second law for each mass",
        states=("x1", "v1", "x2", "v2"), inputs=("f",))


def series_springs_laws() -> Laws:
    """A mass m with a damper b to ground, tied to the wall by springs k1 (at the wall) and
    k2 (at the mass) joined end to end at a massless joint x_j."""
    m, b, k1, k2 = positive_symbols("m b k1 k2").values()
    f, x, v, x_j, f_1, f_2 = (time_signal(n) for n in ("f", "x", "v", "x_j", "f_1", "f_2"))
    return Laws(
        signals=(Signal("f", "N", "applied force"), Signal("x", "m", "position of the mass"),
                 Signal("v", "m/s", "velocity"), Signal("x_j", "m", "position of the joint"),
                 Signal("f_1", "N", "force in spring k1"),
                 Signal("f_2", "N", "force in spring k2")),
        element_laws=(sympy.Eq(f_1, k1 * x_j), sympy.Eq(f_2, k2 * (x - x_j)),
                      sympy.Eq(v, x.diff())),
        conservation_laws=(sympy.Eq(m * v.diff(), f - b * v - f_2), sympy.Eq(0, f_2 - f_1)),
        conservation_name="Newton's second law for the mass; force balance of the massless "
                          "joint",
        states=("x", "v"), inputs=("f",))


def mass_spring_damper() -> ExerciseSet:
    """Notebook 04: the mass-spring-damper; then two systems the notebook does not model."""
    msd = MassSpringDamper(m=0.5, b=10.0, k=200.0)
    force = 10.0                                            # [N]
    stiffer = dataclasses.replace(msd, b=2 * msd.b)
    zeta = stiffer.zeta
    two = two_mass_laws()
    two_symbols = positive_symbols("m1 m2 k1 k2 b")
    x2_f = transfer_function(two, "f", "x2")
    x1_f = transfer_function(two, "f", "x1")
    series = series_springs_laws()
    series_symbols = positive_symbols("m b k1 k2")
    x_f = transfer_function(series, "f", "x")
    m, b, k = msd.symbols().values()
    one_spring = {m: series_symbols["m"], b: series_symbols["b"]}
    k1, k2 = series_symbols["k1"], series_symbols["k2"]
    s = sympy.Symbol("s")

    def one_spring_of(stiffness):                   # the notebook's model with k replaced
        return msd.tf_symbolic().subs({**one_spring, k: stiffness})

    k_eq = sympy.factor(sympy.cancel(1 / x_f - 1 / one_spring_of(0)))  # what the springs add
    return ExerciseSet("04-mass-spring-damper", "Self-check: the mass-spring-damper", [
        Exercise(
            "wn",
            "A mass-spring-damper has $m = 0.5$ kg, $b = 10$ N·s/m and $k = 200$ N/m. What is "
            "its natural frequency $\\omega_n$?",
            Numeric(msd.wn, "rad/s", alternatives={"ω_n = k/m": msd.k / msd.m,
                                                   "ω_n = √(m/k)": math.sqrt(msd.m / msd.k)}),
            hint="ω_n² is the constant term of the monic denominator."),
        Exercise(
            "zeta",
            "What is its damping ratio $\\zeta$?",
            Numeric(msd.zeta, "", alternatives={
                "ζ = b/(2km)": msd.b / (2 * msd.k * msd.m),
                "ζ = b/√(km) (the 2 missing)": msd.b / math.sqrt(msd.k * msd.m)}),
            hint="ζ = b/(2√(km))."),
        Exercise(
            "static",
            f"A constant force of {force:g} N pushes the mass. How far has it moved once the "
            "motion has died out?",
            Numeric(Q(msd.dc_gain() * force, "m"), "mm", alternatives={
                "x = F·k": Q(force * msd.k, "m").to("mm").magnitude,
                "x = F/b": Q(force / msd.b, "m").to("mm").magnitude}),
            hint="At rest only the spring pushes back: the DC gain is 1/k."),
        Exercise(
            "tf",
            "Write the transfer function $X(s)/F(s)$ from the force to the position in terms of "
            "`m`, `b`, `k` and `s`.",
            Symbolic(msd.tf_symbolic(), msd.symbols(), alternatives={
                "V/F, the velocity instead of the position": msd.tf_symbolic("v")}),
            hint="Newton: m s² X = F - b s X - k X."),
        Exercise(
            "more_damping",
            f"The damper is replaced by one twice as strong ($b = {stiffer.b:g}$ N·s/m). How "
            "does the mass now respond to a step force?",
            Choice(stiffer.damping, list(reversed(DAMPING_CLASSES)), {
                "undamped": "That needs b = 0.",
                "underdamped": f"That needs ζ < 1; doubling b doubles ζ to {zeta:.3g}.",
                "critically damped": f"ζ = b/(2√(km)) doubles to {zeta:.3g}: the fastest response "
                                     "without overshoot.",
                "overdamped": f"That needs ζ > 1; doubling b doubles ζ to {zeta:.3g}."}),
            hint="ζ is proportional to b."),
        Exercise(
            "two_mass",
            "A new system: mass `m1` is tied to the wall by a spring `k1` and pushed by the "
            "force $f$; a second spring `k2` couples it to a mass `m2`, which slides on a damper "
            "`b` to ground. Write $X_2(s)/F(s)$, from the force to the position of the *second* "
            "mass, in terms of `m1`, `m2`, `k1`, `k2`, `b` and `s`.",
            Symbolic(x2_f, two_symbols, alternatives={
                "X1/F, the position of the pushed mass": x1_f}),
            hint="One Newton's law per mass; k2 pulls on both with k2·(x1 - x2). Solve the "
                 "second for X1 and put it into the first.",
            solution=(
                "Newton for each mass, transformed with zero initial conditions:\n\n"
                "$m_1 s^2 X_1 = F - k_1 X_1 - k_2 (X_1 - X_2)$ and "
                "$m_2 s^2 X_2 = k_2 (X_1 - X_2) - b s X_2$.\n\n"
                "The second gives $X_1 = (m_2 s^2 + b s + k_2) X_2 / k_2$; put into the first "
                "and divided by $F$:\n\n"
                f"$$\\frac{{X_2(s)}}{{F(s)}} = {sympy.latex(collected(x2_f))}$$\n\n"
                "Fourth order: two masses and two springs, four energy stores. At DC "
                f"$X_2/F \\to {sympy.latex(x2_f.subs(s, 0))}$: only `k1` holds a steady force, "
                "`k2` and the damper carry none, so both masses end up at $F/k_1$.")),
        Exercise(
            "series_springs",
            "A new system: a mass `m` slides on a damper `b` to ground and is tied to the wall "
            "by two springs `k1` and `k2` in series (joined end to end, nothing at the "
            "joint). A force $f$ pushes the mass. Write $X(s)/F(s)$ in terms of `m`, `b`, `k1`, "
            "`k2` and `s`.",
            Symbolic(x_f, series_symbols, alternatives={
                "the springs added as if side by side (k1 + k2)": one_spring_of(k1 + k2),
                "only one spring (k1)": one_spring_of(k1)}),
            hint="The joint has no mass, so both springs carry the same force; their "
                 "stretches add.",
            solution=(
                "Call $x_j$ the joint's position. The massless joint balances "
                "$k_1 x_j = k_2 (x - x_j)$, so $x_j = k_2 x/(k_1 + k_2)$ and the spring force on "
                f"the mass is $k_2 (x - x_j) = {sympy.latex(k_eq)}\\,x$: springs in series "
                "add like resistors in parallel. Newton for the mass, "
                "$m s^2 X = F - b s X - k_{eq} X$, gives\n\n"
                f"$$\\frac{{X(s)}}{{F(s)}} = {sympy.latex(collected(x_f))}$$\n\n"
                "the notebook's model with $k = k_{eq}$, softer than either spring alone.")),
    ])


def rotational_systems() -> ExerciseSet:
    """Notebook 05: inertia, torsional spring and rotational damper."""
    rot = RotationalSystem(J=0.02, B=0.1, K=2.0)
    point = Pendulum(m=0.5, L=0.2)                  # a point mass on a rod: J = m L²
    units = {name: chapter_unit(meta["unit"]) for name, meta in rot.parameters().items()}
    b_unit = chapter_unit(MassSpringDamper.parameters()["b"]["unit"])
    options = [b_unit, units["K"], units["J"], units["B"]]
    return ExerciseSet("05-rotational-systems", "Self-check: rotational systems", [
        Exercise(
            "wn",
            "A torsional pendulum has $J = 0.02$ kg·m², $B = 0.1$ N·m·s/rad and $K = 2$ N·m/rad. "
            "What is its natural frequency $\\omega_n$?",
            Numeric(rot.wn, "rad/s", alternatives={"ω_n = K/J": rot.K / rot.J}),
            hint="The same form as the mass-spring-damper, with J, B, K for m, b, k."),
        Exercise(
            "zeta",
            "What is its damping ratio $\\zeta$?",
            Numeric(rot.zeta, "", alternatives={"ζ = B/(2KJ)": rot.B / (2 * rot.K * rot.J),
                                                "ζ = B/√(KJ) (the 2 missing)":
                                                    rot.B / math.sqrt(rot.K * rot.J)}),
            hint="ζ = B/(2√(KJ))."),
        Exercise(
            "inertia",
            "A small mass $m = 0.5$ kg sits at $r = 0.2$ m from an axis on a light rod. What is "
            "its moment of inertia about the axis?",
            Numeric(point.linearize().J, "kg·m²", alternatives={
                "J = m·r": point.m * point.L, "J = m·r²/2 (a disk, not a point mass)":
                    point.m * point.L**2 / 2}),
            hint="For a point mass, J = m r²."),
        Exercise(
            "tf",
            "Write $\\Theta(s)/T(s)$, from the applied torque to the angle, in terms of `J`, "
            "`B`, `K` and `s`.",
            Symbolic(rot.tf_symbolic(), rot.symbols(), alternatives={
                "Ω/T, the angular velocity instead of the angle": rot.tf_symbolic("omega")}),
            hint="Newton for rotation: J s² Θ = T - B s Θ - K Θ."),
        Exercise(
            "units_B",
            "What is the SI unit of the rotational damping coefficient $B$?",
            Choice(units["B"], options, {
                units["B"]: "Torque per angular velocity: N·m per rad/s.",
                units["K"]: f"That is the unit of the torsional stiffness K ({units['K']}).",
                b_unit: "That is the translational damping b of the mass-spring-damper; a "
                        "torsional element never gets a linear unit.",
                units["J"]: "That is the moment of inertia J."}),
            hint="B relates a torque to an angular velocity."),
        *new_systems.flexible_shaft(),
    ])


def pendulum_linearization() -> ExerciseSet:
    """Notebook 06: the pendulum and its linear model."""
    p = Pendulum(m=0.5, L=1.0)                      # the notebook's pendulum
    shorter = Pendulum(m=0.5, L=0.6)                # the period asked of another length
    heavier = dataclasses.replace(p, m=2 * p.m)
    ratio = heavier.linearize().wn / p.linearize().wn
    swing = math.radians(60)
    longer = p.period(swing) > p.small_angle_period
    limit = p.linear_validity_limit(0.01)
    m, L, B, g = p.symbols().values()
    s = sympy.Symbol("s")
    mass_options = ["It doubles", "It grows by a factor √2", "It stays the same",
                    "It drops by a factor √2"]
    mass_factor = {mass_options[0]: 2, mass_options[1]: math.sqrt(2), mass_options[2]: 1,
                   mass_options[3]: 1 / math.sqrt(2)}
    mass_answer = min(mass_factor, key=lambda o: abs(mass_factor[o] - ratio))
    return ExerciseSet("06-pendulum-linearization", "Self-check: the pendulum", [
        Exercise(
            "period",
            f"A pendulum has length $L = {shorter.L:g}$ m (with $g = {shorter.g:g}$ m/s²). What "
            "is the period of its small oscillations?",
            Numeric(shorter.small_angle_period, "s", alternatives={
                "T = 2π√(g/L)": 2 * math.pi * math.sqrt(shorter.g / shorter.L),
                "T = √(L/g) (that is 1/ω_n)": math.sqrt(shorter.L / shorter.g)}),
            hint="ω_n = √(g/L) and T = 2π/ω_n."),
        Exercise(
            "validity",
            "The exact period grows with the amplitude $\\theta_0$, to second order as "
            "$T \\approx T_0 (1 + \\theta_0^2/16)$ with $\\theta_0$ in radians. Up to what "
            "amplitude, in degrees, does the small-angle period $T_0$ stay within 1 % of the "
            "exact period? (The key is the exact period's limit; the series' answer is within "
            "the tolerance.)",
            Numeric(Q(limit, "rad"), "°", rtol=0.02, alternatives={
                "θ₀ = 16 × 0.01 rad (the square root missing)": math.degrees(16 * 0.01)}),
            hint="With the series, solve θ₀²/16 = 0.01, then convert radians to degrees."),
        Exercise(
            "tf",
            "Write the linearized transfer function $\\Theta(s)/T(s)$ of the pendulum with "
            "pivot damping in terms of `m`, `L`, `B`, `g` and `s`.",
            Symbolic(p.derive().result, p.symbols(), alternatives={
                "the model with inertia m·L instead of m·L²": 1 / (m * L * s**2 + B * s
                                                                   + m * g * L)}),
            hint="sin θ ≈ θ turns the gravity torque m g L sin θ into m g L θ."),
        Exercise(
            "mass",
            "The bob's mass is doubled. What happens to $\\omega_n$ of the linear model?",
            Choice(mass_answer, mass_options, {
                mass_options[2]: "ω_n = √(g/L): m multiplies both the inertia m L² and the "
                                 "gravity torque m g L, and cancels.",
                mass_options[0]: "ω_n is a square root of a ratio; and the mass cancels in it.",
                mass_options[1]: "That would be ω_n ∝ √m; but m appears in both m L² and m g L.",
                mass_options[3]: "That would be ω_n ∝ 1/√m, as for a mass on a spring; here "
                                 "gravity's torque grows with m too."}),
            hint="Write ω_n² = (m g L)/(m L²)."),
        Exercise(
            "large_swing",
            "Released from 60°, does the pendulum swing with a longer or a shorter period than "
            "the small-angle period?",
            Choice("longer" if longer else "shorter", ["longer", "shorter", "the same"], {
                "longer": f"Longer: {p.period(swing):.3f} s against {p.small_angle_period:.3f} s, "
                          "since sin θ < θ weakens the restoring torque.",
                "shorter": "sin θ < θ: the restoring torque is weaker than the linear model "
                           "says, so the swing is slower.",
                "the same": "Only the linear model has a period independent of the amplitude."}),
            hint="Compare sin θ with θ."),
        *new_systems.spring_pendulum(),
    ])


def gears_and_levers() -> ExerciseSet:
    """Notebook 07: gear trains and levers."""
    pair = GearTrain.from_teeth((20, 60))
    train = GearTrain.from_ratios(3, 4)
    J_load = 0.72                                       # [kg·m²]
    lever = Lever(l_in=0.8, l_out=0.15)                 # the notebook's: 0.6 m, 0.2 m
    load = 240.0                                        # [N]
    reduction = GearTrain.from_ratios(10)
    seen = reduction.reflect_to_input(1.0)              # load inertia as seen, per kg·m²
    factors = {"10 times smaller": 0.1, "100 times smaller": 0.01, "10 times larger": 10.0,
               "100 times larger": 100.0}
    answer = min(factors, key=lambda o: abs(math.log(factors[o] / seen)))
    # Θ_m/T_m of the motor shaft: the rotational model with the load reflected.  The power of N
    # in the reflection is read off the gear train model (J_load/N^power).
    power = round(-math.log(pair.reflect_to_input(1.0)) / math.log(pair.N))
    free = RotationalSystem(J=1.0, B=0.0, K=0.0)            # an inertia alone: Θ/T = 1/(J s²)
    J, B, K = free.symbols().values()
    J_m, J_L, N = sympy.symbols("J_m J_L N", positive=True)
    gear_symbols = {"J_m": J_m, "J_L": J_L, "N": N}

    def reflected_tf(p):
        return free.tf_symbolic().subs({J: J_m + J_L / N**p, B: 0, K: 0})

    return ExerciseSet("07-gears-and-levers", "Self-check: gears and levers", [
        Exercise(
            "speed",
            "A 20-tooth gear on a motor shaft turning at 300 rad/s drives a 60-tooth gear. How "
            "fast does the driven shaft turn?",
            Numeric(pair.output_speed(300.0), "rad/s", alternatives={
                "ω₂ = N·ω₁": 300.0 * pair.N}),
            hint="N = N₂/N₁; the big gear turns slower."),
        Exercise(
            "reflected",
            f"A two-stage train has ratios 3 and 4. A load of inertia {J_load:g} kg·m² sits on "
            "the output shaft. What inertia does the motor feel?",
            Numeric(train.reflect_to_input(J_load), "kg·m²", alternatives={
                "J_reflected = J/N": J_load / train.N,
                "J_reflected = J·N²": J_load * train.N**2,
                "J_reflected = J/(3² + 4²) (the stages' squares added)": J_load / (3**2 + 4**2)}),
            hint="The overall ratio is the product of the stage ratios; inertia reflects by N²."),
        Exercise(
            "lever",
            f"A lever has effort arm $l_{{in}} = {lever.l_in:g}$ m and load arm "
            f"$l_{{out}} = {lever.l_out:g}$ m. What effort lifts a load of {load:g} N?",
            Numeric(load / lever.mechanical_advantage, "N", alternatives={
                "F_in = F_out·l_in/l_out (the arms swapped)": lever.output_force(load),
                "F_in = F_out (no mechanical advantage)": load}),
            hint="Moments balance about the fulcrum: F_in·l_in = F_out·l_out; here F_out is "
                 "given."),
        Exercise(
            "tf",
            "A motor of rotor inertia `J_m` drives a load of inertia `J_L` through ideal gears "
            "of ratio `N` (no friction, no spring). Write the transfer function "
            "$\\Theta_m(s)/T_m(s)$ from the motor torque to the motor angle in terms of `J_m`, "
            "`J_L`, `N` and `s`.",
            Symbolic(reflected_tf(power), gear_symbols, alternatives={
                "the load inertia not reflected (J_m + J_L)": reflected_tf(0),
                "the load reflected by 1/N instead of 1/N²": reflected_tf(1),
                "the load multiplied by N² instead of divided": reflected_tf(-2)}),
            hint="Reflect J_L to the motor shaft, then Θ/T = 1/(J s²)."),
        Exercise(
            "reduction",
            "A motor drives a load through a 10:1 gear reduction. Compared with driving it "
            "directly, how does the load's inertia appear to the motor?",
            Choice(answer, list(factors), {
                "100 times smaller": "J_reflected = J_load/N² with N = 10.",
                "10 times smaller": "Inertia reflects by N², not N.",
                "10 times larger": "A reduction makes the load look lighter, and by N².",
                "100 times larger": "That is the motor's inertia seen from the load side, J·N²."}),
            hint="J_reflected = J_load/N²."),
        *new_systems.geared_spring_load(),
    ])
