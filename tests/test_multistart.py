"""fit_least_squares_multistart: the best of per-start least-squares fits, its starts and seeds."""
import numpy as np
import pytest

from walkfit.errors import InputError, InputTypeError
from walkfit.fitting import MultiStartResult, WalkObjective, fit_least_squares, fit_least_squares_multistart
from walkfit.mocap import random_hidden_vector, synthetic_reference
from walkfit.walk import ModelSpec

BUDGET = 120


@pytest.fixture(scope="module")
def reference():
    return synthetic_reference(seed=3)


@pytest.fixture(scope="module")
def objective(reference):
    return WalkObjective(reference)


def test_it_is_the_best_of_the_per_start_fits_with_the_same_starts_and_seeds(objective):
    result = fit_least_squares_multistart(objective, objective.default_vector(), starts=4, seed=7,
                                          max_nfev=BUDGET)
    assert isinstance(result, MultiStartResult) and len(result.runs) == len(result.seeds) == 4
    alone = [fit_least_squares(objective, run.x0, max_nfev=BUDGET, seed=s)
             for run, s in zip(result.runs, result.seeds)]
    funs = [r.fun for r in alone]
    assert [r.fun for r in result.runs] == funs
    assert result.best_start == int(np.argmin(funs))
    assert result.fun == min(funs)
    np.testing.assert_array_equal(result.x, alone[result.best_start].x)
    np.testing.assert_array_equal(result.x0, alone[result.best_start].x0)
    assert result.nfev == sum(r.nfev for r in alone)
    assert len(set(result.seeds)) == 4


def test_the_given_starts_come_first_then_random_draws_of_the_seed(objective, reference):
    given = np.array([objective.default_vector(), objective.default_vector() + 0.01 * objective.steps])
    result = fit_least_squares_multistart(objective, given, starts=4, seed=11, max_nfev=BUDGET)
    starts = np.array([run.x0 for run in result.runs])
    np.testing.assert_array_equal(starts[:2], given)
    rng = np.random.default_rng(11)
    drawn = [random_hidden_vector(reference.skeleton, reference.phase_frames, spread=4.0, seed=rng)
             for _ in range(2)]
    np.testing.assert_array_equal(starts[2:], drawn)


def test_the_same_seed_gives_the_same_fit_and_another_seed_other_starts(objective):
    x0 = objective.default_vector()
    one = fit_least_squares_multistart(objective, x0, starts=3, seed=5, max_nfev=BUDGET)
    two = fit_least_squares_multistart(objective, x0, starts=3, seed=5, max_nfev=BUDGET)
    other = fit_least_squares_multistart(objective, x0, starts=3, seed=6, max_nfev=BUDGET)
    assert one.seeds == two.seeds and one.fun == two.fun
    for a, b in zip(one.runs, two.runs):
        np.testing.assert_array_equal(a.x, b.x)
        np.testing.assert_array_equal(a.x0, b.x0)
    assert one.seeds != other.seeds
    assert not np.array_equal(one.runs[1].x0, other.runs[1].x0)


def test_random_starts_of_an_extended_model_lie_near_the_neutral_components(reference):
    model = ModelSpec(["arm_lag", "elbow_flexion"])
    f = WalkObjective(reference, model=model)
    result = fit_least_squares_multistart(f, f.default_vector(), starts=5, seed=2, spread=1.5,
                                          max_nfev=BUDGET)
    neutral = np.array([c.neutral for c in model.components])
    for run in result.runs[1:]:
        assert np.all(run.x0 >= f.lower) and np.all(run.x0 <= f.upper)
        assert np.all(np.abs(run.x0[14:] - neutral) <= 1.5 * f.steps[14:] + 1e-12)
        assert np.any(run.x0[14:] != neutral)


def test_bad_starts_and_options_are_refused_by_name(objective):
    x0 = objective.default_vector()
    with pytest.raises(InputError, match="starts"):
        fit_least_squares_multistart(objective, np.array([x0, x0]), starts=1, seed=0)
    with pytest.raises(InputTypeError, match="unknown option 'max_evaluations'"):
        fit_least_squares_multistart(objective, x0, starts=2, seed=0, max_evaluations=100)
    with pytest.raises(InputError, match=r"x0\[1\]"):
        fit_least_squares_multistart(objective, np.array([x0, x0 + 1e6]), seed=0)
    with pytest.raises(InputError, match="spread"):
        fit_least_squares_multistart(objective, x0, starts=2, spread=-1.0, seed=0)
