"""The website: it builds without a warning, and its pages work in Chromium without a kernel.

The book is built once per test run (into ``book/_build``) from the notebooks'
stored outputs, which nbval checks against a fresh execution in the same run, and
served on 127.0.0.1 by a server thread that stops with the module.
"""

import functools
import importlib
import http.server
import json
import re
import subprocess
import sys
import threading
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import browser as _browser  # noqa: E402
import build_book  # noqa: E402
from microsims.common import check_announcement, check_tab_order  # noqa: E402

TOC = yaml.safe_load((ROOT / "book" / "_toc.yml").read_text())
PAGES = [TOC["root"]] + [c["file"] for part in TOC["parts"] for c in part["chapters"]]
NOTEBOOK_PAGES = [p for p in PAGES if p.startswith("notebooks/")]
# each page with a microsim, and the module of tests/browser/microsims that checks it
MICROSIMS = {"notebooks/02-series-rlc": "rlc", "notebooks/04-mass-spring-damper": "msd",
             "notebooks/08-dc-motors": "dc_motor", "notebooks/11-analogous-systems": "analog"}
WIDGET_MANAGER = "_static/widgets/"      # loaded once per site: RequireJS, embed-amd, anywidget
PAGE_BUDGET = 1.5e6                      # [bytes] a live microsim may add to its page


@pytest.fixture(scope="module")
def built_book():
    # from the stored outputs: nbval runs every notebook in this same test run and fails
    # it unless they are what the notebooks print now, so executing them again here would
    # only repeat that work
    try:
        html, log = build_book.build(capture=True, execute=False)
    except subprocess.CalledProcessError as failure:
        pytest.fail(f"the book build failed:\n{failure.output[-6000:]}")
    return html, log


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def site(built_book):
    html, _ = built_book
    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(_QuietHandler, directory=str(html)))
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_port}"
    server.shutdown()
    server.server_close()


@pytest.fixture
def open_page(browser, site):
    """Open a page of the site; fail on console errors and on requests leaving the site."""
    pages = []

    def _open(path: str, **context):
        page = browser.new_page(viewport={"width": 1280, "height": 900}, **context)
        page.errors, page.outside = [], []
        _browser.watch_console(page, page.errors)
        page.on("request", lambda r: None if r.url.startswith((site, "data:", "blob:"))
                else page.outside.append(r.url))
        page.goto(f"{site}/{path}")
        page.wait_for_load_state("networkidle")
        pages.append(page)
        return page

    yield _open
    for page in pages:
        assert page.errors == [], f"console errors on {page.url}: {page.errors}"
        assert page.outside == [], f"{page.url} requested outside the site: {page.outside}"
        page.close()


def _has_figures(path: str) -> bool:
    cells = json.loads((ROOT / f"{path}.ipynb").read_text())["cells"]
    return any("image/png" in out.get("data", {}) for c in cells for out in c.get("outputs", []))


def wait_for_math(page) -> None:
    page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise")
    page.evaluate("MathJax.startup.promise")


# -- the build ------------------------------------------------------------------------------

def test_book_builds_without_warnings_and_has_every_page(built_book):
    html, log = built_book
    assert "build succeeded" in log
    assert "WARNING" not in log.replace("[IPKernelApp] WARNING", ""), log  # kernels' own notice
    for page in PAGES:
        assert (html / f"{page}.html").is_file(), page
    assert (html / "_static" / "mathjax" / "tex-chtml.js").is_file()


def test_only_microsim_pages_carry_widget_state_and_nothing_loads_from_elsewhere(built_book):
    html, _ = built_book
    for page in PAGES:
        text = (html / f"{page}.html").read_text()
        states = re.findall(r'<script type="application/vnd.jupyter.widget-state\+json">(.*?)'
                            r"</script>", text, re.S)
        if page in MICROSIMS:
            [state] = states
            models = json.loads(state)["state"].values()
            assert {m["model_name"] for m in models} == {"AnyModel", "LayoutModel"}, page
        else:
            assert states == [], page
        assets = re.findall(r"<script[^>]*\ssrc=\"([^\"]+)\"|<link[^>]*\shref=\"([^\"]+)\"", text)
        remote = [a or b for a, b in assets if re.match(r"(https?:)?//", a or b)]
        assert remote == [], page


def test_committed_notebooks_carry_no_widget_state():
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        assert "widgets" not in json.loads(path.read_text())["metadata"], path.name


# -- every page in the browser ------------------------------------------------------------------

@pytest.mark.parametrize("path", PAGES)
def test_page_loads_its_figures_and_typesets_its_math(open_page, path):
    page = open_page(f"{path}.html")
    wait_for_math(page)
    broken = page.evaluate("[...document.images].filter(i => !(i.complete && i.naturalWidth > 0))"
                           ".map(i => i.src.slice(0, 80))")
    assert broken == []
    if path in NOTEBOOK_PAGES and _has_figures(path):
        assert page.locator("article img").count() > 0
    if path != "book/running":
        assert page.locator("mjx-container").count() > 0
    text = page.evaluate("""() => {
        const article = document.querySelector('article').cloneNode(true);
        article.querySelectorAll('pre, script, style').forEach(e => e.remove());
        return article.textContent; }""")       # the prose and outputs, not the code
    for raw in ("$$", "\\frac", "\\dfrac", "\\omega", "\\tau", "\\zeta"):
        assert raw not in text, f"untypeset LaTeX {raw!r} on {path}"


def test_transfer_functions_render_as_math(open_page):
    page = open_page("notebooks/04-mass-spring-damper.html")
    wait_for_math(page)
    outputs = page.locator(".output.text_html").filter(has_text="TransferFunction")
    assert outputs.count() >= 3
    assert outputs.first.locator("mjx-container mjx-mfrac").count() == 1


@pytest.mark.parametrize("path", MICROSIMS)
def test_microsim_is_live_in_the_page_without_a_kernel(open_page, path):
    """Every control driven, and what the page shows compared with the Python model
    (the checks in tests/browser/microsims/); the picture stays for readers without
    JavaScript, in <noscript>."""
    page = open_page(f"{path}.html")
    root = page.locator(".microsim")
    root.first.wait_for(timeout=30_000)
    assert root.count() == 1
    checker = importlib.import_module(f"microsims.{MICROSIMS[path]}")
    points = checker.check(page, root.first)
    assert points >= 200, f"{path}: {points} settings compared"
    check_announcement(page, root.first)
    check_tab_order(page, root.first)
    root.first.scroll_into_view_if_needed()
    root.first.screenshot(path=str(_browser.artifact(f"book-{path.split('/')[-1]}.png")))
    fallbacks = page.evaluate("() => [...document.querySelectorAll('noscript')]"
                              ".map((n) => n.textContent)"
                              ".filter((t) => t.includes('microsim-static'))")
    assert len(fallbacks) == 1 and 'alt="' in fallbacks[0]
    # the theme's icons are drawn once, and FontAwesome does not rescan what a move draws
    assert page.evaluate("() => window.FontAwesomeConfig.observeMutations") is False
    assert page.locator("svg.svg-inline--fa").count() > 0, "the theme's icons are drawn"


def test_a_live_microsim_page_stays_within_its_download_budget(browser, site):
    """What the browser downloads for a microsim page, against a page without one: the
    difference, the widget manager aside (cached once per site), is at most 1.5 MB."""
    def downloaded(path: str) -> dict[str, int]:
        page = browser.new_page()
        sizes: dict[str, int] = {}
        page.on("response", lambda r: sizes.__setitem__(r.url, len(r.body())))
        page.goto(f"{site}/{path}")
        page.wait_for_load_state("networkidle")
        page.close()
        return sizes

    plain = sum(downloaded("notebooks/01-first-order-circuits.html").values())
    for path in MICROSIMS:
        sizes = downloaded(f"{path}.html")
        manager = sum(n for url, n in sizes.items() if WIDGET_MANAGER in url)
        added = sum(sizes.values()) - manager - plain
        assert manager > 0, f"{path} loads no widget manager"
        assert added <= PAGE_BUDGET, \
            f"{path} adds {added / 1e6:.2f} MB (the manager aside: {manager / 1e6:.2f} MB)"


# -- the self-check quiz, without a kernel ------------------------------------------------------

def _question(page, text: str):
    return page.locator(".Quiz").filter(has_text=text).first


def test_self_check_numeric_answer_right_and_wrong(open_page):
    page = open_page("notebooks/12-self-check.html")
    # an RC circuit with R = 10 kΩ and C = 0.1 µF: τ = RC = 1e4 · 1e-7 s = 1 ms (hand-worked)
    quiz = _question(page, "What is the time constant?")
    field = quiz.locator("input.Input-text")
    field.fill("1000")                       # the value in µs, asked in ms
    field.press("Enter")
    feedback = quiz.locator(".Feedback")
    assert "µs" in feedback.inner_text()
    assert "Correct" not in feedback.inner_text()
    field.fill("1")
    field.press("Enter")
    assert "Correct" in feedback.inner_text()
    page.screenshot(path=str(_browser.artifact("book-self-check.png")))


def test_self_check_choice_right_and_wrong(open_page):
    page = open_page("notebooks/12-self-check.html")
    # ζ = b / (2√(km)) = 4 / (2·√100) = 0.2 < 1: underdamped (hand-worked)
    quiz = _question(page, "underdamped, critically damped, or overdamped")
    quiz.locator(".MCButton", has_text=re.compile(r"^\s*overdamped")).click()
    wrong = quiz.locator(".Feedback").inner_text()
    quiz.locator(".MCButton", has_text=re.compile(r"^\s*underdamped")).click()
    right = quiz.locator(".Feedback").inner_text()
    assert "Correct" in right and "Correct" not in wrong


def test_worked_solution_opens_after_an_answer_and_the_hint_on_request(open_page):
    page = open_page("notebooks/12-self-check.html")
    # the RC ladder, R = 10 kΩ and C = 1 µF twice: s² (RC)² + 3 RC s + 1, slower root
    # (√5 - 3)/(2RC), τ = 2RC/(3 - √5) = 26.18 ms (hand-worked)
    quiz = _question(page, "time constant of the slower pole")
    solution, locked = quiz.locator(".ctrlmodels-solution"), quiz.locator(".ctrlmodels-locked")
    hint = quiz.locator(".ctrlmodels-hint")
    assert not solution.is_visible() and locked.is_visible()
    hint.locator("summary").click()
    assert "roots" in hint.inner_text()
    field = quiz.locator("input.Input-text")
    field.fill("10")                            # one section's RC
    field.press("Enter")
    assert "one section" in quiz.locator(".Feedback").inner_text()
    solution.wait_for(state="visible", timeout=5000)
    assert not locked.is_visible()
    solution.locator("summary").click()
    assert "26.18 ms" in solution.inner_text()
    untouched = _question(page, "Write V₂(s)/Vᵢₙ(s)")     # the other questions stay locked
    assert not untouched.locator(".ctrlmodels-solution").is_visible()


# -- search, downloads, launch buttons, print ---------------------------------------------------

def test_search_finds_the_sections(open_page):
    page = open_page("search.html?q=armature")
    page.wait_for_selector("#search-results li")
    links = page.eval_on_selector_all("#search-results li a", "as => as.map(a => a.href)")
    assert any("08-dc-motors" in link for link in links)


def test_download_and_launch_links(open_page, site):
    page = open_page("notebooks/02-series-rlc.html")
    hrefs = page.eval_on_selector_all("a", "as => as.map(a => a.getAttribute('href') || '')")
    download = next(h for h in hrefs if h.endswith("02-series-rlc.ipynb") and "http" not in h)
    notebook = page.request.get(f"{site}/notebooks/{download}")
    assert notebook.ok and json.loads(notebook.text())["cells"]
    config = yaml.safe_load((ROOT / "book" / "_config.yml").read_text())
    repo = config["repository"]["url"].removeprefix("https://github.com/")
    binder = [h for h in hrefs if h.startswith("https://mybinder.org/v2/gh/")]
    colab = [h for h in hrefs if h.startswith("https://colab.research.google.com/github/")]
    assert binder and binder[0].startswith(f"https://mybinder.org/v2/gh/{repo}/main?")
    assert "notebooks/02-series-rlc.ipynb" in binder[0]
    assert colab and colab[0].endswith(f"{repo}/blob/main/notebooks/02-series-rlc.ipynb")
    assert page.locator("button.btn-download-pdf-button, [onclick*='print']").count() >= 1


def test_print_layout_shows_only_the_article(open_page):
    page = open_page("notebooks/01-first-order-circuits.html")
    page.emulate_media(media="print")
    sidebar = page.locator(".bd-sidebar-primary")
    assert not sidebar.is_visible()
    assert page.locator("article").is_visible()
    assert page.locator("article img").first.is_visible()
