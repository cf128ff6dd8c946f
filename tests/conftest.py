"""Shared fixtures: where the real CMU clips are, and the ``network`` marker.

The tests read the CMU clips of the first of these folders (:func:`clip_files`, decided once as
the run starts): ``../shared/mocap/cmu`` beside the repository; ``$WALKFIT_MOCAP_DIR`` when it
holds the 17 sample files (:data:`walkfit.mocap._samples.SAMPLE_FILES`); the sample files in
walkfit's cache; the sample files downloaded into the cache (the same files, byte for byte,
checked by sha256). Without any of them (offline), :func:`cmu_dir` is a folder of the session
holding the four clips shipped in the package and the ASF/AMC pairs of :data:`CONVERTED`,
written from two of them by :func:`walkfit.mocap._asf_amc.save_asf_amc`.

Tests that run over "every clip" take the clips the folder holds (:func:`clip_files`), so the
set is known when pytest collects. Every test that uses ``cmu_dir`` is marked ``network``;
``pytest -m "not network"`` downloads nothing.
"""
from __future__ import annotations

import functools
import os
import shutil
from pathlib import Path

import pytest

from walkfit.errors import DownloadError
from walkfit.mocap import SHARED_CLIP_FOLDER, load_bvh, reference_frame_count, save_asf_amc
from walkfit.mocap import _samples as samples
from walkfit.mocap._cmu import INDEX_FILENAME

REPO = Path(__file__).resolve().parents[1]
SHARED_CMU_DIR = SHARED_CLIP_FOLDER

#: walkfit's cache as the session starts (tests that point $WALKFIT_CACHE_DIR elsewhere for
#: themselves do not move the downloaded clips).
SAMPLES_CACHE = samples.samples_dir().parent

#: The ASF/AMC pairs of the offline folder: (BVH it is written from, ASF, AMC, line ending).
#: They are conversions of the shipped BVH, not CMU's own AMC files: the captured frames of the
#: BVH (its reference pose dropped, so BVH frame k+1 is AMC frame k, as for CMU's pairs) with
#: CMU's bone names, axes and dofs (the BVH's 1e-5 degree rounding left out: joints within
#: 1e-6 m of the BVH's); subject 08's with CRLF line endings, like CMU's own files.
CONVERTED = (("07_05.bvh", "07.asf", "07_05.amc", "\n"), ("08_07.bvh", "08.asf", "08_07.amc", "\r\n"))

_SAMPLE_NAMES = tuple(f.name for f in samples.SAMPLE_FILES)
_OFFLINE_FILES = tuple(sorted([f.name for f in samples.SHIPPED_CLIPS]
                              + [name for _, asf, amc, _ in CONVERTED for name in (asf, amc)]))
_may_download = True


def find_cmu_dir() -> Path | None:
    """A local folder of the CMU sample clips: ../shared/mocap/cmu beside the repository, else
    $WALKFIT_MOCAP_DIR when it holds every sample file; None without either."""
    if (SHARED_CMU_DIR / "07_01.bvh").is_file():
        return SHARED_CMU_DIR
    env = os.environ.get("WALKFIT_MOCAP_DIR")
    if env and all((Path(env) / name).is_file() for name in _SAMPLE_NAMES):
        return Path(env)
    return None


@functools.cache
def _clip_folder() -> Path | None:
    """The folder of real clips the tests read, or None for the offline folder (built by cmu_dir)."""
    folder = find_cmu_dir() or samples.cached_samples(SAMPLES_CACHE)
    if folder is None and _may_download:
        try:
            folder = samples.fetch_samples(cache_dir=SAMPLES_CACHE)
        except DownloadError:
            folder = None
    return folder


def clip_files() -> tuple[str, ...]:
    """The names of the files in the tests' clip folder (sorted): what tests over every clip take."""
    folder = _clip_folder()
    if folder is None:
        return _OFFLINE_FILES
    return tuple(sorted(p.name for p in folder.iterdir() if p.is_file()))


def converted_files() -> tuple[str, ...]:
    """The files of the clip folder written by the tests (:data:`CONVERTED`): none in a real folder."""
    return () if _clip_folder() is not None else tuple(n for _, asf, amc, _ in CONVERTED for n in (asf, amc))


def _network_selected(config) -> bool:
    """Whether the run's ``-m`` expression keeps tests marked ``network``."""
    expression = config.getoption("markexpr", "") or ""
    if not expression:
        return True
    from _pytest.mark.expression import Expression
    return bool(Expression.compile(expression).evaluate(lambda name, **kwargs: name == "network"))


def pytest_configure(config):
    """No download when the run leaves out the ``network`` tests."""
    global _may_download
    _may_download = _network_selected(config)


def pytest_report_header(config):
    folder = _clip_folder()
    where = folder if folder is not None else "offline: the shipped clips and ASF/AMC written from them"
    return f"walkfit test clips: {where}"


def pytest_collection_modifyitems(config, items):
    """Mark ``network`` every test that uses the real clips (they may be downloaded)."""
    for item in items:
        if "cmu_dir" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.network)


@pytest.fixture(scope="session")
def cmu_dir(tmp_path_factory) -> Path:
    """The real CMU clips: the folder of :func:`clip_files`.

    Offline, a folder of the session with the four clips shipped in the package
    (:data:`walkfit.mocap._samples.SHIPPED_CLIPS`) and, for the tests of the ASF/AMC reader, the
    pairs of :data:`CONVERTED`: ASF/AMC files written from the shipped BVH (conversions, not
    CMU's own AMC files).
    """
    folder = _clip_folder()
    if folder is not None:
        return folder
    folder = tmp_path_factory.mktemp("offline_cmu")
    for file in samples.SHIPPED_CLIPS:
        shutil.copy(samples.shipped_clip_folder() / file.name, folder / file.name)
    for bvh_name, asf_name, amc_name, newline in CONVERTED:
        bvh = load_bvh(folder / bvh_name)
        captured = bvh.frames(reference_frame_count(bvh))
        save_asf_amc(captured, folder / asf_name, folder / amc_name, dof_tolerance=1e-4,
                     name=asf_name[:-4], newline=newline)
    return folder


@pytest.fixture(scope="session")
def shared_cmu_dir() -> Path:
    """``../shared/mocap/cmu`` itself, with its CMU index and the README that describes the clips.

    Those two files have no public copy to download (the index was rebuilt from a spreadsheet),
    so the tests that read them skip without the folder.
    """
    path = find_cmu_dir()
    if path is None or not (path / INDEX_FILENAME).is_file() or not (path.parent / "README.md").is_file():
        pytest.skip("needs ../shared/mocap/cmu: its index and README have no public copy")
    return path
