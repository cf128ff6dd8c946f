"""The real CMU clips, each parsed once per test session, shared by the tests/test_mocap_*.py files.

Other test modules import :func:`clip` from here (pytest puts ``tests/`` on ``sys.path``).
"""
from __future__ import annotations

import functools
import re
from pathlib import Path

import numpy as np
import pytest

from conftest import clip_files
from walkfit.mocap import SHIPPED_CLIPS, load_bvh, load_motion

#: The stylised trials (Michael Jackson styled) are not walking clips (docs/KEY_FRAMES.md).
STYLISED_TRIALS = ("131_01", "131_02")
_CLIPS = [n for n in clip_files() if n.endswith(".bvh")] + [n for n in clip_files() if n.endswith(".amc")]
#: The clips of the test folder (conftest.clip_files), BVH first: the walking ones and the stylised.
WALKING_CLIPS = tuple(n for n in _CLIPS if n[:-4] not in STYLISED_TRIALS)
STYLISED_CLIPS = tuple(n for n in _CLIPS if n[:-4] in STYLISED_TRIALS)
#: The parameter of a test over the stylised clips when the folder has none (offline).
STYLISED_MISSING = [pytest.param(None, marks=pytest.mark.skip(
    reason="needs the stylised clips 131_01/131_02: not shipped (../shared or the download has them)"))]
BVH_CLIPS = tuple(c for c in WALKING_CLIPS if c.endswith(".bvh"))
#: The trials of the folder with a BVH and an AMC, and the subject (ASF) of each.
PAIRED_TRIALS = tuple((n[:-4], n.split("_")[0]) for n in WALKING_CLIPS
                      if n.endswith(".amc") and f"{n[:-4]}.bvh" in _CLIPS)


@functools.cache
def clip(folder: str, name: str, raw: bool = False):
    """The clip ``name`` of ``folder`` through :func:`load_motion` (``raw``: :func:`load_bvh`, all frames)."""
    path = Path(folder) / name
    return load_bvh(path) if raw else load_motion(path)


def frames_header(path: Path) -> int:
    """The number on a BVH's ``Frames:`` line, read independently of walkfit."""
    match = re.search(r"^Frames:\s*(\d+)", path.read_text(), re.M)
    return int(match.group(1))


def available(name: str, stand_in: str) -> str:
    """`name` when the test folder holds it (with ../shared or the sample files: always), else
    `stand_in`, a clip of the offline folder, for tests where the trial does not matter."""
    return name if name in clip_files() else stand_in


def test_every_clip_means_at_least_the_shipped_ones_and_two_bvh_amc_pairs():
    assert {f.name for f in SHIPPED_CLIPS} <= set(BVH_CLIPS)
    assert len(PAIRED_TRIALS) >= 2 and len({subject for _, subject in PAIRED_TRIALS}) >= 2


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
