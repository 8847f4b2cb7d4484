"""Sphinx extension: the microsims live on the website, with no kernel and no network.

A microsim's stored output is its static picture, an ``<img class="microsim-static">``
whose ``data-microsim`` attribute names its class and parameters (see
``ctrlmodels.microsims._browser.Microsim.description``).  For every page that shows
one, this extension makes the widget again in the build's Python, puts its view in
the page (with the picture kept in ``<noscript>``) and its state beside it, and loads
the widget manager from the book's own files: RequireJS (npm ``requirejs``),
``embed-amd.js`` (npm ``@jupyter-widgets/html-manager``) and anywidget's AMD module
(from the installed anywidget package).  The npm packages come from
``book/package-lock.json``; ``tools/build_book.py`` installs them.
"""

from __future__ import annotations

import html
import importlib
import json
import re
import shutil
from pathlib import Path

import anywidget
from ipywidgets.embed import dependency_state

BOOK = Path(__file__).resolve().parents[1]
NODE_MODULES = BOOK / "node_modules"
STATIC = "_static/widgets"
ASSETS = {   # file in the book's _static/widgets -> where it comes from
    "require.js": NODE_MODULES / "requirejs" / "require.js",
    "anywidget.js": Path(anywidget.__file__).parent / "nbextension" / "index.js",
}
MANAGER = NODE_MODULES / "@jupyter-widgets" / "html-manager" / "dist"
STATIC_IMAGE = re.compile(r'<img class="microsim-static"[^>]*?data-microsim="([^"]*)"[^>]*>')
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
WIDGET_STATE = "application/vnd.jupyter.widget-state+json"


def _script_json(data) -> str:
    """JSON safe inside a <script> element."""
    return json.dumps(data).replace("</", "<\\/")


def microsim(description: dict):
    """The widget a ``data-microsim`` description names (a class in ctrlmodels.microsims)."""
    module, _, name = description["class"].rpartition(".")
    if not module.startswith("ctrlmodels.microsims"):
        raise ValueError(f"not a microsim: {description['class']!r}")
    return getattr(importlib.import_module(module), name)(**description["values"])


def live_page(body: str, static: str) -> tuple[str, int]:
    """``body`` with each microsim's picture made a live widget; the number made."""
    state: dict = {}

    def live(match: re.Match) -> str:
        widget = microsim(json.loads(html.unescape(match.group(1))))
        state.update(dependency_state([widget], drop_defaults=False))
        view = {"version_major": 2, "version_minor": 0, "model_id": widget.model_id}
        return (f'<div class="microsim-live"><script type="{WIDGET_VIEW}">{_script_json(view)}'
                f"</script><noscript>{match.group(0)}</noscript></div>")

    body = STATIC_IMAGE.sub(live, body)
    if not state:
        return body, 0
    manager_state = {"version_major": 2, "version_minor": 0, "state": state}
    paths = {"anywidget": f"{static}/anywidget", "@jupyter-widgets/html-manager/dist": static}
    scripts = (
        # the theme's FontAwesome would rescan every node a microsim draws (its mutation
        # observer: 19 ms a DC motor move); the page's icons are in its HTML, converted once
        "<script>window.FontAwesomeConfig = "
        "{...(window.FontAwesomeConfig || {}), observeMutations: false};</script>"
        f'<script type="{WIDGET_STATE}">{_script_json(manager_state)}</script>'
        f'<script src="{static}/require.js"></script>'
        # anywidget's module, and the manager's own files (its fonts) from here too
        f"<script>requirejs.config({{paths: {json.dumps(paths)}}});</script>"
        # a module it cannot find stays a local 404, never a request to a CDN
        f'<script src="{static}/embed-amd.js" data-jupyter-widgets-cdn="{static}/none/">'
        "</script>")
    return body + scripts, len(state)


def page_context(app, pagename, templatename, context, doctree):
    if "body" in context:
        static = context["pathto"](STATIC, 1)
        context["body"], _ = live_page(context["body"], static)


def copy_assets(app, exception):
    if exception is not None or app.builder.format != "html":
        return
    missing = [str(p) for p in (*ASSETS.values(), MANAGER) if not p.exists()]
    if missing:
        raise FileNotFoundError(f"the widget manager's files are missing ({', '.join(missing)}): "
                                "run `npm ci --prefix book` (tools/build_book.py does)")
    out = Path(app.outdir) / STATIC
    shutil.rmtree(out, ignore_errors=True)
    # embed-amd.js and the fonts its CSS names; not the source maps or the non-AMD bundle
    shutil.copytree(MANAGER, out, ignore=shutil.ignore_patterns("*.map", "embed.js*", "libembed*"))
    for name, source in ASSETS.items():
        shutil.copy2(source, out / name)


def setup(app):
    app.connect("html-page-context", page_context)
    app.connect("build-finished", copy_assets)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
