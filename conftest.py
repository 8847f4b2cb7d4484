"""The test run: one folder of solved derivations and one of pint's parsed units for all
of it, the distribution of tests over cores (pytest-xdist, ``--dist loadgroup``, as
run.py runs it), and what ``--quick`` leaves uncollected.

Every process of the run (xdist workers, nbval's kernels,
the subprocesses tests start) inherits $CTRLMODELS_DERIVATION_CACHE, a private folder
(``.venv/derivation-cache`` in run.py's environment, kept between runs; otherwise a
temporary one), so each model's laws are solved by sympy once
(``ctrlmodels.derivation.stored``); graded submissions do not see it (the sandbox
gives them an environment of their own). $CTRLMODELS_UNIT_CACHE (``.venv/unit-cache``)
holds pint's cache of its unit registry, filled here before any worker starts; a
graded submission gets a copy of it (``instructor/sandbox.py``).

Tests are spread in batches of up to ``BATCH`` neighbours of one module, except what
must run whole on one worker, which is one group:

* a notebook's nbval cells (they share one kernel, in order);
* every test of a module where one test uses a module-scoped fixture (a JupyterLab
  server, a built website, a graded batch of submissions, executed notebooks): on two
  workers it would be made twice, and the grading tests count the processes that
  their module's batch left behind.

Batches, not single tests: ``loadgroup`` hands a worker its next group only as the
last-but-two finishes, one message each way per group, and scans all the worker's groups
to count what is pending; one group per test made the quick run about a fifth slower
(36-42 s against 31-38 s, 2026-12-22, a noisy host).
"""

import collections
import os
import shutil
import sys
import tempfile
from pathlib import Path

import pytest

from ctrlmodels.derivation import CACHE_VARIABLE
from ctrlmodels.exercises._units import UNIT_CACHE_VARIABLE, warm_unit_cache

SHARED_SCOPES = ("module", "package", "session")
BATCH = 40      # tests of one module per group where no fixture binds them together


def _shares_a_fixture(item) -> bool:
    info = getattr(item, "_fixtureinfo", None)
    return info is not None and any(
        definition.scope in SHARED_SCOPES and definition.baseid
        for definitions in info.name2fixturedefs.values() for definition in definitions)


@pytest.hookimpl(tryfirst=True)   # before xdist reads the marks
def pytest_collection_modifyitems(items):
    whole = {item.path for item in items if item.path.suffix == ".ipynb" or _shares_a_fixture(item)}
    loose = collections.Counter()
    for item in items:
        if item.path in whole:
            item.add_marker(pytest.mark.xdist_group(item.path.stem))
        else:
            batch = loose[item.path] // BATCH
            loose[item.path] += 1
            item.add_marker(pytest.mark.xdist_group(f"{item.path.stem}:{batch}"))


def _private_folder(config, variable: str, name: str) -> Path | None:
    """The folder for ``$variable``, set for this process and those it starts: ``.venv/name``
    in run.py's environment (kept from run to run: the caches' keys name what they hold),
    otherwise a temporary one; None in an xdist worker (it inherits the folder) or where
    the caller set the variable."""
    if hasattr(config, "workerinput") or os.environ.get(variable):
        return None
    venv = Path(config.rootpath) / ".venv"
    if Path(sys.prefix).resolve() == venv.resolve():
        folder = venv / name
        folder.mkdir(mode=0o700, exist_ok=True)
    else:
        folder = Path(tempfile.mkdtemp(prefix=f"ctrlmodels-{name}-"))    # mode 700
        config.add_cleanup(lambda: shutil.rmtree(folder, ignore_errors=True))
    os.environ[variable] = str(folder)
    config.add_cleanup(lambda: os.environ.pop(variable, None))
    return folder


def pytest_configure(config):
    _private_folder(config, CACHE_VARIABLE, "derivation-cache")
    units = _private_folder(config, UNIT_CACHE_VARIABLE, "unit-cache")
    if units is not None:
        warm_unit_cache(units)    # before the workers and kernels that read it start


WHOLE_MODULE_INTEGRATION = "pytestmark = pytest.mark.integration"


def pytest_ignore_collect(collection_path, config):
    """Under ``-m "not integration"`` (run.py test --quick) a test module marked
    integration as a whole is not even imported: importing nbformat alone takes 5 s."""
    if (config.getoption("markexpr") == "not integration" and collection_path.suffix == ".py"
            and collection_path.name.startswith("test_")):
        return WHOLE_MODULE_INTEGRATION in collection_path.read_text() or None
    return None
