"""Exercise sets of DC motors, the modeling procedure, fluid and thermal systems and analogies.

Every key is computed by a ctrlmodels model; the wrong formulas offered as
alternatives are evaluated on the same parameter values.
"""

from __future__ import annotations

import math

import sympy

from . import new_systems
from ..analogies import analog, analog_signal, correspondence
from ..electrical import ParallelRC, ParallelRLC, SeriesRLC
from ..derivation import Laws, Signal, time_signal, transfer_function
from ..electromechanical import DCMotor, FieldControlledMotor, MotorDrivenMass
from ..fluid import LiquidTank, TurbulentTank
from ..mechanical import MassSpringDamper
from ..thermal import ThermalMass
from ._build import ELEMENTS, ORDINALS, Q, collected, order
from .choice import Choice
from .exercise import Exercise, ExerciseSet
from .numeric import Numeric
from .symbolic import ElementLaws, Symbolic


def dc_motors() -> ExerciseSet:
    """Notebook 08: the armature- and field-controlled DC motor."""
    motor = DCMotor(Ra=2.0, La=1e-3, Kt=0.05, Ke=0.05, J=1e-4, B=1e-5)
    rpm = 2000.0
    omega = Q(rpm, "rpm").to("rad/s").magnitude
    v_a = 12.0                                                  # [V]
    # stall torque: the load torque that holds the rotor still at v_a (steady state is linear)
    free, loaded = (motor.steady_state(v_a, tau_L)["omega"] for tau_L in (0.0, 1.0))
    stall = free / (free - loaded)
    simple = motor.simplified()
    Ke = simple.symbols()["Ke"]
    field = FieldControlledMotor(Rf=50.0, Lf=2.5, Kf=0.01, J=motor.J, B=motor.B)
    field_order = ORDINALS[order(field.tf())]
    return ExerciseSet("08-dc-motors", "Self-check: DC motors", [
        Exercise(
            "back_emf",
            f"A motor with $K_e = {motor.Ke:g}$ V·s/rad runs at {rpm:g} rpm. What back-EMF does "
            "it generate?",
            Numeric(motor.back_emf(omega), "V", alternatives={
                "e_b = K_e × speed in rpm": motor.Ke * rpm,
                "e_b = K_e × speed in rev/s": motor.Ke * rpm / 60}),
            hint="K_e is per rad/s: 1 rpm = 2π/60 rad/s."),
        Exercise(
            "stall_torque",
            f"The motor has $R_a = {motor.Ra:g}$ Ω and $K_t = {motor.Kt:g}$ N·m/A. What torque "
            f"does it produce at {v_a:g} V when the rotor is held still?",
            Numeric(stall, "N·m", alternatives={
                "τ = K_t·v_a (R_a forgotten)": motor.Kt * v_a,
                "τ = v_a/(R_a K_t)": v_a / (motor.Ra * motor.Kt)}),
            hint="At rest there is no back-EMF, so i_a = v_a/R_a."),
        Exercise(
            "motor_time_constant",
            f"With also $J = {motor.J:g}$ kg·m², $B = {motor.B:g}$ N·m·s/rad and $K_e = "
            f"{motor.Ke:g}$ V·s/rad, what is the motor time constant (the chapter's $\\tau_m$) "
            "of the simplified (L_a neglected) model?",
            Numeric(Q(motor.motor_time_constant, "s"), "ms", alternatives={
                "τ = J/B (the rotor alone, without back-EMF)":
                    Q(motor.mechanical_time_constant, "s").to("ms").magnitude,
                "τ = L_a/R_a (the electrical time constant)":
                    Q(motor.electrical_time_constant, "s").to("ms").magnitude}),
            hint="τ_m = J R_a/(R_a B + K_t K_e)."),
        Exercise(
            "tf",
            "Neglecting $L_a$, write the speed transfer function $\\Omega(s)/V_a(s)$ in terms of "
            "`Ra`, `Kt`, `Ke`, `J`, `B` and `s`.",
            Symbolic(simple.tf_symbolic(), simple.symbols(), alternatives={
                "the model without back-EMF (K_e = 0)": simple.tf_symbolic().subs(Ke, 0),
                "Θ/V_a, the angle instead of the speed": simple.tf_symbolic("theta")}),
            hint="V_a = R_a I_a + K_e Ω and (J s + B) Ω = K_t I_a."),
        Exercise(
            "field_order",
            "What is the order of the field-controlled motor's speed transfer function "
            "$\\Omega(s)/V_f(s)$?",
            Choice(field_order, ["first", "second", "third"], {
                "second": "One pole from the field circuit (L_f s + R_f), one from the rotor "
                          "(J s + B).",
                "first": "The field inductance L_f adds a pole to the rotor's: unlike the "
                         "armature's L_a, it is rarely negligible.",
                "third": "That is the position Θ/V_f = Ω/(s V_f), which adds an integrator."}),
            hint="Count the energy stores between v_f and ω."),
        *new_systems.geared_motor(),
    ])


def voice_coil_symbols() -> dict[str, sympy.Symbol]:
    """The voice-coil actuator's parameters: R [Ω], L [H], K_f [N/A = V·s/m], m [kg],
    k [N/m]."""
    return {x.name: x for x in sympy.symbols("R L K_f m k", positive=True)}


#: A student's laws of the voice coil, as the notebook's cell starts them (the worked
#: solution fills in the ...).
VOICE_COIL_CODE = """\
R, L, K_f, m, k = sympy.symbols("R L K_f m k", positive=True)
v_in, i, x, v = (time_signal(n) for n in ("v_in", "i", "x", "v"))
coil = Laws(
    signals=(Signal("v_in", "V", "coil voltage"), Signal("i", "A", "coil current"),
             Signal("x", "m", "cone position"), Signal("v", "m/s", "cone velocity")),
    element_laws=(sympy.Eq(v, x.diff()),),
    conservation_laws=({kvl},
                       {newton}),
    conservation_name="KVL around the coil; Newton's second law for the cone",
    states=("i", "x", "v"), inputs=("v_in",))"""
VOICE_COIL_LAWS = {"kvl": "sympy.Eq(v_in, R * i + L * i.diff() + K_f * v)",
                   "newton": "sympy.Eq(m * v.diff(), K_f * i - k * x)"}


def voice_coil_laws(back_emf: bool = True) -> Laws:
    """A voice-coil actuator: a coil (R, L) in a magnet's field drives a cone of mass m on a
    suspension spring k; force K_f·i on the cone, back-EMF K_f·v in the coil (without
    ``back_emf``: the back-EMF forgotten, the common slip)."""
    R, L, K_f, m, k = voice_coil_symbols().values()
    names = ("v_in", "i", "x", "v", "e_b", "f_c", "f_k")
    v_in, i, x, v, e_b, f_c, f_k = (time_signal(n) for n in names)
    return Laws(
        signals=(Signal("v_in", "V", "coil voltage"), Signal("i", "A", "coil current"),
                 Signal("x", "m", "cone position"), Signal("v", "m/s", "cone velocity"),
                 Signal("e_b", "V", "back-EMF"), Signal("f_c", "N", "coil force"),
                 Signal("f_k", "N", "spring force")),
        element_laws=(sympy.Eq(e_b, K_f * v if back_emf else 0), sympy.Eq(f_c, K_f * i),
                      sympy.Eq(f_k, k * x), sympy.Eq(v, x.diff())),
        conservation_laws=(sympy.Eq(v_in, R * i + L * i.diff() + e_b),
                           sympy.Eq(m * v.diff(), f_c - f_k)),
        conservation_name="KVL around the coil; Newton's second law for the cone",
        states=("i", "x", "v"), inputs=("v_in",))


def modeling_procedure() -> ExerciseSet:
    """Notebook 09: the eight steps, on a motor driving a mass through gears; then a voice
    coil, a system the notebook does not model."""
    # the notebook's plant with a heavier carriage (5 kg, not 2) and a 4:1 gear (not 10:1, and
    # none of the ratios its table shows), so that J_eq and the speed are the student's to find
    plant = MotorDrivenMass(Ra=1.0, La=0.5e-3, Kt=0.05, Ke=0.05, J_m=1e-4, B_m=1e-5, N=4.0,
                            r=0.02, m=5.0, b=5.0)
    reflected = plant.reflected_motor()
    v_a = 12.0                                                  # [V]
    speed = plant.dc_gain("v") * v_a
    simple = reflected.simplified()
    r, N = plant.symbols()["r"], plant.symbols()["N"]
    symbols = {**simple.symbols(), "r": r, "N": N}
    # the notebook finds X/V_a's order; the exercise asks the carriage speed's
    speed_order = ORDINALS[order(plant.tf("v"))]
    position_order = ORDINALS[order(plant.tf())]
    laws = plant.laws().conservation_name
    coil_symbols = voice_coil_symbols()
    coil_x = transfer_function(voice_coil_laws(), "v_in", "x")
    coil_no_emf = transfer_function(voice_coil_laws(back_emf=False), "v_in", "x")
    coil_v = transfer_function(voice_coil_laws(), "v_in", "v")
    L_coil = coil_symbols["L"]
    coil_fast = sympy.cancel(coil_x.subs(L_coil, 0))
    filled = VOICE_COIL_CODE.format(**VOICE_COIL_LAWS)
    law_options = ["Kirchhoff's current law at the motor terminals only", laws,
                   "Newton's law for the mass only", "Conservation of energy in the gears only"]
    return ExerciseSet("09-modeling-procedure", "Self-check: the modeling procedure", [
        Exercise(
            "J_eq",
            f"A motor of rotor inertia $J_m = {plant.J_m:g}$ kg·m² drives a rack-and-pinion "
            f"(pinion radius $r = {plant.r:g}$ m) through a gear with $N = {plant.N:g}$. The rack "
            f"carries a mass $m = {plant.m:g}$ kg. What is the total inertia at the motor shaft?",
            Numeric(reflected.J, "kg·m²", alternatives={
                "J = J_m + m r² (the gear forgotten)": plant.J_m + plant.m * plant.r**2,
                "J = J_m + m r²/N (N instead of N²)": plant.J_m + plant.m * plant.r**2 / plant.N,
                "J = m r²/N² (the rotor forgotten)": plant.m * plant.r**2 / plant.N**2}),
            hint="The pinion sees the mass as m r²; the gear reflects it by 1/N²."),
        Exercise(
            "speed",
            f"With $R_a = {plant.Ra:g}$ Ω, $K_t = {plant.Kt:g}$ N·m/A, $K_e = {plant.Ke:g}$ "
            f"V·s/rad, rotor damping $B_m = "
            f"{plant.B_m:g}$ N·m·s/rad and mass damping $b = {plant.b:g}$ N·s/m, how fast does "
            f"the mass move in steady state at {v_a:g} V?",
            Numeric(Q(speed, "m/s"), "mm/s", alternatives={
                "v = r·ω (the gear forgotten)":
                    Q(plant.dc_gain("omega") * v_a * plant.r, "m/s").to("mm/s").magnitude}),
            hint="Reflect b to the motor shaft (b r²/N²), find ω from K_m, then v = r ω/N."),
        Exercise(
            "order",
            "What is the order of the carriage's speed $V(s)/V_a(s)$ (not its position) with "
            "the armature inductance kept?",
            Choice(speed_order, ["first", "second", "third", "fourth"], {
                speed_order: "The armature current and the motor speed each store energy; the "
                             "carriage's speed is the motor speed times r/N, no new state.",
                position_order: "That is X(s)/V_a(s): the integration from speed to position "
                                "adds a pole that the speed does not have.",
                "first": "That is the model with L_a neglected; with L_a the current is a "
                         "state too.",
                "fourth": "The gear and the rack are rigid: they add no energy store."}),
            hint="Count the energy stores that the speed depends on."),
        Exercise(
            "laws",
            "Which conservation laws does Step 3 need for the motor-driven mass?",
            Choice(laws, law_options, {
                laws: "The armature loop needs KVL; the rotor and the mass each need Newton's "
                      "law.",
                law_options[0]: "The armature is one loop: KVL, not KCL, and the mechanics "
                                "need Newton's laws.",
                law_options[2]: "The rotor has inertia too, and the armature circuit its own "
                                "law.",
                law_options[3]: "Ideal gears conserve power, but that is a constitutive "
                                "relation (Step 4)."}),
            hint="One law per energy domain and body."),
        Exercise(
            "tf",
            "Neglecting $L_a$ and writing `J`, `B` for the inertia and damping reflected to the "
            "motor shaft, give $X(s)/V_a(s)$ in terms of `Ra`, `Kt`, `Ke`, `J`, `B`, `r`, `N` and "
            "`s`.",
            Symbolic(r / N * simple.tf_symbolic("theta"), symbols, alternatives={
                "the mass's speed, not its position": r / N * simple.tf_symbolic("omega"),
                "the gear ratio upside down (N/r)": N / r * simple.tf_symbolic("theta")}),
            hint="x = (r/N)·θ, and Θ/V_a = (Ω/V_a)/s."),
        Exercise(
            "coil_laws",
            "A new system, modeled in code: a *voice-coil actuator* (a loudspeaker's motor). "
            "A coil of resistance `R` and inductance `L` sits in a magnet's field; the current "
            "$i$ pushes the cone of mass `m` with the force $K_f i$, a suspension spring `k` "
            "pulls it back, and the moving coil induces the back-EMF $K_f v$. Write the laws "
            "(steps 3 and 4) as a `Laws(...)`, the form `plant.laws()` has, with input `v_in` "
            "and output `x`: the check derives $X(s)/V_{in}(s)$ from them (steps 6 and 7) and "
            "compares it with the key.",
            ElementLaws(coil_x, coil_symbols, "v_in", "x", alternatives={
                "the model without the back-EMF": coil_no_emf,
                "V/V_in, the cone's velocity instead of its position": coil_v}),
            hint="One balance per energy domain: Kirchhoff's voltage law around the coil's "
                 "loop, and Newton's second law for the cone. The prompt's element laws give "
                 "each term; `K_f` couples the two, once as a force and once as a voltage.",
            solution=(
                "One balance per energy domain: KVL around the coil and Newton for the cone; "
                "the element laws $e_b = K_f v$, $f = K_f i$, $f_k = k x$ and $v = dx/dt$ go "
                "straight into them:\n\n```python\n" + filled + "\n```\n\n"
                "The three states are $i$ (the coil's magnetic energy), $x$ (the spring's) and "
                "$v$ (the cone's kinetic energy), and the derivation gives\n\n"
                f"$$\\frac{{X(s)}}{{V_{{in}}(s)}} = {sympy.latex(collected(coil_x))}$$\n\n"
                "Without the back-EMF term the $K_f^2 s$ damping vanishes: the coil's "
                "electrical damping is the only damping this cone has.")),
        Exercise(
            "coil_fast",
            "Step 8 for the voice coil: neglect the coil's inductance (`L` = 0). Give "
            "$X(s)/V_{in}(s)$ in terms of `R`, `K_f`, `m`, `k` and `s`.",
            Symbolic(coil_fast, {n: x for n, x in coil_symbols.items() if n != "L"},
                     alternatives={"the model without the back-EMF":
                                   sympy.cancel(coil_no_emf.subs(L_coil, 0))}),
            hint="With L = 0 the KVL gives $i = (v_{in} - K_f v)/R$: the back-EMF acts as a "
                 "damper of strength $K_f^2/R$.",
            solution=(
                "With $L = 0$ the current follows the voltage at once, "
                "$I = (V_{in} - K_f s X)/R$. Newton for the cone, "
                "$m s^2 X = K_f I - k X$, then reads "
                "$(m s^2 + (K_f^2/R) s + k) X = (K_f/R) V_{in}$:\n\n"
                f"$$\\frac{{X(s)}}{{V_{{in}}(s)}} = {sympy.latex(collected(coil_fast))}$$\n\n"
                "a mass-spring-damper (notebook 04) with $b = K_f^2/R$, driven by the force "
                "$K_f v_{in}/R$: the order drops from three to two, as $L_a$ did for the "
                "motor.")),
    ])


def fluid_thermal() -> ExerciseSet:
    """Notebook 10: tanks and heated bodies."""
    tank = LiquidTank(A=2.5, R=480.0)                         # the notebook's: 1.5 m², 200 s/m²
    turbulent = TurbulentTank(A=1.5, k_v=5e-3)
    h0 = 0.64                                                   # [m]
    linear = turbulent.linearize(h0=h0)
    body = ThermalMass(C_th=180.0, R_th=4.0, T_amb=Q(25, "degC"))   # the notebook's: 2.5 K/W
    heater = 6.0                                                # [W]
    rise = body.dc_gain() * heater
    c, _ = correspondence(LiquidTank, ParallelRC, "potential-voltage")
    area_element = ELEMENTS[c.parameters["A"][0]]
    outlet_element = ELEMENTS[c.parameters["R"][0]]
    source = analog_signal(LiquidTank, ParallelRC, "q_in", "potential-voltage")
    options = ["capacitor", "resistor", "inductor", "voltage source"]
    return ExerciseSet("10-fluid-thermal", "Self-check: fluid and thermal systems", [
        Exercise(
            "tank_tau",
            f"A tank of area $A = {tank.A:g}$ m² drains through a laminar outlet of resistance "
            f"$R = {tank.R:g}$ s/m². What is its time constant, in minutes?",
            Numeric(Q(tank.tau, "s"), "min", alternatives={
                "τ = R/A": Q(tank.R / tank.A, "s").to("min").magnitude,
                "τ = A/R": Q(tank.A / tank.R, "s").to("min").magnitude}),
            hint="τ = A R, in seconds; then 60 s = 1 min."),
        Exercise(
            "linear_R",
            f"A tank drains through a turbulent outlet, $q_{{out}} = k_v\\sqrt{{h}}$ with $k_v = "
            f"{turbulent.k_v:g}$ m^2.5/s. What is the outlet resistance of the linear model "
            f"about the level $h_0 = {h0:g}$ m?",
            Numeric(linear.R, "s/m²", alternatives={
                "R = h₀/q₀ = √h₀/k_v (the secant, not the slope)": math.sqrt(h0)
                / turbulent.k_v}),
            hint="R = dh/dq_out at h₀."),
        Exercise(
            "steady_temperature",
            f"A heat spreader has $C_{{th}} = {body.C_th:g}$ J/K and $R_{{th}} = {body.R_th:g}$ "
            f"K/W to still air at {body.celsius(0.0):g} °C. A {heater:g} W heater runs until the "
            "temperature settles. At what temperature?",
            Numeric(body.celsius(rise), "°C", alternatives={
                "T = R_th·q (the rise alone, ambient forgotten)": rise,
                "T = q/R_th + T_amb": heater / body.R_th + body.celsius(0.0)}),
            hint="In steady state all the heat leaves through R_th: ΔT = R_th q."),
        Exercise(
            "tank_tf",
            "Write $H(s)/Q_{in}(s)$ of the laminar tank in terms of `A`, `R` and `s`.",
            Symbolic(tank.tf_symbolic(), tank.symbols(), alternatives={
                "Q_out/Q_in, the outflow instead of the level": tank.tf_symbolic("q_out")}),
            hint="A s H = Q_in - H/R."),
        Exercise(
            "tank_analog",
            "With the level as a voltage and flows as currents, which electrical element is the "
            "analog of the tank (its area $A$)?",
            Choice(area_element, options, {
                area_element: "The tank stores liquid as a capacitor stores charge: A dh/dt = q "
                              "like C dv/dt = i.",
                outlet_element: "The resistor is the analog of the outlet: h = R q_out like "
                                "v = R i.",
                "inductor": "The inductor's analog is a long pipe's inertance: the liquid's "
                            "momentum, not its volume.",
                "voltage source": f"The inflow drives the tank, so the source is a current "
                                  f"source ({source})."}),
            hint="Which element stores the flow variable's integral?"),
        *new_systems.two_tanks(),
    ])


def analogous_systems() -> ExerciseSet:
    """Notebook 11: force-voltage and force-current analogies."""
    msd = MassSpringDamper(m=0.5, b=2.0, k=200.0)       # the notebook's: 2 kg, 4 N·s/m, 50 N/m
    series = analog(msd, SeriesRLC, "force-voltage")
    parallel = analog(msd, ParallelRLC, "force-current")
    fc, _ = correspondence(MassSpringDamper, ParallelRLC, "force-current")
    mass_element = ELEMENTS[fc.parameters["m"][0]]
    spring_element = ELEMENTS[fc.parameters["k"][0]]
    damper_element = ELEMENTS[fc.parameters["b"][0]]
    charge = analog_signal(MassSpringDamper, SeriesRLC, "x", "force-voltage")
    rlc = SeriesRLC(R=1.0, L=1.0, C=1.0)
    return ExerciseSet("11-analogous-systems", "Self-check: analogous systems", [
        Exercise(
            "fv_capacitance",
            "In the force-voltage analogy, what capacitance represents a spring of "
            f"$k = {msd.k:g}$ N/m?",
            Numeric(Q(series.C, "F"), "mF", alternatives={
                "C = k": Q(msd.k, "F").to("mF").magnitude}),
            hint="The spring maps to 1/C."),
        Exercise(
            "fc_resistance",
            f"In the force-current analogy, what resistance represents a damper of $b = "
            f"{msd.b:g}$ N·s/m?",
            Numeric(Q(parallel.R, "ohm"), "Ω", alternatives={
                "R = b (the force-voltage mapping)": msd.b}),
            hint="Under force-current the damper is a conductance 1/R."),
        Exercise(
            "fc_mass",
            "In the force-current (mobility) analogy, which electrical element is the analog "
            "of a mass?",
            Choice(mass_element, ["resistor", "capacitor", "inductor"], {
                mass_element: "Both store energy in the square of the across variable: "
                              "½ m v² and ½ C v².",
                spring_element: "The inductor is the analog of the spring (k ↔ 1/L) here; "
                                "m ↔ L is the force-voltage analogy.",
                damper_element: "The resistor, as a conductance 1/R, is the analog of the "
                                "damper."}),
            hint="Velocity maps to voltage."),
        Exercise(
            "charge_tf",
            f"The force-voltage analogy maps the position $x$ to the charge ${charge}$. Write "
            "$Q(s)/V_{in}(s)$ of the series RLC circuit in terms of `R`, `L`, `C` and `s`.",
            Symbolic(rlc.tf_symbolic(charge), rlc.symbols(), alternatives={
                "V_C/V_in, the capacitor voltage instead of the charge": rlc.tf_symbolic()}),
            hint="The analog of X/F = 1/(m s² + b s + k)."),
        Exercise(
            "same_wn",
            f"What is the natural frequency of the force-voltage analog of a mass-spring-damper "
            f"with $m = {msd.m:g}$ kg, $b = {msd.b:g}$ N·s/m and $k = {msd.k:g}$ N/m?",
            Numeric(series.wn, "rad/s", alternatives={
                "ω_n = 1/√(LC) with C = k (instead of 1/k)": 1 / math.sqrt(msd.m * msd.k)}),
            hint="An analog has the same transfer function, so the same ω_n."),
        *new_systems.maxwell_mass(),
    ])

