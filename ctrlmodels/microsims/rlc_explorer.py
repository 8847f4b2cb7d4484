"""Microsim: RLC Circuit Response Explorer.

Three layers, each testable without a browser:

* the model, :class:`ctrlmodels.SeriesRLC`;
* :func:`rlc_step_response`, parameters in, arrays and readouts out;
* :class:`RLCExplorer`, sliders and one figure whose artists are updated in place.
"""

from __future__ import annotations

import dataclasses
import math

import ipywidgets as widgets
import numpy as np
import schemdraw
import schemdraw.elements as elm
from matplotlib.lines import Line2D

from .. import analysis
from ..electrical import SeriesRLC
from ._view import (REGIME_COLORS, Blitter, MicrosimView, eng, html_table, log_slider, new_figure,
                    nice_ceiling, plot_first, side_by_side, static_panel, time_unit)

DEFAULTS = {"R": 100.0, "L": 0.1, "C": 10e-6}
RANGES = {"R": (1.0, 1000.0), "L": (1e-3, 1.0), "C": (0.1e-6, 100e-6)}  # SI units
C_DISPLAY = 1e-6   # the C slider reads in µF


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


class RLCExplorer(MicrosimView):
    """RLC Circuit Response Explorer: drag R, L, C and watch the step response.

    Parameters
    ----------
    R : float
        Initial resistance [Ω], 1 to 1000.
    L : float
        Initial inductance [H], 0.001 to 1.
    C : float
        Initial capacitance [F], 0.1e-6 to 100e-6.

    ``update(R=..., L=..., C=...)`` sets the sliders from code; ``readouts``
    holds the numbers shown; ``lines`` the plotted artists.
    """

    RANGES = RANGES
    READOUTS = ("schematic_html", "readout_html")
    SLIDER_SCALE = {"C": C_DISPLAY}

    def __init__(self, R: float = DEFAULTS["R"], L: float = DEFAULTS["L"],
                 C: float = DEFAULTS["C"]):
        self.model = SeriesRLC(R=R, L=L, C=C)
        for name in ("R", "L", "C"):
            self.check_range(name, getattr(self.model, name))
        self.sliders = {
            "R": log_slider("R [Ω]", R, *RANGES["R"]),
            "L": log_slider("L [H]", L, *RANGES["L"]),
            "C": log_slider("C [µF]", C / C_DISPLAY, *(x / C_DISPLAY for x in RANGES["C"])),
        }
        self.reset_button = widgets.Button(description="Reset", icon="undo",
                                           tooltip="Back to R = 100 Ω, L = 0.1 H, C = 10 µF")
        self.pole_toggle = widgets.ToggleButton(value=True, description="s-plane poles",
                                                icon="crosshairs")
        self.readout_html = widgets.HTML()
        self._build_figure()
        self._span = None
        self._render(self.model)
        self._watch_sliders()
        self.reset_button.on_click(lambda _: self.reset())
        self.pole_toggle.observe(self._on_toggle, names="value")

    # ------------------------------------------------------------------ figure
    def _build_figure(self):
        fig = self.fig = new_figure((7.4, 3.6))
        ax = self.ax = fig.add_axes(AXES_WITH_POLES)
        ax.set_ylim(-0.05, Y_TOP)
        ax.set_ylabel("capacitor voltage $v_C$ [V]")
        ax.set_title("Step response of the capacitor voltage", fontsize=10, loc="left")
        ax.axhspan(1 - analysis.SETTLING_BAND, 1 + analysis.SETTLING_BAND, color="0.85",
                   zorder=0, label="±2 % band")
        self.reference, = ax.plot([0, 1], [1, 1], "--", color="0.3", lw=1, label="1 V step")
        self.response, = ax.plot([], [], lw=2.2)
        self.peak_marker, = ax.plot([], [], "v", ms=8, color="k", label="peak")
        self.settling_line, = ax.plot([], [], ":", color="k", lw=1.4, label="settling (2 %)")
        ax.add_artist(ax.legend(loc="upper left", fontsize=7.5, framealpha=0.9, ncols=2))
        regime_key = [Line2D([], [], color=color, lw=2.2,
                             label=name.replace("critically damped", "critical"))
                      for name, color in REGIME_COLORS.items()]
        ax.legend(handles=regime_key, loc="upper right", fontsize=7.5, framealpha=0.9, ncols=2)
        ax.grid(alpha=0.3)

        pz = self.pole_ax = fig.add_axes((0.765, 0.3, 0.22, 0.46))
        pz.set_title("poles on the s-plane\n(s/ω$_n$, unit circle)", fontsize=8)
        theta = np.linspace(np.pi / 2, 3 * np.pi / 2, 100)
        pz.plot(np.cos(theta), np.sin(theta), color="0.6", lw=0.8)
        pz.axhline(0, color="0.5", lw=0.6)
        pz.axvline(0, color="0.5", lw=0.6)
        pz.set_xlim(-2.6, 0.4)
        pz.set_ylim(-1.3, 1.3)
        pz.set_aspect("equal")
        pz.tick_params(labelsize=7)
        self.pole_markers, = pz.plot([], [], "x", ms=8, mew=2)
        self.offscale_marker, = pz.plot([], [], "<", ms=6, color="k")

        self.lines = {"response": self.response, "reference": self.reference,
                      "peak": self.peak_marker, "settling": self.settling_line,
                      "poles": self.pole_markers}
        self.blitter = Blitter(fig, [self.response, self.peak_marker, self.settling_line,
                                     self.pole_markers, self.offscale_marker])
        self.schematic_html = widgets.HTML()

    # ------------------------------------------------------------------ updates
    def reset(self) -> None:
        """Back to the default circuit."""
        self.update(**DEFAULTS)

    def _render_values(self, values: dict[str, float]) -> None:
        self._render(dataclasses.replace(self.model, **values))

    def _on_toggle(self, change):
        self.pole_ax.set_visible(change["new"])
        self.ax.set_position(AXES_WITH_POLES if change["new"] else AXES_ALONE)
        self.blitter.full_redraw()

    @plot_first
    def _render(self, model: SeriesRLC) -> None:
        self.model = model
        span = self._span if self._span and keeps_span(model, self._span) else None
        r = self.response_data = rlc_step_response(model, span)
        scale, unit = time_unit(r.span)
        color = REGIME_COLORS[r.damping]
        self.response.set_data(r.timepts / scale, r.v_C)
        self.response.set_color(color)

        m = r.metrics
        if r.damping in ("underdamped", "undamped") and m.peak_time <= r.span:
            self.peak_marker.set_data([m.peak_time / scale], [m.peak])
        else:
            self.peak_marker.set_data([], [])
        if math.isfinite(m.settling_time) and m.settling_time <= r.span:
            self.settling_line.set_data([m.settling_time / scale] * 2, [-0.05, 2.05])
        else:
            self.settling_line.set_data([], [])

        normalized = r.poles / r.wn
        offscale = normalized.real < POLE_AXIS_LEFT
        self.pole_markers.set_data(normalized.real[~offscale], normalized.imag[~offscale])
        self.pole_markers.set_color(color)
        self.offscale_marker.set_data([POLE_AXIS_LEFT + 0.08] * offscale.sum(),
                                      normalized.imag[offscale])

        self.schematic_html.value = schematic_svg(model)
        self.readout_html.value = readout_table(r)

        if r.span != self._span:        # new time axis: redraw everything once
            self.blitter.new_axes()
            self._span = r.span
            self.ax.set_xlim(0, r.span / scale)
            self.ax.set_xlabel(f"time t [{unit}]")
            self.reference.set_data([0, r.span / scale], [1, 1])
            self.blitter.full_redraw()
        else:
            self.blitter.update()

    @property
    def readouts(self) -> dict:
        """The numbers the panel shows, unformatted (SI units)."""
        r = self.response_data
        return {"R": r.model.R, "L": r.model.L, "C": r.model.C, "wn": r.wn, "zeta": r.zeta,
                "damping": r.damping, "poles": r.poles, "overshoot": r.metrics.overshoot,
                "peak_time": r.metrics.peak_time, "settling_time": r.metrics.settling_time,
                "span": r.span}

    # ------------------------------------------------------------------ display
    @property
    def widget(self) -> widgets.Widget:
        """The whole microsim as one ipywidgets box."""
        canvas = self.blitter.widget
        panel = widgets.VBox([self.schematic_html, self.readout_html],
                             layout=widgets.Layout(margin="0 0 0 12px"))
        controls = widgets.HBox([widgets.VBox(list(self.sliders.values())),
                                 widgets.VBox([self.reset_button, self.pole_toggle])])
        return widgets.VBox([side_by_side(canvas, panel), controls])

    def __repr__(self) -> str:
        r = self.response_data
        return (f"RLC Circuit Response Explorer: R = {eng(r.model.R, 'Ω')}, "
                f"L = {eng(r.model.L, 'H')}, C = {eng(r.model.C, 'F')}; "
                f"ωn = {r.wn:.4g} rad/s, ζ = {r.zeta:.4g} ({r.damping})")

    def static_html(self) -> str:
        """The microsim as it stands, as HTML that needs no kernel."""
        return static_panel(self.blitter.png(), self.schematic_html.value,
                            self.readout_html.value)


POLE_AXIS_LEFT = -2.5
AXES_WITH_POLES = (0.085, 0.14, 0.63, 0.77)
AXES_ALONE = (0.085, 0.14, 0.895, 0.77)
Y_TOP = 2.6


def readout_table(r: RLCResponse) -> str:
    """The parameter panel as an HTML table."""
    m = r.metrics
    rows = [
        ("R, L, C", f"{eng(r.model.R, 'Ω')}, {eng(r.model.L, 'H')}, {eng(r.model.C, 'F')}"),
        ("ω<sub>n</sub> = 1/√(LC)", f"{r.wn:.4g} rad/s"),
        ("ζ = (R/2)·√(C/L)", f"{r.zeta:.4g}"),
        ("damping", f"<b style='color:{REGIME_COLORS[r.damping]}'>{r.damping}</b>"),
        ("poles", "<br>".join(f"{format_pole(p)} rad/s" for p in r.poles)),
        ("overshoot", f"{m.overshoot:.2f} %"),
        ("peak time", "none" if m.peak_time is None else eng(m.peak_time, "s")),
        ("settling time (2 %)", eng(m.settling_time, "s")),
    ]
    return html_table(rows)


_SCHEMATIC_TEMPLATE = None


def schematic_svg(model: SeriesRLC) -> str:
    """The series RLC schematic as inline SVG, labelled with the current values."""
    global _SCHEMATIC_TEMPLATE
    if _SCHEMATIC_TEMPLATE is None:
        drawing = schemdraw.Drawing(canvas="svg", show=False)
        drawing.config(unit=2.5, fontsize=13, lw=1.3)
        drawing.add(elm.SourceV().up().label("v_in: 1 V step", loc="top"))
        drawing.add(elm.Resistor().right().label("R = @R@"))
        drawing.add(elm.Inductor().down().label("L = @L@", loc="bot"))
        drawing.add(elm.Capacitor().left().label("C = @C@", loc="bot").label("+  v_C  −"))
        svg = drawing.get_imagedata("svg").decode()
        _SCHEMATIC_TEMPLATE = svg.replace(
            "<svg ", '<svg style="width:380px;height:auto;overflow:visible" ', 1)
    return (_SCHEMATIC_TEMPLATE.replace("@R@", eng(model.R, "Ω"))
            .replace("@L@", eng(model.L, "H")).replace("@C@", eng(model.C, "F")))
