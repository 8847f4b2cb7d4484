"""Drive JupyterLab in headless Chromium: the browser tests and the latency benchmark.

``lab_server(notebooks)`` starts JupyterLab the way the README does
(``python3 run.py lab``), on 127.0.0.1 with a random token, over a temporary
folder holding copies of ``notebooks`` (JupyterLab's autosave would otherwise
write widget state back into the stored notebooks), and stops every process it
started when the ``with`` block ends.  ``open_and_run(page, lab, name)`` opens
one of them, waits for its kernel and runs every cell, until its microsims are
drawn: each is one anywidget whose view (``<div class="microsim">``) the browser
draws, with its own controls (see ``tests/browser/microsims``).
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"

# JupyterLab's announcements pop-up covers the page; autosave is not wanted either
PAGE_CONFIG = {"disabledExtensions": {"@jupyterlab/apputils-extension:announcements": True}}
USER_SETTINGS = {"@jupyterlab/docmanager-extension/plugin.jupyterlab-settings": {"autosave": False}}

MICROSIM = ".microsim"           # a microsim's view, drawn by the browser

# true when the microsim element ``m`` has drawn its plot (an SVG path with points)
DRAWN = "m => !!m.querySelector('svg path[d^=\"M\"]')"


@dataclasses.dataclass
class Lab:
    """A running JupyterLab: where it listens, its token and its folder of notebooks."""

    port: int
    token: str
    folder: Path
    process: subprocess.Popen

    @property
    def base(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def url(self, notebook: str) -> str:
        """The page of ``notebook`` (a name in ``folder``), token included."""
        return f"{self.base}/lab/tree/{notebook}?token={self.token}"

    def ready(self) -> bool:
        try:
            with urllib.request.urlopen(f"{self.base}/api/status?token={self.token}",
                                        timeout=2) as reply:
                return reply.status == 200
        except OSError:
            return False


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on (at the time of asking)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _write_json(path: Path, data) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data))


@contextlib.contextmanager
def lab_server(notebooks=(), extra_files: dict[str, str] | None = None,
               timeout: float = 90.0):
    """Run ``python3 run.py lab`` on copies of ``notebooks`` (paths); yield a :class:`Lab`.

    ``extra_files`` maps more file names to their text (a generated notebook).
    JupyterLab runs in its own process group, with a temporary Jupyter config
    directory (the announcements disabled, autosave off) and runtime directory;
    the group is terminated, then killed if need be, on the way out.
    """
    with tempfile.TemporaryDirectory(prefix="ctrlmodels-lab-") as tmp:
        tmp = Path(tmp)
        folder, config = tmp / "notebooks", tmp / "config"
        folder.mkdir()
        for path in notebooks:
            shutil.copy(path, folder / Path(path).name)
        for name, text in (extra_files or {}).items():
            (folder / name).write_text(text)
        _write_json(config / "labconfig" / "page_config.json", PAGE_CONFIG)
        for name, settings in USER_SETTINGS.items():
            _write_json(config / "lab" / "user-settings" / name, settings)
        env = dict(os.environ, JUPYTER_CONFIG_DIR=str(config),
                   JUPYTER_RUNTIME_DIR=str(tmp / "runtime"), PYTHONUNBUFFERED="1")
        port, token = free_port(), secrets.token_hex(16)
        log = open(tmp / "lab.log", "wb")  # noqa: SIM115 - closed below
        process = subprocess.Popen(
            [sys.executable, str(ROOT / "run.py"), "lab", "--no-browser", "--ip=127.0.0.1",
             f"--port={port}", "--ServerApp.port_retries=0",
             f"--IdentityProvider.token={token}",
             # run.py already sets --notebook-dir (ServerApp.root_dir), which takes one
             # value only: point the contents and the kernels at the copies instead
             f"--FileContentsManager.root_dir={folder}",
             f"--MappingKernelManager.root_dir={folder}",
             # window.jupyterapp, whose command registry run_command uses
             "--LabApp.expose_app_in_browser=True"],
            cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        lab = Lab(port=port, token=token, folder=folder, process=process)
        try:
            deadline = time.monotonic() + timeout
            while not lab.ready():
                if process.poll() is not None or time.monotonic() > deadline:
                    raise RuntimeError("JupyterLab did not start:\n"
                                       + (tmp / "lab.log").read_text(errors="replace")[-3000:])
                time.sleep(0.2)
            yield lab
        finally:
            _stop_group(process)
            log.close()


def _stop_group(process: subprocess.Popen, grace: float = 10.0) -> None:
    """Terminate the process group of ``process`` (JupyterLab and its kernels); kill if slow."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(process.pid, signal.SIGTERM)
    try:
        process.wait(grace)
    except subprocess.TimeoutExpired:
        pass
    with contextlib.suppress(ProcessLookupError):   # kernels left over, or a hung server
        os.killpg(process.pid, signal.SIGKILL)
    process.wait()


# ---------------------------------------------------------------------- notebook page
def wait_until(page, what: str, predicate: str, arg=None, timeout: float = 60_000) -> None:
    """Wait until the JavaScript ``predicate`` (called with ``arg``) is true on ``page``;
    past ``timeout`` ms fail with an error naming ``what`` was awaited."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    try:
        page.wait_for_function(predicate, arg=arg, timeout=timeout)
    except PlaywrightTimeout as error:
        raise AssertionError(f"JupyterLab at {page.url}: gave up after {timeout / 1000:.0f} s "
                             f"waiting for {what}") from error


# the notebook's session, through the application (``window.jupyterapp``): true when its
# kernel is started and idle
KERNEL_IDLE = """() => {
  const session = window.jupyterapp?.shell.currentWidget?.sessionContext;
  return !!session && session.isReady && !!session.session?.kernel
         && session.kernelDisplayStatus === 'idle';
}"""


def wait_idle(page, timeout: float = 60_000) -> None:
    """Wait until the notebook's kernel is started and idle (its session, as JupyterLab
    knows it)."""
    wait_until(page, "the notebook's kernel to be started and idle", KERNEL_IDLE,
               timeout=timeout)


def run_command(page, command: str, args: dict | None = None,
                timeout: float = 60_000) -> None:
    """Execute JupyterLab's ``command`` (an id such as ``notebook:run-all-cells``) through
    its command registry, once the command exists and is enabled.

    Commands are stable ids, unlike the menus' labels; ``window.jupyterapp`` is there
    because :func:`lab_server` starts JupyterLab with ``expose_app_in_browser``."""
    wait_until(page, f"JupyterLab's command {command!r} to be registered and enabled",
               """c => !!window.jupyterapp && window.jupyterapp.commands.hasCommand(c)
                       && window.jupyterapp.commands.isEnabled(c)""",
               arg=command, timeout=timeout)
    page.evaluate("async ([c, a]) => { await window.jupyterapp.commands.execute(c, a); }",
                  [command, args or {}])


def open_and_run(page, lab: Lab, notebook: str, figures: int = 1,
                 timeout: float = 120_000) -> None:
    """Open ``notebook`` in JupyterLab's single-document mode, wait for its kernel,
    run every cell (``notebook:run-all-cells``) and wait for ``figures`` microsims
    drawn, and the kernel's idle."""
    page.goto(f"{lab.base}/doc/tree/{notebook}?token={lab.token}")
    wait_until(page, f"the notebook {notebook} to open (.jp-Notebook)",
               "() => !!document.querySelector('.jp-Notebook')", timeout=timeout)
    wait_idle(page, timeout)        # before that, Run All would ask for a kernel
    run_command(page, "notebook:run-all-cells", timeout=timeout)
    wait_until(page, f"{figures} microsim(s) drawn ({MICROSIM} with its plot)",
               f"([sel, n]) => [...document.querySelectorAll(sel)].filter({DRAWN})"
               ".length >= n", arg=[MICROSIM, figures], timeout=timeout)
    wait_idle(page, timeout)


def shutdown_kernels(lab: Lab) -> None:
    """Shut down every kernel of ``lab`` (through its REST API)."""
    def call(method, path):
        request = urllib.request.Request(f"{lab.base}{path}?token={lab.token}", method=method)
        with urllib.request.urlopen(request, timeout=10) as reply:
            return json.loads(reply.read() or b"null")
    for kernel in call("GET", "/api/kernels"):
        with contextlib.suppress(OSError):
            call("DELETE", f"/api/kernels/{kernel['id']}")


class PageErrors:
    """Console errors and uncaught exceptions of a JupyterLab page, from
    ``browser.watch_console``, less two kinds that are not the microsims':

    * failed loads from other hosts than JupyterLab's (this machine is offline;
      the self-check quizzes ask a CDN for MathJax);
    * exceptions thrown by ``<script>``s in HTML outputs, which JupyterLab
      evaluates (``evalInContext``): the quizzes' scripts, which read
      ``MathJax.version`` and JupyterLab 4 has none.  The microsims are widgets and
      run no such scripts.
    """

    def __init__(self, page, lab: Lab):
        import browser

        self.all, self.ignored = [], []
        browser.watch_console(page, self.all)
        page.on("console", lambda msg: self.ignored.append(msg.text) if msg.type == "error"
                and msg.text.startswith("Failed to load resource")
                and not (msg.location.get("url") or "").startswith(lab.base) else None)
        page.on("pageerror", lambda exc: self.ignored.append(str(exc))
                if "evalInContext" in (exc.stack or "") else None)

    def relevant(self) -> list[str]:
        ignored = list(self.ignored)
        kept = []
        for error in self.all:
            if error in ignored:
                ignored.remove(error)
            else:
                kept.append(error)
        return kept


# ---------------------------------------------------------------------- microsims
def microsim(page, index: int = 0):
    """The ``index``-th microsim's view on the page."""
    return page.locator(MICROSIM).nth(index)
