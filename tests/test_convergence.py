"""Convergence as in the paper's section 6, checked against a direct reading of the definition."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from walkfit.fitting import convergence


def brute_force(v, window, tol=None, rtol=None):
    """The definition, literally: smallest i whose window stays within tol of v[i]."""
    for i in range(len(v) - window + 1):
        lim = tol if tol is not None else rtol * abs(v[i])
        if all(abs(v[j] - v[i]) <= lim for j in range(i, i + window)):
            return i
    return None


@settings(max_examples=80, deadline=None)
@given(v=st.lists(st.floats(0.5, 2.0), min_size=1, max_size=60), window=st.integers(1, 20),
       tol=st.floats(0.0, 0.5))
def test_matches_definition_absolute(v, window, tol):
    got = convergence(v, window=window, tol=tol)
    want = brute_force(v, window, tol=tol)
    assert got.iteration == want
    assert got.converged == (want is not None)
    if want is not None:
        assert got.value == v[want]


@settings(max_examples=80, deadline=None)
@given(v=st.lists(st.floats(0.5, 2.0), min_size=1, max_size=60), window=st.integers(1, 20),
       rtol=st.floats(0.0, 0.5))
def test_matches_definition_relative(v, window, rtol):
    assert convergence(v, window=window, rtol=rtol).iteration == brute_force(v, window, rtol=rtol)


def test_decaying_curve_default_tolerance():
    # v = 10 + 5 exp(-i/50): converges where 5 exp(-i/50) <= 0.002 * v[i] (within the window)
    i = np.arange(1000)
    v = 10.0 + 5.0 * np.exp(-i / 50.0)
    res = convergence(v)  # window 200, rtol 0.002
    assert res.converged and res.message == f"converged at iteration {res.iteration}"
    k = res.iteration
    assert np.all(np.abs(v[k:k + 200] - v[k]) <= 0.002 * v[k])
    assert not np.all(np.abs(v[k - 1:k + 199] - v[k - 1]) <= 0.002 * v[k - 1])


def test_did_not_converge():
    v = np.sin(np.arange(500) / 3.0) + 5.0
    res = convergence(v, window=200)
    assert not res.converged and res.iteration is None and res.value is None
    assert "did not converge" in res.message
    short = convergence(np.ones(50), window=200)
    assert not short.converged and "fewer than the window" in short.message


@pytest.mark.parametrize("kwargs,word", [
    ({"window": 0}, "window"), ({"tol": -1.0}, "tol"), ({"rtol": float("nan")}, "rtol"),
    ({"tol": 0.1, "rtol": 0.1}, "at most one"),
])
def test_bad_arguments(kwargs, word):
    with pytest.raises(ValueError, match=word):
        convergence(np.ones(10), **kwargs)
    with pytest.raises(ValueError, match="one-dimensional"):
        convergence(np.ones((3, 3)))


def test_a_window_that_is_not_an_integer_is_a_type_error():
    with pytest.raises(TypeError, match="window"):
        convergence(np.ones(10), window=2.5)
