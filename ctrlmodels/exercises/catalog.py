"""Which exercise set belongs to which notebook; each set is built on first use."""

from __future__ import annotations

import functools
import importlib

from .exercise import ExerciseSet

#: Notebook key -> (module in this package, function building the set).
_BUILDERS = {
    "01-first-order-circuits": ("sets_circuits", "first_order_circuits"),
    "02-series-rlc": ("sets_circuits", "series_rlc"),
    "03-op-amp-circuits": ("sets_circuits", "op_amp_circuits"),
    "04-mass-spring-damper": ("sets_mechanics", "mass_spring_damper"),
    "05-rotational-systems": ("sets_mechanics", "rotational_systems"),
    "06-pendulum-linearization": ("sets_mechanics", "pendulum_linearization"),
    "07-gears-and-levers": ("sets_mechanics", "gears_and_levers"),
    "08-dc-motors": ("sets_systems", "dc_motors"),
    "09-modeling-procedure": ("sets_systems", "modeling_procedure"),
    "10-fluid-thermal": ("sets_systems", "fluid_thermal"),
    "11-analogous-systems": ("sets_systems", "analogous_systems"),
    "12-self-check": ("self_check", "self_check"),
}

#: The notebook keys, in reading order.
SET_KEYS = tuple(_BUILDERS)


@functools.cache
def exercise_set(key: str) -> ExerciseSet:
    """The self-check exercises of the notebook ``key``, e.g. ``"02-series-rlc"``.

    The set is built (its keys computed from the models) on the first call
    and kept; a notebook name such as ``"02-series-rlc.ipynb"`` works too.

    Raises
    ------
    KeyError
        For a key that names no notebook; the message lists the keys.

    Examples
    --------
    >>> exercises = exercise_set("12-self-check")
    >>> exercises["tau"].check("1 ms").correct
    True
    """
    if not isinstance(key, str):
        raise TypeError(f"key must be a notebook key such as '02-series-rlc', got {key!r}")
    name = key.rsplit("/", 1)[-1].removesuffix(".ipynb")
    if name not in _BUILDERS:
        raise KeyError(f"no exercise set {key!r}; the sets are {', '.join(SET_KEYS)}")
    if name != key:
        return exercise_set(name)
    module, function = _BUILDERS[name]
    built = getattr(importlib.import_module(f"{__package__}.{module}"), function)()
    if built.key != name:
        raise RuntimeError(f"the builder of {name!r} made the set {built.key!r}")
    return built


def all_sets() -> list[ExerciseSet]:
    """Every exercise set, in reading order."""
    return [exercise_set(key) for key in SET_KEYS]
