"""Microsim: Mass-Spring-Damper Simulator.

* the model, :class:`ctrlmodels.MassSpringDamper`;
* :func:`msd_response`, parameters and excitation in, arrays and readouts out;
* :class:`MSDSimulator`, the widget the browser draws (``js/msd_simulator.js``): the
  mass, spring and damper moving in real time beside position and velocity plots.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrow, Rectangle

from .. import analysis
from ..mechanical import MassSpringDamper
from ._browser import Choice, Microsim, Parameter
from ._codegen import constants, critical_value_js, state_space_js, transfer_function_js
from ._view import REGIME_COLORS, eng, new_figure, nice_ceiling, time_unit
from .rlc_explorer import REGIME_DASHES

DEFAULTS = {"m": 2.0, "b": 4.0, "k": 50.0}
RANGES = {"m": (0.5, 10.0), "b": (0.0, 20.0), "k": (10.0, 200.0)}   # kg, N·s/m, N/m
STEPS = {"m": 0.1, "b": 0.1, "k": 1.0}                              # the sliders' steps
STEP_FORCE = 10.0      # N
IMPULSE = 2.0          # N·s
EXCITATIONS = ("rest", "step", "impulse")
POINTS = 601           # samples of the plotted responses
SPEED = 1.0            # model seconds per second on screen: real time
IMPULSE_SHOWN = 0.15   # [s] of model time the impulse's arrow stays drawn
FORCE_PX = 56          # [px] the longest force arrow of a response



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



class MSDSimulator(Microsim):
    """Mass-Spring-Damper Simulator: set m, b, k, push the mass and watch it move.

    Parameters
    ----------
    m : float
        Mass [kg], 0.5 to 10.
    b : float
        Damping [N·s/m], 0 (undamped) to 20.
    k : float
        Stiffness [N/m], 10 to 200.
    excitation : str
        "step" (a STEP_FORCE from t = 0), "impulse" (IMPULSE at t = 0) or "rest".

    The browser draws it (``js/msd_simulator.js``) and plays the motion in real time.
    ``update(m=..., b=..., k=...)`` sets the parameters from code, ``apply("step")``
    or ``apply("impulse")`` presses a button (the page plays it), ``reset_position()``
    puts the mass back at rest; ``readouts`` holds the numbers the page shows.
    """

    SCRIPT = "msd_simulator.js"
    LIBRARY_EXTRA = ("mechanical_drawing.js",)
    m = Parameter(DEFAULTS["m"], *RANGES["m"], "kg")
    b = Parameter(DEFAULTS["b"], *RANGES["b"], "N·s/m")
    k = Parameter(DEFAULTS["k"], *RANGES["k"], "N/m")
    excitation = Choice("step", EXCITATIONS)

    def __init__(self, excitation: str = "step", **values):
        super().__init__(**values)
        self.excitation = excitation

    @classmethod
    def physics(cls) -> str:
        return constants("PHYSICS", ss=state_space_js(MassSpringDamper, ("x", "v", "f_b")),
                         tf=transfer_function_js(MassSpringDamper, "f", "x"),
                         criticalB=critical_value_js(MassSpringDamper, "b"))

    def settings(self) -> dict:
        return {**super().settings(), "colors": REGIME_COLORS, "dashes": REGIME_DASHES,
                "tolerance": analysis.ZETA_TOLERANCE, "steps": STEPS, "points": POINTS,
                "step_force": STEP_FORCE, "impulse": IMPULSE, "speed": SPEED,
                "impulse_shown": IMPULSE_SHOWN, "force_px": FORCE_PX,
                "speed_note": SPEED_NOTE, "critical_note": critical_label(),
                "readout_labels": [label for label, _ in readout_rows(self.response_data)]}

    def state_values(self) -> dict:
        return {**self.values(), "excitation": self.excitation}

    def apply(self, excitation: str) -> None:
        """Press a button: "step" or "impulse", from rest; the page plays the motion."""
        if excitation not in ("step", "impulse"):
            raise ValueError(f"excitation must be one of step, impulse, got {excitation!r}")
        self.excitation = excitation

    def reset_position(self) -> None:
        """The Reset position button: the mass at rest at x = 0, no force."""
        self.excitation = "rest"

    @property
    def model(self) -> MassSpringDamper:
        return MassSpringDamper(m=self.m, b=self.b, k=self.k)

    @property
    def response_data(self) -> MSDResponse:
        return msd_response(self.model, self.excitation)

    @property
    def readouts(self) -> dict:
        """The numbers the page shows, from the Python model (SI units)."""
        r = self.response_data
        return {"m": r.model.m, "b": r.model.b, "k": r.model.k, "wn": r.wn, "zeta": r.zeta,
                "damping": r.damping, "period": r.period, "excitation": r.excitation,
                "span": r.span, "static_deflection": STEP_FORCE / r.model.k}

    def readout_rows(self) -> list[tuple[str, str]]:
        """The parameter panel's rows, (label, text), as the page shows them."""
        return readout_rows(self.response_data)

    def __repr__(self) -> str:
        r = self.response_data
        return (f"Mass-Spring-Damper Simulator: m = {r.model.m:.3g} kg, b = {r.model.b:.3g} N·s/m, "
                f"k = {r.model.k:.3g} N/m; ωn = {r.wn:.4g} rad/s, ζ = {r.zeta:.4g} ({r.damping})")

    def alt_text(self) -> str:
        r = self.response_data
        what = {"step": f"a {STEP_FORCE:g} N step force", "rest": "no force (at rest)",
                "impulse": f"an impulse of {IMPULSE:g} N·s"}[r.excitation]
        period = "" if r.period is None else f", damped period {r.period:.4g} s"
        return (f"Position and velocity of a mass-spring-damper with m = {r.model.m:.3g} kg, "
                f"b = {r.model.b:.3g} N·s/m, k = {r.model.k:.3g} N/m after {what}: "
                f"{r.damping}, ζ = {r.zeta:.4g}, ωn = {r.wn:.4g} rad/s{period}, "
                f"over {eng(r.span, 's')}.")

    def static_figure(self) -> Figure:
        """The mass at the end of the span beside its position and velocity plots."""
        r = self.response_data
        fig = new_figure((7.6, 3.6))
        drawing = MassSpringDrawing(fig.add_axes((0.0, 0.36, 0.44, 0.6)))
        ax_x = fig.add_axes((0.56, 0.45, 0.42, 0.48))
        ax_v = fig.add_axes((0.56, 0.13, 0.42, 0.22), sharex=ax_x)
        scale, unit = time_unit(r.span)
        limit = 1.05 * max(np.abs(r.x).max(), 1e-3)
        drawing.place(1.6 * r.x[-1] / limit, STEP_FORCE if r.excitation == "step" else 0.0)
        color, dashes = REGIME_COLORS[r.damping], REGIME_DASHES[r.damping] or (None, None)
        ax_x.plot(r.timepts / scale, r.x, lw=2, color=color, dashes=dashes)
        ax_v.plot(r.timepts / scale, r.v, lw=1.5, color=color, dashes=dashes)
        ax_x.set(xlim=(0, r.span / scale), ylim=(-limit, limit))
        ax_x.set_ylabel("position x [m]", fontsize=9)
        ax_v.set_ylabel("v [m/s]", fontsize=9)
        ax_v.set_xlabel(f"time t [{unit}]", fontsize=9)
        ax_x.tick_params(labelbottom=False, labelsize=8)
        ax_v.tick_params(labelsize=8)
        for ax in (ax_x, ax_v):
            ax.axhline(0, color="0.5", lw=0.8)
            ax.grid(alpha=0.3)
        text = "\n".join(f"{label}: {value}" for label, value in readout_rows(r))
        fig.text(0.01, 0.33, text, va="top", fontsize=8, family="DejaVu Sans")
        return fig


SPEED_NOTE = ("Plays in real time: one second on screen is one second of the model "
              "(a heavier mass swings visibly slower).")


def critical_label() -> str:
    return (f"critically damped: |ζ − 1| ≤ {analysis.ZETA_TOLERANCE:g}; "
            "Critical b sets b = 2√(km)")


def readout_rows(r: MSDResponse) -> list[tuple[str, str]]:
    """The parameter panel, (label, value) as plain text, as the page shows it."""
    return [
        ("m, b, k", f"{r.model.m:.3g} kg, {r.model.b:.3g} N·s/m, {r.model.k:.3g} N/m"),
        ("ωn = √(k/m)", f"{r.wn:.4g} rad/s"),
        ("ζ = b/(2√(km))", f"{r.zeta:.4g}"),
        ("damping", r.damping),
        ("period T = 2π/ωd", "none (no oscillation)" if r.period is None else f"{r.period:.4g} s"),
        ("input", {"step": f"step force {STEP_FORCE:g} N", "impulse": f"impulse {IMPULSE:g} N·s",
                   "rest": "none (at rest)"}[r.excitation]),
        ("static deflection F/k", eng(STEP_FORCE / r.model.k, "m")),
    ]
