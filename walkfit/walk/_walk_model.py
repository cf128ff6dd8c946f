"""The procedural walk, rule by rule: the readable reference model.

A student with the paper open (Liang & Li, Table 1 and Fig. 1) and ``../shared/design/WALK_MODEL.md``
follows one frame here from the walk attributes to the 21 LOA1 joint positions. Each rule of
``docs/WALK_GENERATOR.md`` is one short function, named after the rule; :func:`frame_pose` calls
them in order for one frame, :func:`pose_positions` places the joints, and :func:`walk_cycle`
builds every frame of a gait cycle by calling :func:`frame_pose` frame by frame.

This module is the definition; :mod:`walkfit.walk._generator` computes the same walk fast (batched,
closed form, in the private module ``walkfit.walk._walk_kernel``) and ``tests/test_walk_model.py``
checks that the two agree, every joint at every frame, within 1e-9 m. Nothing here is tuned for
speed.

Conventions
-----------
Metres, radians inside the functions (the attributes give degrees), +Y up, the walker faces +Z,
ground ``y = 0``. Points in the sagittal plane are ``(z, y)`` pairs. Every limb swings about the
x axis, so each joint keeps its rest x; the sagittal geometry uses the segments' sagittal
projections (:attr:`~walkfit.walk.LimbLengths.sagittal_thigh` ...). A **segment angle** is
the segment's rotation from its rest direction in the sagittal plane, positive when its far end
moves forward (the joint's global rotation is ``Rx(-angle)``): a thigh at angle ``a`` points
``a`` ahead of straight down; a foot at a negative angle has its heel raised.

The left step (frames ``0 .. N-1`` of a cycle, ``N = n1 + n2 + n3``) is posed in its own
coordinates: the right (stance) ankle at ``z = 0``, the left foot landing at ``z = S``. The right
step is the left step mirrored and moved forward by ``S`` (:func:`mirrored_pose`).
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, fields, replace
from typing import NamedTuple

import numpy as np

from walkfit._validation import check_array, check_instance, check_integer
from walkfit.errors import InputError, InputTypeError
from walkfit.walk import _bezier as bezier
from walkfit.walk._attributes import PhaseFrames, WalkAttributes
from walkfit.walk._frames import FrameCount
from walkfit.walk._skeleton import LOA1_JOINTS, LOA1_PARENTS, LimbLengths, forward_kinematics, loa1_skeleton

#: Sagittal hip-to-ankle distance of the stance leg at K1, K2, K3 and through single support, as a
#: fraction of the sagittal leg length (:attr:`~walkfit.walk.LimbLengths.sagittal_leg_length`;
#: a nearly straight leg: about 23 degrees of knee flexion when thigh = shank). walkfit's choice:
#: the paper's model is unpublished; ``WALK_MODEL.md`` asks for "a straight or nearly straight
#: stance leg".
KEY_REACH = 0.98
#: The two-bone IK clamps the sagittal hip-ankle distance to [|t - s| + eps, t + s - eps] (t, s the
#: sagittal thigh and shank, eps = REACH_MARGIN * (t + s)) and flags the frame when it had to
#: (the margin keeps the law of cosines away from arccos(+-1), where it is ill-conditioned).
REACH_MARGIN = 1e-6
#: Centre of the arm swing (degrees from the vertical, forward positive): each upper arm swings
#: through A about this angle, so it goes further back than forward, as in real walks. The mean
#: upper-arm angle is behind the vertical in all 8 CMU walking trials of ../shared (-1.5 to -11.3
#: degrees, median -5.9; ``python scripts/arm_swing.py``).
ARM_CENTRE_DEG = -6.0
#: Elbow flexion (degrees) with the upper arm at its rearmost ...
ELBOW_REST_DEG = 15.0
#: ... plus this many degrees per degree the upper arm is ahead of its rearmost angle (the CMU
#: walks: about 18 degrees at the rearmost, 38 at the foremost, ``python scripts/arm_swing.py``).
ELBOW_GAIN = 0.5
#: The ease exponent is clipped to this interval (Table 1's range is [1, 10]), so that any finite
#: vector gives finite output.
EASE_LIMITS = (1e-3, 200.0)

#: Joints whose global rotation is each segment's (left side; the right side is 5 joints on, or
#: 3 for the arm): the hip turns the thigh, the knee the shank, the ankle, midtarsal and toe the
#: foot, the shoulder the upper arm, the elbow and wrist the forearm.
SEGMENT_JOINTS = {"thigh": ("l_hip",), "shank": ("l_knee",),
                  "foot": ("l_ankle", "l_midtarsal", "l_toe"), "upper_arm": ("l_shoulder",),
                  "forearm": ("l_elbow", "l_wrist")}


class Sides(NamedTuple):
    """A value for the left and for the right limb."""

    left: object
    right: object

    def swapped(self) -> Sides:
        """The mirror image: left and right exchanged."""
        return Sides(self.right, self.left)


@dataclass(frozen=True)
class Extensions:
    """The values of the walk's extensions (:mod:`walkfit.walk._extensions`), default all neutral.

    With every field at its default the walk is exactly the paper's (bit for bit:
    ``tests/test_extensions.py``). What each rule does, with its range and neighbour step, is in
    :data:`walkfit.walk.EXTENSIONS`; the rules are the functions of this module that take
    ``extensions``.

    Attributes
    ----------
    arm_lag : float
        The arms' delay behind the legs, a share of a step (:func:`arm_clock`).
    crossing_lead : float
        The stance leg's angle at K1, degrees (:func:`pendulum_angle`).
    torso_lean_forward, torso_lean_left : float
        Constant torso lean, degrees (:func:`torso_angles`).
    arm_swing_difference, arm_centre_difference : float
        The left arm's swing range and centre minus the right's, degrees (:func:`arm_swing`).
    pelvis_sway_cos, pelvis_sway_sin : float
        The root's sideways sway, metres (:func:`pelvis_sway`).
    elbow_rest_offset, elbow_gain_offset : float
        Added to the paper's elbow rule: degrees of flexion at the rearmost on top of
        :data:`ELBOW_REST_DEG`, and gain on top of :data:`ELBOW_GAIN` (:func:`forearm_angle`).
    torso_pitch_cos, torso_pitch_sin, torso_roll_cos, torso_roll_sin : float
        The torso's pitch and roll waves, degrees (:func:`torso_angles`).

    Examples
    --------
    >>> Extensions().is_neutral, Extensions(arm_lag=0.1).is_neutral
    (True, False)
    >>> Extensions(torso_lean_left=2.0, arm_lag=0.1).mirrored()
    Extensions(arm_lag=0.1, torso_lean_left=-2.0)
    """

    arm_lag: float = 0.0
    crossing_lead: float = 0.0
    torso_lean_forward: float = 0.0
    torso_lean_left: float = 0.0
    arm_swing_difference: float = 0.0
    arm_centre_difference: float = 0.0
    pelvis_sway_cos: float = 0.0
    pelvis_sway_sin: float = 0.0
    elbow_rest_offset: float = 0.0
    elbow_gain_offset: float = 0.0
    torso_pitch_cos: float = 0.0
    torso_pitch_sin: float = 0.0
    torso_roll_cos: float = 0.0
    torso_roll_sin: float = 0.0

    #: The numbers about one side of the body (a lean to the left, the left arm's difference):
    #: the right step, posed as the mirror image of a left step, is computed with them negated,
    #: so that after the mirror the same side keeps them (:meth:`mirrored`, :func:`frame_pose`).
    ONE_SIDED = ("torso_lean_left", "arm_swing_difference", "arm_centre_difference")

    def __post_init__(self):
        for field in fields(self):
            value = getattr(self, field.name)
            if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
                raise InputTypeError(f"Extensions: {field.name} must be a real number, got {value!r}")
            if not math.isfinite(value):
                raise InputError(f"Extensions: {field.name} = {value!r} is not finite")
            object.__setattr__(self, field.name, float(value))

    def __repr__(self) -> str:
        changed = [f"{f.name}={getattr(self, f.name)!r}" for f in fields(self)
                   if getattr(self, f.name) != f.default]
        return f"Extensions({', '.join(changed)})" if changed else "Extensions()"

    def to_vector(self) -> np.ndarray:
        """The fields in order, shape (14,)."""
        return np.array([getattr(self, f.name) for f in fields(self)])

    @classmethod
    def from_vector(cls, values) -> Extensions:
        """Extensions from the fields' values in order."""
        values = check_array(values, "extension values", shape=(len(fields(cls)),))
        return cls(*values.tolist())

    def mirrored(self) -> Extensions:
        """The values the right step's pose is computed with: :attr:`ONE_SIDED` negated."""
        return replace(self, **{name: -getattr(self, name) for name in self.ONE_SIDED})

    @property
    def is_neutral(self) -> bool:
        """Whether every field is at its neutral default (the paper's walk)."""
        return all(getattr(self, f.name) == f.default for f in fields(self))


#: The paper's walk: every extension neutral.
NEUTRAL = Extensions()


# ----------------------------------------------------------------------------------------------
# Timing: which phase a frame is in, and the ease
# ----------------------------------------------------------------------------------------------

def ease(t, exponent):
    """The ease curve: progress ``u = t^e / (t^e + (1 - t)^e)`` through a phase at normalised time t.

    ``WALK_MODEL.md`` ("Ease Exponent"; the paper's Table 1). ``e = 1`` is uniform (u = t);
    larger e is slower at the ends and faster in the middle. The model applies it to the swing
    ankle's Bézier parameter (:func:`swing_ankle`) and to the arm swing (:func:`upper_arm_angles`).

    Parameters
    ----------
    t : array_like
        Normalised time(s) in [0, 1].
    exponent : float or array_like
        The ease exponent e (clipped to :data:`EASE_LIMITS`), broadcast against `t`.

    Returns
    -------
    ndarray
        Progress in [0, 1], the broadcast shape of `t` and `exponent`.

    Examples
    --------
    >>> ease([0.0, 0.25, 0.5, 1.0], 1.0)
    array([0.  , 0.25, 0.5 , 1.  ])
    >>> bool(ease(0.25, 3.0) < 0.25)
    True
    """
    t = check_array(t, "ease: t")
    if np.any((t < 0) | (t > 1)):
        raise InputError(f"ease: t must lie in [0, 1], got values in [{np.min(t)}, {np.max(t)}]")
    e = np.clip(check_array(exponent, "ease: exponent"), *EASE_LIMITS)
    pt = t ** e
    return pt / (pt + (1.0 - t) ** e)


class FramePhase(NamedTuple):
    """Where a cycle frame falls (Fig. 1): its step, phase and normalised times.

    Attributes
    ----------
    right_step : bool
        The frame is in the right step (the second half of the cycle).
    frame_in_step : int
        Its frame ``g`` inside the step, ``0 .. N-1``.
    phase : int
        1 (K1 to K2, the left leg swings), 2 (K2 to K3, double support) or 3 (K3 to the next K1,
        the right leg swings), in the left step's terms.
    time : float
        Normalised time inside the phase, in [0, 1).
    arm_time : float
        Normalised time since the left heel strike (K2), in [0, 1): the arms' clock.
    step_time : float
        Normalised time since K1 of the step, ``g / N``, in [0, 1): the clock of the extensions'
        waves (:func:`torso_angles`, :func:`pelvis_sway`).
    """

    right_step: bool
    frame_in_step: int
    phase: int
    time: float
    arm_time: float
    step_time: float


def frame_phase(frame, phase_frames) -> FramePhase:
    """The step, phase and normalised times of a cycle frame (Fig. 1, ``WALK_MODEL.md``).

    Parameters
    ----------
    frame : int
        Cycle frame in ``[0, 2 N)``.
    phase_frames : PhaseFrames

    Examples
    --------
    >>> ph = frame_phase(30, PhaseFrames(26, 13, 26))
    >>> ph.right_step, ph.frame_in_step, ph.phase, round(ph.time, 4), round(ph.arm_time, 4)
    (False, 30, 2, 0.3077, 0.0615)
    >>> frame_phase(65, PhaseFrames(26, 13, 26)).right_step
    True
    """
    n1, n2, n3 = phase_frames
    N = phase_frames.step_frames
    frame = check_integer(frame, "frame", min_val=0, max_val=2 * N - 1)
    g = frame % N
    if g < n1:
        phase, time = 1, g / n1
    elif g < n1 + n2:
        phase, time = 2, (g - n1) / n2
    else:
        phase, time = 3, (g - n1 - n2) / n3
    return FramePhase(frame >= N, g, phase, time, ((g - n1) % N) / N, g / N)


# ----------------------------------------------------------------------------------------------
# The root: the hip over the stance ankle
# ----------------------------------------------------------------------------------------------

def stance_reach(limbs: LimbLengths) -> float:
    """The stance leg's sagittal hip-to-ankle distance ``r = KEY_REACH * Ls`` (metres).

    ``WALK_GENERATOR.md``, "The stance leg and the root".

    Examples
    --------
    >>> round(stance_reach(LimbLengths.default()), 4)
    0.8413
    """
    return KEY_REACH * limbs.sagittal_leg_length


def pendulum_hip(ankle_z: float, angle: float, limbs: LimbLengths) -> tuple:
    """The hip on the circle of radius r about a flat stance ankle, ``angle`` from the vertical.

    The inverted pendulum of single support (``WALK_GENERATOR.md``): the hip is at
    ``(ankle_z + r sin angle, ah + r cos angle)``, a positive angle putting it ahead of the ankle.

    Parameters
    ----------
    ankle_z : float
        The stance ankle's z (m); it is at ankle height.
    angle : float
        The leg's angle from the vertical (rad).
    limbs : LimbLengths

    Returns
    -------
    (z, y) : tuple of float
        The hip (m).

    Examples
    --------
    >>> z, y = pendulum_hip(0.0, 0.0, LimbLengths.default())
    >>> z, round(y - 0.08, 4)
    (0.0, 0.8413)
    """
    r = stance_reach(limbs)
    return ankle_z + r * math.sin(angle), limbs.ankle_height + r * math.cos(angle)


def pendulum_angle(phase: int, time: float, attributes: WalkAttributes,
                   extensions: Extensions = NEUTRAL) -> float:
    """The stance leg's angle from the vertical in phase 1 or 3 (rad): linear in time.

    Phase 1 (right foot stance at z = 0): from the crossing lead ``c`` (K1) to ``aF`` (K2, the
    rear leg at the forward angle). Phase 3 (left foot stance at z = S): from ``-aB`` (K3, the
    front leg at the backward angle) to ``c`` (the next K1). In the paper's walk ``c = 0``: the
    leg is vertical at K1. ``WALK_MODEL.md``: "Forward Angle", "Backward Angle";
    ``WALK_GENERATOR.md``, "Single support" and "Extensions" (crossing lead).

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> a = default_attributes()
    >>> pendulum_angle(1, 0.0, a), round(math.degrees(pendulum_angle(1, 1.0, a)), 6)
    (0.0, 20.0)
    >>> round(math.degrees(pendulum_angle(1, 0.0, a, Extensions(crossing_lead=4.0))), 6)
    4.0
    """
    lead = math.radians(extensions.crossing_lead)
    if phase == 1:
        return lead + time * (math.radians(attributes.forward_angle) - lead)
    if phase == 3:
        return -(1.0 - time) * math.radians(attributes.backward_angle) + time * lead
    raise InputError(f"pendulum_angle: phase must be 1 or 3, got {phase!r}")


def single_support_hip(phase: int, time: float, attributes: WalkAttributes,
                       limbs: LimbLengths, extensions: Extensions = NEUTRAL) -> tuple:
    """The hip in phase 1 or 3: on the pendulum about the stance ankle at :func:`pendulum_angle`.

    The stance ankle is the right one at z = 0 in phase 1 and the left one at z = S in phase 3.

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> a, limbs = default_attributes(), LimbLengths.default()
    >>> pendulum_hip(0.0, math.radians(a.forward_angle), limbs) == single_support_hip(1, 1.0, a, limbs)
    True
    """
    angle = pendulum_angle(phase, time, attributes, extensions)
    return pendulum_hip(attributes.step_length if phase == 3 else 0.0, angle, limbs)


class KeyHips(NamedTuple):
    """The hip (z, y) at the key frames of the left step: K1, K2 and K3 (Fig. 1)."""

    k1: tuple
    k2: tuple
    k3: tuple


def key_frame_hips(attributes: WalkAttributes, limbs: LimbLengths,
                   extensions: Extensions = NEUTRAL) -> KeyHips:
    """The hip at K1 (over the stance ankle, or the crossing lead ahead), K2 (rear leg at aF)
    and K3 (front leg at aB).

    ``WALK_GENERATOR.md``, the table of "The stance leg and the root".

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> hips = key_frame_hips(default_attributes(), LimbLengths.default())
    >>> [round(z, 3) for z, _ in hips]
    [0.0, 0.288, 0.393]
    """
    return KeyHips(*(single_support_hip(phase, time, attributes, limbs, extensions)
                     for phase, time in ((1, 0.0), (1, 1.0), (3, 0.0))))


def hip_velocities(attributes: WalkAttributes, limbs: LimbLengths, phase_frames,
                   extensions: Extensions = NEUTRAL) -> tuple:
    """The pendulum's hip velocity (z, y) at K2 and at K3, per unit of phase-2 time.

    The derivative of :func:`single_support_hip` at the end of phase 1 and the start of phase 3
    (the pendulum angle's rates are ``aF - c`` and ``aB + c`` per unit of phase time, ``c`` the
    crossing lead), times ``n2 / n1`` and ``n2 / n3`` (phase-2 time runs ``n1 / n2`` and
    ``n3 / n2`` times as fast). The z components are taken as at least 0: the root does not move
    back at the ends.

    Returns
    -------
    ((vz2, vy2), (vz3, vy3)) : tuple of tuples of float
        Metres per unit phase-2 time.

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> (vz2, vy2), (vz3, vy3) = hip_velocities(default_attributes(), LimbLengths.default(),
    ...                                         PhaseFrames(26, 13, 26))
    >>> vz2 > 0 and vy2 < 0 and vz3 > 0 and vy3 > 0
    True
    """
    n1, n2, n3 = phase_frames
    r = stance_reach(limbs)
    aF, aB = math.radians(attributes.forward_angle), math.radians(attributes.backward_angle)
    lead = math.radians(extensions.crossing_lead)
    rate2, rate3 = aF - lead, aB + lead              # the pendulum angle's rates per phase time
    at_k2 = (max(r * math.cos(aF) * rate2 * (n2 / n1), 0.0), -r * math.sin(aF) * rate2 * (n2 / n1))
    at_k3 = (max(r * math.cos(aB) * rate3 * (n2 / n3), 0.0), r * math.sin(aB) * rate3 * (n2 / n3))
    return at_k2, at_k3


def fritsch_carlson(rise: float, start_slope: float, end_slope: float) -> tuple:
    """End tangents of a cubic Hermite limited so that it stays monotone (Fritsch & Carlson, 1980).

    For a rise ``rise > 0`` over unit time, tangents ``(m0, m1) >= 0`` are scaled by
    ``min(1, 3 rise / |(m0, m1)|)``, the sufficient condition of Fritsch and Carlson (SIAM J.
    Numer. Anal. 17, 1980); without a rise they are set to zero. ``WALK_GENERATOR.md``,
    "Double support".

    Examples
    --------
    >>> fritsch_carlson(1.0, 1.0, 1.0)
    (1.0, 1.0)
    >>> [round(m, 4) for m in fritsch_carlson(0.1, 3.0, 4.0)]
    [0.18, 0.24]
    >>> fritsch_carlson(-0.1, 1.0, 1.0)
    (0.0, 0.0)
    """
    if not rise > 0:
        return 0.0, 0.0
    scale = min(1.0, 3.0 * rise / max(math.hypot(start_slope, end_slope), 1e-300))
    return start_slope * scale, end_slope * scale


def hermite(p0: float, m0: float, p1: float, m1: float, t: float) -> float:
    """The cubic Hermite curve from p0 (tangent m0) at t = 0 to p1 (tangent m1) at t = 1.

    ``h00 p0 + h10 m0 + h01 p1 + h11 m1`` with the Hermite basis ``h00 = 2t^3 - 3t^2 + 1``,
    ``h10 = t^3 - 2t^2 + t``, ``h01 = -2t^3 + 3t^2``, ``h11 = t^3 - t^2``.

    Examples
    --------
    >>> hermite(0.0, 0.0, 1.0, 0.0, 0.5), hermite(2.0, 5.0, 3.0, 5.0, 1.0)
    (0.5, 3.0)
    """
    h00 = 2 * t ** 3 - 3 * t ** 2 + 1
    h10 = t ** 3 - 2 * t ** 2 + t
    h01 = -2 * t ** 3 + 3 * t ** 2
    h11 = t ** 3 - t ** 2
    return h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1


def double_support_hip(time: float, attributes: WalkAttributes, limbs: LimbLengths,
                       phase_frames, extensions: Extensions = NEUTRAL) -> tuple:
    """The hip in phase 2: cubic Hermite curves from the K2 hip to the K3 hip.

    The end tangents are the pendulum's velocities (:func:`hip_velocities`), so the root's path is
    C1 across the phases; the z tangents are limited by :func:`fritsch_carlson`, so z is monotone
    whenever the K3 hip is ahead of the K2 hip. ``WALK_GENERATOR.md``, "Double support".

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> a, limbs, pf = default_attributes(), LimbLengths.default(), PhaseFrames(26, 13, 26)
    >>> double_support_hip(0.0, a, limbs, pf) == key_frame_hips(a, limbs).k2
    True
    """
    _, (z2, y2), (z3, y3) = key_frame_hips(attributes, limbs, extensions)
    (vz2, vy2), (vz3, vy3) = hip_velocities(attributes, limbs, phase_frames, extensions)
    mz2, mz3 = fritsch_carlson(z3 - z2, vz2, vz3)
    return hermite(z2, mz2, z3, mz3, time), hermite(y2, vy2, y3, vy3, time)


def hip_position(phase: FramePhase, attributes: WalkAttributes, limbs: LimbLengths,
                 phase_frames, extensions: Extensions = NEUTRAL) -> tuple:
    """The hip (z, y) at a frame of the left step: pendulum in single support, Hermite in double.

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> pf = PhaseFrames(26, 13, 26)
    >>> z, y = hip_position(frame_phase(0, pf), default_attributes(), LimbLengths.default(), pf)
    >>> z, round(y, 4)
    (0.0, 0.9213)
    """
    if phase.phase == 2:
        return double_support_hip(phase.time, attributes, limbs, phase_frames, extensions)
    return single_support_hip(phase.phase, phase.time, attributes, limbs, extensions)


# ----------------------------------------------------------------------------------------------
# The feet: the rear-foot roll and the swing
# ----------------------------------------------------------------------------------------------

class FootRoll(NamedTuple):
    """A foot rolled about its toe base: its pitch (rad, heel up positive) and its ankle (z, y)."""

    pitch: float
    ankle: tuple


def rear_foot_roll(hip: tuple, toe_z: float, limbs: LimbLengths) -> FootRoll:
    """The rear foot rolls about its toe base just enough to keep the ankle within r of the hip.

    ``WALK_GENERATOR.md``, "Rear foot roll in double support". The toe base stays on the ground at
    ``(toe_z, 0)``; the ankle lies on the circle of radius ``rho = sqrt(ah^2 + f^2)`` about it.
    While the flat-foot ankle is within r (:func:`stance_reach`) of the hip the foot stays flat;
    beyond that the ankle goes to the circle's nearest intersection with the circle of radius r
    about the hip; beyond ``rho + r`` it points straight at the hip (the IK then clamps).

    Parameters
    ----------
    hip : (z, y)
        The hip (m).
    toe_z : float
        The toe base's z (m).
    limbs : LimbLengths

    Examples
    --------
    >>> limbs = LimbLengths.default()
    >>> rear_foot_roll((0.0, 0.9), 0.14, limbs).pitch       # hip above the ankle: flat
    0.0
    >>> roll = rear_foot_roll((0.45, 0.85), 0.14, limbs)
    >>> round(math.degrees(roll.pitch), 1), round(math.dist(roll.ankle, (0.45, 0.85)), 4)
    (18.2, 0.8413)
    """
    ah, foot, r = limbs.ankle_height, limbs.foot, stance_reach(limbs)
    rho = math.hypot(ah, foot)
    flat_direction = math.atan2(ah, -foot)            # toe -> flat ankle, from +z
    to_hip = (hip[0] - toe_z, hip[1])
    distance = math.hypot(*to_hip)
    # law of cosines: the angle at the toe between toe -> hip and toe -> ankle
    cos_at_toe = (distance ** 2 + rho ** 2 - r ** 2) / (2.0 * rho * max(distance, 1e-12))
    at_toe = math.acos(min(max(cos_at_toe, -1.0), 1.0))
    pitch = max(flat_direction - math.atan2(to_hip[1], to_hip[0]) - at_toe, 0.0)
    direction = flat_direction - pitch
    return FootRoll(pitch, (toe_z + rho * math.cos(direction), rho * math.sin(direction)))


def lift_off(attributes: WalkAttributes, limbs: LimbLengths) -> FootRoll:
    """The rear (right) foot at K3: rolled about its toe for the K3 hip; the swing starts here.

    ``WALK_GENERATOR.md``, "Lift-off": the ankle is the lift point of the swing curve, the pitch
    ``phi3`` the foot's pitch at lift-off. The right foot stands flat at z = 0, its toe at z = f.

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> roll = lift_off(default_attributes(), LimbLengths.default())
    >>> round(math.degrees(roll.pitch), 2) > 0
    True
    """
    return rear_foot_roll(key_frame_hips(attributes, limbs).k3, limbs.foot, limbs)


def swing_control_points(attributes: WalkAttributes, limbs: LimbLengths, stance_z: float,
                         lift: tuple) -> np.ndarray:
    """The two Bézier curves of a swing over the stance ankle at ``stance_z``.

    ``WALK_MODEL.md``, "Control points": curve 1 (lift point, + Lift CP, peak + Peak CP 1, peak),
    curve 2 (peak, + Peak CP 2, land point + Land CP, land point), with the peak
    ``(stance_z, ah + H)`` above the stance ankle and the land point ``(stance_z + S, ah)``. The
    curves are :func:`walkfit.walk.ankle_path_control_points`'s (the app draws the same).

    Parameters
    ----------
    attributes : WalkAttributes
    limbs : LimbLengths
    stance_z : float
        The z of the stance ankle the swing passes (m).
    lift : (z, y)
        The lift point (m).

    Returns
    -------
    ndarray, shape (2, 4, 2)
        ``[curve 1, curve 2]``, each P0..P3 as (z, y).

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> a = default_attributes()
    >>> cps = swing_control_points(a, LimbLengths.default(), 0.0, (-0.4, 0.1))
    >>> cps[1, 0].tolist() == [0.0, 0.08 + a.step_height], cps[1, 3].tolist() == [a.step_length, 0.08]
    (True, True)
    """
    ah = limbs.ankle_height
    peak = (stance_z, ah + attributes.step_height)
    land = (stance_z + attributes.step_length, ah)
    return bezier.ankle_path_control_points(lift, peak, land, attributes.lift_cp, attributes.peak1_cp,
                                            attributes.peak2_cp, attributes.land_cp)


def swing_ankle(phase: int, time: float, attributes: WalkAttributes, limbs: LimbLengths) -> tuple:
    """The swing ankle (z, y) of the left step: along a Bézier curve at the eased progress.

    Phase 1: the left ankle on curve 2 of its swing (which began at the previous step's lift-off)
    from the peak above the right ankle (z = 0) to its landing point at z = S. Phase 3: the right
    ankle on curve 1 from its lift-off point (:func:`lift_off`) to the peak above the left ankle
    (z = S). The curve parameter is
    ``ease(time, e)`` (:func:`ease`, :func:`walkfit.walk.cubic_bezier`). ``WALK_MODEL.md``,
    "Control points" and "Ease Exponent".

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> a = default_attributes()
    >>> swing_ankle(1, 0.0, a, LimbLengths.default()) == (0.0, 0.08 + a.step_height)
    True
    """
    progress = float(ease(time, attributes.ease_exponent))
    lift_z, lift_y = lift_off(attributes, limbs).ankle
    if phase == 1:     # the left foot lifted off in the step before, S further back
        curve = swing_control_points(attributes, limbs, 0.0, (lift_z - attributes.step_length, lift_y))[1]
    elif phase == 3:
        curve = swing_control_points(attributes, limbs, attributes.step_length, (lift_z, lift_y))[0]
    else:
        raise InputError(f"swing_ankle: phase must be 1 or 3, got {phase!r}")
    z, y = bezier.cubic_bezier(curve, progress).tolist()
    return z, y


def swing_foot_pitch(time: float, attributes: WalkAttributes, limbs: LimbLengths) -> float:
    """The swinging right foot's pitch in phase 3: from ``phi3`` at lift-off to flat, eased.

    ``pitch = phi3 (1 - u)`` with ``u = ease(time, e)``; the foot stays flat through phase 1, so
    it lands flat at K2. ``WALK_GENERATOR.md``, "Swing foot pitch".

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> a, limbs = default_attributes(), LimbLengths.default()
    >>> swing_foot_pitch(0.0, a, limbs) == lift_off(a, limbs).pitch
    True
    """
    return lift_off(attributes, limbs).pitch * (1.0 - float(ease(time, attributes.ease_exponent)))


class AnkleTargets(NamedTuple):
    """Where each ankle should be at a frame of the left step, and its foot's pitch."""

    ankle: Sides      # (z, y) per leg, m
    foot_pitch: Sides  # rad, heel up positive


def ankle_targets(phase: FramePhase, hip: tuple, attributes: WalkAttributes,
                  limbs: LimbLengths) -> AnkleTargets:
    """The ankles' targets and foot pitches at a frame of the left step.

    The left foot swings in phase 1 (:func:`swing_ankle`) and stands flat at ``(S, ah)`` from K2
    on; the right foot stands flat at ``(0, ah)`` in phase 1, rolls about its toe in phase 2
    (:func:`rear_foot_roll`) and swings in phase 3 (:func:`swing_ankle`,
    :func:`swing_foot_pitch`). ``WALK_GENERATOR.md``, "The feet".

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> pf, a, limbs = PhaseFrames(26, 13, 26), default_attributes(), LimbLengths.default()
    >>> ph = frame_phase(30, pf)
    >>> targets = ankle_targets(ph, hip_position(ph, a, limbs, pf), a, limbs)
    >>> targets.ankle.left == (a.step_length, 0.08), targets.foot_pitch.left
    (True, 0.0)
    """
    ah, step = limbs.ankle_height, attributes.step_length
    if phase.phase == 1:
        return AnkleTargets(Sides(swing_ankle(1, phase.time, attributes, limbs), (0.0, ah)),
                            Sides(0.0, 0.0))
    if phase.phase == 2:
        roll = rear_foot_roll(hip, limbs.foot, limbs)
        return AnkleTargets(Sides((step, ah), roll.ankle), Sides(0.0, roll.pitch))
    return AnkleTargets(Sides((step, ah), swing_ankle(3, phase.time, attributes, limbs)),
                        Sides(0.0, swing_foot_pitch(phase.time, attributes, limbs)))


# ----------------------------------------------------------------------------------------------
# Legs: two-bone IK
# ----------------------------------------------------------------------------------------------

def reach_limits(limbs: LimbLengths) -> tuple:
    """The sagittal hip-ankle distances the IK can reach: ``[|t - s| + eps, t + s - eps]``.

    ``t``, ``s`` the sagittal thigh and shank, ``eps = REACH_MARGIN * (t + s)``.
    ``WALK_GENERATOR.md``, "Unreachable attributes".

    Examples
    --------
    >>> low, high = reach_limits(LimbLengths.default())
    >>> round(low, 6), round(high, 4)
    (0.000583, 0.8585)
    """
    thigh, shank = limbs.sagittal_thigh, limbs.sagittal_shank
    margin = REACH_MARGIN * limbs.sagittal_leg_length
    return abs(thigh - shank) + margin, limbs.sagittal_leg_length - margin


class LegPlane(NamedTuple):
    """A leg's plane and its ankle target in it (:func:`leg_plane`)."""

    tilt: float      # rad, about the forward axis through the hip (x towards y positive)
    ankle: tuple     # (z, y) target in the leg's own plane, for :func:`leg_ik`


def leg_plane(hip: tuple, ankle: tuple, ankle_offset: float, sway: float) -> LegPlane:
    """Where a leg's plane is when the root sways sideways: the ankle stays on its track.

    ``WALK_GENERATOR.md``, "Extensions" (pelvis sway). Every leg hangs in its plane with its ankle
    ``ankle_offset`` to the side of its hip (``-ankle_inset`` for the left leg, ``+ankle_inset``
    for the right: towards the midline). With the root (and so the hips) moved ``sway`` to the
    left, the ankle must be ``ankle_offset - sway`` to the side of the hip to stay on its track,
    so the leg tilts about the forward axis through the hip; in its plane the ankle is then
    ``h = sqrt(down^2 + (ankle_offset - sway)^2 - ankle_offset^2)`` below the hip instead of the
    sagittal ``down`` (the tilt keeps the distance). Without sway the plane is the sagittal one.

    Parameters
    ----------
    hip, ankle : (z, y)
        The hip and the ankle target (m).
    ankle_offset : float
        The ankle's sideways offset from the hip in the leg's plane (m, left positive).
    sway : float
        The root's sideways offset (m, left positive; :func:`pelvis_sway`).

    Examples
    --------
    >>> leg_plane((0.0, 0.9), (0.1, 0.08), -0.05, 0.0)
    LegPlane(tilt=0.0, ankle=(0.1, 0.08))
    >>> plane = leg_plane((0.0, 0.9), (0.1, 0.08), -0.05, 0.03)
    >>> round(math.degrees(plane.tilt), 3), round(0.9 - plane.ankle[1], 6)
    (-2.093, 0.822375)
    """
    if sway == 0.0:
        return LegPlane(0.0, ankle)
    down = hip[1] - ankle[1]
    across = ankle_offset - sway                    # the track, seen from the swayed hip
    depth = math.sqrt(max(down * down + across * across - ankle_offset * ankle_offset, 0.0))
    # the rotation about the forward axis that takes (ankle_offset, -depth) to (across, -down)
    tilt = math.atan2(ankle_offset * -down + depth * across, ankle_offset * across + depth * down)
    return LegPlane(tilt, (ankle[0], hip[1] - depth))


class LegAngles(NamedTuple):
    """A leg placed by IK: thigh and shank segment angles (rad), and whether the reach was clamped."""

    thigh: float
    shank: float
    clamped: bool


def leg_ik(hip: tuple, ankle: tuple, limbs: LimbLengths) -> LegAngles:
    """Analytic two-bone IK in the sagittal plane, the knee in front of the hip-ankle line.

    ``WALK_MODEL.md`` ("analytic two-bone IK, knee bending forward"), ``WALK_GENERATOR.md``,
    "Legs". The hip -> ankle distance D is clamped to :func:`reach_limits` (and the leg flagged if
    it had to be); the law of cosines gives the triangle's angles at the hip and at the ankle; the
    thigh points the hip angle ahead of the hip -> ankle direction, the shank the ankle angle
    behind it. Bone lengths never change.

    Examples
    --------
    >>> limbs = LimbLengths.default()
    >>> leg = leg_ik((0.0, 0.9), (0.0, 0.08), limbs)
    >>> round(math.degrees(leg.thigh), 2), round(math.degrees(leg.shank), 2), leg.clamped
    (17.21, -17.23, False)
    >>> leg_ik((0.0, 0.9), (0.8, 0.08), limbs).clamped
    True
    """
    thigh, shank = limbs.sagittal_thigh, limbs.sagittal_shank
    forward, down = ankle[0] - hip[0], hip[1] - ankle[1]
    distance = math.hypot(forward, down)
    low, high = reach_limits(limbs)
    reach = min(max(distance, low), high)
    at_hip = math.acos((reach ** 2 + thigh ** 2 - shank ** 2) / (2 * reach * thigh))
    at_ankle = math.acos((reach ** 2 + shank ** 2 - thigh ** 2) / (2 * reach * shank))
    direction = math.atan2(forward, down)       # of hip -> ankle, from straight down
    return LegAngles(direction + at_hip, direction - at_ankle, reach != distance)


# ----------------------------------------------------------------------------------------------
# Arms: swing and elbow
# ----------------------------------------------------------------------------------------------

class ArmClock(NamedTuple):
    """The left arm's swing clock: the time since its last extreme (a share of a step) and its
    direction (the right arm swings the other way)."""

    time: float
    forward: bool


def arm_clock(phase: FramePhase, extensions: Extensions = NEUTRAL) -> ArmClock:
    """When the left arm was last at an extreme, and which way it swings now.

    The paper's arms are anchored at the heel strikes: the left arm is at its rearmost at the left
    heel strike (K2 of the left step), swings forward for one step (``time`` = the frame's
    ``arm_time``), and back for the next. With an arm lag ``l`` (a share of a step; ``WALK_GENERATOR.md``,
    "Extensions") every extreme comes ``l`` steps later: the clock runs ``l`` behind, a clock
    behind an extreme still in the half-swing before it.

    Examples
    --------
    >>> pf = PhaseFrames(26, 13, 26)
    >>> arm_clock(frame_phase(26, pf))
    ArmClock(time=0.0, forward=True)
    >>> clock = arm_clock(frame_phase(26, pf), Extensions(arm_lag=0.1))
    >>> round(clock.time, 6), clock.forward
    (0.9, False)
    """
    time = phase.arm_time - extensions.arm_lag
    turns = math.floor(time)                     # whole half-swings the lag moves the clock back
    return ArmClock(time - turns, (phase.phase > 1) == (turns % 2 == 0))


def arm_swing(attributes: WalkAttributes, extensions: Extensions = NEUTRAL) -> Sides:
    """Each arm's swing range and centre, ``(range, centre)`` in rad.

    The paper's arms both swing through the arm waving angle ``A`` about :data:`ARM_CENTRE_DEG`;
    with the arm asymmetry extension the left arm's range is ``A + d/2`` and the right's ``A - d/2``,
    their centres ``ARM_CENTRE_DEG +- dc/2`` (``d``, ``dc`` the swing and centre differences).

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> swing = arm_swing(default_attributes(), Extensions(arm_swing_difference=10.0))
    >>> [round(math.degrees(v), 6) for v in swing.left], [round(math.degrees(v), 6) for v in swing.right]
    ([35.0, -6.0], [25.0, -6.0])
    """
    half_range, half_centre = extensions.arm_swing_difference / 2, extensions.arm_centre_difference / 2
    swing, centre = attributes.arm_angle, ARM_CENTRE_DEG
    return Sides((math.radians(swing + half_range), math.radians(centre + half_centre)),
                 (math.radians(swing - half_range), math.radians(centre - half_centre)))


def upper_arm_angles(phase: FramePhase, attributes: WalkAttributes,
                     extensions: Extensions = NEUTRAL) -> Sides:
    """The upper arms' angles at a frame of the left step (rad from the vertical, forward +).

    ``WALK_MODEL.md`` ("Arm Waving Angle"), ``WALK_GENERATOR.md`` ("Arms"): each swings through A
    about :data:`ARM_CENTRE_DEG` (:func:`arm_swing`), opposite to the leg on its side, its phase
    anchored at the heel strikes (:func:`arm_clock`): the left arm is at its rearmost ``c - A/2``
    at the left heel strike (K2 of the left step) and at its foremost ``c + A/2`` at the right
    one, in between ``c +- A (ease(time, e) - 1/2)``; the right arm is its opposite.

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> pf = PhaseFrames(26, 13, 26)
    >>> arms = upper_arm_angles(frame_phase(26, pf), default_attributes())
    >>> round(math.degrees(arms.left), 6), round(math.degrees(arms.right), 6)
    (-21.0, 9.0)
    """
    clock = arm_clock(phase, extensions)
    progress = float(ease(clock.time, attributes.ease_exponent))
    forward = 1.0 if clock.forward else -1.0     # the left arm swings forward from K2 on
    (left_range, left_centre), (right_range, right_centre) = arm_swing(attributes, extensions)
    return Sides(left_centre + forward * left_range * (progress - 0.5),
                 right_centre - forward * right_range * (progress - 0.5))


def forearm_angle(upper_arm: float, swing: tuple, extensions: Extensions = NEUTRAL) -> float:
    """The elbow rule: the forearm's angle, flexed forward of the upper arm's (rad).

    The paper's walk: flexion ``ELBOW_REST_DEG + ELBOW_GAIN * (upper-arm angle - (c - A/2))``,
    15 degrees at the rearmost, 0.5 degree more per degree the arm is ahead of it
    (``WALK_GENERATOR.md``, "Elbow flexion rule"). The elbow flexion extension adds to the two:
    ``extensions.elbow_rest_offset`` degrees at the rearmost and ``extensions.elbow_gain_offset``
    to the gain (both 0 in the paper's walk). The wrist continues the forearm.

    Parameters
    ----------
    upper_arm : float
        The upper arm's angle (rad).
    swing : (range, centre)
        The arm's swing (:func:`arm_swing`), rad.
    extensions : Extensions

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> swing = arm_swing(default_attributes()).left
    >>> rearmost = swing[1] - swing[0] / 2
    >>> round(math.degrees(forearm_angle(rearmost, swing) - rearmost), 6)
    15.0
    >>> round(math.degrees(forearm_angle(rearmost, swing, Extensions(elbow_rest_offset=5.0)) - rearmost), 6)
    20.0
    """
    swing_range, centre = swing
    rearmost = centre - swing_range / 2
    flexion_at_rearmost = ELBOW_REST_DEG + extensions.elbow_rest_offset
    gain = ELBOW_GAIN + extensions.elbow_gain_offset
    return upper_arm + math.radians(flexion_at_rearmost) + gain * (upper_arm - rearmost)


# ----------------------------------------------------------------------------------------------
# The torso and the pelvis (extensions)
# ----------------------------------------------------------------------------------------------

def torso_angles(phase: FramePhase, extensions: Extensions = NEUTRAL) -> tuple:
    """The torso's pitch (forward +) and roll (to the left +) about the root at a frame, in rad.

    ``WALK_GENERATOR.md``, "Extensions": a constant lean plus waves on the step's clock
    ``s = g / N``: the pitch twice a cycle, ``lean_forward + a cos(2 pi s) + b sin(2 pi s)``; the
    roll once a cycle, ``lean_left + c cos(pi s) + d sin(pi s)`` (the right step's mirror image
    carries the roll wave on through the cycle). The paper's torso is upright: (0, 0).

    Examples
    --------
    >>> pf = PhaseFrames(26, 13, 26)
    >>> torso_angles(frame_phase(3, pf))
    (0.0, 0.0)
    >>> lean = Extensions(torso_lean_forward=5.0)
    >>> [round(math.degrees(a), 6) for a in torso_angles(frame_phase(0, pf), lean)]
    [5.0, 0.0]
    """
    e, s = extensions, phase.step_time
    pitch = (e.torso_lean_forward + e.torso_pitch_cos * math.cos(2 * math.pi * s)
             + e.torso_pitch_sin * math.sin(2 * math.pi * s))
    roll = (e.torso_lean_left + e.torso_roll_cos * math.cos(math.pi * s)
            + e.torso_roll_sin * math.sin(math.pi * s))
    return math.radians(pitch), math.radians(roll)


def pelvis_sway(phase: FramePhase, extensions: Extensions = NEUTRAL) -> float:
    """The root's sideways offset at a frame of the left step (m, to the left +).

    ``WALK_GENERATOR.md``, "Extensions": ``a cos(pi s) + b sin(pi s)`` on the step's clock
    ``s = g / N``, so the right step's mirror image continues the wave: once a cycle over each
    foot. The paper's root never moves sideways: 0.

    Examples
    --------
    >>> pf = PhaseFrames(26, 13, 26)
    >>> pelvis_sway(frame_phase(0, pf), Extensions(pelvis_sway_cos=-0.02))
    -0.02
    """
    s = phase.step_time
    return (extensions.pelvis_sway_cos * math.cos(math.pi * s)
            + extensions.pelvis_sway_sin * math.sin(math.pi * s))


# ----------------------------------------------------------------------------------------------
# One frame: the pose, the mirror, the joint positions
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Pose:
    """The walker at one frame: the root and every limb segment's angle.

    Attributes
    ----------
    root : (z, y)
        The root (HumanoidRoot), m.
    thigh, shank, foot, upper_arm, forearm : Sides
        Segment angles (rad; see the module's conventions), left and right.
    clamped : Sides of bool
        Whether each leg's reach had to be clamped.
    root_x : float
        The root's sideways offset (m, left +; the pelvis sway extension, else 0).
    torso : (pitch, roll)
        The torso's rotation about the root (rad, forward and to the left +; the torso
        extensions, else upright).
    leg_tilt : Sides
        Each leg's tilt about the forward axis through its hip (rad; :func:`leg_plane`, else 0).
    """

    root: tuple
    thigh: Sides
    shank: Sides
    foot: Sides
    upper_arm: Sides
    forearm: Sides
    clamped: Sides
    root_x: float = 0.0
    torso: tuple = (0.0, 0.0)
    leg_tilt: Sides = Sides(0.0, 0.0)


def left_step_pose(phase: FramePhase, attributes: WalkAttributes, limbs: LimbLengths,
                   phase_frames, extensions: Extensions = NEUTRAL) -> Pose:
    """The pose at a frame of the left step, in its coordinates (right ankle planted at z = 0).

    The rules in order: the hip (:func:`hip_position`), the ankle targets
    (:func:`ankle_targets`), the legs (:func:`leg_plane`, :func:`leg_ik`), the arms
    (:func:`upper_arm_angles`, :func:`forearm_angle`), the torso (:func:`torso_angles`). The root
    is ``pelvis_drop`` above the hips, :func:`pelvis_sway` to the side.

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> pf = PhaseFrames(26, 13, 26)
    >>> pose = left_step_pose(frame_phase(0, pf), default_attributes(), LimbLengths.default(), pf)
    >>> round(pose.root[1], 4), pose.clamped
    (0.9913, Sides(left=False, right=False))
    """
    hip = hip_position(phase, attributes, limbs, phase_frames, extensions)
    targets = ankle_targets(phase, hip, attributes, limbs)
    sway = pelvis_sway(phase, extensions)
    planes = Sides(leg_plane(hip, targets.ankle.left, -limbs.ankle_inset, sway),
                   leg_plane(hip, targets.ankle.right, limbs.ankle_inset, sway))
    legs = Sides(*(leg_ik(hip, plane.ankle, limbs) for plane in planes))
    upper = upper_arm_angles(phase, attributes, extensions)
    swing = arm_swing(attributes, extensions)
    return Pose(root=(hip[0], hip[1] + limbs.pelvis_drop),
                thigh=Sides(legs.left.thigh, legs.right.thigh),
                shank=Sides(legs.left.shank, legs.right.shank),
                foot=Sides(-targets.foot_pitch.left, -targets.foot_pitch.right),
                upper_arm=upper,
                forearm=Sides(*(forearm_angle(angle, arm, extensions) for angle, arm in zip(upper, swing))),
                clamped=Sides(legs.left.clamped, legs.right.clamped),
                root_x=sway, torso=torso_angles(phase, extensions),
                leg_tilt=Sides(planes.left.tilt, planes.right.tilt))


def mirrored_pose(pose: Pose, step_length: float) -> Pose:
    """The right step's pose from the left step's: left and right swapped, S further on.

    ``WALK_MODEL.md``, "One gait cycle = two steps": the mirror ``x -> -x`` leaves every rotation
    about x as it is and only swaps the sides; it negates the sideways offsets and the rotations
    about the forward axis (the root's sway, the torso's roll, the legs' tilts).

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> pf, a = PhaseFrames(26, 13, 26), default_attributes()
    >>> pose = left_step_pose(frame_phase(3, pf), a, LimbLengths.default(), pf)
    >>> mirrored_pose(pose, a.step_length).thigh == pose.thigh.swapped()
    True
    """
    pitch, roll = pose.torso
    tilt = pose.leg_tilt.swapped()
    return replace(pose, root=(pose.root[0] + step_length, pose.root[1]), root_x=-pose.root_x,
                   torso=(pitch, -roll), leg_tilt=Sides(-tilt.left, -tilt.right),
                   **{name: getattr(pose, name).swapped()
                      for name in ("thigh", "shank", "foot", "upper_arm", "forearm", "clamped")})


def frame_pose(frame, attributes: WalkAttributes, phase_frames, limbs: LimbLengths,
               extensions: Extensions = NEUTRAL) -> Pose:
    """The pose at any cycle frame: the left step's, mirrored in the right step.

    The right step's left-step pose is computed with :meth:`Extensions.mirrored` (its one-sided
    numbers negated), so that after the mirror each side keeps its own.

    Parameters
    ----------
    frame : int
        Cycle frame in ``[0, 2 (n1 + n2 + n3))``.
    attributes : WalkAttributes
    phase_frames : PhaseFrames
    limbs : LimbLengths
    extensions : Extensions, optional
        Default: the paper's walk.

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> pf, a, limbs = PhaseFrames(26, 13, 26), default_attributes(), LimbLengths.default()
    >>> frame_pose(65, a, pf, limbs).root[0] == frame_pose(0, a, pf, limbs).root[0] + a.step_length
    True
    """
    phase = frame_phase(frame, phase_frames)
    if not phase.right_step:
        return left_step_pose(phase, attributes, limbs, phase_frames, extensions)
    pose = left_step_pose(phase, attributes, limbs, phase_frames, extensions.mirrored())
    return mirrored_pose(pose, attributes.step_length)


def _rotation_x(angle: float) -> np.ndarray:
    """The rotation by `angle` (rad) about +x."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rotation_z(angle: float) -> np.ndarray:
    """The rotation by `angle` (rad) about +z (+x towards +y)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


#: The joints that turn with the torso (:func:`torso_angles`): the root (whose rotation carries
#: the torso, vl5, about it; the sacroiliac turns the pelvis back) and the torso's own joints.
TORSO_JOINTS = ("HumanoidRoot", "vl5", "skullbase", "head_top")


def global_rotations(pose: Pose) -> np.ndarray:
    """Each LOA1 joint's rotation in the world for the pose: shape (21, 3, 3).

    ``Rx(-angle)`` of the segment the joint turns (:data:`SEGMENT_JOINTS`), the hip and the knee
    first tilted by their leg's tilt about the forward axis (``Rz(tilt) Rx(-angle)``); the torso
    (:data:`TORSO_JOINTS`, the root among them) pitched forward, then rolled to the left
    (``Rz(-roll) Rx(pitch)``), so the torso turns about the root; the identity for the sacroiliac
    (the pelvis does not turn) and, in the paper's walk, for the torso. The arms swing in the
    world's sagittal planes (their shoulders move with the torso).

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> pf = PhaseFrames(26, 13, 26)
    >>> pose = frame_pose(0, default_attributes(), pf, LimbLengths.default())
    >>> bool(np.allclose(global_rotations(pose)[LOA1_JOINTS.index("vl5")], np.eye(3)))
    True
    """
    rotations = np.broadcast_to(np.eye(3), (len(LOA1_JOINTS), 3, 3)).copy()
    for segment, joints in SEGMENT_JOINTS.items():
        for side, angle, tilt in zip("lr", getattr(pose, segment), pose.leg_tilt):
            rotation = _rotation_x(-angle)
            if segment in ("thigh", "shank"):
                rotation = _rotation_z(tilt) @ rotation
            for joint in joints:
                rotations[LOA1_JOINTS.index(side + joint[1:])] = rotation
    pitch, roll = pose.torso
    for joint in TORSO_JOINTS:
        rotations[LOA1_JOINTS.index(joint)] = _rotation_z(-roll) @ _rotation_x(pitch)
    return rotations


def joint_rotations(pose: Pose) -> np.ndarray:
    """Each LOA1 joint's rotation relative to its parent for the pose: shape (21, 3, 3).

    ``R_local[j] = R_global[parent]^T R_global[j]`` (:func:`global_rotations`), the inverse of
    :func:`walkfit.walk.forward_kinematics`'s composition.

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> pf = PhaseFrames(26, 13, 26)
    >>> pose = frame_pose(0, default_attributes(), pf, LimbLengths.default())
    >>> joint_rotations(pose).shape
    (21, 3, 3)
    """
    rotations = global_rotations(pose)
    local = rotations.copy()
    for joint, parent in enumerate(LOA1_PARENTS[1:], start=1):
        local[joint] = rotations[parent].T @ rotations[joint]
    return local


def pose_positions(pose: Pose, limbs: LimbLengths) -> np.ndarray:
    """The 21 LOA1 joint positions of a pose (m): forward kinematics of :func:`joint_rotations`.

    On :func:`walkfit.walk.loa1_skeleton` of the limb lengths, the root at
    ``(root_x, root y, root z)``.

    Returns
    -------
    ndarray, shape (21, 3)

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> pf, limbs = PhaseFrames(26, 13, 26), LimbLengths.default()
    >>> pos = pose_positions(frame_pose(0, default_attributes(), pf, limbs), limbs)
    >>> round(float(pos[LOA1_JOINTS.index("r_ankle"), 1]), 6)
    0.08
    """
    root = np.array([pose.root_x, pose.root[1], pose.root[0]])
    positions, _ = forward_kinematics(loa1_skeleton(limbs), joint_rotations(pose), root)
    return positions


# ----------------------------------------------------------------------------------------------
# The whole cycle
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class ModelCycle(FrameCount):
    """Every frame of a gait cycle from the reference model.

    Attributes
    ----------
    positions : ndarray, shape (F, 21, 3)
        Joint positions (m), ``F = 2 (n1 + n2 + n3)``.
    local_rotations : ndarray, shape (F, 21, 3, 3)
    clamped : ndarray of bool, shape (F,)
        Frames where a leg's reach was clamped.
    key_frames_clamped : bool
        Whether a reach is clamped at one of the key frames K1, K2, K3.
    """

    positions: np.ndarray
    local_rotations: np.ndarray
    clamped: np.ndarray
    key_frames_clamped: bool


def key_frames_clamped(attributes: WalkAttributes, phase_frames, limbs: LimbLengths,
                       extensions: Extensions = NEUTRAL) -> bool:
    """Whether a reach is clamped at K1, K2 or K3 (of the left step; the right step mirrors it).

    ``WALK_GENERATOR.md``, "Unreachable attributes": a sampled evaluation's flag covers these
    frames whatever frames were sampled (the swing ankle at the peak, the front foot at heel
    strike, the rear foot at lift-off are the usual causes).

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> key_frames_clamped(default_attributes(), PhaseFrames(26, 13, 26), LimbLengths.default())
    False
    """
    n1, n2, _ = phase_frames
    return any(any(frame_pose(k, attributes, phase_frames, limbs, extensions).clamped)
               for k in (0, n1, n1 + n2))


def walk_cycle(attributes: WalkAttributes, phase_frames, limbs: LimbLengths,
               extensions: Extensions = NEUTRAL) -> ModelCycle:
    """All frames of one gait cycle, each posed by :func:`frame_pose` and :func:`pose_positions`.

    Parameters
    ----------
    attributes : WalkAttributes
    phase_frames : PhaseFrames
    limbs : LimbLengths
    extensions : Extensions, optional
        Default: the paper's walk.

    Returns
    -------
    ModelCycle

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> cycle = walk_cycle(default_attributes(), PhaseFrames(4, 2, 4), LimbLengths.default())
    >>> cycle.positions.shape, bool(cycle.clamped.any())
    ((20, 21, 3), False)
    """
    check_instance(attributes, "attributes", WalkAttributes)
    check_instance(phase_frames, "phase_frames", PhaseFrames)
    check_instance(limbs, "limbs", LimbLengths)
    check_instance(extensions, "extensions", Extensions)
    poses = [frame_pose(f, attributes, phase_frames, limbs, extensions)
             for f in range(phase_frames.cycle_frames)]
    return ModelCycle(positions=np.stack([pose_positions(p, limbs) for p in poses]),
                      local_rotations=np.stack([joint_rotations(p) for p in poses]),
                      clamped=np.array([any(p.clamped) for p in poses]),
                      key_frames_clamped=key_frames_clamped(attributes, phase_frames, limbs, extensions))
