"""Each format's ``save_*`` writes what its ``load_*`` reads back as the same motion, to 1e-9 m;
``save_motion`` / ``load_motion`` choose the format by the file's extension."""
from __future__ import annotations

import numpy as np
import pytest

from test_mocap_writers import acclaim_name
from walkfit.errors import InputError, InputTypeError
from walkfit.mocap import (
    load_asf_amc,
    load_bvh,
    load_motion,
    reference_frame_count,
    save_asf_amc,
    save_bvh,
    save_motion,
    synthetic_reference,
)
from walkfit.mocap._samples import SHIPPED_CLIPS, shipped_clip_folder
from walkfit.walk import LOA1_JOINTS, PhaseFrames, default_attributes, generate_cycle

#: How far a joint may move through a save and a load, metres.
ROUND_TRIP_M = 1e-9


def captured(name):
    """A shipped clip without its conversion's reference pose."""
    motion = load_bvh(shipped_clip_folder() / name)
    return motion.frames(reference_frame_count(motion))


def gap(a, b) -> float:
    return float(np.abs(a - b).max())


@pytest.mark.parametrize("name", [f.name for f in SHIPPED_CLIPS])
def test_save_bvh_then_load_bvh_gives_the_same_motion(tmp_path, name):
    motion = load_bvh(shipped_clip_folder() / name)
    path = save_bvh(motion, tmp_path / "out.bvh")
    back = load_bvh(path)
    assert back.skeleton.names == motion.skeleton.names
    assert back.n_frames == motion.n_frames and back.frame_rate == pytest.approx(motion.frame_rate)
    assert gap(back.positions(), motion.positions()) < ROUND_TRIP_M
    assert back.source == f"file:{path}"
    assert save_bvh(back) == path.read_text()   # the text, without a path, is the file's


def test_a_procedural_walk_saved_as_bvh_loads_back_as_the_same_walk():
    cycle = generate_cycle(default_attributes(), PhaseFrames(20, 8, 22))
    back = load_bvh(save_bvh(cycle), name="walk.bvh")
    assert back.n_frames == cycle.n_frames and back.frame_rate == pytest.approx(cycle.frame_rate)
    assert gap(back.positions()[:, back.skeleton.indices(LOA1_JOINTS)], cycle.positions) < ROUND_TRIP_M


@pytest.mark.parametrize("name", [f.name for f in SHIPPED_CLIPS])
def test_save_asf_amc_then_load_asf_amc_gives_the_same_motion(tmp_path, name):
    motion = captured(name)
    save_asf_amc(motion, tmp_path / "s.asf", tmp_path / "t.amc")
    back = load_asf_amc(tmp_path / "s.asf", tmp_path / "t.amc", frame_rate=motion.frame_rate)
    assert back.n_frames == motion.n_frames
    same = back.skeleton.indices([acclaim_name(j) for j in motion.skeleton.names])
    assert gap(back.positions()[:, same], motion.positions()) < ROUND_TRIP_M


@pytest.mark.parametrize("suffix", [".bvh", ".amc"])
def test_save_motion_then_load_motion_by_extension_gives_the_same_motion(tmp_path, suffix):
    motion = captured("07_05.bvh")
    path = save_motion(motion, tmp_path / f"walk{suffix}")
    assert path == tmp_path / f"walk{suffix}" and path.is_file()
    if suffix == ".amc":
        assert (tmp_path / "walk.asf").is_file()   # beside it, where load_motion looks
    back = load_motion(path, frame_rate=motion.frame_rate)
    assert back.n_frames == motion.n_frames   # no frame taken for a reference pose
    same = back.skeleton.indices([acclaim_name(j) if suffix == ".amc" else j
                                  for j in motion.skeleton.names])
    assert gap(back.positions()[:, same], motion.positions()) < ROUND_TRIP_M


def test_save_motion_writes_an_amc_with_the_asf_it_is_given(tmp_path):
    motion = captured("08_07.bvh")
    save_motion(motion, tmp_path / "08_07.amc", asf_path=tmp_path / "08.asf")
    back = load_motion(tmp_path / "08_07.amc")   # finds the subject's ASF, 08.asf
    assert back.n_frames == motion.n_frames


def test_save_motion_refuses_what_load_motion_would_not_read_back(tmp_path):
    motion = captured("07_01.bvh")
    with pytest.raises(InputError, match=r"'\.txt'.*expected \.bvh or \.amc"):
        save_motion(motion, tmp_path / "walk.txt")
    with pytest.raises(InputError, match="asf_path is for .amc"):
        save_motion(motion, tmp_path / "walk.bvh", asf_path=tmp_path / "walk.asf")
    (tmp_path / "07.asf").write_text("the subject's skeleton\n")
    with pytest.raises(InputError, match="07.asf.*pass asf_path="):
        save_motion(motion, tmp_path / "07_01.amc")
    assert (tmp_path / "07.asf").read_text() == "the subject's skeleton\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["07.asf"]   # nothing written
    with pytest.raises(InputTypeError, match="save_bvh: ReferenceWalk has no"):
        save_bvh(synthetic_reference(seed=1))


@pytest.mark.parametrize("suffix", [".bvh", ".amc"])
def test_a_save_to_a_missing_folder_names_it_and_leaves_nothing(tmp_path, suffix):
    from walkfit.errors import OutputError

    with pytest.raises(OutputError, match="does not exist"):
        save_motion(captured("07_12.bvh"), tmp_path / "missing" / f"walk{suffix}",
                    **({"asf_path": tmp_path / "walk.asf"} if suffix == ".amc" else {}))
    assert sorted(p.name for p in tmp_path.iterdir()) == []
