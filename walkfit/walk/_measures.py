"""Walk attributes measured back on a walk's skeleton, at its key frames, in the side view.

The Walk attributes page draws each length and angle attribute where it can be seen on the
skeleton (``docs/WALK_GENERATOR.md`` says where each is fixed):

* **step length** S: at K2 (the left heel strikes), the forward distance from the rear (right)
  ankle to the front (left) ankle;
* **forward angle** aF: at K2, the rear leg's angle from the vertical, hip to ankle;
* **backward angle** aB: at K3 (the right toe leaves), the front leg's angle, hip to ankle;
* **arm waving angle** A: the angle between the left upper arm's foremost and rearmost
  directions over the cycle, shoulder to elbow.

Everything is in the sagittal plane, (z, y) metres, as the attributes are defined. On a walk of
the procedural generator the measures equal the attributes (the tests check it); on a recorded
walk they say what the performer did.

Examples
--------
>>> from walkfit.walk._attributes import default_attributes, DEFAULT_PHASE_FRAMES
>>> from walkfit.walk._generator import generate_cycle
>>> cycle = generate_cycle(default_attributes(), DEFAULT_PHASE_FRAMES)
>>> m = measure_key_frames(cycle.positions, cycle.key_frames)
>>> round(m.step_length, 4), round(m.forward_angle, 6), round(m.arm_swing, 6)
(0.5676, 20.0, 30.0)
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from walkfit._validation import check_array, check_integer
from walkfit.errors import InputError
from walkfit.walk._skeleton import LOA1_JOINTS

_J = {name: i for i, name in enumerate(LOA1_JOINTS)}


def sagittal_angle(vertex, a, b=None) -> float:
    """The angle at `vertex` between the rays to `a` and to `b` (default: straight down), degrees.

    Parameters
    ----------
    vertex, a, b : array_like, shape (2,)
        (z, y) points; `b` None means the downward vertical.

    Examples
    --------
    >>> round(sagittal_angle((0, 1), (1, 0)), 6)
    45.0
    """
    v = check_array(vertex, "vertex", shape=(2,))
    u = check_array(a, "a", shape=(2,)) - v
    w = np.array([0.0, -1.0]) if b is None else check_array(b, "b", shape=(2,)) - v
    if np.linalg.norm(u) == 0 or np.linalg.norm(w) == 0:
        raise InputError("a, b: must differ from vertex")
    cos = np.dot(u, w) / (np.linalg.norm(u) * np.linalg.norm(w))
    return float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))


@dataclass(frozen=True)
class KeyFrameMeasures:
    """The points that show the attributes on a walk, and the values they measure.

    Points are (z, y), metres; angles degrees.

    Attributes
    ----------
    k2, k3 : int
        The frames of K2 (left heel strike) and K3 (right toe off).
    rear_ankle, front_ankle : ndarray, shape (2,)
        The right and left ankles at K2: the step length's ends.
    rear_hip : ndarray, shape (2,)
        The right hip at K2: the forward angle's vertex (its ray goes to `rear_ankle`).
    front_hip, front_ankle_k3 : ndarray, shape (2,)
        The left hip and ankle at K3: the backward angle's vertex and ray.
    shoulder : ndarray, shape (2,)
        The left shoulder at K2: the arm swing's vertex.
    elbow_front, elbow_back : ndarray, shape (2,)
        The left elbow at its foremost and rearmost, relative to its shoulder, placed at `shoulder`.
    step_length, forward_angle, backward_angle, arm_swing : float
    """

    k2: int
    k3: int
    rear_ankle: np.ndarray
    front_ankle: np.ndarray
    rear_hip: np.ndarray
    front_hip: np.ndarray
    front_ankle_k3: np.ndarray
    shoulder: np.ndarray
    elbow_front: np.ndarray
    elbow_back: np.ndarray

    @property
    def step_length(self) -> float:
        """Front ankle's z minus rear ankle's z at K2, metres."""
        return float(self.front_ankle[0] - self.rear_ankle[0])

    @property
    def forward_angle(self) -> float:
        """Rear leg from the vertical at K2, degrees."""
        return sagittal_angle(self.rear_hip, self.rear_ankle)

    @property
    def backward_angle(self) -> float:
        """Front leg from the vertical at K3, degrees."""
        return sagittal_angle(self.front_hip, self.front_ankle_k3)

    @property
    def arm_swing(self) -> float:
        """The upper arm's range over the cycle, degrees."""
        return sagittal_angle(self.shoulder, self.elbow_front, self.elbow_back)


def measure_key_frames(positions, key_frames) -> KeyFrameMeasures:
    """The step length, leg angles and arm swing of a walk, measured on its skeleton.

    Parameters
    ----------
    positions : array_like, shape (F, 21, 3)
        One gait cycle of LOA1 positions from K1 with the left leg swinging.
    key_frames : mapping of str to int
        At least ``'K2_left'`` and ``'K3_left'`` (frames in the cycle).

    Returns
    -------
    KeyFrameMeasures
    """
    pos = check_array(positions, "positions", shape=("F", len(LOA1_JOINTS), 3))
    frames = []
    for key in ("K2_left", "K3_left"):
        if key not in key_frames:
            raise InputError(f"key_frames: missing {key!r}")
        frames.append(check_integer(key_frames[key], f"key_frames[{key!r}]", min_val=0,
                                    max_val=len(pos) - 1))
    k2, k3 = frames
    side = pos[..., [2, 1]]                                     # (F, J, 2): (z, y)
    upper_arm = side[:, _J["l_elbow"]] - side[:, _J["l_shoulder"]]
    shoulder = side[k2, _J["l_shoulder"]]
    return KeyFrameMeasures(
        k2=k2, k3=k3, rear_ankle=side[k2, _J["r_ankle"]], front_ankle=side[k2, _J["l_ankle"]],
        rear_hip=side[k2, _J["r_hip"]], front_hip=side[k3, _J["l_hip"]],
        front_ankle_k3=side[k3, _J["l_ankle"]], shoulder=shoulder,
        elbow_front=shoulder + upper_arm[int(np.argmax(upper_arm[:, 0]))],
        elbow_back=shoulder + upper_arm[int(np.argmin(upper_arm[:, 0]))])
