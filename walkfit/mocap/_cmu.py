"""The CMU motion-capture catalogue, downloads from CMU's site, and a local folder of clips.

Three sources of clips for walkfit:

* **the catalogue**: CMU trial ids (``'07_01'`` = subject 7, take 1) and their descriptions, read
  from an index file in the format of B. Hahne's ``cmu-mocap-index-text.txt`` when one is at hand
  (walkfit ships no copy of CMU's files);
* **downloads**: :func:`download_trial` fetches a subject's ASF and a trial's AMC from
  ``http://mocap.cs.cmu.edu/subjects/`` into a user cache folder (:func:`default_cache_dir`)
  through pooch (:mod:`walkfit.mocap._downloads`: timeouts, retries, sha256 checks where the hash is
  known, no partial files);
* **a local folder** (``$WALKFIT_MOCAP_DIR`` or a folder the app passes from a setting):
  :func:`list_local_clips` finds BVH files and AMC files with their ASF beside.
"""
from __future__ import annotations

import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from walkfit._progress import ProgressCallback
from walkfit._validation import check_instance
from walkfit.errors import DownloadError, InputError, InputTypeError, MocapFormatError
from walkfit.mocap._downloads import (
    DEFAULT_RETRIES,
    DEFAULT_TIMEOUT,
    DownloadOptions,
    check_url,
    default_cache_dir,
    download_file,
    fetch_file,
)

#: CMU's folder of subjects; a trial's files are ``{base}/07/07.asf`` and ``{base}/07/07_01.amc``.
CMU_BASE_URL = "http://mocap.cs.cmu.edu/subjects"

#: File name of the CMU index (descriptions of every trial) looked for in folders and the cache.
INDEX_FILENAME = "cmu-mocap-index-text.txt"

#: The four walking styles walkfit fits (the paper's four unnamed CMU clips), name -> trial id.
DEFAULT_STYLES: Mapping[str, str] = {
    "normal": "07_01",
    "slow": "07_05",
    "brisk": "07_12",
    "exaggerated stride": "08_07",
}
#: The same four trials the other way round, trial id -> style, in the paper's order (style 1-4).
STYLE_OF_TRIAL: Mapping[str, str] = {trial: style for style, trial in DEFAULT_STYLES.items()}
#: Every CMU walking trial among the project's shared clips (``../shared/mocap/cmu``): the four
#: styles and four more walks by subjects 2, 8 and 35 (the ``131_*`` clips there are stylised
#: dance moves, not walks). The scripts that measure "every walking clip" run over these.
WALKING_TRIALS: tuple[str, ...] = ("02_01", "07_01", "07_05", "07_12", "08_01", "08_04", "08_07", "35_01")

#: sha256 of CMU files whose original bytes are known (``35.asf`` and ``35_01.amc`` match the
#: hashes recorded for CMU's own downloads; see ``../shared/mocap/README.md``).
KNOWN_SHA256: Mapping[str, str] = {
    "35.asf": "2a8e2eda3c0d7d828566b2a9a8ab36b2b8b3864110574e8b73c8f069fded416c",
    "35_01.amc": "0743f4ea48e7e199cd56b2810b5ce81f8ede08d32ff79aa4e363c44cc4fe33aa",
}

_TRIAL_RE = re.compile(r"(\d{2,3})_(\d{2})")
_SUBJECT_RE = re.compile(r"\d{1,3}")
_SUBJECT_LINE_RE = re.compile(r"Subject\s*#\s*(\d{1,3})\s*(?:\((.*)\))?\s*$")
_TRIAL_LINE_RE = re.compile(r"(\d{2,3}_\d{2})\t(.*)$")


# ---------------------------------------------------------------------------------------------
# Trial and subject ids


class TrialId(NamedTuple):
    """A CMU trial id split into its parts, e.g. ``TrialId('07', '01')`` for ``'07_01'``."""

    subject: str
    take: str

    @property
    def name(self) -> str:
        """The trial id as CMU writes it, e.g. ``'07_01'``."""
        return f"{self.subject}_{self.take}"


def parse_trial_id(trial) -> TrialId:
    """Validate a CMU trial id such as ``'07_01'`` and split it.

    Parameters
    ----------
    trial : str
        ``SS_TT``: the subject as two or three digits (``07``, ``131``), an underscore, the take as
        two digits.

    Returns
    -------
    TrialId
        ``(subject, take)`` as strings.

    Raises
    ------
    InputError
        If `trial` is a string not of that form.
    InputTypeError
        If `trial` is not a string.

    Examples
    --------
    >>> parse_trial_id('07_01')
    TrialId(subject='07', take='01')
    >>> parse_trial_id('131_02').name
    '131_02'
    >>> parse_trial_id('7_1')
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: trial='7_1' is not a CMU trial id: expected SS_TT with a 2- or
    3-digit subject and a 2-digit take, e.g. '07_01'
    """
    message = (f"trial={trial!r} is not a CMU trial id: expected SS_TT with a 2- or 3-digit "
               "subject and a 2-digit take, e.g. '07_01'")
    if not isinstance(trial, str):
        raise InputTypeError(message)
    match = _TRIAL_RE.fullmatch(trial.strip())
    if match is None or int(match.group(1)) == 0 or int(match.group(2)) == 0:
        raise InputError(message)
    return TrialId(match.group(1), match.group(2))


def subject_id(subject) -> str:
    """Normalise a CMU subject number to CMU's spelling (at least two digits).

    Parameters
    ----------
    subject : int or str
        A subject number 1-999 (``7``, ``'7'``, ``'07'``, ``'131'``) or a trial id (``'07_01'``),
        whose subject is returned.

    Returns
    -------
    str
        ``'07'``, ``'131'``.

    Examples
    --------
    >>> subject_id(7), subject_id('131'), subject_id('08_07')
    ('07', '131', '08')
    """
    if isinstance(subject, str) and "_" in subject:
        return parse_trial_id(subject).subject
    message = f"subject={subject!r} is not a CMU subject number (1-999)"
    if isinstance(subject, bool) or not isinstance(subject, (int, str)):
        raise InputTypeError(message)
    if isinstance(subject, int):
        number = subject
    elif _SUBJECT_RE.fullmatch(subject.strip()):
        number = int(subject.strip())
    else:
        raise InputError(message)
    if not 1 <= number <= 999:
        raise InputError(message)
    return f"{number:02d}"


def trial_urls(trial, base_url: str = CMU_BASE_URL) -> tuple[str, str]:
    """The URLs of a trial's ASF (its subject's skeleton) and AMC (the motion) on CMU's site.

    Examples
    --------
    >>> trial_urls('07_01')
    ('http://mocap.cs.cmu.edu/subjects/07/07.asf', 'http://mocap.cs.cmu.edu/subjects/07/07_01.amc')
    """
    tid = parse_trial_id(trial)
    base = check_url(base_url, "base_url")
    return f"{base}/{tid.subject}/{tid.subject}.asf", f"{base}/{tid.subject}/{tid.name}.amc"


# ---------------------------------------------------------------------------------------------
# The index of descriptions


@dataclass(frozen=True)
class CmuIndex:
    """Descriptions of CMU subjects and trials, read from an index file.

    Attributes
    ----------
    subjects : dict[str, str]
        Subject id (``'07'``) -> description (``'walk'``).
    trials : dict[str, str]
        Trial id (``'07_01'``) -> description, in file order.
    source : str
        Where the index was read from (a path, or ``'<text>'``).
    """

    subjects: dict
    trials: dict
    source: str = "<text>"

    def describe(self, trial) -> str | None:
        """The description of a trial, or None when the index does not list it."""
        return self.trials.get(parse_trial_id(trial).name)

    def trials_of(self, subject) -> tuple[str, ...]:
        """The trial ids of one subject, in file order."""
        prefix = subject_id(subject) + "_"
        return tuple(t for t in self.trials if t.startswith(prefix))

    def search(self, words: str) -> tuple[str, ...]:
        """Trial ids whose description contains every word of `words` (case-insensitive).

        Examples
        --------
        >>> index = parse_index("Subject #7 (walk)\\n\\n07_01\\twalk\\n07_12\\tbrisk walk\\n")
        >>> index.search('brisk WALK')
        ('07_12',)
        """
        wanted = words.lower().split()
        return tuple(t for t, d in self.trials.items() if all(w in d.lower() for w in wanted))

    def __len__(self) -> int:
        return len(self.trials)


def parse_index(text: str, source: str = "<text>") -> CmuIndex:
    """Parse an index in the format of ``cmu-mocap-index-text.txt``.

    The format: free header lines, then per subject a line ``Subject #7 (walk)`` followed by one
    line per trial, ``07_01<TAB>description``. Other lines are ignored. CRLF or LF.

    Parameters
    ----------
    text : str
        The index's text.
    source : str
        Name used in error messages.

    Returns
    -------
    CmuIndex

    Raises
    ------
    MocapFormatError
        If no trial line is found, a trial is listed twice, or a trial line follows a subject
        line of another subject.

    Examples
    --------
    >>> index = parse_index("Subject #8 (walk)\\n\\n08_07\\twalk, exaggerated stride\\n")
    >>> index.describe('08_07'), index.subjects['08']
    ('walk, exaggerated stride', 'walk')
    """
    subjects: dict[str, str] = {}
    trials: dict[str, str] = {}
    current = None
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.rstrip("\r")
        subject_match = _SUBJECT_LINE_RE.match(line.strip())
        if subject_match:
            current = subject_id(subject_match.group(1))
            subjects[current] = (subject_match.group(2) or "").strip()
            continue
        trial_match = _TRIAL_LINE_RE.match(line)
        if not trial_match:
            continue
        trial = trial_match.group(1)
        if trial in trials:
            raise MocapFormatError(source, number, f"trial {trial} is listed twice")
        if current is not None and parse_trial_id(trial).subject != current:
            raise MocapFormatError(source, number,
                                   f"trial {trial} is listed under subject {current}")
        trials[trial] = trial_match.group(2).strip()
    if not trials:
        raise MocapFormatError(source, None, "no trial lines ('07_01<TAB>description') found: "
                                             "not a CMU index file")
    return CmuIndex(subjects=subjects, trials=trials, source=source)


def read_index(path) -> CmuIndex:
    """Read a CMU index file (see :func:`parse_index`); UTF-8, with a Latin-1 fallback.

    Raises
    ------
    MocapFormatError
        If the file cannot be read or holds no trial lines.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise MocapFormatError(path, None, f"cannot read the CMU index: {exc.strerror}") from exc
    if b"\0" in data[:4096]:
        raise MocapFormatError(path, None, "binary data, not a CMU index text file")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        text = data.decode("latin-1")
    return parse_index(text, source=str(path))


def find_index(index=None, folders=(), cache_dir=None) -> Path | None:
    """Where a CMU index file is at hand, or None.

    Looked for in this order: `index` (a path given explicitly; must exist), ``INDEX_FILENAME`` in
    each of `folders`, in ``$WALKFIT_MOCAP_DIR``, and in the cache's ``cmu/`` folder.

    Parameters
    ----------
    index : str or Path, optional
        An explicit index file.
    folders : sequence of str or Path
        Extra folders to look in (e.g. the app's clip folder).
    cache_dir : str or Path, optional
        The cache folder (default :func:`default_cache_dir`).

    Raises
    ------
    InputError
        If `index` is given but is not a file.
    """
    if index is not None:
        path = Path(index)
        if not path.is_file():
            raise InputError(f"index={str(index)!r} is not a file")
        return path
    candidates = [Path(folder) / INDEX_FILENAME for folder in folders]
    env = os.environ.get("WALKFIT_MOCAP_DIR")
    if env:
        candidates.append(Path(env) / INDEX_FILENAME)
    candidates.append(cmu_cache_dir(cache_dir) / INDEX_FILENAME)
    return next((path for path in candidates if path.is_file()), None)


def load_index(index=None, folders=(), cache_dir=None) -> CmuIndex | None:
    """The CMU index found by :func:`find_index`, parsed, or None when there is none."""
    path = find_index(index, folders, cache_dir)
    return None if path is None else read_index(path)


# ---------------------------------------------------------------------------------------------
# The cache folder and downloads


def cmu_cache_dir(cache_dir=None) -> Path:
    """The ``cmu/`` sub-folder of `cache_dir` (default :func:`default_cache_dir`)."""
    return (default_cache_dir() if cache_dir is None else Path(cache_dir)) / "cmu"


@dataclass(frozen=True)
class TrialFiles:
    """The files of a downloaded CMU trial.

    Attributes
    ----------
    trial : str
        The trial id, e.g. ``'07_01'``.
    asf : Path
        The subject's skeleton file.
    amc : Path
        The trial's motion file.
    downloaded : tuple of Path
        The files fetched by this call (empty when both were already cached).
    """

    trial: str
    asf: Path
    amc: Path
    downloaded: tuple = ()


def cached_trial(trial, cache_dir=None) -> TrialFiles | None:
    """The trial's files when both are in the cache already, else None (nothing is fetched)."""
    tid = parse_trial_id(trial)
    folder = cmu_cache_dir(cache_dir)
    asf, amc = folder / f"{tid.subject}.asf", folder / f"{tid.name}.amc"
    return TrialFiles(tid.name, asf, amc) if asf.is_file() and amc.is_file() else None


def download_trial(trial, cache_dir=None, base_url: str = CMU_BASE_URL,
                   timeout: float = DEFAULT_TIMEOUT, retries: int = DEFAULT_RETRIES,
                   sha256: Mapping[str, str] | None = None,
                   progress: ProgressCallback | None = None) -> TrialFiles:
    """Download a CMU trial's ASF and AMC into the cache (files already there are kept).

    The subject's ASF (``{base_url}/07/07.asf``) and the trial's AMC (``{base_url}/07/07_01.amc``)
    are saved as ``{cache}/cmu/07.asf`` and ``{cache}/cmu/07_01.amc`` by
    :func:`walkfit.mocap._downloads.download_file` (pooch: temporary file, sha256 where known, retries).
    A cached file whose known sha256 does not match is fetched again. A file that is not an
    ASF or AMC file (such as an HTML error page sent with status 200) is refused.

    Parameters
    ----------
    trial : str
        CMU trial id, e.g. ``'07_01'``.
    cache_dir : str or Path, optional
        The cache folder (default :func:`default_cache_dir`); files go to its ``cmu/`` sub-folder.
    base_url : str
        The server's folder of subjects (default CMU's; tests point it at a local server).
    timeout : float
        Seconds to wait for the connection and for each read, > 0.
    retries : int
        Further attempts after a dropped connection, a timeout, a server error or a checksum
        mismatch, >= 0.
    sha256 : mapping of str to str, optional
        File name -> expected hex sha256; default :data:`KNOWN_SHA256`.
    progress : callable, optional
        ``progress(bytes_done, bytes_total_or_None)``, counted over both files (the total grows
        when the AMC's size becomes known). The terminal's bar:
        ``walkfit._progress.TerminalProgress('07_01', unit='B')``.

    Returns
    -------
    TrialFiles

    Raises
    ------
    InputError
        For a bad trial id or parameter (before any network use).
    DownloadError
        Naming the URL and what happened: offline, timeout, dropped connection, HTTP error (404:
        no such trial), not an ASF/AMC file, or checksum mismatch. No partial file is left behind.
    """
    tid = parse_trial_id(trial)
    asf_url, amc_url = trial_urls(tid.name, base_url)
    options = DownloadOptions(timeout, retries, progress)
    hashes = KNOWN_SHA256 if sha256 is None else check_instance(sha256, "sha256", Mapping,
                                                                "a mapping of file name to sha256")
    folder = cmu_cache_dir(cache_dir)
    jobs = [(asf_url, folder / f"{tid.subject}.asf", _looks_like_asf),
            (amc_url, folder / f"{tid.name}.amc", _looks_like_amc)]
    fetched = []
    offset = 0
    for url, dest, check in jobs:
        if fetch_file(url, dest, sha256=hashes.get(dest.name), options=options, check=check,
                      offset=offset,
                      missing=f"no such file on the server: is {tid.name} a CMU trial id?"):
            fetched.append(dest)
        offset += dest.stat().st_size
    return TrialFiles(tid.name, jobs[0][1], jobs[1][1], tuple(fetched))


def download_index(url: str, cache_dir=None, *, timeout: float = DEFAULT_TIMEOUT,
                   retries: int = DEFAULT_RETRIES, progress: ProgressCallback | None = None) -> Path:
    """Download a CMU index file (format of ``cmu-mocap-index-text.txt``) into the cache.

    It is saved as ``{cache}/cmu/cmu-mocap-index-text.txt``, where :func:`find_index` and
    :func:`load_index` look for it, only if it parses as an index; a copy already there is
    replaced. walkfit knows no fixed address for this file (CMU's site does not serve it), so
    `url` is required.

    Parameters
    ----------
    url : str
        Where the index is.
    cache_dir : str or Path, optional
        The cache folder (default :func:`default_cache_dir`).
    timeout, retries, progress
        As for :func:`download_trial`.

    Returns
    -------
    Path
        The saved index.

    Raises
    ------
    DownloadError
        When the download fails or the file is not a CMU index (nothing is saved then).
    """
    def check(head: bytes):
        if _looks_like_html(head) or b"\0" in head:
            return "the server sent something that is not a CMU index text file"
        return None

    dest = cmu_cache_dir(cache_dir) / INDEX_FILENAME
    part = dest.with_name(f".{INDEX_FILENAME}.new")
    part.unlink(missing_ok=True)
    download_file(url, part, timeout=timeout, retries=retries, progress=progress, check=check)
    try:
        read_index(part)
    except MocapFormatError as exc:
        part.unlink(missing_ok=True)
        raise DownloadError(f"download of {url} failed: not a CMU index ({exc.reason})") from exc
    os.replace(part, dest)
    return dest


def _looks_like_html(head: bytes) -> bool:
    start = head.lstrip()[:200].lower()
    return start.startswith((b"<!doctype", b"<html", b"<?xml", b"<head", b"<body"))


def _looks_like_asf(head: bytes) -> str | None:
    if _looks_like_html(head) or b":" not in head or b"\0" in head:
        return "the server sent something that is not an ASF skeleton file"
    return None


def _looks_like_amc(head: bytes) -> str | None:
    if _looks_like_html(head) or b"\0" in head or not re.search(rb"(?m)^\s*\d+\s*$", head):
        return "the server sent something that is not an AMC motion file"
    return None


# ---------------------------------------------------------------------------------------------
# A local folder of clips


@dataclass(frozen=True)
class LocalClip:
    """A motion-capture clip found in a local folder.

    Attributes
    ----------
    name : str
        The file name without extension, e.g. ``'07_01'``.
    path : Path
        The BVH or AMC file.
    format : str
        ``'bvh'`` or ``'amc'``.
    asf : Path or None
        The ASF skeleton beside an AMC (None for BVH).
    trial : str or None
        The CMU trial id when the name is one.
    description : str or None
        The CMU description when an index lists the trial.
    """

    name: str
    path: Path
    format: str
    asf: Path | None = None
    trial: str | None = None
    description: str | None = None

    @property
    def label(self) -> str:
        """A one-line label for menus, e.g. ``'07_01 (walk) [bvh]'``."""
        text = self.name if self.description is None else f"{self.name} ({self.description})"
        return f"{text} [{self.format}]"


def mocap_dir() -> Path | None:
    """The folder named by ``$WALKFIT_MOCAP_DIR``, or None when the variable is unset or empty."""
    env = os.environ.get("WALKFIT_MOCAP_DIR")
    return Path(env).expanduser() if env else None


def list_local_clips(folder=None, index=None) -> list[LocalClip]:
    """The clips in a local folder: BVH files, and AMC files with their ASF beside.

    An AMC's ASF is found by :func:`find_asf`; an AMC without one is left out. Descriptions come from
    a CMU index: `index` if given, else one found in the folder (:func:`find_index`).

    Parameters
    ----------
    folder : str or Path, optional
        The folder (not searched recursively); default ``$WALKFIT_MOCAP_DIR``. With neither, the
        result is empty.
    index : CmuIndex or str or Path, optional
        Descriptions of CMU trials.

    Returns
    -------
    list of LocalClip
        Sorted by name, then format.

    Raises
    ------
    InputError
        If `folder` is given (or set in the environment) but is not a folder.
    """
    if folder is None:
        folder = mocap_dir()
        if folder is None:
            return []
    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(f"folder={str(folder)!r} is not a folder")
    if index is not None and not isinstance(index, CmuIndex):
        index = read_index(index)
    if index is None:
        path = folder / INDEX_FILENAME
        index = read_index(path) if path.is_file() else None
    files = sorted(p for p in folder.iterdir() if p.is_file())
    clips = []
    for path in files:
        kind = path.suffix.lower().lstrip(".")
        if kind not in ("bvh", "amc"):
            continue
        asf = find_asf(path) if kind == "amc" else None
        if kind == "amc" and asf is None:
            continue
        trial = path.stem if _TRIAL_RE.fullmatch(path.stem) else None
        description = None
        if trial is not None and index is not None:
            description = index.trials.get(trial)
        clips.append(LocalClip(path.stem, path, kind, asf, trial, description))
    return sorted(clips, key=lambda clip: (clip.name, clip.format))



def find_asf(amc_path) -> Path | None:
    """The ASF skeleton of an AMC clip, from the files beside it, or None.

    In this order (file names compared case-insensitively): the subject's (``07.asf`` for
    ``07_05.amc``: the name up to the first ``_``), one with the AMC's own name
    (``07_05.asf``), else the only ASF in the folder.

    Examples
    --------
    >>> find_asf("/nowhere/07_05.amc") is None
    True
    """
    path = Path(amc_path)
    try:
        asfs = {p.name.lower(): p for p in path.parent.iterdir()
                if p.suffix.lower() == ".asf" and p.is_file()}
    except OSError:
        return None
    stem = path.stem.lower()
    for name in (f"{stem.split('_')[0]}.asf", f"{stem}.asf"):
        if name in asfs:
            return asfs[name]
    return next(iter(asfs.values())) if len(asfs) == 1 else None
