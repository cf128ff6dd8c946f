"""BVH export -> read back: positions equal within 1e-6 m, for mocap and procedural motions."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from test_mocap_clips import available, clip
from walkfit.mocap import (
    Motion,
    load_bvh,
    load_motion,
    normalise_heading,
    retarget_to_loa1,
    save_bvh,
)
from walkfit.mocap._bvh import bvh_text
from walkfit.walk import (
    LOA1_JOINTS,
    PhaseFrames,
    Skeleton,
    default_attributes,
    default_skeleton,
    generate_cycle,
)


@pytest.mark.parametrize("name", ["07_01.bvh", available("08_01.amc", "08_07.amc")])
def test_mocap_round_trip(cmu_dir, tmp_path, name):
    motion = clip(str(cmu_dir), name)
    path = save_bvh(motion, tmp_path / "out.bvh")
    back = load_bvh(path)
    assert back.n_frames == motion.n_frames and back.frame_rate == motion.frame_rate
    # joint names survive, end sites included (an AMC's leaf "<bone>_end" becomes a joint with
    # a zero-length End Site, so the file may hold a few more joints)
    assert set(motion.skeleton.names) <= set(back.skeleton.names)
    idx = back.skeleton.indices(motion.skeleton.names)
    assert np.abs(back.positions()[:, idx] - motion.positions()).max() < 1e-6
    if name.endswith(".bvh"):
        assert back.skeleton.names == motion.skeleton.names
    # load_motion must not take the exported first frame for a reference pose
    assert load_motion(path).n_frames == motion.n_frames


def test_procedural_walk_round_trip(tmp_path):
    cycle = generate_cycle(default_attributes(), PhaseFrames(20, 8, 22))
    path = save_bvh(cycle, tmp_path / "walk.bvh")
    back = load_bvh(path)
    assert back.n_frames == cycle.positions.shape[0]
    idx = back.skeleton.indices(LOA1_JOINTS)
    assert np.abs(back.positions()[:, idx] - cycle.positions).max() < 1e-6


def test_retargeted_clip_round_trip(cmu_dir, tmp_path):
    r = retarget_to_loa1(normalise_heading(clip(str(cmu_dir), "07_05.amc")))
    text = bvh_text(r.skeleton, r.local_rotations, r.root_positions, 120.0)
    back = load_bvh(text, scale=1.0)
    idx = back.skeleton.indices(LOA1_JOINTS)
    assert np.abs(back.positions()[:, idx] - r.positions).max() < 1e-6
    again = load_bvh(save_bvh(r.as_motion()), scale=1.0)
    assert np.abs(again.positions()[:, idx] - r.positions).max() < 1e-6
    assert again.frame_rate == 120.0


def test_gimbal_lock_and_position_channels_round_trip():
    sk = Skeleton(("root", "a", "a_End"), [-1, 0, 1], [[0, 0, 0], [0, 0.5, 0], [0.2, 0, 0.3]])
    rot = np.tile(np.eye(3), (3, 3, 1, 1))
    rot[:, 1] = Rotation.from_euler("ZXY", [[10, 90, 20], [0, -90, 0], [33, 12, -170]],
                                    degrees=True).as_matrix()
    tr = np.tile(sk.offsets, (3, 1, 1))
    tr[:, 1] += [[0, 0.1, 0], [0.05, 0, 0], [0, 0, 0]]
    m = Motion(sk, np.array([[0, 1, 0], [0.1, 1, 0], [0.2, 1.1, 0]]), rot, 60.0, "t", tr)
    back = load_bvh(save_bvh(m), scale=1.0)
    assert np.abs(back.positions()[:, :3] - m.positions()).max() < 1e-6


def test_bad_input():
    sk = default_skeleton()
    rot = np.tile(np.eye(3), (2, sk.n_joints, 1, 1))
    with pytest.raises(ValueError, match="local_rotations"):
        bvh_text(sk, rot[:, :3], np.zeros((2, 3)), 120.0)
    rot[1, 4, 0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        bvh_text(sk, rot, np.zeros((2, 3)), 120.0)
    with pytest.raises(ValueError, match="frame_rate"):
        bvh_text(sk, np.tile(np.eye(3), (2, sk.n_joints, 1, 1)), np.zeros((2, 3)), 0.0)
    with pytest.raises(TypeError, match="ReferenceWalk|Motion"):
        save_bvh(object())
