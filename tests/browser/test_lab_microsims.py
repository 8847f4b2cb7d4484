"""The microsims in a real browser: JupyterLab (started as the README says) in headless
Chromium, each microsim notebook run, every control used.

The view is the same widget as on the website, so the same checks drive it
(tests/browser/microsims: every control, the keyboard, the page compared with the
Python model; here over fewer random settings than on the website, where it is 200).
A screenshot of each microsim goes to ``test-artifacts/lab-<notebook>.png``.

(Notebook 05, rotational systems, has no microsim.)
"""

from __future__ import annotations

import importlib
import json
import time

import pytest

import labdriver as lab_driver
from browser import artifact
from labdriver import microsim
from microsims.common import check_announcement, check_tab_order

# each microsim notebook, and the module of tests/browser/microsims that checks it
MICROSIMS = {"02-series-rlc.ipynb": "rlc", "04-mass-spring-damper.ipynb": "msd",
             "08-dc-motors.ipynb": "dc_motor", "11-analogous-systems.ipynb": "analog"}


@pytest.fixture(scope="module")
def lab():
    with lab_driver.lab_server([lab_driver.NOTEBOOKS / name for name in MICROSIMS]) as server:
        yield server


@pytest.fixture
def open_microsim(lab, browser):
    """``open_microsim(notebook)``: run the notebook in a fresh page; return the page and
    its microsim.  Afterwards: a screenshot, no relevant page errors, kernels shut down."""
    opened = []

    def open_(notebook: str):
        context = browser.new_context(viewport={"width": 1400, "height": 1400})
        page = context.new_page()
        errors = lab_driver.PageErrors(page, lab)
        opened.append((notebook, context, page, errors))
        lab_driver.open_and_run(page, lab, notebook)
        sim = microsim(page)
        sim.scroll_into_view_if_needed()
        return page, sim

    yield open_
    for notebook, context, page, errors in opened:
        try:
            if page.locator(lab_driver.MICROSIM).count():
                microsim(page).screenshot(path=artifact(f"lab-{notebook.removesuffix('.ipynb')}.png"))
            assert errors.relevant() == [], f"errors on the page of {notebook}"
        finally:
            context.close()
            lab_driver.shutdown_kernels(lab)


LAB_RANDOM_POINTS = 30   # the website's test compares 200 random settings; the view is the same

# one question of each notebook's self-check quiz: words of its prompt, a wrong answer, the
# right one (hand-worked), and whether it has a worked solution (that the first answer opens)
QUIZ = {
    # parallel RLC: ζ = (1/(2R))·√(L/C) = (1/400)·√(0.1/1e-5) = 0.25
    "02-series-rlc.ipynb": ("L = 0.1 H, R = 200 Ω and C = 10 µF", "2.5", "0.25", True),
    # ωn = √(k/m) = √(200 / 0.5) = 20 rad/s
    "04-mass-spring-damper.ipynb": ("m = 0.5 kg, b = 10 N·s/m and k = 200 N/m", "200", "20",
                                    False),
    # ωm = Kt V / (Ra Bm + Kt Ke) = 0.6 / 0.00252 = 238.1 rad/s, the load ωm/4 = 59.52 rad/s
    # = 568.4 rpm; 2273.6 rpm is the motor's own speed
    "08-dc-motors.ipynb": ("how fast does the load turn in steady state at 12 V", "2273.6",
                           "568.4", True),
    # the spring is 1/C: C = 1/k = 1/200 F = 5 mF
    "11-analogous-systems.ipynb": ("a spring of k = 200 N/m", "200", "5", False),
}


@pytest.mark.parametrize("notebook", MICROSIMS)
def test_microsim_in_jupyterlab(open_microsim, notebook, monkeypatch):
    """Every control, the keyboard, and the page against the Python model at the corners,
    the special points and 30 random settings (200 on the website, same view)."""
    page, sim = open_microsim(notebook)
    checker = importlib.import_module(f"microsims.{MICROSIMS[notebook]}")
    monkeypatch.setattr(checker, "RANDOM_POINTS", LAB_RANDOM_POINTS)
    assert checker.check(page, sim) >= LAB_RANDOM_POINTS
    check_announcement(page, sim)
    check_tab_order(page, sim)
    check_the_kernel_hears_of_the_moves(page, sim)
    check_the_quiz_answers(page, *QUIZ[notebook])


def check_the_quiz_answers(page, words: str, wrong: str, right: str, worked: bool) -> None:
    """The notebook's self-check quiz works in JupyterLab as on the website: the hint
    opens on request, a wrong answer is told so (and opens the worked solution, if the
    question has one), the right one is told correct."""
    quiz = page.locator(".Quiz").filter(has_text=words)
    assert quiz.count() == 1, f"{quiz.count()} quiz questions say {words!r}"
    solution, hint = quiz.locator(".ctrlmodels-solution"), quiz.locator(".ctrlmodels-hint")
    assert solution.count() == int(worked)
    quiz.scroll_into_view_if_needed()
    assert not solution.is_visible()
    hint.locator("summary").click()
    assert hint.evaluate("d => d.open")
    field, feedback = quiz.locator("input.Input-text"), quiz.locator(".Feedback")
    field.fill(wrong)
    field.press("Enter")
    assert feedback.inner_text().strip() and "Correct" not in feedback.inner_text()
    if worked:
        solution.wait_for(state="visible", timeout=5000)
    field.fill(right)
    field.press("Enter")
    assert "Correct" in feedback.inner_text(), feedback.inner_text()


# what the kernel's live microsims hold: their parameters' values, by name
KERNEL_VALUES = """\
import json as _json
from ipywidgets.widgets.widget import _instances as _widgets
from ctrlmodels.microsims._browser import Microsim as _Microsim
print(_json.dumps([w.values() for w in list(_widgets.values()) if isinstance(w, _Microsim)]))
"""
# run code in the notebook's kernel; its printed output
EXECUTE_JS = """async (code) => {
  const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
  let text = "";
  const future = kernel.requestExecute({ code, store_history: false });
  future.onIOPub = (msg) => { if (msg.header.msg_type === "stream") text += msg.content.text; };
  await future.done;
  return text;
}"""


def check_the_kernel_hears_of_the_moves(page, sim) -> None:
    """The view draws without the kernel, and tells it its values once the moves pause
    (one message, not one per move): after a short drag of the first slider to its end,
    the kernel's microsim holds the value the page shows."""
    slider = sim.locator('input[type="range"]').first
    name, top = slider.get_attribute("data-name"), int(slider.get_attribute("max"))

    def in_kernel() -> list[float]:
        return [v[name] for v in json.loads(page.evaluate(EXECUTE_JS, KERNEL_VALUES))]

    before = in_kernel()
    for position in range(top - 5, top + 1):
        slider.evaluate("(el, p) => { el.value = String(p); "
                        "el.dispatchEvent(new Event('input', { bubbles: true })); }", position)
    shown = float(sim.evaluate(f"el => el.dataset.{name}"))
    assert shown not in before, f"{name} = {shown} before the drag: the check proves nothing"
    deadline = time.monotonic() + 10
    while shown not in (now := in_kernel()) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert shown in now, f"the kernel's microsim has {name} = {now}, the page shows {shown}"


def test_the_driver_fails_naming_what_it_waited_for(lab, browser):
    """The driver runs cells by command id, not by menu label; a command JupyterLab does
    not have fails in the time given, with its id in the message."""
    page = browser.new_page()
    try:
        page.goto(f"{lab.base}/doc/tree/02-series-rlc.ipynb?token={lab.token}")
        with pytest.raises(AssertionError, match=r"gave up after 2 s waiting for JupyterLab's "
                                                 r"command 'notebook:no-such-command'"):
            lab_driver.run_command(page, "notebook:no-such-command", timeout=2_000)
        assert page.evaluate("() => window.jupyterapp.commands.hasCommand("
                             "'notebook:run-all-cells')")
    finally:
        page.close()
        lab_driver.shutdown_kernels(lab)

