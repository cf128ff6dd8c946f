"""Hill climbing (Fig. 2) on toy objectives."""
from __future__ import annotations

import numpy as np
import pytest

from test_annealing import Counted  # the counting toy objective
from walkfit.fitting import hill_climb


def test_separable_quadratic_reaches_the_grid_optimum():
    target = np.array([0.73, -1.21, 2.05])
    steps = np.array([0.1, 0.2, 0.05])
    f = Counted(lambda X: np.sum(((X - target) / [1.0, 2.0, 0.5]) ** 2, axis=1))
    r = hill_climb(f, np.zeros(3), steps=steps, max_steps_per_attribute=100)
    assert np.all(np.abs(r.x - target) <= steps / 2 + 1e-12)
    assert r.nfev == f.nfev == 1 + 2 * r.nit
    assert r.fun == pytest.approx(f(r.x))
    assert r.nit == len(r.trace) == r.x_history.shape[0] == r.n_local
    assert np.all(np.diff(r.trace["current"]) <= 0)  # never worse
    assert set(r.trace["phase"]) == {"local"}
    np.testing.assert_array_equal(r.x_history[-1], r.x)


def test_plateau_is_capped():
    # attribute 1 does not matter: every test ties, so it moves until the cap
    f = Counted(lambda X: (X[:, 0] - 1.0) ** 2)
    r = hill_climb(f, [0.0, 0.0], steps=[0.5, 0.5], max_steps_per_attribute=7)
    on_dim1 = r.trace[r.trace["dimension"] == 1]
    assert len(on_dim1) == 7 and on_dim1["accepted"].all()
    assert r.x[0] == 1.0
    assert abs(r.x[1]) == pytest.approx(3.5)


def test_budget_and_callback_stop():
    f = Counted(lambda X: np.sum(X ** 2, axis=1))
    r = hill_climb(f, [5.0, 5.0], steps=[0.1, 0.1], max_iterations=13)
    assert r.nit == 13 and "budget" in r.message
    seen = []
    r = hill_climb(f, [5.0, 5.0], steps=[0.1, 0.1],
                   callback=lambda info: seen.append(info.iteration) or info.iteration == 4)
    assert r.nit == 5 and seen == [0, 1, 2, 3, 4] and "callback" in r.message


def test_deterministic():
    f = Counted(lambda X: np.sum(np.cos(3 * X) + X ** 2, axis=1))
    a = hill_climb(f, [1.3, -0.7], steps=[0.05, 0.05])
    b = hill_climb(f, [1.3, -0.7], steps=[0.05, 0.05])
    np.testing.assert_array_equal(a.x_history, b.x_history)


@pytest.mark.parametrize("kwargs,word", [
    ({"x0": [np.nan, 0.0]}, "x0"), ({"x0": [[0.0]]}, "x0"),
    ({"steps": [0.1]}, "steps"), ({"steps": [0.1, -1.0]}, "steps"),
    ({"max_steps_per_attribute": 0}, "max_steps_per_attribute"),
    ({"max_iterations": -1}, "max_iterations"),
])
def test_bad_arguments(kwargs, word):
    args = {"x0": [0.0, 0.0], "steps": [0.1, 0.1]} | kwargs
    with pytest.raises(ValueError, match=word):
        hill_climb(lambda X: np.sum(X, axis=1), args.pop("x0"), **args)


def test_the_climb_record_carries_its_counts_and_why_it_ended():
    from walkfit.fitting._hill_climbing import ClimbRecord, ClimbSettings, climb

    f = Counted(lambda X: np.sum((X - 1.0) ** 2, axis=1))
    settings = ClimbSettings(steps=(0.25, 0.5), max_steps_per_attribute=2, max_iterations=100,
                             sweeps=10)
    x0 = np.zeros(2)
    record = climb(f, x0, float(f(x0)), settings)
    assert isinstance(record, ClimbRecord) and record.settings == settings
    assert record.nfev == 2 * record.nit == f.nfev - 1
    np.testing.assert_array_equal(record.x, [1.0, 1.0])
    assert "improved nothing" in record.message and not record.stopped
    np.testing.assert_array_equal(record.x_history[-1], record.x)
    assert record.moves.shape == (record.nit, 2)
    capped = climb(f, x0, float(f(x0)), ClimbSettings((0.25, 0.5), 2, 3, 10))
    assert capped.nit == 3 and "budget of 3" in capped.message
    one_pass = climb(f, x0, float(f(x0)), ClimbSettings((0.25, 0.5), 1, 100, 1))
    assert one_pass.nit == 2 and "finished its 1 pass" in one_pass.message
    np.testing.assert_array_equal(one_pass.moves, [[0.25, 0.0], [0.0, 0.5]])


def test_hill_climb_wrong_types_are_type_errors():
    with pytest.raises(TypeError, match="max_iterations"):
        hill_climb(lambda X: np.sum(X, axis=1), [0.0], steps=[0.1], max_iterations=2.5)
    with pytest.raises(TypeError, match="callback"):
        hill_climb(lambda X: np.sum(X, axis=1), [0.0], steps=[0.1], callback="print")
