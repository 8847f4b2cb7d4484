"""The monic coefficients of every model's transfer functions (``ctrlmodels/derivation.py:
monic_coefficients``): each coefficient cancelled to lowest terms, against the same with
sympy's ``simplify``, as before, in the same run.

Over every lumped model of the package and each of its (input, output) pairs: the two must
give equal coefficients (checked here, symbolically); prints each pair's time, from an
empty sympy cache each time (what a process that finds no stored derivation spends):
medians, 90th percentiles, totals and the ratio of medians.
``python3 benchmarks/bench_derivation.py``
"""

from __future__ import annotations

import time

import numpy as np
import sympy
from sympy.core.cache import clear_cache

import ctrlmodels
from ctrlmodels import derivation
from ctrlmodels.lumped import LumpedModel


def transfer_functions() -> list:
    """Every model's transfer function from each input to each other signal it has."""
    found = []
    for name in ctrlmodels.__all__:
        model = getattr(ctrlmodels, name)
        if not (isinstance(model, type) and issubclass(model, LumpedModel)):
            continue
        laws = model.laws()
        for source in laws.inputs:
            for signal in laws.signals:
                if signal.name not in laws.inputs:
                    found.append(derivation.transfer_function(laws, source, signal.name))
    return found


def simplified(expr):
    """The baseline: ``monic_coefficients`` as it was, with ``simplify`` for each one."""
    return derivation.monic_coefficients(expr, reduce=sympy.simplify)


def timed(function, expressions) -> tuple[list[float], list]:
    seconds, results = [], []
    for expr in expressions:
        clear_cache()
        start = time.perf_counter()
        results.append(function(expr))
        seconds.append(time.perf_counter() - start)
    return seconds, results


def main() -> None:
    expressions = transfer_functions()
    cancelled, ours = timed(derivation.monic_coefficients, expressions)
    simplify, theirs = timed(simplified, expressions)
    for a, b in zip(ours, theirs, strict=True):
        assert all(sympy.cancel(x - y) == 0 for x, y in zip(a[0] + a[1], b[0] + b[1],
                                                               strict=True)), (a, b)
    print(f"{len(expressions)} transfer functions of the package's models")
    print("| coefficients | median [ms] | p90 [ms] | total [s] |\n|---|---|---|---|")
    for name, values in (("cancelled (as derived)", cancelled),
                         ("baseline: simplified", simplify)):
        print(f"| {name} | {1e3 * np.median(values):.1f} | "
              f"{1e3 * np.percentile(values, 90):.1f} | {sum(values):.2f} |")
    print(f"simplified / cancelled (medians): {np.median(simplify) / np.median(cancelled):.1f}x")


if __name__ == "__main__":
    main()
