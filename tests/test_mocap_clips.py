"""The real CMU clips, each parsed once per test session, shared by the tests/test_mocap_*.py files.

Other test modules import :func:`clip` from here (pytest puts ``tests/`` on ``sys.path``).
"""
from __future__ import annotations

import functools
import re
from pathlib import Path

import numpy as np
import pytest

from walkfit.mocap import load_motion, read_bvh

#: Walking clips (both formats); the stylised 131_* are not walking clips (docs/KEY_FRAMES.md).
WALKING_CLIPS = ("07_01.bvh", "07_05.bvh", "07_12.bvh", "08_01.bvh", "08_04.bvh", "08_07.bvh",
                 "02_01.amc", "07_05.amc", "08_01.amc", "35_01.amc")
STYLISED_CLIPS = ("131_01.amc", "131_02.amc")
BVH_CLIPS = tuple(c for c in WALKING_CLIPS if c.endswith(".bvh"))


@functools.cache
def clip(folder: str, name: str, raw: bool = False):
    """The clip ``name`` of ``folder`` through :func:`load_motion` (``raw``: :func:`read_bvh`, all frames)."""
    path = Path(folder) / name
    return read_bvh(path) if raw else load_motion(path)


def frames_header(path: Path) -> int:
    """The number on a BVH's ``Frames:`` line, read independently of walkfit."""
    match = re.search(r"^Frames:\s*(\d+)", path.read_text(), re.M)
    return int(match.group(1))


@pytest.mark.parametrize("name", BVH_CLIPS)
def test_bvh_frame_count_matches_header(cmu_dir, name):
    raw = clip(str(cmu_dir), name, raw=True)
    assert raw.n_frames == frames_header(cmu_dir / name)
    assert raw.frame_rate == 120.0
    loaded = clip(str(cmu_dir), name)
    # the conversion's reference pose (and 07_12's blank frame) are dropped, nothing else
    assert 1 <= raw.n_frames - loaded.n_frames <= 2
    assert np.array_equal(raw.root_positions[-1], loaded.root_positions[-1])


@pytest.mark.parametrize("name", [c for c in WALKING_CLIPS + STYLISED_CLIPS if c.endswith(".amc")])
def test_amc_frame_count_is_the_last_frame_number(cmu_dir, name):
    text = (cmu_dir / name).read_text()
    last = max(int(m) for m in re.findall(r"^\s*(\d+)\s*$", text, re.M))
    motion = clip(str(cmu_dir), name)
    assert motion.n_frames == last and motion.frame_rate == 120.0
