"""Cooling schedules: end points, monotonicity, the paper's formulas, our tanh."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from walkfit.fitting import SCHEDULES, temperature_schedule


@settings(max_examples=60, deadline=None)
@given(name=st.sampled_from(SCHEDULES), t0=st.floats(1e-3, 1e5), n=st.integers(2, 3000))
def test_end_points_and_monotone(name, t0, n):
    t = temperature_schedule(name, t0, n)
    assert t.shape == (n,)
    assert t[0] == t0
    assert t[-1] == 0.0
    assert np.all(np.diff(t) <= 0.0)
    assert np.all(t[:-1] > 0.0)  # the run does not stop (T <= 0) before its last iteration


@pytest.mark.parametrize("t0,n", [(400.0, 1000), (1.0, 17), (2500.0, 835)])
def test_paper_formulas(t0, n):
    i = np.arange(n)
    expected = {
        "linear": t0 - i * t0 / (n - 1),  # eq. (3)
        "cos": 0.5 * t0 * (1 + np.cos(i * np.pi / (n - 1))),  # eq. (4)
        "power": (t0 + 0.1) * (0.1 / (t0 + 0.1)) ** (i / (n - 1)) - 0.1,  # eq. (5)
    }
    for name, want in expected.items():
        got = temperature_schedule(name, t0, n)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * t0, err_msg=name)


def test_tanh_is_a_symmetric_sigmoid():
    t0, n = 400.0, 1001
    t = temperature_schedule("tanh", t0, n)
    np.testing.assert_allclose(t + t[::-1], t0, rtol=0, atol=1e-9)  # point symmetry about the middle
    assert t[n // 2] == pytest.approx(t0 / 2)
    slope = -np.diff(t)
    # fastest fall in the middle, flat at both ends: sigmoid-shaped, unlike linear or cos
    assert np.argmax(slope) in (n // 2 - 1, n // 2)
    assert slope[0] < 0.1 * slope.max() and slope[-1] < 0.1 * slope.max()
    assert np.all(np.diff(slope[: n // 2]) >= -1e-12)


def test_power_falls_fastest_early():
    lin, pw = temperature_schedule("linear", 400.0, 101), temperature_schedule("power", 400.0, 101)
    assert np.all(pw[1:-1] < lin[1:-1])


def test_single_iteration_is_greedy():
    for name in SCHEDULES:
        np.testing.assert_array_equal(temperature_schedule(name, 400.0, 1), [0.0])


@pytest.mark.parametrize("kwargs,word", [
    ({"name": "exp", "t0": 1.0, "n": 10}, "schedule"),
    ({"name": "cos", "t0": 0.0, "n": 10}, "t0"),
    ({"name": "cos", "t0": float("nan"), "n": 10}, "t0"),
    ({"name": "cos", "t0": 1.0, "n": 0}, "n"),
])
def test_bad_values_are_value_errors_naming_the_parameter(kwargs, word):
    with pytest.raises(ValueError, match=word):
        temperature_schedule(**kwargs)


@pytest.mark.parametrize("kwargs,word", [
    ({"name": "cos", "t0": 1.0, "n": 2.5}, "n"),
    ({"name": "cos", "t0": "hot", "n": 10}, "t0"),
])
def test_wrong_types_are_type_errors_naming_the_parameter(kwargs, word):
    with pytest.raises(TypeError, match=word):
        temperature_schedule(**kwargs)
