"""Small comparison helpers shared by the model tests."""

import numpy as np
import pytest
import sympy


def approx(expected, rtol):
    """pytest.approx with a purely relative tolerance (no hidden abs=1e-12)."""
    return pytest.approx(expected, rel=rtol, abs=0)


def assert_response_matches(actual, expected, rtol=1e-6, atol=1e-9):
    """Two sampled responses agree, atol scaled by the largest expected value."""
    scale = np.max(np.abs(expected))
    np.testing.assert_allclose(actual, expected, rtol=rtol, atol=atol * scale)


def same(expected, actual) -> bool:
    """Two sympy expressions are equal.

    Their difference brought over one denominator and cancelled is 0 exactly when two
    rational functions are equal (a proof, and several times quicker than simplify);
    simplify is the fall-back for whatever that leaves (roots, exponentials)."""
    difference = expected - actual
    return sympy.cancel(sympy.together(difference)) == 0 or sympy.simplify(difference) == 0
