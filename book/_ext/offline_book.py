"""Sphinx extension: keep the website self-contained.

Jupyter Book 1 always loads sphinx-thebe, which adds its configuration script
to every page (twice, which Chromium reports as a redeclared ``const``) and a
URL on unpkg.com.  The book has no thebe button, so the scripts are dropped.
The widget state that execution stores is dropped too: no widget JavaScript is
loaded (the microsims show their static view), so nothing would read it.
With ``CTRLMODELS_BOOK_OUTPUTS=stored`` (``build_book.py --stored-outputs``) the
notebooks are not executed: the pages show their stored outputs.
"""

from __future__ import annotations

import os


def _unused(asset) -> bool:
    filename = getattr(asset, "filename", "") or ""
    attributes = getattr(asset, "attributes", {})
    return ("thebe" in filename or "THEBE_JS_URL" in (attributes.get("body") or "")
            or attributes.get("type") == "application/vnd.jupyter.widget-state+json")


def drop_unused_assets(app, pagename, templatename, context, doctree):
    for key in ("script_files", "css_files"):
        if key in context:
            context[key] = [asset for asset in context[key] if not _unused(asset)]


def stored_outputs_only(app, config):
    """No execution when the build asks for the stored outputs."""
    mode = os.environ.get("CTRLMODELS_BOOK_OUTPUTS", "executed")
    if mode not in ("executed", "stored"):
        raise ValueError(f"CTRLMODELS_BOOK_OUTPUTS must be 'executed' or 'stored', got {mode!r}")
    if mode == "stored":
        config.nb_execution_mode = "off"


def setup(app):
    app.connect("config-inited", stored_outputs_only)
    # MathJax on every page: the $$...$$ of python-control's HTML outputs and the
    # quizzes' $math$ are no math nodes, so Sphinx would not know a page needs it
    app.set_html_assets_policy("always")
    app.connect("html-page-context", drop_unused_assets, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
