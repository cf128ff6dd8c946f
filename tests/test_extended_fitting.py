"""Fitting with extensions: one objective for the paper's model and extended ones, and every
search (hill climbing, annealing, least squares) on the extended vector."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.errors import InputError
from walkfit.fitting import WalkObjective, anneal, calibrate_c, fit_least_squares, hill_climb
from walkfit.mocap import ReferenceWalk, synthetic_reference
from walkfit.walk import NEIGHBOUR_STEPS, ModelSpec, PhaseFrames, generate_positions

PF = PhaseFrames(22, 12, 24)
MODEL = ModelSpec(["arm_lag", "torso_lean"])
#: The extension values of the target walk: the arms lag by 0.12 of a step, the torso leans 7
#: degrees forward and 3 to the right.
HIDDEN_EXTENSION = {"arm_lag": 0.12, "torso_lean_forward": 7.0, "torso_lean_left": -3.0}


def extended_reference(seed: int) -> tuple[ReferenceWalk, np.ndarray]:
    """A target walked by an extended vector of MODEL (not neutral), and that search vector."""
    base = synthetic_reference(seed=seed, phase_frames=PF)
    x = MODEL.default_vector(base.skeleton)
    x[:14] = base.hidden_vector
    for name, value in HIDDEN_EXTENSION.items():
        x[MODEL.names.index(name)] = value
    positions, unreachable = generate_positions(MODEL.full_vector(x), PF, base.skeleton)
    assert not unreachable
    ref = ReferenceWalk(name=f"extended {seed}", positions=positions, skeleton=base.skeleton,
                        phase_frames=PF, frame_rate=base.frame_rate, source="synthetic",
                        key_frames=base.key_frames)
    return ref, x


@pytest.fixture(scope="module")
def target():
    return extended_reference(seed=3)


@pytest.fixture(scope="module")
def noisy():
    return synthetic_reference(seed=6, noise=0.01, sway=4.0, phase_frames=PF)


def _around(f, n, seed):
    """Vectors in the model's box around its defaults, some of them unreachable."""
    rng = np.random.default_rng(seed)
    X = f.default_vector() + rng.uniform(-3.0, 3.0, (n, f.n_dims)) * f.steps
    return np.clip(X, f.lower, f.upper)


def test_extended_objective_at_neutral_components_is_the_papers(noisy):
    paper, extended = WalkObjective(noisy), WalkObjective(noisy, model=ModelSpec("all"))
    X = _around(paper, 40, seed=1)
    full = np.concatenate([X, np.broadcast_to(extended.default_vector()[14:], (40, extended.n_dims - 14))],
                          axis=1)
    f_paper, e_paper = paper.evaluate_reach(X)
    f_ext, e_ext = extended.evaluate_reach(full)
    assert np.array_equal(e_paper, e_ext)                # the reach excess to the bit
    assert (e_paper > 0).any() and (e_paper == 0).any()  # both kinds are compared
    np.testing.assert_allclose(f_ext, f_paper, rtol=1e-12)


def test_extended_residuals_sum_to_the_objective_and_a_batch_row_is_a_single_one(target):
    ref, _ = target
    f = WalkObjective(ref, model=MODEL)
    X = _around(f, 30, seed=2)
    R, values, excess = f.residuals(X, with_values=True)
    assert R.shape == (30, f.n_residuals) and f.n_residuals == 3 * len(f.frames) * 9 + 2
    np.testing.assert_allclose(np.sum(R ** 2, axis=1), values, rtol=1e-10)
    assert np.array_equal(values, f(X)) and np.array_equal(excess, f.reach_excess(X))
    assert np.array_equal(R[7], f.residuals(X[7]))


def test_extended_objective_refuses_vectors_of_the_wrong_length_naming_the_model(target):
    ref, x = target
    with pytest.raises(InputError, match=r"shape \(17,\) or \(B, 17\) for ModelSpec"):
        WalkObjective(ref, model=MODEL)(x[:14])
    with pytest.raises(InputError, match="attribute box of ModelSpec"):
        WalkObjective(ref, model=MODEL).residuals(np.where(np.arange(17) == 14, 9.0, x))


def test_least_squares_on_an_extended_model_recovers_the_extension_of_the_target(target):
    ref, hidden = target
    f = WalkObjective(ref, model=MODEL)
    r = fit_least_squares(f, f.default_vector(), max_nfev=1500, seed=0)
    assert r.success and r.fun < 1e-8, r.message
    for name, value in HIDDEN_EXTENSION.items():
        k = MODEL.names.index(name)
        assert abs(r.x[k] - value) < 1e-3 * f.steps[k], (name, r.x[k], value)
    # the paper's model cannot make this walk: its best is far above the extended fit's
    paper = WalkObjective(ref)
    paper_best = fit_least_squares(paper, paper.default_vector(), max_nfev=1500, seed=0).fun
    assert paper_best > 1e3 * max(r.fun, 1e-9)


def test_hill_climbing_and_annealing_search_the_extended_vector_with_its_steps(target):
    ref, hidden = target
    f = WalkObjective(ref, model=MODEL)
    start = hidden.copy()
    start[14:] = MODEL.default_vector()[14:]             # the paper's part right, the extensions neutral
    f_start = f(start)
    climb = hill_climb(f, start, sweeps=3)
    assert climb.settings["steps"] == f.steps.tolist() and len(f.steps) == 17
    assert climb.fun < 0.5 * f_start and climb.x.shape == (17,)
    annealed = anneal(f, start, seed=0, iterations=1500)
    assert annealed.settings["steps"] == f.steps.tolist()
    assert annealed.fun < 0.5 * f_start
    assert np.all((annealed.x >= f.lower) & (annealed.x <= f.upper))
    assert calibrate_c(f, start, t0=400.0) == calibrate_c(f, start, t0=400.0, steps=f.steps)


def test_the_papers_objective_keeps_table_1s_steps():
    f = WalkObjective(synthetic_reference(seed=0))
    assert f.steps.tolist() == list(NEIGHBOUR_STEPS) and f.n_dims == 14


def test_a_search_of_other_than_14_numbers_without_steps_names_the_missing_steps():
    def f(X):
        return np.sum(X ** 2, axis=1)
    with pytest.raises(InputError, match="steps: give the 3 neighbour ranges"):
        hill_climb(f, [1.0, 1.0, 1.0])
    with pytest.raises(InputError, match="steps: give the 3 neighbour ranges"):
        anneal(f, [1.0, 1.0, 1.0], iterations=10)
