"""The test run: one folder of solved derivations for all of it, and the distribution of
tests over cores (pytest-xdist, ``--dist loadgroup``, as run.py runs it), and what
``--quick`` leaves uncollected.

Every process of the run (xdist workers, nbval's kernels,
the subprocesses tests start) inherits $CTRLMODELS_DERIVATION_CACHE, a private folder
(``.venv/derivation-cache`` in run.py's environment, kept between runs; otherwise a
temporary one), so each model's laws are solved by sympy once
(``ctrlmodels.derivation.stored``); graded submissions do not see it (the sandbox
gives them an environment of their own).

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


def pytest_configure(config):
    if hasattr(config, "workerinput") or os.environ.get(CACHE_VARIABLE):
        return      # an xdist worker (it inherits the folder), or the caller chose one
    venv = Path(config.rootpath) / ".venv"
    if Path(sys.prefix).resolve() == venv.resolve():
        # run.py's environment: kept from run to run (the keys name the sources and sympy)
        folder = venv / "derivation-cache"
        folder.mkdir(mode=0o700, exist_ok=True)
    else:
        folder = Path(tempfile.mkdtemp(prefix="ctrlmodels-derivations-"))    # mode 700
        config.add_cleanup(lambda: shutil.rmtree(folder, ignore_errors=True))
    os.environ[CACHE_VARIABLE] = str(folder)
    config.add_cleanup(lambda: os.environ.pop(CACHE_VARIABLE, None))


WHOLE_MODULE_INTEGRATION = "pytestmark = pytest.mark.integration"


def pytest_ignore_collect(collection_path, config):
    """Under ``-m "not integration"`` (run.py test --quick) a test module marked
    integration as a whole is not even imported: importing nbformat alone takes 5 s."""
    if (config.getoption("markexpr") == "not integration" and collection_path.suffix == ".py"
            and collection_path.name.startswith("test_")):
        return WHOLE_MODULE_INTEGRATION in collection_path.read_text() or None
    return None
