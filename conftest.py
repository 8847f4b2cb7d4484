"""Test distribution over cores (pytest-xdist, ``--dist loadgroup``, as run.py runs it).

Unit tests are spread one by one.  What must run whole on one worker is put in a
group: a notebook's nbval cells (they share one kernel, in order) and a browser-test
module (its JupyterLab server or built website is a module fixture).
"""

import pytest


@pytest.hookimpl(tryfirst=True)   # before xdist reads the marks
def pytest_collection_modifyitems(items):
    for item in items:
        path = item.path
        if path.suffix == ".ipynb" or path.parent.name == "browser":
            item.add_marker(pytest.mark.xdist_group(path.stem))
