"""Headless Chromium for the browser tests and benchmarks.

Debian's ``chromium`` package is the browser (``apt-get install chromium``;
``.ci/run`` installs it); Playwright drives it and never downloads a browser of
its own.
"""

from __future__ import annotations

import os
import shutil
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ARTIFACTS = ROOT / "test-artifacts"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run"]


def chromium_path() -> str | None:
    """The system Chromium, or None when it is not installed."""
    found = os.environ.get("CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
    return found if Path(found).exists() else None


@contextmanager
def chromium():
    """Yield a Playwright ``Browser`` on the system Chromium; close it afterwards."""
    path = chromium_path()
    if path is None:
        raise FileNotFoundError("chromium is not installed: run `apt-get install chromium`")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=path, args=FLAGS, headless=True)
        try:
            yield browser
        finally:
            browser.close()


def watch_console(page, errors: list) -> None:
    """Append the console errors and uncaught exceptions of ``page`` to ``errors``."""
    page.on("console", lambda msg: errors.append(msg.text) if msg.type == "error" else None)
    page.on("pageerror", lambda exc: errors.append(str(exc)))


def artifact(name: str) -> Path:
    """Path for a test artifact (screenshots), in ``test-artifacts/``."""
    ARTIFACTS.mkdir(exist_ok=True)
    return ARTIFACTS / name
