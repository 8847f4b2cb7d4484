"""Every model documents every field, with its unit and rule, in its numpydoc Parameters section."""

from __future__ import annotations

import inspect
import re

import pint
import pytest
from numpydoc.docscrape import ClassDoc

from ctrlmodels import electrical, electromechanical, fluid, mechanical, thermal

MODULES = [electrical, mechanical, electromechanical, fluid, thermal]

DOCUMENTED = [pytest.param(cls, id=f"{module.__name__}.{name}")
              for module in MODULES
              for name, cls in inspect.getmembers(module, inspect.isclass)
              if cls.__module__ == module.__name__ and hasattr(cls, "parameters")
              and cls.parameters()]

UNIT = re.compile(r"\[[^\[\]]+\]")
ureg = pint.get_application_registry()


def documented_parameters(cls) -> dict[str, str]:
    doc = ClassDoc(cls)
    return {p.name: " ".join(p.desc) for p in doc["Parameters"]}


def test_models_are_found():
    names = {p.values[0].__name__ for p in DOCUMENTED}
    assert {"RCCircuit", "RLCircuit", "SeriesRLC", "OpAmpPID"} <= names
    assert {"MassSpringDamper", "RotationalSystem", "Pendulum", "GearPair", "Lever"} <= names
    assert {"DCMotor", "SimplifiedDCMotor", "FieldControlledMotor", "MotorDrivenMass"} <= names
    assert {"ParallelRC", "ParallelRLC", "LiquidTank", "TurbulentTank", "ThermalMass"} <= names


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


# "> 0" and ">= 0" as the docstrings write the rules (STYLE: meaning, [unit], constraint)
CONSTRAINT = re.compile(r"\](?:,)?\s*(>=|>)\s*0")


@pytest.mark.parametrize("cls", DOCUMENTED)
def test_documented_constraint_is_the_declared_rule(cls):
    documented = documented_parameters(cls)
    wrong = {}
    for name, meta in cls.parameters().items():
        match = CONSTRAINT.search(documented.get(name, ""))
        said = match.group(1) if match else None
        expected = {"positive": ">", "nonnegative": ">=", "positive or open": ">"}.get(
            meta["rule"])
        if said != expected:
            wrong[name] = (said, meta["rule"])
    assert not wrong, f"{cls.__name__}: documented constraint differs from the rule: {wrong}"



# the docstrings' typography for the units, spelled for pint
PINT_SPELLING = {"Ω": "ohm", "·": "*", "²": "**2", "³": "**3"}


def documented_unit(description: str):
    text = UNIT.search(description).group().strip("[]")
    text = "dimensionless" if text == "-" else text
    for glyph, spelling in PINT_SPELLING.items():
        text = text.replace(glyph, spelling)
    return ureg.Unit(text)


@pytest.mark.parametrize("cls", DOCUMENTED)
def test_documented_unit_is_the_declared_unit(cls):
    # units compare as written, so [N·m] on an N*m/rad field fails: a torsional
    # element never gets a linear unit (STYLE)
    documented = documented_parameters(cls)
    wrong = {name: UNIT.search(documented[name]).group()
             for name, meta in cls.parameters().items()
             if name in documented and UNIT.search(documented[name])
             and documented_unit(documented[name]) != ureg.Unit(meta["unit"])}
    assert not wrong, f"{cls.__name__}: documented units differ from the declared ones: {wrong}"
