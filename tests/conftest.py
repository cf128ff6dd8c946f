"""Shared fixtures: where the CMU test clips are."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def find_cmu_dir() -> Path | None:
    """The CMU clip folder: $WALKFIT_TEST_CMU_DIR, else ../shared/mocap/cmu beside the repository."""
    env = os.environ.get("WALKFIT_TEST_CMU_DIR")
    candidates = [Path(env)] if env else []
    candidates.append(REPO.parent / "shared" / "mocap" / "cmu")
    for path in candidates:
        if (path / "07_01.bvh").is_file():
            return path
    return None


@pytest.fixture(scope="session")
def cmu_dir() -> Path:
    """Path to the real CMU clips; skips the test with the reason when they are not present."""
    path = find_cmu_dir()
    if path is None:
        pytest.skip("CMU clips not found: expected ../shared/mocap/cmu beside the repository "
                    "(or set WALKFIT_TEST_CMU_DIR)")
    return path
