"""Synthetic recovery: fits of walks generated from hidden attribute vectors find them again.

The annealing runs here use C calibrated for our units (:func:`calibrate_c`, target initial
acceptance 0.5 at T0 = 400, from the default attributes): the paper's C = 2000 is very hot for an
objective in m^2 (see docs/FITTING.md).
"""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.fitting import WalkObjective, anneal, anneal_chains, calibrate_c
from walkfit.mocap import synthetic_reference
from walkfit.walk import NEIGHBOUR_STEPS, VECTOR_NAMES

#: An attribute "influences the sampled frames" when moving it by one neighbour range (alone,
#: either way) from the hidden vector raises the objective by at least this much (m^2).
INFLUENCE_THRESHOLD = 1e-5


def sensitivity(f, h):
    """For each attribute, the smaller objective increase of a one-range move either way."""
    out = np.empty(14)
    for d in range(14):
        cand = np.repeat(h[None], 2, axis=0)
        cand[0, d] -= NEIGHBOUR_STEPS[d]
        cand[1, d] += NEIGHBOUR_STEPS[d]
        out[d] = f(cand).min() - f(h)
    return out


@pytest.mark.slow
def test_hill_climbing_and_annealing_reach_one_percent_in_nine_of_ten():
    ratios = []
    for seed in range(10):
        ref = synthetic_reference(seed=seed)  # random reachable hidden vector, noise-free
        f = WalkObjective(ref)
        x0 = f.default_vector()
        c = calibrate_c(f, x0, t0=400.0)
        r = anneal(f, x0, schedule="power", t0=400.0, c=c, iterations=1000, local_search=True,
                   seed=seed)
        assert r.nit == 1000 and r.n_local > 0
        ratios.append(r.fun / f(x0))
    assert sum(q <= 0.01 for q in ratios) >= 9, np.round(ratios, 4)


@pytest.mark.slow
def test_longer_run_recovers_every_influential_attribute():
    for seed in (0, 1):
        ref = synthetic_reference(seed=seed)
        f = WalkObjective(ref)
        h = ref.hidden_vector
        sens = sensitivity(f, h)
        influential = sens >= INFLUENCE_THRESHOLD
        assert influential[VECTOR_NAMES.index("step_length")]
        x0 = f.default_vector()
        c = calibrate_c(f, x0, t0=400.0)
        runs = anneal_chains(f, x0, seeds=[seed, seed + 100], iterations=3000, c=c)
        best = min(runs, key=lambda r: r.fun)
        err = np.abs(best.x - h) / NEIGHBOUR_STEPS
        bad = [(VECTOR_NAMES[d], round(float(err[d]), 2)) for d in np.flatnonzero(influential)
               if err[d] > 2.0]
        assert not bad, f"hidden seed {seed}: attributes off by more than two neighbour ranges"


def test_noise_and_sway_leave_a_floor():
    # motion the model cannot make: even the hidden vector no longer scores 0, and a fit from
    # it cannot go much below what the sway costs
    ref = synthetic_reference(seed=2, sway=6.0)
    f = WalkObjective(ref)
    floor = f(ref.hidden_vector)
    assert floor > 1e-4
    r = anneal(f, ref.hidden_vector, iterations=150, seed=0)
    assert r.fun <= floor and r.fun > 0.5 * floor
