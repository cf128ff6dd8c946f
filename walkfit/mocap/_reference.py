"""The reference walk: one gait cycle that a fit tries to reproduce.

A :class:`ReferenceWalk` is what every fit runs against, whether it comes from a motion-capture
clip (:func:`walkfit.mocap.reference_from_motion`) or is synthetic
(:func:`walkfit.fitting.synthetic_reference`).
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field

import numpy as np

from walkfit._validation import check_array
from walkfit.walk._attributes import PhaseFrames
from walkfit.walk._frames import TimedFrames
from walkfit.walk._skeleton import Skeleton


@dataclass(frozen=True, eq=False)
class ReferenceWalk(TimedFrames):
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

    ``n_frames`` (the cycle's F) and ``duration`` (seconds) are every motion container's
    (:class:`walkfit.walk._frames.TimedFrames`).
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
        pos = check_array(self.positions, f"ReferenceWalk {self.name!r}: positions",
                          shape=("frames", self.skeleton.n_joints, 3))
        object.__setattr__(self, "positions", pos)

    @property
    def fingerprint(self) -> str:
        """A key that names the walk by its values: equal walks give equal keys.

        The SHA-256 (hex) of the name, the source, the positions, the skeleton (joint names,
        parents, offsets), the phase frames, the frame rate, the key frames and the hidden vector;
        the display ``motion`` is left out. Pages use it as a cache key (``id()`` of an object is
        not a value: a new walk can reuse a freed object's id, and a copy gets a new one).

        Examples
        --------
        >>> from walkfit.mocap import synthetic_reference
        >>> a, b = synthetic_reference(seed=1), synthetic_reference(seed=1)
        >>> a is b, a.fingerprint == b.fingerprint, len(a.fingerprint)
        (False, True, 64)
        >>> a.fingerprint == synthetic_reference(seed=2).fingerprint
        False
        """
        digest = hashlib.sha256()
        header = {"name": self.name, "source": self.source, "phase_frames": list(self.phase_frames),
                  "frame_rate": float(self.frame_rate), "joints": list(self.skeleton.names),
                  "key_frames": {str(k): int(v) for k, v in self.key_frames.items()}}
        digest.update(json.dumps(header, sort_keys=True).encode("utf-8"))
        arrays = (self.positions, self.skeleton.parents, self.skeleton.offsets,
                  np.array([]) if self.hidden_vector is None else self.hidden_vector)
        for part in arrays:
            values = np.ascontiguousarray(part, dtype=float) + 0.0   # -0.0 and 0.0 alike
            digest.update(str(values.shape).encode("ascii"))
            digest.update(values.tobytes())
        return digest.hexdigest()
