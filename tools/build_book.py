"""Build the website: ``python3 run.py book [--out DIR]``.

Jupyter Book 1 builds from the repository root with ``book/_config.yml`` and
``book/_toc.yml``, so its pages are the notebooks in ``notebooks/``, executed at
build time and cached between builds; the cache is dropped, and every page
rebuilt, whenever the ``ctrlmodels`` sources or the book's extension change,
since Jupyter Book keys its cache on the notebooks alone.
A notebook error or any Sphinx warning fails the build.  The site lands in
``OUT/_build/html`` (``book/_build/html`` by default).

``--stored-outputs`` renders the outputs stored in the notebooks instead of executing
them.  The test run builds the book that way: nbval executes every notebook in the
same run and fails it unless the stored outputs are what the notebooks print now.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"


def package_fingerprint() -> str:
    """A hash of the sources the pages depend on beyond the notebooks: ctrlmodels (its
    Python and the microsims' JavaScript), book/_ext and the widget manager's lock."""
    digest = hashlib.sha256()
    for path in sorted([*(ROOT / "ctrlmodels").rglob("*.py"), *(ROOT / "ctrlmodels").rglob("*.js"),
                        *(BOOK / "_ext").glob("*.py"), BOOK / "package-lock.json"]):
        digest.update(path.relative_to(ROOT).as_posix().encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()


def ensure_widget_manager() -> None:
    """Install the npm packages the live microsims load (book/package-lock.json, exactly)
    into book/node_modules, unless that lock is installed already."""
    lock = BOOK / "package-lock.json"
    stamp = BOOK / "node_modules" / ".ctrlmodels-installed-from"
    wanted = hashlib.sha256(lock.read_bytes()).hexdigest()
    if stamp.exists() and stamp.read_text() == wanted:
        return
    npm = shutil.which("npm")
    if npm is None:
        raise FileNotFoundError("npm is missing: the website's widget manager comes from npm "
                                "(book/package.json); install Node.js")
    subprocess.run([npm, "ci", "--prefix", str(BOOK), "--no-audit", "--no-fund",
                    "--ignore-scripts", "--loglevel", "error"], check=True)
    stamp.write_text(wanted)


def build(out: Path = BOOK, capture: bool = False,
          execute: bool = True) -> tuple[Path, str]:
    """Build the book into ``out/_build/html``; return that folder and the build log.
    With ``execute`` false the pages show the notebooks' stored outputs (the local
    extension turns myst-nb's execution off).

    Raises CalledProcessError (with the log as ``output`` when captured) on failure.
    """
    ensure_widget_manager()
    stamp = out / "_build" / ".ctrlmodels-fingerprint"
    fingerprint = package_fingerprint() + ("" if execute else " stored outputs")
    stale = not stamp.exists() or stamp.read_text() != fingerprint
    if stale:  # re-read and re-execute every page
        shutil.rmtree(out / "_build" / ".jupyter_cache", ignore_errors=True)
    command = [str(Path(sys.executable).parent / "jupyter-book"), "build", str(ROOT),
               "--config", str(BOOK / "_config.yml"), "--toc", str(BOOK / "_toc.yml"),
               "--path-output", str(out), "--warningiserror", "--nitpick", "--keep-going",
               *(["--all"] if stale else [])]
    env = dict(os.environ, CTRLMODELS_BOOK_OUTPUTS="executed" if execute else "stored")
    done = subprocess.run(command, cwd=ROOT, check=True, text=True, env=env,
                          **({"stdout": subprocess.PIPE, "stderr": subprocess.STDOUT}
                             if capture else {}))
    stamp.write_text(fingerprint)
    return out / "_build" / "html", done.stdout or ""


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=BOOK, help="output folder (default: book)")
    parser.add_argument("--stored-outputs", action="store_true",
                        help="show the notebooks' stored outputs; do not execute them")
    args = parser.parse_args()
    try:
        html, _ = build(args.out, execute=not args.stored_outputs)
    except subprocess.CalledProcessError as error:
        return error.returncode
    print(f"The website is in {html}; open {html / 'index.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
