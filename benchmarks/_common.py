"""Shared pieces of the microsim benchmarks: interleaved timing and the report."""

from __future__ import annotations

import math
import time

import numpy as np


def time_interleaved(actions: dict, walk) -> dict:
    """Milliseconds per step of each action, taking turns step by step so that a
    change in the machine's load hits all of them alike."""
    times = {name: [] for name in actions}
    for values in walk:
        for name, action in actions.items():
            start = time.perf_counter()
            action(values)
            times[name].append(time.perf_counter() - start)
    return {name: np.array(t) * 1e3 for name, t in times.items()}


def report(title: str, times: dict, baseline: str, compared=None) -> None:
    """Print median and 90th percentile of each, and the ratio of ``baseline`` to each of
    ``compared`` (default: all the others)."""
    print(title)
    for name, t in times.items():
        print(f"  {name:44s} median {np.median(t):7.2f} ms   p90 {np.percentile(t, 90):7.2f} ms")
    for name, t in times.items():
        if name != baseline and (compared is None or name in compared):
            print(f"  ratio of medians, baseline / {name}: "
                  f"{np.median(times[baseline]) / np.median(t):.1f}x")


BASELINE = "baseline: interact + inline, new figure"
MICROSIM = "microsim: compute + SVG layers for the browser"
LOOK_AHEAD = "then: look-ahead, the next step either way"


def benchmark_microsim(title: str, factory, walk, set_values, baseline, animated: bool = True,
                       frames: int = 121) -> None:
    """Time slider moves (and animation frames) of a microsim against ``baseline``.

    A step of the microsim is everything the kernel does for it: compute the
    response, update the artists and render what changed as the SVG layers (and,
    when the axes change, the PNG background) that go to the browser.
    ``set_values(sim, values)`` applies one step of ``walk``; ``baseline(values)``
    is the naive version of the same step (with a "frame" entry for animation frames).
    After each move it also times the look-ahead the kernel draws after a one-step
    move (the moved slider's next step either way, not shown), work done once the
    move's own picture has gone.
    """
    sim = factory()
    middle = frames // 2
    for values in walk[:3]:                          # warm up every path
        set_values(sim, values)
        baseline(dict(values, frame=middle))
    before = sim.slider_values()

    def look_ahead(values):
        """What the kernel does after a one-step move: the moved slider's next steps."""
        now = sim.slider_values()
        moved = [n for n in now if not math.isclose(now[n], before[n])] or list(now)
        before.update(now)
        sim.look_ahead(moved[0])

    moves = time_interleaved({MICROSIM: lambda v: set_values(sim, v), LOOK_AHEAD: look_ahead,
                              BASELINE: lambda v: baseline(dict(v, frame=middle))}, walk)
    report(f"{title}, {len(walk)} slider moves", moves, BASELINE, compared=[MICROSIM])
    if not animated:
        return
    set_values(sim, walk[-1])
    steps = [dict(walk[-1], frame=(3 * n) % frames) for n in range(1, len(walk) + 1)]
    played = time_interleaved({MICROSIM: lambda v: sim.show_frame(v["frame"]),
                               BASELINE: baseline}, steps)
    report(f"{title}, {len(steps)} animation frames", played, BASELINE)


def interactive_baseline(function, controls: dict):
    """``ipywidgets.interactive(function, **controls)``, driven by setting its sliders.

    Returns ``move(values)``, which sets each control to ``values[name]``; only the
    controls that change fire the function.  Outside a kernel the interactive's
    Output widget prints terminal escapes, which are discarded.
    """
    import contextlib
    import io

    import ipywidgets as widgets

    with contextlib.redirect_stdout(io.StringIO()):
        box = widgets.interactive(function, **controls)

    def move(values):
        with contextlib.redirect_stdout(io.StringIO()):
            for slider, name in zip(box.kwargs_widgets, controls, strict=True):
                slider.value = values[name]
    return move
