"""Peers: every optimiser gets the same budget and the counts are the objective's own."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.experiments import peers
from walkfit.experiments.peers import BudgetedObjective, available_peers, run_peer

D = 14
LOWER = np.full(D, -5.0)
UPPER = np.full(D, 5.0)
X0 = np.full(D, 3.3)


class Rastrigin:
    """A multimodal toy objective with the WalkObjective interface: (14,) or (B, 14), nfev."""

    def __init__(self):
        self.nfev = 0
        self.calls = 0          # calls, independent of nfev, to cross-check the counter
        self.rows_seen = 0

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        assert x.shape[-1] == D, x.shape
        self.calls += 1
        rows = 1 if x.ndim == 1 else x.shape[0]
        self.rows_seen += rows
        self.nfev += rows
        v = 10 * D + np.sum(x ** 2 - 10 * np.cos(2 * np.pi * x), axis=-1)
        return float(v) if x.ndim == 1 else v


ALL_PEERS = list(available_peers())


@pytest.mark.parametrize("name", ALL_PEERS)
def test_every_peer_uses_exactly_the_budget_counted_by_the_objective(name):
    budget = 300
    f = Rastrigin()
    r = run_peer(name, f, X0, LOWER, UPPER, budget=budget, seed=3)
    # the count is the objective's own (rows evaluated), and the hard budget holds
    assert r.nfev == f.nfev == f.rows_seen
    assert r.budget == budget
    assert r.nfev <= budget
    # on Rastrigin in 14-D no peer converges within 300 evaluations: each must spend it all
    # (for scipy's own limits that is only guaranteed by the wrapper)
    assert r.nfev == budget, (name, r.nfev, r.message)
    # the reported value is the best point evaluated, and it is the objective's value there
    assert r.fun == pytest.approx(f(r.x))
    assert r.fun <= Rastrigin()(X0)
    assert np.all(r.x >= LOWER) and np.all(r.x <= UPPER)


@pytest.mark.parametrize("name", ALL_PEERS)
def test_peers_are_reproducible_from_their_seed(name):
    a = run_peer(name, Rastrigin(), X0, LOWER, UPPER, budget=150, seed=11)
    b = run_peer(name, Rastrigin(), X0, LOWER, UPPER, budget=150, seed=11)
    assert a.fun == b.fun and np.array_equal(a.x, b.x) and a.seed == b.seed


def test_differential_evolution_passes_transposed_batches():
    f = Rastrigin()
    run_peer("differential_evolution", f, X0, LOWER, UPPER, budget=400, seed=0)
    # vectorised: far fewer calls than evaluations (one call per population)
    assert f.calls < f.nfev / 10


def test_budget_wrapper_cuts_a_batch_at_the_budget():
    f = Rastrigin()
    wrapped = BudgetedObjective(f, budget=5)
    wrapped(np.zeros((3, D)))
    assert wrapped.remaining == 2
    with pytest.raises(peers._BudgetExhausted):
        wrapped(np.ones((4, D)))
    assert f.nfev == 5 and wrapped.used == 5
    with pytest.raises(peers._BudgetExhausted):
        wrapped(np.zeros(D))
    assert f.nfev == 5
    # the best seen is the zero vector (Rastrigin's minimum, value 0)
    assert wrapped.best_f == 0.0


def test_budget_wrapper_maps_the_unit_box():
    f = Rastrigin()
    wrapped = BudgetedObjective(f, budget=10, lower=LOWER, upper=UPPER)
    assert wrapped(np.full(D, 0.5)) == pytest.approx(0.0)
    np.testing.assert_allclose(wrapped.best_x, np.zeros(D))


@pytest.mark.parametrize("bad", [0, -3])
def test_bad_budget_is_rejected(bad):
    with pytest.raises(ValueError, match="budget"):
        run_peer("powell", Rastrigin(), X0, LOWER, UPPER, budget=bad, seed=0)


@pytest.mark.parametrize("bad", [2.5, True])
def test_budget_of_the_wrong_type_is_a_type_error(bad):
    with pytest.raises(TypeError, match="budget"):
        run_peer("powell", Rastrigin(), X0, LOWER, UPPER, budget=bad, seed=0)


def test_unknown_peer_and_bad_box_are_rejected():
    with pytest.raises(ValueError, match="name = 'bfgs' is not one of"):
        run_peer("bfgs", Rastrigin(), X0, LOWER, UPPER, budget=10)
    with pytest.raises(ValueError, match="inside"):
        run_peer("powell", Rastrigin(), np.full(D, 9.0), LOWER, UPPER, budget=10)


def test_walkfit_and_scipy_peers_are_all_there():
    assert {"walkfit_sa", "walkfit_sa_ls", "dual_annealing", "dual_annealing_nols", "nelder_mead",
            "powell", "differential_evolution"} <= set(ALL_PEERS)


def test_cma_is_optional():
    has_cma = peers._cma_module() is not None
    assert ("cma_es" in available_peers()) == has_cma


@pytest.mark.parametrize("kwargs, match", [
    ({"budget": 0}, "budget"), ({"seeds": 0}, "seeds"), ({"seed": -1}, "seed"),
    ({"jobs": 0}, "jobs"), ({"optimisers": ["bfgs"]}, "optimisers"),
])
def test_compare_peers_rejects_bad_arguments_before_loading(kwargs, match):
    from walkfit.experiments.peers import compare_peers

    with pytest.raises(ValueError, match=match):
        compare_peers(["no_such_clip"], **kwargs)
