"""reference_from_motion / load_reference / load_motion: what the fitting and the app call."""
from __future__ import annotations

import numpy as np
import pytest

from test_mocap_clips import available, clip
from walkfit.errors import GaitDetectionError, MocapFormatError
from walkfit.mocap import (
    ReferenceWalk,
    cut_cycle,
    detect_gait_events,
    loa1_positions,
    load_bvh,
    load_motion,
    load_reference,
    normalise_heading,
    reference_from_motion,
    toe_tip_positions,
)
from walkfit.mocap._cmu import find_asf
from walkfit.walk import LOA1_JOINTS, limb_lengths


@pytest.fixture(scope="module")
def ref_0701(cmu_dir):
    return load_reference(cmu_dir / "07_01.bvh")


def test_reference_is_one_cycle_from_k1_left(cmu_dir, ref_0701):
    ref = ref_0701
    assert isinstance(ref, ReferenceWalk) and ref.name == "07_01"
    assert ref.source == f"file:{cmu_dir / '07_01.bvh'}" and ref.frame_rate == 120.0
    m = normalise_heading(clip(str(cmu_dir), "07_01.bvh"))
    pos = m.positions()
    cyc = cut_cycle(detect_gait_events(loa1_positions(m, pos), 120.0, toe_tip_positions(m, pos)))
    assert ref.n_frames == cyc.n_frames and ref.phase_frames == cyc.phase_frames
    assert ref.key_frames == cyc.relative_key_frames() and ref.key_frames["K1_left"] == 0
    # same shape of motion (root-relative), turned and moved to start at x = z = 0
    rel_ref = ref.positions - ref.positions[:, :1]
    targets = loa1_positions(m, pos)[cyc.start:cyc.stop]
    rel = targets - targets[:, :1]
    assert np.allclose(np.linalg.norm(rel_ref, axis=-1), np.linalg.norm(rel, axis=-1))
    assert np.allclose(ref.positions[0, 0, [0, 2]], 0)
    travel = ref.positions[-1, 0] - ref.positions[0, 0]
    assert abs(travel[0]) < 1e-9 and travel[2] > 1.0
    # the left leg swings at frame 0: its ankle passes the right one going forward
    la, ra = LOA1_JOINTS.index("l_ankle"), LOA1_JOINTS.index("r_ankle")
    lead = ref.positions[:, la, 2] - ref.positions[:, ra, 2]
    assert lead[5] > lead[0]


def test_reference_skeleton_has_the_performers_lengths(ref_0701):
    ref = ref_0701
    limbs = limb_lengths(ref.skeleton)
    p = ref.positions
    thigh = np.linalg.norm(p[:, LOA1_JOINTS.index("l_knee")] - p[:, LOA1_JOINTS.index("l_hip")], axis=-1)
    shank = np.linalg.norm(p[:, LOA1_JOINTS.index("r_ankle")] - p[:, LOA1_JOINTS.index("r_knee")], axis=-1)
    assert abs(limbs.thigh - thigh.mean()) < 0.01 and abs(limbs.shank - shank.mean()) < 0.01
    assert ref.motion is not None and ref.motion.n_frames == ref.n_frames
    # the stored motion is in the same frame of reference as the positions
    assert np.allclose(ref.motion.root_positions, ref.positions[:, 0])


def test_overrides_and_the_old_argument_order(cmu_dir, ref_0701):
    m = clip(str(cmu_dir), "07_01.bvh")
    walked = normalise_heading(m)
    pos = walked.positions()
    cyc = cut_cycle(detect_gait_events(loa1_positions(walked, pos), 120.0,
                                       toe_tip_positions(walked, pos)))
    hand = {"K2_left": cyc.key_frames["K2_left"] + 1}  # a clip frame
    shifted = reference_from_motion(m, "07_01", overrides=hand)
    assert shifted.key_frames["K2_left"] == ref_0701.key_frames["K2_left"] + 1
    assert shifted.key_frames["K3_left"] == ref_0701.key_frames["K3_left"]
    old = reference_from_motion(m, "07_01", hand)  # reference_from_motion(motion, name, overrides)
    assert old.key_frames == shifted.key_frames and old.source == m.source


def test_uploads_are_named(cmu_dir):
    data = (cmu_dir / "07_12.bvh").read_bytes()
    ref = reference_from_motion(load_motion(data, name="07_12.bvh"), "07_12")
    assert ref.source == "upload:07_12.bvh" and ref.n_frames > 0
    with pytest.raises(MocapFormatError, match=r"<upload 07_12.bvh>, line"):
        load_bvh(data[: len(data) // 2], name="07_12.bvh")


def test_amc_finds_its_asf_and_a_missing_one_is_reported(cmu_dir, tmp_path):
    assert find_asf(cmu_dir / "07_05.amc") == cmu_dir / "07.asf"
    amc = available("02_01.amc", "08_07.amc")
    ref = load_reference(cmu_dir / amc)
    assert ref.name == amc[:-4] and ref.positions.shape[1:] == (21, 3)
    lonely = tmp_path / amc
    lonely.write_bytes((cmu_dir / amc).read_bytes())
    with pytest.raises(MocapFormatError, match="ASF"):
        load_reference(lonely)
    with pytest.raises(MocapFormatError, match="unknown motion file type"):
        load_motion(tmp_path / "x.c3d")


def test_too_short_a_clip_has_no_cycle(cmu_dir):
    m = clip(str(cmu_dir), available("08_01.amc", "08_07.amc")).frames(0, 80)
    with pytest.raises(GaitDetectionError):
        reference_from_motion(m, "short")


def test_a_raw_cgspeed_bvh_gives_the_same_reference(cmu_dir, ref_0701):
    raw = clip(str(cmu_dir), "07_01.bvh", raw=True)  # with its reference pose in frame 0
    ref = reference_from_motion(raw, "07_01")
    assert ref.key_frames == ref_0701.key_frames
    assert np.abs(ref.positions - ref_0701.positions).max() < 1e-12


def test_fingerprints_are_values_of_the_walk(cmu_dir, ref_0701):
    from dataclasses import replace

    from walkfit.walk import PhaseFrames

    again = load_reference(cmu_dir / "07_01.bvh")
    assert again is not ref_0701 and again.fingerprint == ref_0701.fingerprint
    copied = replace(ref_0701, positions=ref_0701.positions.copy(), motion=None)
    assert copied.fingerprint == ref_0701.fingerprint          # the display motion is left out
    signed = ref_0701.positions.copy()
    signed[signed == 0.0] = -0.0
    assert replace(ref_0701, positions=signed).fingerprint == ref_0701.fingerprint
    moved = ref_0701.positions.copy()
    moved[7, 3, 1] += 1e-12
    changed = [replace(ref_0701, positions=moved), replace(ref_0701, name="other"),
               replace(ref_0701, source="cmu:07_01"), replace(ref_0701, frame_rate=60.0),
               replace(ref_0701, phase_frames=PhaseFrames(*(n + 1 for n in ref_0701.phase_frames))),
               replace(ref_0701, key_frames={**ref_0701.key_frames, "K2_left": 1}),
               replace(ref_0701, skeleton=replace(ref_0701.skeleton,
                                                  offsets=ref_0701.skeleton.offsets * 1.01))]
    prints = {walk.fingerprint for walk in changed}
    assert ref_0701.fingerprint not in prints and len(prints) == len(changed)
