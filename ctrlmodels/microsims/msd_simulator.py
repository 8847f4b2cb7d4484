"""Microsim: Mass-Spring-Damper Simulator.

* the model, :class:`ctrlmodels.MassSpringDamper`;
* :func:`msd_response`, parameters and excitation in, arrays and readouts out;
* :class:`MSDSimulator`, sliders, buttons and a Play control over one figure:
  the mass, spring and damper drawn in motion beside position and velocity plots.
"""

from __future__ import annotations

import dataclasses

import ipywidgets as widgets
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrow, Rectangle

from .. import analysis
from ..mechanical import MassSpringDamper
from ._view import (REGIME_COLORS, Blitter, MicrosimView, eng, float_slider, html_table,
                    keep_or_rescale, kernel_free_animation, new_figure, nice_ceiling, plot_first,
                    side_by_side, static_panel, time_unit)

DEFAULTS = {"m": 2.0, "b": 4.0, "k": 50.0}
RANGES = {"m": (0.5, 10.0), "b": (0.0, 20.0), "k": (10.0, 200.0)}   # kg, N·s/m, N/m
STEP_FORCE = 10.0      # N
IMPULSE = 2.0          # N·s
FRAMES = 121
EXCITATIONS = ("rest", "step", "impulse")


@dataclasses.dataclass(frozen=True)
class MSDResponse:
    """Response of the mass to a step force, an impulse, or none ("rest")."""

    model: MassSpringDamper
    excitation: str
    timepts: np.ndarray          # [s]
    x: np.ndarray                # position [m]
    v: np.ndarray                # velocity [m/s]
    force: np.ndarray            # applied force [N] (the impulse shows as 0 after t = 0)
    span: float                  # [s]
    wn: float                    # [rad/s]
    zeta: float                  # [-]
    damping: str
    period: float | None         # damped period 2π/wd [s] when it oscillates


def msd_response(model: MassSpringDamper, excitation: str = "step", span: float | None = None,
                 points: int = 601) -> MSDResponse:
    """Position and velocity after a STEP_FORCE step or an IMPULSE at t = 0, from rest.

    Closed forms of the standard second-order responses scaled by the DC gain
    1/k: x = (F0/k)·y_step(t), v = (F0/k)·y_step'(t) for the step;
    x = (I/k)·g(t), v = (I/k)·g'(t) for the impulse, with g = y_step' and
    g' = wn²(1 - y_step) - 2 zeta wn g from the differential equation.
    """
    if excitation not in EXCITATIONS:
        raise ValueError(f"excitation must be one of {', '.join(EXCITATIONS)}, got {excitation!r}")
    wn, zeta = model.wn, model.zeta
    if span is None:
        span = nice_ceiling(analysis.time_window(wn, zeta))
    timepts = np.linspace(0.0, span, points)
    gain = model.dc_gain()                                   # 1/k [m/N]
    step = analysis.second_order_step(wn, zeta, timepts)
    impulse = analysis.second_order_impulse(wn, zeta, timepts)
    if excitation == "step":
        x, v = STEP_FORCE * gain * step, STEP_FORCE * gain * impulse
        force = np.full_like(timepts, STEP_FORCE)
    elif excitation == "impulse":
        x = IMPULSE * gain * impulse
        v = IMPULSE * gain * (wn**2 * (1 - step) - 2 * zeta * wn * impulse)
        force = np.zeros_like(timepts)
    else:
        x = v = force = np.zeros_like(timepts)
    period = model.damped_period if model.damping in ("underdamped", "undamped") else None
    return MSDResponse(model=model, excitation=excitation, timepts=timepts, x=x, v=v,
                       force=force, span=span, wn=wn, zeta=zeta, damping=model.damping,
                       period=period)


class MassSpringDrawing:
    """Wall, zigzag spring, damper, mass block, ground, reference line and force arrow.

    Drawing units: the wall face is at -3, the mass's left face at rest at 0;
    ``place(shift, force)`` moves the mass by ``shift`` drawing units.
    """

    WALL, WIDTH, HEIGHT = -3.0, 1.2, 1.0

    def __init__(self, ax):
        self.ax = ax
        ax.set_xlim(-3.4, 3.4)
        ax.set_ylim(-0.45, 1.55)
        ax.set_aspect("equal")
        ax.set_axis_off()
        ax.add_patch(Rectangle((self.WALL - 0.3, -0.1), 0.3, 1.6, hatch="////", fill=False,
                               lw=0))
        ax.plot([self.WALL, self.WALL], [-0.1, 1.5], color="k", lw=2)
        ax.plot([self.WALL - 0.3, 3.4], [-0.1, -0.1], color="k", lw=1.5)
        for x in np.arange(-3.2, 3.4, 0.25):                       # ground hatching
            ax.plot([x, x - 0.15], [-0.1, -0.25], color="0.4", lw=0.8)
        ax.plot([0, 0], [-0.1, 1.45], "--", color="0.5", lw=1)
        ax.text(0, 1.47, "x = 0", ha="center", va="bottom", fontsize=8, color="0.4")
        self.spring, = ax.plot([], [], color="k", lw=1.4)
        self.cylinder, = ax.plot([], [], color="k", lw=1.4)
        self.piston, = ax.plot([], [], color="k", lw=1.4)
        self.mass = ax.add_patch(Rectangle((0, 0), self.WIDTH, self.HEIGHT, fc="#9ecae1",
                                           ec="k", lw=1.4))
        self.arrow = ax.add_patch(FancyArrow(0, 0, 0, 0, width=0.06, head_width=0.22,
                                             head_length=0.22, color="#d62728"))
        self.artists = [self.spring, self.cylinder, self.piston, self.mass, self.arrow]
        self.place(0.0, 0.0)

    def place(self, shift: float, force: float) -> None:
        """Put the mass ``shift`` drawing units from rest; arrow length follows ``force`` [N]."""
        left = shift
        y_spring, y_damper = 0.75, 0.25
        coils = np.linspace(self.WALL + 0.3, left - 0.3, 14)
        zig = y_spring + 0.15 * np.array([0] + [(-1) ** i for i in range(12)] + [0])
        self.spring.set_data(np.r_[self.WALL, coils, left], np.r_[y_spring, zig, y_spring])
        cyl_left, cyl_right = self.WALL + 0.4, self.WALL + 2.0      # fixed to the wall
        self.cylinder.set_data([self.WALL, cyl_left, np.nan, cyl_right, cyl_left, cyl_left,
                                cyl_right],
                               [y_damper, y_damper, np.nan, y_damper + 0.15, y_damper + 0.15,
                                y_damper - 0.15, y_damper - 0.15])
        plate = min(max(left - 1.2, cyl_left + 0.1), cyl_right - 0.05)
        self.piston.set_data([plate, plate, np.nan, plate, left],
                             [y_damper - 0.12, y_damper + 0.12, np.nan, y_damper, y_damper])
        self.mass.set_x(left)
        length = 0.12 * force
        self.arrow.set_data(x=left + self.WIDTH + 0.05, y=self.HEIGHT / 2, dx=length, dy=0)
        self.arrow.set_visible(force > 0)


class MSDSimulator(MicrosimView):
    """Mass-Spring-Damper Simulator: set m, b, k, push the mass, play the motion.

    Parameters
    ----------
    m : float
        Initial mass [kg], 0.5 to 10.
    b : float
        Initial damping [N·s/m], 0 to 20.
    k : float
        Initial stiffness [N/m], 10 to 200.

    ``update(m=..., b=..., k=...)`` moves sliders from code, ``apply("step")``
    or ``apply("impulse")`` presses a button, ``reset()`` puts the mass back,
    ``show_frame(i)`` shows frame i of the animation; ``readouts`` holds the
    numbers shown.
    """

    RANGES = RANGES
    READOUTS = ("readout_html",)
    FRAMES = FRAMES

    def __init__(self, m: float = DEFAULTS["m"], b: float = DEFAULTS["b"],
                 k: float = DEFAULTS["k"]):
        self.model = MassSpringDamper(m=m, b=b, k=k)
        for name in ("m", "b", "k"):
            self.check_range(name, getattr(self.model, name))
        self.sliders = {
            "m": float_slider("m [kg]", m, *RANGES["m"], 0.1),
            "b": float_slider("b [N·s/m]", b, *RANGES["b"], 0.1),
            "k": float_slider("k [N/m]", k, *RANGES["k"], 1.0, ".0f"),
        }
        self.step_button = widgets.Button(description="Step force", icon="arrow-right",
                                          tooltip=f"Apply a constant {STEP_FORCE:g} N from t = 0")
        self.impulse_button = widgets.Button(description="Impulse", icon="bolt",
                                             tooltip=f"Strike the mass with {IMPULSE:g} N·s")
        self.reset_button = widgets.Button(description="Reset position", icon="undo")
        self._make_player()
        self.readout_html = widgets.HTML()
        self.excitation = "step"
        self._span = self._x_limit = self._v_limit = None
        self.frame = FRAMES - 1
        self._build_figure()
        self._render(self.model)
        self._watch_sliders()
        self.step_button.on_click(lambda _: self.apply("step"))
        self.impulse_button.on_click(lambda _: self.apply("impulse"))
        self.reset_button.on_click(lambda _: self.reset())

    # ------------------------------------------------------------------ figure
    def _build_figure(self):
        fig = self.fig = new_figure((7.6, 3.4))
        self.drawing = MassSpringDrawing(fig.add_axes((0.0, 0.1, 0.46, 0.8)))
        ax_x = self.ax_x = fig.add_axes((0.56, 0.42, 0.42, 0.52))
        ax_v = self.ax_v = fig.add_axes((0.56, 0.13, 0.42, 0.21), sharex=ax_x)
        ax_x.set_ylabel("position x [m]", fontsize=9)
        ax_v.set_ylabel("v [m/s]", fontsize=9)
        ax_x.tick_params(labelbottom=False, labelsize=8)
        ax_v.tick_params(labelsize=8)
        for ax in (ax_x, ax_v):
            ax.axhline(0, color="0.5", lw=0.8)
            ax.grid(alpha=0.3)
        self.position_line, = ax_x.plot([], [], lw=2)
        self.velocity_line, = ax_v.plot([], [], lw=1.5)
        self.cursors = [ax.axvline(0, color="k", lw=0.8) for ax in (ax_x, ax_v)]
        self.dots = [ax.plot([], [], "o", color="k", ms=5)[0] for ax in (ax_x, ax_v)]
        self.lines = {"position": self.position_line, "velocity": self.velocity_line}
        self.blitter = Blitter(fig, [self.position_line, self.velocity_line],
                               fast=[*self.drawing.artists, *self.cursors, *self.dots])

    # ------------------------------------------------------------------ controls
    def apply(self, excitation: str) -> None:
        """Press a button: 'step' or 'impulse' (from rest), then play from the start."""
        self._start("excitation", excitation, ("step", "impulse"))

    def reset(self) -> None:
        """Put the mass back at rest at x = 0, with no force."""
        self.excitation = "rest"
        self.frame = 0
        self._render(self.model)
        self._play_from_start(playing=False)

    def _render_values(self, values: dict[str, float]) -> None:
        self._render(dataclasses.replace(self.model, **values))

    # ------------------------------------------------------------------ drawing
    @plot_first
    def _render(self, model: MassSpringDamper) -> None:
        self.model = model
        needed = analysis.time_window(model.wn, model.zeta)
        span = self._span if self._span and needed <= self._span <= 3 * needed else None
        r = self.response_data = msd_response(model, self.excitation, span)
        scale, unit = time_unit(r.span)
        self._scale = scale
        color = REGIME_COLORS[r.damping]
        self.position_line.set_data(r.timepts / scale, r.x)
        self.velocity_line.set_data(r.timepts / scale, r.v)
        self.position_line.set_color(color)
        self.velocity_line.set_color(color)
        self.readout_html.value = readout_table(r)

        x_limit = keep_or_rescale(self._x_limit, 1.05 * max(np.abs(r.x).max(), 1e-3))
        v_limit = keep_or_rescale(self._v_limit, 1.05 * max(np.abs(r.v).max(), 1e-3))
        rescaled = (r.span, x_limit, v_limit) != (self._span, self._x_limit, self._v_limit)
        if rescaled:
            self.blitter.new_axes()
        self._span, self._x_limit, self._v_limit = r.span, x_limit, v_limit
        self._place(self.frame)
        if rescaled:
            self.ax_x.set_xlim(0, r.span / scale)
            self.ax_x.set_ylim(-x_limit, x_limit)
            self.ax_v.set_ylim(-v_limit, v_limit)
            self.ax_v.set_xlabel(f"time t [{unit}]", fontsize=9)
            self.blitter.full_redraw()
        else:
            self.blitter.update()

    def drawing_shift(self, x: float) -> float:
        """Drawing units the mass moves for a displacement x [m] (the plot's limit -> 1.6)."""
        return 1.6 * x / self._x_limit

    def _place(self, frame: int) -> None:
        r = self.response_data
        i = self.frame_index(frame)
        t = r.timepts[i] / self._scale
        show_force = r.force[i] if r.excitation == "step" else (
            STEP_FORCE if r.excitation == "impulse" and frame == 0 else 0.0)
        self.drawing.place(self.drawing_shift(r.x[i]), show_force)
        for cursor, dot, y in zip(self.cursors, self.dots, (r.x[i], r.v[i]), strict=True):
            cursor.set_xdata([t, t])
            dot.set_data([t], [y])

    @property
    def readouts(self) -> dict:
        """The numbers the panel shows, unformatted (SI units)."""
        r = self.response_data
        i = self.frame_index(self.frame)
        return {"m": r.model.m, "b": r.model.b, "k": r.model.k, "wn": r.wn, "zeta": r.zeta,
                "damping": r.damping, "period": r.period, "excitation": r.excitation,
                "span": r.span, "time": r.timepts[i], "x": r.x[i], "v": r.v[i]}

    # ------------------------------------------------------------------ display
    @property
    def widget(self) -> widgets.Widget:
        """The whole microsim as one ipywidgets box."""
        canvas = self.blitter.widget
        buttons = widgets.HBox([self.step_button, self.impulse_button, self.reset_button])
        player = widgets.HBox([self.play, self.frame_slider])
        controls = widgets.VBox([*self.sliders.values(), buttons, player])
        return widgets.VBox([canvas, side_by_side(controls, self.readout_html)])

    def __repr__(self) -> str:
        r = self.response_data
        return (f"Mass-Spring-Damper Simulator: m = {r.model.m:.3g} kg, b = {r.model.b:.3g} N·s/m, "
                f"k = {r.model.k:.3g} N/m; ωn = {r.wn:.4g} rad/s, ζ = {r.zeta:.4g} ({r.damping})")

    def animation_html(self, frames: int = 40) -> str:
        """The motion of the mass as a JavaScript animation that plays without a kernel."""
        fig = Figure(figsize=(4.2, 1.9), dpi=72)
        drawing = MassSpringDrawing(fig.add_axes((0, 0, 1, 0.86)))
        label = fig.text(0.02, 0.9, "", fontsize=9)
        r = self.response_data

        def draw(n):
            i = round(n * (len(r.timepts) - 1) / (frames - 1))
            force = r.force[i] if r.excitation == "step" else (
                STEP_FORCE if r.excitation == "impulse" and n == 0 else 0.0)
            drawing.place(self.drawing_shift(r.x[i]), force)
            label.set_text(f"{r.excitation}: t = {r.timepts[i]:.2f} s, x = {r.x[i] * 100:.1f} cm")
            return [*drawing.artists, label]

        return kernel_free_animation(fig, draw, frames)

    def static_html(self) -> str:
        """The microsim as it stands, as HTML that needs no kernel: picture and animation."""
        return (static_panel(self.blitter.png(), self.readout_html.value)
                + self.animation_html())



def readout_table(r: MSDResponse) -> str:
    """The parameter panel as an HTML table."""
    rows = [
        ("m, b, k", f"{r.model.m:.3g} kg, {r.model.b:.3g} N·s/m, {r.model.k:.3g} N/m"),
        ("ω<sub>n</sub> = √(k/m)", f"{r.wn:.4g} rad/s"),
        ("ζ = b/(2√(km))", f"{r.zeta:.4g}"),
        ("damping", f"<b style='color:{REGIME_COLORS[r.damping]}'>{r.damping}</b>"),
        ("period T = 2π/ω<sub>d</sub>", "none (no oscillation)" if r.period is None
         else f"{r.period:.4g} s"),
        ("input", {"step": f"step force {STEP_FORCE:g} N", "impulse": f"impulse {IMPULSE:g} N·s",
                   "rest": "none (at rest)"}[r.excitation]),
        ("static deflection F/k", eng(STEP_FORCE / r.model.k, "m")),
    ]
    return html_table(rows)
