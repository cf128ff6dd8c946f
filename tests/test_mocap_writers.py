"""Acclaim ASF/AMC writing: what :func:`save_asf_amc` writes reads back as the same motion."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.errors import InputError
from walkfit.mocap import Motion, load_asf_amc, load_bvh, read_asf
from walkfit.mocap._asf_amc import CGSPEED_BONES, CMU_BONE_AXES, save_asf_amc
from walkfit.mocap._samples import SHIPPED_CLIPS, shipped_clip_folder
from walkfit.walk import Skeleton


def acclaim_name(joint: str) -> str:
    """The name :meth:`AsfSkeleton.skeleton` gives a cgspeed BVH joint (End Sites: ``<bone>_end``)."""
    if joint.endswith("_End"):
        return CGSPEED_BONES[joint[:-4]] + "_end"
    return CGSPEED_BONES[joint]


@pytest.mark.parametrize("name", [f.name for f in SHIPPED_CLIPS])
def test_a_written_clip_reads_back_as_the_same_motion(tmp_path, name):
    bvh = load_bvh(shipped_clip_folder() / name)
    written = save_asf_amc(bvh, tmp_path / "s.asf", tmp_path / "t.amc")
    amc = load_asf_amc(read_asf(tmp_path / "s.asf"), tmp_path / "t.amc", frame_rate=bvh.frame_rate)
    assert amc.n_frames == bvh.n_frames and amc.skeleton.n_joints == bvh.skeleton.n_joints
    same = amc.skeleton.indices([acclaim_name(j) for j in bvh.skeleton.names])
    assert np.abs(amc.positions()[:, same] - bvh.positions()).max() < 1e-6
    # with CMU's bone names and axes: the legs' and arms' frames are turned, as in CMU's files
    dofs = dict(zip(written.bones, written.dofs))
    assert set(dofs) == set(CGSPEED_BONES.values()) - {"root"}
    axis_text = (tmp_path / "s.asf").read_text()
    assert "axis 180 -30 -90 XYZ" in axis_text and "axis -90 0 20 XYZ" in axis_text
    # a bone that never turns has no dofs (the hip joints, as in CMU's files); the femur has three
    assert dofs["lhipjoint"] == () and dofs["lfemur"] == ("rx", "ry", "rz")


@pytest.mark.parametrize("name", [f.name for f in SHIPPED_CLIPS])
def test_the_bvh_rounding_left_out_gives_cmus_dofs_and_the_same_motion(tmp_path, name):
    """In CMU's axes the knee of a cgspeed BVH turns about x alone, to the file's 1e-5 degrees."""
    bvh = load_bvh(shipped_clip_folder() / name)
    written = save_asf_amc(bvh, tmp_path / "s.asf", tmp_path / "t.amc", dof_tolerance=1e-4)
    dofs = dict(zip(written.bones, written.dofs))
    assert (dofs["ltibia"], dofs["lfoot"], dofs["lwrist"], dofs["lfemur"]) == (
        ("rx",), ("rx", "rz"), ("ry",), ("rx", "ry", "rz"))
    amc = load_asf_amc(tmp_path / "s.asf", tmp_path / "t.amc", frame_rate=bvh.frame_rate)
    same = amc.skeleton.indices([acclaim_name(j) for j in bvh.skeleton.names])
    assert np.abs(amc.positions()[:, same] - bvh.positions()).max() < 1e-6
    with pytest.raises(InputError, match="dof_tolerance"):
        save_asf_amc(bvh, tmp_path / "s.asf", tmp_path / "t.amc", dof_tolerance=-1.0)


def test_crlf_files_read_the_same_as_lf(tmp_path):
    bvh = load_bvh(shipped_clip_folder() / "08_07.bvh").frames(1, 20)
    save_asf_amc(bvh, tmp_path / "a.asf", tmp_path / "a.amc")
    save_asf_amc(bvh, tmp_path / "b.asf", tmp_path / "b.amc", newline="\r\n")
    assert b"\r\n" in (tmp_path / "b.amc").read_bytes() and b"\r\n" not in (tmp_path / "a.amc").read_bytes()
    a = load_asf_amc(tmp_path / "a.asf", tmp_path / "a.amc")
    b = load_asf_amc(tmp_path / "b.asf", tmp_path / "b.amc")
    assert np.array_equal(a.local_rotations, b.local_rotations)


def tiny_motion(child_offsets, translations=None):
    """A root, one bone with two children at `child_offsets`, a turn in frame 1."""
    sk = Skeleton(("Hips", "thigh", "a", "b"), np.array([-1, 0, 1, 1]),
                  np.array([[0, 0, 0], [0, 0, 0], *child_offsets], dtype=float))
    rot = np.tile(np.eye(3), (2, 4, 1, 1))
    rot[1, 1] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]
    return Motion(sk, np.zeros((2, 3)), rot, 60.0, "tiny", translations)


def test_bones_of_one_joint_must_end_together_and_axes_turn_the_dofs(tmp_path):
    with pytest.raises(InputError, match="'thigh'.*different points"):
        save_asf_amc(tiny_motion([[0, -1, 0], [0, -2, 0]]), tmp_path / "s.asf", tmp_path / "t.amc")
    motion = tiny_motion([[0, -1, 0], [0, -1, 0]])
    with pytest.raises(InputError, match="per-frame"):
        save_asf_amc(tiny_motion([[0, -1, 0], [0, -1, 0]], np.zeros((2, 4, 3))),
                      tmp_path / "s.asf", tmp_path / "t.amc")
    with pytest.raises(InputError, match="newline"):
        save_asf_amc(motion, tmp_path / "s.asf", tmp_path / "t.amc", newline="\r")
    # an axis turns the dof values but not the motion
    for axes in ({}, {"thigh": (30, 40, 50)}):
        save_asf_amc(motion, tmp_path / "s.asf", tmp_path / "t.amc", axes=axes, bone_names={})
        back = load_asf_amc(tmp_path / "s.asf", tmp_path / "t.amc", frame_rate=60.0)
        assert np.allclose(back.positions()[:, back.skeleton.index("thigh_end")],
                           motion.positions()[:, 2], atol=1e-9)
    values = [line for line in (tmp_path / "t.amc").read_text().splitlines() if line.startswith("thigh")]
    assert values[0] == "thigh 0 0 0" and values[1] != "thigh 90 0 0"


def test_a_child_of_the_root_away_from_it_is_refused(tmp_path):
    sk = Skeleton(("Hips", "leg", "leg_End"), np.array([-1, 0, 1]), np.array([[0, 0, 0], [0.1, 0, 0],
                                                                              [0, -1, 0]]))
    motion = Motion(sk, np.zeros((1, 3)), np.tile(np.eye(3), (1, 3, 1, 1)), 60.0, "m")
    with pytest.raises(InputError, match="'leg'.*away from the root"):
        save_asf_amc(motion, tmp_path / "s.asf", tmp_path / "t.amc")


def test_cmu_axes_are_those_of_a_cmu_bone_name():
    assert set(CMU_BONE_AXES) <= set(CGSPEED_BONES.values())
