"""``python -m walkfit inspect CLIP [--json]``: what walkfit reads and detects in a mocap clip.

Prints frames, frame rate and duration; the gait events detected for each leg (legs crossing,
heel strikes, toe offs); the cut gait cycle with its key frames; n1/n2/n3; and the measured step
length, step height and walking speed. ``CLIP`` is a ``.bvh`` or ``.amc`` file (an AMC finds its
subject's ASF beside it, ``07_05.amc`` -> ``07.asf``, or takes ``--asf``), a CMU trial (``07_01``
or ``cmu:07_01``) or a clip name, as for ``fit`` (see :mod:`walkfit.mocap._clips`). ``--key K2_left=57``
(repeatable) sets a key frame by hand, as a frame of the clip.
"""
from __future__ import annotations

import argparse
import json

from walkfit.errors import InputError
from walkfit.mocap._bvh import load_bvh, reference_frame_count
from walkfit.mocap._clips import locate_clip
from walkfit.mocap._keyframes import measure_gait
from walkfit.mocap._loading import clip_gait, load_motion


def register(subparsers) -> None:
    """Add the ``inspect`` subcommand to an argparse subparsers object."""
    p = subparsers.add_parser(
        "inspect", help="read a mocap clip and show its gait key frames and cycle",
        description=__doc__.split("\n\n", 1)[1] if __doc__ else None,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("clip", metavar="CLIP", help="a .bvh or .amc file, a CMU trial or a clip name")
    p.add_argument("--asf", help="the ASF skeleton of an .amc clip (default: beside it)")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.add_argument("--key", action="append", default=None, metavar="NAME=FRAME",
                   help="set a key frame by hand (K1_left, K2_left, K3_left, K1_right, K2_right, "
                        "K3_right, end), as a clip frame; repeatable")
    p.add_argument("--cycle", type=int, default=None,
                   help="which complete cycle to cut (0 = first; default: nearest the middle)")
    p.set_defaults(func=run)


def _overrides(keys) -> dict:
    out = {}
    for item in keys or ():
        name, sep, value = item.partition("=")
        value = value.strip()
        if not sep or not (value.isascii() and value.lstrip("-").isdigit()):
            raise InputError(f"--key {item!r}: expected NAME=FRAME, e.g. K2_left=57")
        out[name.strip()] = int(value)
    return out


def inspect_clip(clip, asf=None, overrides=None, cycle=None) -> dict:
    """The ``inspect`` report of a clip as a JSON-ready dict.

    Parameters
    ----------
    clip : str or os.PathLike
        A clip name of :mod:`walkfit.mocap._clips` that names a motion-capture clip: a ``.bvh`` or
        ``.amc`` file, a CMU trial (``07_01``, ``cmu:07_01``; downloaded when not at hand), or a
        clip in the clip folders.
    asf : str or os.PathLike or None
        The ASF of an ``.amc`` file (default: beside it).
    overrides : dict of str to int or None
        Key frames set by hand (clip frames).
    cycle : int or None

    Returns
    -------
    dict
        ``clip, frames, frame_rate, duration, events`` (per leg: ``legs_cross, heel_strikes,
        toe_offs``), ``cycle`` (``start, stop, frames, duration, key_frames`` as clip frames,
        ``key_frames_in_cycle``, ``overridden``), ``phase_frames`` (``n1, n2, n3``), ``steps``
        (each step's own ``n1, n2, n3``), ``step_length, step_height, walking_speed,
        double_support_fraction``, ``skipped_reference_frames``.

    Raises
    ------
    WalkfitError
        A name that names no clip (or a synthetic walk), a reader's or the gait detection's error.
    """

    location = locate_clip(clip, asf=asf, download=True)
    if location.path is None:
        raise InputError(f"clip {str(clip)!r}: inspect reads a motion-capture clip; a synthetic "
                         "walk has none")
    path = location.path
    skipped = 0
    if path.suffix.lower() == ".bvh":
        raw = load_bvh(path)
        skipped = reference_frame_count(raw)
        motion = raw.frames(skipped) if skipped else raw
    else:
        motion = load_motion(path, asf=location.asf)
    _, positions, events, cyc = clip_gait(motion, overrides, cycle)
    gait = measure_gait(positions, cyc)
    return {
        "clip": str(path),
        "frames": motion.n_frames,
        "frame_rate": motion.frame_rate,
        "duration": motion.duration,
        "skipped_reference_frames": skipped,
        "events": {side: {"legs_cross": events.crossings[side].tolist(),
                          "heel_strikes": events.heel_strikes[side].tolist(),
                          "toe_offs": events.toe_offs[side].tolist()} for side in ("left", "right")},
        "cycle": {"start": cyc.start, "stop": cyc.stop, "frames": cyc.n_frames,
                  "duration": cyc.duration, "key_frames": cyc.key_frames,
                  "key_frames_in_cycle": cyc.relative_key_frames(),
                  "overridden": list(cyc.overridden)},
        "phase_frames": dict(zip(("n1", "n2", "n3"), (int(n) for n in cyc.phase_frames))),
        "steps": {side: dict(zip(("n1", "n2", "n3"), n)) for side, n in cyc.steps.items()},
        "step_length": gait["step_length"],
        "step_height": gait["step_height"],
        "walking_speed": gait["walking_speed"],
        "double_support_fraction": gait["double_support_fraction"],
    }


def format_report(rep: dict) -> str:
    """The human-readable form of :func:`inspect_clip`'s report."""
    cyc = rep["cycle"]
    pf = rep["phase_frames"]
    lines = [
        f"clip          {rep['clip']}",
        f"frames        {rep['frames']} at {rep['frame_rate']:g} fps = {rep['duration']:.3f} s"
        + (f" ({rep['skipped_reference_frames']} leading reference pose frame(s) skipped)"
           if rep["skipped_reference_frames"] else ""),
        "key frames detected per leg (clip frames):",
    ]
    for side in ("left", "right"):
        ev = rep["events"][side]
        lines.append(f"  {side:<5}  legs cross (K1) {ev['legs_cross']}")
        lines.append(f"         heel strike (K2) {ev['heel_strikes']}")
        lines.append(f"         toe off          {ev['toe_offs']}")
    keys = ", ".join(f"{k} {v}" for k, v in cyc["key_frames"].items())
    lines += [
        f"cycle         frames {cyc['start']}..{cyc['stop'] - 1} ({cyc['frames']} frames, "
        f"{cyc['duration']:.3f} s), from K1 with the left leg swinging",
        f"  key frames  {keys}" + (f"  (set by hand: {', '.join(cyc['overridden'])})"
                                  if cyc["overridden"] else ""),
        f"phase frames  n1 = {pf['n1']}, n2 = {pf['n2']}, n3 = {pf['n3']} (mean of the two steps: "
        f"left {tuple(rep['steps']['left'].values())}, right {tuple(rep['steps']['right'].values())})",
        f"double support {100 * rep['double_support_fraction']:.1f} % of the cycle",
        f"step length   {rep['step_length']:.3f} m",
        f"step height   {rep['step_height']:.3f} m",
        f"walking speed {rep['walking_speed']:.3f} m/s",
    ]
    return "\n".join(lines)


def run(args) -> int:
    """Run ``inspect``; returns the exit code (a :class:`~walkfit.errors.WalkfitError` goes to
    :func:`walkfit.cli.main`, which prints it)."""
    rep = inspect_clip(args.clip, asf=args.asf, overrides=_overrides(args.key), cycle=args.cycle)
    print(json.dumps(rep, indent=2) if args.json else format_report(rep))
    return 0
