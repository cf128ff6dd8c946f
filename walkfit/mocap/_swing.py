"""The swing ankle in the step frame: a walk's Bézier curves against a recorded ankle's path.

While a leg swings, its ankle goes from lift-off (at K3, the other leg's step) over the peak (at
K1, where the legs cross) to landing (at K2). The procedural walk moves it along two cubic Bézier
curves (:mod:`walkfit.walk._bezier`, ``docs/WALK_GENERATOR.md``, "The swing ankle"); a recorded walk
moves it however the performer did. This module puts both in one frame and measures how far the
recorded path is from the curves.

**The step frame** of a swing is the sagittal plane (z forward, y up; metres) with z measured
from the stance ankle at the swing's K1, and y the height above the ground as recorded. In it the
procedural peak lies at ``(0, ah + H)`` and the landing point at ``(S, ah)`` (``ah`` the
skeleton's ankle height, ``H`` the step height, ``S`` the step length): the peak is above the
stance ankle, the landing ``S`` ahead of it.

**The swings of one cycle** (a cycle starts at K1 with the left leg swinging, see
:class:`walkfit.mocap.ReferenceWalk`): the right leg lifts at ``K3_left``, crosses at
``K1_right`` and lands at ``K2_right``, all inside the cycle, over the left ankle. The left leg
lifts at ``K3_right`` and crosses at the next cycle's K1, frame F, and lands at its K2, frame
``F + K2_left``, over the right ankle. Frames ``F + k`` are frame ``k`` moved forward by the
cycle's travel, which the stance foot gives: it rests across the cycle's end, so the travel is
its ankle's forward distance from frame 0 to frame F - 1 (exact for the procedural walk, whose
resting foot does not move; within a frame's motion of a resting foot for a recording).

Examples
--------
>>> from walkfit.walk._attributes import default_attributes, DEFAULT_PHASE_FRAMES
>>> from walkfit.walk._generator import generate_cycle
>>> attrs = default_attributes()
>>> cycle = generate_cycle(attrs, DEFAULT_PHASE_FRAMES)
>>> path = swing_path(cycle.positions, cycle.key_frames, "right")
>>> path.points[path.peak].round(4).tolist(), path.land.round(4).tolist()   # (0, ah + H), (S, ah)
([0.0, 0.166], [0.5676, 0.08])
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from walkfit._validation import check_array, check_instance, check_integer, check_option
from walkfit.errors import InputError
from walkfit.mocap._reference import ReferenceWalk
from walkfit.walk._attributes import PhaseFrames, WalkAttributes
from walkfit.walk._bezier import ankle_path_control_points, cubic_bezier
from walkfit.walk._generator import generate_cycle
from walkfit.walk._skeleton import LOA1_JOINTS, Skeleton

#: The two legs, in the order the pages show them.
LEGS = ("left", "right")
#: Per swinging leg: its stance leg and the key frames of its lift-off, peak and landing, with how
#: many cycles after the cycle's start each falls (the left leg's peak and landing are in the next).
SWING_KEYS = {
    "left": ("right", ("K3_right", 0), ("K1_left", 1), ("K2_left", 1)),
    "right": ("left", ("K3_left", 0), ("K1_right", 0), ("K2_right", 0)),
}
#: Parameter samples per Bézier curve for distances: the polyline through them is within a
#: micrometre of the curves of Table 1's box (its error falls with the square of the samples).
CURVE_SAMPLES = 1000


@dataclass(frozen=True)
class SwingPath:
    """One leg's swing ankle, lift-off to landing, in the step frame.

    Attributes
    ----------
    leg : str
        ``'left'`` or ``'right'``.
    points : ndarray, shape (K, 2)
        The ankle's (z, y) at each frame of the swing, metres.
    frames : ndarray of int, shape (K,)
        The frame of each point, counted from the cycle's start (``>= F`` past the cycle's end).
    peak : int
        Index into `points` of the frame of K1 (the legs cross); the first point is the lift-off,
        the last the landing.
    """

    leg: str
    points: np.ndarray
    frames: np.ndarray
    peak: int

    @property
    def lift(self) -> np.ndarray:
        """The lift-off point (z, y)."""
        return self.points[0]

    @property
    def land(self) -> np.ndarray:
        """The landing point (z, y)."""
        return self.points[-1]


def _check_walk(positions, key_frames) -> tuple[np.ndarray, dict]:
    pos = check_array(positions, "positions", shape=("F", len(LOA1_JOINTS), 3))
    keys = {}
    for key, _ in [k for leg in LEGS for k in SWING_KEYS[leg][1:]]:
        if key not in key_frames:
            raise InputError(f"key_frames: missing {key!r}; a swing needs K1, K2 and K3 of both steps")
        keys[key] = check_integer(key_frames[key], f"key_frames[{key!r}]", min_val=0,
                                  max_val=len(pos) - 1)
    return pos, keys


def swing_path(positions, key_frames, leg) -> SwingPath:
    """One leg's swing ankle in the step frame (see the module docstring).

    Parameters
    ----------
    positions : array_like, shape (F, 21, 3)
        One gait cycle of LOA1 positions from K1 with the left leg swinging (a
        :class:`walkfit.walk.WalkCycle`'s or a :class:`walkfit.mocap.ReferenceWalk`'s).
    key_frames : mapping of str to int
        ``'K1_left'``, ``'K2_left'``, ``'K3_left'``, ``'K1_right'``, ``'K2_right'``,
        ``'K3_right'`` inside the cycle.
    leg : {'left', 'right'}
        The swinging leg.

    Returns
    -------
    SwingPath
    """
    check_option(leg, "leg", LEGS)
    pos, keys = _check_walk(positions, key_frames)
    n = len(pos)
    stance, *marks = SWING_KEYS[leg]
    lift, peak, land = (keys[key] + cycles * n for key, cycles in marks)
    if not lift < peak < land:
        raise InputError(f"key_frames: the {leg} swing's lift-off {lift}, peak {peak} and landing "
                         f"{land} are not in time order")
    stance_ankle = LOA1_JOINTS.index(f"{stance[0]}_ankle")
    travel = pos[n - 1, stance_ankle, 2] - pos[0, stance_ankle, 2]
    frames = np.arange(lift, land + 1)
    ankle = pos[frames % n, LOA1_JOINTS.index(f"{leg[0]}_ankle")][:, [2, 1]]
    ankle[:, 0] += (frames // n) * travel
    origin = pos[peak % n, stance_ankle, 2] + (peak // n) * travel
    ankle[:, 0] -= origin
    return SwingPath(leg=leg, points=ankle, frames=frames, peak=int(peak - lift))


def control_points(attributes, path: SwingPath) -> np.ndarray:
    """The two curves' control points ``(2, 4, 2)`` in the step frame of a procedural swing.

    The curves' ends are the swing's lift-off, peak and landing; the inner points add the
    attributes' offsets (:func:`walkfit.walk.ankle_path_control_points`).
    """
    attrs = check_instance(attributes, "attributes", WalkAttributes)
    return ankle_path_control_points(path.lift, path.points[path.peak], path.land, attrs.lift_cp,
                                     attrs.peak1_cp, attrs.peak2_cp, attrs.land_cp)


def curve_points(polygons, samples=CURVE_SAMPLES) -> np.ndarray:
    """Both curves sampled, lift-off to landing, the peak once: shape ``(2 samples - 1, 2)``."""
    u = np.linspace(0.0, 1.0, check_integer(samples, "samples", min_val=2))
    first, second = cubic_bezier(np.asarray(polygons, dtype=float), u)
    return np.concatenate([first, second[1:]])


def distance_to_curve(points, curve) -> np.ndarray:
    """Each point's distance to the nearest point of a polyline.

    Parameters
    ----------
    points : array_like, shape (K, 2)
    curve : array_like, shape (M, 2), M >= 2
        The polyline's vertices, in order.

    Returns
    -------
    ndarray, shape (K,)

    Examples
    --------
    >>> distance_to_curve([[0.5, 1.0], [2.0, 0.0]], [[0.0, 0.0], [1.0, 0.0]]).tolist()
    [1.0, 1.0]
    """
    pts = check_array(points, "points", shape=("K", 2))
    line = check_array(curve, "curve", shape=("M", 2))
    if len(line) < 2:
        raise InputError(f"curve: expected at least 2 vertices, got {len(line)}")
    start, step = line[:-1], np.diff(line, axis=0)                          # (M-1, 2)
    length2 = np.maximum(np.einsum("sd,sd->s", step, step), 1e-300)
    along = np.einsum("ksd,sd->ks", pts[:, None] - start, step) / length2    # (K, M-1)
    nearest = start + np.clip(along, 0.0, 1.0)[..., None] * step
    return np.linalg.norm(pts[:, None] - nearest, axis=-1).min(axis=1)


@dataclass(frozen=True)
class SwingComparison:
    """One leg: the recorded ankle's path, the procedural walk's curves and their distance.

    Attributes
    ----------
    leg : str
    reference : SwingPath
        The recorded ankle.
    procedural : SwingPath
        The procedural ankle at each frame (it lies on the curves; its spacing shows the ease).
    control_points : ndarray, shape (2, 4, 2)
        The procedural curves' control points, step frame.
    curve : ndarray, shape (M, 2)
        The curves sampled (:func:`curve_points`).
    distances : ndarray, shape (K,)
        Each recorded point's distance to the curves, metres.
    """

    leg: str
    reference: SwingPath
    procedural: SwingPath
    control_points: np.ndarray
    curve: np.ndarray
    distances: np.ndarray

    @property
    def rms(self) -> float:
        """Root mean square of :attr:`distances`, metres."""
        return float(np.sqrt(np.mean(self.distances ** 2)))

    @property
    def max(self) -> float:
        """Largest of :attr:`distances`, metres."""
        return float(self.distances.max())


def compare_swings(vector, reference: ReferenceWalk, phase_frames: PhaseFrames | None = None,
                   skeleton: Skeleton | None = None) -> dict[str, SwingComparison]:
    """Both legs' recorded swings against the procedural walk of `vector`, in the step frame.

    Parameters
    ----------
    vector : array_like of shape (14,) or WalkAttributes
        The walk attributes.
    reference : ReferenceWalk
        The recorded walk (its positions and key frames).
    phase_frames : PhaseFrames, optional
        Of the procedural walk; default the reference's.
    skeleton : Skeleton, optional
        Of the procedural walk; default the reference's.

    Returns
    -------
    dict of str to SwingComparison
        ``'left'`` and ``'right'``. The procedural walk's two legs follow the same curves (its
        right step mirrors the left), so both entries hold the same curve; the recorded paths differ.
    """
    check_instance(reference, "reference", ReferenceWalk)
    attrs = vector if isinstance(vector, WalkAttributes) else WalkAttributes.from_vector(vector)
    cycle = generate_cycle(attrs, reference.phase_frames if phase_frames is None else phase_frames,
                           reference.skeleton if skeleton is None else skeleton,
                           frame_rate=reference.frame_rate)
    out = {}
    for leg in LEGS:
        procedural = swing_path(cycle.positions, cycle.key_frames, leg)
        recorded = swing_path(reference.positions, reference.key_frames, leg)
        polygons = control_points(attrs, procedural)
        curve = curve_points(polygons)
        out[leg] = SwingComparison(leg, recorded, procedural, polygons, curve,
                                   distance_to_curve(recorded.points, curve))
    return out
