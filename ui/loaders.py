"""Cached loaders: each clip is parsed once per server process, and every session gets its own copy.

``st.cache_data`` pickles what a loader returns and hands each caller a fresh copy, so one
session cannot change another's reference walk. Keys are plain values (a clip's location and the
modification time and size of its files, :func:`file_stamp`; the bytes of an upload), so a
changed file is read again.
Errors (:class:`walkfit.errors.WalkfitError`) are not cached: they propagate to the caller, which
shows them.
"""
from __future__ import annotations

from pathlib import Path

import streamlit as st

from walkfit.mocap import ClipLocation, ReferenceWalk, load_clip, reference_from_upload


def file_stamp(paths) -> tuple:
    """The path, modification time (ns) and size of each file of `paths` that exists: a cache key
    that changes when a file is written again, replaced, made or removed (the size catches a file
    rewritten with its modification time put back, as ``cp -p`` or an unpacked archive does).

    Examples
    --------
    >>> file_stamp([Path("/nowhere/07_01.bvh")])
    ()
    """
    stamp = []
    for path in sorted(Path(p) for p in paths):
        try:
            info = path.stat()
        except OSError:
            continue
        if path.is_file():
            stamp.append((str(path), info.st_mtime_ns, info.st_size))
    return tuple(stamp)


def _clip_files(location: ClipLocation) -> list:
    """The files a clip is read from: its motion file and its ASF (given, or any ASF beside an AMC,
    which the reader chooses among)."""
    if location.path is None:
        return []
    files = [location.path]
    if location.asf is not None:
        files.append(location.asf)
    elif location.path.suffix.lower() == ".amc" and location.path.parent.is_dir():
        files.extend(p for p in location.path.parent.iterdir() if p.suffix.lower() == ".asf")
    return files


@st.cache_data(max_entries=16, show_spinner="Reading the clip…")
def _read(location: ClipLocation, stamp: tuple) -> ReferenceWalk:
    del stamp  # cache key only
    return load_clip(location)


def reference(location: ClipLocation) -> ReferenceWalk:
    """The reference walk at a location (:func:`walkfit.mocap.load_clip`), read once per server.

    The cache key is the location and the modification time and size of its files (the motion
    file and its ASF: :func:`file_stamp`), so an edited file is read again.

    Parameters
    ----------
    location : walkfit.mocap.ClipLocation

    Returns
    -------
    ReferenceWalk

    Raises
    ------
    walkfit.errors.WalkfitError
        When the file cannot be read or holds no full gait cycle.
    """
    return _read(location, file_stamp(_clip_files(location)))


@st.cache_data(max_entries=8, show_spinner="Reading the upload…")
def clip_from_upload(name: str, data: bytes, asf_name: str | None = None,
                     asf_data: bytes | None = None) -> ReferenceWalk:
    """The reference walk of uploaded bytes (:func:`walkfit.mocap.reference_from_upload`).

    Raises
    ------
    walkfit.errors.WalkfitError
        The reader's error (naming the upload and line) or a gait-detection error.
    """
    return reference_from_upload(name, data, asf_name, asf_data)
