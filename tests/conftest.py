"""Shared fixtures: where the real CMU clips are, and the ``network`` marker.

The tests read the CMU clips of ``../shared/mocap/cmu`` beside the repository (or of
``$WALKFIT_TEST_CMU_DIR``). Without that folder, :func:`cmu_dir` fetches walkfit's sample clips
(:mod:`walkfit.mocap.samples`: the same files, byte for byte, checked by sha256) once into
walkfit's cache, and skips, with the reason, only when that download fails (offline). Every test
that uses ``cmu_dir`` is marked ``network``, so ``pytest -m "not network"`` runs the part of the
suite that never downloads.
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from walkfit.errors import DownloadError
from walkfit.mocap import samples
from walkfit.mocap.cmu import INDEX_FILENAME

REPO = Path(__file__).resolve().parents[1]

#: walkfit's cache as the session starts (tests that point $WALKFIT_CACHE_DIR elsewhere for
#: themselves do not move the downloaded clips).
SAMPLES_CACHE = samples.samples_dir().parent


def find_cmu_dir() -> Path | None:
    """The local CMU clip folder: $WALKFIT_TEST_CMU_DIR, else ../shared/mocap/cmu beside the repository."""
    env = os.environ.get("WALKFIT_TEST_CMU_DIR")
    candidates = [Path(env)] if env else []
    candidates.append(REPO.parent / "shared" / "mocap" / "cmu")
    for path in candidates:
        if (path / "07_01.bvh").is_file():
            return path
    return None


def pytest_collection_modifyitems(config, items):
    """Mark ``network`` every test that uses the real clips (they may be downloaded)."""
    for item in items:
        if "cmu_dir" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.network)


@pytest.fixture(scope="session")
def cmu_dir() -> Path:
    """The real CMU clips: the local folder, else the sample clips downloaded into the cache.

    Skips the test with the reason when neither is to be had. pytest keeps a session fixture's
    skip, so an offline run tries the download once.
    """
    path = find_cmu_dir()
    if path is not None:
        return path
    try:
        return samples.fetch_samples(cache_dir=SAMPLES_CACHE)
    except DownloadError as exc:
        pytest.skip(f"CMU clips: no ../shared/mocap/cmu beside the repository (nor "
                    f"$WALKFIT_TEST_CMU_DIR), and fetching the sample clips failed: {exc}")


@pytest.fixture(scope="session")
def shared_cmu_dir() -> Path:
    """``../shared/mocap/cmu`` itself, with its CMU index and the README that describes the clips.

    Those two files have no public copy to download (the index was rebuilt from a spreadsheet),
    so the tests that read them skip without the folder.
    """
    path = find_cmu_dir()
    if path is None or not (path / INDEX_FILENAME).is_file() or not (path.parent / "README.md").is_file():
        pytest.skip("needs ../shared/mocap/cmu itself: its CMU index (rebuilt from a spreadsheet) "
                    "and its README have no public copy to download")
    return path
