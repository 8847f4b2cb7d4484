"""Mass-Spring-Damper Simulator: one slider move and one animation frame, each
against the naive baseline, measured in the same run.

* simulator: ``MSDSimulator.update`` (or ``show_frame``), with the SVG layers
  (and PNG background) rendered for the browser.
* baseline: ``ipywidgets.interactive`` over m, b, k and the frame number,
  calling a function that computes ``control.step_response``, builds a new
  figure with the drawing and both plots, and renders it as the inline
  backend does (``print_figure`` to PNG, ``bbox_inches="tight"``).

Prints medians and 90th percentiles [ms] and the ratios of medians.
"""

from __future__ import annotations

import sys
from pathlib import Path

import control
import ipywidgets as widgets
import matplotlib

matplotlib.use("agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from IPython.core.pylabtools import print_figure  # noqa: E402

from ctrlmodels import MassSpringDamper  # noqa: E402
from ctrlmodels.microsims import MSDSimulator  # noqa: E402
from ctrlmodels.microsims.msd_simulator import FRAMES, RANGES, STEP_FORCE  # noqa: E402
from ctrlmodels.microsims.msd_simulator import MassSpringDrawing  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
from _common import benchmark_microsim, interactive_baseline  # noqa: E402

MOVES = 150


def slider_walk(moves: int, seed: int = 2) -> list[dict]:
    """Values visited by dragging m, b or k in 1 % steps of its range."""
    rng = np.random.default_rng(seed)
    values = {"m": 2.0, "b": 4.0, "k": 50.0}
    walk, name, direction = [], "k", 1
    for _ in range(moves):
        if rng.random() < 0.05:
            name, direction = str(rng.choice(["m", "b", "k"])), int(rng.choice([-1, 1]))
        low, high = RANGES[name]
        step = direction * (high - low) / 100
        if not low <= values[name] + step <= high:
            direction, step = -direction, -step
        values[name] = round(values[name] + step, 9)
        walk.append(dict(values))
    return walk


def naive_plot(m: float, b: float, k: float, frame: int) -> None:
    response = control.step_response(STEP_FORCE * MassSpringDamper(m=m, b=b, k=k).tf())
    i = round(frame * (len(response.time) - 1) / (FRAMES - 1))
    fig, (ax_draw, ax_x) = plt.subplots(1, 2, figsize=(7.6, 3.4))
    drawing = MassSpringDrawing(ax_draw)
    drawing.place(1.6 * response.outputs[i] / np.abs(response.outputs).max(), STEP_FORCE)
    ax_x.plot(response.time, response.outputs)
    ax_x.axvline(response.time[i], color="k")
    ax_x.set_xlabel("time [s]")
    print_figure(fig, "png", bbox_inches="tight")      # what the inline backend does
    plt.close(fig)


def baseline_widget():
    controls = {"m": widgets.FloatSlider(value=2.0, min=0.5, max=10),
                "b": widgets.FloatSlider(value=4.0, min=0, max=20),
                "k": widgets.FloatSlider(value=50.0, min=10, max=200),
                "frame": widgets.IntSlider(value=0, min=0, max=FRAMES - 1)}
    return interactive_baseline(naive_plot, controls)


def main() -> None:
    benchmark_microsim("Mass-Spring-Damper Simulator", MSDSimulator, slider_walk(MOVES),
                       lambda sim, v: sim.update(**{n: v[n] for n in ("m", "b", "k")}),
                       baseline_widget())


if __name__ == "__main__":
    main()
