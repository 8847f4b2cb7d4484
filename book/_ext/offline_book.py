"""Sphinx extension: keep the website self-contained.

Jupyter Book 1 always loads sphinx-thebe, which adds its configuration script
to every page (twice, which Chromium reports as a redeclared ``const``) and a
URL on unpkg.com.  The book has no thebe button, so the scripts are dropped.
The widget state that execution stores is dropped too: no widget JavaScript is
loaded (the microsims show their static view), so nothing would read it.
"""

from __future__ import annotations


def _unused(asset) -> bool:
    filename = getattr(asset, "filename", "") or ""
    attributes = getattr(asset, "attributes", {})
    return ("thebe" in filename or "THEBE_JS_URL" in (attributes.get("body") or "")
            or attributes.get("type") == "application/vnd.jupyter.widget-state+json")


def drop_unused_assets(app, pagename, templatename, context, doctree):
    for key in ("script_files", "css_files"):
        if key in context:
            context[key] = [asset for asset in context[key] if not _unused(asset)]


def setup(app):
    # MathJax on every page: the $$...$$ of python-control's HTML outputs and the
    # quizzes' $math$ are no math nodes, so Sphinx would not know a page needs it
    app.set_html_assets_policy("always")
    app.connect("html-page-context", drop_unused_assets, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
