"""Parameter checking shared by every model.

A model field is declared with :func:`param`, which records its unit and the
rule it must obey.  :class:`Model` checks every field when the object is built
(including through ``dataclasses.replace``) and stores it as a plain float in
SI units.
"""

from __future__ import annotations

import dataclasses
import math
import numbers

_RULES = {
    "positive": (lambda x: x > 0, "> 0"),
    "nonnegative": (lambda x: x >= 0, ">= 0"),
    "real": (lambda x: True, "finite"),
    "positive or open": (lambda x: x > 0, "> 0 (inf: the element is left out)"),
}


def param(unit: str, rule: str = "positive", *, default=dataclasses.MISSING):
    """Declare a model parameter.

    Parameters
    ----------
    unit : str
        SI unit in pint's spelling, e.g. ``"ohm"`` or ``"N*s/m"``.
    rule : {"positive", "nonnegative", "real", "positive or open"}
        What values are physical; "positive or open" also takes inf, an
        element left out (a resistor of infinite resistance).
    default : float, optional
        Default value in SI units.
    """
    if rule not in _RULES:
        raise ValueError(f"rule must be one of {sorted(_RULES)}, got {rule!r}")
    return dataclasses.field(default=default,
                             metadata={"unit": unit, "rule": rule})


def check_value(name: str, value, unit: str, rule: str = "positive") -> float:
    """Return ``value`` as a float in ``unit``, or raise a clear error.

    A plain real number is taken to be in SI units already; a pint quantity
    is converted.  Booleans, strings, None, complex numbers, arrays, NaN and
    infinities are refused, as is any value breaking ``rule``.
    """
    if _is_quantity(value):
        if "rad" in unit and "hertz" in str(value.units):
            raise ValueError(
                f"{name} is in [{unit}], got {value!s}: pint would read 1 Hz as 1 rad/s; "
                "convert with ω = 2π·f and give rad/s")
        try:
            magnitude = value.to(unit).magnitude
        except Exception as exc:  # pint.DimensionalityError or an undefined unit
            raise ValueError(
                f"{name} must be a quantity in {unit} (or a plain number in SI units), "
                f"got {value!s}") from exc
        return check_value(name, magnitude, unit, rule)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(
            f"{name} must be a real number in [{unit}], got {value!r} "
            f"of type {type(value).__name__}")
    x = float(value)
    if not math.isfinite(x) and not (rule == "positive or open" and x == math.inf):
        raise ValueError(f"{name} must be finite [{unit}], got {x!r}")
    test, text = _RULES[rule]
    if not test(x):
        raise ValueError(f"{name} must be {text} [{unit}], got {x!r}")
    return x


def _is_quantity(value) -> bool:
    return all(hasattr(value, a) for a in ("magnitude", "units", "to", "dimensionality"))


@dataclasses.dataclass(frozen=True, kw_only=True, slots=True)
class Model:
    """Base of every physical model: checks and converts its fields."""

    def __post_init__(self):
        for f in dataclasses.fields(self):
            if "unit" not in f.metadata:
                continue
            value = check_value(f.name, getattr(self, f.name), f.metadata["unit"],
                                f.metadata["rule"])
            object.__setattr__(self, f.name, value)

    @classmethod
    def parameters(cls) -> dict[str, dict]:
        """Name -> ``{"unit": ..., "rule": ...}`` for each physical parameter."""
        return {f.name: dict(f.metadata) for f in dataclasses.fields(cls) if "unit" in f.metadata}

    def values(self) -> dict[str, float]:
        """Name -> value [SI] of each physical parameter."""
        return {name: getattr(self, name) for name in self.parameters()}

    def symbols(self) -> dict[str, object]:
        """Name -> sympy symbol of each parameter (names equal fields), with the
        assumption its rule gives: positive, or nonnegative where 0 is legal."""
        from .derivation import parameter_symbols
        return parameter_symbols(type(self))
