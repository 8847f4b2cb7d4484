"""Shared pieces of the microsim benchmarks: interleaved timing and the report."""

from __future__ import annotations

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


def report(title: str, times: dict, baseline: str) -> None:
    """Print median and 90th percentile of each, and each one's ratio to ``baseline``."""
    print(title)
    for name, t in times.items():
        print(f"  {name:44s} median {np.median(t):7.2f} ms   p90 {np.percentile(t, 90):7.2f} ms")
    for name, t in times.items():
        if name != baseline:
            print(f"  ratio of medians, baseline / {name}: "
                  f"{np.median(times[baseline]) / np.median(t):.1f}x")
