"""Cached loaders: each clip is parsed once per server process, and every session gets its own copy.

``st.cache_data`` pickles what a loader returns and hands each caller a fresh copy, so one
session cannot change another's reference walk. Keys are plain values (a path and its
modification time, the bytes of an upload, a seed), so a changed file is read again.
Errors (:class:`walkfit.errors.WalkfitError`) are not cached: they propagate to the caller, which
shows them.
"""
from __future__ import annotations

from pathlib import Path

import streamlit as st

from walkfit.fitting.synthetic import synthetic_reference
from walkfit.mocap import load_motion, read_asf, reference_from_motion
from walkfit.reference import ReferenceWalk


@st.cache_data(max_entries=4, show_spinner=False)
def synthetic(seed: int) -> ReferenceWalk:
    """The synthetic target of walkfit (a walk generated from hidden attributes), for ``seed``.

    Parameters
    ----------
    seed : int
        Seed of the hidden attributes (``synthetic_reference(seed=seed)``).

    Returns
    -------
    ReferenceWalk
    """
    return synthetic_reference(seed=int(seed))


@st.cache_data(max_entries=16, show_spinner="Reading the clip…")
def clip_from_file(path: str, asf: str | None, mtime: float, source: str | None = None) -> ReferenceWalk:
    """The reference walk of a clip on disk (BVH, or AMC with its ASF).

    Parameters
    ----------
    path : str
        The BVH or AMC file.
    asf : str or None
        The ASF skeleton of an AMC file.
    mtime : float
        The file's modification time: part of the cache key only, so an edited file is re-read.
    source : str, optional
        The walk's ``source`` (default ``'file:<path>'``; ``'cmu:<trial>'`` for a CMU trial).

    Returns
    -------
    ReferenceWalk

    Raises
    ------
    walkfit.errors.WalkfitError
        When the file cannot be read or holds no full gait cycle.
    """
    del mtime  # cache key only
    motion = load_motion(path, asf=asf)
    return reference_from_motion(motion, Path(path).stem, source=source or f"file:{path}")


@st.cache_data(max_entries=8, show_spinner="Reading the upload…")
def clip_from_upload(name: str, data: bytes, asf_name: str | None = None,
                     asf_data: bytes | None = None) -> ReferenceWalk:
    """The reference walk of uploaded bytes: a BVH file, or an AMC file with its ASF.

    Parameters
    ----------
    name : str
        The uploaded file's name (``.bvh`` or ``.amc``); error messages name it.
    data : bytes
        Its content.
    asf_name, asf_data : str and bytes, optional
        The ASF skeleton, required for an AMC file.

    Returns
    -------
    ReferenceWalk

    Raises
    ------
    walkfit.errors.WalkfitError
        The reader's error (naming the upload and line) or a gait-detection error.
    """
    asf = None if asf_data is None else read_asf(asf_data, name=asf_name)  # its errors name the ASF
    motion = load_motion(data, asf=asf, name=name)
    return reference_from_motion(motion, Path(name).stem, source=f"upload:{name}")
