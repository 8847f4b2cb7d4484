"""Driving a microsim's own controls in the page, and reading what it shows."""

from __future__ import annotations

import json

import numpy as np

# the browser side of these helpers: set a range input to a position as a user's move
# does (an input event), click a button, read a path's numbers
DRIVE_JS = """
window.__microsim = {
  slide(root, name, position) {
    const input = root.querySelector(`input[data-name="${name}"]`);
    input.value = String(position);
    input.dispatchEvent(new Event("input", { bubbles: true }));
  },
  click(root, action) { root.querySelector(`button[data-action="${action}"]`).click(); },
  curve(path) {
    const xs = [], ys = [];
    for (const m of (path.getAttribute("d") || "").matchAll(/[ML]([^ ML]+) ([^ML]+)/g)) {
      xs.push(Number(m[1])); ys.push(Number(m[2]));
    }
    return [xs, ys];
  },
  cells(root) { return [...root.querySelectorAll("td.readout")].map((td) => td.textContent); },
};
"""


def install(page) -> None:
    """Make the helpers above available in ``page``."""
    page.evaluate(DRIVE_JS)


# a page's value as one JSON string, with non-finite numbers kept (JSON has no NaN)
_AS_JSON = """async (args) => JSON.stringify(await (FUNCTION)(args),
  (key, value) => typeof value === "number" && !Number.isFinite(value) ? `__${value}__` : value)"""
_NON_FINITE = {'"__NaN__"': "NaN", '"__Infinity__"': "Infinity", '"__-Infinity__"': "-Infinity"}


def evaluate(page, function: str, args):
    """``page.evaluate(function, args)``, its value passed back as one string: Playwright
    checks every element of a value it returns, in Python, which for 200 observations
    of six 801-point curves took a minute and a half; a string it passes as it is."""
    text = page.evaluate(_AS_JSON.replace("FUNCTION", function), args)
    for token, literal in _NON_FINITE.items():
        text = text.replace(token, literal)
    return json.loads(text)


# click a button, then record what the page shows at each frame for `seconds` of its clock,
# and on, up to `STRETCH` × `seconds`, until there are `least` frames
_FRAMES_JS = """
([root, action, seconds, least]) => new Promise((resolve) => {
  const samples = [];
  root.querySelector(`button[data-action="${action}"]`).click();
  const begin = performance.now();
  const step = (stamp) => {
    const d = root.dataset;
    samples.push(RECORD);
    const elapsed = performance.now() - begin;
    if (elapsed < seconds * 1000 || (samples.length < least && elapsed < STRETCH * seconds * 1000))
      requestAnimationFrame(step);
    else resolve(samples);
  };
  requestAnimationFrame(step);
})
"""


STRETCH = 4     # a loaded machine paints fewer frames: record for up to this × longer


def sample_frames(page, root_handle, action: str, seconds: float, record: str,
                  least: int = 0) -> list[dict]:
    """Click the button ``action``, then ``record`` once a frame for ``seconds`` [s], and
    on until there are ``least`` frames (for at most ``STRETCH`` × ``seconds``): a
    JavaScript object expression over ``root``, ``d`` (its dataset) and ``stamp`` (the
    frame's time stamp [ms]). The frame rate is the machine's, not the microsim's: a
    check that needs so many frames asks for them here rather than failing on a busy
    machine."""
    script = _FRAMES_JS.replace("RECORD", record).replace("STRETCH", str(STRETCH))
    return evaluate(page, script, [root_handle, action, seconds, least])


def close_to_reference(shown, expected, full_scale: float, what: str) -> None:
    """The curve the page shows equals the Python reference within 1e-6 of full scale."""
    shown, expected = np.asarray(shown, float), np.asarray(expected, float)
    assert shown.shape == expected.shape, f"{what}: {shown.shape} points, expected {expected.shape}"
    error = np.max(np.abs(shown - expected)) if shown.size else 0.0
    assert error <= 1e-6 * full_scale, f"{what}: off by {error:.3g} (full scale {full_scale:g})"


# one slider step, then what the live region says once the moves pause, with the readouts
# as they were at that moment (a MutationObserver sees the region's text as it is set)
_ANNOUNCE_JS = """
async (root) => {
  const rows = () => [...root.querySelectorAll("table.readouts tr")].map(
    (tr) => [tr.cells[0].textContent, tr.cells[1].textContent]);
  const region = root.querySelector('[role="status"]');
  await new Promise((done) => setTimeout(done, 400));      // a pause of earlier moves
  const before = rows(), said = region.textContent;
  let spoken = null;
  new MutationObserver(() => { spoken ??= { text: region.textContent, rows: rows() }; })
    .observe(region, { childList: true, characterData: true, subtree: true });
  const input = root.querySelector('input[type="range"]');
  input.value = String(Number(input.value) + (Number(input.value) > Number(input.min) ? -1 : 1));
  input.dispatchEvent(new Event("input", { bubbles: true }));
  await new Promise((done) => setTimeout(done, 100));
  const early = spoken;
  for (let waited = 0; spoken === null && waited < 5000; waited += 20) {
    await new Promise((done) => setTimeout(done, 20));
  }
  return { before, said, early, spoken, live: region.getAttribute("aria-live") };
}
"""


def check_announcement(page, root) -> None:
    """Screen readers hear the readouts that a move changed, once the moves pause: a
    polite live region says "label: value. ..." of the rows that changed, and only then."""
    seen = evaluate(page, _ANNOUNCE_JS, root.element_handle())
    assert seen["live"] == "polite"
    assert seen["early"] is None, f"spoke during the moves: {seen['early']}"
    assert seen["spoken"] is not None, "nothing was announced after the move"
    now = seen["spoken"]["rows"]
    parts = [part + "." for part in seen["spoken"]["text"].removesuffix(".").split(". ")]
    assert all(any(part == f"{label}: {value}." for label, value in now) for part in parts), parts
    changed = [f"{label}: {value}." for (label, value), old in zip(now, seen["before"], strict=True)
               if [label, value] != old]
    assert changed and set(changed) <= set(parts), (changed, parts)


# the microsim's controls in the order Tab should reach them: every input and button in the
# page's order (a native control taken out of the Tab order fails), the hidden and the
# disabled left out, and of each radio group only its checked button
_TAB_STOPS_JS = """
(root) => {
  const all = [...root.querySelectorAll("input, button, select, textarea, [tabindex]")];
  const native = (el) => el.matches("input, button, select, textarea");
  const stops = all.filter((el) => !el.disabled && el.getClientRects().length
    && (native(el) || el.tabIndex >= 0) && !(el.type === "radio" && !el.checked));
  stops.forEach((el, i) => { el.dataset.tabStop = String(i); });
  stops[0].focus();
  return stops.length;
}
"""


def check_tab_order(page, root) -> None:
    """Tab walks the microsim's controls once each, in the order they are on the page, and
    Shift+Tab walks back: every control is reachable without a mouse."""
    count = root.evaluate(_TAB_STOPS_JS)
    focused = "() => document.activeElement?.dataset?.tabStop ?? null"
    seen = [page.evaluate(focused)]
    for _ in range(count - 1):
        page.keyboard.press("Tab")
        seen.append(page.evaluate(focused))
    assert seen == [str(i) for i in range(count)], f"Tab reached {seen} of {count} controls"
    back = []
    for _ in range(count - 1):
        page.keyboard.press("Shift+Tab")
        back.append(page.evaluate(focused))
    assert back == [str(i) for i in reversed(range(count - 1))], f"Shift+Tab reached {back}"
