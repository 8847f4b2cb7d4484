"""Reading numbers with units from students, with pint loaded only when needed.

Everything here turns a raw answer into a magnitude in a wanted unit or
raises :class:`AnswerError` with a message meant for a student.  Strings are
read by a strict grammar (a number, then an optional unit) rather than by
pint's expression evaluator, so ``"10**10**10 s"`` cannot keep a grader busy.
"""

from __future__ import annotations

import functools
import json
import math
import numbers
import platform
import re
import subprocess
import sys
from pathlib import Path

from .._private import private_folder


class AnswerError(ValueError):
    """An answer that cannot be read; the message is meant for the student."""


# typography students and the chapter use, spelled for pint
_SPELLING = {"·": "*", "⋅": "*", "×": "*", "²": "**2", "³": "**3", "⁻¹": "**-1", "−": "-",
             "Ω": "ohm", "°C": "degC", "°F": "degF", "°": "deg", "\u00a0": " "}
_NUMBER = re.compile(r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d{1,3})?")
_TIMES_TEN = re.compile(r"^([-+]?(?:\d+(?:\.\d*)?|\.\d+))\s*[*xX]\s*10\s*(?:\^|\*\*)\s*"
                        r"\(?\s*([-+]?\d{1,3})\s*\)?")
_UNIT_TEXT = re.compile(r"[A-Za-zµμ%/*^()\s\d.-]{1,80}")
_POWER = re.compile(r"(?:\^|\*\*)\s*(?:-?\d{1,2}|\(\s*-?\d{1,2}\s*\))(?!\s*(?:\^|\*\*|\d))")


UNIT_CACHE_VARIABLE = "CTRLMODELS_UNIT_CACHE"


@functools.cache
def registry():
    """The pint application registry, imported on first use.

    pint takes 0.2 s to parse its unit definitions. Where $CTRLMODELS_UNIT_CACHE names a
    private folder (:func:`ctrlmodels._private.private_folder`; the test run and the
    grader's sandboxes set it) that :func:`warm_unit_cache` has filled for this Python,
    and nothing has used the registry yet, pint builds it from its cache there instead:
    the same registry object, in 0.03 s. A folder not filled yet is left alone (pint
    writes its cache files in place, so only ``warm_unit_cache`` writes them)."""
    import pint
    from pint.registry import LazyRegistry

    folder = private_folder(UNIT_CACHE_VARIABLE)
    pending = pint.get_application_registry().get()
    if folder is not None and type(pending) is LazyRegistry \
            and _is_warm(folder, platform.python_version()):         # and not built yet
        pending.__dict__["params"][1]["cache_folder"] = folder   # the arguments it is built with
    return pint.get_application_registry()


def _is_warm(folder: Path, python_version: str) -> bool:
    """Whether ``folder`` holds pint's built registry for ``python_version`` and this pint."""
    import importlib.metadata

    pint_version = importlib.metadata.version("pint")
    for header in Path(folder).glob("*.json"):
        try:
            fields = json.loads(header.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if isinstance(fields, dict) and fields.get("converter_id") == "build_cache" \
                and fields.get("python_version") == python_version \
                and fields.get("pint_version") == pint_version:
            return True
    return False


# run by warm_unit_cache in the interpreter to serve: pint writes its cache in a folder of
# its own, whose files are then moved into the cache whole (a reader never sees half a file),
# the pickles before the headers that _is_warm looks for
_WARM = ("import os, site, sys, tempfile; [site.addsitedir(d) for d in sys.argv[2:]]; "
         "import pint; work = tempfile.mkdtemp(dir=sys.argv[1]); "
         "pint.UnitRegistry(cache_folder=work).Quantity(1, 's'); "
         "[os.replace(os.path.join(work, n), os.path.join(sys.argv[1], n)) "
         "for n in sorted(os.listdir(work), key=lambda n: n.endswith('.json'))]; "
         "os.rmdir(work)")


def warm_unit_cache(folder: Path, python: str = sys.executable, sites=(),
                    python_version: str = platform.python_version()) -> bool:
    """Fill the private ``folder`` with pint's cache of its unit registry as ``python`` (of
    version ``python_version``, with the site directories ``sites`` added) builds it,
    unless it holds one already: pint names its entries by the Python version, and its
    files are moved in whole, so a process reading them never sees half of one.

    Returns whether the folder holds that cache now; where it cannot be filled (a full
    disk, an interpreter that fails), each process builds its registry as without one."""
    if not _is_warm(folder, python_version):
        try:
            subprocess.run([python, "-I", "-c", _WARM, str(folder), *sites],
                           capture_output=True, timeout=120)
        except (OSError, subprocess.SubprocessError):
            return False
    return _is_warm(folder, python_version)


def spell(text: str) -> str:
    """``text`` in the chapter's typography (``N·m``, ``kg·m²``, ``Ω``, ``°C``) spelled for pint."""
    for glyph, spelling in _SPELLING.items():
        text = text.replace(glyph, spelling)
    return text.strip()


@functools.cache
def unit(text: str):
    """The pint unit for ``text`` written as in the chapter (``"N·m/A"``, ``"rad/s"``, ``"°C"``)."""
    return registry().parse_units(spell(text))


def is_quantity(value) -> bool:
    """Duck-typed test for a pint quantity from any registry."""
    return all(hasattr(value, name) for name in ("magnitude", "units", "to", "dimensionality"))


def real_number(value, what: str = "the answer") -> float:
    """``value`` as a finite float, or an :class:`AnswerError` saying what is wrong with it."""
    if value is None or value is Ellipsis:
        raise AnswerError("No answer given yet: replace None (or ...) by your answer.")
    if isinstance(value, bool):
        raise AnswerError(f"{value} is a truth value, not a number.")
    if isinstance(value, complex) or (isinstance(value, numbers.Complex)
                                      and not isinstance(value, numbers.Real)):
        raise AnswerError(f"{value} is a complex number; this answer is a real number.")
    size = getattr(value, "size", None)
    if size is not None and not isinstance(value, numbers.Real):
        if size != 1:                                # a numpy array of several values
            raise AnswerError(f"{what} is one number, not {size} of them.")
        value = value.reshape(-1)[0] if hasattr(value, "reshape") else value
    if isinstance(value, (list, tuple, set, dict)):
        raise AnswerError(f"{what} is one number, not a {type(value).__name__}.")
    if not isinstance(value, numbers.Real):
        try:
            value = float(value)   # numpy scalars, sympy numbers, Fractions, Decimals
        except (TypeError, ValueError, OverflowError):
            raise AnswerError(f"{what} should be a number; got a {type(value).__name__}.") \
                from None
    x = float(value)
    if not math.isfinite(x):
        raise AnswerError(f"{x} is not a finite number.")
    return x


def parse_quantity(text: str):
    """``(magnitude, unit or None)`` from a string such as ``"1 ms"``, ``"1e-3 s"``, ``"5"``."""
    raw = text
    text = spell(text)
    text = _TIMES_TEN.sub(lambda m: f"{m.group(1)}e{m.group(2)}", text, count=1)
    if not text:
        raise AnswerError("The answer is an empty string: write a number, e.g. \"2.5\" or "
                          "\"2.5 ms\".")
    if re.fullmatch(r"[-+]?\d+,\d+.*", text):
        raise AnswerError(f"{raw!r}: write decimals with a point (0.25), not a comma.")
    number = _NUMBER.match(text)
    if not number:
        raise AnswerError(f"{raw!r} does not start with a number: write e.g. \"2.5\" or "
                          "\"2.5 ms\".")
    magnitude = float(number.group())
    rest = text[number.end():].strip()
    if not rest:
        return magnitude, None
    if not _UNIT_TEXT.fullmatch(rest) or _POWER.sub("", rest).count("^") \
            or "**" in _POWER.sub("", rest):
        raise AnswerError(f"Could not read the unit {rest!r} in {raw!r}.")
    try:
        parsed = registry().parse_units(rest)
    except Exception:   # pint's UndefinedUnitError and its grammar errors
        raise AnswerError(f"{rest!r} is not a unit pint knows (in {raw!r}); write e.g. "
                          "ms, rad/s, kg*m^2.") from None
    return magnitude, parsed


def quantity(magnitude: float, units):
    """A quantity of this module's registry (rebuilt by name if it came from another one)."""
    ureg = registry()
    if not isinstance(units, str) and getattr(units, "_REGISTRY", ureg) is ureg:
        return ureg.Quantity(magnitude, units)
    return ureg.Quantity(magnitude, ureg.parse_units(str(units)))


def has_radian(u) -> bool:
    """True if the unit ``u`` contains radians (rad/s, N·m/rad, ...)."""
    return any("radian" in name for name in u._units)


def has_degree(u) -> bool:
    """True if the unit ``u`` contains angular degrees."""
    return any(name in ("degree", "arcminute", "arcsecond") for name in u._units)


def is_kelvin(u) -> bool:
    """True for the kelvin alone."""
    return dict(u._units) == {"kelvin": 1}


def is_offset(u) -> bool:
    """True for a temperature scale with an offset zero (°C, °F)."""
    return any(name in ("degree_Celsius", "degree_Fahrenheit") for name in u._units)


def has_cycles(u) -> bool:
    """True if ``u`` counts cycles without saying so: hertz (pint reads 1 Hz as 1 rad/s)."""
    return any(name.endswith("hertz") for name in u._units)


def pretty(u) -> str:
    """A unit as a short symbol, e.g. ``ms``, ``rad/s``, ``kΩ``."""
    text = f"{u:~P}"
    return text or "(dimensionless)"


def prefixed_unit(u, ratio_exponent: int):
    """The unit U' with U' = U·10^-k that turns the expected value into the given one, if U is a
    single (possibly prefixed) unit: the given number is then the answer in U'.
    """
    if len(u._units) != 1:
        return None
    (name, power), = u._units.items()
    if power != 1:
        return None
    ureg = registry()
    try:
        (_, base, suffix), = ureg.parse_unit_name(name)
    except ValueError:
        return None
    prefixes = ("", "milli", "micro", "nano", "pico")
    if base not in ("second", "minute", "hour"):      # nobody writes ks or Ms
        prefixes += ("kilo", "mega", "giga")
    for prefix in prefixes:
        try:
            candidate = ureg.parse_units(prefix + base + suffix)
        except Exception:
            continue
        factor = ureg.Quantity(1.0, candidate).to(u).magnitude
        if math.isclose(factor, 10.0 ** -ratio_exponent, rel_tol=1e-9):
            return candidate
    return None
