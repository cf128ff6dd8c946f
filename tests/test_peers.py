"""Peers and the race: the same budget for all, counts that are the objective's, reachable results."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from walkfit.experiments import _peers as peers
from walkfit.experiments import _race as race
from walkfit.experiments._peers import (
    BUDGET_AWARE,
    PEERS,
    RecordedObjective,
    available_peers,
    run_peer,
)
from walkfit.fitting import WalkObjective
from walkfit.mocap import synthetic_reference
from walkfit.plotting import write_race_figures
from walkfit.walk import generate_positions

ALL_PEERS = list(available_peers())


@pytest.fixture(scope="module")
def ref():
    return synthetic_reference(seed=3, sway=4.0)       # sway: no exact fit


@pytest.fixture(scope="module")
def edge_ref():
    """A target made by an unreachable walk: the continuous objective is lowest beyond the edge."""
    base = synthetic_reference(seed=2)
    hidden = base.hidden_vector.copy()
    hidden[0] *= 1.35
    assert bool(generate_positions(hidden, base.phase_frames, base.skeleton)[1])
    return synthetic_reference(hidden=hidden, phase_frames=base.phase_frames)


class Counting(WalkObjective):
    """The walk objective, counting the rows it is given independently of nfev."""

    def __init__(self, reference):
        super().__init__(reference)
        self.rows_seen = 0
        self.seen = []

    def evaluate_reach(self, x):
        self.rows_seen += len(np.atleast_2d(x))
        self.seen.append(np.atleast_2d(np.array(x, dtype=float)))
        return super().evaluate_reach(x)

    def residuals(self, x, with_values=False):
        self.rows_seen += len(np.atleast_2d(x))
        self.seen.append(np.atleast_2d(np.array(x, dtype=float)))
        return super().residuals(x, with_values)


@pytest.mark.parametrize("name", ALL_PEERS)
def test_every_peer_keeps_to_the_budget_counted_by_the_objective(name, ref):
    budget = 300
    f = Counting(ref)
    r = run_peer(name, f, f.default_vector(), budget=budget, seed=3)
    assert r.nfev == f.nfev == f.rows_seen <= budget
    if name not in ("scipy_least_squares", "ngopt"):   # these may stop (converged, or failed)
        assert r.nfev >= budget - 50, (name, r.nfev, r.message)   # the fit leaves < 50 unused
    assert r.reachable and f.reach_excess(r.x) == 0
    assert r.fun == f(r.x) <= f(f.default_vector())
    assert r.events[0][2] == f(f.default_vector()) or r.events[0][0] > 1   # the start comes first
    X = np.concatenate(f.seen)
    inside = ((X >= f.lower) & (X <= f.upper)).all(axis=1)
    assert inside.all() or name.startswith("walkfit_sa")   # annealing's moves are not clipped
    nfevs = [e[0] for e in r.events]
    assert nfevs == sorted(nfevs) and r.events[-1][2] == r.fun


@pytest.mark.parametrize("name", ALL_PEERS)
def test_peers_rerun_identically_from_their_seed(name, ref):
    a = run_peer(name, WalkObjective(ref), WalkObjective(ref).default_vector(), budget=150, seed=11)
    b = run_peer(name, WalkObjective(ref), WalkObjective(ref).default_vector(), budget=150, seed=11)
    assert a.fun == b.fun and np.array_equal(a.x, b.x) and a.seed == b.seed


@pytest.mark.parametrize("name", ["walkfit_least_squares", "cma_es", "nelder_mead",
                                  "walkfit_sa_mixed", "scipy_least_squares"])
def test_no_peer_reports_an_unreachable_walk(name, edge_ref):
    if name not in ALL_PEERS:
        pytest.skip(f"{name} needs an optional package")
    f = Counting(edge_ref)
    r = run_peer(name, f, f.default_vector(), budget=600, seed=0)
    X = np.concatenate(f.seen)
    X = X[((X >= f.lower) & (X <= f.upper)).all(axis=1)]
    values, excess = WalkObjective(edge_ref).evaluate_reach(X)
    assert (excess > 0).any()                              # it went beyond the edge
    assert r.reachable and f.reach_excess(r.x) == 0
    assert r.fun == values[excess == 0].min()


def test_recorded_objective_cuts_a_batch_at_the_budget(ref):
    f = WalkObjective(ref)
    wrapped = RecordedObjective(f, budget=5)
    X = np.repeat(f.default_vector()[None], 4, axis=0)
    wrapped.evaluate_reach(X[:3])
    assert wrapped.remaining == 2
    with pytest.raises(peers._BudgetExhausted):
        wrapped.evaluate_reach(X)
    assert f.nfev == 5 and wrapped.used == 5
    with pytest.raises(peers._BudgetExhausted):
        wrapped.evaluate_reach(X[0])
    assert f.nfev == 5


def test_recorded_objective_maps_the_scaled_coordinates(ref):
    f = WalkObjective(ref)
    x0 = f.default_vector()
    wrapped = RecordedObjective(f, budget=10, origin=x0)
    z = np.zeros(f.n_dims)
    z[0] = 1.0
    assert wrapped(z) == f(x0 + peers.SEARCH_SCALE * f.steps * z)
    np.testing.assert_allclose(wrapped.to_z(wrapped.to_x(z)), z)


@pytest.mark.parametrize("bad", [0, -3])
def test_bad_budget_is_rejected(bad, ref):
    f = WalkObjective(ref)
    with pytest.raises(ValueError, match="budget"):
        run_peer("nelder_mead", f, f.default_vector(), budget=bad, seed=0)


@pytest.mark.parametrize("bad", [2.5, True])
def test_budget_of_the_wrong_type_is_a_type_error(bad, ref):
    f = WalkObjective(ref)
    with pytest.raises(TypeError, match="budget"):
        run_peer("nelder_mead", f, f.default_vector(), budget=bad, seed=0)


def test_unknown_peer_and_bad_start_are_rejected(ref):
    f = WalkObjective(ref)
    with pytest.raises(ValueError, match="name = 'bfgs' is not one of"):
        run_peer("bfgs", f, f.default_vector(), budget=10)
    with pytest.raises(ValueError, match="inside"):
        run_peer("nelder_mead", f, f.default_vector() + 100.0, budget=10)


def test_optional_peers_follow_their_packages():
    for name, package in peers.OPTIONAL_PACKAGE.items():
        assert (name in available_peers()) == (peers._optional(package) is not None)
    assert set(PEERS) - set(peers.OPTIONAL_PACKAGE) <= set(available_peers())


@pytest.mark.parametrize("kwargs, match", [
    ({"budget": 0}, "budget"), ({"seeds": 0}, "seeds"), ({"seed": -1}, "seed"),
    ({"jobs": 0}, "jobs"), ({"optimisers": ["bfgs"]}, "optimisers"),
])
def test_compare_peers_rejects_bad_arguments_before_loading(kwargs, match):
    from walkfit.experiments import compare_peers

    with pytest.raises(ValueError, match=match):
        compare_peers(["no_such_clip"], **kwargs)


@pytest.mark.parametrize("name", ["walkfit_sa_paper", "walkfit_sa_mixed"])
def test_walkfit_annealing_peers_run_with_the_papers_t0_and_c_of_anneal(name, ref, monkeypatch):
    from walkfit.fitting import DEFAULT_C, DEFAULT_T0

    runs, anneal = [], peers.anneal
    monkeypatch.setattr(peers, "anneal", lambda *a, **k: runs.append(anneal(*a, **k)) or runs[-1])
    run_peer(name, WalkObjective(ref), WalkObjective(ref).default_vector(), budget=200, seed=0)
    assert runs and all((r.settings["t0"], r.settings["c"]) == (DEFAULT_T0, DEFAULT_C) for r in runs)


# -- the race -------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def tiny_race():
    methods = [m for m in ("walkfit_least_squares", "walkfit_sa_mixed", "nelder_mead")
               if m in ALL_PEERS]
    return race.run_race(["synthetic:4"], methods=methods, seeds=2, max_budget=300,
                         budgets=(100, 300))


def test_race_runs_anytime_methods_once_and_budget_aware_ones_per_budget(tiny_race):
    runs = tiny_race.runs
    for method, group in runs.groupby("method"):
        expected = {100, 300} if method in BUDGET_AWARE else {300}
        assert set(group["budget"]) == expected and sorted(set(group["seed"])) == [0, 1]
    assert (runs["nfev"] <= runs["budget"]).all() and runs["reachable"].all()


def test_race_curves_are_the_best_so_far_of_the_events(tiny_race):
    best = race.best_known_values(tiny_race)
    curves = race.anytime_curves(tiny_race, best)
    for _, events in tiny_race.events.groupby(["method", "seed", "budget"]):
        assert events.sort_values("nfev")["best"].is_monotonic_decreasing
        assert events["best"].max() < 1.0               # the start (0.3) and below
    lsq = curves[curves["method"] == "walkfit_least_squares"].sort_values("evaluations")
    assert lsq["median"].is_monotonic_decreasing
    runs = tiny_race.runs
    final = runs[runs["budget"] == 300].groupby("method")["fun"].median()
    at_300 = curves[curves["evaluations"] == 300].set_index("method")["median"]
    for method in final.index:
        assert at_300[method] == pytest.approx(final[method])
    assert (curves["median_excess"] >= 0).all()
    assert min(best.values()) == tiny_race.runs["fun"].min()


def test_time_to_target_is_the_first_event_within_the_target(tiny_race):
    best = race.best_known_values(tiny_race)
    targets = race.time_to_target(tiny_race, best, targets=(0.5,))
    for _, row in targets.iterrows():
        events = tiny_race.events[(tiny_race.events["method"] == row["method"])]
        hits = events[events["best"] <= best["synthetic:4"] * 1.5]
        if row["reached"] == 2:
            per_seed = [group.sort_values(["budget", "nfev"]).iloc[0]["nfev"]
                        for _, group in hits.groupby("seed")]
            assert row["evaluations"] == np.median(per_seed)


def test_race_writes_and_reads_back(tiny_race, tmp_path):
    tiny_race.write(tmp_path)
    back = race.RaceResult.read(tmp_path)
    pd.testing.assert_frame_equal(back.runs, tiny_race.runs, check_dtype=False)
    assert back.settings["seeds"] == 2
    best_known = race.best_known_values(back)
    paths = race.write_race_tables(back, tmp_path, best_known)
    assert sorted(paths) == ["best_known", "curves", "targets", "time_curves"]
    assert all(p.exists() for p in paths.values())
    figures = write_race_figures(race.race_tables(back, best_known), tmp_path)
    assert figures["race_evaluations"].read_text().count("walkfit_least_squares") >= 1
    assert figures["race_time"].exists()
    with pytest.raises(ValueError, match="no race data"):
        race.RaceResult.read(tmp_path / "nothing")


def test_walking_clips_leave_out_the_stylised_trials(cmu_dir):
    names = race.walking_clips(cmu_dir)
    assert "07_01" in names and not any(n.startswith("131_") for n in names)
    assert len(names) == len(set(names))


def test_walkfit_against_peers_compares_the_lowest_medians(tiny_race):
    curves = race.anytime_curves(tiny_race, race.best_known_values(tiny_race))
    table = race.walkfit_against_peers(curves, budgets=(300,))
    assert len(table) == 1
    row = table.iloc[0]
    at = curves[curves["evaluations"] == 300].set_index("method")["median"]
    ours = at[[m for m in at.index if m in peers.WALKFIT_METHODS]]
    assert row["walkfit_median"] == ours.min() and row["peer"] == "nelder_mead"
    assert row["at_or_below"] == (ours.min() <= at["nelder_mead"])
