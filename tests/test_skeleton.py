"""The LOA1 skeleton, its limb lengths and forward kinematics."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from walkfit.walk._skeleton import (
    LOA1_JOINTS,
    LOA1_MIRROR,
    LimbLengths,
    Skeleton,
    default_skeleton,
    forward_kinematics,
    limb_lengths,
    loa1_skeleton,
)

ARCHITECTURE_ORDER = (
    "HumanoidRoot sacroiliac l_hip l_knee l_ankle l_midtarsal l_toe r_hip r_knee r_ankle "
    "r_midtarsal r_toe vl5 skullbase head_top l_shoulder l_elbow l_wrist r_shoulder r_elbow r_wrist"
).split()


def random_limbs(rng):
    base = LimbLengths.default()
    scale = rng.uniform(0.7, 1.3, size=13)
    return LimbLengths(*[getattr(base, f.name) * s
                         for f, s in zip(dataclasses.fields(LimbLengths), scale)])


def naive_fk(skeleton, local, root):
    """Per-frame recursion written independently (parents looked up by name walk)."""
    J = skeleton.n_joints
    pos = np.zeros((J, 3))
    glob = np.zeros((J, 3, 3))
    for j in range(J):
        p = skeleton.parents[j]
        if p < 0:
            glob[j] = local[j]
            pos[j] = root
        else:
            glob[j] = glob[p].dot(local[j])
            pos[j] = pos[p] + glob[p].dot(skeleton.offsets[j])
    return pos, glob


def test_joint_order_is_the_documented_one():
    assert list(LOA1_JOINTS) == ARCHITECTURE_ORDER
    sk = default_skeleton()
    assert sk.names == LOA1_JOINTS
    assert sk.parents[0] == -1
    assert all(0 <= sk.parents[j] < j for j in range(1, sk.n_joints))
    # hierarchy from WALK_MODEL.md
    parent = {sk.names[j]: sk.names[sk.parents[j]] for j in range(1, sk.n_joints)}
    assert parent["sacroiliac"] == "HumanoidRoot" and parent["vl5"] == "HumanoidRoot"
    assert parent["l_hip"] == "sacroiliac" and parent["r_hip"] == "sacroiliac"
    assert parent["l_ankle"] == "l_knee" and parent["l_toe"] == "l_midtarsal"
    assert parent["skullbase"] == "vl5" and parent["head_top"] == "skullbase"
    assert parent["l_shoulder"] == "vl5" and parent["r_wrist"] == "r_elbow"


def test_default_skeleton_is_an_adult_standing_upright():
    sk = default_skeleton()
    limbs = LimbLengths.default()
    rest = sk.rest_positions() + [0.0, limbs.standing_root_height, 0.0]
    height = rest[sk.index("head_top"), 1]
    assert 1.65 <= height <= 1.85
    # feet on the ground: toe bases at y = 0, ankles at ankle height, toes ahead of ankles
    for side in "lr":
        assert rest[sk.index(f"{side}_toe"), 1] == pytest.approx(0.0, abs=1e-12)
        assert rest[sk.index(f"{side}_ankle"), 1] == pytest.approx(limbs.ankle_height)
        foot = rest[sk.index(f"{side}_toe"), 2] - rest[sk.index(f"{side}_ankle"), 2]
        assert foot == pytest.approx(limbs.foot)
    # arms hang in the frontal plane, wrists below and slightly outside the shoulders
    for side, out in (("l", 1.0), ("r", -1.0)):
        d = rest[sk.index(f"{side}_wrist")] - rest[sk.index(f"{side}_shoulder")]
        assert out * d[0] == pytest.approx(limbs.elbow_outset + limbs.wrist_outset)
        assert d[2] == pytest.approx(0)
        assert out * d[0] > 0
        assert -d[1] == pytest.approx(np.sqrt(limbs.upper_arm ** 2 - limbs.elbow_outset ** 2)
                                      + np.sqrt(limbs.forearm ** 2 - limbs.wrist_outset ** 2))
        # legs: feet nearer the midline than the hips
        hip, knee, ankle = (rest[sk.index(f"{side}_{j}")] for j in ("hip", "knee", "ankle"))
        assert out * (hip[0] - knee[0]) == pytest.approx(limbs.knee_inset)
        assert out * (hip[0] - ankle[0]) == pytest.approx(limbs.ankle_inset)
        assert 0 < out * ankle[0] < out * hip[0]
    # left is +x
    assert rest[sk.index("l_hip"), 0] > 0 > rest[sk.index("r_hip"), 0]
    assert limbs.leg_length == pytest.approx(limbs.thigh + limbs.shank)


def test_mirror_table_maps_the_rest_pose_onto_itself():
    rest = default_skeleton().rest_positions()
    mirrored = rest[list(LOA1_MIRROR)] * [-1, 1, 1]
    np.testing.assert_allclose(mirrored, rest, atol=1e-15)
    assert all(LOA1_MIRROR[LOA1_MIRROR[j]] == j for j in range(21))


def test_lateral_offsets_keep_every_bone_length_and_invert():
    base = LimbLengths.default()
    limbs = dataclasses.replace(base, knee_inset=0.05, ankle_inset=-0.03, elbow_outset=-0.02,
                                wrist_outset=0.07)
    sk = loa1_skeleton(limbs)
    lengths = sk.bone_lengths()
    for side in "lr":
        assert lengths[sk.index(f"{side}_knee")] == pytest.approx(limbs.thigh, abs=1e-15)
        assert lengths[sk.index(f"{side}_ankle")] == pytest.approx(limbs.shank, abs=1e-15)
        assert lengths[sk.index(f"{side}_elbow")] == pytest.approx(limbs.upper_arm, abs=1e-15)
        assert lengths[sk.index(f"{side}_wrist")] == pytest.approx(limbs.forearm, abs=1e-15)
    back = limb_lengths(sk)
    for f in dataclasses.fields(LimbLengths):
        assert getattr(back, f.name) == pytest.approx(getattr(limbs, f.name), abs=1e-12), f.name
    assert back.knee_inset == pytest.approx(0.05) and back.wrist_outset == pytest.approx(0.07)
    # zero offsets give the old straight limbs
    straight = loa1_skeleton(dataclasses.replace(base, knee_inset=0.0, ankle_inset=0.0,
                                                 elbow_outset=0.0, wrist_outset=0.0))
    np.testing.assert_array_equal(straight.offsets[[3, 4, 16, 17], 0], 0.0)


@pytest.mark.parametrize("name, value, error", [
    ("knee_inset", 0.3, ValueError), ("ankle_inset", -0.3, ValueError), ("elbow_outset", 0.2, ValueError),
    ("wrist_outset", float("nan"), ValueError), ("knee_inset", True, TypeError)])
def test_lateral_offsets_out_of_range_are_rejected_by_name(name, value, error):
    with pytest.raises(error, match=name):
        dataclasses.replace(LimbLengths.default(), **{name: value})


def test_fk_of_identity_is_the_rest_pose_translated():
    sk = default_skeleton()
    root = np.array([0.3, 1.0, -2.0])
    pos, glob = forward_kinematics(sk, np.broadcast_to(np.eye(3), (21, 3, 3)), root)
    np.testing.assert_allclose(pos, sk.rest_positions() + root, atol=1e-15)
    np.testing.assert_array_equal(glob, np.broadcast_to(np.eye(3), (21, 3, 3)))


def test_fk_matches_a_naive_recursion_and_broadcasts_over_batches():
    rng = np.random.default_rng(3)
    sk = loa1_skeleton(random_limbs(rng))
    B, F = 3, 4
    local = Rotation.random(B * F * 21, random_state=4).as_matrix().reshape(B, F, 21, 3, 3)
    root = rng.normal(size=(B, F, 3))
    pos, glob = forward_kinematics(sk, local, root)
    assert pos.shape == (B, F, 21, 3) and glob.shape == (B, F, 21, 3, 3)
    for b in range(B):
        for f in range(F):
            p, g = naive_fk(sk, local[b, f], root[b, f])
            np.testing.assert_allclose(pos[b, f], p, atol=1e-12)
            np.testing.assert_allclose(glob[b, f], g, atol=1e-12)
    # bone lengths are preserved by any rotations
    parents = sk.parents
    lengths = np.linalg.norm(pos[..., 1:, :] - pos[..., parents[1:], :], axis=-1)
    np.testing.assert_allclose(lengths, np.broadcast_to(sk.bone_lengths()[1:], lengths.shape), atol=1e-12)
    # a single root position broadcasts against many frames of rotations
    pos1, _ = forward_kinematics(sk, local[0], root[0, 0])
    pos2, _ = forward_kinematics(sk, local[0], np.broadcast_to(root[0, 0], (F, 3)))
    np.testing.assert_array_equal(pos1, pos2)


def test_fk_rejects_bad_shapes():
    sk = default_skeleton()
    with pytest.raises(ValueError, match="local_rotations"):
        forward_kinematics(sk, np.zeros((5, 20, 3, 3)), np.zeros((5, 3)))
    with pytest.raises(ValueError, match="root_positions"):
        forward_kinematics(sk, np.zeros((5, 21, 3, 3)), np.zeros((5, 2)))


def test_limb_lengths_inverts_loa1_skeleton():
    rng = np.random.default_rng(11)
    for _ in range(20):
        limbs = random_limbs(rng)
        back = limb_lengths(loa1_skeleton(limbs))
        for f in dataclasses.fields(LimbLengths):
            assert getattr(back, f.name) == pytest.approx(getattr(limbs, f.name), abs=1e-12), f.name
    assert limb_lengths(default_skeleton()) == LimbLengths.default()


def test_limb_lengths_rejects_a_non_loa1_skeleton():
    sk = Skeleton(("a", "b"), [-1, 0], [[0, 0, 0], [0, 1, 0]])
    with pytest.raises(ValueError, match="LOA1"):
        limb_lengths(sk)


@pytest.mark.parametrize("names, parents, offsets, error, match", [
    (("a", "b"), [0, 0], np.zeros((2, 3)), ValueError, "parents\\[0\\]"),
    (("a", "b", "c"), [-1, 2, 0], np.zeros((3, 3)), ValueError, "parent before child"),
    (("a", "b"), [-1, 0], np.zeros((3, 3)), ValueError, "offsets must have shape"),
    (("a", "a"), [-1, 0], np.zeros((2, 3)), ValueError, "unique"),
    (("a", "b"), [-1, 0], [[0, 0, 0], [0, np.nan, 0]], ValueError, r"offsets holds nan at index \(1, 1\)"),
    (("a", "b"), [-1.0, 0.0], np.zeros((2, 3)), TypeError, "integers"),
    (("a", 2), [-1, 0], np.zeros((2, 3)), TypeError, "names must be strings"),
])
def test_skeleton_validates_its_arrays(names, parents, offsets, error, match):
    with pytest.raises(error, match=match):
        Skeleton(names, parents, offsets)


def test_skeleton_arrays_are_read_only_and_index_names_the_joints():
    sk = default_skeleton()
    with pytest.raises(ValueError):
        sk.offsets[0, 0] = 1.0
    assert list(sk.indices(["l_ankle", "r_ankle"])) == [4, 9]
    with pytest.raises(ValueError, match="no joint named 'nose'"):
        sk.index("nose")
    assert sk.bone_lengths()[0] == 0.0
    assert sk.bone_lengths()[sk.index("l_knee")] == pytest.approx(LimbLengths.default().thigh)


@pytest.mark.parametrize("field, value, error", [
    ("thigh", 0.0, ValueError), ("shank", -0.1, ValueError), ("foot", np.nan, ValueError),
    ("neck", "long", TypeError), ("head", 7.0, ValueError), ("spine", True, TypeError)])
def test_limb_lengths_validate(field, value, error):
    kwargs = dataclasses.asdict(LimbLengths.default())
    kwargs[field] = value
    with pytest.raises(error, match=field):
        LimbLengths(**kwargs)
