"""The procedural walk generator: geometry of the attributes, clamping, mirroring, sampling, batching.

The geometric tests that take the ``cycles`` fixture run on the generator's cycles and on the
reference model's (``walkfit.walk._walk_model``) alike.

Tolerances: positions to 1e-9 m where a rule holds exactly by construction, 1 mm where an attribute
is read back from the output, angles to 0.1 degree, sampled/batched vs full to 1e-12.
"""
from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from walkfit.errors import WalkfitError
from walkfit.walk import (
    DEFAULT_PHASE_FRAMES,
    PhaseFrames,
    WalkAttributes,
    ankle_path_control_points,
    bounds,
    cubic_bezier,
    default_attributes,
)
from walkfit.walk import _walk_model as walk_model
from walkfit.walk._generator import (
    ARM_CENTRE_DEG,
    ELBOW_GAIN,
    ELBOW_REST_DEG,
    KEY_REACH,
    WalkCycle,
    ease,
    generate_cycle,
    generate_positions,
    generate_root_relative,
)
from walkfit.walk._skeleton import (
    LOA1_MIRROR,
    LimbLengths,
    default_skeleton,
    forward_kinematics,
    limb_lengths,
    loa1_skeleton,
)

SK = default_skeleton()
J = {name: i for i, name in enumerate(SK.names)}
PF = PhaseFrames(20, 9, 23)            # deliberately unequal phases
SMALL_LIMBS = LimbLengths(0.38, 0.36, 0.07, 0.12, 0.08, 0.06, 0.45, 0.11, 0.11, 0.17, 0.06, 0.27,
                          0.23)
SKELETONS = [SK, loa1_skeleton(SMALL_LIMBS)]


def natural_vectors(skeleton, n, seed):
    """Vectors spread over a natural region of the box (lengths scaled by L)."""
    rng = np.random.default_rng(seed)
    L = limb_lengths(skeleton).leg_length
    lo = np.array([0.35 * L, 0.06 * L, 0, 5, 3, 1.0, -0.10 * L, 0.0, 0.0, 0.0, -0.15 * L, -0.03 * L,
                   0.0, -0.03 * L])
    hi = np.array([0.75 * L, 0.20 * L, 90, 28, 22, 2.0, 0.0, 0.08 * L, 0.08 * L, 0.06 * L, 0.0, 0.0,
                   0.15 * L, 0.0])
    return rng.uniform(lo, hi, size=(n, 14))


def box_vectors(skeleton, n, seed):
    rng = np.random.default_rng(seed)
    lo, hi = bounds(limb_lengths(skeleton).leg_length)
    return rng.uniform(lo, hi, size=(n, 14))


def reachable_cycles(skeleton, pf=PF, n=40, seed=0):
    """Cycles of natural and whole-box vectors that needed no clamp (at least 15 of them)."""
    vecs = np.concatenate([natural_vectors(skeleton, n, seed), box_vectors(skeleton, 200, seed + 1)])
    cycles = [generate_cycle(v, pf, skeleton) for v in vecs]
    good = [c for c in cycles if not c.any_unreachable]
    assert len(good) >= 15, f"only {len(good)} reachable vectors; the natural region should be"
    return good


def model_cycle(cycle):
    """The reference model's cycle of the same attributes, with the WalkCycle fields the tests read."""
    limbs = limb_lengths(cycle.skeleton)
    m = walk_model.walk_cycle(cycle.attributes, cycle.phase_frames, limbs)
    return SimpleNamespace(positions=m.positions, local_rotations=m.local_rotations,
                           unreachable=m.clamped, any_unreachable=bool(m.clamped.any()),
                           skeleton=cycle.skeleton, phase_frames=cycle.phase_frames,
                           attributes=cycle.attributes)


@pytest.fixture(scope="module", params=[(k, source) for k in range(len(SKELETONS))
                                        for source in ("kernel", "model")],
                ids=["default-kernel", "default-model", "small-kernel", "small-model"])
def cycles(request):
    """Reachable cycles from the generator (the kernel) or from the reference model."""
    index, source = request.param
    good = reachable_cycles(SKELETONS[index], seed=10 * index)
    return good if source == "kernel" else [model_cycle(c) for c in good[:20]]


def sagittal_angle(top, bottom):
    """Angle (degrees) of the line top -> bottom with the downward vertical, positive forward."""
    d = bottom - top
    return np.degrees(np.arctan2(d[..., 2], -d[..., 1]))


def steps(pf):
    return pf.step_frames, pf.n1, pf.n1 + pf.n2


# ---------------------------------------------------------------------------------------------
# Geometry of every attribute
# ---------------------------------------------------------------------------------------------

def test_bone_lengths_are_constant_at_every_frame_even_when_clamped():
    for sk in SKELETONS:
        vecs = np.concatenate([natural_vectors(sk, 10, 1), box_vectors(sk, 20, 2)])
        pos, _ = generate_positions(vecs, PF, sk)
        bones = np.linalg.norm(pos[:, :, 1:] - pos[:, :, sk.parents[1:]], axis=-1)
        np.testing.assert_allclose(bones, np.broadcast_to(sk.bone_lengths()[1:], bones.shape),
                                   atol=1e-9)


def test_stance_ankle_is_fixed_on_the_ground_from_heel_strike_to_heel_rise(cycles):
    for c in cycles:
        sk, pf = c.skeleton, c.phase_frames
        N, k2, k3 = steps(pf)
        ah = limb_lengths(sk).ankle_height
        P = c.positions
        # right foot: stance through phase 1 of the left step (K1_left .. K2_left)
        r = P[: k2 + 1, J["r_ankle"]]
        np.testing.assert_allclose(r - r[0], 0.0, atol=1e-9)
        np.testing.assert_allclose(r[:, 1], ah, atol=1e-9)
        # left foot: lands at K2_left and stays until K2_right (double support, phase 3, next phase 1)
        left = P[k2: N + k2 + 1, J["l_ankle"]]
        np.testing.assert_allclose(left - left[0], 0.0, atol=1e-9)
        np.testing.assert_allclose(left[:, 1], ah, atol=1e-9)
        np.testing.assert_allclose(P[k2: N + k2 + 1, J["l_toe"], 1], 0.0, atol=1e-9)
        # during the rear foot's roll the toe base stays where it was
        toe = P[k2: k3 + 1, J["r_toe"]]
        np.testing.assert_allclose(toe - toe[0], 0.0, atol=1e-9)
        np.testing.assert_allclose(toe[:, 1], 0.0, atol=1e-9)


def test_landing_ankle_is_step_length_ahead_at_heel_strike(cycles):
    for c in cycles:
        N, k2, _ = steps(c.phase_frames)
        S = c.attributes.step_length
        P = c.positions
        assert P[k2, J["l_ankle"], 2] - P[k2, J["r_ankle"], 2] == pytest.approx(S, abs=1e-3)
        assert P[N + k2, J["r_ankle"], 2] - P[N + k2, J["l_ankle"], 2] == pytest.approx(S, abs=1e-3)
        # the root advances S per step
        assert P[N, 0, 2] - P[0, 0, 2] == pytest.approx(S, abs=1e-9)


def test_forward_angle_is_the_rear_leg_angle_at_heel_strike(cycles):
    for c in cycles:
        N, k2, _ = steps(c.phase_frames)
        P = c.positions
        aF = c.attributes.forward_angle
        rear = sagittal_angle(P[k2, J["r_hip"]], P[k2, J["r_ankle"]])
        assert -rear == pytest.approx(aF, abs=0.1)
        rear_r = sagittal_angle(P[N + k2, J["l_hip"]], P[N + k2, J["l_ankle"]])
        assert -rear_r == pytest.approx(aF, abs=0.1)


def test_backward_angle_is_the_front_leg_angle_at_toe_off(cycles):
    for c in cycles:
        N, _, k3 = steps(c.phase_frames)
        P = c.positions
        aB = c.attributes.backward_angle
        assert sagittal_angle(P[k3, J["l_hip"]], P[k3, J["l_ankle"]]) == pytest.approx(aB, abs=0.1)
        assert sagittal_angle(P[N + k3, J["r_hip"]], P[N + k3, J["r_ankle"]]) == pytest.approx(aB, abs=0.1)


def test_stance_leg_is_vertical_at_k1(cycles):
    for c in cycles:
        N = c.phase_frames.step_frames
        P = c.positions
        assert sagittal_angle(P[0, J["r_hip"]], P[0, J["r_ankle"]]) == pytest.approx(0.0, abs=0.1)
        assert sagittal_angle(P[N, J["l_hip"]], P[N, J["l_ankle"]]) == pytest.approx(0.0, abs=0.1)


def test_peak_swing_height_is_step_height(cycles):
    checked = 0
    for c in cycles:
        a = c.attributes
        N, k2, k3 = steps(c.phase_frames)
        ah = limb_lengths(c.skeleton).ankle_height
        P = c.positions
        peak_y = ah + a.step_height
        lift_y = P[k3, J["r_ankle"], 1]
        # the curves stay below the peak when every control point does (convex hull)
        hull = [lift_y, lift_y + a.lift_cp[1], peak_y + a.peak1_cp[1], peak_y + a.peak2_cp[1],
                ah + a.land_cp[1], ah]
        assert P[0, J["l_ankle"], 1] == pytest.approx(peak_y, abs=1e-9)  # at K1, over the stance ankle
        assert P[0, J["l_ankle"], 2] == pytest.approx(P[0, J["r_ankle"], 2], abs=1e-9)
        if max(hull) <= peak_y:
            checked += 1
            assert P[:, J["l_ankle"], 1].max() - ah == pytest.approx(a.step_height, abs=1e-3)
            assert P[:, J["r_ankle"], 1].max() - ah == pytest.approx(a.step_height, abs=1e-3)
    assert checked >= 5


def test_shoulder_swing_range_is_the_arm_waving_angle_opposite_to_the_legs(cycles):
    for c in cycles:
        N, k2, _ = steps(c.phase_frames)
        P = c.positions
        A = c.attributes.arm_angle
        for side in "lr":
            ang = sagittal_angle(P[:, J[f"{side}_shoulder"]], P[:, J[f"{side}_elbow"]])
            assert ang.max() - ang.min() == pytest.approx(A, abs=0.1)
        if A > 1.0:
            left = sagittal_angle(P[:, J["l_shoulder"]], P[:, J["l_elbow"]])
            centre = ARM_CENTRE_DEG          # the swing is centred behind the vertical
            # most forward when the right foot lands, most backward when the left foot lands
            assert left[N + k2] == pytest.approx(centre + A / 2, abs=1e-6)
            assert left[k2] == pytest.approx(centre - A / 2, abs=1e-6)
            assert left.max() == pytest.approx(left[N + k2], abs=1e-9)
            assert left.min() == pytest.approx(left[k2], abs=1e-9)


def test_elbows_flex_forward_and_more_when_the_arm_is_forward():
    c = generate_cycle(default_attributes(), PF)
    P = c.positions
    upper = sagittal_angle(P[:, J["l_shoulder"]], P[:, J["l_elbow"]])
    fore = sagittal_angle(P[:, J["l_elbow"]], P[:, J["l_wrist"]])
    flexion = fore - upper
    assert (flexion > 0).all()
    assert flexion[np.argmax(upper)] > flexion[np.argmin(upper)]
    # the documented rule: ELBOW_REST_DEG at the rearmost, plus ELBOW_GAIN per degree ahead of it
    np.testing.assert_allclose(flexion, ELBOW_REST_DEG + ELBOW_GAIN * (upper - upper.min()), atol=1e-6)


def test_the_arm_swing_is_centred_behind_the_vertical():
    c = generate_cycle(default_attributes(), PF)
    P = c.positions
    for side in "lr":
        upper = sagittal_angle(P[:, J[f"{side}_shoulder"]], P[:, J[f"{side}_elbow"]])
        assert 0.5 * (upper.max() + upper.min()) == pytest.approx(ARM_CENTRE_DEG, abs=1e-6)
    assert ARM_CENTRE_DEG < 0


def swing_curve_world(c):
    """Control points of the left foot's phase-1 curve in world coordinates, from the attributes."""
    a = c.attributes
    ah = limb_lengths(c.skeleton).ankle_height
    z0 = c.positions[0, J["r_ankle"], 2]
    peak = np.array([z0, ah + a.step_height])
    land = np.array([z0 + a.step_length, ah])
    return ankle_path_control_points([0, 0], peak, land, a.lift_cp, a.peak1_cp, a.peak2_cp, a.land_cp)[1]


def test_ease_exponent_one_is_uniform_progress_along_the_bezier_parameter():
    v = default_attributes().to_vector()
    v[5] = 1.0
    c = generate_cycle(v, PF)
    assert not c.any_unreachable
    t = np.arange(PF.n1) / PF.n1
    want = cubic_bezier(swing_curve_world(c), t)
    got = c.positions[: PF.n1, J["l_ankle"]][:, [2, 1]]
    np.testing.assert_allclose(got, want, atol=1e-9)


def test_larger_ease_exponent_is_slower_at_the_ends_faster_in_the_middle():
    v = default_attributes().to_vector()
    v[5] = 1.8
    c = generate_cycle(v, PF)
    t = np.arange(PF.n1) / PF.n1
    want = cubic_bezier(swing_curve_world(c), ease(t, 1.8))
    ok = ~c.unreachable[: PF.n1]          # late swing may need a clamp at this exponent
    assert ok.sum() >= PF.n1 - 6
    np.testing.assert_allclose(c.positions[: PF.n1, J["l_ankle"]][ok][:, [2, 1]], want[ok], atol=1e-9)
    np.testing.assert_allclose(ease(t, 1.0), t, atol=1e-15)
    u = ease(t, 1.8)
    assert (u[1:4] < t[1:4]).all() and (u[-4:] > t[-4:]).all()
    assert np.diff(u).max() > np.diff(t).max()


def test_the_swing_ends_where_it_started_the_next_step():
    """Phase 3's curve ends at the peak of K1 and starts at the rear ankle's K3 position."""
    for c in reachable_cycles(SK, n=10, seed=5)[:5]:
        N, _, k3 = steps(c.phase_frames)
        P = c.positions
        a = c.attributes
        ah = limb_lengths(c.skeleton).ankle_height
        # at K1_right the right ankle is at the peak, over the left (stance) ankle
        assert P[N, J["r_ankle"], 1] == pytest.approx(ah + a.step_height, abs=1e-9)
        assert P[N, J["r_ankle"], 2] == pytest.approx(P[N, J["l_ankle"], 2], abs=1e-9)
        # the last frame of phase 3 is close to the peak
        assert np.linalg.norm(P[N - 1, J["r_ankle"]] - P[N, J["r_ankle"]]) < 0.05


# ---------------------------------------------------------------------------------------------
# Clamping: never NaN, always flagged
# ---------------------------------------------------------------------------------------------

def test_a_step_too_long_for_the_leg_is_clamped_and_flagged():
    v = default_attributes().to_vector()
    L = limb_lengths(SK).leg_length
    v[0] = 1.9 * L         # step length near 2L
    v[3] = 10.0            # with a small forward angle the front foot cannot reach the ground
    c = generate_cycle(v, PF)
    assert np.isfinite(c.positions).all() and np.isfinite(c.local_rotations).all()
    assert c.unreachable[PF.n1]          # heel strike
    bones = np.linalg.norm(c.positions[:, 1:] - c.positions[:, SK.parents[1:]], axis=-1)
    np.testing.assert_allclose(bones, np.broadcast_to(SK.bone_lengths()[1:], bones.shape), atol=1e-9)
    # the clamped leg is (almost) straight in the sagittal plane and points at its target
    hip_ankle = c.positions[PF.n1, J["l_ankle"]] - c.positions[PF.n1, J["l_hip"]]
    assert np.hypot(hip_ankle[1], hip_ankle[2]) == pytest.approx(limb_lengths(SK).sagittal_leg_length,
                                                                 abs=1e-4)
    _, flag = generate_positions(v, PF, SK, frames=[3])     # flag seen even when K2 is not sampled
    assert bool(flag)
    _, ok = generate_positions(default_attributes().to_vector(), PF, SK, frames=[3])
    assert not bool(ok)


def test_flag_of_generate_positions_covers_the_cycle_flags():
    vecs = np.concatenate([natural_vectors(SK, 20, 7), box_vectors(SK, 20, 8)])
    _, flags = generate_positions(vecs, PF, SK)
    per_cycle = np.array([generate_cycle(v, PF, SK).any_unreachable for v in vecs])
    np.testing.assert_array_equal(flags, per_cycle)
    assert flags.any() and not flags.all()


_LO, _HI = bounds(limb_lengths(SK).leg_length)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.tuples(*[st.floats(float(lo), float(hi), allow_nan=False) for lo, hi in zip(_LO, _HI)]),
       st.tuples(st.integers(2, 40), st.integers(2, 40), st.integers(2, 40)))
def test_every_vector_in_the_box_gives_finite_output(vector, pf):
    pf = PhaseFrames(*pf)
    v = np.array(vector)
    c = generate_cycle(v, pf, SK)
    assert np.isfinite(c.positions).all()
    assert np.isfinite(c.local_rotations).all()
    assert c.unreachable.dtype == bool
    bones = np.linalg.norm(c.positions[:, 1:] - c.positions[:, SK.parents[1:]], axis=-1)
    np.testing.assert_allclose(bones, np.broadcast_to(SK.bone_lengths()[1:], bones.shape), atol=1e-9)
    pos, _ = generate_positions(v, pf, SK, frames=[0, pf.cycle_frames - 1])
    assert np.isfinite(pos).all()


def test_out_of_range_but_finite_vectors_are_finite_and_non_finite_ones_raise():
    v = default_attributes().to_vector()
    v[5] = -3.0          # ease exponent outside [1, 10]
    v[0] = 50.0          # absurd step
    pos, flag = generate_positions(v, PF, SK)
    assert np.isfinite(pos).all() and bool(flag)
    v[1] = np.nan
    with pytest.raises(ValueError, match="step_height"):
        generate_positions(v, PF, SK)


# ---------------------------------------------------------------------------------------------
# Mirroring, sampling, batching, FK
# ---------------------------------------------------------------------------------------------

def test_right_step_is_the_left_step_mirrored_half_a_cycle_later(cycles):
    mirror = list(LOA1_MIRROR)
    for c in cycles[:5]:
        N = c.phase_frames.step_frames
        P = c.positions
        left, right = P[:N], P[N:]
        expected = left[:, mirror] * [-1, 1, 1] + [0, 0, c.attributes.step_length]
        np.testing.assert_allclose(right, expected, atol=1e-12)
        # and the mirrored rotations: same x-rotation with left and right swapped
        R = c.local_rotations
        np.testing.assert_allclose(R[N:], R[:N][:, mirror], atol=1e-12)


def test_the_cycle_closes_smoothly():
    c = generate_cycle(default_attributes(), PF)
    P = c.positions
    S = c.attributes.step_length
    steps_inside = np.linalg.norm(np.diff(P, axis=0), axis=-1).max()
    wrap = np.linalg.norm(P[0] + [0, 0, 2 * S] - P[-1], axis=-1).max()
    half = np.linalg.norm(P[PF.step_frames] - P[PF.step_frames - 1], axis=-1).max()
    assert wrap <= 1.5 * steps_inside and half <= 1.5 * steps_inside
    assert steps_inside < 0.06       # 6 cm per frame at most (7 m/s at 120 fps)


@pytest.mark.parametrize("sk", SKELETONS, ids=["default", "small"])
def test_sampled_and_batched_evaluation_equal_full_generation(sk):
    rng = np.random.default_rng(42)
    vecs = np.concatenate([natural_vectors(sk, 5, 3), box_vectors(sk, 3, 4)])
    F = PF.cycle_frames
    frames = rng.integers(0, F, size=13)          # unsorted, with repeats likely
    frames[0] = F - 1
    joints = [14, 4, 9, 17, 20, 0, 6, 11, 16]
    full = [generate_cycle(v, PF, sk) for v in vecs]
    batch, flags = generate_positions(vecs, PF, sk, frames=frames, joints=joints)
    assert batch.shape == (len(vecs), len(frames), len(joints), 3)
    for b, c in enumerate(full):
        np.testing.assert_allclose(batch[b], c.positions[frames][:, joints], rtol=0, atol=1e-12)
        single, _ = generate_positions(vecs[b], PF, sk, frames=frames, joints=joints)
        np.testing.assert_allclose(single, c.positions[frames][:, joints], rtol=0, atol=1e-12)
        everything, flag = generate_positions(vecs[b], PF, sk)
        np.testing.assert_allclose(everything, c.positions, rtol=0, atol=1e-12)
        assert bool(flag) == c.any_unreachable
        assert flags[b] or not c.unreachable[frames].any()
    names, _ = generate_positions(vecs[0], PF, sk, frames=[5], joints=["head_top", "l_ankle"])
    np.testing.assert_allclose(names[0], full[0].positions[5, [14, 4]], atol=1e-12)
    # only arms, only legs: the same values as with everything
    arms, _ = generate_positions(vecs, PF, sk, frames=frames, joints=[17, 20])
    legs, _ = generate_positions(vecs, PF, sk, frames=frames, joints=[4])
    np.testing.assert_allclose(arms, batch[:, :, [3, 4]], atol=1e-12)
    np.testing.assert_allclose(legs, batch[:, :, [1]], atol=1e-12)


@pytest.mark.parametrize("sk", SKELETONS, ids=["default", "small"])
def test_positions_are_forward_kinematics_of_the_returned_rotations(sk):
    for v in np.concatenate([natural_vectors(sk, 3, 9), box_vectors(sk, 3, 10)]):
        c = generate_cycle(v, PF, sk)
        R = c.local_rotations
        np.testing.assert_allclose(R @ np.swapaxes(R, -1, -2), np.broadcast_to(np.eye(3), R.shape),
                                   atol=1e-12)
        np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
        pos, _ = forward_kinematics(c.skeleton, R, c.root_positions)
        np.testing.assert_allclose(pos, c.positions, rtol=0, atol=1e-12)


# ---------------------------------------------------------------------------------------------
# It looks like a walk
# ---------------------------------------------------------------------------------------------

def knee_offsets(P, side):
    """Signed distance of the knee ahead of the hip-ankle line (sagittal plane), metres."""
    hip, knee, ank = P[:, J[f"{side}_hip"]], P[:, J[f"{side}_knee"]], P[:, J[f"{side}_ankle"]]
    d = ank - hip
    n = np.stack([-d[:, 1], d[:, 2]], -1) / np.linalg.norm(d[:, 1:], axis=-1)[:, None]  # forward normal
    return ((knee - hip)[:, [2, 1]] * n).sum(-1)


def test_default_walk_looks_like_a_walk():
    c = generate_cycle(default_attributes(), DEFAULT_PHASE_FRAMES)
    assert not c.any_unreachable
    P = c.positions
    limbs = limb_lengths(SK)
    root_y = P[:, 0, 1]
    # the root rises and falls by a few centimetres, a bit below its standing height
    assert 0.02 <= root_y.max() - root_y.min() <= 0.08
    assert root_y.max() < limbs.standing_root_height
    # it moves forward all the time, at a walking speed
    assert (np.diff(P[:, 0, 2]) > 0).all()
    speed = 2 * c.attributes.step_length / c.duration
    assert 0.8 <= speed <= 1.8
    # knees never bend backwards; the swing knee bends a lot more than the stance knee
    for side in "lr":
        assert knee_offsets(P, side).min() >= -1e-9
    hip, knee, ank = P[:, J["l_hip"]], P[:, J["l_knee"]], P[:, J["l_ankle"]]
    flex = np.degrees(np.arccos(np.clip(((knee - hip) * (ank - knee)).sum(-1)
                                        / limbs.thigh / limbs.shank, -1, 1)))
    assert 35 <= flex.max() <= 75 and 0 <= flex.min() <= 25
    # feet never go below the ground
    for joint in ("l_ankle", "r_ankle"):
        assert P[:, J[joint], 1].min() >= limbs.ankle_height - 1e-9
    for joint in ("l_toe", "r_toe", "l_midtarsal", "r_midtarsal"):
        assert P[:, J[joint], 1].min() >= -1e-9
    # torso and head upright above the root; hands in antiphase with the feet
    np.testing.assert_allclose(P[:, J["head_top"], [0, 2]], P[:, 0, [0, 2]], atol=1e-12)
    lw = P[:, J["l_wrist"], 2] - P[:, 0, 2]
    la = P[:, J["l_ankle"], 2] - P[:, 0, 2]
    assert np.corrcoef(lw, la)[0, 1] < -0.5


def test_knees_never_bend_backwards_anywhere_reachable(cycles):
    for c in cycles:
        for side in "lr":
            assert knee_offsets(c.positions, side).min() >= -1e-9


# ---------------------------------------------------------------------------------------------
# The WalkCycle record and argument checking
# ---------------------------------------------------------------------------------------------

def test_walk_cycle_record():
    a = default_attributes()
    c = generate_cycle(a, PF, SK, frame_rate=100)
    assert isinstance(c, WalkCycle)
    F = PF.cycle_frames
    assert c.positions.shape == (F, 21, 3) and c.local_rotations.shape == (F, 21, 3, 3)
    assert c.root_positions.shape == (F, 3) and c.unreachable.shape == (F,)
    assert c.key_frames == PF.key_frames and c.key_frames["K1_right"] == PF.step_frames
    assert c.frame_rate == 100.0 and c.duration == pytest.approx(F / 100)
    assert c.skeleton is SK and c.phase_frames == PF and c.attributes == a
    assert generate_cycle(a.to_vector(), tuple(PF)).attributes == a


def test_a_skeleton_is_posed_with_its_own_limb_lengths():
    sk = loa1_skeleton(dataclasses.replace(SMALL_LIMBS))
    c = generate_cycle(default_attributes(sk), PF, sk)
    bones = np.linalg.norm(c.positions[:, 1:] - c.positions[:, sk.parents[1:]], axis=-1)
    np.testing.assert_allclose(bones[0], sk.bone_lengths()[1:], atol=1e-9)
    L = SMALL_LIMBS.sagittal_leg_length
    # at K1 the stance hip is KEY_REACH * (sagittal leg length) above the stance ankle
    assert c.positions[0, J["r_hip"], 1] - c.positions[0, J["r_ankle"], 1] == pytest.approx(KEY_REACH * L)


@pytest.mark.parametrize("kwargs, error, match", [
    (dict(vectors=np.zeros(13)), ValueError, r"shape \(14,\) or \(B, 14\)"),
    (dict(vectors=["a"] * 14), TypeError, "vectors must be an array of numbers"),
    (dict(frames=[0, 104]), ValueError, r"frames: index 104 is outside \[0, 103\]"),
    (dict(frames=[0.5]), TypeError, "frames must be a 1-D sequence of integer"),
    (dict(joints=["nose"]), ValueError, "no joint named 'nose'"),
    (dict(joints=[21]), ValueError, r"joints: index 21 is outside \[0, 20\]"),
    (dict(phase_frames=(20, 1, 23)), ValueError, "n2 = 1"),
    (dict(phase_frames=5), TypeError, "phase_frames must be"),
    (dict(skeleton="adult"), TypeError, "skeleton must be an LOA1 Skeleton"),
])
def test_generate_positions_checks_its_arguments(kwargs, error, match):
    args = dict(vectors=default_attributes().to_vector(), phase_frames=PF, skeleton=SK)
    args.update(kwargs)
    with pytest.raises(error, match=match) as info:
        generate_positions(**args)
    assert isinstance(info.value, WalkfitError)


@pytest.mark.parametrize("rate, error", [(0, ValueError), (-5, ValueError), (np.inf, ValueError),
                                         ("120", TypeError), (True, TypeError)])
def test_generate_cycle_checks_the_frame_rate(rate, error):
    with pytest.raises(error, match="frame_rate"):
        generate_cycle(default_attributes(), PF, frame_rate=rate)


def test_generate_cycle_rejects_bad_attributes():
    v = default_attributes().to_vector().tolist()
    v[4] = float("inf")
    with pytest.raises(ValueError, match="backward_angle"):
        generate_cycle(v, PF)
    with pytest.raises(ValueError, match=r"shape \(14,\)"):
        generate_cycle(v[:5], PF)
    assert isinstance(WalkAttributes.from_vector(default_attributes().to_vector()), WalkAttributes)


def test_large_batches_are_evaluated_in_chunks_with_the_same_result():
    vecs = np.concatenate([natural_vectors(SK, 150, 21), box_vectors(SK, 150, 22)])
    frames = np.arange(0, PF.cycle_frames, 12)
    big, flags = generate_positions(vecs, PF, SK, frames=frames)
    assert big.shape == (300, len(frames), 21, 3) and flags.shape == (300,)
    for b in range(0, 300, 7):
        one, flag = generate_positions(vecs[b], PF, SK, frames=frames)
        np.testing.assert_allclose(big[b], one, rtol=0, atol=1e-12)
        assert flags[b] == flag


@pytest.mark.parametrize("pf", [PF, DEFAULT_PHASE_FRAMES], ids=["unequal", "default"])
def test_a_row_has_the_same_bits_whatever_the_batch_it_is_in(pf):
    # one vector (its Python-float constants), small and odd batches, a batch past one chunk
    lo, hi = bounds(limb_lengths(SK).leg_length)
    rng = np.random.default_rng(31)
    vecs = np.concatenate([natural_vectors(SK, 60, 30), rng.uniform(lo, hi, (120, 14)),
                           rng.uniform(lo - 0.2 * (hi - lo), hi + 0.2 * (hi - lo), (80, 14))])
    F = pf.cycle_frames
    for frames, joints in ((None, None), (range(0, F, 12), [0, 14, 16, 19, 17, 20, 4, 9, 6, 11])):
        whole, flags = generate_positions(vecs, pf, SK, frames=frames, joints=joints)
        for size in (1, 2, 7, 128, 129):
            for b0 in range(0, len(vecs), size if size > 7 else 13):
                part, flag = generate_positions(vecs[b0] if size == 1 else vecs[b0:b0 + size],
                                                pf, SK, frames=frames, joints=joints)
                n = len(np.atleast_1d(flag))
                np.testing.assert_array_equal(part.reshape(whole[b0:b0 + n].shape),
                                              whole[b0:b0 + n])
                np.testing.assert_array_equal(np.atleast_1d(flag), flags[b0:b0 + n])
        rel, rel_flags = generate_root_relative(vecs, pf, SK, frames=frames, joints=joints)
        for size in (1, 2, 7, 128, 129):
            for b0 in range(0, len(vecs), size if size > 7 else 13):
                part, flag = generate_root_relative(vecs[b0:b0 + size], pf, SK, frames=frames,
                                                    joints=joints)
                np.testing.assert_array_equal(part, rel[:, :, b0:b0 + size])
                np.testing.assert_array_equal(flag, rel_flags[b0:b0 + size])


@pytest.mark.parametrize("sk", SKELETONS, ids=["default", "small"])
def test_root_relative_output_is_the_positions_relative_to_the_root(sk):
    vecs = np.concatenate([natural_vectors(sk, 20, 40), box_vectors(sk, 150, 41)])  # 2 chunks
    frames, joints = [0, 7, 30, PF.cycle_frames - 1, 7], [14, 4, 0, 9, 17, 20, 12]
    pos, flags = generate_positions(vecs, PF, sk, frames=frames, joints=joints)
    yz, rel_flags = generate_root_relative(vecs, PF, sk, frames=frames, joints=joints)
    rel = pos - pos[:, :, [joints.index(0)]]
    expected = rel[..., 1:].transpose(3, 1, 2, 0).reshape(2, len(frames) * len(joints), len(vecs))
    np.testing.assert_allclose(yz, expected, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(rel_flags, flags)
    assert generate_root_relative(vecs[:0], PF, sk, frames=frames)[0].shape == (2, 5 * 21, 0)
    with pytest.raises(ValueError, match=r"shape \(B, 14\)"):
        generate_root_relative(vecs[0], PF, sk)


def test_edge_requests():
    v = default_attributes().to_vector()
    pos, flag = generate_positions(v, PF, SK, frames=[])
    assert pos.shape == (0, 21, 3) and not flag
    pos, _ = generate_positions(np.zeros((0, 14)), PF, SK)
    assert pos.shape == (0, PF.cycle_frames, 21, 3)
    full = generate_cycle(v, PF, SK).positions
    pos, _ = generate_positions(v, PF, SK, frames=np.array([7, 3, 7], dtype=np.int32), joints=(4,))
    np.testing.assert_allclose(pos, full[[7, 3, 7]][:, [4]], atol=1e-12)
    pos, _ = generate_positions([v.tolist()], PF, SK, frames=range(0, PF.cycle_frames, 12))
    np.testing.assert_allclose(pos[0], full[::12], atol=1e-12)
    with pytest.raises(TypeError, match="frames must be a 1-D sequence"):
        generate_positions(v, PF, SK, frames=[True, False])
    with pytest.raises(ValueError, match="frames must be a 1-D sequence"):
        generate_positions(v, PF, SK, frames=np.zeros((2, 2), dtype=int))


@pytest.mark.parametrize("scale", [0.8, 1.0, 1.2])
@pytest.mark.parametrize("pf", [(26, 13, 26), (20, 9, 23), (35, 15, 30), (15, 6, 14), (10, 20, 10)])
def test_default_attributes_are_reachable_for_any_performer_and_timing(scale, pf):
    base = LimbLengths.default()
    limbs = LimbLengths(*[getattr(base, f.name) * scale for f in dataclasses.fields(LimbLengths)])
    sk = loa1_skeleton(limbs)
    c = generate_cycle(default_attributes(sk), PhaseFrames(*pf), sk)
    assert not c.any_unreachable


def test_lateral_limb_offsets_are_realised_at_every_frame_with_exact_bones():
    limbs = dataclasses.replace(SMALL_LIMBS, knee_inset=0.04, ankle_inset=0.07, elbow_outset=0.05,
                                wrist_outset=-0.02)
    sk = loa1_skeleton(limbs)
    vecs = natural_vectors(sk, 6, 3)
    for v in vecs:
        c = generate_cycle(v, PF, sk)
        P = c.positions
        for side, out in (("l", 1.0), ("r", -1.0)):
            hip, knee, ankle = (P[:, J[f"{side}_{j}"], 0] for j in ("hip", "knee", "ankle"))
            sh, el, wr = (P[:, J[f"{side}_{j}"], 0] for j in ("shoulder", "elbow", "wrist"))
            np.testing.assert_allclose(out * (hip - knee), limbs.knee_inset, atol=1e-12)
            np.testing.assert_allclose(out * (hip - ankle), limbs.ankle_inset, atol=1e-12)
            np.testing.assert_allclose(out * (el - sh), limbs.elbow_outset, atol=1e-12)
            np.testing.assert_allclose(out * (wr - el), limbs.wrist_outset, atol=1e-12)
        bones = np.linalg.norm(P[:, 1:] - P[:, sk.parents[1:]], axis=-1)
        np.testing.assert_allclose(bones, np.broadcast_to(sk.bone_lengths()[1:], bones.shape), atol=1e-9)
        fk, _ = forward_kinematics(sk, c.local_rotations, c.root_positions)
        np.testing.assert_allclose(fk, P, atol=1e-9)
        if not c.any_unreachable:      # the attributes still read back on the sagittal projection
            N, k2, k3 = steps(PF)
            a = c.attributes
            assert P[k2, J["l_ankle"], 2] - P[k2, J["r_ankle"], 2] == pytest.approx(a.step_length, abs=1e-3)
            assert -sagittal_angle(P[k2, J["r_hip"]], P[k2, J["r_ankle"]]) == pytest.approx(
                a.forward_angle, abs=0.1)
            assert sagittal_angle(P[k3, J["l_hip"]], P[k3, J["l_ankle"]]) == pytest.approx(
                a.backward_angle, abs=0.1)
            arm = sagittal_angle(P[:, J["l_shoulder"]], P[:, J["l_elbow"]])
            assert arm.max() - arm.min() == pytest.approx(a.arm_angle, abs=0.1)
    # sampled positions agree with the cycle on this skeleton
    pos, _ = generate_positions(vecs, PF, sk, frames=[0, 7, 30], joints=["l_ankle", "r_wrist"])
    full = np.stack([generate_cycle(v, PF, sk).positions for v in vecs])
    np.testing.assert_allclose(pos, full[:, [0, 7, 30]][:, :, [J["l_ankle"], J["r_wrist"]]], atol=1e-12)
