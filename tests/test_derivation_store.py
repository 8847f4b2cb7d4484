"""The derivations kept on disk across processes ($CTRLMODELS_DERIVATION_CACHE) are the
solved ones, are read back instead of solved again, and cannot be planted by others."""

from __future__ import annotations

import pickle

import pytest
import sympy

import ctrlmodels
from ctrlmodels.derivation import (CACHE_VARIABLE, _monic_transfer_function,
                                   monic_coefficients, state_space, transfer_function)
from ctrlmodels.lumped import LumpedModel

MODELS = [m for m in (getattr(ctrlmodels, n) for n in ctrlmodels.__all__)
          if isinstance(m, type) and issubclass(m, LumpedModel)]


def from_store(function):
    """The function through the disk store, past functools.cache."""
    return function.__wrapped__


@pytest.fixture
def store(tmp_path, monkeypatch):
    folder = tmp_path / "derivations"
    folder.mkdir(mode=0o700)
    monkeypatch.setenv(CACHE_VARIABLE, str(folder))
    return folder


def test_every_lumped_model_is_covered():
    assert {"SeriesRLC", "MassSpringDamper", "DCMotor", "RotationalSystem", "LiquidTank",
            "ThermalMass"} <= {m.__name__ for m in MODELS}


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.__name__)
def test_stored_and_read_back_results_are_the_solved_ones(store, model):
    """The first call solves (the store is empty) and stores; the second reads the pickle."""
    laws, io, outputs = model.laws(), (model.default_input, model.default_output), \
        (model.default_output,)
    calls = [(transfer_function.__wrapped__, (laws, *io)),
             (state_space.__wrapped__, (laws, outputs)),
             (_monic_transfer_function, (laws, *io))]
    for function, args in calls:
        solved = function(*args)
        assert function(*args) == solved
    assert len(list(store.glob("*.pickle"))) == len(calls)
    assert calls[2][0](*calls[2][1]) == monic_coefficients(calls[0][0](*calls[0][1]))


def test_a_stored_result_is_read_instead_of_solved(store):
    laws = ctrlmodels.SeriesRLC.laws()
    from_store(transfer_function)(laws, "v_in", "v_C")
    [path] = store.glob("*.pickle")
    path.write_bytes(pickle.dumps(sympy.Integer(42)))
    assert from_store(transfer_function)(laws, "v_in", "v_C") == 42
    assert from_store(transfer_function)(laws, "v_in", "i") != 42     # another key
    other = ctrlmodels.RCCircuit.laws()
    assert from_store(transfer_function)(other, other.inputs[0], "v_C") != 42


def test_numeric_transfer_functions_are_not_stored(store):
    ctrlmodels.ActiveLowPass(R_in=1e3, R_f=10e3, C_f=0.1e-6).tf()   # monic_coefficients of numbers
    assert list(store.iterdir()) == []


def test_without_the_variable_nothing_is_stored(tmp_path, monkeypatch):
    monkeypatch.delenv(CACHE_VARIABLE, raising=False)
    laws = ctrlmodels.RCCircuit.laws()
    assert from_store(transfer_function)(laws, laws.inputs[0], "v_C") \
        == transfer_function.__wrapped__.__wrapped__(laws, laws.inputs[0], "v_C")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("mode", [0o777, 0o720])
def test_a_folder_others_can_write_to_is_refused(store, mode):
    store.chmod(mode)
    laws = ctrlmodels.RCCircuit.laws()
    with pytest.raises(ValueError, match=f"{CACHE_VARIABLE}=.* no one else can write"):
        from_store(transfer_function)(laws, laws.inputs[0], "v_C")
