"""Heading normalisation: turn a clip about +Y and move it so that it walks along +Z from the origin.

The walking direction is the root's horizontal displacement from the first to the last frame
(a straight walk); when the root moves less than :data:`MIN_TRAVEL` metres (walking on the spot)
the root's facing direction (its rotated +Z axis, averaged over frames) is used instead. A floor
that slopes along the walk (a capture a degree off level) is levelled, and the floor is put at
``y = 0``.
"""
from __future__ import annotations

import numpy as np

from walkfit.mocap._motion import Motion

#: Below this root travel (m) the facing direction replaces the travel direction.
MIN_TRAVEL = 0.05
#: A joint resting on the floor moves slower than this (m/s).
REST_SPEED = 0.1
#: Floors sloping more than this (degrees) are left alone (a ramp, not a tilted capture).
MAX_LEVEL_DEG = 5.0
#: Percentile of the per-frame lowest joint height taken as the floor.
FLOOR_PERCENTILE = 5.0


def yaw_matrix(angle: float) -> np.ndarray:
    """The rotation by ``angle`` radians about +Y (right-handed: +Z turns towards +X), (3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def yaw_to_forward(direction: np.ndarray) -> np.ndarray:
    """The turn about +Y taking a horizontal direction ``(dx, 0, dz)`` onto +Z, (3, 3).

    ``R_y(a) @ (dx, 0, dz) = (0, 0, |d|)`` with ``a = -atan2(dx, dz)``.

    Examples
    --------
    >>> np.round(yaw_to_forward(np.array([1.0, 0.0, 0.0])) @ [1.0, 0.0, 0.0], 12).tolist()
    [0.0, 0.0, 1.0]
    """
    return yaw_matrix(-np.arctan2(direction[0], direction[2]))


def walking_direction(motion: Motion) -> np.ndarray:
    """Unit horizontal walking direction ``(x, 0, z)`` of a clip.

    Parameters
    ----------
    motion : Motion

    Returns
    -------
    ndarray, shape (3,)
        The root's travel direction; for a clip that travels less than :data:`MIN_TRAVEL`, the
        horizontal part of the root's rotated +Z axis averaged over frames (the facing direction
        of a skeleton that faces +Z at rest).
    """
    travel = motion.root_positions[-1] - motion.root_positions[0]
    travel[1] = 0.0
    norm = np.linalg.norm(travel)
    if norm >= MIN_TRAVEL:
        return travel / norm
    facing = motion.local_rotations[:, 0] @ np.array([0.0, 0.0, 1.0])
    facing = facing.mean(axis=0)
    facing[1] = 0.0
    norm = np.linalg.norm(facing)
    if norm < 1e-9:
        return np.array([0.0, 0.0, 1.0])
    return facing / norm


def floor_slope(motion: Motion) -> float:
    """Slope dy/dz of the floor under a clip that walks along +Z.

    The floor is sampled where the lowest joint of each frame rests (moves slower than
    :data:`REST_SPEED`): those are the standing foot's toes and heels. A least-squares line
    ``y = a + slope * z`` through them gives the slope. Several CMU sessions were captured on a
    floor about 1 degree off level in the capture's frame.

    Parameters
    ----------
    motion : Motion
        Heading-normalised (walking along +Z).

    Returns
    -------
    float
        0.0 when fewer than 10 resting samples spanning at least 0.5 m are found.
    """
    pos = motion.positions()
    low = np.argmin(pos[..., 1], axis=1)
    pts = pos[np.arange(pos.shape[0]), low]
    vel = np.gradient(pos, axis=0) * motion.frame_rate if pos.shape[0] > 1 else np.zeros_like(pos)
    speed = np.linalg.norm(vel[np.arange(pos.shape[0]), low], axis=-1)
    rest = pts[speed < REST_SPEED]
    if rest.shape[0] < 10 or np.ptp(rest[:, 2]) < 0.5:
        return 0.0
    design = np.column_stack([np.ones(rest.shape[0]), rest[:, 2]])
    return float(np.linalg.lstsq(design, rest[:, 1], rcond=None)[0][1])


def normalise_heading(motion: Motion, floor: bool = True, level: bool = True) -> Motion:
    """The clip turned about +Y and translated to walk along +Z, starting at x = z = 0.

    Parameters
    ----------
    motion : Motion
        F frames.
    floor : bool
        Also shift vertically so that the floor (the :data:`FLOOR_PERCENTILE` percentile of the
        lowest joint's height per frame) is at ``y = 0``.
    level : bool
        Also tilt the clip about the x axis so that a sloping floor (:func:`floor_slope`, when
        under :data:`MAX_LEVEL_DEG`) becomes level.

    Returns
    -------
    Motion
        Same skeleton and frames; the root's position and rotation changed.

    Examples
    --------
    >>> import numpy as np
    >>> from walkfit.walk._skeleton import Skeleton
    >>> sk = Skeleton(("root", "foot"), [-1, 0], [[0, 0, 0], [0, -1.0, 0]])
    >>> root = np.array([[5.0, 1.2, 5.0], [6.0, 1.2, 5.0], [7.0, 1.2, 5.0]])   # walks along +X
    >>> m = Motion(sk, root, np.tile(np.eye(3), (3, 2, 1, 1)), 120.0)
    >>> np.round(normalise_heading(m).root_positions, 6).tolist()
    [[0.0, 1.0, 0.0], [0.0, 1.0, 1.0], [0.0, 1.0, 2.0]]
    """
    direction = walking_direction(motion)
    yaw = yaw_to_forward(direction)
    start = motion.root_positions[0].copy()
    start[1] = 0.0
    root = (motion.root_positions - start) @ yaw.T
    rotations = motion.local_rotations.copy()
    rotations[:, 0] = yaw @ rotations[:, 0]
    moved = Motion(motion.skeleton, root, rotations, motion.frame_rate, motion.source,
                   motion.translations)
    if level:
        angle = np.arctan(floor_slope(moved))
        if 0 < abs(angle) <= np.radians(MAX_LEVEL_DEG):
            c, s = np.cos(angle), np.sin(angle)
            pitch = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])  # takes (0, s, c) to +z
            root = root @ pitch.T
            root[:, 2] -= root[0, 2]  # start at z = 0 again
            rotations[:, 0] = pitch @ rotations[:, 0]
            moved = Motion(motion.skeleton, root, rotations, motion.frame_rate, motion.source,
                           motion.translations)
    if floor:
        lowest = moved.positions()[..., 1].min(axis=1)
        ground = float(np.percentile(lowest, FLOOR_PERCENTILE))
        root = root - np.array([0.0, ground, 0.0])
        moved = Motion(motion.skeleton, root, rotations, motion.frame_rate, motion.source,
                       motion.translations)
    return moved
