"""From a file to a :class:`~walkfit.mocap.ReferenceWalk`: load, normalise, retarget, cut.

:func:`load_motion` chooses the reader by extension; :func:`reference_from_motion` runs the
pipeline (heading normalisation, LOA1 positions, key frames, one cycle from K1 with the left
leg swinging); :func:`load_reference` does both. :func:`save_motion` writes a motion in the
format its file's extension names, which :func:`load_motion` reads back.
"""
from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import NamedTuple

import numpy as np

from walkfit._validation import check_instance, display_name
from walkfit.errors import InputError, MocapFormatError
from walkfit.mocap._asf_amc import CMU_FRAME_RATE, load_asf_amc, read_asf, save_asf_amc
from walkfit.mocap._bvh import load_bvh, reference_frame_count, save_bvh
from walkfit.mocap._cmu import find_asf
from walkfit.mocap._heading import normalise_heading, yaw_to_forward
from walkfit.mocap._keyframes import GaitCycle, GaitEvents, cut_cycle, detect_gait_events
from walkfit.mocap._motion import Motion
from walkfit.mocap._plausibility import (
    check_asf_units,
    check_gait,
    check_motion_body,
    check_walk_body,
    check_walking,
    plausibility_measures,
    warn_if_other_subject,
)
from walkfit.mocap._reference import ReferenceWalk
from walkfit.mocap._retarget import loa1_positions, measure_limbs, toe_tip_positions
from walkfit.walk._skeleton import loa1_skeleton


def load_motion(source, asf=None, name=None, drop_reference_frames=True,
                frame_rate=CMU_FRAME_RATE) -> Motion:
    """Read a BVH or AMC clip, choosing the reader by the file's extension.

    Parameters
    ----------
    source : str, os.PathLike or bytes
        A ``.bvh`` or ``.amc`` path, or content (then ``name`` gives the extension; content
        starting with ``HIERARCHY`` is taken as BVH).
    asf : path, bytes, AsfSkeleton or None
        The skeleton of an AMC clip; default: the subject's ASF beside the AMC
        (:func:`find_asf`).
    name : str or None
        Display name (and extension) of content given as bytes or text.
    drop_reference_frames : bool
        Drop a BVH's leading conversion poses (:func:`walkfit.mocap.reference_frame_count`),
        so that frame 0 is the first captured frame (CMU's cgspeed BVH frame k+1 is AMC frame k).
    frame_rate : float
        Frame rate of an AMC clip (AMC stores none).

    Returns
    -------
    Motion

    Raises
    ------
    MocapFormatError
        For an unreadable file, an unknown extension, or an AMC without an ASF.
    """
    is_path = not isinstance(source, (bytes, bytearray)) and not (
        isinstance(source, str) and ("\n" in source or "\r" in source))
    label = str(source) if is_path else (name or "")
    suffix = Path(label).suffix.lower() if label else ""
    guessed = False
    if not suffix and not is_path:
        head = source[:64]
        if isinstance(head, (bytes, bytearray)):
            head = head.decode("utf-8", "replace")
        suffix = ".bvh" if head.lstrip("\ufeff \t\r\n").upper().startswith("HIERARCHY") else ".amc"
        guessed = True
    where = label if is_path else f"<upload {name}>" if name else "<text>"
    if suffix == ".bvh":
        motion = load_bvh(source, name=name)
        if drop_reference_frames:
            skip = reference_frame_count(motion)
            if skip:
                motion = motion.frames(skip)
        return motion
    if suffix == ".amc":
        if asf is None:
            asf = find_asf(source) if is_path else None
            if asf is None:
                if guessed:
                    raise MocapFormatError(
                        where, None, "not a BVH file (no HIERARCHY at the start); an AMC clip "
                        "needs its ASF skeleton (asf=) and a name ending in .amc")
                raise MocapFormatError(
                    where, None, "an AMC clip needs its ASF skeleton: none found beside it "
                    "(looked for <subject>.asf, e.g. 07.asf for 07_05.amc); pass asf=")
        skeleton = asf if not isinstance(asf, (str, Path, bytes, bytearray)) else read_asf(asf)
        check_asf_units(skeleton)
        warn_if_other_subject(label or where, skeleton)
        return load_asf_amc(skeleton, source, name=name, frame_rate=frame_rate)
    if suffix == ".asf":
        raise MocapFormatError(where, None, "an ASF file holds a skeleton, not a motion: load its .amc")
    raise MocapFormatError(where, None,
                           f"unknown motion file type {suffix or '(none)'!r}: expected .bvh or .amc")


def save_motion(motion: Motion, path, asf_path=None) -> Path:
    """Write a motion in the format of its file's extension, as :func:`load_motion` reads it back.

    Parameters
    ----------
    motion : Motion
        For ``.bvh`` anything :func:`~walkfit.mocap.save_bvh` takes (a procedural walk too).
    path : str or os.PathLike
        A ``.bvh`` or ``.amc`` file.
    asf_path : str, os.PathLike or None
        The ASF skeleton of an ``.amc`` (default: beside it, with its name: ``walk.asf`` for
        ``walk.amc``).

    Returns
    -------
    pathlib.Path
        The motion's file.

    Raises
    ------
    InputError
        For an extension other than ``.bvh`` and ``.amc``; for an ASF given with a BVH; for a
        default ASF that :func:`load_motion` would not find because the subject's ASF
        (``07.asf`` for ``07_05.amc``) is beside it.
    OutputError
        When a file cannot be written.

    Notes
    -----
    An AMC stores no frame rate: read one back with ``load_motion(path, frame_rate=...)`` unless it
    is CMU's 120 frames per second.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".bvh":
        if asf_path is not None:
            raise InputError(f"save_motion: {path.name} is a BVH file, which holds its skeleton; "
                             "asf_path is for .amc files")
        return save_bvh(motion, path)
    if suffix != ".amc":
        raise InputError(f"save_motion: unknown motion file type {suffix or '(none)'!r} of {path}: "
                         "expected .bvh or .amc")
    if asf_path is None:
        asf_path = path.with_suffix(".asf")
        subject = path.with_name(f"{path.stem.split('_')[0]}.asf")
        if subject != asf_path and subject.exists():
            raise InputError(f"save_motion: {subject} is beside {path.name}, and load_motion would "
                             f"read that skeleton instead of {asf_path.name}; pass asf_path=")
    save_asf_amc(motion, asf_path, path)
    return path


class ClipGait(NamedTuple):
    """A clip's gait: what :func:`clip_gait` finds.

    Attributes
    ----------
    walked : Motion
        The clip heading-normalised (:func:`~walkfit.mocap.normalise_heading`).
    targets : ndarray, shape (F, 21, 3)
        Its LOA1 positions (:func:`~walkfit.mocap.loa1_positions`).
    events : GaitEvents
        The gait events of both legs (:func:`~walkfit.mocap.detect_gait_events`).
    cycle : GaitCycle
        The cut cycle (:func:`~walkfit.mocap.cut_cycle`).
    """

    walked: Motion
    targets: np.ndarray
    events: GaitEvents
    cycle: GaitCycle


def clip_gait(motion: Motion, overrides=None, cycle=None) -> ClipGait:
    """Normalise a clip's heading, take its LOA1 positions, detect its gait events, cut a cycle;
    refuse a clip that is no human walk (:mod:`walkfit.mocap._plausibility`) on the way.

    Parameters
    ----------
    motion : Motion
        A walking clip without leading conversion poses (as :func:`load_motion` returns it).
    overrides, cycle
        As for :func:`~walkfit.mocap.cut_cycle` (frames of ``motion``).

    Returns
    -------
    ClipGait

    Raises
    ------
    ImplausibleClipError
        A body, frame rate, speed, step or units outside human ranges, or a run.
    GaitDetectionError
        No complete gait cycle.
    """
    check_motion_body(motion)
    walked = normalise_heading(motion)
    every = walked.positions()
    targets = loa1_positions(walked, every)
    where = walked.source.removeprefix("file:")
    check_walk_body(targets, where)
    check_walking(targets, where)
    events = detect_gait_events(targets, walked.frame_rate, toe_tip_positions(walked, every))
    cut = cut_cycle(events, overrides, cycle)
    check_gait(plausibility_measures(targets, events.walking_speed, cut.start, cut.stop), where)
    return ClipGait(walked, targets, events, cut)


def reference_from_motion(motion: Motion, name: str, source=None, overrides=None,
                          cycle=None) -> ReferenceWalk:
    """The reference walk of a clip: one gait cycle of LOA1 positions from K1 (left swinging).

    Steps: :func:`~walkfit.mocap.normalise_heading` (floor at y = 0),
    :func:`~walkfit.mocap.loa1_positions`, :func:`~walkfit.mocap.detect_gait_events`,
    :func:`~walkfit.mocap.cut_cycle`; the cycle is then turned about +Y so that its own
    root travel points along +Z and moved so that its first root position has x = z = 0.

    Parameters
    ----------
    motion : Motion
        A walking clip.
    name : str
        Short name (``'07_01'``).
    source : str or None
        ``'file:<path>'``, ``'cmu:<trial>'``, ``'upload:<name>'``; default ``motion.source``.
        (A mapping passed here is taken as ``overrides``, for callers of the older
        ``reference_from_motion(motion, name, overrides)`` form.)
    overrides : dict of str to int or None
        Key frames set by hand, as frames of ``motion`` (see :func:`~walkfit.mocap.cut_cycle`).
        Leading conversion poses (:func:`~walkfit.mocap.reference_frame_count`, e.g. from a
        cgspeed BVH read with :func:`~walkfit.mocap.load_bvh`) are dropped first; override
        frames still count them.
    cycle : int or None
        Which complete cycle (default: the one nearest the clip's middle).

    Returns
    -------
    ReferenceWalk
        ``positions`` (F, 21, 3) with F = the cycle's frames; ``skeleton`` the symmetric LOA1
        skeleton of the performer's measured limbs; ``key_frames`` inside the cycle;
        ``motion`` the clip's cycle in the same frame of reference as ``positions``.

    Raises
    ------
    GaitDetectionError
        When no complete gait cycle is found.
    MocapFormatError
        When the skeleton lacks joints needed for LOA1.
    """
    if isinstance(source, Mapping) and overrides is None:
        source, overrides = None, source
    check_instance(name, "name", str, "a non-empty string")
    if not name:
        raise InputError("name must be a non-empty string, got ''")
    skip = reference_frame_count(motion)  # a cgspeed BVH read with load_bvh still has its pose
    if skip:
        overrides = {k: v - skip for k, v in (overrides or {}).items()}
        motion = motion.frames(skip)
    walked, targets, _, cyc = clip_gait(motion, overrides, cycle)
    limbs = measure_limbs(targets)
    skeleton = loa1_skeleton(limbs)
    part = walked.frames(cyc.start, cyc.stop)
    travel = targets[cyc.stop - 1, 0] - targets[cyc.start, 0]
    travel[1] = 0.0
    yaw = yaw_to_forward(travel / np.linalg.norm(travel)) if np.linalg.norm(travel) > 1e-6 else np.eye(3)
    origin = targets[cyc.start, 0].copy()
    origin[1] = 0.0
    positions = (targets[cyc.start:cyc.stop] - origin) @ yaw.T
    rotations = part.local_rotations.copy()
    rotations[:, 0] = yaw @ rotations[:, 0]
    shown = Motion(part.skeleton, (part.root_positions - origin) @ yaw.T, rotations,
                   part.frame_rate, part.source,
                   None if part.translations is None else part.translations)
    if source is None:
        source = motion.source if motion.source.startswith(("file:", "cmu:", "upload:", "synthetic")) \
            else f"upload:{motion.source.strip('<>').removeprefix('upload ')}"
    return ReferenceWalk(
        name=name, positions=positions, skeleton=skeleton, phase_frames=cyc.phase_frames,
        frame_rate=walked.frame_rate, source=str(source), key_frames=cyc.relative_key_frames(),
        motion=shown,
    )


def load_reference(path, asf=None, name=None, overrides=None, cycle=None,
                   source=None) -> ReferenceWalk:
    """:func:`load_motion` then :func:`reference_from_motion`, named after the file.

    Parameters
    ----------
    path : str or os.PathLike
        A ``.bvh`` or ``.amc`` file.
    asf : path or None
        The ASF of an AMC (default: beside it).
    name : str or None
        Default: the file's stem (``'07_01'``).
    overrides, cycle
        As for :func:`reference_from_motion`.
    source : str or None
        The walk's source; default ``'file:<path>'``.

    Returns
    -------
    ReferenceWalk
    """
    motion = load_motion(path, asf=asf)
    return reference_from_motion(motion, name or Path(display_name(path)).stem,
                                 source=source or f"file:{path}", overrides=overrides, cycle=cycle)
