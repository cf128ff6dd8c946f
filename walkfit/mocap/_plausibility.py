"""Is a clip a real human walk? Human ranges of body, motion and capture, checked before any fit.

A clip that reads without a format error can still be wrong: a spiked channel, a wrong unit, a
root sent to 1e300 m, a run. :func:`check_motion_body` (on the clip as read: finite positions near
the root, a frame rate of a capture system), :func:`check_walk_body` (after the heading is
normalised and the floor put at y = 0: stature, leg length), :func:`check_walking` (a walk,
not a run, by the feet's contact with the ground), :func:`check_gait` (after the gait events are
found: speed, step length, step height) and
:func:`check_asf_units` (an ASF's ``:units length`` against the size of its skeleton) raise
:class:`~walkfit.errors.ImplausibleClipError` naming the file and the measured quantity.
:func:`warn_if_other_subject` warns when an AMC is read with another subject's ASF.

Every range is in :data:`HUMAN_RANGES`, with its source. "CMU" is what ``python3
scripts/plausibility_ranges.py`` measures on the CMU walking trials (BVH and ASF/AMC) of
``../shared/mocap/cmu``; the anthropometric sources are:

* [Winter] D. A. Winter, *Biomechanics and Motor Control of Human Movement*, 4th ed., Wiley 2009,
  table 4.1: thigh 0.245 H and shank 0.246 H (leg from hip to ankle 0.491 H) for a stature H.
* [NCD-RisC] NCD Risk Factor Collaboration, "A century of trends in adult human height", eLife
  5:e13410 (2016): national mean adult statures 1.50-1.83 m; the tallest documented adults
  reach 2.5 m, adults with short stature 1.0-1.4 m.
* [Bohannon] R. W. Bohannon, "Comfortable and maximum walking speed of adults aged 20-79
  years", Age and Ageing 26 (1997) 15-19: comfortable 1.27-1.46 m/s, maximum 1.75-2.53 m/s.
* [Alexander] R. McN. Alexander, "Optimization and gaits in the locomotion of vertebrates",
  Physiological Reviews 69 (1989) 1199-1227: a walk has a duty factor (fraction of a stride a
  foot is on the ground) above 0.5 and no flight phase; a run has it below 0.5 and flight
  phases. Walking stance is about 60 % of the stride (Perry, *Gait Analysis*, 1992).
"""
from __future__ import annotations

import re
import warnings
from pathlib import Path
from typing import NamedTuple

import numpy as np

from walkfit._validation import display_name
from walkfit.errors import ImplausibleClipError, SkeletonMismatchWarning
from walkfit.walk._skeleton import LOA1_JOINTS


class HumanRange(NamedTuple):
    """The accepted interval of one measured quantity, its unit, and where the bounds come from."""

    low: float
    high: float
    unit: str
    source: str


#: The one table of plausible values. Each bound is wider than every CMU walk's value (the
#: measured CMU extremes are in ``source``) and than the anthropometric range quoted.
HUMAN_RANGES: dict[str, HumanRange] = {
    "frame rate": HumanRange(24.0, 1000.0, "fps",
                             "capture systems record at 30-480 fps; CMU: 120 fps"),
    "largest root coordinate": HumanRange(0.0, 1000.0, "m",
                                          "a capture volume; CMU: within 10 m"),
    "channel angle": HumanRange(0.0, 1e6, "deg",
                                "a rotation channel's size; beyond 1e6 degrees a float64 holds "
                                "no angle to 1e-10 degree; CMU: below 360"),
    "joint distance from the root": HumanRange(0.0, 2.0, "m",
                                               "fingertip to hip of a 2.5 m adult [NCD-RisC, "
                                               "Winter]; CMU: 0.98-1.07 m"),
    "stature": HumanRange(1.0, 2.5, "m",
                          "head top above the floor while walking; adults 1.0-2.5 m [NCD-RisC]; "
                          "CMU: 1.36-1.62 m (cgspeed BVH lack the thorax, about 0.12 m)"),
    "leg length": HumanRange(0.45, 1.25, "m",
                             "hip to ankle, 0.491 x stature [Winter] of 1.0-2.5 m; CMU: 0.80-0.87 m"),
    "walking speed": HumanRange(0.05, 3.0, "m/s",
                                "maximum walking speed up to 2.53 m/s [Bohannon]; CMU: 0.30-2.01 m/s"),
    "step length": HumanRange(0.05, 1.5, "m",
                              "half the root's travel over a gait cycle; CMU: 0.13-1.09 m"),
    "step height": HumanRange(0.02, 0.7, "m",
                              "highest ankle above the floor (99th percentile); CMU: 0.19-0.47 m"),
    "duty factor": HumanRange(0.5, 1.0, "",
                              "fraction of the clip each foot is on the ground: above 0.5 in a "
                              "walk, below in a run [Alexander]; CMU: 0.67-0.90"),
    "flight fraction": HumanRange(0.0, 0.02, "",
                                  "fraction of frames with neither foot on the ground: none in a "
                                  "walk [Alexander]; CMU: 0.000"),
}

#: A foot is on the ground when its lowest point (ankle, mid-foot or toe) is this close to the
#: floor (the CMU walks' stance feet are within 0.04 m of it).
CONTACT_HEIGHT_M = 0.05
_J = {name: k for k, name in enumerate(LOA1_JOINTS)}
_FEET = {side: [_J[f"{side}_ankle"], _J[f"{side}_midtarsal"], _J[f"{side}_toe"]] for side in "lr"}


def check_range(quantity: str, value: float, where: str, hint: str = "") -> float:
    """``value`` if it lies in ``HUMAN_RANGES[quantity]``, else an :class:`ImplausibleClipError`.

    Examples
    --------
    >>> check_range("walking speed", 1.3, "07_01.bvh")
    1.3
    >>> check_range("walking speed", 54.0, "07_01.bvh")
    Traceback (most recent call last):
    ...
    walkfit.errors.ImplausibleClipError: 07_01.bvh: walking speed 54 m/s is outside the human
    range [0.05, 3] m/s (maximum walking speed up to 2.53 m/s [Bohannon]; CMU: 0.30-2.01 m/s)
    """
    r = HUMAN_RANGES[quantity]
    if not (np.isfinite(value) and r.low <= value <= r.high):
        unit = f" {r.unit}" if r.unit else ""
        raise ImplausibleClipError(
            f"{where}: {quantity} {value:.3g}{unit} is outside the human range "
            f"[{r.low:g}, {r.high:g}]{unit} ({r.source}){hint}")
    return value


def _name(motion_or_source) -> str:
    source = getattr(motion_or_source, "source", motion_or_source)
    text = str(source).removeprefix("file:")
    return text if text.startswith("<") else display_name(text)


def check_motion_body(motion, positions=None) -> None:
    """The clip as read: a capture frame rate, finite joints near the origin and near the root.

    Parameters
    ----------
    motion : Motion
    positions : ndarray of shape (F, J, 3) or None
        ``motion.positions()`` when already computed.

    Raises
    ------
    ImplausibleClipError
    """
    where = _name(motion)
    check_range("frame rate", motion.frame_rate, where)
    with np.errstate(all="ignore"):
        pos = motion.positions() if positions is None else positions
        root = np.asarray(motion.root_positions)
        check_range("largest root coordinate", float(np.max(np.abs(root))), where)
        if not np.all(np.isfinite(pos)):
            frame, joint = np.argwhere(~np.isfinite(pos))[0][:2]
            raise ImplausibleClipError(
                f"{where}: joint {motion.skeleton.names[joint]!r} at frame {frame} is not finite "
                "(a channel value too large for its unit?)")
        d = pos - root[:, None]
        far = np.hypot(np.hypot(d[..., 0], d[..., 1]), d[..., 2])   # no overflow near 1e308
        frame, joint = np.unravel_index(int(np.argmax(far)), far.shape)
        check_range("joint distance from the root", float(far[frame, joint]), where,
                    f"; joint {motion.skeleton.names[joint]!r} at frame {frame}")


def check_walk_body(targets: np.ndarray, where: str) -> None:
    """Stature and leg length from LOA1 positions with the floor at y = 0 (metres, after units).

    Parameters
    ----------
    targets : ndarray, shape (F, 21, 3)
    where : str
        The clip's name for messages.
    """
    stature = float(np.median(targets[:, _J["head_top"], 1]))
    check_range("stature", stature, where, " (are the file's units right?)")
    legs = [np.linalg.norm(targets[:, _J[f"{s}_hip"]] - targets[:, _J[f"{s}_knee"]], axis=-1)
            + np.linalg.norm(targets[:, _J[f"{s}_knee"]] - targets[:, _J[f"{s}_ankle"]], axis=-1)
            for s in "lr"]
    check_range("leg length", float(np.mean(legs)), where, " (are the file's units right?)")


def _feet_and_floor(targets: np.ndarray):
    """Each foot's lowest point per frame (F, 2), and the floor: their 5th percentile."""
    feet = np.stack([targets[:, _FEET[s], 1].min(axis=1) for s in "lr"], axis=1)
    return feet, float(np.percentile(feet.min(axis=1), 5))


def foot_contact(targets: np.ndarray) -> np.ndarray:
    """Which foot is on the ground at each frame, shape (F, 2) (left, right).

    A foot is on the ground when its lowest point (ankle, mid-foot or toe, so no single End
    Site decides) is within :data:`CONTACT_HEIGHT_M` of the floor, the floor being the 5th
    percentile of the lowest foot point per frame.

    Parameters
    ----------
    targets : ndarray, shape (F, 21, 3)
        LOA1 positions, +Y up.
    """
    feet, floor = _feet_and_floor(targets)
    return feet - floor < CONTACT_HEIGHT_M


def check_walking(targets: np.ndarray, where: str) -> None:
    """A walk, not a run: no flight phase and a duty factor above one half (:func:`foot_contact`).

    Checked before the gait events are sought, so a run is named a run even when no walking
    cycle can be cut from it.

    Raises
    ------
    ImplausibleClipError
    """
    on_ground = foot_contact(targets)
    run = " (a run, not a walk?)"
    check_range("flight fraction", float(np.mean(~on_ground.any(axis=1))), where, run)
    check_range("duty factor", float(on_ground.mean()), where, run)


class GaitMeasures(NamedTuple):
    """What :func:`plausibility_measures` finds."""

    walking_speed: float
    step_length: float
    step_height: float


def plausibility_measures(targets: np.ndarray, walking_speed: float, cycle_start: int,
                 cycle_stop: int) -> GaitMeasures:
    """A clip's speed and steps from LOA1 positions with the floor at y = 0.

    Parameters
    ----------
    targets : ndarray, shape (F, 21, 3)
    walking_speed : float
        The gait detection's speed (m/s).
    cycle_start, cycle_stop : int
        The cut cycle's frames: the step length is half the root's travel over it, the step
        height the 99th percentile of the ankles' height above the floor.
    """
    feet, floor = _feet_and_floor(targets)
    travel = targets[cycle_stop - 1, 0] - targets[cycle_start, 0]
    step_height = float(np.percentile(targets[:, [_J["l_ankle"], _J["r_ankle"]], 1], 99) - floor)
    return GaitMeasures(float(walking_speed), float(np.hypot(travel[0], travel[2]) / 2),
                        step_height)


def check_gait(measures: GaitMeasures, where: str) -> None:
    """A human walking speed, step length and step height.

    Raises
    ------
    ImplausibleClipError
    """
    check_range("walking speed", measures.walking_speed, where)
    check_range("step length", measures.step_length, where)
    check_range("step height", measures.step_height, where)


def check_asf_units(asf) -> None:
    """An ASF's ``:units length`` against the size of its skeleton, as BVH units are guessed.

    The rest pose's vertical extent in metres (:func:`walkfit.mocap._bvh.guess_scale`'s measure)
    must be a stature; if not, the message names the declared length unit and the one that
    would give the typical extent (:data:`walkfit.mocap._bvh.TYPICAL_EXTENT_M`).

    Raises
    ------
    ImplausibleClipError
    """
    from walkfit.mocap._bvh import TYPICAL_EXTENT_M

    skeleton = asf.skeleton()
    rest = np.zeros_like(skeleton.offsets)
    for j in range(1, skeleton.n_joints):
        rest[j] = rest[skeleton.parents[j]] + skeleton.offsets[j]
    extent = float(np.ptp(rest[:, 1]))
    declared = 0.0254 / asf.scale
    fitting = declared * extent / TYPICAL_EXTENT_M
    check_range("stature", extent, _name(asf.source),
                f"; the ASF's rest pose at ':units length {declared:g}' (file units per inch): "
                f"its numbers fit a body with 'length {fitting:.3g}'")


def _subject(name: str, pattern: str) -> str | None:
    found = re.fullmatch(pattern, Path(name.strip("<>").removeprefix("upload ")).stem,
                         re.IGNORECASE)
    return None if found is None else found.group(1).lstrip("0")


def warn_if_other_subject(amc_name: str, asf) -> bool:
    """Warn (:class:`SkeletonMismatchWarning`) when an AMC and its ASF are of different subjects.

    CMU names a trial ``<subject>_<trial>.amc`` and its skeleton ``<subject>.asf``; the AMC's own
    header names the capture's ASF file, which CMU renamed, so the names are what tells.

    Returns
    -------
    bool
        Whether it warned.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     warn_if_other_subject("08_01.amc", "07.asf"), warn_if_other_subject("07_05.amc", "07.asf")
    (True, False)
    >>> print(caught[0].message)
    08_01.amc is a trial of subject 8 but its skeleton 07.asf is subject 7's: step lengths and
    speeds will be those of the wrong body
    """
    asf_name = _name(getattr(asf, "source", asf))
    amc_name = _name(amc_name)
    trial, subject = _subject(amc_name, r"(\d+)_\d+"), _subject(asf_name, r"(\d+)")
    if trial is None or subject is None or trial == subject:
        return False
    warnings.warn(SkeletonMismatchWarning(
        f"{amc_name} is a trial of subject {trial} but its skeleton {asf_name} is subject "
        f"{subject}'s: step lengths and speeds will be those of the wrong body"), stacklevel=3)
    return True
