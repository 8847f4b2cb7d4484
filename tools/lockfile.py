"""The lock, ``requirements.lock``, and the conda environment written from it.

    python3 run.py lock     re-resolves the lock (uv), then runs ``lockfile.py environment``

``requirements.lock`` is what ``uv pip compile`` writes: one ``name==version`` line per
package (``; marker`` where it applies to some platforms or Pythons only), each followed
by the hashes of its files.  ``environment.yml`` (conda, Binder) is generated from it:
a conda Python and pip, then the same pins, installed by pip.
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LOCK = ROOT / "requirements.lock"
ENVIRONMENT = ROOT / "environment.yml"
PIN = re.compile(r"^(?P<name>[A-Za-z0-9][A-Za-z0-9._-]*)==(?P<version>[^\s;\\]+)"
                 r"(?:\s*;\s*(?P<marker>[^\\]+?))?\s*\\?$")


@dataclass(frozen=True)
class Pin:
    """One line of the lock: a package at one version, where ``marker`` holds (all if '')."""

    name: str
    version: str
    marker: str = ""

    @property
    def requirement(self) -> str:
        return f"{self.name}=={self.version}" + (f" ; {self.marker}" if self.marker else "")


def canonical(name: str) -> str:
    """A package name as the registry compares it (PEP 503): ``Jupyter_Book`` is
    ``jupyter-book``."""
    return re.sub(r"[-_.]+", "-", name).lower()


def read_lock(text: str | None = None) -> list[Pin]:
    """The pins of the lock (``text``, or ``requirements.lock``), in its order.

    Raises ValueError naming a line that is neither a pin, a hash, a comment nor blank."""
    text = LOCK.read_text() if text is None else text
    pins = []
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if not stripped or stripped.startswith(("#", "--hash=")):
            continue
        found = PIN.match(stripped)
        if not found:
            raise ValueError(f"requirements.lock line {number} is not a pin: {line!r}")
        pins.append(Pin(found["name"].lower(), found["version"], found["marker"] or ""))
    return pins


def environment_yml(pins: list[Pin]) -> str:
    """environment.yml for ``pins``: conda's Python 3.11 and pip, then every pin through pip."""
    lines = [
        "# The locked environment for conda/mamba users and Binder, written by",
        "# `python3 run.py lock` from requirements.lock: do not edit (tests/test_environment.py",
        "# checks that the two agree).",
        "#   mamba env create -f environment.yml && mamba activate ctrlmodels",
        "name: ctrlmodels",
        "channels:",
        "  - conda-forge",
        "dependencies:",
        "  - python=3.11",
        "  - pip",
        "  - pip:",
        *(f'      - "{pin.requirement}"' for pin in pins),
        "      - --editable .",
        "",
    ]
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    if argv != ["environment"]:
        print(__doc__)
        return 2
    pins = read_lock()
    ENVIRONMENT.write_text(environment_yml(pins))
    print(f"{LOCK.relative_to(ROOT)}: {len(pins)} pins; wrote {ENVIRONMENT.relative_to(ROOT)} "
          "from it (git diff shows what changed)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
