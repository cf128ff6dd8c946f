"""A search as an animation: the best walk so far at iterations spread over a run, the marker in step."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.fitting import WalkObjective, anneal, hill_climb
from walkfit.mocap import synthetic_reference
from walkfit.plotting import MOCAP_COLOUR, PROCEDURAL_COLOUR, search_animation
from walkfit.plotting._search import best_so_far, snapshot_iterations
from walkfit.plotting._skeleton3d import on_root_path, to_plot_axes
from walkfit.walk import generate_positions


@pytest.fixture(scope="module")
def run():
    ref = synthetic_reference(seed=2)
    objective = WalkObjective(ref)
    result = anneal(objective, objective.default_vector(), iterations=150, seed=5, c=200.0)
    return ref, objective, result


def test_snapshots_spread_from_the_start_to_the_last_iteration():
    its = snapshot_iterations(1000, 36)
    assert its[0] == -1 and its[-1] == 999 and len(its) == 36
    assert np.ptp(np.diff(its)) <= 1                        # evenly spread
    assert snapshot_iterations(5, 36).tolist() == [-1, 0, 1, 2, 3, 4]
    with pytest.raises(ValueError, match="count"):
        snapshot_iterations(10, 1)


def test_best_so_far_is_the_trace_best_and_its_vector_scores_it(run):
    _, objective, result = run
    its = np.arange(-1, result.nit)
    vectors, values = best_so_far(result, its)
    assert values[0] == result.fun0 and np.array_equal(vectors[0], result.x0)
    assert np.allclose(values[1:], result.trace["best"].to_numpy())
    assert np.allclose(objective(vectors), values, rtol=1e-12)
    assert np.all(np.diff(values) <= 0)
    assert np.allclose(vectors[-1], result.x) and values[-1] == pytest.approx(result.fun)
    # SA moves uphill too: somewhere the best is not the current vector
    current = result.trace["current"].to_numpy()
    assert np.any(current > values[1:])
    with pytest.raises(ValueError, match="iterations"):
        best_so_far(result, [result.nit])


def test_best_so_far_of_a_hill_climb_is_as_good_as_its_current_walk():
    ref = synthetic_reference(seed=4)
    objective = WalkObjective(ref)
    climb = hill_climb(objective, objective.default_vector(), max_iterations=60)
    vectors, values = best_so_far(climb, np.arange(climb.nit))
    assert np.allclose(values, climb.trace["current"].to_numpy())     # it never goes uphill
    assert np.allclose(objective(vectors), values, rtol=1e-12)


def test_animation_frames_show_the_best_walk_and_move_the_marker(run):
    ref, _, result = run
    fig = search_animation(result, ref, count=12)
    its = snapshot_iterations(result.nit, 12)
    vectors, values = best_so_far(result, its)
    assert len(fig.frames) == len(its)
    names = [t.name for t in fig.data]
    bones = names.index("best walk so far")
    marker = names.index("shown on the left")
    assert list(fig.frames[0].traces) == [bones, bones + 1, bones + 2, marker]
    walks, _ = generate_positions(vectors, ref.phase_frames, ref.skeleton)
    k2 = ref.key_frames["K2_left"]
    for frame, walk, k, v in zip(fig.frames, walks, its, values):
        joints = np.array([frame.data[1].x, frame.data[1].y, frame.data[1].z], dtype=float).T
        expected = to_plot_axes(on_root_path(walk, ref.positions[:, 0])[k2])
        assert np.allclose(joints, expected, atol=1e-4)     # the best walk at K2 on the reference's root
        assert list(frame.data[3].x) == [max(k, 0)] and frame.data[3].y[0] == pytest.approx(v)
    assert fig.data[bones].line.color == PROCEDURAL_COLOUR
    blue = names.index(f"reference {ref.name}")
    assert fig.data[blue].line.color == MOCAP_COLOUR
    assert np.allclose(np.asarray(fig.data[names.index("best so far")].y, dtype=float), result.trace["best"])
    steps = fig.layout.sliders[0].steps
    assert steps[0].label.startswith("start") and steps[-1].label.startswith(f"{result.nit - 1} ")
    assert all(f"{v:.4g}" in step.label for step, v in zip(steps, values))
    assert fig.layout.scene.zaxis.range[0] <= 0.0 <= fig.layout.scene.zaxis.range[1]


def test_animation_trails_are_relative_to_the_root(run):
    ref, _, result = run
    fig = search_animation(result, ref, count=4, pose_frame=0)
    trail = next(t for t in fig.data if t.name == f"reference {ref.name} trails")
    xs = np.array([v for v in trail.x if v is not None], dtype=float)
    root = to_plot_axes(ref.positions[0, 0])
    ankle = to_plot_axes(ref.positions[:, ref.skeleton.index("l_ankle")] - ref.positions[:, :1][:, 0]) + root
    assert np.allclose(xs[:ref.n_frames], ankle[:, 0], atol=1e-4)   # the first path: the left ankle
    with pytest.raises(ValueError, match="pose_frame"):
        search_animation(result, ref, pose_frame=ref.n_frames)
