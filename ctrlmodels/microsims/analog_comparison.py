"""Microsim: Analogous Systems Comparison.

* the models, :class:`ctrlmodels.MassSpringDamper` and its electrical analog
  from :func:`ctrlmodels.analog` (a series RLC under the force-voltage analogy,
  a parallel RLC under the force-current one);
* :func:`analog_responses`, both responses computed each from its own model;
* :class:`AnalogComparison`, an analogy selector, ωn and ζ sliders, step and
  impulse buttons, show/hide toggles and a Play control over one figure.
"""

from __future__ import annotations

import dataclasses
import re

import ipywidgets as widgets
import numpy as np
import schemdraw
import schemdraw.elements as elm
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from .. import analysis
from ..analogies import analog, analog_signal, mapping_rows
from ..electrical import ParallelRLC, SeriesRLC
from ..exercises.exercise import latex_to_text
from ..mechanical import MassSpringDamper
from ._view import (Blitter, MicrosimView, float_slider, html_table, keep_or_rescale,
                    kernel_free_animation, log_slider, new_figure, nice_ceiling, plot_first,
                    side_by_side, static_panel, time_unit)
from .msd_simulator import MassSpringDrawing

MASS = 1.0                     # [kg]; ωn and ζ set b and k
DEFAULTS = {"wn": 5.0, "zeta": 0.2}
RANGES = {"wn": (1.0, 20.0), "zeta": (0.0, 2.0)}
TARGETS = {"force-voltage": SeriesRLC, "force-current": ParallelRLC}
FRAMES = 121
EXCITATIONS = ("step", "impulse")


@dataclasses.dataclass(frozen=True)
class AnalogResponses:
    """The mechanical position and its electrical counterpart after the same input."""

    analogy: str
    mechanical: MassSpringDamper
    electrical: SeriesRLC | ParallelRLC
    electrical_output: str        # "q" (charge) or "lambda" (flux linkage)
    capacitor_voltage: str        # the electrical signal shown as the moving bar
    excitation: str
    timepts: np.ndarray           # [s]
    x: np.ndarray                 # mass position [m]
    y: np.ndarray                 # charge [C] or flux linkage [Wb]
    bar: np.ndarray               # capacitor voltage [V]
    span: float                   # [s]


def _response(model, output, input, excitation, timepts):
    num, den = model.coefficients(output, input)
    if excitation == "impulse":                     # impulse of G = step of s·G
        num = np.append(num, 0.0)
    return analysis.step_of(num, den, timepts)


def analog_responses(wn: float, zeta: float, analogy: str = "force-voltage",
                     excitation: str = "step", span: float | None = None,
                     points: int = 601) -> AnalogResponses:
    """A 1 kg mass-spring-damper with natural frequency wn [rad/s] and damping ratio
    zeta, its electrical analog, and the responses of both to a unit step (1 N, 1 V
    or 1 A) or unit impulse, each computed from its own transfer function."""
    if analogy not in TARGETS:
        raise ValueError(f"analogy must be one of {', '.join(TARGETS)}, got {analogy!r}")
    if excitation not in EXCITATIONS:
        raise ValueError(f"excitation must be one of {', '.join(EXCITATIONS)}, "
                         f"got {excitation!r}")
    mechanical = MassSpringDamper.from_wn_zeta(wn=wn, zeta=zeta, m=MASS)
    target = TARGETS[analogy]
    electrical = analog(mechanical, target, analogy)
    output = analog_signal(MassSpringDamper, target, "x", analogy)
    source = analog_signal(MassSpringDamper, target, "f", analogy)
    bar_signal = "v_C" if target is SeriesRLC else "v"
    if span is None:
        span = nice_ceiling(analysis.time_window(wn, zeta))
    timepts = np.linspace(0.0, span, points)
    return AnalogResponses(
        analogy=analogy, mechanical=mechanical, electrical=electrical,
        electrical_output=output, capacitor_voltage=bar_signal, excitation=excitation,
        timepts=timepts, x=_response(mechanical, "x", "f", excitation, timepts),
        y=_response(electrical, output, source, excitation, timepts),
        bar=_response(electrical, bar_signal, source, excitation, timepts), span=span)


def math_html(text: str) -> str:
    """The simple inline ``$...$`` math of the analogy tables as HTML (no MathJax):
    sub- and superscripts as tags, commands such as ``\\lambda`` by ``latex_to_text``."""
    def one(match):
        body = re.sub(r"\^\{([^{}]*)\}|\^(\w)", r"<sup>\1\2</sup>", match.group(1))
        body = re.sub(r"_\{([^{}]*)\}|_(\w)", r"<sub>\1\2</sub>", body)
        return f"<i>{latex_to_text(body)}</i>"
    return re.sub(r"\$([^$]+)\$", one, text)


def tf_html(model, output: str, input: str) -> str:
    """A transfer function as an HTML fraction, coefficients to four significant figures."""
    num, den = model.coefficients(output, input)

    def poly(c):
        n = len(c) - 1
        terms = []
        for k, a in enumerate(c):
            if a == 0:
                continue
            power = n - k
            s = "" if power == 0 else ("<i>s</i>" if power == 1 else f"<i>s</i><sup>{power}</sup>")
            coef = f"{a:.4g}" if (a != 1 or not s) else ""
            terms.append(f"{coef} {s}".strip())
        return " + ".join(terms).replace("+ -", "− ")
    return fraction(poly(num), poly(den))


def fraction(top: str, bottom: str) -> str:
    """``top/bottom`` as an HTML fraction."""
    return ("<span style='display:inline-block;vertical-align:middle;text-align:center'>"
            f"<span style='display:block;padding:0 4px'>{top}</span>"
            f"<span style='display:block;padding:0 4px;border-top:1px solid'>{bottom}</span>"
            "</span>")


class AnalogComparison(MicrosimView):
    """Analogous Systems Comparison: a mass-spring-damper and its electrical analog.

    ``update(wn=..., zeta=...)`` moves the shared sliders, ``set_analogy(name)``
    picks "force-voltage" or "force-current", ``apply("step")`` / ``apply("impulse")``
    presses a button, ``show_frame(i)`` shows frame i; ``readouts`` holds the
    numbers shown and ``lines`` the two plotted curves.
    """

    RANGES = RANGES
    READOUTS = ("panel_html",)
    FRAMES = FRAMES

    def __init__(self, wn: float = DEFAULTS["wn"], zeta: float = DEFAULTS["zeta"],
                 analogy: str = "force-voltage"):
        for name, value in (("wn", wn), ("zeta", zeta)):
            self.check_range(name, value)
        self.sliders = {"wn": log_slider("ω_n [rad/s]", wn, *RANGES["wn"], ".3g"),
                        "zeta": float_slider("ζ", zeta, *RANGES["zeta"], 0.01)}
        self.analogy_buttons = widgets.RadioButtons(
            options=[("Force-voltage (impedance)", "force-voltage"),
                     ("Force-current (mobility)", "force-current")], value=analogy,
            description="analogy")
        self.step_button = widgets.Button(description="Step both", icon="arrow-right")
        self.impulse_button = widgets.Button(description="Impulse both", icon="bolt")
        self.show_mechanical = widgets.ToggleButton(value=True, description="mechanical x(t)")
        self.show_electrical = widgets.ToggleButton(value=True, description="electrical")
        self._make_player()
        self.panel_html = widgets.HTML()       # no MathJax: it would run on every move
        self.excitation = "step"
        self.frame = FRAMES - 1
        self._limits = {}
        self._build_figure()
        self._draw_schematic(analogy)
        self._render()
        self._watch_sliders()
        self.analogy_buttons.observe(lambda c: self.set_analogy(c["new"]), names="value")
        self.step_button.on_click(lambda _: self.apply("step"))
        self.impulse_button.on_click(lambda _: self.apply("impulse"))
        for toggle in (self.show_mechanical, self.show_electrical):
            toggle.observe(lambda _: self._on_visibility(), names="value")

    # ------------------------------------------------------------------ figure
    def _build_figure(self):
        fig = self.fig = new_figure((7.6, 4.3))
        self.drawing = MassSpringDrawing(fig.add_axes((0.0, 0.55, 0.42, 0.42)))
        self.schematic_ax = fig.add_axes((0.45, 0.52, 0.4, 0.46))
        bar_ax = self.bar_ax = fig.add_axes((0.9, 0.58, 0.04, 0.36))
        bar_ax.set_xlim(0, 1)
        bar_ax.set_xticks([])
        bar_ax.tick_params(labelsize=7)
        bar_ax.set_title("$v_C$", fontsize=9)
        self.bar = bar_ax.add_patch(Rectangle((0.15, 0), 0.7, 0, color="#ff7f0e"))
        ax = self.ax = fig.add_axes((0.08, 0.1, 0.88, 0.36))
        ax.grid(alpha=0.3)
        ax.axhline(0, color="0.5", lw=0.8)
        self.lines = {
            "mechanical": ax.plot([], [], lw=4, color="#1f77b4", alpha=0.55,
                                  label="mechanical: position x [m]")[0],
            "electrical": ax.plot([], [], "--", lw=1.8, color="#d62728",
                                  label="electrical")[0],
        }
        self.legend = ax.legend(loc="upper right", fontsize=8)
        self.cursor = ax.axvline(0, color="k", lw=0.8)
        self.blitter = Blitter(fig, list(self.lines.values()),
                               fast=[*self.drawing.artists, self.bar, self.cursor])

    def _draw_schematic(self, analogy: str) -> None:
        ax = self.schematic_ax
        ax.clear()
        ax.set_axis_off()
        drawing = schemdraw.Drawing(canvas=ax, show=False)
        drawing.config(unit=2.0, fontsize=10, lw=1.2)
        if analogy == "force-voltage":
            drawing.add(elm.SourceV().up().label("$v_{in} ↔ f$", loc="bot"))
            drawing.add(elm.Resistor().right().label("$R ↔ b$"))
            drawing.add(elm.Inductor().down().label("$L ↔ m$", loc="bot"))
            drawing.add(elm.Capacitor().left().label("$C ↔ 1/k$", loc="bot"))
        else:
            drawing.add(elm.SourceI().up().label("$i_s ↔ f$", loc="bot"))
            drawing.add(elm.Line().right())
            drawing.push()
            drawing.add(elm.Resistor().down().label("$R ↔ 1/b$", loc="bot"))
            drawing.add(elm.Line().left())
            drawing.pop()
            drawing.add(elm.Line().right())
            drawing.push()
            drawing.add(elm.Inductor().down().label("$L ↔ 1/k$", loc="bot"))
            drawing.add(elm.Line().left())
            drawing.pop()
            drawing.add(elm.Line().right())
            drawing.add(elm.Capacitor().down().label("$C ↔ m$", loc="bot"))
            drawing.add(elm.Line().left())
        drawing.draw(show=False)
        ax.set_aspect("equal")
        ax.autoscale()
        ax.margins(0.12)

    # ------------------------------------------------------------------ controls
    def set_analogy(self, analogy: str) -> None:
        """Switch between the "force-voltage" and "force-current" analogies."""
        if analogy not in TARGETS:
            raise ValueError(f"analogy must be one of {', '.join(TARGETS)}, got {analogy!r}")
        self._held = True
        try:
            self.analogy_buttons.value = analogy
        finally:
            self._held = False
        self._draw_schematic(analogy)
        self._limits = {}
        self._render()

    def apply(self, excitation: str) -> None:
        """Press a button: a unit 'step' or 'impulse' into both systems; play from the start."""
        self._start("excitation", excitation, EXCITATIONS)

    def _render_values(self, values: dict[str, float]) -> None:
        self._render(values)

    def _on_visibility(self):
        self.lines["mechanical"].set_visible(self.show_mechanical.value)
        self.lines["electrical"].set_visible(self.show_electrical.value)
        self.blitter.update()

    # ------------------------------------------------------------------ drawing
    @plot_first
    def _render(self, values: dict[str, float] | None = None) -> None:
        """Draw the sliders' values, or ``values`` (SI units) in their place."""
        values = values or self.slider_values()
        analogy = self.analogy_buttons.value
        needed = analysis.time_window(values["wn"], values["zeta"])
        span = self._limits.get("span")
        span = span if span and needed <= span <= 3 * needed else None
        r = self.response_data = analog_responses(values["wn"], values["zeta"], analogy,
                                                  self.excitation, span)
        scale, unit = self._time = time_unit(r.span)
        self.lines["mechanical"].set_data(r.timepts / scale, r.x)
        self.lines["electrical"].set_data(r.timepts / scale, r.y)
        limits = {"span": r.span, "y": keep_or_rescale(self._limits.get("y"),
                                                       1.1 * np.abs(r.x).max()),
                  "bar": keep_or_rescale(self._limits.get("bar"), 1.1 * np.abs(r.bar).max()),
                  "analogy": analogy}
        rescaled = limits != self._limits
        if rescaled:
            self.blitter.new_axes()
        self._limits = limits
        self.panel_html.value = self._panel(r)
        self._place(self.frame)
        if rescaled:
            self.ax.set_xlim(0, r.span / scale)
            self.ax.set_ylim(-limits["y"], limits["y"])
            self.ax.set_xlabel(f"time t [{unit}]", fontsize=9)
            quantity = "charge q [C]" if r.electrical_output == "q" else \
                "flux linkage λ [Wb]"
            self.lines["electrical"].set_label(f"electrical: {quantity}")
            self.legend.remove()
            self.legend = self.ax.legend(loc="upper right", fontsize=8)
            self.bar_ax.set_ylim(-limits["bar"], limits["bar"])
            self.bar_ax.set_title("$v_C$" if r.capacitor_voltage == "v_C" else "$v$",
                                  fontsize=9)
            self.blitter.full_redraw()
        else:
            self.blitter.update()

    def _place(self, frame: int) -> None:
        r = self.response_data
        i = self.frame_index(frame)
        t = r.timepts[i] / self._time[0]
        force = 1.0 if r.excitation == "step" or frame == 0 else 0.0
        self.drawing.place(1.6 * r.x[i] / self._limits["y"], 10 * force)
        self.bar.set_height(r.bar[i])
        self.cursor.set_xdata([t, t])

    def _panel(self, r: AnalogResponses) -> str:
        mech, elec = r.mechanical, r.electrical
        target = type(elec)
        source = analog_signal(MassSpringDamper, target, "f", r.analogy)
        rows = [(a, b) for a, b in mapping_rows(MassSpringDamper, target, r.analogy)]
        mapping = "".join(f"<tr><td>{math_html(a)}</td><td>↔</td><td>{math_html(b)}</td></tr>"
                          for a, b in rows)
        values = html_table([
            ("mechanical", f"m = {mech.m:.4g} kg, b = {mech.b:.4g} N·s/m, k = {mech.k:.4g} N/m"),
            ("electrical", ", ".join(f"{n} = {getattr(elec, n):.4g} {u}" for n, u in
                                     (("R", "Ω"), ("L", "H"), ("C", "F")))),
            ("ω<sub>n</sub>", f"{mech.wn:.4g} rad/s (mechanical), {elec.wn:.4g} rad/s "
                              "(electrical)"),
            ("ζ", f"{mech.zeta:.4g} (mechanical), {elec.zeta:.4g} (electrical)"),
        ])
        out = "<i>Q</i>" if r.electrical_output == "q" else "<i>Λ</i>"
        src = "<i>V</i><sub>in</sub>" if source == "v_in" else "<i>I</i><sub>s</sub>"
        tfs = ("<p style='font-size:14px'>"
               f"{fraction('<i>X</i>(<i>s</i>)', '<i>F</i>(<i>s</i>)')} = "
               f"{tf_html(mech, 'x', 'f')}&emsp;&emsp;"
               f"{fraction(out + '(<i>s</i>)', src + '(<i>s</i>)')} = "
               f"{tf_html(elec, r.electrical_output, source)}</p>")
        name = "force-voltage (impedance)" if r.analogy == "force-voltage" else \
            "force-current (mobility)"
        return (f"<b>{name} analogy</b><table style='font-size:12px'>{mapping}</table>"
                f"{values}{tfs}")

    @property
    def readouts(self) -> dict:
        """The numbers shown for the current state (SI units)."""
        r = self.response_data
        i = self.frame_index(self.frame)
        return {"analogy": r.analogy, "excitation": r.excitation,
                "m": r.mechanical.m, "b": r.mechanical.b, "k": r.mechanical.k,
                "R": r.electrical.R, "L": r.electrical.L, "C": r.electrical.C,
                "wn_mechanical": r.mechanical.wn, "wn_electrical": r.electrical.wn,
                "zeta_mechanical": r.mechanical.zeta, "zeta_electrical": r.electrical.zeta,
                "span": r.span, "time": r.timepts[i], "x": r.x[i], "y": r.y[i],
                "capacitor_voltage": r.bar[i]}

    # ------------------------------------------------------------------ display
    @property
    def widget(self) -> widgets.Widget:
        canvas = self.blitter.widget
        buttons = widgets.HBox([self.step_button, self.impulse_button])
        toggles = widgets.HBox([self.show_mechanical, self.show_electrical])
        controls = widgets.VBox([self.analogy_buttons, *self.sliders.values(), buttons,
                                 toggles, widgets.HBox([self.play, self.frame_slider])])
        return widgets.VBox([canvas, side_by_side(controls, self.panel_html)])

    def __repr__(self) -> str:
        r = self.response_data
        return (f"Analogous Systems Comparison ({r.analogy}): {r.mechanical!r} ↔ "
                f"{r.electrical!r}; ωn = {r.mechanical.wn:.4g} rad/s, "
                f"ζ = {r.mechanical.zeta:.4g}")

    def animation_html(self, frames: int = 30) -> str:
        """The mass and the capacitor-voltage bar moving together, without a kernel."""
        fig = Figure(figsize=(5.0, 1.9), dpi=72)
        drawing = MassSpringDrawing(fig.add_axes((0, 0, 0.8, 0.86)))
        bar_ax = fig.add_axes((0.86, 0.1, 0.06, 0.7))
        bar_ax.set_xticks([])
        bar_ax.set_ylim(-self._limits["bar"], self._limits["bar"])
        bar = bar_ax.add_patch(Rectangle((0.15, 0), 0.7, 0, color="#ff7f0e"))
        label = fig.text(0.02, 0.9, "", fontsize=9)
        r = self.response_data

        def draw(n):
            i = round(n * (len(r.timepts) - 1) / (frames - 1))
            drawing.place(1.6 * r.x[i] / self._limits["y"],
                          10.0 if r.excitation == "step" or n == 0 else 0.0)
            bar.set_height(r.bar[i])
            label.set_text(f"{r.analogy}: t = {r.timepts[i]:.2f} s")
            return [*drawing.artists, bar, label]

        return kernel_free_animation(fig, draw, frames)

    def static_html(self) -> str:
        """The microsim as it stands, as HTML that needs no kernel: picture and animation."""
        return static_panel(self.blitter.png(), self.panel_html.value) + self.animation_html()
