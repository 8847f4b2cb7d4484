"""Symbolic answers (transfer functions and formulas), checked for equivalence with sympy.

A student's string is read by :func:`parse_answer`, which tokenizes it
first and lets through only numbers, arithmetic, parentheses and the names
the question allows (its symbols, the Laplace variable and a few functions).
Only then is it handed to sympy's ``parse_expr``, with no builtins, so
nothing but arithmetic on sympy objects is ever evaluated.
"""

from __future__ import annotations

import dataclasses
import functools
import io
import keyword
import tokenize
import types
from collections.abc import Mapping

import sympy
from sympy.parsing.sympy_parser import (
    convert_xor,
    implicit_multiplication,
    parse_expr,
    standard_transformations,
)

from ._units import AnswerError
from .feedback import Feedback

MAX_LENGTH = 400            # characters in a typed answer
MAX_EXPONENT = 20           # largest numeric exponent allowed in a typed answer

FUNCTIONS = {"exp": sympy.exp, "sqrt": sympy.sqrt, "sin": sympy.sin, "cos": sympy.cos,
             "tan": sympy.tan, "log": sympy.log, "ln": sympy.log, "pi": sympy.pi}
_OPERATORS = {"+", "-", "*", "/", "**", "(", ")"}
_SPELLING = {"·": "*", "⋅": "*", "×": "*", "÷": "/", "−": "-", "²": "**2", "³": "**3",
             "^": "**", "π": "pi", "\u00a0": " "}
_TRANSFORMATIONS = standard_transformations + (implicit_multiplication, convert_xor)
_GLOBALS = {"__builtins__": {}, "Integer": sympy.Integer, "Float": sympy.Float,
            "Rational": sympy.Rational, "Symbol": sympy.Symbol, "Add": sympy.Add,
            "Mul": sympy.Mul, "Pow": sympy.Pow}


def _split_name(name: str, allowed) -> list[str] | None:
    """``name`` as a product of allowed names (``"RCs"`` -> ``["R", "C", "s"]``), if it is one."""
    if not name:
        return []
    for head in sorted(allowed, key=len, reverse=True):
        if name.startswith(head):
            rest = _split_name(name[len(head):], allowed)
            if rest is not None:
                return [head, *rest]
    return None


def parse_answer(text: str, names: Mapping[str, sympy.Basic]) -> sympy.Expr:
    """The sympy expression a student typed, reading only the given ``names``.

    ``names`` maps each allowed name to its sympy object; the functions in
    :data:`FUNCTIONS` are allowed too.  ``^`` means a power, juxtaposition a
    product (``"R C s"``), and ``"G(s) = ..."`` is read from the last ``=``.

    Raises
    ------
    AnswerError
        For anything else, with a message for the student.
    """
    if len(text) > MAX_LENGTH:
        raise AnswerError(f"That answer is {len(text)} characters long; a transfer function "
                          f"here fits in {MAX_LENGTH}.")
    for glyph, spelling in _SPELLING.items():
        text = text.replace(glyph, spelling)
    text = text.rpartition("=")[2].strip()
    if not text:
        raise AnswerError("The answer is empty: write an expression such as \"1/(s + 1)\".")
    local = {**FUNCTIONS, **names}
    try:
        tokens = list(tokenize.generate_tokens(io.StringIO(text).readline))
    except (tokenize.TokenError, IndentationError, SyntaxError):
        raise AnswerError(f"Could not read {text!r}: are the parentheses balanced?") from None
    for token in tokens:
        kind, string = token.type, token.string
        if kind in (tokenize.NEWLINE, tokenize.NL, tokenize.ENDMARKER):
            continue
        if kind == tokenize.NUMBER:
            if len(string) > 20 or string[-1] in "jJ" or "_" in string or string[:2].lower() \
                    in ("0x", "0o", "0b"):
                raise AnswerError(f"{string!r} is not a plain decimal number.")
            continue
        if kind == tokenize.OP and string in _OPERATORS:
            continue
        if kind == tokenize.NAME and string in local and not keyword.iskeyword(string):
            continue
        if kind == tokenize.NAME:
            parts = _split_name(string, names)
            allowed = ", ".join(sorted(names))
            if parts and len(parts) > 1:
                raise AnswerError(f"{text!r} contains symbols that do not belong: {string}; for "
                                  f"a product write {'*'.join(parts)}. Allowed symbols: "
                                  f"{allowed}.")
            raise AnswerError(f"{text!r} contains symbols that do not belong: {string}. "
                              f"Allowed symbols: {allowed}.")
        raise AnswerError(f"{string!r} cannot appear in an answer: use numbers, the symbols, "
                          "+ - * / ** (or ^) and parentheses.")
    try:
        unevaluated = parse_expr(text, local_dict=dict(local), global_dict=dict(_GLOBALS),
                                 transformations=_TRANSFORMATIONS, evaluate=False)
        _check_powers(unevaluated)
        expr = parse_expr(text, local_dict=dict(local), global_dict=dict(_GLOBALS),
                          transformations=_TRANSFORMATIONS)
    except AnswerError:
        raise
    except Exception:     # SyntaxError, TypeError from sympy on a malformed expression
        raise AnswerError(f"Could not read {text!r} as an expression: check the operators "
                          "and parentheses (write products with *).") from None
    if not isinstance(expr, sympy.Expr):
        raise AnswerError(f"{text!r} is not an expression.")
    return expr


def _check_powers(expr) -> None:
    """Refuse numeric exponents that are large or themselves powers (``9**9**9``)."""
    for node in sympy.preorder_traversal(expr):
        if not isinstance(node, sympy.Pow) or node.exp.free_symbols:
            continue
        exponent = node.exp
        nested = [p for p in sympy.preorder_traversal(exponent)
                  if isinstance(p, sympy.Pow) and p.exp not in (-1, sympy.S.NegativeOne)]
        if nested or abs(float(exponent.doit())) > MAX_EXPONENT:
            raise AnswerError(f"The exponent {exponent} is larger than any this question needs "
                              f"(at most {MAX_EXPONENT}).")


def _short(expr, length: int = 80) -> str:
    """``expr`` as text, cut to ``length`` characters."""
    text = sympy.sstr(expr)
    return text if len(text) <= length else text[:length - 1] + "…"


def _probe(symbols, k: int) -> dict:
    """The ``k``-th point at which :func:`_nonzero_somewhere` evaluates: a distinct
    positive rational for each symbol, the symbols taken in the order of their names."""
    return {x: sympy.Rational(7 + 4 * i + 13 * k, 3 + 5 * i + 2 * k)
            for i, x in enumerate(sorted(symbols, key=lambda x: x.name))}


def _nonzero_somewhere(expr) -> bool:
    """Whether ``expr`` has an exact nonzero rational value at one of two fixed points
    of positive rationals: then it is not 0 for all values of its symbols. False means
    "not shown" (zero there, a pole there, or a value that is not rational), never
    "zero everywhere". Most wrong answers end here, before sympy's ``cancel``, which
    takes 0.1 to 1 s on a transfer function of a few parameters."""
    for k in range(2):
        value = expr.xreplace(_probe(expr.free_symbols, k))
        if value.is_Rational and value != 0:
            return True
    return False


def _lowest_terms(expr):
    """``expr`` over one denominator in lowest terms, as sympy's ``cancel`` gives it; only an
    expression that is not a rational function (a root, an exponential) is then simplified,
    since ``simplify`` took 33 ms a call on the tests' wrong answers where ``cancel`` had
    left nothing to do."""
    cancelled = sympy.cancel(sympy.together(expr))
    return cancelled if cancelled.is_rational_function() else sympy.simplify(cancelled)


def _same(a, b) -> bool:
    """Whether two expressions are equal for all values of their symbols."""
    difference = a - b
    if difference == 0:
        return True
    if difference.has(sympy.oo, -sympy.oo, sympy.zoo, sympy.nan):
        return False        # an infinity (typed inf, 1e999) equals no finite expression
    try:
        if _nonzero_somewhere(difference):
            return False
        cancelled = sympy.cancel(sympy.together(difference))
        if cancelled == 0:
            return True
        if cancelled.is_rational_function():
            return False    # cancelled to lowest terms and not 0: never 0 (simplify is slow)
        return sympy.simplify(difference) == 0
    except Exception:       # sympy gives up on some odd inputs
        return False


@dataclasses.dataclass(frozen=True, init=False)
class Symbolic:
    """A symbolic answer, correct when it equals ``expected`` for all values of the symbols.

    An answer may be a string (read safely by :func:`parse_answer`, with only
    the names in ``symbols``, ``variable`` and a few functions allowed) or a
    sympy expression (its symbols are matched to ``symbols`` by name).  A
    wrong answer is told what differs: a named wrong formula from
    ``alternatives``, the reciprocal, the sign, a constant factor, the
    denominator (poles) or the numerator, symbols that do not belong.

    Parameters
    ----------
    expected : sympy.Expr
        The right expression, in ``symbols`` and ``variable`` [-].
    symbols : dict of str to sympy.Symbol
        The symbols the answer may use, by name (the model's parameter symbols) [-].
    variable : str
        Name of the Laplace variable [-], ``"s"``.
    alternatives : dict of str to sympy.Expr, optional
        Wrong expressions a student is likely to write, by a name that says
        what they are, e.g. ``{"V_R/V_in (the resistor voltage)": ...}`` [-].

    Examples
    --------
    >>> R, C, s = sympy.symbols("R C s", positive=True)
    >>> G = Symbolic(1 / (R * C * s + 1), {"R": R, "C": C})
    >>> bool(G.check("(1/(R*C))/(s + 1/(R*C))")), G.check("R*C*s + 1").message
    (True, 'R*C*s + 1 is the reciprocal of the expected expression: output and input swapped?')
    """

    expected: sympy.Expr
    symbols: Mapping[str, sympy.Symbol]
    variable: str
    alternatives: Mapping[str, sympy.Expr]

    def __init__(self, expected, symbols: Mapping[str, sympy.Symbol], variable: str = "s",
                 alternatives: Mapping[str, sympy.Expr] | None = None):
        if not isinstance(expected, sympy.Expr):
            raise TypeError(f"expected must be a sympy expression, got {expected!r}")
        symbols = dict(symbols)
        if not all(isinstance(v, sympy.Symbol) and v.name == k for k, v in symbols.items()):
            raise TypeError("symbols must map each name to a sympy Symbol of that name")
        names = dict(symbols)
        if variable not in names:
            names[variable] = next((x for x in expected.free_symbols if x.name == variable),
                                   sympy.Symbol(variable))
        unknown = {x.name for x in expected.free_symbols} - set(names)
        if unknown:
            raise ValueError(f"expected uses symbols not in symbols: {', '.join(sorted(unknown))}")
        alternatives = {str(k): sympy.sympify(v) for k, v in dict(alternatives or {}).items()}
        for name, value in (("expected", expected), ("symbols", types.MappingProxyType(names)),
                            ("variable", variable),
                            ("alternatives", types.MappingProxyType(alternatives))):
            object.__setattr__(self, name, value)

    @property
    def key(self) -> sympy.Expr:
        """The expected expression."""
        return self.expected

    @functools.cached_property
    def _expected_fraction(self) -> tuple[sympy.Expr, sympy.Expr]:
        """The expected expression's numerator and denominator, in lowest terms."""
        return sympy.fraction(sympy.cancel(sympy.together(self.expected)))

    @property
    def key_text(self) -> str:
        """The expected expression as text, for an answer key."""
        return sympy.sstr(self.expected)

    @property
    def answer_format(self) -> str:
        """How to give the answer, in markdown."""
        names = ", ".join(f"`{n}`" for n in self.symbols)
        return (f"an expression as a string, e.g. `\"1/(s + 1)\"`, in {names} (products with "
                "`*`, powers with `**` or `^`), or a sympy expression")

    def _read(self, answer) -> sympy.Expr:
        if answer is None or answer is Ellipsis:
            raise AnswerError("No answer given yet: replace None (or ...) by your expression, "
                              "as a string such as \"1/(s + 1)\".")
        if isinstance(answer, str):
            return sympy.nsimplify(parse_answer(answer, self.symbols), rational=True)
        if isinstance(answer, bool):
            raise AnswerError(f"{answer} is a truth value, not an expression.")
        if isinstance(answer, (int, float)):
            return sympy.nsimplify(answer, rational=True)
        if isinstance(answer, sympy.Equality):
            answer = answer.rhs
        if isinstance(answer, sympy.Expr):
            renamed = {x: self.symbols[x.name] for x in answer.free_symbols
                       if isinstance(x, sympy.Symbol) and x.name in self.symbols}
            return sympy.nsimplify(answer.xreplace(renamed), rational=True)
        raise AnswerError(f"Give the answer as a string such as \"1/(s + 1)\" or a sympy "
                          f"expression, not a {type(answer).__name__}.")

    def check(self, answer) -> Feedback:
        """Check ``answer``; never raises.

        Returns
        -------
        Feedback
            Worth 1 point [points].
        """
        try:
            expr = self._read(answer)
        except AnswerError as exc:
            return Feedback.wrong(str(exc))
        except Exception as exc:
            return Feedback.wrong(f"Could not read this answer ({type(exc).__name__}); write it "
                                  "as a string such as \"1/(s + 1)\".")
        try:
            if _same(expr, self.expected):
                return Feedback.right(f"Correct: {_short(expr)} equals the expected "
                                      f"{self.key_text}.")
            typed = _short(answer.strip()) if isinstance(answer, str) else None
            return Feedback.wrong(self.diagnose(expr, typed))
        except Exception as exc:
            return Feedback.wrong(f"Could not compare this answer ({type(exc).__name__}).")

    def diagnose(self, expr: sympy.Expr, shown: str | None = None) -> str:
        """What differs between ``expr`` and the expected expression (``shown`` as typed)."""
        shown = shown or _short(expr)
        s = self.symbols[self.variable]
        extra = sorted(x.name for x in expr.free_symbols if x.name not in self.symbols)
        if extra:
            return (f"{shown} contains symbols that do not belong: {', '.join(extra)}. "
                    f"Use only {', '.join(self.symbols)}.")
        for name, value in self.alternatives.items():
            if _same(expr, value):
                return f"{shown} is {name}: not the expression asked for."
        if expr != 0 and _same(1 / expr, self.expected):
            return (f"{shown} is the reciprocal of the expected expression: output and input "
                    "swapped?")
        if _same(-expr, self.expected):
            return f"{shown} has the wrong sign."
        notes = []
        missing = sorted(x.name for x in self.expected.free_symbols - expr.free_symbols)
        if expr != 0:
            ratio = _lowest_terms(self.expected / expr)
            monomial = not any(isinstance(part, sympy.Add)
                               for part in sympy.preorder_traversal(ratio))
            if monomial and not ratio.has(s):
                return (f"{shown} is missing a factor of {sympy.sstr(ratio)}: the expected "
                        "expression is that times yours.")
        num_a, den_a = sympy.fraction(sympy.cancel(sympy.together(expr)))
        num_e, den_e = self._expected_fraction
        if self.expected.has(s) and not expr.has(s):
            notes.append(f"it does not contain {self.variable}, so it has no dynamics")
        elif not sympy.cancel(den_a / den_e).has(s):
            notes.append("the denominator (poles) is right, but the numerator differs")
        else:
            orders = (sympy.degree(den_a, s), sympy.degree(den_e, s)) \
                if den_a.is_polynomial(s) and den_e.is_polynomial(s) else (None, None)
            if orders[0] is not None and orders[0] != orders[1]:
                notes.append(f"the denominator (poles) differ: yours is of order {orders[0]} "
                             f"in {self.variable}, the expected one of order {orders[1]}")
            else:
                notes.append("the denominator (poles) differ")
        if missing:
            notes.append(f"it lacks {', '.join(missing)}")
        return f"{shown} is not equivalent to the expected expression: " + "; ".join(notes) + "."

    def to_quiz(self) -> dict:
        """One jupyterquiz "many_choice" question: the right expression among likely wrong ones.

        A kernel-free page cannot run sympy, so the reader picks the right
        form; the wrong ones are the alternatives, the reciprocal and the
        negative, each with the feedback the check gives.
        """
        answers = [{"answer": f"${sympy.latex(self.expected)}$", "correct": True,
                    "feedback": "Correct."}]
        shown = [self.expected]
        candidates = list(self.alternatives.values())
        if self.expected != 0:
            candidates.append(1 / self.expected)
        candidates.append(-self.expected)
        for value in candidates:
            if any(_same(value, other) for other in shown):
                continue
            shown.append(value)
            message = self.diagnose(value).replace(_short(value), "This", 1)
            answers.append({"answer": f"${sympy.latex(value)}$", "correct": False,
                            "feedback": message})
        return {"question": "", "type": "many_choice", "answers": answers}


class ElementLaws(Symbolic):
    """A model the student writes as :class:`~ctrlmodels.derivation.Laws`, as a model's
    ``laws()`` returns them; correct when the transfer function derived from them
    (:func:`~ctrlmodels.derivation.transfer_function`) equals ``expected``.

    The derived transfer function is then judged as a :class:`Symbolic` answer, with
    its diagnoses; a transfer function typed as a string or expression is accepted too
    (that is what the kernel-free quiz asks for).

    Parameters
    ----------
    expected, symbols, variable, alternatives
        As for :class:`Symbolic` [-].
    input, output : str
        Names of the signals the transfer function goes from and to, e.g. ``"v_in"``,
        ``"x"`` [-].

    Examples
    --------
    >>> from ctrlmodels.derivation import Laws, Signal, time_signal
    >>> R, C = sympy.symbols("R C", positive=True)
    >>> v_in, v_C, i = (time_signal(n) for n in ("v_in", "v_C", "i"))
    >>> rc = Laws((Signal("v_in", "V", "input"), Signal("v_C", "V", "capacitor voltage"),
    ...            Signal("i", "A", "current")), (sympy.Eq(i, C * v_C.diff()),),
    ...           (sympy.Eq(v_in, R * i + v_C),), "KVL", ("v_C",), ("v_in",))
    >>> check = ElementLaws(1 / (R * C * sympy.Symbol("s") + 1), {"R": R, "C": C}, "v_in", "v_C")
    >>> bool(check.check(rc))
    True
    """

    input: str
    output: str

    def __init__(self, expected, symbols: Mapping[str, sympy.Symbol], input: str, output: str,
                 variable: str = "s", alternatives: Mapping[str, sympy.Expr] | None = None):
        super().__init__(expected, symbols, variable, alternatives)
        object.__setattr__(self, "input", str(input))
        object.__setattr__(self, "output", str(output))

    def __eq__(self, other) -> bool:
        return (isinstance(other, ElementLaws) and super().__eq__(other)
                and (self.input, self.output) == (other.input, other.output))

    __hash__ = None

    @property
    def answer_format(self) -> str:
        return (f"the element and conservation laws as a `Laws(...)` (the form a model's "
                f"`laws()` returns), with input `{self.input}` and output `{self.output}`; "
                "or the transfer function as a string")

    @staticmethod
    def is_blank(answer) -> bool:
        """No answer yet: None, ``...``, or laws with a ``...`` still in them."""
        from ..derivation import Laws
        if answer is None or answer is Ellipsis:
            return True
        return isinstance(answer, Laws) and any(
            law is Ellipsis for law in (*answer.element_laws, *answer.conservation_laws))

    def _read(self, answer) -> sympy.Expr:
        from ..derivation import Laws, transfer_function
        if callable(answer) and not isinstance(answer, sympy.Basic):
            answer = answer()                   # a laws() function, not yet called
        if not isinstance(answer, Laws):
            return super()._read(answer)
        if self.is_blank(answer):
            raise AnswerError("Not finished yet: replace each ... in the laws by an equation, "
                              "sympy.Eq(left side, right side).")
        laws = (*answer.element_laws, *answer.conservation_laws)
        for law in laws:
            if not isinstance(law, sympy.Equality):
                raise AnswerError(f"{_short(law)} is not an equation: write each law as "
                                  "sympy.Eq(left side, right side).")
        names = [sig.name for sig in answer.signals]
        for role, name in (("input", self.input), ("output", self.output)):
            if name not in names:
                raise AnswerError(f"The laws have no signal {name!r}, the {role} asked for; "
                                  f"their signals are {', '.join(names)}.")
        if self.input not in answer.inputs:
            raise AnswerError(f"{self.input!r} must be among the laws' inputs, "
                              f"inputs=({self.input!r},).")
        missing = AnswerError(f"These laws do not fix {self.output} for a given "
                              f"{self.input}: is a law missing (one per element and one "
                              "balance per node or body)?")
        try:
            derived = transfer_function(answer, self.input, self.output)
        except ArithmeticError:
            raise missing from None
        except Exception as exc:
            raise AnswerError(f"Could not solve these laws ({type(exc).__name__}): is every "
                              "signal in them declared in signals, as time_signal(name)?"
                              ) from None
        if derived.atoms(sympy.core.function.AppliedUndef):    # a signal left undetermined
            raise missing
        return super()._read(derived)
