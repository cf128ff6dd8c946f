"""The walk of :mod:`walkfit.walk._walk_model`, computed fast: batched, closed form, few numpy calls.

Private: :mod:`walkfit.walk._generator` is the public interface. The rules and constants are
:mod:`walkfit.walk._walk_model`'s (``tests/test_walk_model.py`` checks that both give the same joints
within 1e-9 m); what this module adds is how they are computed quickly. The notes in
``docs/WALK_GENERATOR.md`` ("Implementation notes") explain each device:

* every frame in closed form from its phase and normalised time, precomputed per
  ``(phase frames, frames, joints)`` request (:class:`FrameTable`, cached);
* the batch axis last in every temporary; per-vector constants (:class:`VectorConstants`)
  computed once for a whole batch, then the batch evaluated in chunks of :data:`BATCH_CHUNK`;
* **a row has the same bits whatever the batch it is in**, one vector included: one vector's
  per-vector constants are Python floats (:class:`ScalarMath`) computed in the batch's order with
  the batch's bits;
* the swing curves' Horner coefficients as one affine map of the vector; cosines and sines from
  the tangent of the half angle (:func:`cos_sin`); positions as one matrix product of a planar
  forward kinematics (:data:`ROW_SEGMENTS`); no leg angles when no knee is asked for.

Shapes: ``B`` vectors, ``K`` requested frames, ``R`` forward-kinematics rows, ``Jsel`` requested
joints. Every pose is computed in the left step's coordinates; the right step's frames read the
mirrored joints.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, fields

import numpy as np

from walkfit.errors import InputError, InputTypeError
from walkfit.walk._attributes import VECTOR_NAMES, PhaseFrames
from walkfit.walk._skeleton import LOA1_JOINTS, LOA1_MIRROR, LimbLengths, Skeleton, loa1_skeleton
from walkfit.walk._walk_model import (
    ARM_CENTRE_DEG,
    EASE_LIMITS,
    ELBOW_GAIN,
    ELBOW_REST_DEG,
    KEY_REACH,
    REACH_MARGIN,
    Extensions,
)

#: Batches are evaluated in chunks of this many vectors (the temporaries then stay in cache).
BATCH_CHUNK = 128

_DEG = np.pi / 180.0
N_JOINTS = len(LOA1_JOINTS)
N_PAPER = len(VECTOR_NAMES)        # the paper's attributes; an extended vector has N_EXTENDED
N_EXTENDED = N_PAPER + len(fields(Extensions))
_MIRROR = np.array(LOA1_MIRROR, dtype=np.intp)
_ARM_JOINTS = frozenset(range(15, 21))   # l_shoulder .. r_wrist

# ----------------------------------------------------------------------------------------------
# Planar forward kinematics of the 10 limb segments
# ----------------------------------------------------------------------------------------------
# Segments: 0-1 thigh l, r; 2-3 shank l, r; 4-5 half foot l, r; 6-7 upper arm l, r; 8-9 forearm.
# Each has an angle a (walk_model's segment angle; the joint's global rotation is Rx(-a)) and a
# rest vector (oz, oy); its world (z, y) vector is (oz cos a - oy sin a, oy cos a + oz sin a).
# Every output row is a base (root z; hip height) plus a constant height plus a sum of segment
# vectors (ROW_SEGMENTS), 18 rows:
#   0 root, 1 hips, 2 vl5, 3 skullbase, 4 head top, 5 shoulders, 6-7 knee l, r, 8-9 ankle,
#   10-11 midtarsal, 12-13 toe, 14-15 elbow, 16-17 wrist.
#: The forward-kinematics row of each LOA1 joint.
JOINT_ROW = np.array([0, 0, 1, 6, 8, 10, 12, 1, 7, 9, 11, 13, 2, 3, 4, 5, 14, 16, 5, 15, 17],
                     dtype=np.intp)
#: (18 rows, 10 segments): how many times each segment's vector adds up to each row.
ROW_SEGMENTS = np.zeros((18, 10))
for _side in (0, 1):
    ROW_SEGMENTS[6 + _side, [0 + _side]] = 1                       # knee = thigh
    ROW_SEGMENTS[8 + _side, [0 + _side, 2 + _side]] = 1            # ankle = thigh + shank
    ROW_SEGMENTS[10 + _side, [0 + _side, 2 + _side, 4 + _side]] = 1
    ROW_SEGMENTS[12 + _side, [0 + _side, 2 + _side]] = 1
    ROW_SEGMENTS[12 + _side, 4 + _side] = 2                       # toe = two half feet
    ROW_SEGMENTS[14 + _side, 6 + _side] = 1                       # elbow = upper arm
    ROW_SEGMENTS[16 + _side, [6 + _side, 8 + _side]] = 1          # wrist = upper arm + forearm
ROW_SEGMENTS.flags.writeable = False
_KNEE_ROWS = (6, 7)
_PLANT_Z = np.array([1.0, 0.0])[:, None, None]    # planted ankles: the left at z = S, the right at 0


# The records of one call (KeyFramePoses, VectorConstants, Poses) are slotted dataclasses, not
# frozen ones or named tuples: several are made per call, and these are the quickest to make and
# to read (they are not changed after they are made).


def _read_only(record):
    for value in vars(record).values():
        if isinstance(value, np.ndarray):
            value.flags.writeable = False
    return record


# ----------------------------------------------------------------------------------------------
# Per skeleton
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class BodyGeometry:
    """What the kernel needs from the limb lengths (sagittal projections: see LimbLengths)."""

    limbs: LimbLengths
    skeleton: Skeleton          # loa1_skeleton(limbs), the skeleton the walk is posed on
    stance_reach: float         # r = KEY_REACH * sagittal leg length
    reach_min: float            # the IK's clamp limits (walk_model.reach_limits)
    reach_max: float
    ankle_height: float
    foot: float
    toe_to_ankle: float         # rho: the ankle's distance from the toe base
    flat_ankle_angle: float     # angle (from +z, in the (z, y) plane) of the flat ankle seen from the toe
    roll_offset: float          # rho^2 - r^2, for the roll's law of cosines
    ik_scale: np.ndarray        # (2, 1, 1, 1) law of cosines: cos = D scale + offset / D,
    ik_offset: np.ndarray       # for the [hip, ankle] angle of the leg triangle
    segment_rest: np.ndarray    # (10, 2 (y, z), 2 (cos, sin)) rest vector of every segment as a matrix
    row_heights: np.ndarray     # (2, 18, 1) constant [height above the hips, 0] of every output row
    rest_x: np.ndarray          # (21,) lateral offset of every joint
    fk_memo: dict               # (rows, relative, knees) -> fk_rows_for's result (filled on use)
    curve_map: np.ndarray       # (16, 17) affine map [vector, lift z, lift y, 1] -> Horner coefficients
    torso_rest: np.ndarray      # (5, 2) (x, y) rest offset from the root of each torso slot's joint


@functools.lru_cache(maxsize=64)
def body_geometry(limbs: LimbLengths) -> BodyGeometry:
    """The :class:`BodyGeometry` of some limb lengths (cached)."""
    leg = limbs.sagittal_leg_length
    thigh, shank = limbs.sagittal_thigh, limbs.sagittal_shank
    ah, foot = limbs.ankle_height, limbs.foot
    r = KEY_REACH * leg
    skeleton = loa1_skeleton(limbs)
    return _read_only(BodyGeometry(
        limbs=limbs, skeleton=skeleton, stance_reach=r, reach_min=abs(thigh - shank) + REACH_MARGIN * leg,
        reach_max=leg - REACH_MARGIN * leg, ankle_height=ah, foot=foot,
        toe_to_ankle=float(np.hypot(ah, foot)), flat_ankle_angle=float(np.arctan2(ah, -foot)),
        roll_offset=float(ah * ah + foot * foot - r * r),
        ik_scale=np.array([1 / (2 * thigh), 1 / (2 * shank)])[:, None, None, None],
        ik_offset=np.array([(thigh * thigh - shank * shank) / (2 * thigh),
                            (shank * shank - thigh * thigh) / (2 * shank)])[:, None, None, None],
        segment_rest=_segment_rest(limbs), row_heights=_row_heights(limbs), fk_memo={},
        rest_x=skeleton.rest_positions()[:, 0].copy(), curve_map=_curve_map(ah),
        torso_rest=(skeleton.rest_positions() - skeleton.rest_positions()[0])[list(_TORSO_SLOT_JOINT), :2],
    ))


def _segment_rest(limbs: LimbLengths) -> np.ndarray:
    """(10, 2 (y, z), 2 (cos, sin)): each segment's world (y, z) = this @ (cos a, sin a)."""
    half_foot, ah = limbs.foot / 2, limbs.ankle_height / 2
    thigh, shank = limbs.sagittal_thigh, limbs.sagittal_shank
    upper, fore = limbs.sagittal_upper_arm, limbs.sagittal_forearm
    oz = np.array([0, 0, 0, 0, half_foot, half_foot, 0, 0, 0, 0])
    oy = -np.array([thigh, thigh, shank, shank, ah, ah, upper, upper, fore, fore])
    return np.stack([np.stack([oy, oz], -1), np.stack([oz, -oy], -1)], 1)


def _row_heights(limbs: LimbLengths) -> np.ndarray:
    """(2, 18, 1): each output row's constant height above the hips (and 0 in z)."""
    pelvis, spine = limbs.pelvis_drop, limbs.spine
    shoulder = pelvis + spine - limbs.shoulder_drop
    heights = np.zeros(18)
    heights[:6] = [pelvis, 0.0, pelvis + spine, pelvis + spine + limbs.neck,
                   pelvis + spine + limbs.neck + limbs.head, shoulder]
    heights[14:] = shoulder
    return np.stack([heights, np.zeros(18)])[:, :, None]


def swing_control_points(vectors, lift, ankle_height):
    """Control points of [curve 2 (left leg, phase 1), curve 1 (right leg, phase 3)] of the left step.

    vectors (B, 14), lift (B, 2) -> (B, 4 points, 2 (z, y), 2 curves): walk_model's
    swing_control_points over the stance ankle at z = 0 (curve 2) and at z = S (curve 1).
    """
    step_length, step_height = vectors[:, 0], vectors[:, 1]
    zero = np.zeros_like(step_length)
    peak_back = np.stack([zero, ankle_height + step_height], -1)    # peak of curve 2
    land = np.stack([step_length, zero + ankle_height], -1)
    peak_front = np.stack([step_length, ankle_height + step_height], -1)   # peak of curve 1
    land_cp, lift_cp, peak1_cp, peak2_cp = (vectors[:, 6:8], vectors[:, 8:10], vectors[:, 10:12],
                                            vectors[:, 12:14])
    curve2 = np.stack([peak_back, peak_back + peak2_cp, land + land_cp, land], 1)
    curve1 = np.stack([lift, lift + lift_cp, peak_front + peak1_cp, peak_front], 1)
    return np.stack([curve2, curve1], -1)


# Bernstein -> power basis: coefficient k = sum_j _POWER[k, j] P_j
_POWER = np.array([[1, 0, 0, 0], [-3, 3, 0, 0], [3, -6, 3, 0], [-1, 3, -3, 1]], dtype=float)


def _curve_map(ankle_height):
    """The swing curves' Horner coefficients are affine in (vector, lift point): the (16, 17) map."""
    def coefficients(vectors, lift):
        points = swing_control_points(vectors, lift, ankle_height)     # (B, 4, 2, 2)
        return np.einsum("kj,bjdc->bkdc", _POWER, points).reshape(len(vectors), 16)

    constant = coefficients(np.zeros((1, 14)), np.zeros((1, 2)))[0]
    per_component = coefficients(np.eye(14), np.zeros((14, 2))) - constant
    per_lift = coefficients(np.zeros((2, 14)), np.eye(2)) - constant
    return np.concatenate([per_component.T, per_lift.T, constant[:, None]], axis=1)


# ----------------------------------------------------------------------------------------------
# Per request: the frame table
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class FrameTable:
    """Per-frame constants for a (phase frames, frames, joints) request.

    Shapes: (K, 1) per frame, (2, K, 1) per leg/arm and frame, so that the batch axis is last.
    """

    n_frames: int                   # K
    in_right_step: np.ndarray       # (K, 1) 1.0 where the output frame belongs to the right step
    pendulum_weights: np.ndarray    # (K, 2): pendulum angle = this @ [aF, aB] in single support
    in_phase3: np.ndarray           # (K, 1) 1.0 in phase 3
    has_double_support: bool        # any frame in phase 2
    double_support_index: np.ndarray  # indices of the phase-2 frames
    hermite_basis: np.ndarray       # (4, n2, 1) h00, h10, h01, h11 at the phase-2 frames
    hermite_rows: tuple             # the same as Python floats, (h00, h10, h01, h11) per phase-2 frame
    ease_odds: np.ndarray           # (2, K, 1) (1 - t) / t (inf at t = 0) of [phase time, arm time]
    arm_sign: np.ndarray            # (2, K, 1) [+1, -1] while the left arm swings forward, [-1, +1] back
    leg_swings: np.ndarray          # (2, K, 1) bool where the [left, right] leg swings
    swing_pitch_sign: np.ndarray    # (2, K, 1) -1.0 where the foot pitch follows the swing (right, phase 3)
    phase2_per_phase1: float        # n2 / n1
    phase2_per_phase3: float        # n2 / n3
    rows: np.ndarray                # (R,) the ROW_SEGMENTS rows the output joints need, sorted
    output_index: np.ndarray        # (K * Jsel,) flat (row in `rows`, frame) index of each output
                                    # frame and joint, in (frame, joint) order (mirrored on the right step)
    source_joint: np.ndarray        # (K, Jsel) LOA1 joint whose left-step pose gives each output joint
    joints: np.ndarray              # (Jsel,)
    needs_arms: bool                # any arm joint requested
    needs_knees: bool               # any knee row needed (else no leg angles: hip_ankle_lines)
    extension_frames: ExtensionFrames   # what the extensions' rules need of the frames


@functools.lru_cache(maxsize=256)
def frame_table(phase_frames: PhaseFrames, frames: tuple | None, joints: tuple | None) -> FrameTable:
    """The :class:`FrameTable` of checked frame and joint indices (None: all), cached."""
    n1, n2, n3 = phase_frames
    N = phase_frames.step_frames
    out_frames = (np.arange(phase_frames.cycle_frames) if frames is None
                  else np.array(frames, dtype=np.intp))
    K = len(out_frames)
    g = out_frames % N                                     # the frame in the left step
    p1, p2 = g < n1, (g >= n1) & (g < n1 + n2)
    p3 = ~(p1 | p2)
    t = np.where(p1, g / n1, np.where(p2, (g - n1) / n2, (g - n1 - n2) / n3))
    times = np.stack([t, ((g - n1) % N) / N])[:, :, None]            # [phase time, arm time]
    hermite = np.stack([2 * t ** 3 - 3 * t ** 2 + 1, t ** 3 - 2 * t ** 2 + t, -2 * t ** 3 + 3 * t ** 2,
                        t ** 3 - t ** 2], -1)
    sign = np.where(g >= n1, 1.0, -1.0)
    right = (out_frames >= N).astype(float)
    return _read_only(FrameTable(
        n_frames=K, in_right_step=right[:, None], in_phase3=p3.astype(float)[:, None],
        pendulum_weights=np.stack([np.where(p1, t, 0.0), -np.where(p3, 1.0 - t, 0.0)], -1),
        has_double_support=bool(p2.any()), double_support_index=np.flatnonzero(p2),
        hermite_basis=hermite[p2].T[:, :, None].copy(),
        hermite_rows=tuple(map(tuple, hermite[p2].tolist())),
        ease_odds=np.divide(1.0 - times, times, out=np.full_like(times, np.inf), where=times > 0),
        arm_sign=np.stack([sign, -sign])[:, :, None], leg_swings=np.stack([p1, p3])[:, :, None],
        swing_pitch_sign=-np.stack([np.zeros(K), p3.astype(float)])[:, :, None],
        phase2_per_phase1=n2 / n1, phase2_per_phase3=n2 / n3,
        extension_frames=_extension_frames(phase_frames, out_frames, t, p1, p3, times[1], sign, joints),
        **_output_selection(right, K, joints),
    ))


def _output_selection(right, K, joints) -> dict:
    """The FrameTable fields that pick the requested joints (mirrored on the right step)."""
    selected = np.arange(N_JOINTS) if joints is None else np.array(joints, dtype=np.intp)
    source = np.where(right[:, None] > 0, _MIRROR[selected][None, :], selected[None, :])
    rows = np.unique(JOINT_ROW[source])
    row_position = np.zeros(len(ROW_SEGMENTS), dtype=np.intp)
    row_position[rows] = np.arange(len(rows))
    return dict(rows=rows, output_index=(row_position[JOINT_ROW[source]] * K
                                         + np.arange(K)[:, None]).ravel(),
                source_joint=source, joints=selected,
                needs_arms=bool(set(source.ravel().tolist()) & _ARM_JOINTS),
                needs_knees=bool(np.isin(rows, _KNEE_ROWS).any()))


def _index_tuple(name, values, size, names=None):
    """Checked indices (joint names allowed when `names` is given) as a tuple, or None."""
    if values is None:
        return None
    arr = np.asarray(values)
    if names is not None and arr.dtype.kind in "US":
        lookup = {n: i for i, n in enumerate(names)}
        bad = [v for v in arr.ravel().tolist() if v not in lookup]
        if bad:
            raise InputError(f"{name}: no joint named {bad[0]!r}; joints are {names}")
        arr = np.array([lookup[v] for v in arr.ravel().tolist()], dtype=np.intp)
    expected = f"a 1-D sequence of integer indices in [0, {size - 1}]"
    if arr.size and arr.dtype.kind not in "iu":
        raise InputTypeError(f"{name} must be {expected}, got {values!r}")
    if arr.ndim != 1:
        raise InputError(f"{name} must be {expected}, got shape {arr.shape}")
    if arr.size and (arr.min() < 0 or arr.max() >= size):
        bad = arr[(arr < 0) | (arr >= size)][0]
        raise InputError(f"{name}: index {int(bad)} is outside [0, {size - 1}]")
    return tuple(arr.tolist())


_UNHASHABLE = object()


def _request_key(values):
    """A cheap hashable key for a frames/joints request (validated when the table is built)."""
    if values is None:
        return None
    if isinstance(values, np.ndarray):
        if values.ndim == 1 and values.dtype.kind in "iu":
            return ("array", values.dtype.str, values.tobytes())
        return _UNHASHABLE
    try:
        key = ("seq", tuple(values))
        hash(key)
    except TypeError:
        return _UNHASHABLE
    return key


def _from_key(key):
    if key is None:
        return None
    if key[0] == "array":
        return np.frombuffer(key[2], dtype=key[1])
    return list(key[1])


@functools.lru_cache(maxsize=256)
def _table_for_keys(phase_frames: PhaseFrames, frames_key, joints_key) -> FrameTable:
    return frame_table(phase_frames, _index_tuple("frames", _from_key(frames_key), phase_frames.cycle_frames),
                       _index_tuple("joints", _from_key(joints_key), N_JOINTS, LOA1_JOINTS))


def request_table(phase_frames: PhaseFrames, frames, joints) -> FrameTable:
    """The frame table of a request of frames and joints (indices, or joint names), checked."""
    frames_key, joints_key = _request_key(frames), _request_key(joints)
    if frames_key is not _UNHASHABLE and joints_key is not _UNHASHABLE:
        return _table_for_keys(phase_frames, frames_key, joints_key)
    return frame_table(phase_frames, _index_tuple("frames", frames, phase_frames.cycle_frames),
                       _index_tuple("joints", joints, N_JOINTS, LOA1_JOINTS))


# ----------------------------------------------------------------------------------------------
# Per vector: the key-frame constants, computed once for a whole batch
# ----------------------------------------------------------------------------------------------

class ScalarMath:
    """The few numpy functions the per-vector part uses, on Python floats (one vector is faster so).

    Every result has the bits of the numpy function on an array element, so that one vector gives
    the same bits as a row of a batch: ``math.sin``, ``cos`` and ``sqrt`` agree with numpy's float64
    loops (the same C library, or correctly rounded), but numpy's ``arctan2``, ``arccos`` and
    ``hypot`` are its own (SIMD) code and differ from ``math`` in the last bit, so they call numpy
    (on one value its result equals that of any array element: tests/test_generator.py checks).
    """

    sin = staticmethod(math.sin)
    cos = staticmethod(math.cos)
    sqrt = staticmethod(math.sqrt)

    @staticmethod
    def arctan2(y, x):
        return float(np.arctan2(y, x))

    @staticmethod
    def arccos(x):
        return float(np.arccos(x))

    @staticmethod
    def hypot(a, b):
        return float(np.hypot(a, b))

    @staticmethod
    def maximum(a, b):
        return a if a >= b else b

    @staticmethod
    def minimum(a, b):
        return a if a <= b else b

    @staticmethod
    def where(cond, a, b):
        return a if cond else b


def foot_roll(hip_z, hip_y, body: BodyGeometry, xp):
    """walk_model.rear_foot_roll for the right foot (toe base at z = f), the hip seen from the toe.

    ``xp`` is numpy (arrays) or :class:`ScalarMath` (floats). Returns the foot's pitch (heel up)
    and the ankle's z and y, as ``pitch, ankle_z, ankle_y = foot_roll(...)``.
    """
    D = xp.hypot(hip_z, hip_y)
    cos_at_toe = (D * D + body.roll_offset) / ((2.0 * body.toe_to_ankle) * xp.maximum(D, 1e-12))
    at_toe = xp.arccos(xp.minimum(xp.maximum(cos_at_toe, -1.0), 1.0))
    pitch = xp.maximum(body.flat_ankle_angle - xp.arctan2(hip_y, hip_z) - at_toe, 0.0)
    direction = body.flat_ankle_angle - pitch
    return pitch, body.foot + body.toe_to_ankle * xp.cos(direction), body.toe_to_ankle * xp.sin(direction)


@dataclass(slots=True)
class KeyFramePoses:
    """Per-vector constants from the key-frame poses of the left step (floats or (B,) arrays).

    The double-support hip's Hermite curves (end points at K2 and K3 and tangents, of z and of
    the height), the rear foot at lift-off (K3), and whether a reach at a key frame is out of the
    IK's limits.
    """

    z_k2: object
    z_tangent_k2: object
    z_k3: object
    z_tangent_k3: object
    y_k2: object
    y_tangent_k2: object
    y_k3: object
    y_tangent_k3: object
    lift_pitch: object
    lift_z: object
    lift_y: object
    reach_fails: object
    reach_excess: object          # metres by which the key-frame reaches miss the IK's limits (0: none)


def key_frame_poses(S, H, aF, aB, body: BodyGeometry, table: FrameTable, xp,
                    extension: KeyFrameExtension | None = None) -> KeyFramePoses:
    """Key-frame hips, Hermite tangents, lift-off and key-frame reaches of the left step.

    S, H, aF, aB (m, rad): floats with :class:`ScalarMath`, (B,) arrays with numpy; ``extension``
    the crossing lead and the sway at the key frames of an extended walk (None: the paper's).
    """
    r, ah = body.stance_reach, body.ankle_height
    sF, cF, sB, cB = xp.sin(aF), xp.cos(aF), xp.sin(aB), xp.cos(aB)
    z2, z3, y2, y3 = r * sF, S - r * sB, r * cF, r * cB      # hip at K2 and K3, above ankle height
    # the pendulum angle's rates: aF and aB, or aF - c and aB + c with a crossing lead c
    rate2, rate3 = (aF, aB) if extension is None else (aF - extension.lead, aB + extension.lead)
    mz0 = xp.maximum(r * cF * rate2 * table.phase2_per_phase1, 0.0)   # hip velocity at K2, K3 (phase-2 time)
    mz1 = xp.maximum(r * cB * rate3 * table.phase2_per_phase3, 0.0)
    my0 = -r * sF * rate2 * table.phase2_per_phase1
    my1 = r * sB * rate3 * table.phase2_per_phase3
    dz = z3 - z2
    norm = xp.sqrt(mz0 * mz0 + mz1 * mz1)                     # Fritsch-Carlson: monotone when dz > 0
    scale = xp.where(dz > 0, xp.minimum(1.0, 3.0 * dz / xp.maximum(norm, 1e-300)), 0.0)
    pitch, lift_z, lift_y = foot_roll(z3 - body.foot, y3 + ah, body, xp)   # rear foot at K3: lift-off
    if extension is None:
        # reach at the key frames: K1 swing ankle at the peak; K2 front foot; K3 rear foot at lift-off
        d1 = xp.maximum(r - H, H - r)
        d2 = xp.hypot(S - z2, y2)
        d3 = xp.hypot(z3 - lift_z, y3 + ah - lift_y)
        fails = ((d1 < body.reach_min) | (d1 > body.reach_max) | (d2 > body.reach_max)
                 | (d2 < body.reach_min) | (d3 > body.reach_max) | (d3 < body.reach_min))
        excess = (_outside_reach(d1, body, xp) + _outside_reach(d2, body, xp)) + _outside_reach(d3, body, xp)
    else:
        fails, excess = extended_key_reach(S, H, z2, z3, y2, y3, lift_z, lift_y, extension, body, xp)
    return KeyFramePoses(z2, mz0 * scale, z3, mz1 * scale, y2 + ah, my0, y3 + ah, my1, pitch, lift_z,
                         lift_y, fails, excess)


def _outside_reach(distance, body: BodyGeometry, xp):
    """How far (m) a hip-ankle distance lies outside the IK's limits [reach_min, reach_max]; 0 inside."""
    return xp.maximum(distance - body.reach_max, 0.0) + xp.maximum(body.reach_min - distance, 0.0)


#: Rows of the double-support array (5, n2, B) of :func:`double_support`: the root's z, the hip's
#: height, the rear (right) ankle's z and height, and the rear foot's segment angle (minus its pitch).
DS_ROOT_Z, DS_HIP_Y, DS_REAR_ANKLE_Z, DS_REAR_ANKLE_Y, DS_FOOT_ANGLE = range(5)


_FLOAT_ROLLS = 4   # one vector's phase-2 frames computed with floats, at most (see double_support)


def double_support(key: KeyFramePoses, body: BodyGeometry, table: FrameTable) -> np.ndarray | None:
    """The hip's Hermite path and the rear-foot roll at the requested phase-2 frames, per vector.

    -> (5, n2, B), rows DS_ROOT_Z ... DS_FOOT_ANGLE; None without phase-2 frames. One vector's
    Hermite sums and rolls are Python floats, in the batch's order (the same bits), for a few
    frames; for more (a full cycle has 2 n2), numpy calls on (n2, 1) arrays are faster.
    """
    if not table.has_double_support:
        return None
    z2, mz0, z3, mz1 = key.z_k2, key.z_tangent_k2, key.z_k3, key.z_tangent_k3
    y2, my0, y3, my1 = key.y_k2, key.y_tangent_k2, key.y_k3, key.y_tangent_k3
    if isinstance(z2, float) and len(table.hermite_rows) <= _FLOAT_ROLLS:
        rows = []
        for h0, h1, h2, h3 in table.hermite_rows:
            root_z = h0 * z2 + h1 * mz0 + h2 * z3 + h3 * mz1
            hip_y = h0 * y2 + h1 * my0 + h2 * y3 + h3 * my1
            pitch, ankle_z, ankle_y = foot_roll(root_z - body.foot, hip_y, body, ScalarMath)
            rows.append((root_z, hip_y, ankle_z, ankle_y, -pitch))
        return np.array(rows).T[:, :, None]                    # (5, n2, 1)
    h0, h1, h2, h3 = table.hermite_basis
    root_z = h0 * z2 + h1 * mz0 + h2 * z3 + h3 * mz1          # (n2, B)
    hip_y = h0 * y2 + h1 * my0 + h2 * y3 + h3 * my1
    pitch, ankle_z, ankle_y = foot_roll(root_z - body.foot, hip_y, body, np)
    return np.stack([root_z, hip_y, ankle_z, ankle_y, np.negative(pitch, out=pitch)])


@dataclass(slots=True)
class VectorConstants:
    """The per-vector constants of a batch, computed once for all its chunks.

    Python floats (and (1,)-shaped arrays) for one vector, (B,)-shaped arrays for a batch.
    """

    step_length: object           # S, m
    arm_angle: object             # A, rad
    leg_angles: np.ndarray        # (2, B) [forward, backward] angle, rad
    ease_exponent: np.ndarray     # (B,) clipped to EASE_LIMITS
    double_support: np.ndarray | None   # (5, n2, B): double_support's rows DS_ROOT_Z ...
    lift_pitch: object            # the rear foot's pitch at K3 (rad)
    curve_input: np.ndarray       # (17, B) [vector, lift z, lift y, 1]: the input of curve_map
                                  # (for one vector (17, 2), its column twice: swing_coefficients)
    key_reach_fails: object       # (B,) bool
    key_reach_excess: object      # (B,) m: KeyFramePoses.reach_excess
    extensions: np.ndarray | None = None   # (E, B) the extension values of an extended walk

    def columns(self, b0, b1) -> VectorConstants:
        """Columns b0:b1 of a batch's constants (B > 1)."""
        dbl, ext = self.double_support, self.extensions
        return VectorConstants(self.step_length[b0:b1], self.arm_angle[b0:b1],
                               self.leg_angles[:, b0:b1], self.ease_exponent[b0:b1],
                               None if dbl is None else dbl[:, :, b0:b1], self.lift_pitch[b0:b1],
                               self.curve_input[:, b0:b1], self.key_reach_fails[b0:b1],
                               self.key_reach_excess[b0:b1], None if ext is None else ext[:, b0:b1])


def vector_constants(V, body: BodyGeometry, table: FrameTable) -> VectorConstants:
    """The :class:`VectorConstants` of vectors V (B, 14), or (B, 14 + E) with the extensions."""
    if V.shape[0] == 1:
        return _one_vector_constants(V, body, table)
    VT = np.ascontiguousarray(V.T)            # (14, B) or (14 + E, B)
    extensions = None
    if VT.shape[0] > N_PAPER:
        VT, extensions = VT[:N_PAPER], VT[N_PAPER:]
    leg_angles = VT[3:5] * _DEG               # (2, B)
    ease_exponent = np.minimum(np.maximum(VT[5], EASE_LIMITS[0]), EASE_LIMITS[1])
    key = key_frame_poses(VT[0], VT[1], leg_angles[0], leg_angles[1], body, table, np,
                          None if extensions is None else key_frame_extension(extensions, table, np))
    curve_input = np.concatenate([VT, key.lift_z[None], key.lift_y[None], np.ones((1, V.shape[0]))])
    return VectorConstants(VT[0], VT[2] * _DEG, leg_angles, ease_exponent, double_support(key, body, table),
                           key.lift_pitch, curve_input, key.reach_fails, key.reach_excess, extensions)


def _one_vector_constants(V, body: BodyGeometry, table: FrameTable) -> VectorConstants:
    """One vector: the batch arithmetic with B = 1, its constants computed with Python floats.

    In the same order and with the same bits as the batch's arrays (much faster than numpy calls
    on one-element arrays), so a row's output does not depend on the batch it is in
    (tests/test_generator.py checks).
    """
    values = V[0].tolist()
    extensions = None
    if len(values) > N_PAPER:
        values, extensions = values[:N_PAPER], V[0, N_PAPER:, None].copy()
    S, H, A, aF, aB, e = values[:6]
    A, aF, aB = A * _DEG, aF * _DEG, aB * _DEG
    e = np.array([min(max(e, EASE_LIMITS[0]), EASE_LIMITS[1])])   # an array, as in a batch
    extension = None if extensions is None else key_frame_extension(extensions[:, 0], table, ScalarMath)
    key = key_frame_poses(S, H, aF, aB, body, table, ScalarMath, extension)
    # the input column twice (see swing_coefficients), as np.concatenate([column, column], 1) lays it out
    curve_input = np.array(values + [key.lift_z, key.lift_y, 1.0]).repeat(2).reshape(17, 2)
    return VectorConstants(S, A, np.array([[aF], [aB]]), e, double_support(key, body, table),
                           key.lift_pitch, curve_input, key.reach_fails, key.reach_excess, extensions)


# ----------------------------------------------------------------------------------------------
# Extensions (walk_model.Extensions, walkfit.walk._extensions): their constants
# ----------------------------------------------------------------------------------------------
# An extended vector is the paper's 14 numbers, then walk_model.Extensions' fields in order. Every
# rule below is exact at its neutral value (a rotation by 0 is the identity to the bit, a lag of 0
# leaves the arms' clock as it is, ...), so an extended vector with every extension neutral gives
# the paper's walk bit for bit (tests/test_extensions.py).

#: Row of each extension value in VectorConstants.extensions.
EXT = {field.name: k for k, field in enumerate(fields(Extensions))}
#: +1, or -1 for the one-sided values (walk_model.Extensions.ONE_SIDED), per extension row.
_ONE_SIDED_SIGN = np.array([-1.0 if f.name in Extensions.ONE_SIDED else 1.0 for f in fields(Extensions)])


@dataclass(slots=True)
class KeyFrameExtension:
    """What the key frames need of an extended walk: the crossing lead (rad) and the root's sway
    (m) at K1, K2 and K3 of the left step (floats for one vector, (B,) arrays for a batch)."""

    lead: object
    sway: tuple


def key_frame_extension(values, table: FrameTable, xp) -> KeyFrameExtension:
    """The :class:`KeyFrameExtension` of extension values (E,) floats or (E, B) arrays."""
    a, b = values[EXT["pelvis_sway_cos"]], values[EXT["pelvis_sway_sin"]]
    sway = tuple(a * cos + b * sin for cos, sin in table.extension_frames.key_waves)
    lead = values[EXT["crossing_lead"]] * _DEG
    return KeyFrameExtension(float(lead) if xp is ScalarMath else lead,
                             tuple(float(x) for x in sway) if xp is ScalarMath else sway)


def plane_depth(down, ankle_offset, sway, xp):
    """walk_model.leg_plane: the ankle's depth below the hip in the leg's tilted plane.

    ``down`` without sway (exactly); with sway ``sqrt(down^2 + (q - sway)^2 - q^2)``, ``q`` the
    ankle's sideways offset from the hip in the leg's plane.
    """
    across = ankle_offset - sway
    depth = xp.sqrt(xp.maximum(down * down + across * across - ankle_offset * ankle_offset, 0.0))
    return xp.where(sway == 0.0, down, depth)


def extended_key_reach(S, H, z2, z3, y2, y3, lift_z, lift_y, extension: KeyFrameExtension,
                       body: BodyGeometry, xp):
    """The key-frame reach checks of an extended walk: each leg at K1, K2 and K3 of the left step.

    As the paper's (K1 swing ankle at the peak, K2 front foot, K3 rear foot at lift-off), with the
    hip at the crossing lead at K1 and each leg's reach measured in its tilted plane
    (:func:`plane_depth`); the stance legs are checked too (the sway can stretch them). -> whether
    a reach fails, and by how much (m) the reaches lie outside the limits (KeyFramePoses's
    ``reach_fails`` and ``reach_excess``; with every extension neutral the paper's, to the bit:
    the stance legs' reach is then the stance reach, inside the limits).
    """
    r, ah = body.stance_reach, body.ankle_height
    left, right = -body.limbs.ankle_inset, body.limbs.ankle_inset
    s1, s2, s3 = extension.sway
    z1, y1 = r * xp.sin(extension.lead), r * xp.cos(extension.lead)   # the hip at K1, above ankle height
    legs = ((-z1, y1 - H, left, s1), (-z1, y1, right, s1),              # K1: swing (left), stance
            (S - z2, y2, left, s2), (-z2, y2, right, s2),               # K2: front, rear
            (z3 - lift_z, y3 + ah - lift_y, right, s3), (S - z3, y3, left, s3))   # K3: rear, front
    fails, excess = False, 0.0
    for forward, down, offset, sway in legs:
        reach = xp.hypot(forward, plane_depth(down, offset, sway, xp))
        fails = fails | (reach < body.reach_min) | (reach > body.reach_max)
        excess = excess + _outside_reach(reach, body, xp)
    return fails, excess


@dataclass(frozen=True)
class ExtensionFrames:
    """Per-frame constants of the extensions' rules, for one request (shapes as FrameTable's)."""

    step_sign: np.ndarray       # (K, 1) +1 in the left step, -1 in the right: the one-sided values' sign
    lead_weights: np.ndarray    # (K, 1) the crossing lead's weight in the pendulum angle
    arm_time: np.ndarray        # (K, 1) the paper's arm clock (walk_model.FramePhase.arm_time)
    arm_forward: np.ndarray     # (K, 1) True where the left arm swings forward (without a lag)
    waves: np.ndarray           # (4, K, 1) cos and sin of pi s, then of 2 pi s, s = g / N
    key_waves: tuple            # (cos, sin) of pi s at K1, K2 and K3 of the left step
    delta_index: np.ndarray     # (K * Jsel,) flat (torso slot, frame) index of each output
                                # (TORSO_SLOT: the part of the upper body that moves it)
    mirror: np.ndarray          # (K * Jsel, 1) -1.0 where the output frame is in the right step


#: Which rigid part of the upper body each LOA1 joint moves with when the torso turns: 0 none
#: (the root, the legs), 1-3 vl5, skullbase, head top, 4 the left shoulder (and its arm), 5 the right.
TORSO_SLOT = np.zeros(N_JOINTS, dtype=np.intp)
TORSO_SLOT[[12, 13, 14]] = [1, 2, 3]
TORSO_SLOT[15:18] = 4
TORSO_SLOT[18:21] = 5
#: The joint whose rest offset from the root each torso slot turns (slots 1-5).
_TORSO_SLOT_JOINT = (12, 13, 14, 15, 18)


def _extension_frames(phase_frames, out_frames, t, p1, p3, arm_time, arm_sign, joints) -> ExtensionFrames:
    """The :class:`ExtensionFrames` of a request (walk_model.FramePhase's clocks)."""
    n1, n2, _ = phase_frames
    N = phase_frames.step_frames
    K = len(out_frames)
    s = (out_frames % N) / N
    right = out_frames >= N
    selected = np.arange(N_JOINTS) if joints is None else np.array(joints, dtype=np.intp)
    source = np.where(right[:, None], _MIRROR[selected][None, :], selected[None, :])
    return _read_only(ExtensionFrames(
        step_sign=np.where(right, -1.0, 1.0)[:, None],
        lead_weights=np.where(p1, 1.0 - t, np.where(p3, t, 0.0))[:, None],
        arm_time=arm_time.copy(), arm_forward=(arm_sign > 0)[:, None],
        waves=np.stack([np.cos(np.pi * s), np.sin(np.pi * s), np.cos(2 * np.pi * s),
                        np.sin(2 * np.pi * s)])[:, :, None],
        key_waves=tuple((math.cos(math.pi * g / N), math.sin(math.pi * g / N)) for g in (0, n1, n1 + n2)),
        delta_index=(TORSO_SLOT[source] * K + np.arange(K)[:, None]).ravel(),
        mirror=np.repeat(np.where(right, -1.0, 1.0), len(selected))[:, None],
    ))


# ----------------------------------------------------------------------------------------------
# Per frame: the poses of a chunk
# ----------------------------------------------------------------------------------------------

def swing_coefficients(constants: VectorConstants, body: BodyGeometry) -> np.ndarray:
    """Horner coefficients of the swing curves, (4, 2 (z, y), 2 curves [left, right leg], 1, B)."""
    curve_input = constants.curve_input
    B = constants.ease_exponent.shape[0]
    if B == 1:   # two equal columns: BLAS's product with one column (dgemv) rounds differently
        if curve_input.shape[1] == 1:        # a one-vector chunk of a batch
            curve_input = np.concatenate([curve_input, curve_input], axis=1)
        coefficients = (body.curve_map @ curve_input)[:, :1]
    else:        # from a column of a matrix product (dgemm)
        coefficients = body.curve_map @ np.ascontiguousarray(curve_input)
    return coefficients.reshape(4, 2, 2, 1, B)


def eased_progress(table: FrameTable, ease_exponent) -> np.ndarray:
    """walk_model.ease of [phase time, arm time] at every frame, (2, K, B).

    As ``1 / (1 + ((1 - t) / t)^e)``: one power instead of two; 1 at t = 1, 0 at t = 0.
    """
    progress = table.ease_odds ** ease_exponent
    progress += 1.0
    np.divide(1.0, progress, out=progress)
    return progress


def root_path(constants: VectorConstants, body: BodyGeometry, table: FrameTable):
    """Root z and hip height (K, B): pendulum in single support, Hermite in double support."""
    r = body.stance_reach
    angle = table.pendulum_weights @ constants.leg_angles          # (K, B)
    if constants.extensions is not None:       # walk_model.pendulum_angle's crossing lead
        angle += table.extension_frames.lead_weights * (constants.extensions[EXT["crossing_lead"]] * _DEG)
    root_z = table.in_phase3 * constants.step_length + r * np.sin(angle)
    hip_y = r * np.cos(angle) + body.ankle_height
    if table.has_double_support:
        root_z[table.double_support_index] = constants.double_support[DS_ROOT_Z]
        hip_y[table.double_support_index] = constants.double_support[DS_HIP_Y]
    return root_z, hip_y


def ankle_targets(constants: VectorConstants, progress, body: BodyGeometry, table: FrameTable):
    """Ankle targets z, y and foot segment angles (minus the pitch), each (2 legs, K, B).

    Swing curve (by Horner's rule), planted (left at S, right at 0) or rolling about the toe.
    """
    c = swing_coefficients(constants, body)
    u = progress[0]                                               # (K, B)
    swing = c[0] + u * (c[1] + u * (c[2] + u * c[3]))             # (2 (z, y), 2, K, B)
    z = np.where(table.leg_swings, swing[0], constants.step_length * _PLANT_Z)
    y = np.where(table.leg_swings, swing[1], body.ankle_height)
    foot_angle = table.swing_pitch_sign * (constants.lift_pitch * (1.0 - u))   # eases to flat in the swing
    if table.has_double_support:       # only the phase-2 frames roll (z, y, foot_angle are fresh arrays)
        dbl, index = constants.double_support, table.double_support_index
        z[1, index] = dbl[DS_REAR_ANKLE_Z]
        y[1, index] = dbl[DS_REAR_ANKLE_Y]
        foot_angle[1, index] = dbl[DS_FOOT_ANGLE]
    return z, y, foot_angle


def leg_angles(forward, down, reach, body: BodyGeometry):
    """walk_model.leg_ik: thigh and shank segment angles (2 legs, K, B), the knee forward.

    ``forward``, ``down``: hip -> ankle target; ``reach``: its clamped length.
    """
    triangle = np.arccos(reach * body.ik_scale + body.ik_offset / reach)   # [hip, ankle] angles
    direction = np.arctan2(forward, down)
    return direction + triangle[0], direction - triangle[1]


def hip_ankle_lines(forward, down, distance, reach):
    """Without knees the legs need no angles: the ankle is ``hip + (reach / D) (target - hip)``.

    -> (2 (y, z), 2 legs, K B), the hip -> ankle vector of each leg.
    """
    if not distance.all():      # a target at the hip: straight down, as arctan2(0, 0) = 0 makes it
        zero = distance == 0.0
        down = np.where(zero, 1.0, down)
        distance = np.where(zero, 1.0, distance)
    scale = reach / distance
    KB = forward.shape[1] * forward.shape[2]
    line = np.empty((2, 2, KB))
    np.multiply(down.reshape(2, KB), scale.reshape(2, KB), out=line[0])
    np.negative(line[0], out=line[0])
    np.multiply(forward.reshape(2, KB), scale.reshape(2, KB), out=line[1])
    return line


def arm_angles(constants: VectorConstants, progress, table: FrameTable):
    """walk_model.upper_arm_angles and forearm_angle: (upper arm, forearm), each (2 arms, K, B)."""
    A = constants.arm_angle
    upper = table.arm_sign * (A * (progress[1] - 0.5)) + ARM_CENTRE_DEG * _DEG
    forearm = (1.0 + ELBOW_GAIN) * upper + ((ELBOW_REST_DEG - ELBOW_GAIN * ARM_CENTRE_DEG) * _DEG
                                            + 0.5 * ELBOW_GAIN * A)
    return upper, forearm


def cos_sin(angles):
    """Cosines and sines of angles (n, m) -> (n, 2 [cos, sin], m), by the tangent t of the half
    angle: numpy's tan is SIMD code, its sin and cos scalar C-library calls, several times slower.
    Good to a few units in the last place for the angles here (|a| < 2 pi; t is finite at every
    float)."""
    h = np.multiply(angles, 0.5)
    np.tan(h, out=h)
    q = h * h
    q += 1.0
    out = np.empty((angles.shape[0], 2, angles.shape[1]))
    np.divide(2.0, q, out=out[:, 1])                  # 2 / (1 + t^2)
    np.subtract(out[:, 1], 1.0, out=out[:, 0])        # cos = 2 / (1 + t^2) - 1
    out[:, 1] *= h                                    # sin = 2 t / (1 + t^2)
    return out


def fk_rows_for(body: BodyGeometry, rows: np.ndarray, relative=False, knees=True):
    """The ROW_SEGMENTS rows and constants of the given output rows, ((R, 10), (2, R, 1)).

    The constants are relative to the root row's if ``relative``. Without ``knees``, the columns
    of the hip-ankle lines (those of the thighs, which the shanks' equal in every row but the
    knees'), of the right foot and of the 4 arm segments, (R, 7), the flat left foot's rest vector
    in the constants. Memoised per skeleton (a handful of row sets: one per joint request).
    """
    key = (rows.tobytes(), relative, knees)
    hit = body.fk_memo.get(key)
    if hit is None:
        segments = ROW_SEGMENTS[rows]
        const = body.row_heights[:, rows] - (body.row_heights[:, :1] if relative else 0.0)
        if not knees:
            assert np.array_equal(segments[:, :2], segments[:, 2:4]), "knee rows need the knee path"
            const = const + segments[:, 4][None, :, None] * body.segment_rest[4, :, 0][:, None, None]
            segments = segments[:, [0, 1, 5, 6, 7, 8, 9]]
        segments = np.ascontiguousarray(segments)
        segments.flags.writeable = False
        const.flags.writeable = False
        hit = body.fk_memo.setdefault(key, (segments, const))
    return hit


# ----------------------------------------------------------------------------------------------
# Extensions: the rules of a chunk
# ----------------------------------------------------------------------------------------------

@dataclass(slots=True)
class LegPlanes:
    """walk_model.leg_plane for both legs at every frame of a chunk (each (2 legs, K, B), the
    sway (K, B))."""

    sway: np.ndarray      # the root's sideways offset (m), walk_model.pelvis_sway
    depth: np.ndarray     # the ankle target's depth below the hip in the leg's plane
    cos: np.ndarray       # cosine and sine of the leg's tilt about the forward axis
    sin: np.ndarray


def _ankle_offsets(body: BodyGeometry):
    """(2, 1, 1): each ankle's sideways offset from its hip in the leg's plane (left, right)."""
    inset = body.limbs.ankle_inset
    return np.array([-inset, inset])[:, None, None]


def leg_planes(extensions, down, body: BodyGeometry, table: FrameTable) -> LegPlanes:
    """The legs' planes under the pelvis sway (walk_model.pelvis_sway, leg_plane).

    Without sway (every value 0) the depth is ``down`` and the tilt 0, to the bit.
    """
    waves = table.extension_frames.waves
    sway = extensions[EXT["pelvis_sway_cos"]] * waves[0] + extensions[EXT["pelvis_sway_sin"]] * waves[1]
    offset = _ankle_offsets(body)
    depth = plane_depth(down, offset, sway, np)
    across = offset - sway
    # the rotation taking (offset, -depth) to (across, -down), normalised as atan2 would
    dot = offset * across + depth * down
    cross = offset * -down + depth * across
    norm = np.hypot(dot, cross)
    degenerate = norm == 0.0
    norm[degenerate] = 1.0
    dot[degenerate] = 1.0
    return LegPlanes(sway, depth, dot / norm, cross / norm)


def tilt_legs(segments, planes: LegPlanes, body: BodyGeometry, knees: bool) -> np.ndarray:
    """Tilt the legs' segments (in place) about the forward axis; -> their sideways moves.

    ``segments`` (2 (y, z), C, K B) as :func:`evaluate` lays them out: the thighs and shanks
    (columns 0-3) with knees, else the hip -> ankle lines (0-1). A segment with sideways rest
    component ``q`` and height ``y`` becomes ``(q cos - y sin, q sin + y cos)`` in (x, y); returns
    (C, K B), each column's change of x (0 for the others, and for every column without tilt).
    """
    limbs = body.limbs
    if knees:   # thigh l, r, shank l, r: the knee and the ankle nearer the midline
        offsets = [-limbs.knee_inset, limbs.knee_inset, limbs.knee_inset - limbs.ankle_inset,
                   limbs.ankle_inset - limbs.knee_inset]
    else:       # the hip -> ankle lines, l, r
        offsets = [-limbs.ankle_inset, limbs.ankle_inset]
    n = len(offsets)
    KB = segments.shape[2]
    cos = np.tile(planes.cos.reshape(2, KB), (n // 2, 1))
    sin = np.tile(planes.sin.reshape(2, KB), (n // 2, 1))
    q = np.array(offsets)[:, None]
    y = segments[0, :n]
    lateral = np.zeros(segments.shape[1:])
    lateral[:n] = (q * cos - y * sin) - q
    segments[0, :n] = q * sin + y * cos
    return lateral


def extended_arm_angles(constants: VectorConstants, table: FrameTable):
    """walk_model.upper_arm_angles and forearm_angle of an extended walk: (upper arm, forearm),
    each (2 arms, K, B), with the arm lag (arm_clock), the arm asymmetry (arm_swing) and the
    elbow flexion's rest and gain."""
    ext, frames = constants.extensions, table.extension_frames
    clock = frames.arm_time - ext[EXT["arm_lag"]]                  # (K, B)
    turns = np.floor(clock)
    clock -= turns
    forward = frames.arm_forward == (np.remainder(turns, 2.0) == 0.0)
    odds = np.divide(1.0 - clock, clock, out=np.full_like(clock, np.inf), where=clock > 0)
    progress = odds ** constants.ease_exponent
    progress += 1.0
    np.divide(1.0, progress, out=progress)
    side = np.array([1.0, -1.0])[:, None, None] * frames.step_sign      # (2, K, 1): one-sided signs
    swing = constants.arm_angle + (0.5 * side * ext[EXT["arm_swing_difference"]]) * _DEG   # (2, K, B)
    centre = ARM_CENTRE_DEG + 0.5 * side * ext[EXT["arm_centre_difference"]]                # degrees
    arm_sign = np.where(forward, 1.0, -1.0) * np.array([1.0, -1.0])[:, None, None]
    upper = arm_sign * (swing * (progress - 0.5)) + centre * _DEG
    gain = ELBOW_GAIN + ext[EXT["elbow_gain_offset"]]          # the paper's, plus the extension's
    rest = ELBOW_REST_DEG + ext[EXT["elbow_rest_offset"]]
    forearm = (1.0 + gain) * upper + ((rest - gain * centre) * _DEG + 0.5 * gain * swing)
    return upper, forearm


@dataclass(slots=True)
class ExtendedPoses:
    """What an extended walk adds to a chunk's poses (in the left step's coordinates)."""

    lateral: np.ndarray       # (R, K, B) the tilted legs' change of x, per row of table.rows
    torso: np.ndarray         # (3 (x, y, z), 6 TORSO_SLOT, K, B) each slot's move when the torso turns
    sway: np.ndarray          # (K, B) the root's sideways offset
    tilt: np.ndarray | None   # (2 (cos, sin), 2 legs, K, B) when the angles are asked for


def torso_angles(extensions, table: FrameTable) -> np.ndarray:
    """walk_model.torso_angles at every frame: (2 [pitch, roll], K, B), rad (the lean to the
    left one-sided: negated in the right step's frames)."""
    frames = table.extension_frames
    waves = frames.waves
    pitch = (extensions[EXT["torso_lean_forward"]] + extensions[EXT["torso_pitch_cos"]] * waves[2]
             + extensions[EXT["torso_pitch_sin"]] * waves[3])
    roll = (frames.step_sign * extensions[EXT["torso_lean_left"]]
            + extensions[EXT["torso_roll_cos"]] * waves[0] + extensions[EXT["torso_roll_sin"]] * waves[1])
    return np.stack([pitch, roll]) * _DEG


def torso_moves(extensions, body: BodyGeometry, table: FrameTable) -> np.ndarray:
    """How far each part of the upper body moves when the torso turns (walk_model.torso_angles).

    The torso pitches forward by ``p``, then rolls to the left by ``r`` about the root
    (``Rz(-r) Rx(p)``); each slot's joint (:data:`TORSO_SLOT`) at rest offset ``(x0, y0, 0)`` from
    the root moves by ``(x0 cos r + y0 cos p sin r - x0, -x0 sin r + y0 cos p cos r - y0,
    y0 sin p)``, exactly 0 without a turn. -> (3, 6, K, B), slot 0 (no move) zero.
    """
    angles = torso_angles(extensions, table)                                   # (2, K, B)
    K, B = angles.shape[1:]
    trig = cos_sin(angles.reshape(2, K * B))                                   # (2, [cos, sin], K B)
    cp, sp, cr, sr = trig[0, 0], trig[0, 1], trig[1, 0], trig[1, 1]
    rest = body.torso_rest                                                     # (5, 2) (x0, y0)
    x0, y0 = rest[:, :1], rest[:, 1:]
    moves = np.zeros((3, 6, K * B))
    moves[0, 1:] = (x0 * cr + (y0 * cp) * sr) - x0
    moves[1, 1:] = (-x0 * sr + (y0 * cp) * cr) - y0
    moves[2, 1:] = y0 * sp
    return moves.reshape(3, 6, K, B)


@dataclass(slots=True)
class Poses:
    """The poses of a chunk, in the left step's coordinates."""

    yz: np.ndarray                # (2 (y, z), R rows, K, B) of table.rows
    clamped: np.ndarray           # (2 legs, K, B) the leg's reach was clamped at the frame
    unreachable: np.ndarray       # (B,) clamped in a requested frame, or a key-frame reach fails
    reach_excess: np.ndarray | None   # (B,) m, when asked for: the clamped lengths summed over legs
                                  # and requested frames, plus the key-frame reaches' misses; > 0
                                  # exactly where unreachable
    step_length: object           # (B,) or a float
    segment_angles: np.ndarray | None   # (10, K, B) when asked for
    extension: ExtendedPoses | None = None   # what an extended walk adds


def evaluate(constants: VectorConstants, body: BodyGeometry, table: FrameTable,
             want_angles=False, relative=False, reach_excess=False) -> Poses:
    """Closed-form poses of the requested frames, in the left step's coordinates.

    With ``relative``, yz is relative to the root (row 0) instead, which then holds for the right
    step too (its forward shift S cancels). The arithmetic does not depend on the batch size (a
    batch and single evaluations agree bit for bit): each segment's (y, z) vector is a 2-term
    product, each row a sum of segment vectors with coefficients 0, 1, 2 (folding the two products
    into one matrix would let BLAS reorder the sums by shape).
    """
    progress = eased_progress(table, constants.ease_exponent)
    root_z, hip_y = root_path(constants, body, table)
    target_z, target_y, foot_angle = ankle_targets(constants, progress, body, table)
    # two-bone IK: the hip -> ankle target, its length clamped to the reachable (flagged)
    forward = target_z - root_z
    down = hip_y - target_y
    planes = None if constants.extensions is None else leg_planes(constants.extensions, down, body, table)
    if planes is not None:     # the legs' tilted planes under the pelvis sway
        down = planes.depth
    distance = np.hypot(forward, down)
    reach = np.minimum(np.maximum(distance, body.reach_min), body.reach_max)
    clamped = reach != distance                                    # (2, K, B)
    if not (table.needs_arms or want_angles):   # the arm rows are not computed (see fk_rows_for)
        upper = forearm = foot_angle            # any finite values do
    elif constants.extensions is None:
        upper, forearm = arm_angles(constants, progress, table)
    else:
        upper, forearm = extended_arm_angles(constants, table)
    K, B = root_z.shape
    knees = table.needs_knees or want_angles
    if knees:
        thigh, shank = leg_angles(forward, down, reach, body)
        angles = np.concatenate([thigh, shank, foot_angle, upper, forearm])    # (10, K, B)
        trig = cos_sin(angles.reshape(10, K * B))                             # (10, [cos, sin], K B)
        segments = (body.segment_rest @ trig).swapaxes(0, 1)                   # (2 (y, z), 10, K B)
    else:   # and the left foot is flat in the left step (its foot angle is 0): a constant
        angles = np.concatenate([foot_angle[1:], upper, forearm])             # (5, K, B)
        trig = cos_sin(angles.reshape(5, K * B))
        segments = np.concatenate((hip_ankle_lines(forward, down, distance, reach),
                                   (body.segment_rest[5:] @ trig).swapaxes(0, 1)), axis=1)  # (2, 7, K B)
    lateral = None if planes is None else tilt_legs(segments, planes, body, knees)
    rows, const = fk_rows_for(body, table.rows, relative, knees)
    yz = rows @ segments                                                      # (2, R, K B)
    if not relative:     # relative to the root, the base (hip height, root z) cancels
        yz += np.concatenate((hip_y, root_z)).reshape(2, 1, K * B)
    yz += const
    unreachable = np.logical_or.reduce(clamped, axis=(0, 1)) | constants.key_reach_fails
    excess = clamped_lengths(distance, reach) + constants.key_reach_excess if reach_excess else None
    extension = None if planes is None else ExtendedPoses(
        (rows @ lateral).reshape(const.shape[1], K, B), torso_moves(constants.extensions, body, table),
        planes.sway, np.stack([planes.cos, planes.sin]) if want_angles else None)
    return Poses(yz.reshape(2, const.shape[1], K, B), clamped, unreachable, excess,
                 constants.step_length, angles if want_angles else None, extension)


def clamped_lengths(distance, reach) -> np.ndarray:
    """``sum |distance - reach|`` over legs and frames, (B,): how much the IK clamped, in metres.

    Summed along contiguous rows of a (B, 2 K) copy, so that a row's sum has the same bits
    whatever the batch it is in (as the objective's sums).
    """
    legs, K, B = distance.shape
    gap = np.abs(distance - reach).reshape(legs * K, B)
    return np.ascontiguousarray(gap.T).sum(axis=1)


def evaluate_in_chunks(V, body: BodyGeometry, table: FrameTable, relative=False, reach_excess=False):
    """Evaluate a batch in chunks of at most BATCH_CHUNK vectors (the temporaries then stay in
    cache: several times faster than one big batch), the per-vector constants once for all.

    Yields ``b0, b1, poses``: the chunk's rows ``b0:b1`` of V and their :class:`Poses`.
    """
    constants = vector_constants(V, body, table)
    B = V.shape[0]
    for b0 in range(0, max(B, 1), BATCH_CHUNK):
        b1 = min(b0 + BATCH_CHUNK, B)
        yield b0, b1, evaluate(constants if b1 - b0 == B else constants.columns(b0, b1), body, table,
                               relative=relative, reach_excess=reach_excess)


def world_positions(yz, step_length, body: BodyGeometry, table: FrameTable, out=None):
    """Output frames and joints, mirroring the right step: (B, K, Jsel, 3), written into `out`."""
    B = yz.shape[-1]
    K, J = table.n_frames, len(table.joints)
    picked = yz.reshape(2, yz.shape[1] * yz.shape[2], B).take(table.output_index, axis=1)  # (2, K Jsel, B)
    if out is None:
        out = np.empty((B, K, J, 3))
    out[..., 0] = body.rest_x[table.joints]
    out[..., 1:] = picked.transpose(2, 1, 0).reshape(B, K, J, 2)
    shift = step_length if B == 1 else step_length[:, None, None]
    out[..., 2] += table.in_right_step * shift
    return out


def root_relative(yz, table: FrameTable):
    """A chunk's root-relative (y, z) of the output frames and joints, (2, K * Jsel, B)."""
    B = yz.shape[-1]
    return yz.reshape(2, yz.shape[1] * yz.shape[2], B).take(table.output_index, axis=1)


def _extended_xyz(poses: Poses, body: BodyGeometry, table: FrameTable, relative: bool) -> np.ndarray:
    """An extended walk's output frames and joints, (3 (x, y, z), K * Jsel, B), mirroring the
    right step (x negated); world positions without the right step's forward shift unless
    ``relative`` (then relative to the root)."""
    ext, frames = poses.extension, table.extension_frames
    B = poses.yz.shape[-1]
    yz = poses.yz.reshape(2, -1, B).take(table.output_index, axis=1)          # (2, K Jsel, B)
    torso = ext.torso.reshape(3, -1, B).take(frames.delta_index, axis=1)      # (3, K Jsel, B)
    x = ext.lateral.reshape(-1, B).take(table.output_index, axis=0)           # (K Jsel, B)
    x += body.rest_x[table.source_joint.ravel()][:, None]
    x += torso[0]
    if not relative:
        x += np.repeat(ext.sway, len(table.joints), axis=0)
    x *= frames.mirror
    yz += torso[1:]
    return np.concatenate([x[None], yz])


def extended_world_positions(poses: Poses, body: BodyGeometry, table: FrameTable, out=None):
    """world_positions of an extended walk: (B, K, Jsel, 3), written into `out`."""
    xyz = _extended_xyz(poses, body, table, relative=False)
    B = xyz.shape[-1]
    K, J = table.n_frames, len(table.joints)
    if out is None:
        out = np.empty((B, K, J, 3))
    out[...] = xyz.transpose(2, 1, 0).reshape(B, K, J, 3)
    shift = poses.step_length if B == 1 else poses.step_length[:, None, None]
    out[..., 2] += table.in_right_step * shift
    return out


def extended_root_relative(poses: Poses, body: BodyGeometry, table: FrameTable):
    """root_relative of an extended walk, with x: (3 (x, y, z), K * Jsel, B) relative to the root."""
    return _extended_xyz(poses, body, table, relative=True)


def check_vectors(vectors):
    """Vectors (B, 14) as floats and whether one (14,) vector was given; finite, checked."""
    try:
        V = np.asarray(vectors, dtype=float)
    except (TypeError, ValueError):
        raise InputTypeError("vectors must be an array of numbers of shape (14,) or (B, 14), got "
                             f"{type(vectors).__name__}") from None
    single = V.ndim == 1
    if single:
        V = V[None, :]
    if V.ndim != 2 or V.shape[1] not in (N_PAPER, N_EXTENDED):
        raise InputError(f"vectors must have shape (14,) or (B, 14) (the paper's walk), or "
                         f"({N_EXTENDED},) or (B, {N_EXTENDED}) (with the extensions), "
                         f"got {np.shape(vectors)}")
    finite = all(map(math.isfinite, V[0].tolist())) if len(V) == 1 else np.isfinite(V).all()
    if not finite:
        b, i = np.argwhere(~np.isfinite(V))[0]
        name = VECTOR_NAMES[i] if i < N_PAPER else fields(Extensions)[i - N_PAPER].name
        raise InputError(f"vectors[{b}] has {name} = {V[b, i]!r}; every component must be finite")
    return V, single
