"""The objective (eq. 1-2): value, sampling, weights, penalties, counting, breakdowns."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from walkfit.fitting import (
    DEFAULT_WEIGHTS,
    GROUPS,
    NEIGHBOURS,
    PENALTY,
    REACH_WEIGHT,
    WalkObjective,
    anneal,
    anneal_chains,
    calibrate_c,
    draw_moves,
)
from walkfit.mocap import synthetic_reference
from walkfit.walk import NEIGHBOUR_STEPS, PhaseFrames, generate_positions

JOINTS = {"head": ["head_top"], "elbows": ["l_elbow", "r_elbow"],
          "wrists": ["l_wrist", "r_wrist"], "ankles": ["l_ankle", "r_ankle"],
          "feet": ["l_toe", "r_toe"]}


@pytest.fixture(scope="module")
def ref():
    return synthetic_reference(seed=5, sway=4.0)  # sway: the fit can never be exact


@pytest.fixture()
def f(ref):
    return WalkObjective(ref)


def eq_1_2(ref, x, weights=DEFAULT_WEIGHTS, s=12, n_ref=None):
    """Eq. (1)-(2) written out from the full generated cycle."""
    pos, _ = generate_positions(np.asarray(x, float), ref.phase_frames, ref.skeleton)
    target = ref.positions if n_ref is None else ref.positions[:n_ref]
    n = min(pos.shape[0], target.shape[0])
    sk = ref.skeleton
    total = 0.0
    for i in range(0, n, s):
        p = pos[i] - pos[i, sk.index("HumanoidRoot")]
        q = target[i] - target[i, sk.index("HumanoidRoot")]
        for g, names in JOINTS.items():
            for name in names:
                j = sk.index(name)
                total += weights[g] * float(np.sum((p[j] - q[j]) ** 2))
    return total


def test_value_is_eq_1_2(ref, f):
    x = f.default_vector()
    assert f(x) == pytest.approx(eq_1_2(ref, x), rel=1e-10)
    rng = np.random.default_rng(0)
    while True:  # a reachable random neighbour (the defaults sit near the reach limit)
        x2 = x + rng.uniform(-1, 1, 14) * NEIGHBOUR_STEPS
        if not bool(generate_positions(x2, ref.phase_frames, ref.skeleton)[1]):
            break
    assert f(x2) == pytest.approx(eq_1_2(ref, x2), rel=1e-10)
    g = WalkObjective(ref, weights={"wrists": 5.0, "head": 0.0}, sampling_period=7)
    w = DEFAULT_WEIGHTS | {"wrists": 5.0, "head": 0.0}
    assert g(x2) == pytest.approx(eq_1_2(ref, x2, weights=w, s=7), rel=1e-10)
    assert list(g.frames) == list(range(0, ref.phase_frames.cycle_frames, 7))


def test_shorter_reference_limits_the_frames(ref):
    short = dataclasses.replace(ref, positions=ref.positions[:50])
    f = WalkObjective(short)
    assert list(f.frames) == [0, 12, 24, 36, 48]
    x = f.default_vector()
    assert f(x) == pytest.approx(eq_1_2(ref, x, n_ref=50), rel=1e-10)


def test_hidden_vector_scores_zero():
    ref = synthetic_reference(seed=3)
    f = WalkObjective(ref)
    assert f(ref.hidden_vector) < 1e-20
    assert f(f.default_vector()) > 1e-3


def test_batch_rows_are_bit_identical_to_single_vectors(f):
    X = f.default_vector() + np.random.default_rng(1).uniform(-2, 2, (40, 14)) * NEIGHBOUR_STEPS
    X[3, 0] = -0.5  # out of the box
    batch = f(X)
    assert batch.shape == (40,)
    np.testing.assert_array_equal(batch, [f(x) for x in X])
    np.testing.assert_array_equal(batch, np.concatenate([f(X[:7]), f(X[7:9]), f(X[9:])]))


def test_nfev_counts_every_candidate(f):
    assert f.nfev == 0
    x = f.default_vector()
    f(x)
    f(np.stack([x, x, x]))
    out = x.copy()
    out[2] = 500.0
    f(np.stack([out, x]))
    f.breakdown(x)
    f.rms_cm(x)
    assert f.nfev == 6


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_out_of_range_never_wins(seed):
    f = WalkObjective(synthetic_reference(seed=1))
    rng = np.random.default_rng(seed)
    # in the box: random vectors anywhere in Table 1's box (many unreachable) and near defaults
    inside = np.vstack([rng.uniform(f.lower, f.upper, (20, 14)),
                        f.default_vector() + rng.uniform(-3, 3, (20, 14)) * NEIGHBOUR_STEPS])
    inside = np.clip(inside, f.lower, f.upper)
    outside = rng.uniform(f.lower, f.upper, (40, 14))
    dims = rng.integers(0, 14, 40)
    width = (f.upper - f.lower)[dims]
    sign = rng.choice([-1.0, 1.0], 40)
    outside[np.arange(40), dims] = np.where(sign > 0, f.upper[dims], f.lower[dims]) + \
        sign * rng.uniform(1e-9, 3.0, 40) * width
    vin, vout = f(inside), f(outside)
    assert vout.min() > vin.max()
    assert np.all(vout >= 2 * PENALTY)


def test_penalties_grow_with_distance_and_unreachable_is_between(f):
    x = f.default_vector()
    vals = []
    for over in (1e-6, 0.01, 0.5, 2.0):
        y = x.copy()
        y[0] = -over
        vals.append(f(y))
    assert np.all(np.diff(vals) > 0) and vals[0] > 2 * PENALTY
    y = x.copy()
    y[0] = 1.6 * f.leg_length  # step too long for the legs: unreachable
    _, bad = generate_positions(y, f.phase_frames, f.skeleton)
    assert bool(bad)
    cliff = WalkObjective(f.reference, reach="penalty")
    assert PENALTY <= cliff(y) < 2 * PENALTY
    assert cliff(y) > cliff(x)
    # the continuous objective: the clamped pose's distances plus the reach term, below the box's
    assert f(y) == pytest.approx(cliff(y) - PENALTY + REACH_WEIGHT * f.reach_excess(y) ** 2, rel=1e-12)
    assert f(x) < f(y) < 2 * PENALTY


def test_breakdown_and_rms(f):
    x = f.default_vector()
    b = f.breakdown(x)
    assert list(b.columns) == list(GROUPS) and list(b.index) == list(f.frames)
    assert b.to_numpy().sum() == pytest.approx(f(x), rel=1e-12)
    rms = f.rms_cm(x)
    for g in GROUPS:
        mean_sq = b[g].sum() / DEFAULT_WEIGHTS[g] / (len(f.frames) * len(JOINTS[g]))
        assert rms[g] == pytest.approx(100 * np.sqrt(mean_sq), rel=1e-10)
    unweighted = sum(b[g].sum() / DEFAULT_WEIGHTS[g] for g in GROUPS)
    assert rms["all"] == pytest.approx(100 * np.sqrt(unweighted / (len(f.frames) * 9)), rel=1e-10)
    with pytest.raises(ValueError, match="outside"):
        y = x.copy()
        y[5] = 0.0
        f.breakdown(y)


def test_walk_chains_equal_single_runs_exactly(f):
    x0 = f.default_vector()
    kw = dict(iterations=150, t0=400.0, c=2000.0)
    chains = anneal_chains(f, x0, seeds=[11, 12, 13], **kw)
    for seed, r in zip([11, 12, 13], chains):
        s = anneal(f, x0, seed=seed, **kw)
        np.testing.assert_array_equal(r.x_history, s.x_history)
        assert r.trace.equals(s.trace) and r.fun == s.fun
    assert len({r.fun for r in chains}) > 1  # different seeds differ


def test_walk_run_counts_match_and_stay_in_the_box(f):
    x0 = f.default_vector()
    f.nfev = 0
    r = anneal(f, x0, iterations=300, seed=0)
    assert r.nfev == f.nfev
    assert np.all((r.x_history >= f.lower) & (r.x_history <= f.upper))
    assert r.fun < r.fun0 and r.success


@pytest.mark.parametrize("neighbour", NEIGHBOURS)
def test_calibrate_c_hits_the_target_acceptance(f, neighbour):
    x0 = f.default_vector()
    c = calibrate_c(f, x0, t0=400.0, target_acceptance=0.3, neighbour=neighbour)
    assert c == calibrate_c(f, x0, t0=400.0, target_acceptance=0.3, neighbour=neighbour)
    # at T0 the median uphill move of fresh random neighbours (of the same definition, drawn
    # from another seed) is accepted with about 0.3
    _, moves, _ = draw_moves(np.random.default_rng(99), 400, np.asarray(NEIGHBOUR_STEPS), neighbour)
    de = f(x0 + moves) - f(x0)
    reachable = np.array([f.box_distance(x) == 0 and f.reach_excess(x) == 0 for x in x0 + moves])
    up = de[(de > 0) & (de < PENALTY) & reachable]
    p = np.exp(-c * up / 400.0)
    assert 0.2 < np.median(p) < 0.4
    with pytest.raises(ValueError, match="target_acceptance"):
        calibrate_c(f, x0, t0=400.0, target_acceptance=1.0)


@pytest.mark.parametrize("kwargs,word", [
    ({"sampling_period": 0}, "sampling_period"), ({"weights": {"knees": 1.0}}, "knees"),
    ({"weights": [1, 2]}, "weights"), ({"weights": {"head": -1.0}}, "head"),
])
def test_bad_arguments(ref, kwargs, word):
    with pytest.raises(ValueError, match=word):
        WalkObjective(ref, **kwargs)


def test_bad_inputs(f):
    with pytest.raises(TypeError, match="reference"):   # a name is not a ReferenceWalk
        WalkObjective("07_01")
    with pytest.raises(TypeError, match="sampling_period"):
        WalkObjective(f.reference, sampling_period=2.5)
    with pytest.raises(ValueError, match=r"\(14,\)"):
        f(np.zeros(13))
    assert f(np.full(14, np.nan)) >= 2 * PENALTY  # non-finite: penalised, not a crash


def test_synthetic_reference_options():
    a = synthetic_reference(seed=4)
    b = synthetic_reference(seed=4)
    c = synthetic_reference(seed=5)
    np.testing.assert_array_equal(a.positions, b.positions)
    assert not np.array_equal(a.hidden_vector, c.hidden_vector)
    assert a.source == "synthetic" and a.phase_frames == PhaseFrames(26, 13, 26)
    _, bad = generate_positions(a.hidden_vector, a.phase_frames, a.skeleton)
    assert not bool(bad)
    noisy = synthetic_reference(hidden=a.hidden_vector, noise=0.01, seed=1)
    resid = noisy.positions - a.positions
    assert 0.009 < resid.std() < 0.011 and abs(resid.mean()) < 0.001
    sway = synthetic_reference(hidden=a.hidden_vector, sway=5.0)
    moved = np.abs(sway.positions - a.positions).max(axis=(0, 2)) > 1e-9
    sk = a.skeleton
    upper = {"vl5", "skullbase", "head_top", "l_shoulder", "l_elbow", "l_wrist", "r_shoulder",
             "r_elbow", "r_wrist"}
    assert {sk.names[j] for j in np.flatnonzero(moved)} == upper - {"vl5"} or \
        {sk.names[j] for j in np.flatnonzero(moved)} == upper
    # bone lengths of the upper body are kept (a rigid roll about the root)
    j, p = sk.index("l_elbow"), sk.index("l_shoulder")
    np.testing.assert_allclose(np.linalg.norm(sway.positions[:, j] - sway.positions[:, p], axis=1),
                               np.linalg.norm(a.positions[:, j] - a.positions[:, p], axis=1))
    pf = PhaseFrames(20, 10, 22)
    assert synthetic_reference(seed=1, phase_frames=pf).n_frames == pf.cycle_frames
    for kw, word in (({"noise": -1.0}, "noise"), ({"sway": 90.0}, "sway"),
                     ({"hidden": np.zeros(14)}, "ease_exponent")):
        with pytest.raises(ValueError, match=word):
            synthetic_reference(**kw)
    for kw, word in (({"phase_frames": (1, 2, 3)}, "phase_frames"), ({"noise": "0.01"}, "noise"),
                     ({"skeleton": "cmu"}, "skeleton")):
        with pytest.raises(TypeError, match=word):
            synthetic_reference(**kw)
