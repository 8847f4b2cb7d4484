"""Fixtures for the tests that open pages in headless Chromium.

Without chromium the browser tests are skipped, except where
``CTRLMODELS_BROWSER_TESTS=required`` (CI sets it) makes that a failure.
"""

import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
import browser as _browser  # noqa: E402


@pytest.fixture(scope="module")
def browser():
    if _browser.chromium_path() is None:
        message = "chromium is not installed (apt-get install chromium; .ci/run does it)"
        if os.environ.get("CTRLMODELS_BROWSER_TESTS") == "required":
            pytest.fail(message)
        pytest.skip(message)
    with _browser.chromium() as b:
        yield b
