"""environment.yml (conda, Binder) lists the same pinned packages as pyproject.toml."""

import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _split(requirement: str) -> tuple[str, str]:
    name, spec = re.match(r"([A-Za-z0-9_.-]+)\s*(.*)", requirement.strip()).groups()
    return name.lower(), spec.replace(" ", "")


def test_environment_yml_matches_pyproject():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    wanted = dict(_split(r) for r in
                  project["dependencies"] + project["optional-dependencies"]["test"])
    listed = {}
    text = (ROOT / "environment.yml").read_text()
    for line in text.split("dependencies:")[1].splitlines():
        item = re.match(r"\s+- ([A-Za-z][^#:]*)$", line)
        if item and item.group(1).split()[0] not in ("pip", "python>=3.11"):
            name, spec = _split(item.group(1))
            listed[name] = spec
    assert listed == wanted
