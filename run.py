#!/usr/bin/env python3
"""Set up the project's virtual environment on first use, then run a task.

    python3 run.py lab       open JupyterLab on notebooks/
    python3 run.py test      run every test: unit tests, doctests, nbval over every notebook
    python3 run.py execute   re-run the notebooks and store their outputs (for authors)
    python3 run.py book      build the website (Jupyter Book) into book/_build/html
    python3 run.py bench     run the benchmarks
    python3 run.py assign instructor/sources/X.ipynb        student version + key (instructors)
    python3 run.py grade SUBMISSIONS --source instructor/sources/X.ipynb --out grades.csv

The environment lives in .venv at the repository root.  It is created the
first time and brought up to date whenever pyproject.toml changes.  Extra
arguments go to the underlying tool, e.g. ``python3 run.py test -k rlc``.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
STAMP = VENV / ".installed-from"


def venv_python() -> Path:
    return VENV / ("Scripts/python.exe" if os.name == "nt" else "bin/python")


def ensure_environment() -> Path:
    if sys.version_info < (3, 11):  # noqa: UP036 - run.py must explain itself on old Pythons
        sys.exit(f"ctrlmodels needs Python 3.11 or newer; this is {sys.version.split()[0]}")
    wanted = hashlib.sha256((ROOT / "pyproject.toml").read_bytes()).hexdigest()
    if not venv_python().exists():
        print(f"Creating the virtual environment in {VENV} ...", flush=True)
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
    if not STAMP.exists() or STAMP.read_text().strip() != wanted:
        print("Installing ctrlmodels and its dependencies (first run only) ...", flush=True)
        subprocess.run([str(venv_python()), "-m", "pip", "install", "--quiet", "--upgrade", "pip"],
                       check=True)
        subprocess.run([str(venv_python()), "-m", "pip", "install", "--quiet",
                        "--editable", f"{ROOT}[test]"], check=True)
        STAMP.write_text(wanted)
    return venv_python()


def main(argv: list[str]) -> int:
    task, *extra = argv or ["help"]
    tasks = {
        "lab": ["-m", "jupyter", "lab",
                *([] if any(a.startswith(("--notebook-dir", "--ServerApp.root_dir"))
                            for a in extra) else ["--notebook-dir", str(ROOT / "notebooks")]),
                *(["--allow-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else [])],
        "test": ["-m", "pytest"],
        "execute": [str(ROOT / "tools" / "execute_notebooks.py")],
        "book": [str(ROOT / "tools" / "build_book.py")],
        "bench": [str(ROOT / "benchmarks" / "run_all.py")],
        "assign": [str(ROOT / "instructor" / "assign.py")],
        "grade": [str(ROOT / "instructor" / "grade.py")],
    }
    if task not in tasks:
        print(__doc__)
        return 0 if task in ("help", "-h", "--help") else 2
    python = str(ensure_environment())
    command = [python, *tasks[task], *extra]
    if os.name == "posix":  # become the task, so that a signal to run.py reaches it
        os.chdir(ROOT)
        os.execv(python, command)
    return subprocess.run(command, cwd=ROOT).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
