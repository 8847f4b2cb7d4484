"""Microsim: Analogous Systems Comparison.

* the models, :class:`ctrlmodels.MassSpringDamper` and its electrical analog
  from :func:`ctrlmodels.analog` (a series RLC under the force-voltage analogy,
  a parallel RLC under the force-current one);
* :func:`analog_responses`, both responses computed each from its own model;
* :class:`AnalogComparison`, the widget the browser draws (``js/analog_comparison.js``):
  the mass and the circuit moving together in real time over their overlaid responses.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import re

import numpy as np
import schemdraw
import schemdraw.elements as elm
import sympy
import traitlets
from matplotlib.figure import Figure
from sympy.printing.jscode import jscode

from .. import analysis
from ..analogies import analog, analog_signal, correspondence, mapping_rows
from ..derivation import _monic_transfer_function, parameter_symbols
from ..electrical import ParallelRLC, SeriesRLC
from ..exercises.exercise import latex_to_text
from ..mechanical import MassSpringDamper
from ._browser import Choice, Microsim, Parameter
from ._codegen import constants, state_space_js, transfer_function_js
from ._view import new_figure, nice_ceiling, time_unit
from .msd_simulator import MassSpringDrawing

MASS = 1.0                     # [kg]; ωn and ζ set b and k
DEFAULTS = {"wn": 5.0, "zeta": 0.2}
RANGES = {"wn": (1.0, 20.0), "zeta": (0.0, 2.0)}
STEPS = {"wn": 0.1, "zeta": 0.01}          # the sliders' steps
TARGETS = {"force-voltage": SeriesRLC, "force-current": ParallelRLC}
NAMES = {"force-voltage": "force-voltage (impedance)", "force-current": "force-current (mobility)"}
EXCITATIONS = ("step", "impulse")
POINTS = 601
SPEED = 1.0                    # model seconds per second on screen: real time
# the circuit's signal drawn as the moving bar: the analog of the position, up to a factor
BAR = {"force-voltage": "v_C", "force-current": "lambda"}
BAR_NAMES = {"v_C": "capacitor voltage v_C = q/C (∝ charge q)",
             "lambda": "flux linkage λ = ∫v dt (the integral of the node voltage)"}


@dataclasses.dataclass(frozen=True)
class AnalogResponses:
    """The mechanical position and its electrical counterpart after the same input."""

    analogy: str
    mechanical: MassSpringDamper
    electrical: SeriesRLC | ParallelRLC
    electrical_output: str        # "q" (charge) or "lambda" (flux linkage)
    source: str                   # "v_in" or "i_s"
    bar_signal: str               # the electrical signal shown as the moving bar
    excitation: str
    timepts: np.ndarray           # [s]
    x: np.ndarray                 # mass position [m]
    y: np.ndarray                 # charge [C] or flux linkage [Wb]
    bar: np.ndarray               # capacitor voltage [V] or flux linkage [Wb]
    span: float                   # [s]


def _response(model, output, input, excitation, timepts):
    num, den = model.coefficients(output, input)
    if excitation == "impulse":                     # impulse of G = step of s·G
        num = np.append(num, 0.0)
    return analysis.step_of(num, den, timepts)


def analog_responses(wn: float, zeta: float, analogy: str = "force-voltage",
                     excitation: str = "step", span: float | None = None,
                     points: int = POINTS) -> AnalogResponses:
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
    if span is None:
        span = nice_ceiling(analysis.time_window(wn, zeta))
    timepts = np.linspace(0.0, span, points)
    return AnalogResponses(
        analogy=analogy, mechanical=mechanical, electrical=electrical,
        electrical_output=output, source=source, bar_signal=BAR[analogy],
        excitation=excitation, timepts=timepts,
        x=_response(mechanical, "x", "f", excitation, timepts),
        y=_response(electrical, output, source, excitation, timepts),
        bar=_response(electrical, BAR[analogy], source, excitation, timepts), span=span)


SUPERSCRIPTS = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")


def polynomial_text(coefficients) -> str:
    """Coefficients in s, highest power first, as text: [1, 2, 25] -> "s² + 2 s + 25"
    (four significant figures, zero terms left out)."""
    n, terms = len(coefficients) - 1, []
    for k, a in enumerate(coefficients):
        if a == 0:
            continue
        power = n - k
        s = "" if power == 0 else "s" if power == 1 else "s" + str(power).translate(SUPERSCRIPTS)
        terms.append(f"{'' if a == 1 and s else format(a, '.4g')} {s}".strip())
    return " + ".join(terms).replace("+ -", "− ") or "0"


def tf_text(model, output: str, input: str) -> str:
    """A model's transfer function output/input as text, "num / (den)", monic."""
    num, den = model.coefficients(output, input)
    return f"{polynomial_text(num)} / ({polynomial_text(den)})"


def tf_label(analogy: str) -> str:
    target = TARGETS[analogy]
    out = {"q": "Q", "lambda": "Λ"}[analog_signal(MassSpringDamper, target, "x", analogy)]
    src = {"v_in": "V_in", "i_s": "I_s"}[analog_signal(MassSpringDamper, target, "f", analogy)]
    return f"{out}(s)/{src}(s)"


def value_text(value: float, unit: str) -> str:
    return "∞ (open)" if value == math.inf else f"{value:.4g} {unit}"


def readout_rows(r: AnalogResponses) -> list[tuple[str, str]]:
    """The panel, (label, value) as plain text, as the page shows it."""
    mech, elec = r.mechanical, r.electrical
    return [
        ("analogy", NAMES[r.analogy]),
        ("mechanical", f"m = {mech.m:.4g} kg, b = {mech.b:.4g} N·s/m, k = {mech.k:.4g} N/m"),
        ("electrical", f"R = {value_text(elec.R, 'Ω')}, L = {elec.L:.4g} H, C = {elec.C:.4g} F"),
        ("ωn", f"{mech.wn:.4g} rad/s (mechanical), {elec.wn:.4g} rad/s (electrical)"),
        ("ζ", f"{mech.zeta:.4g} (mechanical), {elec.zeta:.4g} (electrical)"),
        ("X(s)/F(s)", tf_text(mech, "x", "f")),
        (tf_label(r.analogy), tf_text(elec, r.electrical_output, r.source)),
        ("moving bar", BAR_NAMES[r.bar_signal]),
    ]


def math_html(text: str) -> str:
    """The simple inline ``$...$`` math of the analogy tables as HTML (no MathJax):
    sub- and superscripts as tags, commands such as ``\\lambda`` by ``latex_to_text``."""
    def one(match):
        body = re.sub(r"\^\{([^{}]*)\}|\^(\w)", r"<sup>\1\2</sup>", match.group(1))
        body = re.sub(r"_\{([^{}]*)\}|_(\w)", r"<sub>\1\2</sub>", body)
        return f"<i>{latex_to_text(body)}</i>"
    return re.sub(r"\$([^$]+)\$", one, text)


def mapping_html(analogy: str) -> str:
    """The analogy's mapping table (signals, then parameters) as HTML."""
    rows = mapping_rows(MassSpringDamper, TARGETS[analogy], analogy)
    return ("<table class='mapping'>" + "".join(
        f"<tr><td>{math_html(a)}</td><td>↔</td><td>{math_html(b)}</td></tr>" for a, b in rows)
        + "</table>")


def mechanical_from_wn_zeta_js() -> str:
    """``({wn, zeta, m}) => ({m, b, k})``: b and k solved by sympy from the mass-spring-
    damper's monic denominator s² + (b/m) s + k/m = s² + 2ζωn s + ωn²."""
    m, b, k = parameter_symbols(MassSpringDamper).values()
    wn, zeta = sympy.symbols("wn zeta", positive=True)
    _, (_, a1, a0) = _monic_transfer_function(MassSpringDamper.laws(), "f", "x")
    solution = sympy.solve([a1 - 2 * zeta * wn, a0 - wn**2], [b, k], dict=True)
    if len(solution) != 1:
        raise ArithmeticError(f"b, k not determined by wn, zeta: {solution}")
    return (f"({{wn, zeta, m}}) => ({{m, b: {jscode(solution[0][b])}, "
            f"k: {jscode(solution[0][k])}}})")


def parameter_mapping(analogy: str) -> dict[str, list]:
    """Target parameter -> [mechanical parameter, reciprocal?], from the correspondence."""
    c, _ = correspondence(MassSpringDamper, TARGETS[analogy], analogy)
    return {target: [source, reciprocal] for source, (target, reciprocal) in c.parameters.items()}


class AnalogComparison(Microsim):
    """Analogous Systems Comparison: a mass-spring-damper and its electrical analog.

    Parameters
    ----------
    wn : float
        Natural frequency [rad/s] both systems share, 1 to 20.
    zeta : float
        Damping ratio both share, 0 to 2.
    analogy : str
        "force-voltage" (a series RLC) or "force-current" (a parallel RLC).
    excitation : str
        "step" or "impulse": a unit input into both systems.

    The browser draws it (``js/analog_comparison.js``) and plays both systems in real
    time.  ``update(wn=..., zeta=...)``, ``set_analogy(name)`` and ``apply("step")`` /
    ``apply("impulse")`` drive it from code; ``show_mechanical`` and
    ``show_electrical`` switch the curves; ``readouts`` holds the numbers shown.
    """

    SCRIPT = "analog_comparison.js"
    LIBRARY_EXTRA = ("mechanical_drawing.js",)
    wn = Parameter(DEFAULTS["wn"], *RANGES["wn"], "rad/s")
    zeta = Parameter(DEFAULTS["zeta"], *RANGES["zeta"], "")
    analogy = Choice("force-voltage", TARGETS)
    excitation = Choice("step", EXCITATIONS)
    show_mechanical = traitlets.Bool(True).tag(sync=True)
    show_electrical = traitlets.Bool(True).tag(sync=True)
    SWITCHES = ("analogy", "excitation", "show_mechanical", "show_electrical")

    def __init__(self, **values):
        switches = {name: values.pop(name) for name in self.SWITCHES if name in values}
        super().__init__(**values)
        for name, value in switches.items():
            setattr(self, name, value)

    @classmethod
    def physics(cls) -> str:
        return constants(
            "PHYSICS", mechanical=mechanical_from_wn_zeta_js(),
            ssMechanical=state_space_js(MassSpringDamper, ("x",)),
            tfMechanical=transfer_function_js(MassSpringDamper, "f", "x"),
            ssSeries=state_space_js(SeriesRLC, ("q", BAR["force-voltage"])),
            tfSeries=transfer_function_js(SeriesRLC, "v_in", "q"),
            ssParallel=state_space_js(ParallelRLC, ("lambda", BAR["force-current"])),
            tfParallel=transfer_function_js(ParallelRLC, "i_s", "lambda"))

    def settings(self) -> dict:
        analogies = {}
        for analogy in TARGETS:
            r = analog_responses(self.wn, self.zeta, analogy, self.excitation)
            analogies[analogy] = {
                "circuit": "Series" if TARGETS[analogy] is SeriesRLC else "Parallel",
                "mapping": parameter_mapping(analogy), "mapping_html": mapping_html(analogy),
                "schematic": schematic_template(analogy), "name": NAMES[analogy],
                "readout_labels": [label for label, _ in readout_rows(r)],
                "bar_name": BAR_NAMES[BAR[analogy]], "bar_label": BAR_LABELS[analogy],
                "curve_label": CURVE_LABELS[analogy], "input": INPUT_LABELS[analogy]}
        return {**super().settings(), "mass": MASS, "steps": STEPS, "points": POINTS,
                "speed": SPEED, "analogies": analogies, "speed_note": SPEED_NOTE,
                "tolerance": analysis.ZETA_TOLERANCE}

    def state_values(self) -> dict:
        return {**self.values(), **{name: getattr(self, name) for name in self.SWITCHES}}

    def set_analogy(self, analogy: str) -> None:
        """Switch between the "force-voltage" and "force-current" analogies."""
        self.analogy = analogy

    def apply(self, excitation: str) -> None:
        """Press a button: a unit "step" or "impulse" into both systems (the page plays it)."""
        self.excitation = excitation

    @property
    def response_data(self) -> AnalogResponses:
        return analog_responses(self.wn, self.zeta, self.analogy, self.excitation)

    @property
    def readouts(self) -> dict:
        """The numbers shown for the current state (SI units)."""
        r = self.response_data
        return {"analogy": r.analogy, "excitation": r.excitation,
                "m": r.mechanical.m, "b": r.mechanical.b, "k": r.mechanical.k,
                "R": r.electrical.R, "L": r.electrical.L, "C": r.electrical.C,
                "wn_mechanical": r.mechanical.wn, "wn_electrical": r.electrical.wn,
                "zeta_mechanical": r.mechanical.zeta, "zeta_electrical": r.electrical.zeta,
                "span": r.span}

    def readout_rows(self) -> list[tuple[str, str]]:
        """The panel's rows, (label, text), as the page shows them."""
        return readout_rows(self.response_data)

    def __repr__(self) -> str:
        r = self.response_data
        return (f"Analogous Systems Comparison ({r.analogy}): {r.mechanical!r} ↔ "
                f"{r.electrical!r}; ωn = {r.mechanical.wn:.4g} rad/s, "
                f"ζ = {r.mechanical.zeta:.4g}")

    def alt_text(self) -> str:
        r = self.response_data
        return (f"A 1 kg mass-spring-damper and its {NAMES[r.analogy]} analog, a "
                f"{'series' if r.analogy == 'force-voltage' else 'parallel'} RLC circuit, "
                f"with ωn = {r.mechanical.wn:.4g} rad/s and ζ = {r.mechanical.zeta:.4g}: the "
                f"position x and the {CURVE_LABELS[r.analogy]} after a unit {r.excitation} "
                f"lie on one curve over {r.span:.3g} s.")

    def static_figure(self) -> Figure:
        """The two systems and their overlaid responses (no JavaScript needed)."""
        r = self.response_data
        fig = new_figure((7.6, 5.0))
        drawing = MassSpringDrawing(fig.add_axes((0.0, 0.64, 0.42, 0.34)))
        drawing.place(1.6 * r.x[-1] / (1.1 * np.abs(r.x).max()),
                      10.0 if r.excitation == "step" else 0.0)
        draw_schematic(fig.add_axes((0.46, 0.64, 0.5, 0.34)), r.analogy)
        rows = [f"{label}: {value}" for label, value in readout_rows(r)]
        fig.text(0.02, 0.62, "\n".join(rows[:4]), va="top", fontsize=8, family="DejaVu Sans")
        fig.text(0.55, 0.62, "\n".join(rows[4:7]), va="top", fontsize=8, family="DejaVu Sans")
        ax = fig.add_axes((0.08, 0.1, 0.88, 0.34))
        scale, unit = time_unit(r.span)
        ax.plot(r.timepts / scale, r.x, lw=4, color="#1f77b4", alpha=0.55,
                label="mechanical: position x [m]")
        ax.plot(r.timepts / scale, r.y, "--", lw=1.8, color="#d62728",
                label=f"electrical: {CURVE_LABELS[r.analogy]}")
        ax.set(xlim=(0, r.span / scale), xlabel=f"time t [{unit}]")
        ax.axhline(0, color="0.5", lw=0.8)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
        return fig


SPEED_NOTE = "Plays in real time: one second on screen is one second of the model."
CURVE_LABELS = {"force-voltage": "charge q [C]", "force-current": "flux linkage λ [Wb]"}
BAR_LABELS = {"force-voltage": "v_C [V]", "force-current": "λ [Wb]"}
INPUT_LABELS = {"force-voltage": "v_in: 1 V", "force-current": "i_s: 1 A"}


@functools.cache
def schematic_template(analogy: str) -> str:
    """The analog circuit (schemdraw) as inline SVG; each value an empty
    ``<tspan data-value="R">`` for the view to fill in."""
    d = schemdraw.Drawing(canvas="svg", show=False)
    d.config(unit=2.2, fontsize=12, lw=1.2)
    if analogy == "force-voltage":
        d.add(elm.SourceV().up().label("v_in ↔ f", loc="bot"))
        d.add(elm.Resistor().right().label("R = @R@ ↔ b"))
        d.add(elm.Inductor().down().label("L = @L@ ↔ m", loc="bot"))
        d.add(elm.Capacitor().left().label("C = @C@ ↔ 1/k", loc="bot"))
    else:                       # one branch per element, labels on two lines
        d.config(fontsize=15)
        gap = 3.0
        d.add(elm.SourceI().up().label("i_s ↔ f", loc="top"))
        for name, partner in (("R", "1/b"), ("L", "1/k"), ("C", "m")):
            d.add(elm.Line().right(gap))
            if name != "C":
                d.push()
            element = {"R": elm.Resistor, "L": elm.Inductor, "C": elm.Capacitor}[name]
            d.add(element().down().label([f"{name} = @{name}@", f"↔ {partner}"], loc="bot",
                                         ofst=0.15))
            d.add(elm.Line().left(gap))
            if name != "C":
                d.pop()
    svg = d.get_imagedata("svg").decode()
    x, y, w, h = map(float, re.search(r'viewBox="([^"]+)"', svg).group(1).split())
    pad = 50
    svg = re.sub(r'(height|width)="[^"]+" viewBox="[^"]+"',
                 f'viewBox="{x - pad} {y - 6} {w + 2 * pad} {h + 12}"', svg, count=1)
    for name in "RLC":
        svg = svg.replace(f"@{name}@", f'<tspan data-value="{name}"></tspan>')
    kind = "series" if analogy == "force-voltage" else "parallel"
    return svg.replace("<svg ", f'<svg class="schematic" role="img" aria-label="The {kind} '
                       'RLC analog circuit with its component values" ', 1)


def draw_schematic(ax, analogy: str) -> None:
    """The analog circuit into a matplotlib axes, for the static picture."""
    ax.set_axis_off()
    drawing = schemdraw.Drawing(canvas=ax, show=False)
    drawing.config(unit=2.0, fontsize=9, lw=1.2)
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
