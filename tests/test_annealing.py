"""Simulated annealing (Fig. 3) on toy objectives: acceptance rule, budget, seeds, chains."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.errors import InputError, InputTypeError
from walkfit.fitting import SCHEDULES, anneal, anneal_chains


class Counted:
    """A toy objective (B, D) -> (B,) that counts the rows it evaluates."""

    def __init__(self, func):
        self.func = func
        self.nfev = 0

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        single = x.ndim == 1
        xb = np.atleast_2d(x)
        self.nfev += xb.shape[0]
        out = self.func(xb)
        return float(out[0]) if single else out


def bumpy(X):
    """A multimodal toy landscape with its global minimum near the origin."""
    return np.sum(X ** 2 + 0.3 * (1 - np.cos(6 * X)), axis=1)


def test_uphill_acceptance_matches_exp_rule():
    # f(x) = x: dE is the step itself, uniform in [-1, 1]; T falls linearly from 1 to 0.
    f = Counted(lambda X: X[:, 0].copy())
    c = 1.5
    runs = anneal_chains(f, [0.0], seeds=range(8), schedule="linear", t0=1.0, c=c,
                         iterations=2500, local_search=False, steps=[1.0])
    tr = np.concatenate([r.trace[["delta", "temperature", "accepted"]].to_numpy(float)
                         for r in runs])
    de, temp, acc = tr[:, 0], tr[:, 1], tr[:, 2].astype(bool)
    assert acc[de < 0].all()  # downhill: always
    assert not acc[(temp == 0) & (de >= 0)].any()  # T = 0: only downhill
    up = (de > 0) & (temp > 0)
    p = np.exp(-c * de[up] / temp[up])
    a = acc[up]
    assert up.sum() > 8000
    # overall and per probability band: |accepted - expected| within 4 standard deviations
    for lo, hi in [(0, 1.01), (0, 0.2), (0.2, 0.4), (0.4, 0.6), (0.6, 0.8), (0.8, 1.01)]:
        band = (p >= lo) & (p < hi)
        expected, sd = p[band].sum(), np.sqrt(np.sum(p[band] * (1 - p[band])))
        assert band.sum() > 500
        assert abs(a[band].sum() - expected) <= 4 * sd + 1, (lo, hi)


@pytest.mark.parametrize("local_search", [True, False])
def test_budget_trace_and_nfev(local_search):
    f = Counted(bumpy)
    r = anneal(f, [2.0, -1.5, 1.0], t0=1.0, c=5.0, iterations=400, local_search=local_search,
               steps=[0.2, 0.2, 0.2], seed=3)
    assert r.nit == 400 == len(r.trace) == r.x_history.shape[0]
    assert r.nfev == f.nfev == 1 + 2 * r.n_local + (400 - r.n_local)
    assert (r.n_local > 0) == local_search and r.n_local <= 200
    assert list(r.trace["phase"]) == ["local"] * r.n_local + ["sa"] * (400 - r.n_local)
    sa = r.trace[r.trace["phase"] == "sa"]
    assert sa["temperature"].iloc[0] == 1.0 and sa["temperature"].iloc[-1] == 0.0
    assert np.all(np.diff(r.trace["best"]) <= 0)
    assert r.fun == r.trace["best"].min() == pytest.approx(bumpy(r.x[None])[0])
    np.testing.assert_allclose(bumpy(r.x_history), r.trace["current"], rtol=1e-12)
    assert r.fun < r.fun0 and r.success and "temperature reached 0" in r.message


def test_local_search_then_anneal_reaches_the_global_basin():
    f = Counted(bumpy)
    r = anneal(f, [2.0, -1.5, 1.0], t0=1.0, c=5.0, iterations=2000, steps=[0.2, 0.2, 0.2],
               seed=0)
    assert np.all(np.abs(r.x) < 0.15)


def test_same_seed_identical_different_seeds_differ():
    f = Counted(bumpy)
    kw = dict(t0=1.0, c=5.0, iterations=300, steps=[0.2, 0.2])
    a = anneal(f, [1.0, 1.0], seed=42, **kw)
    b = anneal(f, [1.0, 1.0], seed=42, **kw)
    c = anneal(f, [1.0, 1.0], seed=43, **kw)
    np.testing.assert_array_equal(a.x_history, b.x_history)
    assert a.trace.equals(b.trace) and a.fun == b.fun
    assert not np.array_equal(a.x_history, c.x_history)
    g = np.random.default_rng(42)  # a Generator is accepted as the seed
    np.testing.assert_array_equal(anneal(f, [1.0, 1.0], seed=g, **kw).x_history, a.x_history)


@pytest.mark.parametrize("schedule", SCHEDULES)
def test_chains_equal_single_runs_exactly(schedule):
    f = Counted(bumpy)
    kw = dict(schedule=schedule, t0=1.0, c=5.0, iterations=250, steps=[0.2, 0.3])
    starts = np.array([[1.0, 1.0], [2.0, -1.0], [0.1, 0.0]])  # different local-search lengths
    seeds = [7, 8, 9]
    chains = anneal_chains(f, starts, seeds=seeds, **kw)
    for k, r in enumerate(chains):
        s = anneal(f, starts[k], seed=seeds[k], **kw)
        np.testing.assert_array_equal(r.x_history, s.x_history)
        assert r.trace.equals(s.trace)
        assert (r.x == s.x).all() and r.fun == s.fun and r.nfev == s.nfev and r.nit == s.nit
    assert len({r.n_local for r in chains}) > 1


def test_chains_count_every_evaluation():
    f = Counted(bumpy)
    runs = anneal_chains(f, [1.0, 1.0], seeds=[1, 2, 3, 4], t0=1.0, c=5.0, iterations=200,
                         steps=[0.2, 0.2])
    assert sum(r.nfev for r in runs) == f.nfev


def test_callback_stops_and_sees_every_iteration():
    f = Counted(bumpy)
    seen = []

    def cb(info):
        seen.append((info.iteration, info.phase, info.fun))
        return info.iteration == 150

    r = anneal(f, [1.0, 1.0], t0=1.0, c=5.0, iterations=300, steps=[0.2, 0.2], seed=0,
               callback=cb)
    assert r.nit == 151 and "callback" in r.message and "150" in r.message
    assert [s[0] for s in seen] == list(range(151))
    np.testing.assert_array_equal([s[2] for s in seen], r.trace["current"])
    assert r.nfev == f.nfev


def test_penalised_candidates_never_win():
    # out of the box [-1, 1]^2 the toy objective returns a penalty that grows with distance,
    # and the unconstrained minimum (2, 2) lies outside: the best must stay inside.
    big = 1e6

    def boxed(X):
        out = np.maximum(np.abs(X) - 1.0, 0.0).sum(axis=1)
        return np.where(out > 0, big * (1 + out), np.sum((X - 2.0) ** 2, axis=1))

    f = Counted(boxed)
    f.penalty = big
    runs = anneal_chains(f, [0.0, 0.0], seeds=range(4), t0=1.0, c=5.0, iterations=500,
                         steps=[0.5, 0.5])
    for r in runs:
        assert np.all(np.abs(r.x) <= 1.0) and r.fun < big and r.success
        assert np.all(np.abs(r.x_history) <= 1.0)


@pytest.mark.parametrize("kwargs,word", [
    ({"schedule": "exp"}, "schedule"), ({"t0": -1.0}, "t0"), ({"c": 0.0}, "c"),
    ({"iterations": 0}, "iterations"), ({"local_search_max_iterations": 100}, "local_search"),
    ({"steps": [0.1]}, "steps"),
])
def test_bad_values_are_value_errors_naming_the_parameter(kwargs, word):
    args = {"iterations": 100, "steps": [0.1, 0.1]} | kwargs
    with pytest.raises(InputError, match=word):
        anneal(bumpy, [0.0, 0.0], **args)
    with pytest.raises(ValueError, match="seeds"):
        anneal_chains(bumpy, [0.0, 0.0], seeds=[], steps=[0.1, 0.1])
    with pytest.raises(ValueError, match="x0"):
        anneal_chains(bumpy, np.zeros((3, 2)), seeds=[1, 2], steps=[0.1, 0.1])


@pytest.mark.parametrize("kwargs,word", [
    ({"local_search": "yes"}, "local_search"), ({"callback": 3}, "callback"),
    ({"iterations": 10.0}, "iterations"), ({"seed": 1.5}, "seed"),
])
def test_wrong_types_are_type_errors_naming_the_parameter(kwargs, word):
    args = {"iterations": 100, "steps": [0.1, 0.1]} | kwargs
    with pytest.raises(InputTypeError, match=word):
        anneal(bumpy, [0.0, 0.0], **args)
    with pytest.raises(TypeError, match="seeds"):
        anneal_chains(bumpy, [0.0, 0.0], seeds=3, steps=[0.1, 0.1])


def test_replay_and_convergence_helpers():
    f = Counted(bumpy)
    r = anneal(f, [1.5, -1.0], t0=1.0, c=5.0, iterations=600, steps=[0.2, 0.2], seed=5)
    np.testing.assert_array_equal(r.x_at(-1), [1.5, -1.0])
    np.testing.assert_array_equal(r.x_at(r.nit - 1), r.x_history[-1])
    with pytest.raises(ValueError, match="iteration"):
        r.x_at(r.nit)
    conv = r.convergence(window=100)
    if conv.converged:
        k = conv.iteration
        cur = r.trace["current"].to_numpy()
        assert np.all(np.abs(cur[k:k + 100] - cur[k]) <= 0.002 * abs(cur[k]))


def test_local_search_cap_and_sweeps():
    f = Counted(lambda X: np.sum((X - 3.0) ** 2, axis=1))
    r = anneal(f, [0.0, 0.0], t0=1.0, c=5.0, iterations=100, steps=[0.1, 0.1], seed=0,
               local_search_max_iterations=30)
    assert r.n_local == 30 and r.nit == 100
    one = anneal(f, [0.0, 0.0], t0=1.0, c=5.0, iterations=400, steps=[0.5, 0.5], seed=0,
                 local_search_sweeps=1, max_steps_per_attribute=3)
    many = anneal(f, [0.0, 0.0], t0=1.0, c=5.0, iterations=400, steps=[0.5, 0.5], seed=0,
                  max_steps_per_attribute=3)
    # one pass moves each attribute at most 3 steps; more passes go on while they improve
    assert one.n_local == 6 and many.n_local > one.n_local
    assert many.trace["current"].iloc[many.n_local - 1] < one.trace["current"].iloc[5]


@pytest.mark.parametrize("neighbour", ["mixed", "one-attribute"])
def test_result_records_each_iterations_move_and_uniform_as_drawn(neighbour):
    from walkfit.fitting import draw_moves

    f = Counted(bumpy)
    steps = np.array([0.2, 0.3, 0.1])
    r = anneal(f, [1.5, -1.0, 0.5], t0=1.0, c=5.0, iterations=300, steps=steps, seed=17,
               neighbour=neighbour)
    h, m = r.n_local, r.nit - r.n_local
    assert h > 0 and r.moves.shape == (r.nit, 3)
    dims, moves, uniforms = draw_moves(np.random.default_rng(17), m, steps, neighbour)
    np.testing.assert_array_equal(r.moves[h:], moves)
    np.testing.assert_array_equal(r.trace["uniform"].to_numpy()[h:], uniforms)
    # the recorded uniform decided each SA iteration: dE < -T ln(u) / C
    sa = r.trace.iloc[h:]
    with np.errstate(divide="ignore"):
        threshold = np.where(sa["temperature"] > 0,
                             -sa["temperature"] * np.log(sa["uniform"]) / 5.0, 0.0)
    np.testing.assert_array_equal(sa["accepted"].to_numpy(), sa["delta"].to_numpy() < threshold)
    # local search draws nothing; its move is -+ the neighbour range along the attribute tested
    assert r.trace["uniform"].iloc[:h].isna().all()
    local_dims = r.trace["dimension"].to_numpy()[:h]
    np.testing.assert_array_equal(np.abs(r.moves[np.arange(h), local_dims]), steps[local_dims])
    assert np.count_nonzero(r.moves[:h], axis=1).max() == 1
    # every iteration's candidate is the vector before it plus its move, and its value is the
    # current value before it plus delta
    before = np.vstack([r.x0, r.x_history[:-1]])
    candidates = before + r.moves
    acc = r.trace["accepted"].to_numpy()
    np.testing.assert_array_equal(r.x_history[acc], candidates[acc])
    f_before = np.concatenate([[r.fun0], r.trace["current"].to_numpy()[:-1]])
    np.testing.assert_allclose(bumpy(candidates), f_before + r.trace["delta"], rtol=1e-12)


def test_a_shared_local_search_gives_the_results_of_chains_that_climb_themselves():
    from walkfit.fitting._annealing import local_search

    f = Counted(bumpy)
    kw = dict(t0=1.0, c=5.0, iterations=300, steps=[0.2, 0.2])
    own = anneal_chains(f, [1.7, -1.2], seeds=[3, 4, 5], **kw)
    record = local_search(f, [1.7, -1.2], iterations=300, steps=[0.2, 0.2])
    evaluations = f.nfev
    shared = anneal_chains(f, [1.7, -1.2], seeds=[3, 4, 5], local_search_result=record, **kw)
    assert f.nfev - evaluations == sum(r.nit - r.n_local for r in shared)  # no climb, no start
    assert record.nit == own[0].n_local > 0 and 1 + record.nfev + (300 - record.nit) == own[0].nfev
    for a, b in zip(own, shared):
        assert a.trace.equals(b.trace) and a.nfev == b.nfev and a.fun == b.fun
        np.testing.assert_array_equal(a.x_history, b.x_history)
        np.testing.assert_array_equal(a.moves, b.moves)


@pytest.mark.parametrize("kwargs,match", [
    ({"x0": [1.0, 1.0]}, "another start"),
    ({"max_steps_per_attribute": 3}, "other settings"),
    ({"iterations": 100}, "other settings"),
    ({"local_search": False}, "local_search=True"),
    ({"callback": lambda info: False}, "callback"),
])
def test_a_shared_local_search_must_be_the_one_the_chains_would_run(kwargs, match):
    from walkfit.fitting._annealing import local_search

    record = local_search(bumpy, [1.7, -1.2], iterations=300, steps=[0.2, 0.2])
    args = dict(x0=[1.7, -1.2], t0=1.0, c=5.0, iterations=300, steps=[0.2, 0.2]) | kwargs
    with pytest.raises(InputError, match=match):
        anneal_chains(bumpy, args.pop("x0"), seeds=[1, 2], local_search_result=record, **args)
    with pytest.raises(InputTypeError, match="local_search_result"):
        anneal_chains(bumpy, [1.7, -1.2], seeds=[1], local_search_result={"x": 1}, steps=[0.2, 0.2])


def test_anneal_schedules_equals_one_run_per_schedule_and_batches_them():
    from walkfit.fitting import WalkObjective, anneal_schedules
    from walkfit.mocap import synthetic_reference

    objective = WalkObjective(synthetic_reference(seed=3))
    x0 = objective.default_vector()
    counted = Counted(objective)
    runs = anneal_schedules(counted, x0, seed=7, c=5000.0, iterations=160)
    assert list(runs) == list(SCHEDULES)
    for schedule, run in runs.items():
        alone = anneal(objective, x0, schedule=schedule, seed=7, c=5000.0, iterations=160)
        np.testing.assert_array_equal(run.trace["current"], alone.trace["current"])
        np.testing.assert_array_equal(run.x, alone.x)
        assert run.fun == alone.fun and run.nfev == alone.nfev and run.settings == alone.settings
    first = runs[SCHEDULES[0]]
    assert all(r.n_local == first.n_local for r in runs.values())     # one climb, shared
    assert not np.array_equal(runs["linear"].trace["current"], runs["power"].trace["current"])
    # the start and the climb evaluated once, then every iteration's four candidates in one call
    m = first.nit - first.n_local
    assert counted.nfev == first.nfev + 3 * m
    calls = []
    anneal_schedules(lambda X: calls.append(len(X)) or objective(X), x0, seed=7, c=5000.0, iterations=160)
    assert calls[-m:] == [len(SCHEDULES)] * m
    with pytest.raises(InputError, match="distinct"):
        anneal_schedules(objective, x0, schedules=["cos", "cos"], seed=1)
    with pytest.raises(InputError, match="schedules"):
        anneal_schedules(objective, x0, schedules=["warm"], seed=1)
