"""Slider move to painted plot, in a real browser: every microsim against a naive baseline.

JupyterLab (``python3 run.py lab``, through ``tools/labdriver.py``) runs the four
microsim notebooks and a generated baseline notebook; headless Chromium opens each.
Then, round by round, one slider of each page moves by a key press, first one step
at a time (arrow keys: after a one-step move the microsims draw the next step either
way ahead, and the browser shows it without the kernel), then five steps at a time
(Page Up / Page Down: drawn by the kernel on arrival), and the page itself times
(``performance.now()``, see ``PROBE``):

* from the ``keydown`` on the slider handle
* to the first frame painted after the new plot reached the screen.  A microsim's
  plot (``.microsim-plot``) stacks a PNG background (an ``<img>``, given a new
  ``blob:`` URL only when the axes rescale) and an HTML widget whose value, a
  ``<div class="microsim-layers">`` of inline ``<svg>`` elements, the kernel
  replaces on every move in one message; the move is painted at the end of the
  next animation frame (``requestAnimationFrame``, then a task after it) after
  that replacement (and, when the background changed too, after the new
  background decoded), provided nothing in the plot changes during one more frame
  (else the later change is waited for).  For the baseline: the new ``<img>`` of
  the inline backend in the ``interact`` output, once decoded, and the frame
  after that.

On the way it notes when the slider's message left (``WebSocket.send``), when
the first message came back (the kernel's "busy": server and kernel reached),
the last message received before the plot first changed (the update carrying
the picture), the first change and the last one applied (or background
decoded), which splits the time into widget, server + kernel start, kernel's
work + transfer, front end (JupyterLab / ipywidgets applying the message),
decode (later changes, the background's decode; 0 for a move that is one
replacement of the layers) and paint.  It also counts the websocket messages and
bytes received per move and prints the messages (channel, type, widget state
carried) of a typical move, and whether the move was drawn ahead (the plot
changed before anything came back from the kernel).  Between moves it waits for
the page to settle.  Each move changes the plot (the slider walks back and forth).

Needs chromium (``apt-get install chromium``).  Prints, for each kind of move,
median, 90th percentile, n, the moves drawn ahead and the ratio baseline median /
microsim median, and whether the targets are met on one-step moves (median <= 40
ms, p90 <= 80 ms, >= 3x faster than the baseline).  A benchmark,
not a test; ``python3 benchmarks/bench_browser_latency.py [--moves N] [--save F]``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import browser  # noqa: E402
import labdriver  # noqa: E402

# (title, notebook, slider moved)
MICROSIMS = [("RLC Circuit Response Explorer", "02-series-rlc.ipynb", "R [Ω]"),
             ("Mass-Spring-Damper Simulator", "04-mass-spring-damper.ipynb", "k [N/m]"),
             ("DC Motor Model Visualization", "08-dc-motors.ipynb", "V_a [V]"),
             ("Analogous Systems Comparison", "11-analogous-systems.ipynb", "ζ")]
BASELINE = ("baseline: interact + inline, new figure", "baseline-interact.ipynb", "R")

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

# Installed in every page before its scripts run; keeps its records in window.__latency.
PROBE = """
(() => {
  const L = window.__latency = {samples: [], move: null, last: performance.now()};
  const frame = () => new Promise(done => requestAnimationFrame(() => setTimeout(done, 0)));
  const record = (m, painted) => {
    m.done = true;
    const t = x => (x ?? m.first) - m.start;
    const applied = Math.max(m.loaded ?? 0, m.last);   // the last change shown or decoded
    L.samples.push({
      total: painted - m.start, widget: t(m.sent), kernel: t(m.replied) - t(m.sent),
      compute: t(m.received) - t(m.replied), frontend: m.first - (m.received ?? m.first),
      decode: applied - m.first, paint: painted - applied,
      // drawn ahead: the plot changed before anything came back from the kernel
      ahead: m.replied === null || m.first < m.replied,
      layers: [...m.layers].sort(), changes: m.changes, messages: m.messages,
      bytes: m.bytes, log: m.log.map(([at, dir, data]) => {
        const [channel, type, what, keys, stamped, size] = describe(data);
        return [at - m.start, dir, channel, type, what, keys,
                stamped === null ? null : stamped - m.start, size];
      })});
  };
  // painted: nothing left to decode, the SVG layers (or the baseline's <img>) changed;
  // the end of the next frame counts if nothing in the plot changes during one more frame
  const check = m => {
    if (m.done || m.checking || m.pending > 0 || !m.layers.has(m.needed)) return;
    m.checking = true;
    const changes = m.changes;
    frame().then(() => {
      const painted = performance.now();
      return frame().then(() => {
        m.checking = false;
        if (m.changes === changes && m.pending === 0) record(m, painted);
        else check(m);
      });
    });
  };
  // layer 0: a new background (an <img> src: decoded asynchronously); layer 1: the HTML
  // widget's .microsim-layers replaced (inline SVG: in the DOM at once); the baseline's
  // new <img> counts as layer 0 and is the one needed
  const changed = (img, layer) => {
    const m = L.move, now = performance.now();
    L.last = now;
    if (!m || m.done) return;
    m.first ??= now; m.last = now; m.changes++; m.layers.add(layer);
    if (img) {
      m.pending++;
      const src = img.getAttribute('src');
      const loaded = () => {
        m.pending--;
        if (img.getAttribute('src') === src) m.loaded = performance.now();
        check(m);
      };
      img.decode().then(loaded, loaded);
    } else {
      check(m);
    }
  };
  document.addEventListener('keydown', e => {
    if (e.target.closest && e.target.closest('.noUi-handle')) {
      L.move = {start: performance.now(), sent: null, replied: null, received: null,
                first: null, last: null, loaded: null, layers: new Set(), changes: 0,
                pending: 0, messages: 0, bytes: 0, done: false, checking: false, log: [],
                needed: document.querySelector('.microsim-plot') ? 1 : 0};
    }
  }, true);
  // a websocket message (kept raw, decoded once the move is recorded): its channel,
  // type, comm message method and the names of the widget state it carries
  const text = new TextDecoder();
  const describe = data => {
    try {
      let msg;
      if (typeof data === 'string') msg = JSON.parse(data);
      else {
        const view = new DataView(data), n = Number(view.getBigUint64(0, true));
        const at = i => Number(view.getBigUint64(8 * (i + 1), true));
        const part = i => text.decode(data.slice(at(i), at(i + 1)));
        msg = {channel: part(0), header: JSON.parse(part(1)), content: JSON.parse(part(4))};
        if (n < 5) throw new Error('not v1');
      }
      const c = msg.content || {}, d = c.data || {}, state = d.state || {};
      const what = c.execution_state || d.method || '';
      // which widget: the start of a string value (the layers' <div>, a readout <table>)
      const value = typeof state.value === 'string' ? ' ' + state.value.slice(0, 32) : '';
      const keys = Object.keys(state).join(',') + value;
      // the time the sender stamped it (ISO, the kernel's in µs): same machine, same clock
      const [, whole, fraction] = /^(.*?T[0-9:]+)(\\.[0-9]+)?/.exec(msg.header.date);
      const stamped = Date.parse(whole + 'Z') + 1e3 * Number(fraction || 0)
                      - performance.timeOrigin;
      const size = data.byteLength ?? data.length ?? 0;
      return [msg.channel, msg.header.msg_type, what, keys, stamped, size];
    } catch (e) { return ['?', '?', '', '', null, 0]; }
  };
  // the slider's new value leaves for the kernel; what comes back
  const received = event => {
    const m = L.move, now = performance.now();
    L.last = now;
    if (!m || m.done || m.sent === null) return;
    m.replied ??= now;
    if (m.first === null) m.received = now;
    const d = event.data;
    m.messages++;
    m.bytes += d.byteLength ?? d.size ?? d.length ?? 0;
    m.log.push([now, 'in', d]);
  };
  // every socket JupyterLab opens (a kernel has several connections; only one sends)
  window.WebSocket = new Proxy(WebSocket, {construct(target, args, newTarget) {
    const socket = Reflect.construct(target, args, newTarget);
    socket.addEventListener('message', received);
    return socket;
  }});
  const send = WebSocket.prototype.send;
  WebSocket.prototype.send = function (data) {
    const m = L.move;
    if (m && !m.done) {
      m.sent ??= performance.now();
      m.log.push([performance.now(), 'out', data]);
    }
    return send.apply(this, arguments);
  };
  const isLayers = n => n.nodeType === 1 && (n.matches('.microsim-layers')
                                             || !!n.querySelector('.microsim-layers'));
  new MutationObserver(records => {
    for (const record of records) {
      const node = record.target;
      if (record.type === 'attributes') {
        // a microsim: a new background picture
        if (node.tagName === 'IMG' && node.closest('.microsim-plot')) changed(node, 0);
        continue;
      }
      // a microsim: the HTML widget's value (the SVG layers) replaced
      if (node.closest && node.closest('.microsim-plot')) {
        if ([...record.addedNodes].some(isLayers)) changed(null, 1);
        continue;
      }
      // the baseline: the inline backend's new <img> in the interact's output
      for (const added of record.addedNodes) {
        const imgs = added.tagName === 'IMG' ? [added] : (added.querySelectorAll ?
                                                       [...added.querySelectorAll('img')] : []);
        for (const img of imgs) if (img.closest('.widget-output')) changed(img, 0);
      }
    }
  }).observe(document, {childList: true, subtree: true, attributes: true,
                        attributeFilter: ['src']});
})();
"""


def baseline_notebook() -> str:
    cell = {"cell_type": "code", "execution_count": None, "id": "baseline", "metadata": {},
            "outputs": [], "source": BASELINE_CODE}
    return json.dumps({"cells": [cell], "nbformat": 4, "nbformat_minor": 5, "metadata": {
        "kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"}}})


def move(page, label: str, key: str, timeout: float = 10_000) -> dict | None:
    """One key press on the slider; the page's timing of it once painted and settled."""
    count = page.evaluate("window.__latency.samples.length")
    page.bring_to_front()
    labdriver.press_slider(page, label, key)
    try:
        page.wait_for_function("n => window.__latency.samples.length > n", arg=count,
                               timeout=timeout)
    except Exception:                         # no new plot: the move is not counted
        page.evaluate("window.__latency.move = null")
        return None
    labdriver.wait_idle(page)
    # settled: no message received, no picture changed for 150 ms
    page.wait_for_function("() => performance.now() - window.__latency.last > 150",
                           polling=50, timeout=timeout)
    return page.evaluate("window.__latency.samples.at(-1)")


# the two kinds of move: one step (arrow keys: the microsims have drawn it ahead) and
# five steps (Page Up / Page Down: the kernel draws it); each walks back and forth
MOVES = {"one step": ("ArrowRight", "ArrowLeft", 5), "five steps": ("PageUp", "PageDown", 1)}


def run(moves: int, warmup: int = 3) -> dict:
    """Open every page, then move each page's slider once per round, ``moves`` rounds of
    each kind of move; samples by kind of move, then title."""
    cases = [*MICROSIMS, BASELINE]
    notebooks = [labdriver.NOTEBOOKS / nb for _, nb, _ in MICROSIMS]
    samples = {kind: {title: [] for title, _, _ in cases} for kind in MOVES}
    with labdriver.lab_server(notebooks, {BASELINE[1]: baseline_notebook()}) as lab, \
            browser.chromium() as chromium:
        pages = {}
        for title, notebook, _ in cases:
            page = chromium.new_context(viewport={"width": 1400, "height": 1400}).new_page()
            page.add_init_script(PROBE)
            labdriver.open_and_run(page, lab, notebook,
                                   figures=0 if notebook == BASELINE[1] else 1)
            if notebook == BASELINE[1]:
                page.wait_for_selector(".widget-output img")
            labdriver.slider(page, _slider(title)).scroll_into_view_if_needed()
            pages[title] = page
        for kind, (forth, back, run_length) in MOVES.items():
            for n in range(warmup + moves):
                key = forth if (n // run_length) % 2 == 0 else back
                for title, _, label in cases:
                    sample = move(pages[title], label, key)
                    if sample is not None and n >= warmup:
                        samples[kind][title].append(sample)
    return {"samples": samples}


def _slider(title: str) -> str:
    return {t: label for t, _, label in [*MICROSIMS, BASELINE]}[title]


PARTS = ("widget", "kernel", "compute", "frontend", "decode", "paint")


def typical_messages(values: list[dict]) -> str:
    """The websocket messages of the move whose total is the median's: the time its sender
    stamped it and the time the page got (or sent) it [ms after the key press], direction,
    size, channel, type, and for a comm message its method and the widget state it carries
    (the start of a string value)."""
    totals = np.array([s["total"] for s in values])
    sample = values[int(np.argmin(np.abs(totals - np.median(totals))))]
    lines = []
    for at, direction, channel, msg_type, what, keys, stamped, size in sample["log"]:
        detail = " ".join(x for x in (what, f"[{keys}]" if keys else "") if x)
        made = "" if stamped is None else f"{stamped:6.1f}"
        lines.append(f"      {made:>6s} {at:6.1f} {direction:3s} {size / 1e3:5.1f} kB "
                     f"{channel:6s} {msg_type:13s} {detail}")
    lines.append(f"      {sample['total']:6.1f} painted")
    return "\n".join(lines)


def report(result: dict, messages: bool = True) -> bool:
    """Print the tables (and, with ``messages``, each page's messages of a typical move);
    True when every microsim meets the targets on one-step moves."""
    print("Slider move -> plot painted, in Chromium [ms].  Medians of the parts: key press to\n"
          "message sent (widget); to the first message back (kernel: server + kernel start);\n"
          "to the last message before the plot changed (compute: kernel's work + transfer);\n"
          "to the first change in the plot (frontend: JupyterLab + ipywidgets applying it);\n"
          "to the last change applied or background decoded (decode); to the end of the next\n"
          "frame (paint); the parts of the moves the browser drew ahead are widget and paint.\n"
          "ahead: moves drawn ahead (before anything came back from the kernel); msgs / kB:\n"
          "websocket messages and kB received per move (medians); layers: moves that changed\n"
          "the background (0) and the SVG layers (1)")
    met = True
    for kind, samples in result["samples"].items():
        print(f"\n{kind} per move:")
        base = np.median([s["total"] for s in samples[BASELINE[0]]])
        for title, values in samples.items():
            total = np.array([s["total"] for s in values])
            ahead = [s for s in values if s.get("ahead")]
            kernel = [s for s in values if not s.get("ahead")]
            parts = {part: np.median([s[part] for s in kernel]) for part in PARTS} \
                if kernel else {}
            if ahead:
                parts.update({f"{part} ahead": np.median([s[part] for s in ahead])
                              for part in ("widget", "paint")})
            layers = {n: sum(n in s["layers"] for s in values) for n in range(2)}
            line = (f"  {title:40s} median {np.median(total):6.1f}   p90 "
                    f"{np.percentile(total, 90):6.1f}   n {len(total):3d}   ahead "
                    f"{len(ahead):3d}   (" + ", ".join(f"{k} {v:4.1f}" for k, v in parts.items())
                    + f"; msgs {np.median([s['messages'] for s in values]):.0f}, "
                    f"{np.median([s['bytes'] for s in values]) / 1e3:.1f} kB")
            if title != BASELINE[0]:
                line += "; layers " + "/".join(str(layers[n]) for n in range(2))
            line += ")"
            if title != BASELINE[0]:
                ratio = base / np.median(total)
                ok = np.median(total) <= 40 and np.percentile(total, 90) <= 80 and ratio >= 3
                if kind == "one step":
                    met &= bool(ok)
                verdict = "target met" if ok else "TARGET MISSED"
                line += f"   baseline/this {ratio:4.1f}x   {verdict}"
            print(line)
    print("targets (median <= 40 ms, p90 <= 80 ms, >= 3x the baseline) on one-step moves: "
          + ("met by every microsim" if met else "NOT met by every microsim"))
    if messages:
        print("\nThe websocket messages of a typical move (the one with the median total): the\n"
              "time its sender stamped it (the kernel's header date; same machine, same clock)\n"
              "and the time the page got it (or sent it), [ms] after the key press; size; what")
        for kind, samples in result["samples"].items():
            for title, values in samples.items():
                print(f"  {title}, {kind}\n{typical_messages(values)}")
    return met


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--moves", type=int, default=30, help="moves per microsim (>= 20)")
    parser.add_argument("--save", type=Path, help="also write every sample to this JSON file")
    args = parser.parse_args()
    if browser.chromium_path() is None:
        print("skipped: chromium is not installed (apt-get install chromium)")
        return
    result = run(args.moves)
    if args.save:
        args.save.write_text(json.dumps(result))
    report(result)


if __name__ == "__main__":
    main()
