"""Input to painted frame, in a real browser: every microsim, in JupyterLab and on the
website, against a naive ``interact`` baseline measured in the same run.

The microsims draw in the browser, so a move never waits for the kernel.  For each
microsim the benchmark moves its first slider, at least ``--moves`` times per kind:

* **one step**: an arrow key on the slider (``keydown``);
* **five steps**: the slider set five positions away, one ``input`` event (a jump, as
  a click on the track or a fast key repeat gives);
* **drag**: the mouse dragged along the slider, every ``input`` it fires counted.

The page times each move itself (``PROBE``): from the event's ``timeStamp`` (the
time the browser received the input) to the first frame painted after the view
redrew (``requestAnimationFrame``, then a task after it).  The baseline is what a
naive notebook does: ``interact`` over a function that simulates with
python-control and draws a new matplotlib figure through the inline backend, in
JupyterLab; timed from the arrow key (one step) or Page Up / Page Down (five steps,
noUiSlider's page multiplier) on its slider to the frame after the new ``<img>`` decoded.

Beside each microsim it also moves a bare range input that writes one text node (the
page's floor: what any input costs there with no view at all).

Prints median, 90th percentile and n for every microsim, place and kind of move, the
ratio baseline median / microsim median, and whether the targets of issue 14 are met
(median <= 20 ms, p90 <= 33 ms, >= 6x faster than the baseline).  Needs chromium.
A benchmark, not a test: ``python3 benchmarks/bench_browser_latency.py [--moves N]``.
"""

from __future__ import annotations

import argparse
import functools
import http.server
import json
import sys
import threading
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import browser  # noqa: E402
import build_book  # noqa: E402
import labdriver  # noqa: E402

MICROSIMS = {"RLC Circuit Response Explorer": "02-series-rlc",
             "Mass-Spring-Damper Simulator": "04-mass-spring-damper",
             "DC Motor Model Visualization": "08-dc-motors",
             "Analogous Systems Comparison": "11-analogous-systems"}
BASELINE = "baseline-interact.ipynb"
TARGET = {"median": 20.0, "p90": 33.0, "ratio": 6.0}

BASELINE_CODE = '''\
%matplotlib inline
import control
import matplotlib.pyplot as plt
from ipywidgets import FloatLogSlider, interact

from ctrlmodels import SeriesRLC


def naive_plot(R=100.0, L=0.1, C=10e-6):
    """What a naive notebook does on each move: simulate, new figure, plot, show."""
    response = control.step_response(SeriesRLC(R=R, L=L, C=C).tf())
    fig, ax = plt.subplots(figsize=(7.4, 3.6))
    ax.plot(response.time * 1e3, response.outputs)
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("v_C [V]")
    ax.grid(alpha=0.3)
    plt.show()


interact(naive_plot,
         R=FloatLogSlider(value=100.0, min=0, max=3, step=1 / 50, description="R"),
         L=FloatLogSlider(value=0.1, min=-3, max=0, step=1 / 50, description="L"),
         C=FloatLogSlider(value=10e-6, min=-7, max=-4, step=1 / 50, description="C"));
'''

# In every page: window.__latency.samples gets one entry [ms] per move, painted.
PROBE = """
(() => {
  const L = window.__latency = {samples: [], handler: [], pending: null};
  const painted = (start) => requestAnimationFrame(() => setTimeout(() => {
    L.samples.push(performance.now() - start);
  }, 0));
  // a microsim: its view redraws in its own input handler; the frame after counts
  document.addEventListener('keydown', (e) => {
    const t = e.target;
    if (t.matches && t.matches('.microsim input[type=range]')) L.pending = e.timeStamp;
    if (t.closest && t.closest('.noUi-handle')) L.baseline = e.timeStamp;
  }, true);
  document.addEventListener('input', (e) => {
    if (!(e.target.matches && e.target.matches('.microsim input[type=range]'))) return;
    const start = L.pending ?? e.timeStamp;
    L.pending = null;
    // the view's own listener (on the input) has redrawn by now: input to here is the
    // input's delay plus the view's JavaScript; the rest is the wait for a frame and paint
    L.handler.push(performance.now() - start);
    painted(start);
  });
  // the baseline: the inline backend's new <img> in the interact's output, decoded
  new MutationObserver((records) => {
    for (const record of records) for (const added of record.addedNodes) {
      const imgs = added.tagName === 'IMG' ? [added]
        : added.querySelectorAll ? [...added.querySelectorAll('img')] : [];
      for (const img of imgs) {
        if (!img.closest('.widget-output') || L.baseline == null) continue;
        const start = L.baseline;
        L.baseline = null;
        img.decode().then(() => painted(start), () => painted(start));
      }
    }
  }).observe(document, {childList: true, subtree: true});
})();
"""

FIVE_STEPS = """([input, direction]) => {
  const next = Number(input.value) + 5 * direction;
  if (next < Number(input.min) || next > Number(input.max)) return false;
  input.value = String(next);
  input.dispatchEvent(new Event('input', {bubbles: true}));
  return true;
}"""


def samples(page) -> int:
    return page.evaluate("window.__latency.samples.length")


def wait_samples(page, count: int, timeout: float = 20_000) -> None:
    page.wait_for_function("n => window.__latency.samples.length >= n", arg=count,
                           timeout=timeout)


def taken(page, start: int) -> dict[str, list[float]]:
    """From sample ``start`` on, each move's time [ms] from input to painted frame
    (``total``) and from input to the end of the view's redraw (``handler``)."""
    return page.evaluate("s => ({total: window.__latency.samples.slice(s),"
                         " handler: window.__latency.handler.slice(s)})", start)


# The page's own floor: beside the microsim, a bare range input whose input handler writes
# its value into one text node, the least a view can do (keeping its keys from JupyterLab's
# shortcuts, as the views do: ownKeys in js/svgplot.js). Its moves cost what the page
# (JupyterLab, the website's theme) and the browser take for any input, with no view at all.
FLOOR = """() => {
  const box = document.createElement('div');
  box.className = 'microsim latency-floor';
  box.setAttribute('data-lm-suppress-shortcuts', 'true');
  box.addEventListener('keydown', (event) => event.stopPropagation());
  box.innerHTML = '<input type="range" min="0" max="150" value="75"><span>75</span>';
  const [input, out] = box.children;
  input.addEventListener('input', () => { out.textContent = input.value; });
  document.querySelector('.microsim').after(box);
}"""
FLOOR_TITLE = "floor: a bare input, no view"     # its rows in the report, per place


def microsim_moves(page, moves: int, selector: str = ".microsim") -> dict[str, list[float]]:
    """One-step, five-step and drag moves of the first slider of the page's microsim
    (``selector``: its root)."""
    root = page.locator(selector).first
    root.scroll_into_view_if_needed()
    slider = root.locator("input[type=range]").first
    result = {}
    start = samples(page)
    slider.focus()
    for i in range(moves):
        page.keyboard.press("ArrowRight" if (i // 10) % 2 == 0 else "ArrowLeft")
        wait_samples(page, start + i + 1)
        page.wait_for_timeout(30)
    result["one step"] = taken(page, start)
    start, done, direction = samples(page), 0, 1
    handle = slider.element_handle()
    while done < moves:
        if page.evaluate(FIVE_STEPS, [handle, direction]):
            done += 1
            wait_samples(page, start + done)
            page.wait_for_timeout(30)
        else:
            direction = -direction
    result["five steps"] = taken(page, start)
    box = slider.bounding_box()
    start, y = samples(page), box["y"] + box["height"] / 2
    while samples(page) - start < moves:
        page.mouse.move(box["x"] + 8, y)
        page.mouse.down()
        page.mouse.move(box["x"] + box["width"] - 8, y, steps=40)
        page.mouse.move(box["x"] + 8, y, steps=40)
        page.mouse.up()
        page.wait_for_timeout(100)
    result["drag"] = taken(page, start)
    return result


def baseline_moves(page, moves: int) -> dict[str, list[float]]:
    handle = page.locator(".widget-output").locator("xpath=..").locator(".noUi-handle").first
    result = {}
    for kind, keys in (("one step", ("ArrowRight", "ArrowLeft")),
                       ("five steps", ("PageUp", "PageDown"))):
        start = samples(page)
        for i in range(moves):
            handle.focus()
            page.keyboard.press(keys[(i // 5) % 2])
            wait_samples(page, start + i + 1)
            labdriver.wait_idle(page)
            page.wait_for_timeout(50)
        result[kind] = {"total": page.evaluate("s => window.__latency.samples.slice(s)", start)}
    return result


def floor(page, results: dict, where: str, moves: int) -> None:
    """Add the moves of a bare input beside the page's microsim (``FLOOR``) to the
    floor of ``where``, over every microsim page."""
    page.evaluate(FLOOR)
    measured = microsim_moves(page, moves, ".latency-floor")
    pooled = results.setdefault(f"{FLOOR_TITLE} ({where})", {})
    for kind, times in measured.items():
        for key, values in times.items():
            pooled.setdefault(kind, {}).setdefault(key, []).extend(values)



class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def run(moves: int) -> dict:
    results: dict = {}
    html, _ = build_book.build(capture=True, execute=False)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0),
                                             functools.partial(_Quiet, directory=str(html)))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    site = f"http://127.0.0.1:{server.server_port}"
    notebooks = [labdriver.NOTEBOOKS / f"{name}.ipynb" for name in MICROSIMS.values()]
    baseline = {"cells": [{"cell_type": "code", "execution_count": None, "id": "baseline",
                           "metadata": {}, "outputs": [], "source": BASELINE_CODE}],
                "nbformat": 4, "nbformat_minor": 5, "metadata": {"kernelspec": {
                    "display_name": "Python 3", "language": "python", "name": "python3"}}}
    try:
        with browser.chromium() as b, labdriver.lab_server(
                notebooks, {BASELINE: json.dumps(baseline)}) as lab:
            page = b.new_page(viewport={"width": 1400, "height": 1200})
            page.add_init_script(PROBE)
            labdriver.open_and_run(page, lab, BASELINE, figures=0)
            page.locator(".widget-output img").first.wait_for(timeout=60_000)
            results["baseline (JupyterLab)"] = baseline_moves(page, moves)
            page.close()
            labdriver.shutdown_kernels(lab)
            for title, name in MICROSIMS.items():
                page = b.new_page(viewport={"width": 1400, "height": 1200})
                page.add_init_script(PROBE)
                labdriver.open_and_run(page, lab, f"{name}.ipynb")
                results[f"{title} (JupyterLab)"] = microsim_moves(page, moves)
                floor(page, results, "JupyterLab", moves)
                page.close()
                labdriver.shutdown_kernels(lab)
                page = b.new_page(viewport={"width": 1400, "height": 1200})
                page.add_init_script(PROBE)
                page.goto(f"{site}/notebooks/{name}.html")
                page.locator(".microsim").first.wait_for(timeout=60_000)
                results[f"{title} (website)"] = microsim_moves(page, moves)
                floor(page, results, "website", moves)
                page.close()
    finally:
        server.shutdown()
    return results


def report(results: dict) -> bool:
    base = {kind: float(np.median(v["total"]))
            for kind, v in results["baseline (JupyterLab)"].items()}
    print("| microsim | where | move | median [ms] | p90 [ms] | n | baseline median / median "
          "| handler median [ms] |")
    print("|---|---|---|---|---|---|---|---|")
    met = True
    for key, kinds in results.items():
        title, where = key.rsplit(" (", 1)
        for kind, times in kinds.items():
            values = times["total"]
            median, p90 = float(np.median(values)), float(np.percentile(values, 90))
            reference = base.get(kind, base["five steps"])
            ratio = reference / median
            handler = f"{np.median(times['handler']):.1f}" if "handler" in times else ""
            microsim = "baseline" not in title and title != FLOOR_TITLE
            print(f"| {title} | {where.rstrip(')')} | {kind} | {median:.1f} | {p90:.1f} | "
                  f"{len(values)} | {f'{ratio:.1f}×' if microsim else ''} | {handler} |")
            if microsim:
                met &= (median <= TARGET["median"] and p90 <= TARGET["p90"]
                        and ratio >= TARGET["ratio"])
    print(f"(drag compared with the baseline's five-step moves; handler: from the input to "
          f"the end of the view's redraw.) Targets: median <= "
          f"{TARGET['median']:g} ms, p90 <= {TARGET['p90']:g} ms, >= {TARGET['ratio']:g}x "
          f"faster than the baseline: {'met' if met else 'NOT met'}")
    return met


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--moves", type=int, default=30, help="moves of each kind (>= 30)")
    parser.add_argument("--save", type=Path, help="write the samples as JSON here")
    args = parser.parse_args()
    results = run(args.moves)
    if args.save:
        args.save.write_text(json.dumps(results, indent=1))
    report(results)


if __name__ == "__main__":
    main()
