"""Clip names: one grammar for the command line, Table 2 and the app, and where clips are found.

A *clip name* is one of:

``synthetic`` or ``synthetic:<K>``
    walkfit's synthetic target, a walk generated from hidden attributes with seed ``K`` (an
    integer >= 0; ``synthetic`` is seed 0). The options ``noise`` (m) and ``sway`` (deg) of
    :func:`walkfit.fitting.synthetic_reference` apply to it, and to nothing else.
``cmu:<trial>`` or a bare trial id (``07_01``)
    the CMU trial: ``<trial>.bvh``, else ``<trial>.amc`` with its ASF, in the clip folders; else
    the trial's ASF and AMC in the download cache (:func:`walkfit.mocap._cmu.cached_trial`); else,
    where the caller allows downloads, fetched from CMU's site (or the mirror named by
    ``$WALKFIT_CMU_URL``) into that cache.
``<name>``
    any other word: ``<name>.bvh``, else ``<name>.amc`` with its ASF, in the clip folders.
``<path>`` or ``file:<path>``
    a ``.bvh`` file, or an ``.amc`` file with its ASF beside it (:func:`walkfit.mocap.find_asf`)
    or given as ``asf=``. A name holding a ``/`` or a file extension (``.bvh``, ``.txt``) is
    always a path (relative to the working folder).
``<folder>`` or ``file:<folder>``
    where several clips are wanted (:func:`resolve_clips`, Table 2): every clip in it, a BVH file
    or an AMC file with its ASF (:func:`walkfit.mocap.list_local_clips`), one per name (the BVH
    when a name has both), sorted by name. Where one clip is wanted (:func:`resolve_clip`, the
    command line, the app): an :class:`~walkfit.errors.InputError` that lists them.

The clip folders are the ``folders`` a caller passes, else :func:`default_clip_folders`. A name
found there is read from the BVH before the AMC of the same name (CMU's cgspeed BVH files and
their AMC sources differ above the thorax; see :mod:`walkfit.mocap._bvh`).

The walk's ``name`` and ``source``: ``'synthetic'`` or ``'synthetic:K'`` and ``'synthetic'``; a
trial's id and ``'cmu:<trial>'``; a file's stem (``'07_01'``) and ``'file:<path>'``.

Every name that names nothing raises :class:`~walkfit.errors.InputError` with the same message
whichever caller passed it, starting ``clip '<name>':``. Reading the clip raises the readers'
:class:`~walkfit.errors.MocapFormatError` (file and line), a clip without a full cycle
:class:`~walkfit.errors.GaitDetectionError`, a failed download
:class:`~walkfit.errors.DownloadError`.

Examples
--------
>>> locate_clip("synthetic:3")
ClipLocation(name='synthetic:3', source='synthetic', path=None, asf=None, seed=3)
>>> resolve_clip("synthetic:3").phase_frames
PhaseFrames(n1=26, n2=13, n3=26)
>>> locate_clip("synthetic:x")
Traceback (most recent call last):
...
walkfit.errors.InputError: clip 'synthetic:x': a synthetic walk is 'synthetic' or
'synthetic:K' with K an integer >= 0, e.g. 'synthetic:3'
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from walkfit._validation import check_callable, check_instance, check_scalar
from walkfit.errors import InputError
from walkfit.mocap import _cmu as cmu
from walkfit.mocap import _samples as samples
from walkfit.mocap._reference import ReferenceWalk
from walkfit.mocap._tokens import is_count

#: The folder of clips beside the repository (the project's shared CMU clips), a default of
#: :func:`default_clip_folders`.
SHARED_CLIP_FOLDER = Path(__file__).resolve().parents[3] / "shared" / "mocap" / "cmu"
#: Environment variable naming a mirror of CMU's folder of subjects for downloads.
CMU_URL_ENV = "WALKFIT_CMU_URL"
#: File types that hold a clip's motion.
MOTION_SUFFIXES = (".bvh", ".amc")


def default_clip_folders() -> tuple[Path, ...]:
    """Where clip names are looked up when a caller names no folders.

    ``$WALKFIT_MOCAP_DIR`` when it is set (even when it is not a folder: a name then names
    nothing there, and the error says where it looked); else :data:`SHARED_CLIP_FOLDER` when it
    is a folder, and the sample clips in walkfit's cache when all of them are there
    (:func:`walkfit.mocap._samples.cached_samples`; ``walkfit samples`` downloads them). Last,
    always, the sample clips shipped in the package
    (:func:`walkfit.mocap._samples.shipped_clip_folder`: 07_01, 07_05, 07_12, 08_07), so those four
    trials are found offline whatever else is set.

    Returns
    -------
    tuple of Path

    Examples
    --------
    >>> default_clip_folders()[-1] == samples.shipped_clip_folder()
    True
    """
    env = cmu.mocap_dir()
    if env is not None:
        folders = [env]
    else:
        folders = [SHARED_CLIP_FOLDER] if SHARED_CLIP_FOLDER.is_dir() else []
        downloaded = samples.cached_samples()
        if downloaded is not None:
            folders.append(downloaded)
    folders.append(samples.shipped_clip_folder())
    return tuple(folders)


def cmu_base_url() -> str:
    """CMU's folder of subjects for downloads: ``$WALKFIT_CMU_URL``, else
    :data:`walkfit.mocap._cmu.CMU_BASE_URL`."""
    return os.environ.get(CMU_URL_ENV) or cmu.CMU_BASE_URL


@dataclass(frozen=True)
class ClipLocation:
    """What a clip name names: a synthetic seed, or a motion file (with its ASF), and the walk's
    name and source. Nothing is read yet; :func:`load_clip` reads it.

    Attributes
    ----------
    name : str
        The reference walk's name (``'07_01'``, ``'synthetic:3'``).
    source : str
        The walk's source (``'cmu:07_01'``, ``'file:<path>'``, ``'synthetic'``).
    path : Path or None
        The BVH or AMC file (None for a synthetic walk).
    asf : Path or None
        The ASF skeleton of an AMC file.
    seed : int or None
        The seed of a synthetic walk.
    """

    name: str
    source: str
    path: Path | None = None
    asf: Path | None = None
    seed: int | None = None


def locate_clip(name, *, folders=None, asf=None, cache_dir=None, download=False, progress=None,
                confine_to=None) -> ClipLocation:
    """Where the one clip a name names is (see the module docstring for the grammar).

    Parameters
    ----------
    name : str or os.PathLike
        A clip name, or a path.
    folders : sequence of str or Path, optional
        The clip folders names are looked up in; default :func:`default_clip_folders`.
    asf : str or Path, optional
        The ASF skeleton of an ``.amc`` file named by path (default: the one beside it).
    cache_dir : str or Path, optional
        walkfit's cache folder (default :func:`walkfit.mocap._cmu.default_cache_dir`).
    download : bool, default False
        Whether a CMU trial in neither the clip folders nor the cache may be downloaded.
    progress : callable, optional
        ``progress(bytes_done, bytes_total_or_None)`` while a trial downloads.
    confine_to : sequence of str or Path, optional
        Folders that every file or folder a name reaches by path must lie in (the app's links
        may not open other files); default: no limit.

    Returns
    -------
    ClipLocation

    Raises
    ------
    InputError
        A name of no known kind, a bad seed or trial id, a file or folder that is not there or
        lies outside ``confine_to``, a folder, a clip in none of the places looked in.
    InputTypeError
        A name that is neither a string nor a path.
    DownloadError
        When a download was allowed and failed.
    """
    found = _Finder(folders, cache_dir, download, progress, confine_to).locate(name, single=True)
    if asf is not None:
        if found[0].seed is not None or found[0].path.suffix.lower() != ".amc":
            raise InputError(f"clip {_quoted(name)}: asf= is the skeleton of an .amc file; "
                             f"this clip is {found[0].path or found[0].source}")
        found[0] = ClipLocation(found[0].name, found[0].source, found[0].path, Path(asf))
    return found[0]


def locate_clips(names, *, folders=None, cache_dir=None, download=False, progress=None,
                 confine_to=None) -> list[ClipLocation]:
    """Where the clips a list of names names are, a folder standing for every clip in it.

    Parameters
    ----------
    names : str, os.PathLike or sequence of them
        Clip names (see the module docstring); one name may be given alone.
    folders, cache_dir, download, progress, confine_to
        As for :func:`locate_clip`.

    Returns
    -------
    list of ClipLocation
        In the order given, a folder's clips sorted by name.

    Raises
    ------
    InputError, InputTypeError, DownloadError
        As for :func:`locate_clip`; also for a folder without clips.
    """
    finder = _Finder(folders, cache_dir, download, progress, confine_to)
    names = [names] if isinstance(names, (str, os.PathLike)) else list(names)
    return [location for name in names for location in finder.locate(name, single=False)]


def load_clip(location: ClipLocation, *, noise=0.0, sway=0.0) -> ReferenceWalk:
    """Read the clip at a location into its reference walk.

    Parameters
    ----------
    location : ClipLocation
    noise, sway : float, default 0
        For a synthetic walk: position noise (m, >= 0) and upper-body sway (deg, >= 0).

    Returns
    -------
    ReferenceWalk
        With the clip's ``motion`` for display (None for a synthetic walk).

    Raises
    ------
    InputError
        ``noise`` or ``sway`` out of range, or given for a clip that is not synthetic.
    MocapFormatError, GaitDetectionError
        From reading the file and cutting its cycle.
    """
    check_instance(location, "location", ClipLocation)
    noise = check_scalar(noise, "noise", min_val=0, unit="m")
    sway = check_scalar(sway, "sway", min_val=0, unit="deg")
    if location.seed is not None:
        from walkfit.mocap._synthetic import synthetic_reference

        return synthetic_reference(seed=location.seed, noise=noise, sway=sway, name=location.name)
    if noise or sway:
        raise InputError(f"clip {location.name!r}: noise and sway apply to synthetic walks only")
    from walkfit.mocap._loading import load_reference

    return load_reference(location.path, asf=location.asf, name=location.name,
                          source=location.source)


def resolve_clip(name, *, noise=0.0, sway=0.0, **where) -> ReferenceWalk:
    """The reference walk a clip name names: :func:`locate_clip` then :func:`load_clip`.

    Parameters
    ----------
    name : str or os.PathLike
        See the module docstring.
    noise, sway : float, default 0
        For a synthetic walk (see :func:`load_clip`).
    **where
        ``folders``, ``asf``, ``cache_dir``, ``download``, ``progress``, ``confine_to`` of
        :func:`locate_clip`.

    Returns
    -------
    ReferenceWalk
    """
    return load_clip(locate_clip(name, **where), noise=noise, sway=sway)


def resolve_clips(names, *, noise=0.0, sway=0.0, **where) -> list[ReferenceWalk]:
    """The reference walks of several clips, each walk's name once.

    Parameters
    ----------
    names : str, os.PathLike, ReferenceWalk or a sequence of them
        Clip names (a folder stands for its clips, see the module docstring) and ready reference
        walks, which are passed through.
    noise, sway : float, default 0
        For synthetic walks (see :func:`load_clip`).
    **where
        ``folders``, ``cache_dir``, ``download``, ``progress``, ``confine_to`` of
        :func:`locate_clips`.

    Returns
    -------
    list of ReferenceWalk
        In the order given.

    Raises
    ------
    InputError
        As for :func:`locate_clips`, and when two walks have the same name (results are kept by
        name).
    """
    items = [names] if isinstance(names, (str, os.PathLike, ReferenceWalk)) else list(names)
    walks = []
    for item in items:
        if isinstance(item, ReferenceWalk):
            walks.append(item)
        else:
            walks.extend(load_clip(location, noise=noise, sway=sway)
                         for location in locate_clips([item], **where))
    names_seen = [walk.name for walk in walks]
    repeated = sorted({n for n in names_seen if names_seen.count(n) > 1})
    if repeated:
        raise InputError(f"clips: clip names must be unique, got {repeated} more than once")
    return walks


class _Finder:
    """Turns clip names into :class:`ClipLocation` s: one method per kind of name."""

    def __init__(self, folders, cache_dir, download, progress, confine_to):
        self.folders = default_clip_folders() if folders is None else tuple(
            Path(folder) for folder in folders)
        self.cache_dir = cache_dir
        self.download = download
        self.progress = check_callable(progress, "progress", allow_none=True)
        self.confine_to = None if confine_to is None else tuple(Path(f) for f in confine_to)

    def locate(self, name, single: bool) -> list[ClipLocation]:
        if isinstance(name, os.PathLike):
            return self._path(str(name), Path(name), single)
        check_instance(name, "clip", str, "a clip name (str) or a path")
        if not name:
            raise InputError("clip '': a clip name cannot be empty; expected e.g. '07_01', "
                             "'synthetic' or a .bvh file")
        if "\x00" in name:
            raise InputError(f"clip {_quoted(name)}: a clip name cannot hold a NUL character")
        kind, sep, rest = name.partition(":")
        if kind == "synthetic":
            return [self._synthetic(name, rest if sep else None)]
        if kind == "cmu" and sep:
            return [self._trial(name, rest)]
        if kind == "file" and sep:
            if not rest:
                raise InputError(f"clip {_quoted(name)}: 'file:' needs a path, as in 'file:walks/07_01.bvh'")
            return self._path(name, Path(rest), single)
        path = Path(name)
        if "/" in name or os.sep in name or path.suffix or _probe(path.exists):
            return self._path(name, path, single)
        if _is_trial_id(name):
            return [self._trial(name, name)]
        return [self._named(name)]

    def _synthetic(self, name, seed_text) -> ClipLocation:
        if seed_text is not None and not is_count(seed_text):
            raise InputError(f"clip {_quoted(name)}: a synthetic walk is 'synthetic' or 'synthetic:K' "
                             "with K an integer >= 0, e.g. 'synthetic:3'")
        seed = 0 if seed_text is None else int(seed_text)
        return ClipLocation("synthetic" if seed == 0 else f"synthetic:{seed}", "synthetic", seed=seed)

    def _trial(self, name, trial) -> ClipLocation:
        try:
            tid = cmu.parse_trial_id(trial)
        except InputError as exc:
            raise InputError(f"clip {_quoted(name)}: {exc}") from None
        local = self._in_folders(tid.name)
        if local is not None:
            return ClipLocation(tid.name, f"cmu:{tid.name}", *local)
        files = cmu.cached_trial(tid.name, self.cache_dir)
        if files is None and not self.download:
            raise InputError(
                f"clip {_quoted(name)}: CMU trial {tid.name} is in neither the clip folders "
                f"({self._folders_text()}) nor the download cache "
                f"({cmu.cmu_cache_dir(self.cache_dir)}), and downloading is not allowed here")
        if files is None:
            files = cmu.download_trial(tid.name, cache_dir=self.cache_dir, base_url=cmu_base_url(),
                                       progress=self.progress)
        return ClipLocation(tid.name, f"cmu:{tid.name}", Path(files.amc), Path(files.asf))

    def _named(self, name) -> ClipLocation:
        local = self._in_folders(name)
        if local is None:
            raise InputError(
                f"clip {_quoted(name)} is not 'synthetic[:K]', 'cmu:<trial>', a CMU trial id, a file, "
                f"a folder, or a clip in the clip folders (looked for {_quoted(name)[1:-1]}.bvh "
                f"and .amc in {self._folders_text()})")
        return ClipLocation(name, f"file:{local[0]}", *local)

    def _path(self, name, path: Path, single: bool) -> list[ClipLocation]:
        self._check_confined(name, path)
        if _probe(path.is_dir):
            return self._folder(name, path, single)
        if not _probe(path.is_file):
            raise InputError(f"clip {_quoted(name)}: no such file or folder")
        suffix = path.suffix.lower()
        if suffix == ".asf":
            raise InputError(f"clip {_quoted(name)}: an ASF file holds a skeleton, not a motion; name "
                             "its .amc file")
        if suffix not in MOTION_SUFFIXES:
            raise InputError(f"clip {_quoted(name)}: {path.name} is not a clip file; expected a .bvh "
                             "file, or an .amc file with its .asf")
        asf = cmu.find_asf(path) if suffix == ".amc" else None
        return [ClipLocation(path.stem, f"file:{path}", path, asf)]

    def _folder(self, name, folder: Path, single: bool) -> list[ClipLocation]:
        by_name = {}
        try:
            found = cmu.list_local_clips(folder)
        except OSError as exc:
            raise InputError(f"clip {_quoted(name)}: cannot list the folder {folder} "
                             f"({exc.strerror or exc})") from None
        for clip in found:
            if clip.name not in by_name or clip.format == "bvh":
                by_name[clip.name] = clip
        if not by_name:
            raise InputError(f"clip {_quoted(name)}: the folder {folder} holds no clip (a .bvh file, or "
                             "an .amc file with its .asf)")
        if single:
            raise InputError(f"clip {_quoted(name)} is a folder of {len(by_name)} clips "
                             f"({', '.join(sorted(by_name))}): name one of them")
        return [ClipLocation(clip.name, f"file:{clip.path}", clip.path, clip.asf)
                for _, clip in sorted(by_name.items())]

    def _in_folders(self, stem: str):
        """``(path, asf)`` of ``stem.bvh``, else ``stem.amc``, in the first clip folder holding
        one (names compared case-insensitively), else None."""
        wanted = [f"{stem.lower()}{suffix}" for suffix in MOTION_SUFFIXES]
        for folder in self.folders:
            try:
                files = {p.name.lower(): p for p in folder.iterdir() if p.is_file()}
            except OSError:      # not a folder, or not readable: nothing found there
                continue
            for file_name in wanted:
                if file_name in files:
                    path = files[file_name]
                    return path, cmu.find_asf(path) if path.suffix.lower() == ".amc" else None
        return None

    def _check_confined(self, name, path: Path) -> None:
        if self.confine_to is None:
            return
        try:
            resolved = path.resolve()
        except (OSError, RuntimeError):    # a name too long, a symlink loop
            resolved = None
        if resolved is None or not any(resolved.is_relative_to(folder.resolve())
                                       for folder in self.confine_to):
            raise InputError(f"clip {_quoted(name)}: only clips in these folders can be opened here: "
                             + ", ".join(str(folder) for folder in self.confine_to))

    def _folders_text(self) -> str:
        if not self.folders:
            return "none: set $WALKFIT_MOCAP_DIR"
        return ", ".join(str(f) + ("" if f.is_dir() else " (not a folder)") for f in self.folders)


def _quoted(name) -> str:
    """A name as messages show it: its repr, shortened when long."""
    text = repr(str(name))
    return text if len(text) <= 240 else f"{text[:160]}...{text[-60:]}"


def _probe(check) -> bool:
    """A file-system test (``path.exists``, ``path.is_file``) that is False where the system
    cannot even look (a name too long, a symlink loop)."""
    try:
        return bool(check())
    except (OSError, ValueError):
        return False


def _is_trial_id(text: str) -> bool:
    try:
        cmu.parse_trial_id(text)
    except InputError:
        return False
    return True


__all__ = ["SHARED_CLIP_FOLDER", "ClipLocation", "cmu_base_url", "default_clip_folders",
           "load_clip", "locate_clip", "locate_clips", "resolve_clip", "resolve_clips"]
