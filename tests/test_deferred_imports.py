"""``import ctrlmodels`` loads neither python-control nor SciPy nor matplotlib (see
``ctrlmodels/_deferred.py``): a grading kernel or a test's subprocess that never asks
for a transfer function does not pay their 3 s; the first call that needs one loads it."""

import subprocess
import sys

import pytest

from ctrlmodels._deferred import Deferred

HEAVY = {"control", "scipy", "matplotlib"}

PROBE = f"""
import sys
import ctrlmodels
print(sorted({{m.split('.')[0] for m in sys.modules}} & {HEAVY!r}))
rc = ctrlmodels.RCCircuit(R=1e3, C=1e-6)
print(rc.tau, sorted({{m.split('.')[0] for m in sys.modules}} & {HEAVY!r}))
import control
print(isinstance(rc.tf(), control.TransferFunction), float(rc.tf().den[0][0][-1]))
"""


@pytest.mark.integration     # a fresh Python: 2 s, left out of run.py test --quick
def test_importing_the_package_loads_no_heavy_module_until_one_is_needed():
    lines = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                           check=True).stdout.splitlines()
    assert lines[0] == "[]"
    assert lines[1] == "0.001 []", "a time constant needs no python-control"
    assert lines[2] == "True 1000.0", "tf() answers in python-control, 1/(RC) = 1000 1/s"


def test_a_deferred_module_is_the_module_at_first_use():
    import scipy.special

    special = Deferred("scipy.special")
    assert special.ellipk is scipy.special.ellipk
    assert special.ellipk(0.0) == pytest.approx(1.5707963267948966, rel=1e-15)   # K(0) = π/2
    assert repr(special) == "<deferred module 'scipy.special'>"


def test_a_missing_module_fails_at_first_use_naming_it():
    missing = Deferred("ctrlmodels_no_such_module")
    with pytest.raises(ModuleNotFoundError, match="ctrlmodels_no_such_module"):
        _ = missing.anything
