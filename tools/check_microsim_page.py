"""Run one microsim's page checks on a built website, outside pytest (for authors).

    .venv/bin/python tools/check_microsim_page.py notebooks/02-series-rlc.html rlc [HTML_DIR]

``rlc`` names the checker module in tests/browser/microsims; HTML_DIR defaults to
book/_build/html (build it with ``python3 run.py book --stored-outputs``).
"""

import functools
import http.server
import importlib
import sys
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "tools"), str(ROOT)]
import browser  # noqa: E402


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def main(page_path: str, checker: str, html: str = str(ROOT / "book/_build/html")) -> None:
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0),
                                             functools.partial(_Quiet, directory=html))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    site = f"http://127.0.0.1:{server.server_port}"
    module = importlib.import_module(f"tests.browser.microsims.{checker}")
    try:
        with browser.chromium() as b:
            page = b.new_page(viewport={"width": 1280, "height": 900})
            errors, outside = [], []
            browser.watch_console(page, errors)
            page.on("request", lambda r: None if r.url.startswith((site, "data:", "blob:"))
                    else outside.append(r.url))
            page.goto(f"{site}/{page_path}")
            page.wait_for_selector(".microsim", timeout=20000)
            start = time.perf_counter()
            points = module.check(page, page.locator(".microsim").first)
            print(f"{points} points checked in {time.perf_counter() - start:.1f} s; "
                  f"console errors: {errors}; requests leaving the site: {outside}")
    finally:
        server.shutdown()


if __name__ == "__main__":
    main(*sys.argv[1:])
