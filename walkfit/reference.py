"""The reference walk: one gait cycle that a fit tries to reproduce.

A :class:`ReferenceWalk` is what every fit runs against, whether it comes from a motion-capture
clip (:func:`walkfit.mocap.reference_from_motion`) or is synthetic
(:func:`walkfit.fitting.synthetic_reference`).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from walkfit.attributes import PhaseFrames
from walkfit.errors import InputError
from walkfit.skeleton import Skeleton


@dataclass(frozen=True, eq=False)
class ReferenceWalk:
    """One gait cycle of LOA1 joint positions, with what is needed to align a procedural walk.

    Attributes
    ----------
    name : str
        Short name: ``'07_01'``, ``'synthetic'``, an uploaded file's name.
    positions : ndarray, shape (F, 21, 3)
        LOA1 joint positions in metres, heading-normalised (walking along +Z), one gait cycle that
        starts at K1 with the left leg swinging.
    skeleton : Skeleton
        LOA1 skeleton with the performer's limb lengths.
    phase_frames : PhaseFrames
        Phase-frame counts (n1, n2, n3) from the clip's key frames (mean of its two steps).
    frame_rate : float
        Frames per second.
    source : str
        Where it came from: ``'synthetic'``, ``'file:<path>'``, ``'cmu:<trial>'``, ``'upload:<name>'``.
    key_frames : dict of str to int
        Key-frame indices inside the cycle (``'K1_left'``, ``'K2_left'``, ...).
    hidden_vector : ndarray of shape (14,) or None
        For synthetic references, the attribute vector that generated them.
    motion : object or None
        The original :class:`walkfit.mocap.Motion` for display, when there is one.
    """

    name: str
    positions: np.ndarray
    skeleton: Skeleton
    phase_frames: PhaseFrames
    frame_rate: float
    source: str
    key_frames: dict = field(default_factory=dict)
    hidden_vector: np.ndarray | None = None
    motion: object | None = None

    def __post_init__(self):
        pos = np.asarray(self.positions, dtype=float)
        if pos.ndim != 3 or pos.shape[1:] != (self.skeleton.n_joints, 3):
            raise InputError(
                f"ReferenceWalk {self.name!r}: positions must have shape (frames, "
                f"{self.skeleton.n_joints}, 3), got {pos.shape}"
            )
        if not np.all(np.isfinite(pos)):
            raise InputError(f"ReferenceWalk {self.name!r}: positions hold NaN or inf")
        object.__setattr__(self, "positions", pos)

    @property
    def n_frames(self) -> int:
        """Number of frames in the cycle."""
        return self.positions.shape[0]

    @property
    def duration(self) -> float:
        """Length of the cycle in seconds."""
        return self.n_frames / self.frame_rate
