"""Microsim: RLC Circuit Response Explorer.

Three layers, each testable without a browser:

* the model, :class:`ctrlmodels.SeriesRLC`;
* :func:`rlc_step_response`, parameters in, arrays and readouts out;
* :class:`RLCExplorer`, the widget the browser draws (``js/rlc_explorer.js``).
"""

from __future__ import annotations

import dataclasses
import functools
import re

import numpy as np
import schemdraw
import schemdraw.elements as elm
import traitlets
from matplotlib.figure import Figure

from .. import analysis
from ..electrical import SeriesRLC
from ._browser import Microsim, Parameter
from ._codegen import constants, critical_value_js, state_space_js, transfer_function_js
from ._view import REGIME_COLORS, eng, new_figure, nice_ceiling, time_unit

DEFAULTS = {"R": 100.0, "L": 0.1, "C": 10e-6}
RANGES = {"R": (1.0, 1000.0), "L": (1e-3, 1.0), "C": (0.1e-6, 100e-6)}  # SI units


@dataclasses.dataclass(frozen=True)
class RLCResponse:
    """Step response of the capacitor voltage to a 1 V step, with its readouts."""

    model: SeriesRLC
    timepts: np.ndarray          # [s]
    v_C: np.ndarray              # [V]
    span: float                  # plotted time span [s], from the 1-2-5 sequence
    wn: float                    # [rad/s]
    zeta: float                  # [-]
    damping: str
    poles: np.ndarray            # [rad/s]
    metrics: analysis.StepMetrics


def rlc_step_response(model: SeriesRLC, span: float | None = None,
                      points: int = 801) -> RLCResponse:
    """The 1 V step response of ``model``'s capacitor voltage over a readable span [s].

    By default the span covers ten time constants of the slowest pole (at
    most ten damped periods; see :func:`ctrlmodels.analysis.time_window`),
    rounded up to a round number.  A view passes its current ``span`` to keep
    the axis still while it remains readable (see :func:`keeps_span`).
    """
    wn, zeta = model.wn, model.zeta
    if span is None:
        span = nice_ceiling(analysis.time_window(wn, zeta))
    timepts = np.linspace(0.0, span, points)
    v_C = model.dc_gain() * analysis.second_order_step(wn, zeta, timepts)
    return RLCResponse(model=model, timepts=timepts, v_C=v_C, span=span, wn=wn, zeta=zeta,
                       damping=model.damping, poles=model.poles(),
                       metrics=model.step_metrics())


def keeps_span(model: SeriesRLC, span: float, slack: float = 3.0) -> bool:
    """Whether a plotted ``span`` [s] still shows ``model`` well: it holds the
    readable window and exceeds it at most ``slack`` times."""
    needed = analysis.time_window(model.wn, model.zeta)
    return needed <= span <= slack * needed


def format_pole(p: complex) -> str:
    if abs(p.imag) < 1e-12 * max(abs(p.real), 1.0):
        return f"{p.real:.4g}"
    return f"{p.real:.4g} {'+' if p.imag > 0 else '−'} j{abs(p.imag):.4g}"


class RLCExplorer(Microsim):
    """RLC Circuit Response Explorer: drag R, L, C and watch the step response.

    Parameters
    ----------
    R : float
        Resistance [Ω], 1 to 1000.
    L : float
        Inductance [H], 0.001 to 1.
    C : float
        Capacitance [F], 0.1e-6 to 100e-6.

    The browser draws it (``js/rlc_explorer.js``).  ``update(R=..., L=..., C=...)``
    sets the parameters from code; ``readouts`` holds the numbers the page shows, as
    the Python model computes them; ``show_poles`` switches the s-plane inset.
    """

    SCRIPT = "rlc_explorer.js"
    R = Parameter(DEFAULTS["R"], *RANGES["R"], "Ω")
    L = Parameter(DEFAULTS["L"], *RANGES["L"], "H")
    C = Parameter(DEFAULTS["C"], *RANGES["C"], "F")
    show_poles = traitlets.Bool(True).tag(sync=True)

    @classmethod
    def physics(cls) -> str:
        return constants("PHYSICS", ss=state_space_js(SeriesRLC, ("v_C",)),
                         tf=transfer_function_js(SeriesRLC, "v_in", "v_C"),
                         criticalR=critical_value_js(SeriesRLC, "R"))

    def settings(self) -> dict:
        return {**super().settings(), "colors": REGIME_COLORS, "dashes": REGIME_DASHES,
                "tolerance": analysis.ZETA_TOLERANCE, "band": analysis.SETTLING_BAND,
                "steps_per_decade": STEPS_PER_DECADE, "y_top": Y_TOP,
                "schematic": schematic_template(), "critical_note": critical_label(),
                "readout_labels": [label for label, _ in readout_rows(self.response_data)]}

    @property
    def model(self) -> SeriesRLC:
        return SeriesRLC(R=self.R, L=self.L, C=self.C)

    @property
    def response_data(self) -> RLCResponse:
        return rlc_step_response(self.model)

    @property
    def readouts(self) -> dict:
        """The numbers the page shows, from the Python model (SI units)."""
        r = self.response_data
        return {"R": r.model.R, "L": r.model.L, "C": r.model.C, "wn": r.wn, "zeta": r.zeta,
                "damping": r.damping, "poles": r.poles, "overshoot": r.metrics.overshoot,
                "peak_time": r.metrics.peak_time, "settling_time": r.metrics.settling_time,
                "span": r.span}

    def readout_rows(self) -> list[tuple[str, str]]:
        """The parameter panel's rows, (label, text), as the page shows them."""
        return readout_rows(self.response_data)

    def __repr__(self) -> str:
        r = self.response_data
        return (f"RLC Circuit Response Explorer: R = {eng(r.model.R, 'Ω')}, "
                f"L = {eng(r.model.L, 'H')}, C = {eng(r.model.C, 'F')}; "
                f"ωn = {r.wn:.4g} rad/s, ζ = {r.zeta:.4g} ({r.damping})")

    def alt_text(self) -> str:
        r = self.response_data
        return (f"Step response of the capacitor voltage of a series RLC circuit with "
                f"R = {eng(r.model.R, 'Ω')}, L = {eng(r.model.L, 'H')}, C = {eng(r.model.C, 'F')}: "
                f"{r.damping}, ζ = {r.zeta:.4g}, ωn = {r.wn:.4g} rad/s, over {eng(r.span, 's')}.")

    def static_figure(self) -> Figure:
        """The step response and the poles as a matplotlib figure (no JavaScript needed)."""
        r = self.response_data
        fig = new_figure((7.4, 3.4))
        ax = fig.add_axes((0.085, 0.15, 0.6, 0.75))
        scale, unit = time_unit(r.span)
        ax.axhspan(1 - analysis.SETTLING_BAND, 1 + analysis.SETTLING_BAND, color="0.85")
        ax.plot([0, r.span / scale], [1, 1], "--", color="0.3", lw=1, label="1 V step")
        ax.plot(r.timepts / scale, r.v_C, lw=2.2, color=REGIME_COLORS[r.damping],
                dashes=REGIME_DASHES[r.damping] or (None, None), label=r.damping)
        ax.set(xlim=(0, r.span / scale), xlabel=f"time t [{unit}]",
               ylabel="capacitor voltage $v_C$ [V]")
        ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
        text = "\n".join(f"{label}: {value}" for label, value in readout_rows(r)
                          if "<" not in label + value)
        fig.text(0.71, 0.88, text, va="top", fontsize=8, family="DejaVu Sans")
        return fig


Y_TOP = 2.6                   # [V] the plot's top
STEPS_PER_DECADE = 50         # the log sliders' resolution
# a second cue beside the colour: the response's dash pattern per regime (points; None solid)
REGIME_DASHES = {"overdamped": [7, 3], "critically damped": [7, 2, 1.5, 2],
                 "underdamped": None, "undamped": [1.5, 2]}


def critical_label() -> str:
    return f"critically damped: |ζ − 1| ≤ {analysis.ZETA_TOLERANCE:g}"


def readout_rows(r: RLCResponse) -> list[tuple[str, str]]:
    """The parameter panel, (label, value) as plain text, as the page shows it."""
    m = r.metrics
    return [
        ("R, L, C", f"{eng(r.model.R, 'Ω')}, {eng(r.model.L, 'H')}, {eng(r.model.C, 'F')}"),
        ("ωn = 1/√(LC)", f"{r.wn:.4g} rad/s"),
        ("ζ = (R/2)·√(C/L)", f"{r.zeta:.4g}"),
        ("damping", r.damping),
        ("poles [rad/s]", "; ".join(format_pole(p) for p in r.poles)),
        ("overshoot", f"{m.overshoot:.2f} %"),
        ("peak time", "none" if m.peak_time is None else eng(m.peak_time, "s")),
        ("settling time (2 %)", eng(m.settling_time, "s")),
    ]


@functools.cache
def schematic_template() -> str:
    """The series RLC schematic (schemdraw) as inline SVG; each value is an empty
    ``<tspan data-value="R">`` for the view to fill in.  The view box is widened
    so that labels longer than schemdraw's estimate are not cut off."""
    drawing = schemdraw.Drawing(canvas="svg", show=False)
    drawing.config(unit=2.5, fontsize=13, lw=1.3)
    drawing.add(elm.SourceV().up().label("v_in: 1 V step", loc="top"))
    drawing.add(elm.Resistor().right().label("R = @R@"))
    drawing.add(elm.Inductor().down().label("L = @L@", loc="bot"))
    drawing.add(elm.Capacitor().left().label("C = @C@", loc="bot").label("+  v_C  −"))
    svg = drawing.get_imagedata("svg").decode()
    x, y, w, h = map(float, re.search(r'viewBox="([^"]+)"', svg).group(1).split())
    pad = SCHEMATIC_PAD
    svg = re.sub(r'(height|width)="[^"]+" viewBox="[^"]+"',
                 f'viewBox="{x - pad} {y - 8} {w + 2 * pad} {h + 16}"', svg, count=1)
    for name in "RLC":
        svg = svg.replace(f"@{name}@", f'<tspan data-value="{name}"></tspan>')
    width = (w + 2 * pad) * 4 / 3          # pt -> px
    return svg.replace("<svg ", '<svg class="schematic" role="img" '
                       'aria-label="Series RLC circuit: source, R, L and C in one loop" '
                       f'style="width:{width:.0f}px;max-width:100%;height:auto" ', 1)


SCHEMATIC_PAD = 60     # [SVG units] either side, for the labels' real length
