"""walkfit.fitting._diagnosis: the fit's residual per group and frame, its parts, and what would lower it."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.fitting import (
    AXES,
    GROUPS,
    WalkObjective,
    diagnose,
    first_order_drops,
    rank_extensions,
    refit,
    target_gap,
)
from walkfit.mocap import ReferenceWalk, synthetic_reference
from walkfit.walk import Extensions, ModelSpec, PhaseFrames, generate_positions

PF = PhaseFrames(22, 12, 24)


def extended_reference(hidden, extensions: Extensions, name="extended") -> ReferenceWalk:
    """A reference walked by the paper's attributes plus extensions (known answer)."""
    base = synthetic_reference(hidden, phase_frames=PF)
    positions, _ = generate_positions(np.concatenate([hidden, extensions.to_vector()]), PF, base.skeleton)
    return ReferenceWalk(name=name, positions=positions, skeleton=base.skeleton, phase_frames=PF,
                         frame_rate=base.frame_rate, source="synthetic", key_frames=base.key_frames)


@pytest.fixture(scope="module")
def noisy():
    """A synthetic walk with noise and an upper-body roll, and a vector that is not its answer."""
    ref = synthetic_reference(seed=4, noise=0.01, sway=4.0, phase_frames=PF)
    x = ref.hidden_vector.copy()
    x[2] += 6.0                 # the arms swing wider than the reference's
    return ref, x


def test_the_parts_add_in_squares_and_the_axes_make_up_the_constant(noisy):
    ref, x = noisy
    table = diagnose(ref, x).group_table()
    assert list(table.index) == [*GROUPS, "all"]
    np.testing.assert_allclose(table["rms"] ** 2, table["constant"] ** 2 + table["varying"] ** 2, rtol=1e-9)
    axes = sum(table[f"constant {axis}"] ** 2 for axis in AXES)
    np.testing.assert_allclose(axes, table["constant"] ** 2, rtol=1e-9)
    assert (table["varying"] > 0).all() and table.loc["wrists", "rms"] > table.loc["ankles", "rms"]


def test_at_the_objectives_frames_the_rms_is_the_objectives(noisy):
    ref, x = noisy
    f = WalkObjective(ref)
    table = diagnose(ref, x, frames=f.frames).group_table()
    np.testing.assert_allclose(table["rms"].to_numpy(), f.rms_cm(x).to_numpy(), rtol=1e-9)


def test_the_frame_table_and_the_strip_hold_the_same_distances(noisy):
    ref, x = noisy
    d = diagnose(ref, x)
    frames, strip = d.frame_table(), d.distances()
    assert strip.shape == (len(d.frames), 9) and list(frames.columns) == [*GROUPS, "all"]
    for group in GROUPS:
        joints = [j for j, g in zip(d.joints, d.groups) if g == group]
        want = np.sqrt((strip[joints] ** 2).mean(axis=1))
        np.testing.assert_allclose(frames[group], want, rtol=1e-12)
    table = d.joint_table()
    np.testing.assert_allclose(table["rms"] ** 2, table["constant"] ** 2 + table["varying"] ** 2, rtol=1e-9)


def test_a_torso_lean_shows_as_the_heads_constant_offset_back_and_down():
    hidden = synthetic_reference(seed=2, phase_frames=PF).hidden_vector
    lean = 7.0
    ref = extended_reference(hidden, Extensions(torso_lean_forward=lean))
    joints = diagnose(ref, hidden).joint_table()
    rest = ref.skeleton.rest_positions()
    height = rest[ref.skeleton.index("head_top"), 1] - rest[0, 1]          # root to head top
    theta = np.radians(lean)
    assert joints.loc["head_top", "mean forward"] == pytest.approx(-100 * height * np.sin(theta), abs=1e-9)
    assert joints.loc["head_top", "mean up"] == pytest.approx(100 * height * (1 - np.cos(theta)), abs=1e-9)
    assert joints.loc["head_top", "varying"] < 1e-9
    assert joints.loc["l_ankle", "rms"] < 1e-9                      # the legs do not lean


@pytest.mark.parametrize("extensions, name", [
    (Extensions(arm_lag=0.1), "arm_lag"),
    (Extensions(crossing_lead=5.0), "crossing_lead"),
    (Extensions(pelvis_sway_cos=-0.03, pelvis_sway_sin=0.01), "pelvis_sway"),
    (Extensions(arm_swing_difference=15.0), "arm_asymmetry"),
])
def test_the_extension_that_made_the_walk_ranks_first_and_its_refit_finds_it(extensions, name):
    hidden = synthetic_reference(seed=5, phase_frames=PF).hidden_vector
    ref = extended_reference(hidden, extensions)
    before = float(WalkObjective(ref)(hidden))
    assert before > 0
    drops = first_order_drops(ref, hidden)
    assert drops.index[0] == name and drops.iloc[0] > 0.5 * before
    model, x, fun = refit(ref, hidden, target=name)
    assert model == ModelSpec([name]) and fun < 1e-3 * before
    found = dict(zip(model.names[14:], x[14:]))
    for component, value in found.items():
        assert value == pytest.approx(getattr(extensions, component), abs=0.02 * max(1.0, abs(value)))


def test_ranking_a_fitted_extended_model_leaves_out_its_own_extensions():
    hidden = synthetic_reference(seed=6, phase_frames=PF).hidden_vector
    ref = extended_reference(hidden, Extensions(arm_lag=0.12, torso_lean_forward=4.0))
    model = ModelSpec(["arm_lag"])
    _, x, fun = refit(ref, hidden, target=model)
    table = rank_extensions(ref, x, model, refit_each=True)
    assert "arm_lag" not in table.index and table.index[0] == "torso_lean"
    assert table.loc["torso_lean", "fitted drop (m²)"] == pytest.approx(fun, rel=0.05)
    assert fun == pytest.approx(float(WalkObjective(ref, model=model)(x)))


def test_the_target_gap_of_a_walk_without_a_recording_is_empty():
    assert target_gap(synthetic_reference(seed=0)).empty


@pytest.mark.data
def test_the_ik_pose_lands_on_the_recorded_limb_joints_and_near_the_head(cmu_dir):
    from walkfit.mocap import load_reference

    gap = target_gap(load_reference(cmu_dir / "07_01.bvh"))
    assert max(gap[["elbows", "wrists", "ankles", "feet"]]) < 1.0     # mm
    assert 0.0 < gap["head"] < 10.0
