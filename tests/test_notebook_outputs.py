"""nbval really compares what the notebooks show: a changed number fails the run."""

import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

pytestmark = pytest.mark.integration   # runs kernels: not in run.py test --quick

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "notebooks" / "01-first-order-circuits.ipynb"


def run_nbval(path: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "pytest", str(path), "-p", "no:cacheprovider", "-o", "addopts=",
         "--nbval", "--nbval-current-env", "--nbval-sanitize-with",
         str(ROOT / "tests" / "sanitize.cfg"), "-q"],
        capture_output=True, text=True, cwd=path.parent, timeout=300)


def test_a_changed_stored_number_fails_nbval(tmp_path):
    nb = nbformat.read(NOTEBOOK, as_version=4)
    changed = []
    for index, cell in enumerate(nb.cells):
        for output in cell.get("outputs", []):
            if output.get("output_type") == "stream" and "tau = 1.000 ms" in output.text:
                output.text = output.text.replace("tau = 1.000 ms", "tau = 1.001 ms")
                changed.append(index)
    assert changed, "the notebook no longer prints tau = 1.000 ms; update this test"
    del nb.cells[changed[0] + 1:]    # the lesson up to the changed number: nbval runs no more
    copy = tmp_path / NOTEBOOK.name
    nbformat.write(nb, copy)
    result = run_nbval(copy)
    assert result.returncode != 0
    assert "1.001 ms" in result.stdout
