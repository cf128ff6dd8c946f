"""Heading normalisation: turn a clip about +Y and move it so that it walks along +Z from the origin.

The walking direction is the root's horizontal displacement from the first to the last frame
(a straight walk); when the root moves less than :data:`MIN_TRAVEL` metres (walking on the spot)
the root's facing direction (its rotated +Z axis, averaged over frames) is used instead. The floor
is put at ``y = 0``.
"""
from __future__ import annotations

import numpy as np

from walkfit.mocap.motion import Motion

#: Below this root travel (m) the facing direction replaces the travel direction.
MIN_TRAVEL = 0.05
#: Percentile of the per-frame lowest joint height taken as the floor.
FLOOR_PERCENTILE = 5.0


def _yaw_matrix(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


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


def normalise_heading(motion: Motion, floor: bool = True) -> Motion:
    """The clip turned about +Y and translated to walk along +Z, starting at x = z = 0.

    Parameters
    ----------
    motion : Motion
        F frames.
    floor : bool
        Also shift vertically so that the floor (the :data:`FLOOR_PERCENTILE` percentile of the
        lowest joint's height per frame) is at ``y = 0``.

    Returns
    -------
    Motion
        Same skeleton and frames; the root's position and rotation changed.

    Examples
    --------
    >>> import numpy as np
    >>> from walkfit.skeleton import Skeleton
    >>> sk = Skeleton(("root", "foot"), [-1, 0], [[0, 0, 0], [0, -1.0, 0]])
    >>> root = np.array([[5.0, 1.2, 5.0], [6.0, 1.2, 5.0], [7.0, 1.2, 5.0]])   # walks along +X
    >>> m = Motion(sk, root, np.tile(np.eye(3), (3, 2, 1, 1)), 120.0)
    >>> np.round(normalise_heading(m).root_positions, 6).tolist()
    [[0.0, 1.0, 0.0], [0.0, 1.0, 1.0], [0.0, 1.0, 2.0]]
    """
    direction = walking_direction(motion)
    # yaw taking `direction` to +Z: R_y(a) @ (dx, 0, dz) = (0, 0, 1) with a = -atan2(dx, dz)
    yaw = _yaw_matrix(-np.arctan2(direction[0], direction[2]))
    start = motion.root_positions[0].copy()
    start[1] = 0.0
    root = (motion.root_positions - start) @ yaw.T
    rotations = motion.local_rotations.copy()
    rotations[:, 0] = yaw @ rotations[:, 0]
    moved = Motion(motion.skeleton, root, rotations, motion.frame_rate, motion.source,
                   motion.translations)
    if floor:
        lowest = moved.positions()[..., 1].min(axis=1)
        ground = float(np.percentile(lowest, FLOOR_PERCENTILE))
        root = root - np.array([0.0, ground, 0.0])
        moved = Motion(motion.skeleton, root, rotations, motion.frame_rate, motion.source,
                       motion.translations)
    return moved
