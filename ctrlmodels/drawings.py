"""Schematic pictures of the chapter's systems, drawn with matplotlib.

The notebooks call these instead of carrying the drawing code in their cells.
Each function draws into ``ax`` (a new figure when ``ax`` is None) and
returns the axes; nothing is shown, so a notebook ends its cell with
``plt.show()``.  The pictures are schematic: sizes are drawing units, not the
model's lengths, except where a docstring says otherwise (the levers).

This module imports matplotlib; the model modules do not.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Circle, FancyArrowPatch, Polygon, Rectangle

__all__ = ["REGIME_LINESTYLES", "regime_style", "zigzag", "mass_spring_damper", "gear_pair",
           "two_stage_gear_train", "lever",
           "motor_driven_mass", "analog_trio", "torsional_pendulum", "pendulum", "dc_motor",
           "liquid_tank", "thermal_mass", "inverting_stage", "rc_circuit", "rl_circuit",
           "series_rlc"]

FORCE_COLOR = "#d62728"
MASS_COLOR = "#9ecae1"
GEAR_COLORS = ("#fdd0a2", "#9ecae1", "#c7e9c0", "#dadaeb")


def _axes(ax, figsize):
    if ax is None:
        _, ax = plt.subplots(figsize=figsize)
    return ax


def _finish(ax, xlim, ylim, title, fontsize=11):
    ax.set(xlim=xlim, ylim=ylim)
    ax.set_aspect("equal")
    ax.set_axis_off()
    if title:
        ax.set_title(title, fontsize=fontsize)
    return ax


def zigzag(x0: float, x1: float, y: float, coils: int = 6, amplitude: float = 0.12):
    """The x and y points of a spring drawn from ``(x0, y)`` to ``(x1, y)``.

    Parameters
    ----------
    x0, x1 : float
        Ends of the spring [drawing units]; the zigzag leaves 0.25 straight at each end.
    y : float
        Height of the spring's axis [drawing units].
    coils : int
        Number of coils [-], >= 1.
    amplitude : float
        Half the height of the zigzag [drawing units].

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        x and y of the polyline, starting at ``(x0, y)`` and ending at ``(x1, y)``.
    """
    xs = np.linspace(x0 + 0.25, x1 - 0.25, 2 * coils + 1)
    ys = y + amplitude * np.array([0] + [(-1) ** i for i in range(2 * coils - 1)] + [0])
    return np.r_[x0, xs, x1], np.r_[y, ys, y]


def mass_spring_damper(ax=None, *, force="$f(t)$", position="$x(t)$",
                       title="Mass-spring-damper, input $f$, output $x$"):
    """A mass tied to a wall by a spring and a damper side by side, pushed by a force.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new 6.4 x 2.6 in figure when None.
    force, position : str
        Labels of the force arrow and of the position arrow above the mass.
    title : str
        Title of the axes ("" for none).

    Returns
    -------
    matplotlib.axes.Axes
        The axes, with texts "spring $k$", "damper $b$", "$m$", ``force`` and ``position``.
    """
    ax = _axes(ax, (6.4, 2.6))
    ax.add_patch(Rectangle((-0.3, -0.2), 0.3, 1.6, hatch="////", fill=False, lw=0))
    ax.plot([0, 0], [-0.2, 1.4], color="k", lw=2)
    ax.plot([-0.3, 6.0], [-0.2, -0.2], color="k", lw=1.5)
    left = 3.4                                               # left face of the mass
    ax.plot(*zigzag(0, left, 0.95), color="k", lw=1.4)
    ax.text(left / 2, 1.15, "spring $k$", ha="center", fontsize=11)
    ax.plot([0, 1.2], [0.3, 0.3], color="k", lw=1.4)         # damper: rod, cylinder, piston
    ax.plot([2.2, 1.2, 1.2, 2.2], [0.45, 0.45, 0.15, 0.15], color="k", lw=1.4)
    ax.plot([1.8, 1.8], [0.2, 0.4], color="k", lw=2)
    ax.plot([1.8, left], [0.3, 0.3], color="k", lw=1.4)
    ax.text(2.8, 0.36, "damper $b$", ha="center", va="bottom", fontsize=11)
    ax.add_patch(Rectangle((left, -0.2), 1.2, 1.3, fc=MASS_COLOR, ec="k", lw=1.4))
    ax.text(left + 0.6, 0.45, "$m$", ha="center", va="center", fontsize=14)
    ax.add_patch(FancyArrowPatch((left + 1.2, 0.45), (left + 2.3, 0.45), arrowstyle="-|>",
                                 mutation_scale=16, color=FORCE_COLOR, lw=2))
    ax.text(left + 1.8, 0.6, force, ha="center", fontsize=12, color=FORCE_COLOR)
    ax.plot([left, left], [1.15, 1.55], color="0.4", lw=1)
    ax.add_patch(FancyArrowPatch((left, 1.45), (left + 1.0, 1.45), arrowstyle="-|>",
                                 mutation_scale=12, color="0.3", lw=1.2))
    ax.text(left + 1.1, 1.45, position, va="center", fontsize=12)
    return _finish(ax, (-0.4, 6.2), (-0.45, 1.7), title)


def _gear(ax, center, radius, teeth, color, label=None):
    """A pitch circle with ``teeth`` square teeth around it."""
    ax.add_patch(Circle(center, radius, fc=color, ec="k", lw=1.2, zorder=2))
    depth, half = 0.12, math.pi / teeth / 2
    for k in range(int(teeth)):
        phi = 2 * math.pi * (k + 0.5 * (center[0] > 0)) / teeth
        corners = [(center[0] + (radius + dr) * math.cos(phi + s * half),
                    center[1] + (radius + dr) * math.sin(phi + s * half))
                   for dr, s in ((-0.02, -1), (depth, -1), (depth, 1), (-0.02, 1))]
        ax.add_patch(Polygon(corners, closed=True, fc=color, ec="k", lw=0.6, zorder=1))
    ax.plot(*center, "o", color="k", ms=4, zorder=3)
    if label:
        ax.text(center[0], center[1] - 0.25 * radius, label, ha="center", va="top",
                fontsize=11, zorder=4)


def _rotation_arrow(ax, center, radius, clockwise, text):
    start, end = (120, 60) if clockwise else (60, 120)
    p0, p1 = ((center[0] + radius * math.cos(math.radians(a)),
               center[1] + radius * math.sin(math.radians(a))) for a in (start, end))
    ax.add_patch(FancyArrowPatch(p0, p1, connectionstyle=f"arc3,rad={-0.5 if clockwise else 0.5}",
                                 arrowstyle="-|>", mutation_scale=14, color=FORCE_COLOR,
                                 lw=1.6, zorder=5))
    ax.text(center[0], center[1] + radius + 0.32, text, ha="center", va="bottom",
            color=FORCE_COLOR, fontsize=11)


def gear_pair(ax=None, teeth=(10, 30), *,
              title="Gear pair: driving gear (left), driven gear (right)"):
    """Two meshing gears, their radii in proportion to their teeth, turning opposite ways.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new 5.6 x 3.4 in figure when None.
    teeth : (int, int)
        Teeth of the driving gear $N_1$ and of the driven gear $N_2$ [-], each >= 3.
    title : str
        Title of the axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes: two circles, one square tooth (a polygon) per tooth, the labels
        $N_1$ and $N_2$, and a counter-clockwise arrow $\\omega_1, \\tau_1$ on the
        driving gear and a clockwise one $\\omega_2, \\tau_2$ on the driven gear.
    """
    n1, n2 = teeth
    if min(n1, n2) < 3:
        raise ValueError(f"teeth must be >= 3 [-], got {teeth!r}")
    ax = _axes(ax, (5.6, 3.4))
    r1 = 0.5                                    # drawing units per 10 teeth: 0.5
    r2 = r1 * n2 / n1
    _gear(ax, (-r1, 0), r1, n1, GEAR_COLORS[0], "$N_1$")
    _gear(ax, (r2, 0), r2, n2, GEAR_COLORS[1], "$N_2$")
    _rotation_arrow(ax, (-r1, 0), r1 + 0.25, False, r"$\omega_1,\ \tau_1$")
    _rotation_arrow(ax, (r2, 0), r2 + 0.25, True, r"$\omega_2,\ \tau_2$")
    return _finish(ax, (-2 * r1 - 0.4, 2 * r2 + 0.5), (-r2 - 0.3, r2 + 1.1), title)


def two_stage_gear_train(ax=None, radii=(0.4, 1.2, 0.3, 1.2), *,
                         title="Two-stage gear train (side view): the ratios multiply, "
                               "$N = N_a N_b$"):
    """A motor, two gear stages on three shafts, and a load, seen from the side.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new 7.4 x 3.6 in figure when None.
    radii : 4 floats
        Pitch radii of gears 1 to 4 [drawing units], each > 0; gears 1 and 2 form
        stage a, gears 3 and 4 stage b.
    title : str
        Title of the axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes: one rectangle per gear (height twice its radius) labelled $N_1$
        to $N_4$, the shafts "shaft 0" to "shaft 2", "motor", "load", and the
        stage labels with $N_a = N_2/N_1$ and $N_b = N_4/N_3$.
    """
    r = dict(zip((1, 2, 3, 4), radii, strict=True))
    if min(r.values()) <= 0:
        raise ValueError(f"radii must be > 0 [drawing units], got {radii!r}")
    ax = _axes(ax, (7.4, 3.6))
    y0, y1 = 0.0, r[1] + r[2]                   # gears in mesh: centres a sum of radii apart
    y2 = y1 - (r[3] + r[4])
    ax.add_patch(Rectangle((-0.2, y0 - 0.35), 1.0, 0.7, fc="0.85", ec="k"))
    ax.text(0.3, y0, "motor", ha="center", va="center", fontsize=10)
    ax.add_patch(Rectangle((6.0, y2 - 0.5), 1.0, 1.0, fc="#dadaeb", ec="k"))
    ax.text(6.5, y2, "load", ha="center", va="center", fontsize=10)
    for (x0, x1), y, label, x_text in (((0.8, 2.15), y0, "shaft 0", 1.4),
                                       ((1.85, 4.15), y1, "shaft 1", 3.0),
                                       ((3.85, 6.0), y2, "shaft 2", 5.0)):
        ax.plot([x0, x1], [y, y], color="k", lw=2.5)
        ax.text(x_text, y - 0.1, label, fontsize=9, color="0.3", ha="center", va="top")
    for n, (x, y) in {1: (2.0, y0), 2: (2.0, y1), 3: (4.0, y1), 4: (4.0, y2)}.items():
        ax.add_patch(Rectangle((x - 0.12, y - r[n]), 0.24, 2 * r[n], fc=GEAR_COLORS[n - 1],
                               ec="k", gid=f"gear {n}"))
        label_y = y if n in (1, 3) else y + 0.6 * r[n]
        ax.text(x + 0.2, label_y, f"$N_{n}$", ha="left", va="center", fontsize=11)
    ax.text(2.0, y1 + r[2] + 0.12, "stage a: $N_a = N_2/N_1$", ha="center", fontsize=10)
    ax.text(4.0, y2 - r[4] - 0.12, "stage b: $N_b = N_4/N_3$", ha="center", va="top",
            fontsize=10)
    return _finish(ax, (-0.4, 7.2), (y2 - r[4] - 0.55, y1 + r[2] + 0.5), title)


def lever(lever, ax=None, title: str = ""):
    """A lever to scale: the fulcrum at x = 0, the load at ``lever.l_out``, the effort at
    ``lever.l_in``.

    For a first-class lever the effort is on the other side of the fulcrum
    (at ``-lever.l_in``) and pushes down; for the second and third classes it is on
    the load's side and pulls up.

    Parameters
    ----------
    lever : ctrlmodels.Lever
        The lever; its arm lengths ``l_in`` and ``l_out`` [m] set the drawing.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new 4 x 3.2 in figure when None.
    title : str
        Title of the axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes: a bar, a triangular fulcrum, a box labelled "load" centred
        at x = l_out, an arrow labelled "effort" at x = ±l_in, and dimension arrows
        "$l_{in}$" and "$l_{out}$" from the fulcrum.
    """
    ax = _axes(ax, (4, 3.2))
    x_effort = -lever.l_in if lever.kind == "first" else lever.l_in
    x_load = lever.l_out
    span = max(lever.l_in, lever.l_out)
    lo, hi = min(x_effort, x_load, 0.0), max(x_effort, x_load, 0.0)
    ax.plot([lo - 0.04 * span, hi + 0.04 * span], [0, 0], color="0.3", lw=5,
            solid_capstyle="round")
    ax.add_patch(Polygon([(0, -0.02 * span), (-0.06 * span, -0.13 * span),
                          (0.06 * span, -0.13 * span)], fc="0.6", ec="k", gid="fulcrum"))
    w = 0.1 * span
    ax.add_patch(Rectangle((x_load - w / 2, 0.025 * span), w, w, fc=MASS_COLOR, ec="k",
                           gid="load"))
    ax.text(x_load, 0.16 * span, "load", ha="center", fontsize=10)
    low, high = (x_effort, 0.03 * span), (x_effort, 0.38 * span)
    start, end = (high, low) if lever.kind == "first" else (low, high)
    ax.add_patch(FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=16,
                                 color=FORCE_COLOR, lw=2, gid="effort"))
    ax.text(x_effort, 0.41 * span, "effort", ha="center", color=FORCE_COLOR, fontsize=10)
    for x_end, y, name in ((x_effort, -0.22 * span, "$l_{in}$"),
                           (x_load, -0.42 * span, "$l_{out}$")):
        ax.annotate("", xy=(x_end, y), xytext=(0, y),
                    arrowprops={"arrowstyle": "<->", "color": "0.3", "shrinkA": 0,
                                "shrinkB": 0})
        ax.text(x_end / 2, y - 0.03 * span, name, ha="center", va="top", fontsize=11)
    return _finish(ax, (lo - 0.2 * span, hi + 0.2 * span), (-0.6 * span, 0.52 * span),
                   title, fontsize=10)


def motor_driven_mass(ax=None, *,
                      title="Motor-driven mass: armature voltage in, mass position out"):
    """The plant of notebook 09 inside its system boundary, with input, output and a disturbance.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new 9 x 3.6 in figure when None.
    title : str
        Title of the axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes: a dashed rectangle (``gid="boundary"``) around the motor, the
        gear pair, the pinion, the rack, the mass $m$ and its damper $b$; the
        input arrow $v_a$ entering it, the output arrow $x$ under the mass, and
        a dashed disturbance arrow that starts outside it.
    """
    ax = _axes(ax, (9, 3.6))
    k = {"color": "k", "lw": 1.4}
    ax.add_patch(Rectangle((0.9, 0.55), 10.0, 3.55, fill=False, ls="--", ec="C0", lw=1.5,
                           gid="boundary"))
    ax.text(1.05, 0.65, "plant (system boundary)", color="C0", fontsize=10, va="bottom")
    ax.annotate("", xy=(1.4, 2.4), xytext=(-0.5, 2.4), gid="input",
                arrowprops={"arrowstyle": "-|>", "color": "C3", "lw": 2})
    ax.text(0.2, 2.6, "input $v_a$", color="C3", fontsize=11, ha="center")
    ax.add_patch(Rectangle((1.4, 1.8), 1.6, 1.2, fc="0.88", ec="k", lw=1.4, gid="motor"))
    ax.text(2.2, 2.55, "motor", ha="center", fontsize=10)
    ax.text(2.2, 2.15, "$R_a, L_a, K_t, K_e$", ha="center", fontsize=8.5)
    ax.text(2.2, 1.45, "rotor $J_m$, $B_m$", ha="center", fontsize=9)
    ax.plot([3.0, 3.6], [2.4, 2.4], color="0.3", lw=4)
    ax.add_patch(Circle((3.95, 2.4), 0.35, fc=GEAR_COLORS[0], ec="k", lw=1.2, gid="gear 1"))
    ax.add_patch(Circle((5.3, 2.4), 1.0, fc=GEAR_COLORS[0], ec="k", lw=1.2, gid="gear 2"))
    ax.text(4.6, 3.6, "gears, ratio $N$", ha="center", fontsize=10)
    ax.plot([5.3, 7.3], [2.4, 2.4], color="0.3", lw=4, zorder=0)
    ax.add_patch(Circle((7.3, 2.4), 0.5, fc=GEAR_COLORS[2], ec="k", lw=1.2, gid="pinion"))
    ax.text(7.3, 3.05, "pinion $r$", ha="center", fontsize=10)
    ax.add_patch(Rectangle((6.4, 1.7), 3.0, 0.2, fc="0.7", ec="k", lw=1.0, gid="rack"))
    for x in np.arange(6.5, 9.4, 0.2):
        ax.plot([x, x + 0.1], [1.9, 2.0], color="k", lw=0.8)
    ax.text(6.5, 1.45, "rack", fontsize=9)
    ax.add_patch(Rectangle((8.3, 0.9), 1.1, 0.8, fc="#c6dbef", ec="k", lw=1.4, gid="mass"))
    ax.text(8.85, 1.3, "$m$", ha="center", va="center", fontsize=12)
    ax.plot([6.9, 10.9], [0.8, 0.8], **k)                            # ground
    for x in (8.5, 9.2):
        ax.add_patch(Circle((x, 0.85), 0.05, fc="k"))
    ax.plot([9.4, 9.75], [1.3, 1.3], **k)                            # damper to a wall
    ax.add_patch(Rectangle((9.75, 1.12), 0.45, 0.36, fill=False, gid="damper", **k))
    ax.plot([9.9, 10.5], [1.3, 1.3], **k)
    ax.plot([10.5, 10.5], [0.8, 1.8], color="k", lw=2.5)
    ax.text(10.0, 1.6, "$b$", ha="center", fontsize=11)
    ax.annotate("", xy=(9.4, 0.25), xytext=(8.3, 0.25), gid="output",
                arrowprops={"arrowstyle": "-|>", "color": "C2", "lw": 2})
    ax.text(8.85, -0.05, "output $x$", color="C2", fontsize=11, ha="center", va="top")
    ax.annotate("", xy=(9.4, 1.05), xytext=(11.8, 1.05), gid="disturbance",
                arrowprops={"arrowstyle": "-|>", "color": "0.5", "lw": 1.5, "ls": "--"})
    ax.text(11.9, 1.05, "disturbance\nforce (outside)", color="0.4", fontsize=9, va="center")
    return _finish(ax, (-0.6, 13.4), (-0.5, 4.2), title)


def analog_trio():
    """A mass-spring-damper beside its series-RLC and parallel-RLC analogs, labelled.

    Returns
    -------
    matplotlib.figure.Figure
        Three axes: the mechanical system; the force-voltage analog (source,
        $R$ ↔ $b$, $L$ ↔ $m$, $C$ ↔ $1/k$ in one loop); the force-current
        analog (source, $R$ ↔ $1/b$, $L$ ↔ $1/k$, $C$ ↔ $m$ side by side).
    """
    import schemdraw
    import schemdraw.elements as elm

    fig, (ax_m, ax_s, ax_p) = plt.subplots(1, 3, figsize=(12, 3.0),
                                           gridspec_kw={"width_ratios": [1.25, 1, 1.2]})
    mass_spring_damper(ax_m, force="$f$", position="$x$, $v$", title="")
    ax_m.set_title("mass-spring-damper", fontsize=11)

    d = schemdraw.Drawing(canvas=ax_s, show=False)
    d.config(unit=2.2, fontsize=10)
    d += elm.SourceV().up().label("$v_{in}$ ↔ $f$")
    d += elm.Resistor().right().label("$R$ ↔ $b$")
    d += elm.Inductor().down().label("$L$ ↔ $m$")
    d += elm.Capacitor().left().label("$C$ ↔ $1/k$", loc="bot")
    d.draw(show=False)
    ax_s.set_title("force-voltage: series RLC, loop current $i$ ↔ $v$", fontsize=11, pad=12)

    d = schemdraw.Drawing(canvas=ax_p, show=False)
    d.config(unit=2.2, fontsize=10)
    d += elm.SourceI().up().label("$i_s$ ↔ $f$")
    d += elm.Line().right()
    for element, text in ((elm.Resistor, "$R$ ↔ $1/b$"), (elm.Inductor, "$L$ ↔ $1/k$")):
        d.push()
        d += element().down().label(text, loc="bot")
        d += elm.Line().left()
        d.pop()
        d += elm.Line().right()
    d += elm.Capacitor().down().label("$C$ ↔ $m$", loc="bot")
    d += elm.Line().left()
    d.draw(show=False)
    ax_p.set_title("force-current: parallel RLC, node voltage $v$ ↔ $v$", fontsize=11, pad=12)
    for ax in (ax_s, ax_p):
        ax.set_axis_off()
    fig.tight_layout()
    return fig


#: A second cue beside colour for the damping regimes in static plots: the dash
#: patterns of the RLC explorer's curves (points; underdamped solid).
REGIME_LINESTYLES = {"overdamped": (0, (7, 3)), "critically damped": (0, (7, 2, 1.5, 2)),
                     "underdamped": "-", "undamped": (0, (1.5, 2))}


def regime_style(damping: str) -> dict:
    """Colour and line style of a damping regime, as ``plot`` keywords.

    Parameters
    ----------
    damping : str
        "overdamped", "critically damped", "underdamped" or "undamped" (a
        model's ``damping``).

    Returns
    -------
    dict
        ``{"color": ..., "ls": ...}``: the microsims' colour of the regime and
        its dash pattern, so that the regimes differ without colour too.
    """
    from .microsims import REGIME_COLORS

    if damping not in REGIME_LINESTYLES:
        raise ValueError(f"damping must be one of {', '.join(REGIME_LINESTYLES)}, "
                         f"got {damping!r}")
    return {"color": REGIME_COLORS[damping], "ls": REGIME_LINESTYLES[damping]}


def torsional_pendulum(ax=None, *,
                       title="Torsional pendulum: input torque $\\tau$, output angle $\\theta$"):
    """A bar with a mass at each end, hanging from a torsion wire, turned by a torque.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new 5.2 x 3.2 in figure when None.
    title : str
        Title of the axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes: the wire "torsion wire $K$" from the ceiling to the bar's
        centre, two masses $m$ (``gid="mass"``) at distance $r$ either side, the
        angle arrow $\\theta, \\tau$ and the label "damping $B$".
    """
    from matplotlib.patches import Arc, Ellipse

    ax = _axes(ax, (5.2, 3.2))
    ax.add_patch(Rectangle((-1.2, 2.6), 2.4, 0.2, hatch="////", fill=False, lw=0))
    ax.plot([-1.2, 1.2], [2.6, 2.6], color="k", lw=2)
    ax.plot([0, 0], [2.6, 0.9], color="k", lw=1.5, gid="wire")
    ax.text(0.08, 1.9, "torsion wire $K$", fontsize=11, va="center")
    ax.plot([-1.6, 1.6], [0.9, 0.9], color="0.25", lw=3)
    for side in (-1, 1):
        ax.add_patch(Ellipse((1.6 * side, 0.9), 0.32, 0.32, fc=MASS_COLOR, ec="k", lw=1.2,
                             gid="mass"))
        ax.text(1.6 * side, 1.2, "$m$", ha="center", fontsize=12)
    ax.annotate("", xy=(1.6, 0.55), xytext=(0, 0.55),
                arrowprops={"arrowstyle": "<->", "color": "0.3", "lw": 1})
    ax.text(0.8, 0.42, "$r$", ha="center", va="top", fontsize=12)
    ax.add_patch(Arc((0, 0.9), 1.5, 0.7, theta1=200, theta2=340, color=FORCE_COLOR, lw=1.8))
    ax.add_patch(FancyArrowPatch((0.62, 0.72), (0.72, 0.82), arrowstyle="-|>",
                                 mutation_scale=14, color=FORCE_COLOR, lw=1.8))
    ax.text(-0.75, 0.2, r"$\theta,\ \tau$", color=FORCE_COLOR, fontsize=12)
    ax.text(1.25, 0.1, "damping $B$", fontsize=11, color="0.3")
    return _finish(ax, (-2.0, 2.3), (-0.1, 2.9), title)


def pendulum(ax=None, angle_deg: float = 35.0, *, title="Simple pendulum"):
    """A bob on a rod at ``angle_deg`` from the vertical, with its weight and the
    weight's component along the swing.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new 4.4 x 4 in figure when None.
    angle_deg : float
        The drawn angle [°], 0 < angle_deg < 90.
    title : str
        Title of the axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes: the rod ($L$, ``gid="rod"``) from the pivot at the origin to
        the bob $m$ (``gid="bob"``), the arrows $mg$ (straight down) and
        $mg\\sin\\theta$ (along the swing, back towards the vertical), the angle
        $\\theta$ and the label $\\tau, B$ at the pivot.
    """
    from matplotlib.patches import Arc

    if not 0 < angle_deg < 90:
        raise ValueError(f"angle_deg must be > 0 and < 90 [°], got {angle_deg!r}")
    ax = _axes(ax, (4.4, 4.0))
    angle, length = math.radians(angle_deg), 2.4
    bob = (length * math.sin(angle), -length * math.cos(angle))
    ax.plot([-0.6, 0.6], [0, 0], color="k", lw=2)
    for x in np.linspace(-0.55, 0.55, 9):
        ax.plot([x, x + 0.12], [0, 0.12], color="0.4", lw=0.8)
    ax.plot([0, 0], [0, -length - 0.3], "--", color="0.5", lw=1)
    ax.plot([0, bob[0]], [0, bob[1]], color="k", lw=2, gid="rod")
    ax.add_patch(Circle(bob, 0.18, fc=MASS_COLOR, ec="k", lw=1.4, zorder=3, gid="bob"))
    ax.text(bob[0] + 0.25, bob[1] + 0.12, "$m$", fontsize=13)
    ax.text(bob[0] / 2 + 0.12, bob[1] / 2 + 0.05, "$L$", fontsize=13)
    ax.add_patch(Arc((0, 0), 1.6, 1.6, theta1=-90, theta2=-90 + angle_deg, color=FORCE_COLOR,
                     lw=1.5))
    ax.text(0.2, -1.05, r"$\theta$", color=FORCE_COLOR, fontsize=13)
    ax.add_patch(FancyArrowPatch(bob, (bob[0], bob[1] - 1.2), arrowstyle="-|>",
                                 mutation_scale=14, color="0.2", lw=1.5, zorder=4,
                                 gid="weight"))
    ax.text(bob[0] + 0.08, bob[1] - 1.2, "$mg$", fontsize=12)
    tangent = (-math.cos(angle), -math.sin(angle))
    size = 1.2 * math.sin(angle)
    ax.add_patch(FancyArrowPatch(bob, (bob[0] + size * tangent[0], bob[1] + size * tangent[1]),
                                 arrowstyle="-|>", mutation_scale=14, color="C2", lw=1.8,
                                 zorder=4, gid="restoring"))
    ax.text(bob[0] - 1.2, bob[1] - 0.6, r"$mg\sin\theta$", color="C2", fontsize=12)
    ax.add_patch(Arc((0, 0), 0.5, 0.5, theta1=200, theta2=340, color="C4", lw=1.5))
    ax.text(-0.55, -0.45, r"$\tau,\ B$", color="C4", fontsize=12)
    return _finish(ax, (-1.4, 2.2), (-3.5, 0.4), title)


def dc_motor(ax=None, *,
             title="Armature circuit (left) and rotor with inertia and friction (right)"):
    """The armature-controlled DC motor: source, $R_a$, $L_a$ and the back-EMF in one
    loop, the rotor $J$ on the motor's shaft, and the friction $B$ to a wall.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new 8 x 3 in figure when None.
    title : str
        Title of the axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes, with the labels $v_a$, $R_a$, $L_a$, $e_b = K_e\\omega$, $i_a$,
        $J$ (the rotor, ``gid="rotor"``), $\\tau = K_t i_a$, $\\omega$ and $B$.
    """
    import schemdraw
    import schemdraw.elements as elm

    ax = _axes(ax, (8, 3.0))
    d = schemdraw.Drawing(canvas=ax)
    d.config(unit=2.5, fontsize=12)
    d += elm.SourceV().up().label("$v_a$")
    d += elm.Resistor().right().label("$R_a$")
    d += elm.Inductor().right().label("$L_a$")
    d += (rotor := elm.Motor().down())
    d += elm.Line().left().length(5.0)
    d.draw(show=False)
    c = rotor.center
    ax.text(c.x - 0.6, c.y, "$e_b = K_e\\omega$", ha="right", va="center", fontsize=12)
    ax.annotate("", xy=(1.9, 2.1), xytext=(0.9, 2.1),
                arrowprops={"arrowstyle": "-|>", "color": "C3", "lw": 1.5})
    ax.text(1.4, 1.75, "$i_a$", ha="center", va="center", fontsize=12, color="C3")
    ax.plot([c.x + 0.6, c.x + 2.1], [c.y, c.y], color="0.3", lw=4, solid_capstyle="butt")
    ax.add_patch(Circle((c.x + 2.9, c.y), 0.85, fc="#c6dbef", ec="k", lw=1.4, gid="rotor"))
    ax.text(c.x + 2.9, c.y, "$J$", ha="center", va="center", fontsize=12)
    ax.add_patch(FancyArrowPatch((c.x + 2.3, c.y + 1.15), (c.x + 3.5, c.y + 1.15),
                                 connectionstyle="arc3,rad=-0.4", arrowstyle="-|>",
                                 mutation_scale=14, color="C0"))
    ax.text(c.x + 2.9, c.y + 1.5, r"$\tau = K_t i_a$,  $\omega$", ha="center", fontsize=11,
            color="C0")
    ax.plot([c.x + 3.75, c.x + 4.85], [c.y, c.y], color="k", lw=1.4)
    ax.add_patch(Rectangle((c.x + 4.55, c.y - 0.3), 0.7, 0.6, fill=False, ec="k", lw=1.4,
                           gid="friction"))
    ax.plot([c.x + 5.25, c.x + 5.7], [c.y, c.y], color="k", lw=1.4)
    ax.plot([c.x + 5.7, c.x + 5.7], [c.y - 0.6, c.y + 0.6], color="k", lw=2.5)
    ax.text(c.x + 4.9, c.y - 0.5, "$B$", ha="center", va="top", fontsize=12)
    return _finish(ax, (-1.0, c.x + 6.0), (-0.4, 3.2), title)


def liquid_tank(ax=None, *, title="Liquid tank with a laminar outlet"):
    """A tank of area $A$ filled to $h$, an inflow from above and an outlet valve $R$.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new 6.4 x 3.4 in figure when None.
    title : str
        Title of the axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes: the liquid (``gid="liquid"``), the labels "area $A$", $h$,
        $q_{in}$, "outlet $R$" and $q_{out} = h/R$, and the valve (``gid="valve"``).
    """
    ax = _axes(ax, (6.4, 3.4))
    level = 1.7
    ax.add_patch(Rectangle((0, 0), 3, level, fc=MASS_COLOR, ec="none", gid="liquid"))
    ax.plot([0, 0, 3, 3], [3, 0, 0, 3], color="k", lw=2)                      # walls
    ax.plot([0, 3], [level, level], color="#3182bd", lw=1.5)                  # surface
    ax.text(1.5, level + 0.12, "area $A$", ha="center", fontsize=11)
    ax.add_patch(FancyArrowPatch((0.4, 0), (0.4, level), arrowstyle="<|-|>",
                                 mutation_scale=12, color="k", lw=1.2))
    ax.text(0.5, level / 2, "$h$", va="center", fontsize=13)
    ax.plot([0.9, 0.9, 1.5], [3.4, 2.9, 2.9], color="k", lw=1.4)              # inlet pipe
    ax.add_patch(FancyArrowPatch((1.2, 2.9), (1.2, 2.1), arrowstyle="-|>",
                                 mutation_scale=16, color=FORCE_COLOR, lw=2))
    ax.text(1.35, 2.55, "$q_{in}$", fontsize=12, color=FORCE_COLOR)
    ax.plot([3, 5.6], [0.35, 0.35], color="k", lw=1.4)                        # outlet pipe
    ax.plot([3, 5.6], [0.05, 0.05], color="k", lw=1.4)
    ax.add_patch(Polygon([[3.9, 0.45], [3.9, -0.05], [4.6, 0.45], [4.6, -0.05]],
                         closed=True, fc="0.8", ec="k", lw=1.2, gid="valve"))
    ax.text(4.25, 0.62, "outlet $R$", ha="center", fontsize=11)
    ax.add_patch(FancyArrowPatch((5.0, 0.2), (6.1, 0.2), arrowstyle="-|>",
                                 mutation_scale=16, color=FORCE_COLOR, lw=2))
    ax.text(5.55, -0.25, "$q_{out} = h/R$", ha="center", fontsize=11, color=FORCE_COLOR)
    return _finish(ax, (-0.3, 6.3), (-0.45, 3.5), title)


def thermal_mass(ax=None, *, title="Thermal mass losing heat to its surroundings"):
    """A body of temperature $T$ and heat capacity $C_{th}$, heated by $q_{in}$ and
    losing $(T - T_{amb})/R_{th}$ to its surroundings.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new 6 x 2.8 in figure when None.
    title : str
        Title of the axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes: the body (``gid="body"``), the heating arrow $q_{in}$ into it,
        three loss arrows out of it, and the labels $(T - T_{amb})/R_{th}$ and
        "ambient $T_{amb}$".
    """
    ax = _axes(ax, (6.0, 2.8))
    ax.add_patch(Rectangle((1.5, 0.3), 2.2, 1.4, fc="#fdae6b", ec="k", lw=1.4, gid="body"))
    ax.text(2.6, 1.15, "body", ha="center", fontsize=11)
    ax.text(2.6, 0.7, "$T$, $C_{th}$", ha="center", fontsize=12)
    ax.add_patch(FancyArrowPatch((0.0, 1.0), (1.45, 1.0), arrowstyle="-|>",
                                 mutation_scale=16, color=FORCE_COLOR, lw=2, gid="heating"))
    ax.text(0.7, 1.15, "$q_{in}$", ha="center", fontsize=12, color=FORCE_COLOR)
    for y in (0.55, 1.0, 1.45):
        ax.add_patch(FancyArrowPatch((3.75, y), (5.0, y), arrowstyle="-|>",
                                     mutation_scale=12, color="#3182bd", lw=1.5,
                                     connectionstyle="arc3,rad=0.25", gid="loss"))
    ax.text(4.4, 1.75, "$(T - T_{amb})/R_{th}$", ha="center", fontsize=11, color="#3182bd")
    ax.text(5.15, 1.0, "ambient\n$T_{amb}$", va="center", fontsize=11)
    return _finish(ax, (-0.1, 6.3), (0.1, 2.0), title)


def inverting_stage(title: str, inputs, feedback, *, ax=None, figsize=(4.6, 2.6)):
    """An inverting op-amp stage: ``inputs`` in series from $v_{in}$ to the inverting
    input, each entry of ``feedback`` one parallel branch from that input to $v_{out}$.

    Parameters
    ----------
    title : str
        Title of the axes.
    inputs, feedback : sequence of (str, str)
        Elements as (kind, label); kind is "impedance" (a box), "resistor",
        "capacitor" or "inductor", label the text beside it, e.g.
        ``[("resistor", "$R_{in}$")]``.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure of ``figsize`` [in] when None.
    figsize : (float, float)
        Size of the new figure [in].

    Returns
    -------
    matplotlib.axes.Axes
        The axes: the op-amp with its non-inverting input grounded, the input
        elements, the feedback branches, and the terminals $v_{in}$ and $v_{out}$.

    Examples
    --------
    >>> ax = inverting_stage("Integrator", [("resistor", "$R$")], [("capacitor", "$C$")])
    >>> sorted(t.get_text() for t in ax.texts if t.get_text().startswith("$"))
    ['$C$', '$R$', '$v_{in}$', '$v_{out}$']
    """
    import schemdraw
    import schemdraw.elements as elm

    kinds = {"impedance": elm.ResistorIEC, "resistor": elm.Resistor,
             "capacitor": elm.Capacitor, "inductor": elm.Inductor}
    for kind, _ in (*inputs, *feedback):
        if kind not in kinds:
            raise ValueError(f"element kind must be one of {', '.join(kinds)}, got {kind!r}")
    if not inputs or not feedback:
        raise ValueError("inputs and feedback must each hold at least one element")
    ax = _axes(ax, figsize)
    d = schemdraw.Drawing(canvas=ax)
    d.config(unit=1.8, fontsize=11)
    op = d.add(elm.Opamp(leads=True))
    d += elm.Line().at(op.in2).left(0.5)
    d += elm.Ground()
    d += elm.Line().at(op.in1).left(0.75).dot()
    node = d.here
    for kind, label in inputs:
        d += kinds[kind]().left().label(label)
    d += elm.Dot(open=True).label("$v_{in}$", "left")
    for level, (kind, label) in enumerate(feedback):
        d += elm.Line().at(node).up(1.5 + 1.3 * level)
        d += kinds[kind]().tox(op.out).label(label)
        d += elm.Line().toy(op.out).dot()
    d += elm.Line().at(op.out).right(0.75).dot(open=True).label("$v_{out}$", "right")
    d.draw(show=False)
    ax.set_axis_off()
    ax.set_title(title, fontsize=11, pad=16)
    return ax


def _source_loop(ax, figsize, title, elements):
    """A voltage source $v_{in}$ drawn upwards, then ``elements`` round the loop."""
    import schemdraw
    import schemdraw.elements as elm

    ax = _axes(ax, figsize)
    d = schemdraw.Drawing(canvas=ax)
    d.config(unit=2.5, fontsize=12)
    d += elm.SourceV().up().label("$v_{in}$")
    for element in elements:
        d += element
    d.draw(show=False)
    ax.set_axis_off()
    if title:
        ax.set_title(title, fontsize=11, pad=18)
    return ax


def rc_circuit(ax=None, *, title="Series RC circuit, output $v_C$"):
    """The series RC circuit of notebook 01: the source $v_{in}$, $R$ along the top and
    $C$ down the right side, with the voltages $v_R$ and $v_C$ (the output) marked.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new 4.2 x 2.6 in figure when None.
    title : str
        Title of the axes ("" for none).

    Returns
    -------
    matplotlib.axes.Axes
        The axes, with the labels $v_{in}$ (left), $R$ and "+ $v_R$ −" (top, + on the
        source's side) and $C$ and "+ $v_C$ −" (right, + at the top, the marks
        outside the loop).

    Examples
    --------
    >>> ax = rc_circuit()
    >>> sorted(t.get_text() for t in ax.texts if t.get_text().startswith("$"))
    ['$C$', '$R$', '$v_C$', '$v_R$', '$v_{in}$']
    """
    import schemdraw.elements as elm

    return _source_loop(ax, (4.2, 2.6), title, [
        elm.Resistor().right().label("$R$").label(("+", "$v_R$", "−"), loc="bot"),
        elm.Capacitor().down().label(("+", "$v_C$", "−"), loc="bot").label("$C$"),
        elm.Line().left()])


def rl_circuit(ax=None, *, title="Series RL circuit, output $v_R$"):
    """The series RL circuit of notebook 01: the source $v_{in}$, $L$ along the top and
    $R$ down the right side, with the voltages $v_L$ and $v_R$ (the output) marked.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new 4.2 x 2.6 in figure when None.
    title : str
        Title of the axes ("" for none).

    Returns
    -------
    matplotlib.axes.Axes
        The axes, with the labels $v_{in}$ (left), $L$ and "+ $v_L$ −" (top, + on the
        source's side) and $R$ and "+ $v_R$ −" (right, + at the top, the marks
        outside the loop).

    Examples
    --------
    >>> ax = rl_circuit()
    >>> sorted(t.get_text() for t in ax.texts if t.get_text().startswith("$"))
    ['$L$', '$R$', '$v_L$', '$v_R$', '$v_{in}$']
    """
    import schemdraw.elements as elm

    return _source_loop(ax, (4.2, 2.6), title, [
        elm.Inductor().right().label("$L$").label(("+", "$v_L$", "−"), loc="bot"),
        elm.Resistor().down().label(("+", "$v_R$", "−"), loc="bot").label("$R$"),
        elm.Line().left()])


def series_rlc(ax=None, *, title="Series RLC circuit, output $v_C$"):
    """The series RLC circuit of notebook 02: the source $v_{in}$, $R$ along the top,
    $L$ down the right side and $C$ back along the bottom, its voltage $v_C$ (the
    output) marked.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new 4.4 x 3 in figure when None.
    title : str
        Title of the axes ("" for none).

    Returns
    -------
    matplotlib.axes.Axes
        The axes, with the labels $v_{in}$ (left), $R$ (top), $L$ (right), and $C$
        below and "+ $v_C$ −" above the capacitor on the bottom side (+ on the
        inductor's side, the marks inside the loop).

    Examples
    --------
    >>> ax = series_rlc()
    >>> sorted(t.get_text() for t in ax.texts if t.get_text().startswith("$"))
    ['$C$', '$L$', '$R$', '$v_C$', '$v_{in}$']
    """
    import schemdraw.elements as elm

    return _source_loop(ax, (4.4, 3.0), title, [
        elm.Resistor().right().label("$R$"),
        elm.Inductor().down().label("$L$"),
        elm.Capacitor().left().label("$C$", loc="bot").label(("+", "$v_C$", "−"))])
