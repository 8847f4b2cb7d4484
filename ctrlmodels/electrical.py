"""Electrical systems: impedances, RC, RL and series RLC circuits, ideal op-amp stages.

Symbols follow the chapter: ``R`` [Ω], ``L`` [H], ``C`` [F]; signals are
voltages ``v_...`` [V] and the loop current ``i`` [A].
"""

from __future__ import annotations

import dataclasses
import functools
from typing import ClassVar

import numpy as np
import sympy

from ._deferred import control
from ._params import Model, check_value, param
from .derivation import (
    Derivation,
    Laws,
    Signal,
    Step,
    laplace_signal,
    monic_coefficients,
    parameter_symbols,
    s,
    time_signal,
)
from .lumped import FirstOrder, LinearResponses, LumpedModel, SecondOrder

# --------------------------------------------------------------------------- impedances


@dataclasses.dataclass(frozen=True)
class Impedance:
    """An s-domain impedance Z(s) = V(s)/I(s) [Ω], numeric or symbolic.

    ``a + b`` is the series combination, ``a | b`` the parallel one.

    Examples
    --------
    >>> Z = Impedance.resistor(100) + Impedance.capacitor(1e-6)
    >>> complex(Z(1000j))
    (100-1000j)
    """

    expr: sympy.Expr

    @classmethod
    def resistor(cls, R) -> Impedance:
        """Z = R, for a resistance R [Ω] > 0."""
        return cls(_element_value("R", R, "ohm"))

    @classmethod
    def inductor(cls, L) -> Impedance:
        """Z = sL, for an inductance L [H] > 0."""
        return cls(s * _element_value("L", L, "henry"))

    @classmethod
    def capacitor(cls, C) -> Impedance:
        """Z = 1/(sC), for a capacitance C [F] > 0."""
        return cls(1 / (s * _element_value("C", C, "farad")))

    def __add__(self, other: Impedance) -> Impedance:
        return Impedance(sympy.cancel(self.expr + other.expr))

    def __or__(self, other: Impedance) -> Impedance:
        return Impedance(sympy.cancel(self.expr * other.expr / (self.expr + other.expr)))

    def __call__(self, s_value: complex) -> complex:
        """Z evaluated at the complex frequency ``s_value`` [rad/s]."""
        return complex(self.expr.subs(s, s_value))

    def tf(self) -> control.TransferFunction:
        """Z(s) as a python-control transfer function from current [A] to voltage [V]."""
        return _numeric_tf(self.expr, "i", "v", "Z")

    def _repr_latex_(self) -> str:
        return f"$Z(s) = {sympy.latex(self.expr)}$"


def _element_value(name, value, unit):
    return value if isinstance(value, sympy.Basic) else sympy.Float(check_value(name, value, unit))


def _numeric_tf(expr, input, output, name) -> control.TransferFunction:
    if expr.free_symbols - {s}:
        raise TypeError(f"{name} has symbolic parameters {expr.free_symbols - {s}}; "
                        "give numbers to get a numeric transfer function")
    num, den = monic_coefficients(expr)
    return control.tf([float(c) for c in num], [float(c) for c in den],
                      inputs=input, outputs=output, name=name)


# --------------------------------------------------------------------------- passive circuits

_V = "V"


@dataclasses.dataclass(frozen=True, kw_only=True, slots=True)
class RCCircuit(FirstOrder, LumpedModel):
    """Series RC circuit driven by a voltage source.

    The default output is the capacitor voltage ``v_C``; ``v_R`` and the loop
    current ``i`` are available: ``tf("i")``.

    Parameters
    ----------
    R : float
        Resistance [Ω], > 0.
    C : float
        Capacitance [F], > 0.

    Examples
    --------
    >>> rc = RCCircuit(R=10e3, C=0.1e-6)
    >>> round(rc.tau * 1e3, 6)   # ms
    1.0
    """

    R: float = param("ohm")
    C: float = param("farad")

    default_input: ClassVar[str] = "v_in"
    default_output: ClassVar[str] = "v_C"
    title: ClassVar[str] = "Series RC circuit"

    @classmethod
    @functools.cache
    def laws(cls) -> Laws:
        """Element laws v_R = R i (Ohm) and i = C dv_C/dt; KVL around the loop,
        v_in = v_R + v_C.  State v_C; input v_in."""
        R, C = parameter_symbols(cls).values()
        v_in, v_R, v_C, i = (time_signal(n) for n in ("v_in", "v_R", "v_C", "i"))
        return Laws(
            signals=(Signal("v_in", _V, "source voltage"), Signal("v_R", _V, "resistor voltage"),
                     Signal("v_C", _V, "capacitor voltage"), Signal("i", "A", "loop current")),
            element_laws=(sympy.Eq(v_R, R * i), sympy.Eq(i, C * v_C.diff())),
            conservation_laws=(sympy.Eq(v_in, v_R + v_C),),
            conservation_name="Kirchhoff's voltage law around the loop",
            states=("v_C",), inputs=("v_in",))


@dataclasses.dataclass(frozen=True, kw_only=True, slots=True)
class RLCircuit(FirstOrder, LumpedModel):
    """Series RL circuit driven by a voltage source.

    The default output is the resistor voltage ``v_R``; ``v_L`` and the loop
    current ``i`` are available.

    Parameters
    ----------
    R : float
        Resistance [Ω], > 0.
    L : float
        Inductance [H], > 0.

    Examples
    --------
    >>> RLCircuit(R=100, L=0.5).tau
    0.005
    """

    R: float = param("ohm")
    L: float = param("henry")

    default_input: ClassVar[str] = "v_in"
    default_output: ClassVar[str] = "v_R"
    title: ClassVar[str] = "Series RL circuit"

    @classmethod
    @functools.cache
    def laws(cls) -> Laws:
        """Element laws v_R = R i (Ohm) and v_L = L di/dt; KVL around the loop,
        v_in = v_R + v_L.  State i; input v_in."""
        R, L = parameter_symbols(cls).values()
        v_in, v_R, v_L, i = (time_signal(n) for n in ("v_in", "v_R", "v_L", "i"))
        return Laws(
            signals=(Signal("v_in", _V, "source voltage"), Signal("v_R", _V, "resistor voltage"),
                     Signal("v_L", _V, "inductor voltage"), Signal("i", "A", "loop current")),
            element_laws=(sympy.Eq(v_R, R * i), sympy.Eq(v_L, L * i.diff())),
            conservation_laws=(sympy.Eq(v_in, v_R + v_L),),
            conservation_name="Kirchhoff's voltage law around the loop",
            states=("i",), inputs=("v_in",))


@dataclasses.dataclass(frozen=True, kw_only=True, slots=True)
class SeriesRLC(SecondOrder, LumpedModel):
    """Series RLC circuit driven by a voltage source.

    The default output is the capacitor voltage ``v_C``; ``v_R``, ``v_L``,
    the loop current ``i`` and the capacitor charge ``q`` are available.

    Parameters
    ----------
    R : float
        Resistance [Ω], >= 0 (0 gives the undamped circuit).
    L : float
        Inductance [H], > 0.
    C : float
        Capacitance [F], > 0.

    Examples
    --------
    >>> rlc = SeriesRLC(R=100, L=0.1, C=10e-6)
    >>> round(rlc.wn, 3), round(rlc.zeta, 4), rlc.damping
    (1000.0, 0.5, 'underdamped')
    """

    R: float = param("ohm", "nonnegative")
    L: float = param("henry")
    C: float = param("farad")

    default_input: ClassVar[str] = "v_in"
    default_output: ClassVar[str] = "v_C"
    title: ClassVar[str] = "Series RLC circuit"

    @classmethod
    @functools.cache
    def laws(cls) -> Laws:
        """Element laws v_R = R i, v_L = L di/dt, i = C dv_C/dt and q = C v_C; KVL around the
        loop, v_in = v_R + v_L + v_C.  States v_C, i; input v_in."""
        R, L, C = parameter_symbols(cls).values()
        names = ("v_in", "v_R", "v_L", "v_C", "i", "q")
        v_in, v_R, v_L, v_C, i, q = (time_signal(n) for n in names)
        return Laws(
            signals=(Signal("v_in", _V, "source voltage"), Signal("v_R", _V, "resistor voltage"),
                     Signal("v_L", _V, "inductor voltage"), Signal("v_C", _V, "capacitor voltage"),
                     Signal("i", "A", "loop current"), Signal("q", "C", "capacitor charge")),
            element_laws=(sympy.Eq(v_R, R * i), sympy.Eq(v_L, L * i.diff()),
                          sympy.Eq(i, C * v_C.diff()), sympy.Eq(q, C * v_C)),
            conservation_laws=(sympy.Eq(v_in, v_R + v_L + v_C),),
            conservation_name="Kirchhoff's voltage law around the loop",
            states=("v_C", "i"), inputs=("v_in",))

    @classmethod
    def from_wn_zeta(cls, wn: float, zeta: float, L: float) -> SeriesRLC:
        """The circuit with natural frequency wn [rad/s], damping ratio zeta [-], inductance L [H].

        Inverts wn² = 1/(LC) and 2 zeta wn = R/L.
        """
        wn = check_value("wn", wn, "rad/s")
        zeta = check_value("zeta", zeta, "dimensionless", "nonnegative")
        L = check_value("L", L, "henry")
        return cls(R=2 * zeta * wn * L, L=L, C=1 / (wn**2 * L))


@dataclasses.dataclass(frozen=True, kw_only=True, slots=True)
class ParallelRC(FirstOrder, LumpedModel):
    """A current source driving a resistor and a capacitor in parallel.

    V(s)/I_s(s) = R/(RCs + 1): the electrical analog of a tank or a heated body.
    The default output is the node voltage ``v``; the branch currents
    ``i_R`` and ``i_C`` are available.

    Parameters
    ----------
    R : float
        Resistance [Ω], > 0.
    C : float
        Capacitance [F], > 0.

    Examples
    --------
    >>> ParallelRC(R=1e3, C=1e-6).dc_gain()
    1000.0
    """

    R: float = param("ohm")
    C: float = param("farad")

    default_input: ClassVar[str] = "i_s"
    default_output: ClassVar[str] = "v"
    title: ClassVar[str] = "Parallel RC circuit, current driven"

    @classmethod
    @functools.cache
    def laws(cls) -> Laws:
        """Element laws i_R = v/R and i_C = C dv/dt; KCL at the top node, i_s = i_R + i_C.
        State v; input i_s."""
        R, C = parameter_symbols(cls).values()
        i_s, v, i_R, i_C = (time_signal(n) for n in ("i_s", "v", "i_R", "i_C"))
        return Laws(
            signals=(Signal("i_s", "A", "source current"), Signal("v", _V, "node voltage"),
                     Signal("i_R", "A", "resistor current"),
                     Signal("i_C", "A", "capacitor current")),
            element_laws=(sympy.Eq(i_R, v / R), sympy.Eq(i_C, C * v.diff())),
            conservation_laws=(sympy.Eq(i_s, i_R + i_C),),
            conservation_name="Kirchhoff's current law at the top node",
            states=("v",), inputs=("i_s",))


@dataclasses.dataclass(frozen=True, kw_only=True, slots=True)
class ParallelRLC(SecondOrder, LumpedModel):
    """A current source driving R, L and C in parallel.

    Λ(s)/I_s(s) = 1/(C s² + s/R + 1/L), with λ the flux linkage of the
    inductor (dλ/dt = v): the force-current analog of a mass-spring-damper.
    The default output is the node voltage ``v``; the flux linkage
    ``lambda`` and the branch currents ``i_R``, ``i_L``, ``i_C`` are available.

    Parameters
    ----------
    R : float
        Resistance [Ω], > 0; inf leaves the resistor out (an undamped LC tank).
    L : float
        Inductance [H], > 0.
    C : float
        Capacitance [F], > 0.

    Examples
    --------
    >>> round(ParallelRLC(R=50.0, L=0.1, C=10e-6).zeta, 6)
    1.0
    """

    R: float = param("ohm", "positive or open")
    L: float = param("henry")
    C: float = param("farad")

    default_input: ClassVar[str] = "i_s"
    default_output: ClassVar[str] = "v"
    title: ClassVar[str] = "Parallel RLC circuit, current driven"

    @classmethod
    @functools.cache
    def laws(cls) -> Laws:
        """Element laws i_R = v/R, v = L di_L/dt, i_C = C dv/dt and λ = L i_L; KCL at the top
        node, i_s = i_R + i_L + i_C.  States v, i_L; input i_s."""
        R, L, C = parameter_symbols(cls).values()
        names = ("i_s", "v", "i_R", "i_L", "i_C", "lambda")
        i_s, v, i_R, i_L, i_C, flux = (time_signal(n) for n in names)
        return Laws(
            signals=(Signal("i_s", "A", "source current"), Signal("v", _V, "node voltage"),
                     Signal("i_R", "A", "resistor current"), Signal("i_L", "A", "inductor current"),
                     Signal("i_C", "A", "capacitor current"),
                     Signal("lambda", "Wb", "inductor flux linkage")),
            element_laws=(sympy.Eq(i_R, v / R), sympy.Eq(v, L * i_L.diff()),
                          sympy.Eq(i_C, C * v.diff()), sympy.Eq(flux, L * i_L)),
            conservation_laws=(sympy.Eq(i_s, i_R + i_L + i_C),),
            conservation_name="Kirchhoff's current law at the top node",
            states=("v", "i_L"), inputs=("i_s",))


# --------------------------------------------------------------------------- op-amp stages


class _OneInputOneOutput(LinearResponses):
    """``tf``, ``coefficients``, ``dc_gain``, ``poles`` and ``step_response`` with the
    signatures of :class:`~ctrlmodels.lumped.LumpedModel`'s, for a circuit with one input
    and one output; a subclass gives ``_transfer_function()``."""

    __slots__ = ()
    default_input: ClassVar[str] = "v_in"
    default_output: ClassVar[str] = "v_out"

    def _transfer_function(self) -> control.TransferFunction:
        raise NotImplementedError

    def _check_signals(self, output: str | None, input: str | None) -> None:
        for kind, given, only in (("output", output, self.default_output),
                                  ("input", input, self.default_input)):
            if given is not None and given != only:
                raise ValueError(f"{kind} must be {only}, got {given!r}")

    def tf(self, output: str | None = None, input: str | None = None
           ) -> control.TransferFunction:
        """Output over input, V_out(s)/V_in(s) [V/V] (the only signals; None means them).

        Returns
        -------
        control.TransferFunction
            Monic denominator; ``inputs`` and ``outputs`` carry the signal names.
        """
        self._check_signals(output, input)
        G = self._transfer_function()
        num, den = (np.asarray(c, dtype=float) for c in (G.num[0][0], G.den[0][0]))
        return control.tf(num / den[0], den / den[0], inputs=self.default_input,
                          outputs=self.default_output, name=type(self).__name__)

    def coefficients(self, output: str | None = None, input: str | None = None
                     ) -> tuple[np.ndarray, np.ndarray]:
        """Numerator and monic denominator of ``tf()``, highest power first."""
        G = self.tf(output, input)
        return np.asarray(G.num[0][0], dtype=float), np.asarray(G.den[0][0], dtype=float)



@dataclasses.dataclass(frozen=True)
class InvertingStage(_OneInputOneOutput):
    """Ideal inverting op-amp stage.

    With the golden rules (no input current, virtual ground at the inverting
    input) its transfer function is V_out(s)/V_in(s) = -Z_f(s)/Z_in(s).

    The impedances may be numeric or symbolic.  ``tf_symbolic()`` and
    ``derive()`` take either; ``tf()``, ``coefficients()``, ``dc_gain()``,
    ``poles()`` and ``step_response()`` (those of the named op-amp circuits and
    the lumped models) need numbers: each impedance a rational function of s
    with real coefficients, as every network of resistors, inductors and
    capacitors (``+``, ``|``) is.

    Parameters
    ----------
    Z_in : Impedance
        Input impedance, from the source to the inverting input [Ω], not zero.
    Z_f : Impedance
        Feedback impedance, from the output to the inverting input [Ω].

    Raises
    ------
    TypeError
        At construction, if Z_in or Z_f is not an :class:`Impedance`; from the
        numeric methods, if one holds symbols other than s.
    ValueError
        At construction, if Z_in is zero; from the numeric methods, if an
        impedance is not a rational function of s with real coefficients (an
        undefined ``Z(s)``, ``sqrt(s)``, a delay); from ``step_response()``, if
        the stage is improper (its step response holds an impulse).

    Examples
    --------
    >>> stage = InvertingStage(Impedance.resistor(10e3), Impedance.capacitor(1e-6))
    >>> stage.tf().num[0][0], stage.tf().den[0][0]
    (array([-100.]), array([1., 0.]))
    >>> lowpass = InvertingStage(Impedance.resistor(1e3),
    ...                          Impedance.resistor(10e3) | Impedance.capacitor(1e-6))
    >>> round(lowpass.dc_gain(), 9), lowpass.poles().round(6)
    (-10.0, array([-100.]))
    """

    Z_in: Impedance
    Z_f: Impedance

    def __post_init__(self):
        for name in ("Z_in", "Z_f"):
            value = getattr(self, name)
            if not isinstance(value, Impedance):
                raise TypeError(f"{name} must be an Impedance (e.g. Impedance.resistor(10e3), "
                                f"Impedance.capacitor(1e-6), combined with + and |), "
                                f"got {type(value).__name__} {value!r}")
        if sympy.sympify(self.Z_in.expr).is_zero:
            raise ValueError("Z_in must not be zero [Ω] (a short from the source to the "
                             f"virtual ground), got {self.Z_in.expr}")

    def derive(self, title: str = "Ideal inverting op-amp stage") -> Derivation:
        """The derivation from the golden rules and KCL at the inverting input."""
        V_in, V_out, V_minus, I_in, I_f, I_minus = (laplace_signal(n) for n in (
            "v_in", "v_out", "v_minus", "i_in", "i_f", "i_minus"))
        Zi, Zf = sympy.Function("Z_in")(s), sympy.Function("Z_f")(s)
        rules = (sympy.Eq(I_minus, 0), sympy.Eq(V_minus, 0))
        ohm = (sympy.Eq(I_in, (V_in - V_minus) / Zi), sympy.Eq(I_f, (V_minus - V_out) / Zf))
        kcl = (sympy.Eq(I_in, I_f + I_minus),)
        general = sympy.solve(rules + ohm + kcl, [V_out, V_minus, I_in, I_f, I_minus],
                              dict=True)[0][V_out] / V_in
        result = sympy.cancel(general.subs({Zi: self.Z_in.expr, Zf: self.Z_f.expr}))
        steps = (
            Step("Golden rules of the ideal op-amp with negative feedback", rules,
                 "No current enters the inputs; the inverting input sits at the grounded "
                 "non-inverting input's potential."),
            Step("Element laws (generalized Ohm's law)", ohm),
            Step("Kirchhoff's current law at the inverting input", kcl),
            Step("Solve, then insert the impedances",
                 (sympy.Eq(V_out / V_in, general, evaluate=False),
                  sympy.Eq(sympy.Function("Z_in")(s), self.Z_in.expr, evaluate=False),
                  sympy.Eq(sympy.Function("Z_f")(s), self.Z_f.expr, evaluate=False),
                  sympy.Eq(sympy.Function("G")(s), result, evaluate=False))),
        )
        return Derivation(title, steps, result)

    def tf_symbolic(self):
        """-Z_f/Z_in as a sympy expression in s."""
        return sympy.cancel(-self.Z_f.expr / self.Z_in.expr)

    def _transfer_function(self) -> control.TransferFunction:
        for name in ("Z_in", "Z_f"):
            _check_numeric_impedance(name, getattr(self, name).expr)
        return _numeric_tf(self.tf_symbolic(), "v_in", "v_out", "InvertingStage")


def _check_numeric_impedance(name: str, expr) -> None:
    """Raise unless ``expr`` is a rational function of s with real numeric coefficients."""
    expr = sympy.sympify(expr)
    symbols = expr.free_symbols - {s}
    if symbols:
        raise TypeError(f"{name} has symbolic parameters {', '.join(sorted(map(str, symbols)))}; "
                        "give numbers (e.g. Impedance.resistor(10e3)) for tf(), dc_gain(), "
                        "poles() and step_response(), or use tf_symbolic() and derive()")
    num, den = sympy.fraction(sympy.cancel(expr))
    if not (expr.is_rational_function(s)
            and all(c.is_real for part in (num, den) for c in sympy.Poly(part, s).all_coeffs())):
        raise ValueError(f"{name} must be a rational function of s with real coefficients "
                         "(a network of resistors, inductors and capacitors) for a numeric "
                         f"transfer function, got {expr}")


@dataclasses.dataclass(frozen=True, kw_only=True, slots=True)
class _OpAmpCircuit(_OneInputOneOutput, Model):
    """A named inverting stage; subclasses say which impedances it uses."""

    title: ClassVar[str]

    @staticmethod
    def _impedances(p) -> tuple[Impedance, Impedance]:
        raise NotImplementedError

    def stage(self) -> InvertingStage:
        """The general inverting stage with this circuit's numeric impedances."""
        return InvertingStage(*self._impedances(self.values()))

    def _transfer_function(self) -> control.TransferFunction:
        return self.stage().tf()

    def tf_symbolic(self):
        """The transfer function in s and the parameter symbols."""
        return InvertingStage(*self._impedances(parameter_symbols(type(self)))).tf_symbolic()

    def derive(self) -> Derivation:
        """Derivation from the golden rules, with this circuit's impedances."""
        stage = InvertingStage(*self._impedances(parameter_symbols(type(self))))
        return stage.derive(self.title)


@dataclasses.dataclass(frozen=True, kw_only=True, slots=True)
class InvertingAmplifier(_OpAmpCircuit):
    """Inverting amplifier, G(s) = -R_f/R_in.

    Parameters
    ----------
    R_in : float
        Input resistance [Ω], > 0.
    R_f : float
        Feedback resistance [Ω], > 0.

    Examples
    --------
    >>> InvertingAmplifier(R_in=10e3, R_f=47e3).gain
    -4.7
    """

    R_in: float = param("ohm")
    R_f: float = param("ohm")
    title: ClassVar[str] = "Inverting amplifier"

    @staticmethod
    def _impedances(p):
        return Impedance.resistor(p["R_in"]), Impedance.resistor(p["R_f"])

    @property
    def gain(self) -> float:
        """Voltage gain -R_f/R_in [V/V] (negative: the stage inverts)."""
        return self.dc_gain()


@dataclasses.dataclass(frozen=True, kw_only=True, slots=True)
class Integrator(_OpAmpCircuit):
    """Inverting integrator (resistor in, capacitor in feedback), G(s) = -1/(RCs).

    Parameters
    ----------
    R : float
        Input resistance [Ω], > 0.
    C : float
        Feedback capacitance [F], > 0.

    Examples
    --------
    >>> round(Integrator(R=100e3, C=1e-6).Ki, 9)
    10.0
    """

    R: float = param("ohm")
    C: float = param("farad")
    title: ClassVar[str] = "Inverting integrator"

    @staticmethod
    def _impedances(p):
        return Impedance.resistor(p["R"]), Impedance.capacitor(p["C"])

    @property
    def Ki(self) -> float:
        """Integral gain magnitude 1/(RC) [1/s]; the stage output is -Ki ∫ v_in dt."""
        return -float(self.tf().num[0][0][0])


@dataclasses.dataclass(frozen=True, kw_only=True, slots=True)
class Differentiator(_OpAmpCircuit):
    """Inverting differentiator (capacitor in, resistor in feedback), G(s) = -RCs.

    Parameters
    ----------
    R : float
        Feedback resistance [Ω], > 0.
    C : float
        Input capacitance [F], > 0.

    Examples
    --------
    >>> round(Differentiator(R=10e3, C=1e-6).Kd, 9)
    0.01
    """

    R: float = param("ohm")
    C: float = param("farad")
    title: ClassVar[str] = "Inverting differentiator"

    @staticmethod
    def _impedances(p):
        return Impedance.capacitor(p["C"]), Impedance.resistor(p["R"])

    @property
    def Kd(self) -> float:
        """Derivative gain magnitude RC [s]; the stage output is -Kd dv_in/dt."""
        return -float(self.tf().num[0][0][0])


@dataclasses.dataclass(frozen=True, kw_only=True, slots=True)
class FilteredDifferentiator(_OpAmpCircuit):
    """Practical differentiator: R_s in series with C at the input, R in feedback.

    G(s) = -RCs/(R_s C s + 1): a differentiator below 1/(R_s C), a gain -R/R_s above,
    which keeps high-frequency noise bounded.

    Parameters
    ----------
    R : float
        Feedback resistance [Ω], > 0.
    C : float
        Input capacitance [F], > 0.
    R_s : float
        Series input resistance [Ω], > 0.

    Examples
    --------
    >>> d = FilteredDifferentiator(R=10e3, C=1e-6, R_s=100.0)
    >>> round(d.Kd, 9), round(d.tau_f, 9)
    (0.01, 0.0001)
    """

    R: float = param("ohm")
    C: float = param("farad")
    R_s: float = param("ohm")
    title: ClassVar[str] = "Filtered differentiator"

    @staticmethod
    def _impedances(p):
        series_input = Impedance.resistor(p["R_s"]) + Impedance.capacitor(p["C"])
        return series_input, Impedance.resistor(p["R"])

    @property
    def tau_f(self) -> float:
        """Filter time constant R_s·C [s]."""
        return 1 / float(self.tf().den[0][0][1])

    @property
    def Kd(self) -> float:
        """Derivative gain magnitude RC [s] at low frequency."""
        num, den = self.tf().num[0][0], self.tf().den[0][0]
        return -float(num[0] / den[1])


@dataclasses.dataclass(frozen=True, kw_only=True, slots=True)
class ActiveLowPass(_OpAmpCircuit):
    """Active low-pass filter: R_in in, R_f parallel C_f in feedback.

    G(s) = -(R_f/R_in)·1/(tau s + 1) with tau = R_f C_f.

    Parameters
    ----------
    R_in : float
        Input resistance [Ω], > 0.
    R_f : float
        Feedback resistance [Ω], > 0.
    C_f : float
        Feedback capacitance [F], > 0.

    Examples
    --------
    >>> lp = ActiveLowPass(R_in=10e3, R_f=100e3, C_f=10e-9)
    >>> round(lp.dc_gain(), 9), round(lp.tau * 1e3, 9)
    (-10.0, 1.0)
    """

    R_in: float = param("ohm")
    R_f: float = param("ohm")
    C_f: float = param("farad")
    title: ClassVar[str] = "Active low-pass filter"

    @staticmethod
    def _impedances(p):
        feedback = Impedance.resistor(p["R_f"]) | Impedance.capacitor(p["C_f"])
        return Impedance.resistor(p["R_in"]), feedback

    @property
    def tau(self) -> float:
        """Time constant R_f·C_f [s]."""
        return 1 / float(self.tf().den[0][0][1])

    @property
    def cutoff_frequency(self) -> float:
        """Corner frequency 1/tau [rad/s]."""
        return 1 / self.tau


@dataclasses.dataclass(frozen=True, kw_only=True, slots=True)
class OpAmpPID(_OneInputOneOutput, Model):
    """Analog PID controller from op-amp stages, summed by an inverting summer.

    A proportional stage (inverting amplifier), an integrator and a filtered
    differentiator work in parallel on the error; a unity-gain inverting
    summer (equal resistors) adds their outputs and undoes the inversion:

        G(s) = Kp + Ki/s + Kd s/(tau_f s + 1)

    Parameters
    ----------
    R_p_in : float
        Proportional stage input resistance [Ω], > 0.
    R_p_f : float
        Proportional stage feedback resistance [Ω], > 0.
    R_i : float
        Integrator input resistance [Ω], > 0.
    C_i : float
        Integrator feedback capacitance [F], > 0.
    R_d : float
        Differentiator feedback resistance [Ω], > 0.
    C_d : float
        Differentiator input capacitance [F], > 0.
    R_ds : float
        Differentiator series (filter) resistance [Ω], > 0.

    Examples
    --------
    >>> pid = OpAmpPID.from_gains(Kp=2.0, Ki=5.0, Kd=0.1, tau_f=0.001)
    >>> [round(x, 9) for x in (pid.Kp, pid.Ki, pid.Kd, pid.tau_f)]
    [2.0, 5.0, 0.1, 0.001]
    """

    R_p_in: float = param("ohm")
    R_p_f: float = param("ohm")
    R_i: float = param("ohm")
    C_i: float = param("farad")
    R_d: float = param("ohm")
    C_d: float = param("farad")
    R_ds: float = param("ohm")

    default_input: ClassVar[str] = "e"
    default_output: ClassVar[str] = "u"

    @classmethod
    def from_gains(cls, Kp: float, Ki: float, Kd: float, tau_f: float,
                   R: float = 10e3) -> OpAmpPID:
        """Component values for the gains Kp [-], Ki [1/s], Kd [s], filter tau_f [s].

        Input and series resistors are ``R`` [Ω]; the other parts follow.
        """
        Kp, Ki = check_value("Kp", Kp, "dimensionless"), check_value("Ki", Ki, "1/s")
        Kd, tau_f = check_value("Kd", Kd, "s"), check_value("tau_f", tau_f, "s")
        R = check_value("R", R, "ohm")
        C_d = tau_f / R
        return cls(R_p_in=R, R_p_f=Kp * R, R_i=R, C_i=1 / (Ki * R), R_d=Kd / C_d, C_d=C_d, R_ds=R)

    def stages(self) -> dict[str, _OpAmpCircuit]:
        """The three parallel stages, by term name."""
        return {"P": InvertingAmplifier(R_in=self.R_p_in, R_f=self.R_p_f),
                "I": Integrator(R=self.R_i, C=self.C_i),
                "D": FilteredDifferentiator(R=self.R_d, C=self.C_d, R_s=self.R_ds)}

    @property
    def Kp(self) -> float:
        """Proportional gain [-]."""
        return -self.stages()["P"].gain

    @property
    def Ki(self) -> float:
        """Integral gain [1/s]."""
        return self.stages()["I"].Ki

    @property
    def Kd(self) -> float:
        """Derivative gain [s]."""
        return self.stages()["D"].Kd

    @property
    def tau_f(self) -> float:
        """Derivative filter time constant [s]."""
        return self.stages()["D"].tau_f

    def _transfer_function(self) -> control.TransferFunction:
        """Controller U(s)/E(s): minus the sum of the stage outputs."""
        return -sum((stage.tf() for stage in self.stages().values()), start=control.tf(0, 1))
