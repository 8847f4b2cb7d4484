"""Small things the microsims share on the Python side: the damping regimes' colours,
numbers as the panels print them, round axis limits and the static figure.

The browser's copies (``js/format.js``, ``js/lti.js``) are tested against these in
``tests/test_browser_physics.py``.
"""

from __future__ import annotations

import math

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

# the chapter's colours (overdamped blue, critical green, underdamped orange), and red
REGIME_COLORS = {"overdamped": "#1f77b4", "critically damped": "#2ca02c",
                 "underdamped": "#ff7f0e", "undamped": "#d62728"}


def new_figure(figsize) -> Figure:
    """An opaque figure outside pyplot's state, on an Agg canvas, ``figsize`` in inches."""
    fig = Figure(figsize=figsize, dpi=100, layout=None, facecolor="white")
    FigureCanvasAgg(fig)
    return fig


NICE_MANTISSAS = (1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10)


def nice_ceiling(x: float) -> float:
    """The smallest round number (1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times 10^k) >= x > 0.

    >>> nice_ceiling(0.0031), nice_ceiling(0.012), nice_ceiling(7.0)
    (0.004, 0.012, 8.0)
    """
    exponent = math.floor(math.log10(x))
    for mantissa in NICE_MANTISSAS:
        candidate = mantissa * 10.0**exponent
        if candidate >= x * (1 - 1e-12):
            return candidate
    return 10.0 ** (exponent + 1)


def time_unit(span: float) -> tuple[float, str]:
    """(scale, label) to show times up to ``span`` [s] in s, ms or µs.

    >>> time_unit(1e-3), time_unit(0.03), time_unit(30.0)
    ((1e-06, 'µs'), (0.001, 'ms'), (1.0, 's'))
    """
    if span <= 2e-3:
        return 1e-6, "µs"
    if span <= 2:
        return 1e-3, "ms"
    return 1.0, "s"


_PREFIXES = ((1e6, "M"), (1e3, "k"), (1.0, ""), (1e-3, "m"), (1e-6, "µ"), (1e-9, "n"))


def eng(value: float, unit: str) -> str:
    """``1e-5, "F"`` -> ``"10 µF"``: three significant figures with an SI prefix.

    >>> eng(1e-5, "F"), eng(2200.0, "Ω"), eng(0.0036276, "s"), eng(float("inf"), "s")
    ('10 µF', '2.2 kΩ', '3.63 ms', '∞')
    """
    if not math.isfinite(value):
        return "∞"
    for factor, prefix in _PREFIXES:
        if abs(value) >= factor:
            return f"{value / factor:.3g} {prefix}{unit}"
    return f"{value:.3g} {unit}"
