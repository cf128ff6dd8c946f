"""BVH and ASF/AMC readers: real clips, conventions, and every kind of bad file."""
from __future__ import annotations

import re
import tracemalloc

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from test_mocap_clips import PAIRED_TRIALS, WALKING_CLIPS, available, clip
from walkfit.errors import MocapFormatError
from walkfit.mocap import load_asf_amc, load_bvh, load_motion, read_asf

CMU_METRES = 0.0254 / 0.45

# cgspeed BVH joint -> Acclaim joint (both named after the bone that starts there)
SAME_PLACE = {
    "Hips": "root", "LeftUpLeg": "lfemur", "LeftLeg": "ltibia", "LeftFoot": "lfoot",
    "LeftToeBase": "ltoes", "RightUpLeg": "rfemur", "RightLeg": "rtibia", "RightFoot": "rfoot",
    "RightToeBase": "rtoes", "Spine": "upperback", "Spine1": "thorax",
}
# above the thorax the cgspeed BVH drops the thorax bone's length (Neck has OFFSET 0 0 0), so
# these agree relative to the neck base (BVH Neck = ASF lowerneck) instead
ABOVE_NECK = {
    "Neck1": "upperneck", "Head": "head", "Head_End": "head_end", "LeftArm": "lhumerus",
    "LeftForeArm": "lradius", "LeftHand": "lwrist", "RightArm": "rhumerus",
    "RightForeArm": "rradius", "RightHand": "rwrist",
}

TINY_BVH = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT Thigh
  {
    OFFSET 0.1 -0.1 0
    CHANNELS 3 Xrotation Yrotation Zrotation
    End Site
    {
      OFFSET 0 -0.4 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.01
0 1 0 0 0 0 10 20 30
0.5 1 0 90 0 0 -40 5 60
"""


def tiny_lines():
    return TINY_BVH.splitlines()


# --- real clips --------------------------------------------------------------------------------

@pytest.mark.parametrize("trial,subject", PAIRED_TRIALS)
def test_bvh_and_amc_of_one_trial_agree(cmu_dir, trial, subject):
    bvh = clip(str(cmu_dir), f"{trial}.bvh", raw=True)
    amc = clip(str(cmu_dir), f"{trial}.amc")
    assert bvh.n_frames == amc.n_frames + 1  # BVH frame k+1 = AMC frame k
    pb, gb = bvh.forward()
    pa, ga = amc.forward()
    pb, gb = pb[1:], gb[1:]
    ib = bvh.skeleton.indices(list(SAME_PLACE) + list(ABOVE_NECK))
    ia = amc.skeleton.indices(list(SAME_PLACE.values()) + list(ABOVE_NECK.values()))
    # every corresponding joint turns the same way
    assert np.abs(gb[:, ib] - ga[:, ia]).max() < 1e-4
    near = np.linalg.norm(pb[:, ib[:len(SAME_PLACE)]] - pa[:, ia[:len(SAME_PLACE)]], axis=-1)
    assert near.max() < 0.002
    nb = pb[:, bvh.skeleton.index("Neck"), None]
    na = pa[:, amc.skeleton.index("lowerneck"), None]
    rel = np.linalg.norm((pb[:, ib[len(SAME_PLACE):]] - nb) - (pa[:, ia[len(SAME_PLACE):]] - na),
                         axis=-1)
    assert rel.max() < 0.002
    # and the BVH's missing thorax is exactly the offset seen above the neck
    gap = np.linalg.norm(pb[:, bvh.skeleton.index("Head")] - pa[:, amc.skeleton.index("head")], axis=-1)
    thorax = np.linalg.norm(amc.skeleton.offsets[amc.skeleton.index("lowerneck")])
    assert np.allclose(gap, thorax, atol=0.002)


@pytest.mark.parametrize("name", WALKING_CLIPS)
def test_bone_lengths_are_those_of_the_file_at_every_frame(cmu_dir, name):
    motion = clip(str(cmu_dir), name)
    pos = motion.positions()
    parents = motion.skeleton.parents
    bones = np.linalg.norm(pos[:, 1:] - pos[:, parents[1:]], axis=-1)
    assert np.allclose(bones, motion.skeleton.bone_lengths()[1:], atol=1e-9)


def test_units_are_metres_from_the_files_own_numbers(cmu_dir):
    asf_text = (cmu_dir / "07.asf").read_text()
    femur = float(re.search(r"name lfemur\s+direction[^\n]*\n\s*length\s+([\d.]+)", asf_text).group(1))
    amc = clip(str(cmu_dir), "07_05.amc")
    assert np.isclose(amc.skeleton.bone_lengths()[amc.skeleton.index("ltibia")], femur * CMU_METRES)
    bvh_text = (cmu_dir / "07_05.bvh").read_text()
    leg = re.search(r"JOINT LeftLeg\s*\{\s*OFFSET ([-\d. ]+)", bvh_text).group(1).split()
    bvh = clip(str(cmu_dir), "07_05.bvh")
    assert np.allclose(bvh.skeleton.offsets[bvh.skeleton.index("LeftLeg")],
                       np.array(leg, float) * CMU_METRES)
    # +Y up: the feet are below the hips in the rest pose and during the walk
    pos = bvh.positions()
    assert np.all(pos[:, bvh.skeleton.index("LeftFoot"), 1] < pos[:, 0, 1])


def test_text_bytes_and_path_read_the_same(cmu_dir):
    path = cmu_dir / "07_12.bvh"
    a = load_bvh(path)
    b = load_bvh(path.read_bytes(), name="07_12.bvh")
    c = load_bvh(path.read_text().replace("\n", "\r\n"))
    for m in (b, c):
        assert np.array_equal(m.local_rotations, a.local_rotations)
        assert np.array_equal(m.root_positions, a.root_positions)
    assert b.source == "<upload 07_12.bvh>" and a.source == f"file:{path}"


def test_crlf_and_lf_asf_amc_read_the_same(cmu_dir):
    amc_name = available("08_01.amc", "08_07.amc")
    amc = (cmu_dir / amc_name).read_bytes()
    asf = (cmu_dir / "08.asf").read_bytes()
    assert b"\r\n" in amc
    a = load_asf_amc(read_asf(asf), amc, name=amc_name)
    b = load_asf_amc(read_asf(asf.replace(b"\r\n", b"\n")), amc.replace(b"\r\n", b"\n"))
    assert np.array_equal(a.local_rotations, b.local_rotations)
    assert np.allclose(a.positions(), clip(str(cmu_dir), amc_name).positions())


# --- conventions, on files written here ------------------------------------------------------

def test_rotation_order_is_the_channel_order_applied_intrinsically():
    m = load_bvh(TINY_BVH, scale=1.0)
    expect = Rotation.from_euler("XYZ", [-40, 5, 60], degrees=True).as_matrix()
    assert np.allclose(m.local_rotations[1, 1], expect)
    root = Rotation.from_euler("ZYX", [90, 0, 0], degrees=True).as_matrix()
    tip = np.array([0.5, 1, 0]) + root @ (np.array([0.1, -0.1, 0]) + expect @ [0, -0.4, 0])
    assert np.allclose(m.positions()[1, 2], tip)
    assert m.frame_rate == 100.0 and m.skeleton.names == ("Hips", "Thigh", "Thigh_End")


def test_position_channels_on_a_joint_replace_its_offset():
    text = TINY_BVH.replace("CHANNELS 3 Xrotation Yrotation Zrotation",
                            "CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation")
    lines = text.splitlines()
    lines[-2] = "0 1 0 0 0 0 0.2 -0.3 0.1 0 0 0"
    lines[-1] = "0 1 0 0 0 0 0.1 -0.1 0 0 0 0"
    m = load_bvh("\n".join(lines), scale=1.0)
    pos = m.positions()
    assert np.allclose(pos[0, 1], [0.2, 0.7, 0.1]) and np.allclose(pos[1, 1], [0.1, 0.9, 0])


def test_scale_is_guessed_from_the_height():
    cm = TINY_BVH.replace("0.1 -0.1 0", "10 -50 0").replace("0 -0.4 0", "0 -45 0")
    assert np.isclose(load_bvh(cm).skeleton.bone_lengths()[2], 0.45)
    assert np.isclose(load_bvh(TINY_BVH).skeleton.bone_lengths()[2], 0.4)
    with pytest.raises(ValueError, match="scale"):
        load_bvh(TINY_BVH, scale=-1)


# --- bad BVH files: each names the file and the line -------------------------------------------

def _mutate(edit):
    lines = tiny_lines()
    edit(lines)
    return "\n".join(lines) + "\n"


BAD_BVH = {  # edit of the 0-based line list -> expected 1-based line of the error, words
    "truncated in the motion": (lambda ls: ls.pop(), 19, "truncated"),
    "truncated in the hierarchy": (lambda ls: ls.__delitem__(slice(9, None)), 9, "ends inside"),
    "too many values": (lambda ls: ls.__setitem__(18, ls[18] + " 7"), 19, "10 values"),
    "too few values": (lambda ls: ls.__setitem__(19, "0 1 0 0 0 0 1 2"), 20, "8 values"),
    "channel count disagrees with the names": (
        lambda ls: ls.__setitem__(8, "    CHANNELS 4 Xrotation Yrotation Zrotation"), 10,
        "unknown channel 'End'"),
    "unknown channel": (lambda ls: ls.__setitem__(4, ls[4].replace("Zrotation", "Wrotation")), 5,
                        "unknown channel"),
    "non-numeric value": (lambda ls: ls.__setitem__(18, ls[18].replace("20", "2O")), 19, "'2O'"),
    "NaN value": (lambda ls: ls.__setitem__(19, ls[19].replace("60", "nan")), 20, "not finite"),
    "inf value": (lambda ls: ls.__setitem__(19, ls[19].replace("60", "-inf")), 20, "not finite"),
    "NaN offset": (lambda ls: ls.__setitem__(7, "    OFFSET 0.1 NaN 0"), 8, "not finite"),
    "Frames too large": (lambda ls: ls.__setitem__(16, "Frames: 3"), 20, "truncated"),
    "Frames too small": (lambda ls: ls.__setitem__(16, "Frames: 1"), 20, "more motion lines"),
    "Frames not a number": (lambda ls: ls.__setitem__(16, "Frames: two"), 17, "whole number"),
    "Frames in superscript digits": (lambda ls: ls.__setitem__(16, "Frames: \u00b2"), 17, "whole number"),
    "channel count in superscript digits": (
        lambda ls: ls.__setitem__(8, "    CHANNELS \u00b3 Xrotation Yrotation Zrotation"), 9,
        "channel count"),
    "negative frame time": (lambda ls: ls.__setitem__(17, "Frame Time: -0.01"), 18, "positive"),
    "missing Frame Time": (lambda ls: ls.__delitem__(17), 18, "Frame Time"),
    "unbalanced brace": (lambda ls: ls.__delitem__(13), 14, "missing '}'"),
    "no HIERARCHY": (lambda ls: ls.__setitem__(0, "HIERARCH"), 1, "HIERARCHY"),
    "no MOTION": (lambda ls: ls.__delitem__(slice(15, None)), 15, "no MOTION"),
    "joint without OFFSET": (lambda ls: ls.__delitem__(7), 13, "no OFFSET"),
}


@pytest.mark.parametrize("case", list(BAD_BVH))
def test_bad_bvh_raises_with_file_and_line(case):
    edit, line, words = BAD_BVH[case]
    with pytest.raises(MocapFormatError) as info:
        load_bvh(_mutate(edit), name="bad.bvh")
    err = info.value
    assert err.path == "<upload bad.bvh>"
    assert err.line == line, str(err)
    assert words in str(err) and str(err).startswith(f"<upload bad.bvh>, line {line}:")


@pytest.mark.parametrize("content,words", [
    (b"", "empty"), (b"  \n\n \r\n", "empty"), (bytes(range(256)) * 8, "binary"),
    (b"\x89PNG\r\n\x1a\n" + b"\x00" * 40, "binary"), ("caf\u00e9 \u2603\nnonsense", "HIERARCHY"),
])
def test_empty_and_garbage_files(tmp_path, content, words):
    path = tmp_path / "x.bvh"
    if isinstance(content, str):
        path.write_text(content, encoding="utf-8")
    else:
        path.write_bytes(content)
    with pytest.raises(MocapFormatError, match=words) as info:
        load_bvh(path)
    assert info.value.path == str(path)
    with pytest.raises(MocapFormatError, match=words):
        load_motion(path)


def test_missing_file_is_a_mocap_error(tmp_path):
    with pytest.raises(MocapFormatError, match="cannot read"):
        load_bvh(tmp_path / "nope.bvh")


def test_huge_frames_header_is_not_allocated():
    text = TINY_BVH.replace("Frames: 2", "Frames: 1000000000000")
    tracemalloc.start()
    try:
        with pytest.raises(MocapFormatError, match="truncated"):
            load_bvh(text)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 5_000_000


# --- bad ASF / AMC files ------------------------------------------------------------------------

@pytest.fixture(scope="module")
def asf_08(cmu_dir):
    return read_asf(cmu_dir / "08.asf")


@pytest.fixture(scope="module")
def amc_head(cmu_dir):
    """The first 3 frames of 08_01.amc (LF line endings) as lines."""
    lines = (cmu_dir / available("08_01.amc", "08_07.amc")).read_text().replace("\r\n", "\n").splitlines()
    third = lines.index("4")
    return lines[:third]


def _amc_error(asf, lines):
    with pytest.raises(MocapFormatError) as info:
        load_asf_amc(asf, "\n".join(lines) + "\n", name="08_01.amc")
    assert info.value.path == "<upload 08_01.amc>"
    return info.value


def test_amc_head_reads(asf_08, amc_head):
    m = load_asf_amc(asf_08, "\n".join(amc_head) + "\n")
    assert m.n_frames == 3


def test_amc_unknown_bone(asf_08, amc_head):
    lines = list(amc_head)
    k = next(i for i, s in enumerate(lines) if s.startswith("lfemur"))
    lines[k] = lines[k].replace("lfemur", "lfemor")
    err = _amc_error(asf_08, lines)
    assert err.line == k + 1 and "'lfemor'" in str(err)


def test_amc_missing_bone(asf_08, amc_head):
    lines = list(amc_head)
    k = [i for i, s in enumerate(lines) if s.startswith("rtibia")][1]
    del lines[k]
    err = _amc_error(asf_08, lines)
    assert "rtibia" in str(err) and "frame 2" in str(err)


def test_amc_truncated_last_frame(asf_08, amc_head):
    err = _amc_error(asf_08, amc_head[:-5])
    assert "frame 3" in str(err) and "no line for bone" in str(err)


@pytest.mark.parametrize("token,words", [("abc", "not a number"), ("nan", "not finite"),
                                         ("inf", "not finite"), ("1e999", "not finite")])
def test_amc_bad_values(asf_08, amc_head, token, words):
    lines = list(amc_head)
    k = next(i for i, s in enumerate(lines) if s.startswith("ltibia"))
    lines[k] = f"ltibia {token}"
    err = _amc_error(asf_08, lines)
    assert err.line == k + 1 and words in str(err)


def test_amc_wrong_value_count(asf_08, amc_head):
    lines = list(amc_head)
    k = next(i for i, s in enumerate(lines) if s.startswith("ltibia"))
    lines[k] += " 1.5"
    err = _amc_error(asf_08, lines)
    assert err.line == k + 1 and "needs 1 values, got 2" in str(err)


def test_amc_frame_numbers_out_of_sequence(asf_08, amc_head):
    lines = list(amc_head)
    k = lines.index("3")
    lines[k] = "5"
    err = _amc_error(asf_08, lines)
    assert err.line == k + 1 and "does not follow" in str(err)


def test_amc_frame_number_in_superscript_digits(asf_08, amc_head):
    lines = list(amc_head)
    k = lines.index("3")
    lines[k] = "\u00b3"          # str.isdigit() says yes, int() says no
    err = _amc_error(asf_08, lines)
    assert err.line == k + 1 and "'\u00b3'" in str(err)


def test_amc_without_frames(asf_08, amc_head):
    header = [s for s in amc_head if s.startswith((":", "#"))]
    assert "no frames" in str(_amc_error(asf_08, header))


def test_asf_errors(cmu_dir):
    text = (cmu_dir / "07.asf").read_text()
    with pytest.raises(MocapFormatError, match="unknown bone 'lfemor'") as info:
        read_asf(text.replace("lhipjoint lfemur", "lhipjoint lfemor"), name="07.asf")
    assert text.splitlines()[info.value.line - 1].strip().startswith("lhipjoint")
    with pytest.raises(MocapFormatError, match="no :root"):
        read_asf(text.replace(":root", ":rot"))
    with pytest.raises(MocapFormatError, match="not a number"):
        read_asf(text.replace("length 6.92462", "length six"))


ASF_TEMPLATE = """:units
  length 1
  angle {angle}
:root
  order TX TY TZ RZ RX RY
  axis XYZ
  position 0 0 0
  orientation 0 0 0
:bonedata
  begin
    name shin
    direction 0 -1 0
    length 0.45
    axis 0 0 {axis} ZYX
    dof rz rx
  end
:hierarchy
  begin
    root shin
  end
"""


@pytest.mark.parametrize("angle,unit", [("deg", 1.0), ("rad", np.pi / 180)])
def test_acclaim_axis_dof_order_and_angle_units(angle, unit):
    asf = read_asf(ASF_TEMPLATE.format(angle=angle, axis=90 * unit), scale=1.0)
    amc = f""":FULLY-SPECIFIED
:{'DEGREES' if angle == 'deg' else 'RADIANS'}
1
root 0.1 0.9 0 {30 * unit} 0 0
shin {20 * unit} {-50 * unit}
"""
    m = load_asf_amc(asf, amc)
    c = Rotation.from_euler("zyx", [90, 0, 0], degrees=True).as_matrix()
    dof = Rotation.from_euler("zx", [20, -50], degrees=True).as_matrix()  # rz first, then rx
    local = c @ dof @ c.T
    root = Rotation.from_euler("z", 30, degrees=True).as_matrix()
    assert np.allclose(m.local_rotations[0, 1], local)
    assert np.allclose(m.positions()[0, 2], [0.1, 0.9, 0] + root @ local @ [0, -0.45, 0])
    assert m.skeleton.names == ("root", "shin", "shin_end")
