"""Cached loaders: each clip is parsed once per server process, and every session gets its own copy.

``st.cache_data`` pickles what a loader returns and hands each caller a fresh copy, so one
session cannot change another's reference walk. Keys are plain values (a clip's location and its
file's modification time, the bytes of an upload), so a changed file is read again.
Errors (:class:`walkfit.errors.WalkfitError`) are not cached: they propagate to the caller, which
shows them.
"""
from __future__ import annotations

import streamlit as st

from walkfit.mocap import ClipLocation, ReferenceWalk, load_clip, reference_from_upload


@st.cache_data(max_entries=16, show_spinner="Reading the clip…")
def _read(location: ClipLocation, mtime: float | None) -> ReferenceWalk:
    del mtime  # cache key only
    return load_clip(location)


def reference(location: ClipLocation) -> ReferenceWalk:
    """The reference walk at a location (:func:`walkfit.mocap.load_clip`), read once per server.

    The cache key is the location and its file's modification time, so an edited file is read
    again.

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
    mtime = None if location.path is None or not location.path.is_file() else location.path.stat().st_mtime
    return _read(location, mtime)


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
