"""The chapter's five self-check questions (notebook 12), with keys from the models."""

from __future__ import annotations

from . import new_systems
from ..analogies import analog_signal, correspondence
from ..electrical import RCCircuit, SeriesRLC
from ..electromechanical import DCMotor
from ..mechanical import MassSpringDamper
from ._build import ELEMENTS, Q
from .choice import Choice
from .exercise import Exercise, ExerciseSet
from .numeric import Numeric


def self_check() -> ExerciseSet:
    """Notebook 12: "Self-Check: Test Your Understanding" at the end of the chapter."""
    rc = RCCircuit(R=10e3, C=0.1e-6)
    msd = MassSpringDamper(m=2.0, b=4.0, k=50.0)
    # The question gives Kt and Ke only; the other parameters (notebook 08's motor) do not
    # enter the back-EMF.
    motor = DCMotor(Ra=1.0, La=0.5e-3, Kt=0.05, Ke=0.05, J=1e-4, B=1e-5)
    omega = 100.0                                               # [rad/s]
    effect = motor.inductance_effect(warn=False)
    fv, _ = correspondence(MassSpringDamper, SeriesRLC, "force-voltage")
    elements = {ELEMENTS[target]: (source, target, reciprocal)
                for source, (target, reciprocal) in fv.parameters.items()}
    spring = next(e for e, (source, _, _) in elements.items() if source == "k")
    source = analog_signal(MassSpringDamper, SeriesRLC, "f", "force-voltage")

    mechanical = {"m": "the mass m", "b": "the damper b", "k": "the spring k"}

    def analog_of(element):
        name, symbol, reciprocal = elements[element]
        return f"{mechanical[name]} ({name} ↔ {'1/' if reciprocal else ''}{symbol})"

    fair = ("The electrical time constant L_a/R_a is much shorter than the motor's time "
            "constant τ_m, so the current settles long before the speed changes")
    la_options = [fair, "Real motors have no armature inductance",
                  "Inductance matters only in AC circuits, and the armature is driven by DC",
                  "Neglecting L_a makes the motor respond faster"]
    tau_e, tau_m = motor.electrical_time_constant, motor.motor_time_constant
    return ExerciseSet("12-self-check", "Self-check: test your understanding", [
        Exercise(
            "tau",
            "An RC circuit has $R = 10$ kΩ and $C = 0.1$ µF. What is the time constant?",
            Numeric(Q(rc.tau, "s"), "ms"),
            hint="τ = RC with R in Ω and C in F gives seconds."),
        Exercise(
            "pole",
            "What is the pole location of the same RC circuit?",
            Numeric(rc.pole, "rad/s", alternatives={
                "p = -RC (the time constant, not its inverse)": -rc.tau}),
            hint="The pole is where τs + 1 = 0."),
        Exercise(
            "wn",
            "A mass-spring-damper has $m = 2$ kg, $k = 50$ N/m, $b = 4$ N·s/m. Calculate "
            "$\\omega_n$.",
            Numeric(msd.wn, "rad/s", alternatives={"ω_n = k/m": msd.k / msd.m,
                                                   "ω_n = √(m/k)": (msd.m / msd.k) ** 0.5}),
            hint="ω_n = √(k/m)."),
        Exercise(
            "zeta",
            "Calculate the damping ratio $\\zeta$ of the same mass-spring-damper.",
            Numeric(msd.zeta, "", alternatives={
                "ζ = b/(2km)": msd.b / (2 * msd.k * msd.m),
                "ζ = b/√(km) (the 2 missing)": msd.b / (msd.k * msd.m) ** 0.5,
                "ζ = b/(2m) (that is ζ·ω_n, the decay rate)": msd.b / (2 * msd.m)}),
            hint="ζ = b/(2√(km))."),
        Exercise(
            "damping",
            "Is it underdamped, critically damped, or overdamped?",
            Choice(msd.damping, ["underdamped", "critically damped", "overdamped"], {
                "underdamped": f"ζ = {msd.zeta:.2g} < 1: the step response overshoots and rings.",
                "critically damped": f"That needs ζ = 1, i.e. b = 2√(km) = "
                                     f"{2 * (msd.k * msd.m) ** 0.5:g} N·s/m.",
                "overdamped": f"That needs ζ > 1, i.e. b > 2√(km) = "
                              f"{2 * (msd.k * msd.m) ** 0.5:g} N·s/m."}),
            hint="Compare ζ with 1."),
        Exercise(
            "back_emf",
            "A motor has $K_t = 0.05$ N·m/A and $K_e = 0.05$ V·s/rad. If the motor runs at "
            "100 rad/s, what back-EMF is generated?",
            Numeric(motor.back_emf(omega), "V", alternatives={
                "e_b = K_e/ω": motor.Ke / omega,
                "e_b = K_e × speed in rpm": motor.Ke * Q(omega, "rad/s").to("rpm").magnitude}),
            hint="e_b = K_e ω."),
        Exercise(
            "spring_analog",
            "In the force-voltage analogy, what electrical component is analogous to a "
            "mechanical spring?",
            Choice(spring, ["resistor", "inductor", "capacitor", "voltage source"], {
                spring: "k ↔ 1/C: both store potential energy, ½ k x² and ½ q²/C "
                        "(x ↔ q).",
                **{e: f"The {e} is the analog of {analog_of(e)}, not of the spring."
                   for e in elements if e != spring},
                "voltage source": f"The voltage source ({source}) is the analog of the applied "
                                  "force."}),
            hint="Which element stores energy like a stretched spring?"),
        Exercise(
            "neglect_La",
            "Why do we often neglect armature inductance when modeling DC motors?",
            Choice(fair if effect.fair else la_options[3], la_options, {
                fair: f"For notebook 08's motor τ_e = L_a/R_a = {tau_e * 1e3:.2g} ms against "
                      f"τ_m = {tau_m * 1e3:.3g} ms: the speed responses with and without L_a "
                      f"differ by {100 * effect.step_error:.1f} % of the final speed.",
                la_options[1]: f"Every winding has inductance (this motor: L_a = "
                               f"{motor.La * 1e3:g} mH); it is neglected because its effect is "
                               "small, not because it is absent.",
                la_options[2]: "The armature current changes whenever the voltage or the load "
                               "changes, and L_a/R_a sets how fast it can follow.",
                la_options[3]: "Dropping L_a removes the fast electrical pole; it simplifies the "
                               "model, and is fair only while that pole is much faster than the "
                               "motor's own, at 1/τ_m."}),
            hint="Compare L_a/R_a with the motor's time constant τ_m = J R_a/(R_a B + K_t K_e), "
                 "not with the rotor's J/B: the back-EMF makes the motor much faster than J/B."),
        *new_systems.rc_ladder(),
    ])
