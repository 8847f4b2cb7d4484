"""Numeric answers with units, a tolerance and feedback on the usual slips."""

from __future__ import annotations

import dataclasses
import math
import re
import types
from collections.abc import Mapping

from . import _units
from ._units import AnswerError
from .feedback import Feedback

TWO_PI = 2 * math.pi
DEGREES_PER_RADIAN = 180 / math.pi
_DECADES = (1, 2, 3, 6, 9)      # powers of ten a slip plausibly produces


def _fmt(x: float) -> str:
    return f"{x:.4g}"


def _named(name: str) -> tuple[str, str]:
    """An alternative's name "formula (comment)" as ``(formula, " (comment)")``."""
    match = re.fullmatch(r"(.*\S) \(([^()]*)\)", name)
    return (match.group(1), f" ({match.group(2)})") if match else (name, "")


def _given_text(answer, x: float, unit: str) -> str | None:
    """The answer as written, with its value in ``unit``, when it carried its own unit."""
    if isinstance(answer, str):
        text, given = answer.strip(), _units.parse_quantity(answer)[1]
    elif _units.is_quantity(answer):
        text, given = f"{answer!s}", _units.quantity(1.0, answer.units).units
    else:
        return None
    if given is None or given == _units.unit(unit):
        return None
    return f"{text} (= {_fmt(x)} {unit})".replace(" )", ")")


def _angle_slip(too_large: bool, asked_in_degrees: bool, unit: str) -> str:
    """The slip behind an angle off by 180/π (``too_large``) or π/180, worded by the unit
    the answer is asked in (degrees or radians)."""
    if too_large and asked_in_degrees:
        return ("off by a factor 180/π: converted to degrees twice? An angle in radians "
                f"times 180/π is already in degrees, the unit asked ({unit}).")
    if too_large:
        return (f"off by a factor 180/π: that is the angle in degrees, but the answer is "
                f"asked in {unit}.")
    if asked_in_degrees:
        return (f"off by a factor π/180: that is the angle in radians, but the answer is "
                f"asked in {unit}.")
    return ("off by a factor π/180: converted to radians twice? An angle in degrees "
            f"times π/180 is already in radians, the unit asked ({unit}).")


@dataclasses.dataclass(frozen=True, init=False)
class Numeric:
    """A numeric answer in ``unit``, accepted within a relative tolerance.

    An answer may be a plain number (taken to be in ``unit``), a pint quantity
    (converted; hertz and rad/s are told apart by the factor 2π that pint
    ignores) or a string such as ``"1 ms"``, ``"1e-3 s"`` or ``"1000 µs"``.
    A wrong answer gets the most specific diagnosis that fits: a named wrong
    formula from ``alternatives``, a sign error, 2π (rad/s against Hz), 180/π
    (degrees against radians), the reciprocal, a power of ten (with the prefix
    that explains it where the unit has one), or else the size of the miss.

    Parameters
    ----------
    expected : float or pint.Quantity
        The right value, in ``unit`` [unit]; a quantity is converted to ``unit``.
    unit : str
        Unit of the answer as the chapter writes it, e.g. ``"ms"``, ``"rad/s"``,
        ``"N·m/A"``, ``"kg·m²"``, ``"°C"``; ``""`` for a pure number [-].
    rtol : float
        Relative tolerance [-], 0 < rtol < 0.5.
    alternatives : dict of str to float, optional
        Values [unit] of wrong formulas a student is likely to use, by a name
        that says the formula, e.g. ``{"ζ = b/(2km)": 0.02}``.
    atol : float, optional
        Absolute tolerance [unit], >= 0; needed when ``expected`` is 0.

    Examples
    --------
    >>> tau = Numeric(1.0, "ms")
    >>> bool(tau.check("1 ms")), bool(tau.check(0.001)), bool(tau.check("1000 µs"))
    (True, False, True)
    >>> print(tau.check(0.001).message)
    0.001 ms is off by a factor 10^-3 — check your units/prefixes: that is the value in s, \
but the answer is asked in ms.
    """

    expected: float
    unit: str
    rtol: float
    alternatives: Mapping[str, float]
    atol: float

    def __init__(self, expected, unit: str, rtol: float = 0.01,
                 alternatives: Mapping[str, float] | None = None, *, atol: float = 0.0):
        if not isinstance(unit, str):
            raise TypeError(f"unit must be a str such as 'ms', got {unit!r}")
        try:
            target = _units.unit(unit)
        except Exception as exc:
            raise ValueError(f"unit must be a unit pint can read, got {unit!r}") from exc
        value = self._value_in(expected, target, "expected")
        alternatives = {str(name): self._value_in(v, target, f"alternative {name!r}")
                        for name, v in dict(alternatives or {}).items()}
        if isinstance(rtol, bool) or not isinstance(rtol, (int, float)) or not 0 < rtol < 0.5:
            raise ValueError(f"rtol must be > 0 and < 0.5 [-], got {rtol!r}")
        if isinstance(atol, bool) or not isinstance(atol, (int, float)) or not atol >= 0:
            raise ValueError(f"atol must be >= 0 [{unit}], got {atol!r}")
        if value == 0 and atol == 0:
            raise ValueError("an expected value of 0 needs atol > 0: a relative tolerance "
                             "of 0 accepts only an exact 0")
        for name, field_value in (("expected", value), ("unit", unit), ("rtol", float(rtol)),
                                  ("alternatives", types.MappingProxyType(alternatives)),
                                  ("atol", float(atol))):
            object.__setattr__(self, name, field_value)

    @staticmethod
    def _value_in(value, target, what: str) -> float:
        if _units.is_quantity(value):
            value = _units.quantity(value.magnitude, value.units).to(target).magnitude
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                and not hasattr(value, "__float__"):
            raise TypeError(f"{what} must be a real number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"{what} must be finite, got {value!r}")
        return value

    # ------------------------------------------------------------------ the key

    @property
    def key(self) -> float:
        """The expected value [unit]."""
        return self.expected

    @property
    def key_text(self) -> str:
        """The expected value with its unit, for an answer key, e.g. ``'1 ms'``."""
        return f"{_fmt(self.expected)} {self.unit}".strip()

    @property
    def answer_format(self) -> str:
        """How to give the answer, in markdown."""
        if not self.unit:
            return "a number (a pure number, no unit)"
        return (f"a number in {self.unit}, or a quantity with its unit: a pint quantity or a "
                f"string such as `\"2.5 {self.unit}\"`")

    # ------------------------------------------------------------------ checking

    def _near(self, x: float, value: float) -> bool:
        return abs(x - value) <= self.rtol * abs(value) + self.atol

    def check(self, answer) -> Feedback:
        """Check ``answer``; never raises.

        Returns
        -------
        Feedback
            Worth 1 point [points].
        """
        try:
            x, note = self._read(answer)
        except AnswerError as exc:
            return Feedback.wrong(str(exc))
        except Exception as exc:    # an object whose conversions misbehave
            return Feedback.wrong(f"Could not read this answer ({type(exc).__name__}): give a "
                                  f"number in {self.unit or 'plain numbers'}.")
        note = f" {note}" if note else ""
        if self._near(x, self.expected):
            return Feedback.right(f"Correct: {_fmt(x)} {self.unit} is within "
                                  f"{self.rtol * 100:g} % of the expected {self.key_text}."
                                  .replace("  ", " ") + note)
        given = _given_text(answer, x, self.unit)
        return Feedback.wrong(self.diagnose(x, given) + note)

    def _read(self, answer) -> tuple[float, str]:
        """The answer as a float in ``unit``, and a note on how it was read."""
        if isinstance(answer, str):
            magnitude, given = _units.parse_quantity(answer)
            magnitude = _units.real_number(magnitude)
            if given is None:
                return magnitude, ""
            return self._convert(magnitude, given, answer.strip())
        if _units.is_quantity(answer):
            magnitude = _units.real_number(answer.magnitude, "the magnitude")
            try:
                given = _units.quantity(1.0, answer.units).units
            except Exception:
                raise AnswerError(f"Could not read the unit of {answer!s}.") from None
            return self._convert(magnitude, given, f"{answer!s}")
        return _units.real_number(answer), ""

    def _convert(self, magnitude: float, given, shown: str) -> tuple[float, str]:
        ureg = _units.registry()
        target = _units.unit(self.unit)
        q = ureg.Quantity(magnitude, given)
        note = ""
        if _units.has_cycles(given) and _units.has_radian(target):
            q = ureg.Quantity(q.to("Hz").magnitude * TWO_PI, "rad/s")
            note = f"(Read as f = {shown}, so ω = 2π·f = {_fmt(q.to(target).magnitude)} " \
                   f"{self.unit}.)"
        elif _units.has_radian(given) and _units.has_cycles(target):
            q = ureg.Quantity(q.to("rad/s").magnitude / TWO_PI, "Hz")
            note = f"(Read as ω = {shown}, so f = ω/(2π) = {_fmt(q.to(target).magnitude)} " \
                   f"{self.unit}.)"
        if _units.is_kelvin(given) and _units.is_offset(target):
            note = (f"(Read {shown} as an absolute temperature; a rise of 1 K is a rise of "
                    f"1 {self.unit}.)")
        try:
            return _units.real_number(q.to(target).magnitude), note
        except AnswerError:
            raise
        except Exception:   # pint.DimensionalityError, offset-unit errors
            pass
        message = (f"{shown} has the dimension {q.dimensionality}, but this answer is in "
                   f"{self.unit or 'plain numbers'} ({target.dimensionality}).")
        try:
            inverted = (1 / q).to(target).magnitude
        except Exception:
            inverted = None
        if inverted is not None and self._near(inverted, self.expected):
            message += " It is the reciprocal of the expected value: did you invert it?"
        raise AnswerError(message)

    def diagnose(self, x: float, given: str | None = None) -> str:
        """Why ``x`` [unit] is wrong, as specifically as can be told.

        ``given`` is the answer as the student wrote it when it carried its
        own unit (then a power of ten is not blamed on a missing prefix).
        """
        e = self.expected
        shown = given or f"{_fmt(x)} {self.unit}".strip()
        for name, value in self.alternatives.items():
            if self._near(x, value) and not self._near(value, e):
                formula, comment = _named(name)
                return (f"{shown}: that is what {formula} gives{comment}, not the formula "
                        "needed here.")
        if x * e < 0:
            if self._near(-x, e):
                return f"{shown} has the right size but the wrong sign."
            for name, value in self.alternatives.items():
                if self._near(-x, value) and not self._near(value, e):
                    formula, comment = _named(name)
                    return f"{shown} has the wrong sign, and its size is what {formula} " \
                           f"gives{comment}."
            slip = self._slip(-x, given is not None)
            if slip:
                return f"{shown} has the wrong sign, and its size is {slip}"
        else:
            slip = self._slip(x, given is not None)
            if slip:
                return f"{shown} is {slip}"
        if x * e > 0:
            size = ("its magnitude is " if e < 0 else "it is ") + (
                "too large" if abs(x) > abs(e) else "too small")
        else:
            size = "and the sign differs" if x else "it is zero"
        return (f"{shown} is not within {self.rtol * 100:g} % of the expected value "
                f"({size}). Check the formula and the units.")

    def _slip(self, x: float, unit_given: bool = False) -> str | None:
        """A unit or formula slip that turns the expected value into ``x`` (same sign)."""
        e = self.expected
        if x == 0 or e == 0 or x * e < 0:
            return None
        ratio = x / e
        target = _units.unit(self.unit)
        unit = self.unit or "plain numbers"

        def near(factor):
            return abs(ratio / factor - 1) <= self.rtol

        dimension = target.dimensionality
        frequency_like = dimension in ({"[time]": -1}, {"[time]": 1}) \
            or _units.has_radian(target) or _units.has_cycles(target)
        # 180/π means degrees for radians only where the answer is an angle (rad, °):
        # for a pole or a frequency in rad/s it means nothing.
        angle_like = ((_units.has_radian(target) or _units.has_degree(target))
                      and target.dimensionality == {})
        if frequency_like and (near(1 / TWO_PI) or near(TWO_PI)):
            if near(1 / TWO_PI) and _units.has_radian(target):
                return (f"off by a factor 2π: that looks like the frequency in Hz (cycles per "
                        f"second), but the answer is asked in {unit}: ω = 2π·f.")
            if near(TWO_PI) and _units.has_cycles(target):
                return (f"off by a factor 2π: that looks like ω in rad/s, but the answer is "
                        f"asked in {unit}: f = ω/(2π).")
            return "off by a factor 2π: rad/s against Hz, or a period T = 2π/ω?"
        if angle_like and (near(DEGREES_PER_RADIAN) or near(1 / DEGREES_PER_RADIAN)):
            return _angle_slip(near(DEGREES_PER_RADIAN), _units.has_degree(target), unit)
        if abs(x * e - 1) <= self.rtol and not near(1):
            return "the reciprocal of the expected value (1/x): did you invert it?"
        k = round(math.log10(ratio))
        if k != 0 and abs(k) <= 15 and near(10.0 ** k):
            message = f"off by a factor 10^{k} — check your units/prefixes"
            slipped = _units.prefixed_unit(target, k) if self.unit and not unit_given else None
            if slipped is not None:
                return (message + f": that is the value in {_units.pretty(slipped)}, "
                        f"but the answer is asked in {self.unit}.")
            return message + "."
        return None

    # ------------------------------------------------------------------ the quiz

    def _range(self, value: float) -> list[float]:
        low, high = sorted((value - self.rtol * abs(value) - self.atol,
                            value + self.rtol * abs(value) + self.atol))
        return [low, high + 1e-9 * abs(high) + 1e-300]     # jupyterquiz ranges are [low, high)

    def to_quiz(self) -> dict:
        """One jupyterquiz "numeric" question (its ``question`` text left empty).

        The right range comes first, then ranges around each slip the check
        recognises (named formulas, sign, 2π, 180/π, reciprocal, powers of
        ten) in the order the check tries them, each with the feedback the
        check gives, then a default.  The page takes the first range that
        holds the answer, as the check takes the first diagnosis that fits.
        """
        answers = [{"type": "range", "range": self._range(self.expected), "correct": True,
                    "feedback": f"Correct: {self.key_text}."}]
        taken = []
        candidates = list(self.alternatives.values()) + [-self.expected]
        candidates += [self.expected * f for f in (1 / TWO_PI, TWO_PI, DEGREES_PER_RADIAN,
                                                   1 / DEGREES_PER_RADIAN)]
        candidates += [1 / self.expected] if self.expected else []
        candidates += [self.expected * 10.0 ** (sign * k) for k in _DECADES for sign in (1, -1)]
        for value in candidates:
            if value == 0 or not math.isfinite(value):
                continue
            span = self._range(value)
            low, high = answers[0]["range"]
            if span[0] < high and low < span[1]:
                continue        # never let a slip's range eat into the right one
            if span in taken:
                continue
            message = self.diagnose(value)
            if message.endswith("Check the formula and the units."):
                continue      # nothing specific to say: the default covers it
            taken.append(span)
            shown = f"{_fmt(value)} {self.unit}".strip()
            message = message.replace(f"{shown}: that", "That", 1).replace(shown, "This", 1)
            answers.append({"type": "range", "range": span, "correct": False,
                            "feedback": message})
        answers.append({"type": "default",
                        "feedback": f"Not within {self.rtol * 100:g} % of the expected value. "
                                    f"Check the formula and the units ({self.unit or 'none'})."})
        return {"question": "", "type": "numeric", "answers": answers}
