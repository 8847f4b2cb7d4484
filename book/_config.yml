# Jupyter Book 1 (Sphinx) configuration of the website.
# Built from the repository root by `python3 run.py book` (tools/build_book.py),
# so the pages are the notebooks in notebooks/ themselves, not copies.
title: "Physical System Modeling"
author: "ctrlmodels"
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [".venv", "**/.ipynb_checkpoints", "_build", "book/_build", "student",
                   "instructor", "tests", "benchmarks", "test-artifacts", "ctrlmodels", "tools"]

execute:
  execute_notebooks: cache       # executed at build time; unchanged notebooks reuse the cache
  cache: ""                      # default: _build/.jupyter_cache
  timeout: 180
  allow_errors: false            # an error in a notebook fails the build
  stderr_output: warn            # text on stderr is a warning, and warnings fail the build

parse:
  myst_enable_extensions: [dollarmath, amsmath, colon_fence, deflist]

html:
  use_repository_button: true
  use_issues_button: false
  use_edit_page_button: false
  use_download_button: true      # each notebook as .ipynb, and the page as PDF (print)
  home_page_in_navbar: true
  favicon: book/favicon.svg
  announcement: ""

# The repository the launch buttons open. Change `url` (and `branch`) for your fork.
repository:
  url: https://github.com/ctrlmodels/ctrlmodels
  path_to_book: ""
  branch: main

launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: "https://mybinder.org"
  colab_url: "https://colab.research.google.com"
  jupyterhub_url: ""             # e.g. "https://hub.your-university.edu" to add a JupyterHub button
  thebe: false

sphinx:
  extra_extensions: [sphinx-mathjax-offline]   # MathJax from the book's own _static folder
  local_extensions:
    offline_book: _ext                         # (next to this file) drops the unused thebe scripts
    live_microsims: _ext                       # the microsims live in the page, from local files
  recursive_update: true                       # merge the settings below into Jupyter Book's
  config:
    html_context:
      default_mode: light
    nb_execution_raise_on_error: true
    myst_heading_anchors: 3       # links from the concept list land on section headings
    myst_update_mathjax: false    # the MathJax settings below are complete
    nb_render_markdown_format: myst   # Markdown outputs keep their tables and $math$
    nb_ipywidgets_js: {}          # no widget JavaScript from a CDN: live_microsims loads its own
    nb_mime_priority_overrides:
      - [html, application/vnd.jupyter.widget-view+json, null]
    html_show_copyright: false
    html_last_updated_fmt: ""
    mathjax3_config:
      tex:
        inlineMath: [["\\(", "\\)"], ["$", "$"]]   # $ for the HTML outputs (quizzes, panels)
        displayMath: [["\\[", "\\]"], ["$$", "$$"]]
      options:
        # typeset Sphinx's math and the $$...$$ of python-control's HTML outputs, nothing else
        ignoreHtmlClass: "tex2jax_ignore|mathjax_ignore|document"
        processHtmlClass: "tex2jax_process|mathjax_process|math|output_area|text_html"
