"""Exercise sets of the electrical section: first-order circuits, the series RLC, op-amps.

Every key is computed by a ctrlmodels model; the wrong formulas offered as
alternatives are evaluated on the same parameter values.
"""

from __future__ import annotations

import math

from . import new_systems
from ..analysis import DAMPING_CLASSES
from ..electrical import (ActiveLowPass, Differentiator, FilteredDifferentiator,
                          InvertingAmplifier, Integrator, RCCircuit, RLCircuit, SeriesRLC)
from ._build import Q
from .choice import Choice
from .exercise import Exercise, ExerciseSet
from .numeric import Numeric
from .symbolic import Symbolic


def first_order_circuits() -> ExerciseSet:
    """Notebook 01: the RC and RL circuits."""
    rc = RCCircuit(R=4.7e3, C=10e-6)
    rl = RLCircuit(R=250.0, L=0.5)                  # the notebook's RL circuit: 100 Ω, 0.1 H
    G = rc.tf()
    low, high = abs(G(0)), abs(G(1j * 1e4 / rc.tau))
    filter_kind = "low-pass" if low > 10 * high else "high-pass" if high > 10 * low else "all-pass"
    return ExerciseSet("01-first-order-circuits", "Self-check: first-order circuits", [
        Exercise(
            "tau",
            "A series RC circuit has $R = 4.7$ kΩ and $C = 10$ µF. What is its time constant "
            "$\\tau$?",
            Numeric(Q(rc.tau, "s"), "ms"),
            hint="τ = RC, with R in Ω and C in F gives seconds."),
        Exercise(
            "cutoff",
            "What is the cutoff frequency $\\omega_c$ of the same RC circuit, in rad/s?",
            Numeric(rc.cutoff_frequency, "rad/s",
                    alternatives={"f_c = 1/(2πRC) (the cutoff in Hz)":
                                  rc.cutoff_frequency / (2 * math.pi)}),
            hint="ω_c = 1/τ."),
        Exercise(
            "tf",
            "Write the transfer function $V_C(s)/V_{in}(s)$ of the series RC circuit (output "
            "across the capacitor) in terms of `R`, `C` and `s`.",
            Symbolic(rc.tf_symbolic(), rc.symbols(),
                     alternatives={"V_R/V_in, the output across the resistor":
                                   rc.tf_symbolic("v_R"),
                                   "I/V_in, the loop current": rc.tf_symbolic("i")}),
            hint="KVL: V_in = R·I + V_C with I = C·s·V_C."),
        Exercise(
            "rl_tau",
            f"A series RL circuit has $R = {rl.R:g}$ Ω and $L = {rl.L:g}$ H. What is its time "
            "constant, in seconds?",
            Numeric(rl.tau, "s", alternatives={"τ = R/L": rl.R / rl.L, "τ = R·L": rl.R * rl.L}),
            hint="The pole is at s = -R/L."),
        Exercise(
            "filter",
            "With the output across the capacitor, what kind of filter is the RC circuit?",
            Choice(filter_kind, ["high-pass", "low-pass", "band-pass", "all-pass"], {
                "low-pass": f"The gain is {low:g} at DC and falls toward 0 far above "
                            f"ω_c = 1/RC: the capacitor voltage cannot follow fast inputs.",
                "high-pass": "That is the output across the resistor, "
                             "V_R/V_in = RCs/(RCs + 1), which blocks DC.",
                "band-pass": "A band-pass response needs two energy stores (an RLC circuit); "
                             "the RC circuit has one.",
                "all-pass": f"The gain depends on frequency: {low:g} at DC, {high:.1g} at "
                            f"10⁴/τ."}),
            hint="Evaluate the gain at s = 0 and for very large s."),
        *new_systems.loaded_rc(),
    ])


def series_rlc() -> ExerciseSet:
    """Notebook 02: the series RLC circuit."""
    rlc = SeriesRLC(R=40.0, L=0.1, C=10e-6)
    R_critical = SeriesRLC.from_wn_zeta(rlc.wn, 1.0, rlc.L).R
    explanations = {
        "underdamped": f"ζ < 1 (R < 2√(L/C) = {R_critical:g} Ω): the step response overshoots "
                       "and rings.",
        "critically damped": f"That needs ζ = 1, i.e. R = 2√(L/C) = {R_critical:g} Ω exactly.",
        "overdamped": f"That needs ζ > 1, i.e. R > 2√(L/C) = {R_critical:g} Ω.",
        "undamped": "That needs R = 0: no element dissipates energy.",
    }
    return ExerciseSet("02-series-rlc", "Self-check: the series RLC circuit", [
        Exercise(
            "wn",
            "A series RLC circuit has $R = 40$ Ω, $L = 0.1$ H and $C = 10$ µF. What is its "
            "natural frequency $\\omega_n$?",
            Numeric(rlc.wn, "rad/s", alternatives={"ω_n = 1/(LC)": 1 / (rlc.L * rlc.C)}),
            hint="Compare the denominator with s² + 2ζω_n s + ω_n²."),
        Exercise(
            "zeta",
            "What is the damping ratio $\\zeta$ of the same circuit?",
            Numeric(rlc.zeta, "", alternatives={
                "ζ = (R/2)·√(L/C)": rlc.R / 2 * math.sqrt(rlc.L / rlc.C),
                "ζ = R/(2L) (that is ζ·ω_n, the decay rate)": rlc.R / (2 * rlc.L)}),
            hint="2ζω_n = R/L."),
        Exercise(
            "damping",
            "How does this circuit respond to a step?",
            Choice(rlc.damping, list(reversed(DAMPING_CLASSES)), explanations),
            hint="Compare ζ with 1."),
        Exercise(
            "R_critical",
            "Keeping $L = 0.1$ H and $C = 10$ µF, which resistance makes the circuit critically "
            "damped?",
            Numeric(Q(R_critical, "ohm"), "Ω", alternatives={
                "R = √(L/C)": math.sqrt(rlc.L / rlc.C), "R = 2√(C/L)": 2 * math.sqrt(
                    rlc.C / rlc.L)}),
            hint="Set ζ = (R/2)√(C/L) = 1."),
        Exercise(
            "tf",
            "Write $V_C(s)/V_{in}(s)$ of the series RLC circuit in terms of `R`, `L`, `C` and "
            "`s`.",
            Symbolic(rlc.tf_symbolic(), rlc.symbols(), alternatives={
                "I/V_in, the loop current": rlc.tf_symbolic("i"),
                "V_R/V_in, the resistor voltage": rlc.tf_symbolic("v_R")}),
            hint="KVL: V_in = (R + sL + 1/(sC))·I and V_C = I/(sC)."),
        *new_systems.lc_with_load(),
    ])


def op_amp_circuits() -> ExerciseSet:
    """Notebook 03: ideal op-amp stages."""
    # the notebook's stages are 10 kΩ/47 kΩ and 10 kΩ/100 kΩ/10 nF: other values here
    amp = InvertingAmplifier(R_in=22e3, R_f=330e3)
    integrator = Integrator(R=100e3, C=1e-6)
    pure = Differentiator(R=10e3, C=1e-6)
    filtered = FilteredDifferentiator(R=10e3, C=1e-6, R_s=100.0)
    lowpass = ActiveLowPass(R_in=15e3, R_f=120e3, C_f=22e-9)
    G = pure.tf()
    growth = abs(G(1j * 1e5)) / abs(G(1j * 1e4))        # gain per decade at high frequency
    noisy = "Its gain grows without bound with frequency, so it amplifies high-frequency noise"
    options = ["It cannot be built with an ideal op-amp",
               "Its output is the integral of the input, not the derivative", noisy,
               "It has a pole at the origin, so it is unstable"]
    return ExerciseSet("03-op-amp-circuits", "Self-check: op-amp circuits", [
        Exercise(
            "amp_gain",
            f"An inverting amplifier has $R_{{in}} = {amp.R_in / 1e3:g}$ kΩ and $R_f = "
            f"{amp.R_f / 1e3:g}$ kΩ. What is its voltage gain $V_{{out}}/V_{{in}}$?",
            Numeric(amp.gain, "V/V", alternatives={
                "G = -R_in/R_f (the resistors swapped)": -amp.R_in / amp.R_f,
                "G = 1 + R_f/R_in (the non-inverting amplifier)": 1 + amp.R_f / amp.R_in}),
            hint="G = -Z_f/Z_in."),
        Exercise(
            "integrator_tf",
            "Write the transfer function $V_{out}(s)/V_{in}(s)$ of the inverting integrator "
            "(resistor `R` in, capacitor `C` in the feedback path) in terms of `R`, `C` and `s`.",
            Symbolic(integrator.tf_symbolic(), integrator.symbols(), alternatives={
                "the differentiator's transfer function": pure.tf_symbolic()}),
            hint="G = -Z_f/Z_in with Z_f = 1/(sC)."),
        Exercise(
            "lowpass_gain",
            f"An active low-pass filter has $R_{{in}} = {lowpass.R_in / 1e3:g}$ kΩ and $R_f = "
            f"{lowpass.R_f / 1e3:g}$ kΩ in parallel with $C_f = {lowpass.C_f * 1e9:g}$ nF. What "
            "is its gain at DC?",
            Numeric(lowpass.dc_gain(), "V/V", alternatives={
                "G = -R_in/R_f (the resistors swapped)": -lowpass.R_in / lowpass.R_f}),
            hint="At DC the capacitor is an open circuit."),
        Exercise(
            "lowpass_cutoff",
            "What is the cutoff frequency of the same filter, in rad/s?",
            Numeric(lowpass.cutoff_frequency, "rad/s", alternatives={
                "ω_c = 1/(R_in C_f)": 1 / (lowpass.R_in * lowpass.C_f),
                "f_c = 1/(2π R_f C_f) (the cutoff in Hz)":
                    lowpass.cutoff_frequency / (2 * math.pi)}),
            hint="τ = R_f C_f: the feedback pair sets the pole."),
        Exercise(
            "differentiator",
            "Why is a pure op-amp differentiator $G(s) = -RCs$ rarely used as it is?",
            Choice(noisy if growth > 1 else options[3], options, {
                noisy: f"|G(jω)| = RCω grows {growth:g}-fold per decade; a resistor in series "
                       f"with C caps it at R/R_s (here {abs(filtered.tf()(1e9j)):.0f}).",
                options[0]: "It can: a capacitor in, a resistor in the feedback path.",
                options[1]: "That is the integrator, -1/(RCs).",
                options[3]: f"G = -RCs has no pole at all (poles: {list(G.poles())}), and a "
                            f"zero at s = {G.zeros()[0].real:g}."}),
            hint="What does |G(jω)| do as ω grows?"),
        *new_systems.pi_stage(),
    ])
