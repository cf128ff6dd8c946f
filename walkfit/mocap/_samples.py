"""The sample CMU clips: the walking trials walkfit's tests, notebooks and benchmarks use.

Seventeen files of the CMU Graphics Lab Motion Capture Database (mocap.cs.cmu.edu; the database
was created with funding from NSF EIA-0196217): cgspeed BVH conversions and native ASF/AMC files
of the normal, slow, brisk, exaggerated-stride and stylised walks. The registry
(:data:`SAMPLE_FILES`) names for each file its repository, commit, path, size and sha256; a test
checks it against the folder of clips kept beside the repository and its README.

Four of them ship inside the package (:data:`SHIPPED_CLIPS`, in :func:`shipped_clip_folder`): the
BVH files of the paper's four styles, 07_01 (walk), 07_05 (slow), 07_12 (brisk) and 08_07
(exaggerated stride), byte for byte, so that ``walkfit fit 07_01`` and the app work offline from a
plain ``pip install``. The others are fetched from their repository at the fixed commit and
checked against their sha256, so the download gives exactly the files the tests were written
against.

:func:`fetch_samples` downloads them once (through pooch, :mod:`walkfit.mocap._downloads`) into
``{cache}/samples/`` (:func:`walkfit.mocap._downloads.default_cache_dir`); later calls find them there
and fetch nothing. ``walkfit samples`` does the same from the command line.

Examples
--------
>>> [f.name for f in SAMPLE_FILES[:3]]
['07_01.bvh', '07_05.bvh', '07_05.amc']
>>> [f.name for f in SHIPPED_CLIPS]
['07_01.bvh', '07_05.bvh', '07_12.bvh', '08_07.bvh']
>>> (shipped_clip_folder() / "07_01.bvh").is_file()
True
>>> sample_url(SAMPLE_FILES[0], RAW_URL)
'https://raw.githubusercontent.com/chrystianosaraujo/motion-viewer/6d7ca60c300f123528be0fd0939cf7a584a13f65/data/07/07_01.bvh'
"""
from __future__ import annotations

import os
from dataclasses import replace
from pathlib import Path
from typing import NamedTuple

from walkfit._progress import ProgressCallback
from walkfit.errors import InputError
from walkfit.mocap._downloads import (
    DEFAULT_RETRIES,
    DEFAULT_TIMEOUT,
    DownloadOptions,
    check_url,
    default_cache_dir,
    fetch_file,
)

#: Where the files are served from: ``{RAW_URL}/{repository}/{commit}/{path}``
#: (``$WALKFIT_SAMPLES_URL`` names a mirror with the same layout instead).
RAW_URL = "https://raw.githubusercontent.com"

#: The commit of each source repository that the files were copied from.
COMMITS = {
    "chrystianosaraujo/motion-viewer": "6d7ca60c300f123528be0fd0939cf7a584a13f65",
    "jingtaoh/Mocap-Interpolation": "7b3aa155f8feed3c0626b696145a911a3217203a",
    "LiamTyler/Walk-The-Spline": "8cf7e91d4c5cf904ab5c46df387ac76001ccba84",
    "SheffieldML/GPmat": "4b5914a38ecbad9fb7a13a3392970bfc28c9d911",
    "encadyma/motion-out": "4855c55bcba49e94b683969dbd6d1e2de8ecffb8",
    "taiyoshoe/MotionCapturePy": "a33bd7821eea214fe423aa9c014ded385763efa8",
}


class SampleFile(NamedTuple):
    """One sample file: its name in walkfit (the CMU trial or subject) and where it comes from.

    Attributes
    ----------
    name : str
        The file's name in the samples folder, e.g. ``'07_01.bvh'`` (CMU's name; some sources
        named it otherwise).
    repository : str
        The GitHub repository it is copied from (``owner/name``); its commit is in :data:`COMMITS`.
    path : str
        The file's path in that repository.
    size : int
        Bytes.
    sha256 : str
        Hex digest of the file.
    """

    name: str
    repository: str
    path: str
    size: int
    sha256: str


#: The seventeen sample files: twelve trials (BVH and AMC), then the five ASF skeletons.
SAMPLE_FILES: tuple[SampleFile, ...] = (
    SampleFile("07_01.bvh", "chrystianosaraujo/motion-viewer", "data/07/07_01.bvh", 241149,
               "cdfa9eb68a9e5a684a401fd8776be6a477272f9174cb80dd14e5dad6b736d82b"),
    SampleFile("07_05.bvh", "chrystianosaraujo/motion-viewer", "data/07/07_05.bvh", 393065,
               "c80f003befdc9ed354645a0df822d0386e8f7799c18d68d44991b6c60567a5f7"),
    SampleFile("07_05.amc", "jingtaoh/Mocap-Interpolation", "07_05-walk.amc", 397689,
               "79bbf979ab1723381a18a9db6332f4e16833030088eac80ad95bd569f0f11271"),
    SampleFile("07_12.bvh", "chrystianosaraujo/motion-viewer", "data/07/07_12.bvh", 201765,
               "39a3de0fc98beda340df2cbbc62bd4e528eb09cce5b5d11bbc05f62e0a799bda"),
    SampleFile("08_01.bvh", "chrystianosaraujo/motion-viewer", "data/08/08_01.bvh", 211217,
               "60b4226fab4b4413c5f0d656f2238ef04d434841ecb2c097c503b1a6f6d4b744"),
    SampleFile("08_01.amc", "LiamTyler/Walk-The-Spline", "data/08_01.amc", 221433,
               "419bd4d87d873de13a57791f12008b107acc4a24abbc678332423390921d082c"),
    SampleFile("08_04.bvh", "chrystianosaraujo/motion-viewer", "data/08/08_04.bvh", 365919,
               "25d1ab7faa8512565b992bb263585cec0ac02ad5b23bd72cba8fd22dc7de2191"),
    SampleFile("08_07.bvh", "chrystianosaraujo/motion-viewer", "data/08/08_07.bvh", 230908,
               "52e1f924091e8f4edf78be663c18be640ad398c67b2a02b432bdc1ca5bfb927c"),
    SampleFile("02_01.amc", "taiyoshoe/MotionCapturePy", "02_01.amc", 263151,
               "e196f67e5cee0bb575e2ed105082231166a13f81f6ff7b460f6078ed66c8e43a"),
    SampleFile("35_01.amc", "SheffieldML/GPmat", "datasets/data/mocap/cmu/35/35_01.amc", 286988,
               "0743f4ea48e7e199cd56b2810b5ce81f8ede08d32ff79aa4e363c44cc4fe33aa"),
    SampleFile("131_01.amc", "encadyma/motion-out", "assets/amc/mjackson/131_01.amc", 794137,
               "930470d1979a42880dd01a6b6fe205028de69ebb142f84e32e0e83efe8447931"),
    SampleFile("131_02.amc", "encadyma/motion-out", "assets/amc/mjackson/131_02.amc", 992384,
               "a383ed5bf4b086a7e685d650cc1ee0e4c0dc702cf07fa1d7cd436cc73f46bf8d"),
    SampleFile("02.asf", "taiyoshoe/MotionCapturePy", "02.asf", 6930,
               "c50c9cf21fa50dcea0b597e8caf5a2191975cd20999935cc50ab60d44382de9b"),
    SampleFile("07.asf", "jingtaoh/Mocap-Interpolation", "07-walk.asf", 6922,
               "f1fbd8abcd9073d24189d5f33b7220974b0ac4b5223fabbb0cc07799ec7a93b3"),
    SampleFile("08.asf", "LiamTyler/Walk-The-Spline", "data/08.asf", 7265,
               "bcef1f4ec4741c1790ad488504fb0d46f2bf8409f75c7b9c88955f03c39852c9"),
    SampleFile("35.asf", "SheffieldML/GPmat", "datasets/data/mocap/cmu/35/35.asf", 7261,
               "2a8e2eda3c0d7d828566b2a9a8ab36b2b8b3864110574e8b73c8f069fded416c"),
    SampleFile("131.asf", "jingtaoh/Mocap-Interpolation", "131-dance.asf", 6934,
               "0dee16ca41ae3d9363a53b05096e96ae00132ab9a9b7aaa002f986318a4e4dfd"),
)


#: The sample files shipped in the package (:func:`shipped_clip_folder`): the BVH files of the
#: paper's four walking styles, 1.07 MB in all.
SHIPPED_CLIPS: tuple[SampleFile, ...] = tuple(
    f for f in SAMPLE_FILES if f.name in ("07_01.bvh", "07_05.bvh", "07_12.bvh", "08_07.bvh"))

#: The trial the app and the examples open by default: a normal walk, shipped in the package.
DEFAULT_CLIP = "07_01"


def shipped_clip_folder() -> Path:
    """The package's folder of sample clips (:data:`SHIPPED_CLIPS`, and their credits README.md).

    Always there: the files are package data, installed with walkfit.
    """
    return Path(__file__).resolve().parent / "sample_clips"


def samples_url() -> str:
    """Where the sample files are fetched from: ``$WALKFIT_SAMPLES_URL``, else :data:`RAW_URL`."""
    return os.environ.get("WALKFIT_SAMPLES_URL") or RAW_URL


def sample_url(file: SampleFile, base_url: str | None = None) -> str:
    """The URL of one sample file: ``{base_url}/{repository}/{commit}/{path}``.

    `base_url` defaults to :func:`samples_url`.
    """
    base = check_url(samples_url() if base_url is None else base_url, "base_url")
    return f"{base}/{file.repository}/{COMMITS[file.repository]}/{file.path}"


def samples_dir(cache_dir=None) -> Path:
    """The ``samples/`` sub-folder of `cache_dir` (default :func:`default_cache_dir`); not created."""
    return (default_cache_dir() if cache_dir is None else Path(cache_dir)) / "samples"


def cached_samples(cache_dir=None) -> Path | None:
    """The samples folder when every sample file is in it (nothing is fetched or hashed), else None."""
    folder = samples_dir(cache_dir)
    return folder if all((folder / f.name).is_file() for f in SAMPLE_FILES) else None


def sample_folder(*folders, cache_dir=None) -> Path | None:
    """The first folder at hand with the sample clips: one of `folders`, else the cache's samples.

    A folder of `folders` counts when it holds ``07_01.bvh`` (None and empty entries are passed
    over, so ``os.environ.get('WALKFIT_MOCAP_DIR')`` can be given as it is); the cache's folder
    when it holds every sample file (:func:`cached_samples`). Nothing is downloaded.

    Returns
    -------
    Path or None
        None when no folder has the clips: :func:`fetch_samples` (``walkfit samples``) gets them.
    """
    for folder in folders:
        if folder and (Path(folder) / SAMPLE_FILES[0].name).is_file():
            return Path(folder)
    return cached_samples(cache_dir)


def _select(names) -> tuple[SampleFile, ...]:
    if names is None:
        return SAMPLE_FILES
    by_name = {f.name: f for f in SAMPLE_FILES}
    names = [names] if isinstance(names, str) else list(names)
    unknown = [n for n in names if n not in by_name]
    if unknown:
        raise InputError(f"names = {unknown!r}: no such sample file; expected some of "
                         f"{sorted(by_name)}")
    return tuple(by_name[n] for n in names)


def fetch_samples(names=None, cache_dir=None, *, base_url: str | None = None,
                  timeout: float = DEFAULT_TIMEOUT, retries: int = DEFAULT_RETRIES,
                  progress: ProgressCallback | None = None) -> Path:
    """Download the sample files into the cache once; files already there with their sha256 are kept.

    Parameters
    ----------
    names : str or sequence of str, optional
        Sample file names (``'07_01.bvh'``); default all of :data:`SAMPLE_FILES`.
    cache_dir : str or Path, optional
        The cache folder (default :func:`default_cache_dir`); files go to its ``samples/`` folder.
    base_url : str, optional
        Where the repositories are served (default :func:`samples_url`: GitHub's raw files, or
        the mirror named by ``$WALKFIT_SAMPLES_URL``).
    timeout, retries
        As for :func:`walkfit.mocap._downloads.download_file`.
    progress : callable, optional
        ``progress(bytes_done, bytes_total)`` over all the files asked for (cached ones count as
        done).

    Returns
    -------
    Path
        The samples folder, holding the files asked for.

    Raises
    ------
    InputError
        For an unknown name or a bad parameter.
    DownloadError
        At the first file that cannot be fetched (naming its URL and what went wrong); files
        fetched before it stay in the cache.
    """
    files = _select(names)
    base_url = check_url(samples_url() if base_url is None else base_url, "base_url")
    options = DownloadOptions(timeout, retries, progress)
    progress = options.progress
    folder = samples_dir(cache_dir)
    total = sum(f.size for f in files)
    done = 0
    for file in files:
        each = replace(options, progress=None if progress is None else _whole(progress, total))
        fetch_file(sample_url(file, base_url), folder / file.name, sha256=file.sha256,
                   options=each, offset=done)
        done += file.size
        if progress is not None:
            progress(done, total)
    return folder


def _whole(progress: ProgressCallback, total: int) -> ProgressCallback:
    """`progress` with the total of the whole download in place of one file's."""
    return lambda done, _file_total: progress(done, total)
