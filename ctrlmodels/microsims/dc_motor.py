"""Microsim: DC Motor Model Visualization.

* the model, :class:`ctrlmodels.DCMotor` (and its :meth:`~ctrlmodels.DCMotor.simplified` form);
* :func:`motor_response`, parameters and scenario in, signals and readouts out;
* :class:`DCMotorSimulator`, sliders, a La toggle, step buttons and a Play control over
  one figure: the armature circuit with its current, the turning rotor and load, and
  plots of current, speed, voltage and torque.
"""

from __future__ import annotations

import dataclasses
import math

import ipywidgets as widgets
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle, FancyArrow, Rectangle
from scipy.integrate import cumulative_trapezoid

from .. import analysis
from ..electromechanical import DCMotor
from ._view import (Blitter, MicrosimView, float_slider, html_table, keep_or_rescale,
                    kernel_free_animation, new_figure, nice_ceiling, plot_first, side_by_side,
                    static_panel, time_unit)

DEFAULTS = {"V": 12.0, "J": 0.01, "Ra": 1.0, "Kt": 0.05}
RANGES = {"V": (0.0, 24.0), "J": (0.001, 0.1), "Ra": (0.5, 5.0), "Kt": (0.01, 0.1)}
LA = 5e-3            # armature inductance [H] when included
B = 1e-3             # viscous friction [N·m·s/rad]
LOAD_TORQUE = 0.1    # load-torque step [N·m]
FRAMES = 121
SCENARIOS = ("voltage", "load")


def motor(V: float, J: float, Ra: float, Kt: float) -> DCMotor:
    """The microsim's motor: Ke = Kt (SI units), La = LA, B = B; V is the applied step [V]."""
    return DCMotor(Ra=Ra, La=LA, Kt=Kt, Ke=Kt, J=J, B=B)


@dataclasses.dataclass(frozen=True)
class MotorResponse:
    """Signals of the motor after the voltage step (and the load step, if any)."""

    model: DCMotor
    include_La: bool
    scenario: str
    timepts: np.ndarray        # [s]
    v_a: np.ndarray            # [V]
    tau_L: np.ndarray          # [N·m]
    i_a: np.ndarray            # [A]
    omega: np.ndarray          # [rad/s]
    theta: np.ndarray          # [rad]
    span: float                # [s]
    load_time: float | None    # [s]

    @property
    def e_b(self) -> np.ndarray:
        """Back-EMF [V]."""
        return self.model.back_emf(self.omega)

    @property
    def torque(self) -> np.ndarray:
        """Motor torque [N·m]."""
        return self.model.torque(self.i_a)

    @property
    def power(self) -> dict[str, np.ndarray]:
        """Power flows [W] (see :meth:`ctrlmodels.DCMotor.power`)."""
        return self.model.power(self.v_a, self.i_a, self.omega)


def motor_response(model: DCMotor, V: float, include_La: bool = True, scenario: str = "voltage",
                   span: float | None = None, points: int = 801) -> MotorResponse:
    """Response from rest to a V-volt step at t = 0; with ``scenario="load"`` a
    LOAD_TORQUE step follows at half the span.  Closed forms of the model's own
    transfer functions (:func:`ctrlmodels.analysis.step_of`), superposed."""
    if scenario not in SCENARIOS:
        raise ValueError(f"scenario must be one of {', '.join(SCENARIOS)}, got {scenario!r}")
    plant = model if include_La else model.simplified()
    if span is None:
        span = nice_ceiling(10 / min(abs(p.real) for p in plant.poles() if p.real < 0))
    timepts = np.linspace(0.0, span, points)
    load_time = span / 2 if scenario == "load" else None
    signals = {}
    for name in ("i_a", "omega"):
        signals[name] = V * analysis.step_of(*plant.coefficients(name, "v_a"), timepts)
        if load_time is not None:
            after = np.clip(timepts - load_time, 0, None)
            signals[name] += LOAD_TORQUE * np.where(
                timepts >= load_time,
                analysis.step_of(*plant.coefficients(name, "tau_L"), after), 0.0)
    tau_L = np.where(timepts >= load_time, LOAD_TORQUE, 0.0) if load_time else \
        np.zeros_like(timepts)
    theta = cumulative_trapezoid(signals["omega"], timepts, initial=0.0)
    return MotorResponse(model=model, include_La=include_La, scenario=scenario,
                         timepts=timepts, v_a=np.full_like(timepts, V), tau_L=tau_L,
                         i_a=signals["i_a"], omega=signals["omega"], theta=theta, span=span,
                         load_time=load_time)


class MotorDrawing:
    """Armature circuit (source, Ra, La, back-EMF) and rotor with load disk and damper.

    ``place(angle, current)`` turns the shaft indicator to ``angle`` [rad] and
    sizes the current arrow by ``current`` in [-1, 1] (a fraction of the largest).
    """

    def __init__(self, ax, include_La: bool = True):
        self.ax = ax
        ax.set_xlim(-0.3, 10.3)
        ax.set_ylim(-0.6, 3.6)
        ax.set_aspect("equal")
        ax.set_axis_off()
        k = {"color": "k", "lw": 1.4}
        ax.plot([0.5, 0.5, 4.5, 4.5, 0.5, 0.5], [1.9, 3.0, 3.0, 0.0, 0.0, 1.1], **k)   # loop
        ax.add_patch(Circle((0.5, 1.5), 0.4, fill=False, **k))                       # source
        ax.text(0.5, 1.5, "+\n−", ha="center", va="center", fontsize=8)
        ax.text(-0.1, 1.5, "$v_a$", ha="right", va="center", fontsize=10)
        zig = np.linspace(1.3, 2.5, 9)
        ax.add_patch(Rectangle((1.3, 2.95), 1.2, 0.1, fc="w", ec="w", zorder=1))
        ax.plot(np.r_[1.1, zig, 2.7], np.r_[3.0, 3.0 + 0.15 * np.array(
            [0, 1, -1, 1, -1, 1, -1, 1, 0]), 3.0], zorder=2, **k)                      # Ra
        ax.text(1.9, 3.3, "$R_a$", ha="center", fontsize=10)
        coil_x = 3.0 + 0.3 * np.arange(4)
        self.inductor = [ax.add_patch(Rectangle((x, 2.95), 0.3, 0.1, fc="w", ec="w", zorder=1))
                         for x in coil_x]
        theta = np.linspace(0, np.pi, 20)
        self.coils = [ax.plot(x + 0.15 - 0.15 * np.cos(theta), 3.0 + 0.18 * np.sin(theta),
                              zorder=2, **k)[0] for x in coil_x]
        self.la_label = ax.text(3.6, 3.35, "$L_a$", ha="center", fontsize=10)
        ax.add_patch(Circle((4.5, 1.5), 0.4, fill=False, **k))                       # back-EMF
        ax.add_patch(Rectangle((4.08, 1.1), 0.84, 0.8, fc="w", ec="none", zorder=1))
        ax.add_patch(Circle((4.5, 1.5), 0.4, fill=False, zorder=2, **k))
        ax.text(4.5, 1.5, "+\n−", ha="center", va="center", fontsize=8, zorder=3)
        ax.text(3.95, 1.5, "$e_b = K_e\\omega$", ha="right", va="center", fontsize=9)
        self.current = ax.add_patch(FancyArrow(1.0, 0.0, 1.0, 0, width=0.08, head_width=0.3,
                                               head_length=0.25, color="#d62728", zorder=4))
        ax.text(2.2, -0.45, "armature current $i_a$", ha="center", fontsize=8, color="#d62728")
        ax.plot([4.9, 6.3], [1.5, 1.5], color="0.3", lw=4)                            # shaft
        ax.add_patch(Rectangle((5.4, 1.0), 0.9, 1.0, fc="0.85", ec="k", lw=1.2))     # motor
        ax.text(5.85, 1.5, "M", ha="center", va="center", fontsize=11)
        ax.plot([6.3, 7.2], [1.5, 1.5], color="0.3", lw=4)
        ax.add_patch(Circle((8.2, 1.5), 1.0, fc="#c6dbef", ec="k", lw=1.4))         # load J
        ax.text(8.2, 2.75, "load $J$", ha="center", fontsize=9)
        ax.plot([9.2, 9.9, 9.9], [1.5, 1.5, 0.2], **k)                                # damper
        ax.add_patch(Rectangle((9.7, 0.45), 0.4, 0.6, fill=False, **k))
        ax.text(10.2, 0.75, "$B$", fontsize=9, va="center")
        self.indicator, = ax.plot([8.2, 8.2], [1.5, 2.4], color="#08306b", lw=3,
                                  solid_capstyle="round")
        self.artists = [self.current, self.indicator]
        self.show_inductance(include_La)
        self.place(0.0, 0.0)

    def show_inductance(self, include: bool) -> None:
        """Draw La as a coil, or as a plain wire (neglected)."""
        for coil in self.coils:
            coil.set_visible(include)
        for cover in self.inductor:
            cover.set_visible(include)
        self.la_label.set_text("$L_a$" if include else "$L_a$ neglected")

    def place(self, angle: float, current: float) -> None:
        self.indicator.set_data([8.2, 8.2 + 0.9 * math.sin(angle)],
                                [1.5, 1.5 + 0.9 * math.cos(angle)])
        length = 2.4 * current
        self.current.set_data(x=2.5 - length / 2, y=0.0, dx=length, dy=0.0)
        self.current.set_visible(abs(current) > 1e-3)


class DCMotorSimulator(MicrosimView):
    """DC Motor Model Visualization: voltage, inertia, resistance and torque constant
    on sliders; La on a toggle; voltage and load-torque steps; a Play control.

    ``update(V=..., J=..., Ra=..., Kt=...)`` moves sliders from code,
    ``apply("voltage")`` / ``apply("load")`` presses a button,
    ``set_inductance(False)`` flips the toggle, ``show_frame(i)`` shows frame i;
    ``readouts`` holds the numbers shown for the current frame.
    """

    RANGES = RANGES
    READOUTS = ("readout_html",)
    FRAMES = FRAMES

    def __init__(self, **values: float):
        values = {**DEFAULTS, **values}
        for name, value in values.items():
            self.check_range(name, value)
        self.sliders = {
            "V": float_slider("V_a [V]", values["V"], *RANGES["V"], 0.5),
            "J": float_slider("J [kg·m²]", values["J"], *RANGES["J"], 0.001, ".3f"),
            "Ra": float_slider("R_a [Ω]", values["Ra"], *RANGES["Ra"], 0.05),
            "Kt": float_slider("K_t [N·m/A]", values["Kt"], *RANGES["Kt"], 0.001, ".3f"),
        }
        self.la_toggle = widgets.ToggleButton(value=True, description="include L_a",
                                              tooltip="include or neglect the armature inductance")
        self.voltage_button = widgets.Button(description="Step voltage", icon="bolt")
        self.load_button = widgets.Button(description="Load-torque step", icon="weight-hanging")
        self._make_player()
        self.readout_html = widgets.HTML()
        self.scenario = "voltage"
        self.frame = FRAMES - 1
        self._limits = {}
        self._build_figure()
        self._render()
        self._watch_sliders()
        self.la_toggle.observe(lambda change: self.set_inductance(change["new"]), names="value")
        self.voltage_button.on_click(lambda _: self.apply("voltage"))
        self.load_button.on_click(lambda _: self.apply("load"))

    # ------------------------------------------------------------------ figure
    def _build_figure(self):
        fig = self.fig = new_figure((7.6, 4.6))
        self.drawing = MotorDrawing(fig.add_axes((0.02, 0.6, 0.96, 0.39)))
        grid = [(0.08, 0.36), (0.58, 0.36), (0.08, 0.09), (0.58, 0.09)]
        labels = [("i_a", "current $i_a$ [A]"), ("omega", "speed $\\omega$ [rad/s]"),
                  ("v_a", "voltage $v_a$ [V]"), ("torque", "torque [N·m]")]
        self.axes, self.lines, self.cursors, self.dots = {}, {}, [], []
        for (x, y), (name, label) in zip(grid, labels, strict=True):
            ax = self.axes[name] = fig.add_axes((x, y, 0.4, 0.18))
            ax.set_title(label, fontsize=8, loc="left", pad=2)
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
            ax.axhline(0, color="0.5", lw=0.7)
            self.lines[name], = ax.plot([], [], lw=1.8)
            self.cursors.append(ax.axvline(0, color="k", lw=0.8))
            self.dots.append(ax.plot([], [], "o", ms=4, color="k")[0])
        self.lines["tau_L"], = self.axes["torque"].plot([], [], "--", lw=1.4, color="0.3",
                                                         label="load $\\tau_L$")
        self.axes["torque"].legend(fontsize=7, loc="best")
        for name in ("i_a", "omega"):
            self.axes[name].tick_params(labelbottom=False)
            self.axes[name].sharex(self.axes["v_a"])
        self.blitter = Blitter(fig, self.lines.values(),
                               fast=[*self.drawing.artists, *self.cursors, *self.dots])

    # ------------------------------------------------------------------ controls
    def set_inductance(self, include: bool) -> None:
        """Include (True) or neglect (False) the armature inductance."""
        self.la_toggle.value = bool(include)
        self.drawing.show_inductance(self.la_toggle.value)
        self._limits = {}
        self._render()

    def apply(self, scenario: str) -> None:
        """Press a button: 'voltage' (step from rest) or 'load' (then a load-torque step)."""
        self._start("scenario", scenario, SCENARIOS)

    def _render_values(self, values: dict[str, float]) -> None:
        self._render(values)

    # ------------------------------------------------------------------ drawing
    @plot_first
    def _render(self, values: dict[str, float] | None = None) -> None:
        """Draw the sliders' values, or ``values`` (SI units) in their place."""
        values = values or self.slider_values()
        model = self.model = motor(**values)
        self._effect = model.inductance_effect(warn=False)
        self._tau_m = model.tau_m
        plant = model if self.la_toggle.value else model.simplified()
        needed = 10 / min(abs(p.real) for p in plant.poles() if p.real < 0)
        span = self._limits.get("span")
        span = span if span and needed <= span <= 3 * needed else None
        r = self.response_data = motor_response(model, values["V"], self.la_toggle.value,
                                                self.scenario, span)
        scale, unit = self._time = time_unit(r.span)
        series = {"i_a": r.i_a, "omega": r.omega, "v_a": r.v_a, "torque": r.torque,
                  "tau_L": r.tau_L}
        for name, y in series.items():
            self.lines[name].set_data(r.timepts / scale, y)
        limits = {"span": r.span}
        for name in ("i_a", "omega", "v_a", "torque"):
            y = series[name] if name != "torque" else np.r_[r.torque, r.tau_L]
            needed = 1.1 * max(np.abs(y).max(), 1e-6)
            limits[name] = keep_or_rescale(self._limits.get(name), needed)
        speed = np.abs(np.diff(r.theta)).max() * (len(r.timepts) - 1) / (FRAMES - 1)
        self._angle_scale = min(1.0, (math.pi / 8) / speed) if speed > 0 else 1.0
        rescaled = limits != self._limits
        if rescaled:
            self.blitter.new_axes()
        self._limits = limits
        self._place(self.frame)
        if rescaled:
            for name, ax in self.axes.items():
                ax.set_xlim(0, r.span / scale)
                low = -limits[name] if name in ("i_a", "omega", "torque") and (
                    series[name].min() < 0 or name == "torque" and r.torque.min() < 0) else \
                    -0.05 * limits[name]
                ax.set_ylim(low, limits[name])
            for name in ("v_a", "torque"):
                self.axes[name].set_xlabel(f"time t [{unit}]", fontsize=8)
            self.blitter.full_redraw()
        else:
            self.blitter.update()

    def _place(self, frame: int) -> None:
        r = self.response_data
        i = self.frame_index(frame)
        t = r.timepts[i] / self._time[0]
        peak = np.abs(r.i_a).max()
        self.drawing.place(self._angle_scale * r.theta[i], r.i_a[i] / peak if peak else 0.0)
        values = (r.i_a[i], r.omega[i], r.v_a[i], r.torque[i])
        for cursor, dot, y in zip(self.cursors, self.dots, values, strict=True):
            cursor.set_xdata([t, t])
            dot.set_data([t], [y])
        self.readout_html.value = self._readout_table(i)

    @property
    def readouts(self) -> dict:
        """The numbers the panel shows at the current frame (SI units)."""
        r = self.response_data
        i = self.frame_index(self.frame)
        power = r.power
        return {"time": r.timepts[i], "v_a": r.v_a[i], "i_a": r.i_a[i], "e_b": r.e_b[i],
                "torque": r.torque[i], "tau_L": r.tau_L[i], "omega": r.omega[i],
                "theta": r.theta[i], "P_elec": power["electrical"][i],
                "P_mech": power["converted"][i], "tau_e": self.model.electrical_time_constant,
                "tau_m": self._tau_m, "include_La": r.include_La,
                "scenario": r.scenario, "span": r.span, "La_fair": self._effect.fair,
                "angle_scale": self._angle_scale}

    def _readout_table(self, i: int) -> str:
        r = self.response_data
        p = r.power
        effect = self._effect
        slowed = "" if self._angle_scale == 1 else \
            f" (rotor drawn {1 / self._angle_scale:.3g}× slower)"
        rows = [
            ("t", f"{r.timepts[i]:.4g} s"),
            ("v<sub>a</sub>, i<sub>a</sub>, e<sub>b</sub>",
             f"{r.v_a[i]:.3g} V, {r.i_a[i]:.4g} A, {r.e_b[i]:.4g} V"),
            ("τ = K<sub>t</sub> i<sub>a</sub>, τ<sub>L</sub>",
             f"{r.torque[i]:.4g} N·m, {r.tau_L[i]:.3g} N·m"),
            ("ω, θ", f"{r.omega[i]:.4g} rad/s, {r.theta[i]:.4g} rad{slowed}"),
            ("P<sub>elec</sub> = v<sub>a</sub>i<sub>a</sub>", f"{p['electrical'][i]:.4g} W"),
            ("P<sub>mech</sub> = τω", f"{p['converted'][i]:.4g} W"),
            ("τ<sub>e</sub> = L<sub>a</sub>/R<sub>a</sub>",
             f"{1e3 * self.model.electrical_time_constant:.3g} ms"
             + ("" if r.include_La else " (neglected)")),
            ("τ<sub>m</sub> = JR<sub>a</sub>/(R<sub>a</sub>B + K<sub>t</sub>K<sub>e</sub>)",
             f"{self._tau_m:.4g} s"),
            ("neglecting L<sub>a</sub>", ("fair" if effect.fair else "<b>not fair</b>")
             + f": τ<sub>e</sub>/τ<sub>m</sub> = {effect.ratio:.3g}, step error "
             f"{100 * effect.step_error:.2g} %"),
        ]
        return html_table(rows)

    # ------------------------------------------------------------------ display
    @property
    def widget(self) -> widgets.Widget:
        canvas = self.blitter.widget
        buttons = widgets.HBox([self.voltage_button, self.load_button, self.la_toggle])
        controls = widgets.VBox([*self.sliders.values(), buttons,
                                 widgets.HBox([self.play, self.frame_slider])])
        return widgets.VBox([canvas, side_by_side(controls, self.readout_html)])

    def __repr__(self) -> str:
        v = self.slider_values()
        m = self.model
        return (f"DC Motor Model Visualization: V_a = {v['V']:.3g} V, J = {v['J']:.3g} kg·m², "
                f"Ra = {v['Ra']:.3g} Ω, Kt = Ke = {v['Kt']:.3g}; tau_e = "
                f"{1e3 * m.electrical_time_constant:.3g} ms, tau_m = {m.tau_m:.4g} s, "
                f"steady speed {m.steady_state(v['V'])['omega']:.4g} rad/s")

    def animation_html(self, frames: int = 30) -> str:
        """The circuit's current and the turning rotor as a kernel-free JavaScript animation."""
        fig = Figure(figsize=(5.0, 2.2), dpi=72)
        drawing = MotorDrawing(fig.add_axes((0, 0, 1, 0.85)), self.la_toggle.value)
        label = fig.text(0.02, 0.9, "", fontsize=9)
        r = self.response_data
        peak = np.abs(r.i_a).max() or 1.0

        def draw(n):
            i = round(n * (len(r.timepts) - 1) / (frames - 1))
            drawing.place(self._angle_scale * r.theta[i] * (FRAMES - 1) / (frames - 1),
                          r.i_a[i] / peak)
            label.set_text(f"t = {r.timepts[i]:.3g} s   i_a = {r.i_a[i]:.3g} A   "
                           f"ω = {r.omega[i]:.4g} rad/s")
            return [*drawing.artists, label]

        return kernel_free_animation(fig, draw, frames)

    def static_html(self) -> str:
        """The microsim as it stands, as HTML that needs no kernel: picture and animation."""
        return static_panel(self.blitter.png(), self.readout_html.value) + self.animation_html()
