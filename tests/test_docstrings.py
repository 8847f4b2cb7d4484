"""Every model documents every field, with a unit, in its numpydoc Parameters section."""

from __future__ import annotations

import inspect
import re

import pytest
from numpydoc.docscrape import ClassDoc

from ctrlmodels import electrical

MODULES = [electrical]

DOCUMENTED = [pytest.param(cls, id=f"{module.__name__}.{name}")
              for module in MODULES
              for name, cls in inspect.getmembers(module, inspect.isclass)
              if cls.__module__ == module.__name__ and hasattr(cls, "parameters")
              and cls.parameters()]

UNIT = re.compile(r"\[[^\[\]]+\]")


def documented_parameters(cls) -> dict[str, str]:
    doc = ClassDoc(cls)
    return {p.name: " ".join(p.desc) for p in doc["Parameters"]}


def test_models_are_found():
    names = {p.values[0].__name__ for p in DOCUMENTED}
    assert {"RCCircuit", "RLCircuit", "SeriesRLC", "OpAmpPID"} <= names


@pytest.mark.parametrize("cls", DOCUMENTED)
def test_every_field_is_documented(cls):
    missing = [name for name in cls.parameters() if name not in documented_parameters(cls)]
    assert not missing, f"{cls.__name__}: Parameters section lacks {', '.join(missing)}"


@pytest.mark.parametrize("cls", DOCUMENTED)
def test_only_fields_are_documented(cls):
    # stray entries are usually prose that numpydoc read as a parameter
    extra = [name for name in documented_parameters(cls) if name not in cls.parameters()]
    assert not extra, f"{cls.__name__}: Parameters section has non-fields {extra}"


@pytest.mark.parametrize("cls", DOCUMENTED)
def test_every_field_has_a_unit_in_brackets(cls):
    documented = documented_parameters(cls)
    no_unit = [name for name in cls.parameters()
               if name in documented and not UNIT.search(documented[name])]
    assert not no_unit, f"{cls.__name__}: no [unit] in the description of {', '.join(no_unit)}"


@pytest.mark.parametrize("cls", DOCUMENTED)
def test_fields_are_documented_in_declaration_order(cls):
    documented = [name for name in documented_parameters(cls) if name in cls.parameters()]
    assert documented == [name for name in cls.parameters() if name in documented]
