"""The models' physics as JavaScript, printed by sympy from the models' laws.

A microsim's view evaluates in the browser what these functions print: the
state-space matrices and the monic transfer-function coefficients that
:mod:`ctrlmodels.derivation` solves from a model's ``laws()``, as functions of an
object of parameter values in SI units.  No formula is typed a second time in
JavaScript; ``js/lti.js`` turns the matrices into responses.
"""

from __future__ import annotations

import functools

import sympy
from sympy.printing.jscode import jscode

from ..derivation import _monic_transfer_function, parameter_symbols, state_space


def _matrix(m) -> str:
    return "[" + ", ".join("[" + ", ".join(jscode(v) for v in row) + "]"
                           for row in m.tolist()) + "]"


def _function(model_class, body: str) -> str:
    """``({a, b, ...}) => body`` over the model's parameter names."""
    return f"({{{', '.join(model_class.parameters())}}}) => ({body})"


@functools.cache
def state_space_js(model_class, outputs: tuple[str, ...]) -> str:
    """A JavaScript function of the parameters returning ``{A, B, C, D}`` (arrays of
    rows) for the laws' states and inputs and these ``outputs``."""
    A, B, C, D = state_space(model_class.laws(), outputs)
    return _function(model_class, "{" + ", ".join(
        f"{name}: {_matrix(m)}" for name, m in zip("ABCD", (A, B, C, D), strict=True)) + "}")


@functools.cache
def transfer_function_js(model_class, input: str, output: str) -> str:
    """A JavaScript function of the parameters returning ``{num, den}``, the monic
    coefficients of output/input, highest power first."""
    num, den = _monic_transfer_function(model_class.laws(), input, output)
    num, den = (", ".join(map(jscode, c)) for c in (num, den))
    return _function(model_class, f"{{num: [{num}], den: [{den}]}}")


@functools.cache
def critical_value_js(model_class, name: str) -> str:
    """A JavaScript function of the parameters returning the value of parameter
    ``name`` that makes the default transfer function critically damped: the root of
    zeta = a1/(2·sqrt(a0)) = 1 of its monic denominator s² + a1 s + a0."""
    _, den = _monic_transfer_function(model_class.laws(), model_class.default_input,
                                      model_class.default_output)
    if len(den) != 3:
        raise ValueError(f"{model_class.__name__} is not second order: no critical damping")
    symbol = parameter_symbols(model_class)[name]
    _, a1, a0 = den
    roots = sympy.solve(sympy.Eq(a1**2, 4 * a0), symbol)     # zeta = 1, squared
    roots = [r for r in roots if r.is_nonnegative is not False]
    if len(roots) > 1:      # e.g. ±2·sqrt(k·m) with k >= 0: keep the surely nonnegative one
        roots = [r for r in roots if r.is_nonnegative] or roots
    if len(roots) != 1:
        raise ValueError(f"no single critical value of {name} for {model_class.__name__}: "
                         f"{roots}")
    return _function(model_class, jscode(roots[0]))


def constants(name: str, **functions: str) -> str:
    """``const name = {key: function, ...};``, the generated physics a view reads."""
    body = ",\n  ".join(f"{key}: {js}" for key, js in functions.items())
    return f"const {name} = {{\n  {body},\n}};\n"
