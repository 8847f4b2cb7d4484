"""Driving a microsim's own controls in the page, and reading what it shows."""

from __future__ import annotations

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


def close_to_reference(shown, expected, full_scale: float, what: str) -> None:
    """The curve the page shows equals the Python reference within 1e-6 of full scale."""
    shown, expected = np.asarray(shown, float), np.asarray(expected, float)
    assert shown.shape == expected.shape, f"{what}: {shown.shape} points, expected {expected.shape}"
    error = np.max(np.abs(shown - expected)) if shown.size else 0.0
    assert error <= 1e-6 * full_scale, f"{what}: off by {error:.3g} (full scale {full_scale:g})"
