"""Symbolic derivations: from element laws and conservation laws to models.

A lumped model states its physics once, as :class:`Laws`: the element laws
and the conservation law written in the time domain with sympy.  Everything
else is computed from them:

* :func:`transfer_function` takes the Laplace transform (zero initial
  conditions) and solves for output/input;
* :func:`state_space` solves for the derivatives of the chosen states;
* :class:`Derivation` shows those steps, rendered as LaTeX in a notebook.

Numeric models (``tf()``, ``ss()``) substitute parameter values into these
results through cached, lambdified functions, so no formula is typed twice.

The solved symbolic results are also kept on disk across processes when the environment
variable ``CTRLMODELS_DERIVATION_CACHE`` names a folder (the test run sets it, so
its workers, notebook kernels and subprocesses solve each model once): see
:func:`stored`.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import os
import pickle
import tempfile
from pathlib import Path

import numpy as np
import sympy

from ._private import private_folder

t = sympy.Symbol("t", nonnegative=True)
s = sympy.Symbol("s")

_GREEK_CAPITALS = {"omega": "Omega", "theta": "Theta", "tau": "T", "phi": "Phi",
                   "lambda": "Lambda"}


def laplace_name(name: str) -> str:
    """Name of a signal's transform: ``v_C`` -> ``V_C``, ``omega`` -> ``Omega``."""
    head, sep, tail = name.partition("_")
    head = _GREEK_CAPITALS.get(head, head[:1].upper() + head[1:])
    return head + sep + tail


def time_signal(name: str):
    """The signal ``name(t)`` as a sympy function of time."""
    return sympy.Function(name)(t)


def laplace_signal(name: str):
    """The transform ``Name(s)`` of the signal ``name``."""
    return sympy.Function(laplace_name(name))(s)


CACHE_VARIABLE = "CTRLMODELS_DERIVATION_CACHE"


@functools.cache
def _source() -> bytes:
    """This module's source, part of every stored result's key (read once, when first used)."""
    return Path(__file__).read_bytes()


def _canonical(value) -> str:
    """A text that determines ``value``: sympy's srepr (symbols with their assumptions),
    dataclasses and tuples field by field, anything else its repr."""
    if isinstance(value, sympy.Basic):
        return sympy.srepr(value)
    if dataclasses.is_dataclass(value):
        return type(value).__qualname__ + _canonical(
            tuple(getattr(value, f.name) for f in dataclasses.fields(value)))
    if isinstance(value, tuple | list):
        return "(" + ", ".join(_canonical(v) for v in value) + ")"
    return repr(value)


def _cache_folder() -> Path | None:
    """The folder $CTRLMODELS_DERIVATION_CACHE names (see :func:`private_folder`)."""
    return private_folder(CACHE_VARIABLE)


def stored(function):
    """Keep the results of the pure sympy ``function`` in the folder named by
    $CTRLMODELS_DERIVATION_CACHE, one pickle per call, keyed by this module's source,
    sympy's version, the function and its arguments (see :func:`_canonical`); without
    that variable, just call it."""
    @functools.wraps(function)
    def from_store(*args):
        folder = _cache_folder()
        if folder is None:
            return function(*args)
        key = hashlib.sha256(b"\0".join([_source(), sympy.__version__.encode(),
                                          function.__qualname__.encode(),
                                          _canonical(args).encode()])).hexdigest()
        path = folder / f"{key}.pickle"
        try:
            with open(path, "rb") as file:
                return pickle.load(file)
        except FileNotFoundError:
            pass
        result = function(*args)
        with tempfile.NamedTemporaryFile(dir=folder, delete=False) as file:
            try:
                pickle.dump(result, file)
            except OSError:              # a full disk costs the store, not the result
                os.unlink(file.name)
                return result
        os.replace(file.name, path)      # whole or not at all, even with writers in parallel
        return result
    return from_store


@functools.cache
def parameter_symbols(model_class) -> dict[str, sympy.Symbol]:
    """Name -> sympy symbol of each parameter; the symbol's name is the field name."""
    assumptions = {"positive": {"positive": True}, "nonnegative": {"nonnegative": True},
                   "real": {"real": True}, "positive or open": {"positive": True}}
    return {name: sympy.Symbol(name, **assumptions[meta["rule"]])
            for name, meta in model_class.parameters().items()}


@dataclasses.dataclass(frozen=True)
class Signal:
    """A signal of a model: name (sympy-ready), unit and a short description."""

    name: str
    unit: str
    description: str


@dataclasses.dataclass(frozen=True)
class Laws:
    """The physics of a linear lumped model, written once, in the time domain.

    ``element_laws`` and ``conservation_laws`` are sympy equations between
    the signals ``time_signal(name)``; ``states`` are the signals whose
    derivatives appear (energy storage), ``inputs`` the signals set from
    outside.
    """

    signals: tuple[Signal, ...]
    element_laws: tuple[sympy.Eq, ...]
    conservation_laws: tuple[sympy.Eq, ...]
    conservation_name: str
    states: tuple[str, ...]
    inputs: tuple[str, ...]

    def signal(self, name: str) -> Signal:
        for sig in self.signals:
            if sig.name == name:
                return sig
        allowed = ", ".join(sig.name for sig in self.signals)
        raise ValueError(f"unknown signal {name!r}; this model has: {allowed}")

    @property
    def equations(self) -> tuple[sympy.Eq, ...]:
        return self.element_laws + self.conservation_laws


def laplace(eq, laws: Laws):
    """Laplace transform of an equation with zero initial conditions (d/dt -> s)."""
    transforms = {time_signal(sig.name): laplace_signal(sig.name) for sig in laws.signals}
    eq = eq.replace(lambda e: isinstance(e, sympy.Derivative),
                    lambda d: s ** d.derivative_count * transforms[d.expr])
    return eq.subs(transforms)


def solve_ratio(equations, unknowns, numerator, denominator):
    """Solve linear ``equations`` for ``unknowns`` and return numerator/denominator."""
    solution = sympy.solve(list(equations), list(unknowns), dict=True)
    if len(solution) != 1:
        raise ArithmeticError("the laws do not determine the output uniquely")
    ratio = solution[0].get(numerator, numerator) / solution[0].get(denominator, denominator)
    return sympy.cancel(sympy.together(ratio))


@functools.cache
@stored
def transfer_function(laws: Laws, input: str, output: str):
    """Output(s)/Input(s) solved from the laws, other inputs set to zero."""
    laws.signal(input), laws.signal(output)
    others = {laplace_signal(name): 0 for name in laws.inputs if name != input}
    equations = [laplace(eq, laws).subs(others) for eq in laws.equations]
    unknowns = [laplace_signal(sig.name) for sig in laws.signals
                if sig.name not in laws.inputs]
    return solve_ratio(equations, unknowns, laplace_signal(output), laplace_signal(input))


def _rates_of_states_only(laws: Laws) -> list:
    """The laws with every derivative of a non-state signal y rewritten through the
    law ``y = f(states)`` that defines it (rigid couplings such as v = r·ω/N)."""
    states = {time_signal(x) for x in laws.states}
    definitions = {eq.lhs: eq.rhs for eq in laws.equations
                   if eq.lhs.func.__class__ is sympy.core.function.UndefinedFunction
                   and eq.lhs not in states and not eq.rhs.has(sympy.Derivative)}
    equations = list(laws.equations)
    for _ in range(3):
        equations = [eq.replace(
            lambda e: isinstance(e, sympy.Derivative) and e.expr not in states
            and e.expr in definitions,
            lambda d: definitions[d.expr].diff(t, d.derivative_count)) for eq in equations]
    return equations


@functools.cache
@stored
def state_space(laws: Laws, outputs: tuple[str, ...]):
    """Matrices (A, B, C, D) of the laws, states and inputs in the laws' order."""
    plain = {time_signal(sig.name): sympy.Symbol(sig.name) for sig in laws.signals}
    rates = {time_signal(x): sympy.Symbol(f"d{x}") for x in laws.states}
    def rate(d):
        if d.derivative_count != 1 or d.expr not in rates:
            raise ArithmeticError(f"cannot write {d} with first derivatives of the states "
                                  f"{', '.join(laws.states)}")
        return rates[d.expr]

    equations = [eq.replace(lambda e: isinstance(e, sympy.Derivative), rate).subs(plain)
                 for eq in _rates_of_states_only(laws)]
    algebraic = [sympy.Symbol(sig.name) for sig in laws.signals
                 if sig.name not in laws.states + laws.inputs]
    solution = sympy.solve(equations, list(rates.values()) + algebraic, dict=True)
    if len(solution) != 1:
        raise ArithmeticError("the laws do not determine the state derivatives uniquely")
    solution = solution[0]
    x = sympy.Matrix([sympy.Symbol(n) for n in laws.states])
    u = sympy.Matrix([sympy.Symbol(n) for n in laws.inputs])
    f = sympy.Matrix([solution[r] for r in rates.values()])
    y = sympy.Matrix([solution.get(sympy.Symbol(n), sympy.Symbol(n)) for n in outputs])
    return f.jacobian(x), f.jacobian(u), y.jacobian(x), y.jacobian(u)


def monic_coefficients(expr, variable=s, reduce=sympy.cancel):
    """Numerator and denominator coefficients of a rational ``expr``, denominator monic,
    each a rational function of the parameters put in lowest terms by ``reduce``
    (sympy's ``cancel``; ``simplify`` gives equal ones in 2.5 times as long:
    ``benchmarks/bench_derivation.py``)."""
    num, den = sympy.fraction(sympy.cancel(expr))
    num, den = sympy.Poly(num, variable), sympy.Poly(den, variable)
    lead = den.LC()
    return ([reduce(c / lead) for c in num.all_coeffs()],
            [reduce(c / lead) for c in den.all_coeffs()])


@stored
def _monic_transfer_function(laws: Laws, input: str, output: str):
    """``monic_coefficients`` of the laws' transfer function (stored: it divides and
    cancels each coefficient)."""
    return monic_coefficients(transfer_function(laws, input, output))


@functools.cache
def coefficient_function(model_class, input: str, output: str):
    """A fast function of the parameter values returning monic (num, den) arrays."""
    names = list(model_class.parameters())
    num, den = _monic_transfer_function(model_class.laws(), input, output)
    fn = sympy.lambdify([parameter_symbols(model_class)[n] for n in names],
                        [num, den], modules="numpy")
    def coefficients(values):
        num, den = (np.array(c, dtype=float) for c in fn(*(values[n] for n in names)))
        while len(num) > 1 and len(den) > 1 and num[-1] == 0 and den[-1] == 0:
            num, den = num[:-1], den[:-1]          # a factor s left by a zero parameter
        return num, den
    return coefficients


@functools.cache
def matrix_function(model_class, outputs: tuple[str, ...]):
    """A fast function of the parameter values returning (A, B, C, D) arrays."""
    names = list(model_class.parameters())
    matrices = state_space(model_class.laws(), outputs)
    fn = sympy.lambdify([parameter_symbols(model_class)[n] for n in names],
                        list(matrices), modules="numpy")
    return lambda values: tuple(np.atleast_2d(np.array(m, dtype=float))
                                for m in fn(*(values[n] for n in names)))


@dataclasses.dataclass(frozen=True)
class Step:
    """One step of a derivation: a title and the equations it produces."""

    title: str
    equations: tuple
    note: str = ""


@dataclasses.dataclass(frozen=True)
class Derivation:
    """A derivation in steps, ending in ``result`` = G(s); renders as LaTeX."""

    title: str
    steps: tuple[Step, ...]
    result: sympy.Expr

    def __repr__(self) -> str:
        return f"<Derivation: {self.title}, {len(self.steps)} steps, G(s) = {self.result}>"

    def _repr_markdown_(self) -> str:
        parts = [f"**{self.title}**"]
        for number, step in enumerate(self.steps, start=1):
            parts.append(f"*Step {number}. {step.title}.*" + (f" {step.note}" if step.note else ""))
            lines = r" \\ ".join(_latex_equation(eq) for eq in step.equations)
            parts.append(f"$$\\begin{{aligned}} {lines} \\end{{aligned}}$$")
        return "\n\n".join(parts)

    def __str__(self) -> str:
        lines = [self.title]
        for number, step in enumerate(self.steps, start=1):
            lines.append(f"{number}. {step.title}")
            lines += ["   " + (" = ".join(map(sympy.sstr, eq)) if isinstance(eq, tuple)
                             else sympy.sstr(eq)) for eq in step.equations]
        return "\n".join(lines)


def equations(*eqs):
    r"""Equations as one aligned LaTeX block, for a notebook to show.

    Parameters
    ----------
    *eqs : sympy.Equality or tuple
        The equations, each ``lhs = rhs`` (a tuple ``(a, b, c)`` is the chain
        a = b = c); aligned at their first "=".

    Returns
    -------
    IPython.display.Markdown
        ``$$\begin{aligned} ... \end{aligned}$$``.

    Examples
    --------
    >>> x = sympy.Symbol("x")
    >>> equations(sympy.Eq(x, 2)).data
    '$$\\begin{aligned} x &= 2 \\end{aligned}$$'
    """
    from IPython.display import Markdown

    lines = r" \\ ".join(_latex_equation(eq) for eq in eqs)
    return Markdown(f"$$\\begin{{aligned}} {lines} \\end{{aligned}}$$")


def _latex_equation(eq) -> str:
    if isinstance(eq, tuple):      # a chain a = b = c
        first, *rest = (sympy.latex(x) for x in eq)
        return f"{first} &= " + " = ".join(rest)
    if isinstance(eq, sympy.Equality):
        return f"{sympy.latex(eq.lhs)} &= {sympy.latex(eq.rhs)}"
    return f"& {sympy.latex(eq)}"


def derive_from_laws(title: str, laws: Laws, input: str, output: str) -> Derivation:
    """The standard derivation: element laws, conservation law, Laplace, solve."""
    others = [name for name in laws.inputs if name != input]
    zeroed = {laplace_signal(n): 0 for n in others}
    transformed = tuple(laplace(eq, laws).subs(zeroed) for eq in laws.equations)
    result = transfer_function(laws, input, output)
    ratio = laplace_signal(output) / laplace_signal(input)
    note = ("Other inputs are set to zero: " + ", ".join(f"${sympy.latex(laplace_signal(n))} = 0$"
                                                        for n in others) + ".") if others else ""
    steps = (
        Step("Element laws", laws.element_laws),
        Step(laws.conservation_name, laws.conservation_laws),
        Step("Laplace transform with zero initial conditions", transformed, note),
        Step(f"Solve for the transfer function from {laplace_name(input)}(s) "
             f"to {laplace_name(output)}(s)",
             ((sympy.Function("G")(s), ratio, result),)),
    )
    return Derivation(title, steps, result)
