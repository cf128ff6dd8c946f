"""Heading normalisation and retargeting to LOA1 on the real clips."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from test_mocap_clips import STYLISED_CLIPS, STYLISED_MISSING, WALKING_CLIPS, available, clip
from walkfit.errors import MocapFormatError
from walkfit.mocap import (
    Motion,
    find_correspondence,
    loa1_positions,
    measure_limbs,
    normalise_heading,
    retarget_to_loa1,
)
from walkfit.mocap._retarget import LIMB_JOINTS, kabsch, minimal_rotation
from walkfit.walk import LOA1_JOINTS, Skeleton, forward_kinematics

ARMS = ("l_shoulder", "l_elbow", "l_wrist", "r_shoulder", "r_elbow", "r_wrist")
_cache = {}


def retargeted(cmu_dir, name):
    if name not in _cache:
        _cache[name] = retarget_to_loa1(normalise_heading(clip(str(cmu_dir), name)))
    return _cache[name]


def turned(motion, degrees, shift):
    """The clip turned about +Y and moved: what a capture in another room would give."""
    yaw = Rotation.from_euler("y", degrees, degrees=True).as_matrix()
    rot = motion.local_rotations.copy()
    rot[:, 0] = yaw @ rot[:, 0]
    return Motion(motion.skeleton, motion.root_positions @ yaw.T + shift, rot, motion.frame_rate)


# --- heading ----------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["07_01.bvh", available("35_01.amc", "07_05.amc")])
def test_heading_walks_along_z_from_the_origin(cmu_dir, name):
    m = normalise_heading(clip(str(cmu_dir), name))
    root = m.root_positions
    assert np.allclose(root[0, [0, 2]], 0) and abs(root[-1, 0]) < 1e-9 and root[-1, 2] > 1.0
    lowest = m.positions()[..., 1].min(axis=1)
    assert abs(np.percentile(lowest, 5)) < 1e-9
    # the walker faces where it walks: the left hip is on +x (H-Anim: +X is the walker's left)
    t = loa1_positions(m)
    assert np.mean(t[:, LOA1_JOINTS.index("l_hip"), 0] > t[:, LOA1_JOINTS.index("r_hip"), 0]) > 0.99


def test_heading_does_not_depend_on_where_the_clip_was_captured(cmu_dir):
    m = clip(str(cmu_dir), available("08_01.amc", "08_07.amc"))
    a = normalise_heading(m).positions()
    b = normalise_heading(turned(m, 137.0, np.array([3.0, 0.2, -5.0]))).positions()
    assert np.abs(a - b).max() < 1e-9


# --- correspondences and positions ------------------------------------------------------------

def test_correspondences_on_both_formats(cmu_dir):
    bvh = clip(str(cmu_dir), available("08_01.bvh", "08_07.bvh")).skeleton
    amc = clip(str(cmu_dir), available("08_01.amc", "08_07.amc")).skeleton
    ib, ia = find_correspondence(bvh), find_correspondence(amc)
    assert bvh.names[ib["l_knee"]] == "LeftLeg" and amc.names[ia["l_knee"]] == "ltibia"
    assert bvh.names[ib["head_top"]] == "Head_End" and amc.names[ia["head_top"]] == "head_end"
    assert amc.names[ia["l_wrist"]] == "lwrist" and bvh.names[ib["l_wrist"]] == "LeftHand"


def test_loa1_positions_are_the_mocap_joints(cmu_dir):
    m = clip(str(cmu_dir), "07_05.amc")
    pos = m.positions()
    t = loa1_positions(m)
    names = m.skeleton.names
    assert np.array_equal(t[:, LOA1_JOINTS.index("l_ankle")], pos[:, names.index("lfoot")])
    assert np.array_equal(t[:, LOA1_JOINTS.index("r_wrist")], pos[:, names.index("rwrist")])
    mid = 0.5 * (pos[:, names.index("rfoot")] + pos[:, names.index("rtoes")])
    assert np.allclose(t[:, LOA1_JOINTS.index("r_midtarsal")], mid)


def test_skeleton_without_legs_is_refused():
    sk = Skeleton(("Hips", "Spine"), [-1, 0], [[0, 0, 0], [0, 0.3, 0]])
    m = Motion(sk, np.zeros((3, 3)), np.tile(np.eye(3), (3, 2, 1, 1)), 120.0, "<upload a.bvh>")
    with pytest.raises(MocapFormatError, match="l_knee"):
        loa1_positions(m)


# --- inverse kinematics ------------------------------------------------------------------------

@pytest.mark.parametrize("name", WALKING_CLIPS)
def test_limb_joints_land_within_a_millimetre(cmu_dir, name):
    r = retargeted(cmu_dir, name)
    res = r.max_residual()
    for joint in LIMB_JOINTS + ARMS + ("HumanoidRoot", "sacroiliac"):
        assert res[joint] <= 0.001, (joint, res[joint])
    # the head nods on a neck LOA1 lacks: its top lands within 2 mm on average, 15 mm at worst
    assert res["head_top"] <= 0.015
    assert r.residual[:, LOA1_JOINTS.index("head_top")].mean() <= 0.002


@pytest.mark.parametrize("name", STYLISED_CLIPS or STYLISED_MISSING)
def test_stylised_clips_legs_exact_arms_close(cmu_dir, name):
    res = retargeted(cmu_dir, name).max_residual()
    assert max(res[j] for j in LIMB_JOINTS) <= 0.001
    assert max(res[j] for j in ARMS) <= 0.005  # the clavicles move in these dances


@pytest.mark.parametrize("name", ["07_01.bvh", available("02_01.amc", "07_05.amc")])
def test_retargeted_is_consistent_forward_kinematics(cmu_dir, name):
    r = retargeted(cmu_dir, name)
    pos, _ = forward_kinematics(r.skeleton, r.local_rotations, r.root_positions)
    assert np.allclose(pos, r.positions)
    assert np.allclose(np.linalg.norm(pos - r.targets, axis=-1), r.residual)
    det = np.linalg.det(r.local_rotations)
    assert np.allclose(det, 1.0)
    assert r.skeleton.names == LOA1_JOINTS
    # the retargeted legs keep their lengths: thigh of the LOA1 skeleton = the performer's femur
    femur = clip(str(cmu_dir), name).skeleton
    knee = "LeftLeg" if name.endswith(".bvh") else "ltibia"
    assert np.isclose(r.skeleton.bone_lengths()[LOA1_JOINTS.index("l_knee")],
                      femur.bone_lengths()[femur.index(knee)], atol=1e-9)


def test_measured_limbs_match_the_skeleton(cmu_dir):
    m = clip(str(cmu_dir), available("08_01.amc", "08_07.amc"))
    limbs = measure_limbs(loa1_positions(normalise_heading(m)))
    sk = m.skeleton
    thigh = np.mean([sk.bone_lengths()[sk.index(b)] for b in ("ltibia", "rtibia")])
    assert np.isclose(limbs.thigh, thigh)
    assert 0.02 < limbs.ankle_height < 0.15 and 0.05 < limbs.foot < 0.2
    assert 1.4 < limbs.standing_root_height + limbs.spine + limbs.neck + limbs.head < 2.1


@pytest.mark.parametrize("name", ["07_01.bvh", "08_07.bvh"])
def test_measured_lateral_offsets_are_the_clips_means(cmu_dir, name):
    m = normalise_heading(clip(str(cmu_dir), name))
    t = loa1_positions(m)
    limbs = measure_limbs(t)
    J = {n: i for i, n in enumerate(LOA1_JOINTS)}
    # body frame written out here: root origin, x = the clip's mean right-hip -> left-hip direction
    across = np.mean(t[:, J["l_hip"]] - t[:, J["r_hip"]], axis=0)
    across[1] = 0.0
    across /= np.linalg.norm(across)

    def out(side, joint):       # outwards lateral coordinate per frame
        sign = 1.0 if side == "l" else -1.0
        return sign * ((t[:, J[f"{side}_{joint}"]] - t[:, J["HumanoidRoot"]]) @ across)

    def mean_diff(a, b):
        return np.mean([np.mean(out(s, b) - out(s, a)) for s in "lr"])

    assert limbs.knee_inset == pytest.approx(-mean_diff("hip", "knee"), abs=1e-12)
    assert limbs.ankle_inset == pytest.approx(-mean_diff("hip", "ankle"), abs=1e-12)
    assert limbs.elbow_outset == pytest.approx(mean_diff("shoulder", "elbow"), abs=1e-12)
    assert limbs.wrist_outset == pytest.approx(mean_diff("elbow", "wrist"), abs=1e-12)
    # a real walker: feet nearer the midline than the hips, elbows further out than the shoulders
    assert 0.01 < limbs.ankle_inset < 0.08 and 0.005 < limbs.elbow_outset < 0.06
    # the measurement does not depend on where the clip was captured or which way it faces
    again = measure_limbs(loa1_positions(turned(m, 70.0, [3.0, 0.0, -2.0])))
    for f in ("knee_inset", "ankle_inset", "elbow_outset", "wrist_outset"):
        assert getattr(again, f) == pytest.approx(getattr(limbs, f), abs=1e-9), f


def test_kabsch_and_minimal_rotation_recover_rotations():
    rng = np.random.default_rng(3)
    rots = Rotation.random(20, random_state=rng).as_matrix()
    rest = rng.normal(size=(4, 3))
    seen = np.einsum("fij,cj->fci", rots, rest)
    assert np.allclose(kabsch(rest, seen), rots)
    a, b = rng.normal(size=(50, 3)), rng.normal(size=(50, 3))
    b[0] = -a[0]  # opposite directions: a half turn
    r = minimal_rotation(a, b)
    got = np.einsum("fij,fj->fi", r, a)
    assert np.allclose(got / np.linalg.norm(got, axis=1, keepdims=True),
                       b / np.linalg.norm(b, axis=1, keepdims=True))
    assert np.allclose(np.linalg.det(r), 1)


def test_walking_on_the_spot_turns_by_the_facing_direction(cmu_dir):
    m = turned(clip(str(cmu_dir), available("35_01.amc", "07_05.amc")), 90.0, np.zeros(3))
    root = m.root_positions.copy()
    root[:, [0, 2]] = root[:1, [0, 2]]  # a treadmill: the root does not travel
    still = Motion(m.skeleton, root, m.local_rotations, m.frame_rate)
    out = normalise_heading(still)
    facing = (out.local_rotations[:, 0] @ np.array([0.0, 0.0, 1.0])).mean(axis=0)
    assert facing[2] > 0.9 and abs(facing[0]) < 0.1
