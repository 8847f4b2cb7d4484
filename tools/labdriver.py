"""Drive JupyterLab in headless Chromium: the browser tests and the latency benchmark.

``lab_server(notebooks)`` starts JupyterLab the way the README does
(``python3 run.py lab``), on 127.0.0.1 with a random token, over a temporary
folder holding copies of ``notebooks`` (JupyterLab's autosave would otherwise
write widget state back into the stored notebooks), and stops every process it
started when the ``with`` block ends.  ``open_and_run(page, lab, name)`` opens
one of them, waits for its kernel and runs every cell.  The rest are small
helpers for ipywidgets sliders and for a microsim's plot: an ipywidgets ``GridBox``
(class ``microsim-plot``) stacking, in one grid cell, an ``Image`` widget (an ``<img>``,
the PNG background, replaced only when the axes rescale) and an ``HTML`` widget whose
value, a ``<div class="microsim-layers">`` of inline ``<svg>`` elements (the curves and, when
animated, the cursors), the kernel replaces on every change.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import os
import re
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

PLOT = ".microsim-plot"          # a microsim's plot: background <img> + HTML of inline SVGs
LAYERS = ".microsim-layers"      # the HTML widget's content: the plot's SVG layers

# true when the plot element ``p`` shows its picture: the background <img> loaded and
# the SVG layers in place
PLOT_LOADED = """p => {
  const img = p.querySelector('img');
  return !!img && !!img.src && img.complete && img.naturalWidth > 0
         && !!p.querySelector('.microsim-layers svg');
}"""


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
    run every cell (``notebook:run-all-cells``) and wait for ``figures`` microsim plots,
    each with its background loaded and its SVG layers in place, and the kernel's idle."""
    page.goto(f"{lab.base}/doc/tree/{notebook}?token={lab.token}")
    wait_until(page, f"the notebook {notebook} to open (.jp-Notebook)",
               "() => !!document.querySelector('.jp-Notebook')", timeout=timeout)
    wait_idle(page, timeout)        # before that, Run All would ask for a kernel
    run_command(page, "notebook:run-all-cells", timeout=timeout)
    wait_until(page, f"{figures} microsim plot(s) drawn ({PLOT} with its background and "
               "SVG layers)",
               f"([sel, n]) => [...document.querySelectorAll(sel)].filter({PLOT_LOADED})"
               ".length >= n", arg=[PLOT, figures], timeout=timeout)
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


# ---------------------------------------------------------------------- widgets
def microsim(page, index: int = 0):
    """The output holding the ``index``-th microsim (its ``.microsim-plot``) on the page."""
    return page.locator(f".jp-OutputArea-output:has({PLOT})").nth(index)


def slider(scope, label: str):
    """The slider described as ``label``: look it up again before each use, since the
    widget DOM may be re-rendered."""
    page = getattr(scope, "page", scope)           # a Locator, or the Page itself
    return scope.locator(".widget-slider").filter(
        has=page.locator(".widget-label", has_text=re.compile(f"^{re.escape(label)}$")))


def slider_value(scope, label: str) -> float:
    """The slider's position as noUiSlider reports it (``aria-valuetext``): the value,
    or its logarithm for a log slider."""
    return float(slider(scope, label).locator(".noUi-handle").get_attribute("aria-valuetext"))


def press_slider(scope, label: str, key: str = "ArrowRight", times: int = 1) -> None:
    """Focus the slider's handle and press ``key`` ``times`` times (one step each)."""
    handle = slider(scope, label).locator(".noUi-handle")
    handle.focus()
    for _ in range(times):
        handle.press(key)


def readout(scope, label: str):
    """The value cell of the readout-table row whose label starts with ``label``."""
    first = scope.page.locator("td:first-child", has_text=re.compile(f"^{re.escape(label)}"))
    return scope.locator("tr").filter(has=first).locator("td:last-child")


def button(scope, text: str):
    """The button that reads ``text`` (its icon aside)."""
    return scope.locator("button").filter(has_text=re.compile(f"^{re.escape(text)}$"))


def play_button(scope, icon: str):
    """A button of the Play widget, by its icon: 'play' (or 'pause'), 'stop', 'retweet'."""
    return scope.locator(f".widget-play button:has(.fa-{icon})")


# Resolves once the plot element ``p`` shows its picture (``PLOT_LOADED``) and nothing
# in it has changed (a node added or removed: the HTML widget's layers replaced; an
# ``src``: a new background) for ``quiet`` ms, or after ``limit`` ms (a playing
# animation replaces the layers every 40 ms); true when it settled.
PLOT_SETTLED = f"""(p, [quiet, limit]) => new Promise(done => {{
  const loaded = {PLOT_LOADED};
  const start = performance.now();
  let last = start;
  const observer = new MutationObserver(() => {{ last = performance.now(); }});
  observer.observe(p, {{subtree: true, childList: true, attributes: true,
                       attributeFilter: ['src']}});
  const check = () => {{
    const now = performance.now();
    const settled = loaded(p) && now - last >= quiet;
    if (settled || now - start > limit) {{ observer.disconnect(); done(settled); }}
    else requestAnimationFrame(check);
  }};
  requestAnimationFrame(check);
}})"""


def settle_plot(scope, quiet: float = 150, limit: float = 2_000) -> bool:
    """Wait until the plot shows its picture and is unchanged for ``quiet`` ms (at most
    ``limit`` ms); true when it settled."""
    return scope.locator(PLOT).first.evaluate(PLOT_SETTLED, [quiet, limit])


def plot_digest(scope) -> str:
    """A hash of what the student sees of the plot: the pixels of a screenshot of the
    ``.microsim-plot`` element (the background and the SVG layers over it, as the
    browser composites them)."""
    png = scope.locator(PLOT).first.screenshot(animations="disabled", caret="hide")
    return hashlib.sha1(png).hexdigest()


# Resolves true once something in the plot element ``p`` changes (a node added or
# removed, an attribute set) within ``limit`` ms, false if nothing does.
PLOT_MUTATED = """(p, limit) => new Promise(done => {
  const observer = new MutationObserver(() => { observer.disconnect(); done(true); });
  observer.observe(p, {subtree: true, childList: true, attributes: true});
  setTimeout(() => { observer.disconnect(); done(false); }, limit);
})"""


def wait_plot_change(scope, before: str, timeout: float = 10.0) -> str:
    """Wait until the plot's pixels differ from the digest ``before`` (at most ``timeout``
    seconds), then until the plot settles; the digest after that.  Between looks at the
    pixels it waits for the plot's DOM to change, so a slow kernel costs no screenshots."""
    deadline = time.monotonic() + timeout
    while True:
        settle_plot(scope)
        after = plot_digest(scope)
        if after != before:
            return after
        left = deadline - time.monotonic()
        if left <= 0:
            raise AssertionError(f"the plot did not change within {timeout} s")
        scope.locator(PLOT).first.evaluate(PLOT_MUTATED, 1000 * left)
