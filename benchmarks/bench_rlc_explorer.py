"""One slider move of the RLC explorer against the naive `interact` baseline.

Both are measured in the same run on the same parameter sequence: a random
walk of slider steps (1/50 decade), as a student dragging R, L or C makes.

* explorer: ``RLCExplorer.update``: compute the response, update the artists
  and render the SVG layer (and the PNG background when the axes change) that
  the browser is sent.
* baseline: ``ipywidgets.interactive`` calling a function that does what a
  naive notebook does with the inline backend on each move:
  ``control.step_response`` of the model's transfer function, a new figure,
  plot, and the inline backend's render (``print_figure`` to PNG with
  ``bbox_inches="tight"``), then close.

Prints medians and 90th percentiles [ms] and the ratio of medians.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import control
import ipywidgets as widgets
import matplotlib
from IPython.core.pylabtools import print_figure

matplotlib.use("agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ctrlmodels import SeriesRLC  # noqa: E402
from ctrlmodels.microsims import RLCExplorer  # noqa: E402
from ctrlmodels.microsims.rlc_explorer import RANGES  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
from _common import benchmark_microsim, interactive_baseline  # noqa: E402

MOVES = 200


def slider_walk(moves: int, seed: int = 1) -> list[dict]:
    """Parameter sets visited by dragging one slider at a time, one step per move."""
    rng = np.random.default_rng(seed)
    position = {"R": math.log10(100.0), "L": math.log10(0.1), "C": math.log10(10e-6)}
    walk, name, direction = [], "R", 1
    for _ in range(moves):
        if rng.random() < 0.05:                      # let go, grab another slider
            name, direction = rng.choice(["R", "L", "C"]), rng.choice([-1, 1])
        low, high = (math.log10(x) for x in RANGES[name])
        step = direction / 50
        if not low <= position[name] + step <= high:
            direction = -direction
            step = -step
        position[name] += step
        walk.append({k: 10.0**v for k, v in position.items()})
    return walk


def naive_plot(R: float, L: float, C: float) -> None:
    response = control.step_response(SeriesRLC(R=R, L=L, C=C).tf())
    fig, ax = plt.subplots()
    ax.plot(response.time, response.outputs)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("v_C [V]")
    print_figure(fig, "png", bbox_inches="tight")      # what the inline backend does
    plt.close(fig)


def baseline_widget():
    sliders = {name: widgets.FloatLogSlider(value=value, min=-7, max=4)
               for name, value in {"R": 100.0, "L": 0.1, "C": 10e-6}.items()}
    return interactive_baseline(naive_plot, sliders)


def main() -> None:
    naive = baseline_widget()
    benchmark_microsim("RLC Circuit Response Explorer", RLCExplorer, slider_walk(MOVES),
                       lambda sim, v: sim.update(**v),
                       lambda v: naive({k: v[k] for k in ("R", "L", "C")}), animated=False)


if __name__ == "__main__":
    main()
