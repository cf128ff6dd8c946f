"""The residuals, the continuous reach, and the least-squares fit (walkfit.fitting._least_squares)."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.fitting import PENALTY, REACH_WEIGHT, WalkObjective, anneal, fit_least_squares, hill_climb
from walkfit.mocap import random_hidden_vector, synthetic_reference
from walkfit.walk import generate_positions


@pytest.fixture(scope="module")
def ref():
    return synthetic_reference(seed=5, sway=4.0)   # sway: no exact fit


@pytest.fixture()
def f(ref):
    return WalkObjective(ref)


def _mixed_vectors(f, n=200, seed=0):
    """Vectors in the box around the defaults, many of them unreachable."""
    rng = np.random.default_rng(seed)
    X = f.default_vector() + rng.uniform(-3.0, 3.0, (n, f.n_dims)) * f.steps
    return np.clip(X, f.lower, f.upper)


def _edge_crossing(f, inside, outside, iterations=60):
    """A segment's last reachable and first unreachable point, by bisection (t in [0, 1])."""
    lo, hi = 0.0, 1.0
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if f.reach_excess(inside + mid * (outside - inside)) == 0.0:
            lo = mid
        else:
            hi = mid
    return inside + lo * (outside - inside), inside + hi * (outside - inside)


def _unreachable_target():
    """A target walk made by an unreachable vector: every search is drawn beyond the edge."""
    base = synthetic_reference(seed=2)
    hidden = base.hidden_vector.copy()
    hidden[0] *= 1.35                                   # a step too long for the legs
    _, bad = generate_positions(hidden, base.phase_frames, base.skeleton)
    assert bool(bad)
    return synthetic_reference(hidden=hidden, phase_frames=base.phase_frames)


# -- residuals -----------------------------------------------------------------------------

def test_sum_of_squared_residuals_is_the_objective(f):
    X = _mixed_vectors(f)
    R = f.residuals(X)
    assert R.shape == (len(X), f.n_residuals)
    values, excess = f.evaluate_reach(X)
    assert (excess > 0).sum() > 20 and (excess == 0).sum() > 20       # both kinds are tested
    np.testing.assert_allclose(np.sum(R ** 2, axis=1), values, rtol=1e-12)
    cliff = WalkObjective(f.reference, reach="penalty")
    reachable = excess == 0
    np.testing.assert_allclose(np.sum(R[reachable] ** 2, axis=1), cliff(X[reachable]), rtol=1e-12)


def test_batched_residuals_equal_single_ones_bit_for_bit(f):
    X = _mixed_vectors(f, n=131)        # two generator chunks
    R, values, excess = f.residuals(X, with_values=True)
    for k in (0, 7, 128, 130):
        r, value, e = f.residuals(X[k], with_values=True)
        assert np.array_equal(r, R[k]) and value == values[k] and e == excess[k]
    assert np.array_equal(values, f(X))       # the objective's own bits


def test_residuals_count_evaluations_and_refuse_vectors_outside_the_box(f):
    X = _mixed_vectors(f, n=5)
    f.nfev = 0
    f.residuals(X)
    f.residuals(X[0])
    assert f.nfev == 6
    y = f.default_vector()
    y[2] = f.upper[2] + 1.0
    with pytest.raises(ValueError, match="outside Table 1's attribute box"):
        f.residuals(y)


def test_reach_excess_is_zero_exactly_where_the_generator_flags_nothing(f):
    X = _mixed_vectors(f, n=300, seed=3)
    _, flagged = generate_positions(X, f.phase_frames, f.skeleton, frames=f.frames)
    excess = f.reach_excess(X)
    assert np.array_equal(excess > 0, flagged)
    assert np.all(excess >= 0)


def test_reach_excess_includes_the_key_frame_checks_between_samples(f):
    # sampled only at frame 0, most clamping happens elsewhere: the key frames still see it
    sparse = WalkObjective(f.reference, sampling_period=1000)
    X = _mixed_vectors(f, n=300, seed=4)
    _, flagged_sampled = generate_positions(X, f.phase_frames, f.skeleton, frames=sparse.frames)
    excess = sparse.reach_excess(X)
    assert np.array_equal(excess > 0, flagged_sampled)
    assert (excess > 0).sum() > 0.3 * len(X)


# -- the reach, continuous ------------------------------------------------------------------

def test_continuous_objective_is_continuous_at_the_edge_of_reach_and_the_cliff_is_not(f):
    inside = f.default_vector()
    cliff = WalkObjective(f.reference, reach="penalty")
    X = _mixed_vectors(f, n=40, seed=5)
    outsides = X[f.reach_excess(X) > 0][:6]
    assert len(outsides) == 6
    jumps = []
    for outside in outsides:
        a, b = _edge_crossing(f, inside, outside)
        assert f.reach_excess(a) == 0 and f.reach_excess(b) > 0
        assert np.abs(b - a).max() < 1e-12
        assert abs(f(b) - f(a)) < 1e-9
        jumps.append(cliff(b) - cliff(a))
    assert min(jumps) > PENALTY / 2


def test_continuous_objective_grows_with_the_clamped_length(f):
    x = f.default_vector()
    values, excesses = [], []
    for step in np.linspace(1.2, 1.6, 5) * f.leg_length:
        y = x.copy()
        y[0] = step
        values.append(f(y))
        excesses.append(f.reach_excess(y))
    assert np.all(np.diff(excesses) > 0) and np.all(np.diff(values) > 0)
    assert values[-1] > REACH_WEIGHT * excesses[-1] ** 2


# -- the fitter ------------------------------------------------------------------------------

def _influential(f, h, threshold=1e-5):
    out = np.empty(f.n_dims, dtype=bool)
    for d in range(f.n_dims):
        cand = np.repeat(h[None], 2, axis=0)
        cand[0, d] -= f.steps[d]
        cand[1, d] += f.steps[d]
        out[d] = f(np.clip(cand, f.lower, f.upper)).min() - f(h) >= threshold
    return out


def test_least_squares_recovers_the_hidden_vector_of_ten_of_ten_synthetic_targets():
    recovered = []
    for seed in range(10):
        ref = synthetic_reference(seed=seed)
        f = WalkObjective(ref)
        h = ref.hidden_vector
        r = fit_least_squares(f, f.default_vector(), max_nfev=500, seed=seed)
        error = np.abs(r.x - h) / f.steps
        recovered.append(r.fun < 1e-8 and error[_influential(f, h)].max() < 1e-3 and r.success)
    assert all(recovered), recovered


def test_least_squares_stays_in_the_box_and_counts_every_evaluation(ref):
    seen = []

    class Recording(WalkObjective):
        def residuals(self, x, with_values=False):
            seen.append(np.atleast_2d(np.array(x, dtype=float)))
            return super().residuals(x, with_values)

    f = Recording(ref)
    near_edge = f.default_vector()
    near_edge[0] = f.upper[0] - 1e-7                   # the stencil must step backwards here
    near_edge[5] = f.lower[5]
    r = fit_least_squares(f, near_edge, max_nfev=300, seed=1)
    X = np.concatenate(seen)
    assert np.all((X >= f.lower) & (X <= f.upper))
    assert r.nfev == f.nfev == len(X) <= 300
    assert np.all((r.x_history >= f.lower) & (r.x_history <= f.upper))
    assert len(r.trace) == r.nit and r.trace["best"].is_monotonic_decreasing


def test_least_squares_reruns_are_identical(ref):
    runs = [fit_least_squares(WalkObjective(ref), WalkObjective(ref).default_vector(),
                              max_nfev=400, seed=3) for _ in range(2)]
    assert np.array_equal(runs[0].x, runs[1].x) and runs[0].fun == runs[1].fun
    assert runs[0].trace.equals(runs[1].trace)


def test_least_squares_callback_sees_every_iteration_and_can_stop(ref):
    f = WalkObjective(ref)
    infos = []
    r = fit_least_squares(f, f.default_vector(), max_nfev=400,
                          callback=lambda info: infos.append(info) or len(infos) == 5)
    assert len(infos) == 5 == r.nit and not r.success
    assert "stopped by the callback" in r.message
    assert [i.iteration for i in infos] == list(range(5))
    assert infos[-1].best_fun == r.fun


def test_least_squares_rejects_bad_settings(f):
    x0 = f.default_vector()
    with pytest.raises(ValueError, match="max_nfev"):
        fit_least_squares(f, x0, max_nfev=1)
    with pytest.raises(ValueError, match="reach_weights"):
        fit_least_squares(f, x0, reach_weights=[1.0, -1.0])
    with pytest.raises(ValueError, match="inside the objective's box"):
        fit_least_squares(f, x0 + 100.0)
    with pytest.raises(TypeError, match="callback"):
        fit_least_squares(f, x0, callback=3)


# -- no unreachable result, from any search -------------------------------------------------

class _Recording(WalkObjective):
    """The walk objective, keeping every vector it evaluates (for the searches' records)."""

    def __init__(self, reference):
        super().__init__(reference)
        self.seen = []

    def evaluate_reach(self, x):
        self.seen.append(np.atleast_2d(np.array(x, dtype=float)))
        return super().evaluate_reach(x)

    def residuals(self, x, with_values=False):
        self.seen.append(np.atleast_2d(np.array(x, dtype=float)))
        return super().residuals(x, with_values)


@pytest.mark.parametrize("search", ["least_squares", "anneal", "anneal_no_local", "hill_climb"])
def test_no_search_returns_an_unreachable_walk(search):
    f = _Recording(_unreachable_target())
    x0 = f.default_vector()
    if search == "least_squares":
        r = fit_least_squares(f, x0, max_nfev=600, seed=0)
    elif search == "hill_climb":
        r = hill_climb(f, x0, sweeps=20)
    else:
        r = anneal(f, x0, iterations=1500, seed=0, local_search=search == "anneal")
    tried = np.concatenate(f.seen)
    tried = tried[((tried >= f.lower) & (tried <= f.upper)).all(axis=1)]
    values, excess = WalkObjective(f.reference).evaluate_reach(tried)
    # the search evaluated walks beyond the edge (the least-squares fit and the annealing after
    # local search even some that the continuous objective rates lower than every reachable one) ...
    reachable = excess == 0
    assert (~reachable).sum() > 10
    if search in ("least_squares", "anneal"):
        assert values[~reachable].min() < values[reachable].min()
    # ... and reports a reachable walk, the best reachable one it evaluated
    assert f.reach_excess(r.x) == 0 and r.success
    assert r.fun == f(r.x) == values[reachable].min() > 0


def test_random_reachable_vectors_are_reachable_under_the_excess_too(ref):
    f = WalkObjective(ref)
    for seed in range(5):
        h = random_hidden_vector(ref.skeleton, ref.phase_frames, seed=seed)
        assert f.reach_excess(h) == 0
