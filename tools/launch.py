"""The doors into the course: the install cell every notebook opens with, and the links
that open a notebook on a course's JupyterHub (nbgitpuller).

    python3 tools/launch.py install-cell [--write]   check (or write) each notebook's first cell
    python3 tools/launch.py hub-links HUB_URL        a Markdown table of nbgitpuller links

Both come from one place, the website's settings in ``book/_config.yml``:
``repository.url`` and ``repository.branch`` (the repository and the branch or tag the
notebooks and the package come from; a course freezes a semester by naming a tag).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from urllib.parse import urlencode, urlsplit

import nbformat
import yaml

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "book" / "_config.yml"
NOTEBOOKS = ROOT / "notebooks"
INSTALL_TAG = "install-ctrlmodels"       # the install cell's tag, so it can be found again
SOURCE_VARIABLE = "CTRLMODELS_SOURCE"    # what the cell installs, if set (tests: a wheel)

INSTALL_CELL = '''\
# On Colab or a bare JupyterHub image this installs the course's package (once);
# where ctrlmodels is installed (run.py lab, Binder, the website) it does nothing.
import importlib.util
import os
import subprocess
import sys

if importlib.util.find_spec("ctrlmodels") is None:
    source = os.environ.get("{variable}", "{requirement}")
    print(f"Installing ctrlmodels from {{source}} ...")
    pip = [sys.executable, "-m", "pip", "install", "--quiet", source]
    if subprocess.run(pip).returncode != 0:
        raise RuntimeError(f"could not install ctrlmodels from {{source}}: pip needs the "
                           "internet for that; connect, or ask for a copy to install from")
    importlib.invalidate_caches()'''


def settings() -> dict:
    """``repository.url`` and ``repository.branch`` of the website's settings."""
    repository = yaml.safe_load(CONFIG.read_text())["repository"]
    url, branch = repository["url"].rstrip("/"), repository.get("branch") or "main"
    if urlsplit(url).scheme != "https":
        raise ValueError(f"repository.url in {CONFIG.name} must be an https URL, got {url!r}")
    return {"url": url, "branch": branch}


def requirement() -> str:
    """What the install cell asks pip for: the package from the repository's branch."""
    s = settings()
    return f"ctrlmodels @ git+{s['url']}.git@{s['branch']}"


def install_cell_source() -> str:
    return INSTALL_CELL.format(variable=SOURCE_VARIABLE, requirement=requirement())


def notebooks() -> list[Path]:
    return sorted(NOTEBOOKS.glob("[0-9][0-9]-*.ipynb"))


def install_cell(nb: nbformat.NotebookNode):
    """The notebook's install cell (its first code cell, tagged), or None."""
    code = [c for c in nb.cells if c.cell_type == "code"]
    if code and INSTALL_TAG in code[0].metadata.get("tags", []):
        return code[0]
    return None


def write_install_cell(path: Path) -> bool:
    """Make the notebook's first code cell the install cell; True if the file changed."""
    nb = nbformat.read(path, as_version=4)
    cell = install_cell(nb)
    if cell is not None and cell.source == install_cell_source():
        return False
    if cell is None:            # before the first code cell, or after the title
        cell = nbformat.v4.new_code_cell(metadata={"tags": [INSTALL_TAG]})
        first_code = next((i for i, c in enumerate(nb.cells) if c.cell_type == "code"),
                          min(1, len(nb.cells)))
        nb.cells.insert(first_code, cell)
    cell.source, cell.outputs, cell.execution_count = install_cell_source(), [], None
    nbformat.write(nb, path)
    return True


def hub_link(hub: str, notebook: str) -> str:
    """The nbgitpuller link that clones (or updates) the repository on ``hub`` and opens
    ``notebook`` (a path in the repository) in JupyterLab: the link the website's
    JupyterHub button makes (sphinx-book-theme, with ``launch_buttons.jupyterhub_url``)."""
    if urlsplit(hub).scheme not in ("http", "https") or not urlsplit(hub).netloc:
        raise ValueError(f"the hub must be an http(s) URL such as https://hub.example.edu, "
                         f"got {hub!r}")
    s = settings()
    folder = s["url"].rsplit("/", 1)[-1]    # nbgitpuller clones into the repository's name
    query = urlencode({"repo": s["url"], "urlpath": f"lab/tree/{folder}/{notebook}",
                       "branch": s["branch"]}, safe="/")
    return f"{hub.rstrip('/')}/hub/user-redirect/git-pull?{query}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True)
    cell = commands.add_parser("install-cell", help="check or write each notebook's first cell")
    cell.add_argument("--write", action="store_true", help="write it where it differs")
    links = commands.add_parser("hub-links", help="nbgitpuller links for a JupyterHub")
    links.add_argument("hub", help="the hub's address, e.g. https://hub.example.edu")
    args = parser.parse_args(argv)
    if args.command == "hub-links":
        print("| notebook | link |\n|---|---|")
        for path in [NOTEBOOKS / "00-index.ipynb", *notebooks()]:
            if path.exists():
                name = f"notebooks/{path.name}"
                print(f"| {path.stem} | {hub_link(args.hub, name)} |")
        return 0
    stale = []
    for path in notebooks():
        if args.write:
            if write_install_cell(path):
                print(f"wrote the install cell of {path.name}")
        else:
            cell = install_cell(nbformat.read(path, as_version=4))
            if cell is None or cell.source != install_cell_source():
                stale.append(path.name)
    if stale:
        print("without the current install cell (python3 tools/launch.py install-cell --write):",
              ", ".join(stale), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
