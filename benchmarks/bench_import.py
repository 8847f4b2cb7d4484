"""``import ctrlmodels`` in a fresh interpreter, against the same import with python-control
and SciPy's solvers loaded eagerly, as the package did before ``ctrlmodels/_deferred.py``.

Every grading kernel, every hidden-check process and every subprocess of the tests
starts with this import.  Runs both, alternating, ``--runs`` times; prints medians,
90th percentiles and the ratio of medians.

``--against PYTHON`` also times ``import control`` (after pyplot, as a lesson's first
cell imports them) in this interpreter and in another environment's, alternating: how
``tools/lock-constraints.txt`` measured what a newer SciPy costs (make that environment
with ``python3 -m venv V && V/bin/pip install control==X scipy==Y matplotlib==Z``).
``python3 benchmarks/bench_import.py [--runs N] [--against PYTHON]``
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time

import numpy as np

CASES = {
    "import ctrlmodels (deferred)": "import ctrlmodels",
    "baseline: the same, eager": "import ctrlmodels, control, scipy.integrate, "
                                 "scipy.optimize, scipy.special",
}


CONTROL = ("import time, matplotlib.pyplot; start = time.perf_counter(); import control; "
           "print(time.perf_counter() - start)")
VERSIONS = "import control, scipy; print(control.__version__, scipy.__version__)"


def seconds(code: str) -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True)
    return time.perf_counter() - start


def output(python: str, code: str) -> str:
    return subprocess.run([python, "-c", code], check=True, capture_output=True,
                          text=True).stdout.strip()


def compare_control(against: str, runs: int) -> None:
    """``import control`` here and in ``against``, alternating ``runs`` times."""
    pythons = {f"this environment (control, scipy {output(sys.executable, VERSIONS)})":
               sys.executable, f"baseline: {against} ({output(against, VERSIONS)})": against}
    times: dict[str, list[float]] = {name: [] for name in pythons}
    for _ in range(runs):
        for name, python in pythons.items():
            times[name].append(float(output(python, CONTROL)))
    print("\n| import control after pyplot | median [s] | p90 [s] | n |\n|---|---|---|---|")
    for name, values in times.items():
        print(f"| {name} | {np.median(values):.2f} | {np.percentile(values, 90):.2f} | {runs} |")
    ours, theirs = (float(np.median(v)) for v in times.values())
    print(f"baseline / this environment (medians): {theirs / ours:.2f}x")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=15)
    parser.add_argument("--against", metavar="PYTHON",
                        help="another environment's python to time `import control` in")
    options = parser.parse_args()
    runs = options.runs
    times: dict[str, list[float]] = {name: [] for name in CASES}
    for _ in range(runs):
        for name, code in CASES.items():
            times[name].append(seconds(code))
    print("| case | median [s] | p90 [s] | n |\n|---|---|---|---|")
    for name, values in times.items():
        print(f"| {name} | {np.median(values):.2f} | {np.percentile(values, 90):.2f} | {runs} |")
    deferred, eager = (float(np.median(v)) for v in times.values())
    print(f"eager / deferred (medians): {eager / deferred:.1f}x")
    if options.against:
        compare_control(options.against, runs)


if __name__ == "__main__":
    main()
