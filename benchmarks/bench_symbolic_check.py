"""Checking a wrong symbolic answer against two baselines, in the same run:

* without the exact screen at two rational points (``ctrlmodels/exercises/symbolic.py:
  _nonzero_somewhere``): sympy's ``cancel`` for every comparison;
* with sympy's ``simplify`` after ``cancel`` for the factor the diagnosis looks for,
  even when ``cancel`` leaves a rational function in lowest terms (``_lowest_terms``).

Over every symbolic exercise of every set: the four wrong answers the tests try (the
key + 1, × s, its reciprocal, its negative), twice the key and the key over each of its
symbols (slips by a factor), and each named slip. The feedback must be the same text in
all three (checked here); prints the time of each answer's whole check (what a student
waits for): median, 90th percentile, total and the ratios of medians.
``python3 benchmarks/bench_symbolic_check.py``
"""

from __future__ import annotations

import time

import numpy as np
import sympy
from sympy.core.cache import clear_cache

from ctrlmodels.exercises import Symbolic, all_sets, symbolic


def answers() -> list[tuple]:
    cases = []
    for exercise_set in all_sets():
        for ex in exercise_set:
            if not isinstance(ex.checker, Symbolic):
                continue
            s = ex.checker.symbols[ex.checker.variable]
            key = ex.answer_key
            factors = [2, *(x for x in ex.checker.symbols.values() if x != s)]
            wrong = [key + 1, key * s, 1 / key, -key, *(key / k for k in factors),
                     *ex.checker.alternatives.values()]
            cases += [(ex, sympy.sstr(w)) for w in wrong]
    return cases


def timed(cases) -> tuple[list[float], list[str]]:
    """Each answer's check time [s] and feedback, from an empty sympy cache (each run
    would otherwise find the results of the one before it)."""
    clear_cache()
    seconds, messages = [], []
    for ex, text in cases:
        start = time.perf_counter()
        messages.append(ex.check(text).message)
        seconds.append(time.perf_counter() - start)
    return seconds, messages


def baseline(cases, name: str, stand_in) -> tuple[list[float], list[str]]:
    """The times and feedback with ``symbolic.<name>`` replaced by ``stand_in``."""
    kept = getattr(symbolic, name)
    setattr(symbolic, name, stand_in)
    try:
        return timed(cases)
    finally:
        setattr(symbolic, name, kept)


def simplified(expr):
    """What the diagnosis did before ``_lowest_terms``: simplify after cancel, always."""
    return sympy.simplify(sympy.cancel(sympy.together(expr)))


def main() -> None:
    cases = answers()
    timed(cases[:5])                                  # sympy's caches and imports warm
    checked, said = timed(cases)
    runs = {"as checked": (checked, said),
            "baseline: exact only": baseline(cases, "_nonzero_somewhere", lambda expr: False),
            "baseline: simplify the factor": baseline(cases, "_lowest_terms", simplified)}
    for name in list(runs)[1:]:
        assert runs[name][1] == said, f"{name} changed a feedback"
    print(f"{len(cases)} wrong answers to {len({id(ex) for ex, _ in cases})} exercises")
    print("| check | median [ms] | p90 [ms] | total [s] |\n|---|---|---|---|")
    for name, (values, _) in runs.items():
        print(f"| {name} | {1e3 * np.median(values):.0f} | {1e3 * np.percentile(values, 90):.0f} "
              f"| {sum(values):.1f} |")
    for name in list(runs)[1:]:
        print(f"{name.removeprefix('baseline: ')} / as checked (medians): "
              f"{np.median(runs[name][0]) / np.median(checked):.1f}x")


if __name__ == "__main__":
    main()
