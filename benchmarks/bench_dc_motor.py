"""DC Motor Model Visualization: one slider move and one animation frame, each
against the naive baseline, measured in the same run.

* simulator: ``DCMotorSimulator.update`` (or ``show_frame``), with the SVG
  layers (and PNG background) rendered for the browser.
* baseline: ``ipywidgets.interactive`` over the four sliders and the frame,
  calling a function that runs ``control.step_response`` for speed and
  current, builds a new figure with the drawing and four plots, and renders
  it as the inline backend does (``print_figure``, ``bbox_inches="tight"``).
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

from ctrlmodels.microsims import DCMotorSimulator  # noqa: E402
from ctrlmodels.microsims.dc_motor import FRAMES, RANGES, MotorDrawing, motor  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
from _common import benchmark_microsim, interactive_baseline  # noqa: E402

MOVES = 120


def slider_walk(moves: int) -> list[dict]:
    """Drag R_a up and down its range in 1 % steps, then K_t."""
    values = {"V": 12.0, "J": 0.01, "Ra": 1.0, "Kt": 0.05}
    walk = []
    for n in range(moves):
        name = "Ra" if n < moves // 2 else "Kt"
        low, high = RANGES[name]
        values[name] = round(min(high, max(low, values[name] + (high - low) / 100)), 9)
        walk.append(dict(values))
    return walk


def naive_plot(V, J, Ra, Kt, frame):
    plant = motor(V=V, J=J, Ra=Ra, Kt=Kt)
    speed = control.step_response(V * plant.tf("omega"))
    current = control.step_response(V * plant.tf("i_a"), speed.time)
    k = round(frame * (len(speed.time) - 1) / (FRAMES - 1))
    fig = plt.figure(figsize=(7.6, 4.6))
    drawing = MotorDrawing(fig.add_axes((0.02, 0.6, 0.96, 0.39)))
    drawing.place(float(speed.outputs[k]) * speed.time[k], 0.5)
    for n, (y, label) in enumerate(((current.outputs, "i_a"), (speed.outputs, "omega"),
                                    (V + 0 * speed.time, "v_a"), (Kt * current.outputs, "tau"))):
        ax = fig.add_subplot(4, 2, 5 + n)
        ax.plot(speed.time, y)
        ax.axvline(speed.time[k], color="k")
        ax.set_title(label)
    print_figure(fig, "png", bbox_inches="tight")      # what the inline backend does
    plt.close(fig)


def baseline_widget():
    controls = {"V": widgets.FloatSlider(value=12, min=0, max=24),
                "J": widgets.FloatSlider(value=0.01, min=0.001, max=0.1, step=0.001),
                "Ra": widgets.FloatSlider(value=1.0, min=0.5, max=5, step=0.01),
                "Kt": widgets.FloatSlider(value=0.05, min=0.01, max=0.1, step=0.001),
                "frame": widgets.IntSlider(value=60, min=0, max=FRAMES - 1)}
    return interactive_baseline(naive_plot, controls)


def main() -> None:
    benchmark_microsim("DC Motor Model Visualization", DCMotorSimulator, slider_walk(MOVES),
                       lambda sim, v: sim.update(**{n: v[n] for n in ("V", "J", "Ra", "Kt")}),
                       baseline_widget())


if __name__ == "__main__":
    main()
