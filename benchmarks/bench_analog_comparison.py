"""Analogous Systems Comparison: one slider move and one animation frame, each
against the naive baseline, measured in the same run (see ``_common``).

The baseline is ``ipywidgets.interactive`` over ωn, ζ and the frame, calling
a function that builds both models, runs ``control.step_response`` on each,
draws a new figure with the drawing and the overlaid curves, and renders it
as the inline backend does (``print_figure``, ``bbox_inches="tight"``).
"""

from __future__ import annotations

import sys
from pathlib import Path

import control
import ipywidgets as widgets
import matplotlib

matplotlib.use("agg")
import matplotlib.pyplot as plt  # noqa: E402
from IPython.core.pylabtools import print_figure  # noqa: E402

from ctrlmodels import MassSpringDamper, SeriesRLC, analog  # noqa: E402
from ctrlmodels.microsims import AnalogComparison  # noqa: E402
from ctrlmodels.microsims.analog_comparison import FRAMES, RANGES  # noqa: E402
from ctrlmodels.microsims.msd_simulator import MassSpringDrawing  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
from _common import benchmark_microsim, interactive_baseline  # noqa: E402

MOVES = 120


def slider_walk(moves: int) -> list[dict]:
    """Drag ζ across its range in 1 % steps, then ωn."""
    values = {"wn": 5.0, "zeta": 0.2}
    walk = []
    for n in range(moves):
        name = "zeta" if n < moves // 2 else "wn"
        low, high = RANGES[name]
        values[name] = round(min(high, max(low, values[name] + (high - low) / 100)), 9)
        walk.append(dict(values))
    return walk


def naive_plot(wn, zeta, frame):
    msd = MassSpringDamper.from_wn_zeta(wn=wn, zeta=zeta, m=1.0)
    rlc = analog(msd, SeriesRLC)
    mech = control.step_response(msd.tf())
    elec = control.step_response(rlc.tf("q"), mech.time)
    k = round(frame * (len(mech.time) - 1) / (FRAMES - 1))
    fig, (ax_draw, ax) = plt.subplots(2, 1, figsize=(7.6, 4.3))
    MassSpringDrawing(ax_draw).place(float(mech.outputs[k]) * 10, 10.0)
    ax.plot(mech.time, mech.outputs, label="x")
    ax.plot(elec.time, elec.outputs, "--", label="q")
    ax.axvline(mech.time[k], color="k")
    ax.legend()
    print_figure(fig, "png", bbox_inches="tight")      # what the inline backend does
    plt.close(fig)


def baseline_widget():
    controls = {"wn": widgets.FloatSlider(value=5, min=1, max=20),
                "zeta": widgets.FloatSlider(value=0.2, min=0, max=2, step=0.01),
                "frame": widgets.IntSlider(value=60, min=0, max=FRAMES - 1)}
    return interactive_baseline(naive_plot, controls)


def main() -> None:
    benchmark_microsim("Analogous Systems Comparison", AnalogComparison, slider_walk(MOVES),
                       lambda sim, v: sim.update(wn=v["wn"], zeta=v["zeta"]), baseline_widget())


if __name__ == "__main__":
    main()
