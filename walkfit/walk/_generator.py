"""The procedural walk: attributes + phase frames + skeleton -> one gait cycle of LOA1 poses.

The public interface of the walk. What the walk *is* (every rule, with its constants) is the
readable reference model :mod:`walkfit.walk._walk_model`; the functions here compute the same walk fast,
in closed form and batched, in the private kernel ``walkfit.walk._walk_kernel`` (checked against the
model: ``tests/test_walk_model.py``):

* :func:`generate_positions`: world positions of selected frames and joints of one or a batch of
  attribute vectors, with an unreachable flag per vector;
* :func:`generate_root_relative` / :func:`root_relative_chunks`: the fitting objective's form
  (sagittal coordinates relative to the root, batch axis last);
* :func:`generate_cycle`: one full cycle with joint rotations (a :class:`WalkCycle`), for display
  and export.

A cycle is two steps: the left step (frames ``0 .. N-1``, ``N = n1 + n2 + n3``; frame 0 is K1 with
the left leg swinging), then the right step, the left step mirrored (x -> -x, left and right
swapped) and moved forward by the step length, N frames later. All joint rotations are rotations
about the x axis (every limb moves in its sagittal plane), so each joint keeps its rest x.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from walkfit._validation import check_instance, check_scalar
from walkfit.errors import InputError, InputTypeError
from walkfit.walk import _walk_kernel as kernel
from walkfit.walk._attributes import PhaseFrames, WalkAttributes
from walkfit.walk._frames import TimedFrames
from walkfit.walk._skeleton import (
    LOA1_PARENTS,
    LimbLengths,
    Skeleton,
    default_skeleton,
    limb_lengths,
)
from walkfit.walk._walk_kernel import BATCH_CHUNK
from walkfit.walk._walk_model import (
    ARM_CENTRE_DEG,
    EASE_LIMITS,
    ELBOW_GAIN,
    ELBOW_REST_DEG,
    KEY_REACH,
    NEUTRAL,
    REACH_MARGIN,
    TORSO_JOINTS,
    Extensions,
    ease,
)

__all__ = ["generate_cycle", "generate_positions", "generate_root_relative", "root_relative_chunks",
           "WalkCycle", "BATCH_CHUNK",
           # the model's, for callers that read them here
           "ease", "KEY_REACH", "REACH_MARGIN", "ARM_CENTRE_DEG", "ELBOW_REST_DEG", "ELBOW_GAIN",
           "EASE_LIMITS"]

_PARENTS = np.array(LOA1_PARENTS, dtype=np.intp)


def _check_skeleton(skeleton) -> Skeleton:
    if skeleton is None:
        return default_skeleton()
    return check_instance(skeleton, "skeleton", Skeleton, "an LOA1 Skeleton")


def _check_phase_frames(phase_frames) -> PhaseFrames:
    if isinstance(phase_frames, PhaseFrames):
        return phase_frames
    try:
        n1, n2, n3 = phase_frames
    except (TypeError, ValueError):
        raise InputTypeError(f"phase_frames must be a PhaseFrames (n1, n2, n3), got "
                             f"{phase_frames!r}") from None
    return PhaseFrames(n1, n2, n3)


@functools.lru_cache(maxsize=64)
def _geometry_of_skeleton(skeleton: Skeleton) -> kernel.BodyGeometry:
    return kernel.body_geometry(limb_lengths(skeleton))


@functools.lru_cache(maxsize=1)
def _default_geometry() -> kernel.BodyGeometry:
    return kernel.body_geometry(LimbLengths.default())


def _body_geometry(skeleton) -> kernel.BodyGeometry:
    if skeleton is None:
        return _default_geometry()
    return _geometry_of_skeleton(_check_skeleton(skeleton))


class PreparedWalk:
    """One request of frames and joints on one skeleton and phase frames, checked once.

    What the public functions check and look up on every call (the phase frames, the skeleton's
    geometry, the frame table of the frames and joints, the forward-kinematics rows of the
    joints) is done when a PreparedWalk is made; its methods then compute the walk of vectors
    that are already checked, and nothing else.
    The fitting objective (:class:`walkfit.fitting.WalkObjective`) holds one for its reference;
    the public functions below make one per call, so both run the same code.

    Parameters
    ----------
    phase_frames, skeleton, frames, joints
        As for :func:`generate_positions`.

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes, PhaseFrames
    >>> walk = PreparedWalk(PhaseFrames(26, 13, 26), None, [0, 12], ["HumanoidRoot", "l_ankle"])
    >>> V = default_attributes().to_vector()[None]
    >>> [(b0, b1, yz.shape) for b0, b1, yz, _, _ in walk.root_relative_chunks(V)]
    [(0, 1, (2, 4, 1))]
    """

    __slots__ = ("body", "table", "_fk")

    def __init__(self, phase_frames, skeleton, frames, joints):
        self.body = _body_geometry(skeleton)
        self.table = kernel.request_table(_check_phase_frames(phase_frames), frames, joints)
        self._fk = {}

    def _fk_rows(self, relative: bool):
        """The forward-kinematics rows of the request, root-relative or world, looked up once
        (a call of the public functions needs one of the two)."""
        rows = self._fk.get(relative)
        if rows is None:
            rows = self._fk[relative] = kernel.fk_rows_for(self.body, self.table.rows, relative,
                                                           self.table.needs_knees)
        return rows

    def root_relative_chunks(self, V, reach_excess=True):
        """:func:`root_relative_chunks` of checked vectors V (B, 14) or (B, 14 + E), finite floats.

        Yields ``b0, b1, yz, unreachable, excess`` (``excess`` None without ``reach_excess``).
        """
        body, table = self.body, self.table
        for b0, b1, poses in kernel.evaluate_in_chunks(V, body, table, relative=True,
                                                        reach_excess=reach_excess, fk=self._fk_rows(True)):
            yield b0, b1, _root_relative(poses, body, table), poses.unreachable, poses.reach_excess

    def root_relative(self, V, reach_excess=True):
        """The one chunk of :meth:`root_relative_chunks` of at most :data:`BATCH_CHUNK` checked
        vectors V: ``yz, unreachable, excess``."""
        body, table = self.body, self.table
        poses = kernel.evaluate(kernel.vector_constants(V, body, table), body, table, relative=True,
                                reach_excess=reach_excess, fk=self._fk_rows(True))
        return _root_relative(poses, body, table), poses.unreachable, poses.reach_excess

    def positions(self, V):
        """:func:`generate_positions` of checked vectors V: positions (B, K, Jsel, 3), unreachable (B,)."""
        body, table = self.body, self.table
        B = V.shape[0]
        out = np.empty((B, table.n_frames, len(table.joints), 3))
        unreachable = np.empty(B, dtype=bool)
        for b0, b1, poses in kernel.evaluate_in_chunks(V, body, table, fk=self._fk_rows(False)):
            _world_positions(poses, body, table, out[b0:b1])
            unreachable[b0:b1] = poses.unreachable
        return out, unreachable


def _request(vectors, phase_frames, skeleton, frames, joints):
    """Checked vectors (B, 14), whether one (14,) vector was given, and the request's PreparedWalk."""
    V, single = kernel.check_vectors(vectors)
    return V, single, PreparedWalk(phase_frames, skeleton, frames, joints)


def _batch_request(vectors, phase_frames, skeleton, frames, joints):
    """:func:`_request` of a batch (B, 14): one (14,) vector is refused."""
    V, single, walk = _request(vectors, phase_frames, skeleton, frames, joints)
    if single:
        raise InputError(f"vectors must have shape (B, 14), got {np.shape(vectors)}")
    return V, walk


def _root_relative(poses, body, table):
    """A chunk's root-relative output: (2, K * Jsel, B) (y, z), or (3, ...) (x, y, z) extended."""
    if poses.extension is None:
        return kernel.root_relative(poses.yz, table)
    return kernel.extended_root_relative(poses, body, table)


def _world_positions(poses, body, table, out=None):
    """A chunk's world positions (B, K, Jsel, 3), written into `out`."""
    if poses.extension is None:
        return kernel.world_positions(poses.yz, poses.step_length, body, table, out)
    return kernel.extended_world_positions(poses, body, table, out)


def generate_root_relative(vectors, phase_frames, skeleton=None, frames=None, joints=None):
    """Sagittal (y, z) positions of selected joints relative to the root, batch axis last.

    The fitting objective's form of :func:`generate_positions`: the same poses, without the
    world placement and the x coordinates. Each joint keeps its rest x (every limb swings about
    the x axis), so its x relative to the root is the same for every vector and frame (that of
    :func:`generate_positions`). Rows of a batch have the same bits whatever the batch they
    are in, as in :func:`generate_positions`; the values agree with its root-relative positions
    to rounding (about 1e-15 m).

    Parameters
    ----------
    vectors : array_like, shape (B, 14)
    phase_frames, skeleton, frames, joints
        As for :func:`generate_positions`.

    Returns
    -------
    yz : ndarray, shape (2, K * Jsel, B)
        ``yz[0]`` heights, ``yz[1]`` forward coordinates (m) relative to the root
        (HumanoidRoot), in (frame, joint) order (a fresh array).
    unreachable : ndarray of bool, shape (B,)
        As for :func:`generate_positions`.

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes, PhaseFrames
    >>> v = default_attributes().to_vector()
    >>> yz, bad = generate_root_relative(v[None], PhaseFrames(26, 13, 26), frames=[0, 12],
    ...                                  joints=["HumanoidRoot", "l_ankle"])
    >>> yz.shape, float(yz[0, 0, 0]), bool(bad[0])
    ((2, 4, 1), 0.0, False)
    """
    V, walk = _batch_request(vectors, phase_frames, skeleton, frames, joints)
    chunks = [(yz, unreachable) for _, _, yz, unreachable, _ in walk.root_relative_chunks(V, False)]
    if len(chunks) == 1:
        return chunks[0]
    return (np.concatenate([yz for yz, _ in chunks], axis=2),
            np.concatenate([unreachable for _, unreachable in chunks]))


def root_relative_chunks(vectors, phase_frames, skeleton=None, frames=None, joints=None,
                         reach_excess=False):
    """:func:`generate_root_relative` of a batch, one chunk of at most :data:`BATCH_CHUNK`
    vectors at a time, so that the caller can use each while it is in cache.

    The per-vector constants are computed once for the whole batch (faster than batch by batch).

    Parameters
    ----------
    vectors, phase_frames, skeleton, frames, joints
        As for :func:`generate_root_relative`.
    reach_excess : bool, default False
        Also yield how far each vector is from reachable (see below).

    Yields
    ------
    b0, b1 : int
        The chunk's rows ``b0:b1`` of `vectors`.
    yz : ndarray, shape (2, K * Jsel, b1 - b0)
        As for :func:`generate_root_relative` ((3, K * Jsel, b1 - b0) for extended vectors).
    unreachable : ndarray of bool, shape (b1 - b0,)
    excess : ndarray, shape (b1 - b0,)
        Only with ``reach_excess=True``: how much the legs' reach was clamped, in metres (the
        clamped lengths ``|hip-ankle distance - reach|`` summed over both legs and the requested
        frames, plus how far the key-frame reaches lie outside the limits); 0 exactly where
        `unreachable` is False, and continuous in the vector.
    """
    V, walk = _batch_request(vectors, phase_frames, skeleton, frames, joints)
    for chunk in walk.root_relative_chunks(V, reach_excess):
        yield chunk if reach_excess else chunk[:4]


def generate_positions(vectors, phase_frames, skeleton=None, frames=None, joints=None):
    """World joint positions of selected frames and joints, for one or a batch of vectors.

    Only the requested frames are posed, and the arms only when an arm joint is requested; the
    reaches at the key frames K1, K2, K3 are checked in closed form, so the flag does not depend on
    which frames are sampled for the usual causes. This is the fitting objective's hot path: one
    vector and 11 frames take of the order of 100 microseconds, a batch a few microseconds per
    vector (``benchmarks/bench_generator.py``).

    Parameters
    ----------
    vectors : array_like, shape (14,) or (B, 14)
        Attribute vectors in :data:`walkfit.walk.VECTOR_NAMES` order. Any finite values are
        accepted (out-of-range ones give a finite, possibly odd walk); NaN or inf raise
        :class:`~walkfit.errors.InputError` (a ValueError).
    phase_frames : PhaseFrames or (n1, n2, n3)
    skeleton : Skeleton, optional
        An LOA1 skeleton (default :func:`walkfit.walk.default_skeleton`); its limb lengths are
        used (:func:`walkfit.walk.limb_lengths`).
    frames : sequence of int, optional
        Cycle frame indices in ``[0, 2 (n1 + n2 + n3))``, any order, repeats allowed (default all).
    joints : sequence of int or str, optional
        LOA1 joint indices or names (default all 21).

    Returns
    -------
    positions : ndarray, shape (B, K, Jsel, 3), or (K, Jsel, 3) for a single vector
        World positions in metres (a fresh array).
    unreachable : ndarray of bool, shape (B,), or a numpy bool for a single vector
        True where a reach had to be clamped in a returned frame or at a key frame.

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes, PhaseFrames
    >>> v = default_attributes().to_vector()
    >>> pos, bad = generate_positions(v, PhaseFrames(26, 13, 26), frames=[0, 12, 24],
    ...                               joints=["l_ankle", "r_ankle"])
    >>> pos.shape, bool(bad)
    ((3, 2, 3), False)
    >>> pos, bad = generate_positions(np.stack([v, v]), PhaseFrames(26, 13, 26))
    >>> pos.shape, bad.shape
    ((2, 130, 21, 3), (2,))
    """
    V, single, walk = _request(vectors, phase_frames, skeleton, frames, joints)
    out, unreachable = walk.positions(V)
    if single:
        return out[0], unreachable[0]
    return out, unreachable


@dataclass(frozen=True, eq=False)
class WalkCycle(TimedFrames):
    """One generated gait cycle (left step, then the mirrored right step).

    Attributes
    ----------
    positions : ndarray, shape (F, 21, 3)
        World joint positions in LOA1 order, ``F = 2 (n1 + n2 + n3)``.
    local_rotations : ndarray, shape (F, 21, 3, 3)
        Joint rotations relative to the parent; ``forward_kinematics(skeleton, local_rotations,
        root_positions)`` reproduces `positions`.
    root_positions : ndarray, shape (F, 3)
    key_frames : dict of str to int
        ``'K1_left'`` = 0, ``'K2_left'`` = n1, ``'K3_left'`` = n1 + n2, ``'K1_right'`` = n1 + n2 + n3, ...
    unreachable : ndarray of bool, shape (F,)
        Frames where a reach was clamped.
    frame_rate : float
    skeleton : Skeleton
        The LOA1 skeleton the cycle was posed on (built from the limb lengths of the one given).
    phase_frames : PhaseFrames
    attributes : WalkAttributes
    extensions : walkfit.walk.Extensions
        The extensions' values (all neutral: the paper's walk).
    """

    positions: np.ndarray
    local_rotations: np.ndarray
    root_positions: np.ndarray
    key_frames: dict
    unreachable: np.ndarray
    frame_rate: float
    skeleton: Skeleton
    phase_frames: PhaseFrames
    attributes: WalkAttributes
    extensions: Extensions = NEUTRAL

    @property
    def any_unreachable(self) -> bool:
        """Whether any frame needed a clamped reach."""
        return bool(self.unreachable.any())


def _rotations_x(angles):
    """Rotation matrices about +x, shape angles.shape + (3, 3)."""
    c, s = np.cos(angles), np.sin(angles)
    R = np.zeros(angles.shape + (3, 3))
    R[..., 0, 0] = 1.0
    R[..., 1, 1] = c
    R[..., 1, 2] = -s
    R[..., 2, 1] = s
    R[..., 2, 2] = c
    return R


def _local_rotations(segment_angles, table) -> np.ndarray:
    """Joint rotations relative to the parent (K, 21, 3, 3) from the segment angles (10, K, 1).

    A joint's global rotation is Rx(-angle) of the segment it turns
    (:data:`walkfit.walk._walk_model.SEGMENT_JOINTS`), mirrored on the right step.
    """
    a = -segment_angles[..., 0]                        # (10 segments, K)
    glob = np.zeros((table.n_frames, kernel.N_JOINTS))
    for side, first in ((0, 2), (1, 7)):               # hip, knee, ankle, midtarsal, toe
        glob[:, first: first + 5] = a[[side, 2 + side, 4 + side, 4 + side, 4 + side]].T
    for side, first in ((0, 15), (1, 18)):             # shoulder, elbow, wrist
        glob[:, first: first + 3] = a[[6 + side, 8 + side, 8 + side]].T
    glob = np.take_along_axis(glob, table.source_joint, axis=1)
    local = glob.copy()
    local[:, 1:] = glob[:, 1:] - glob[:, _PARENTS[1:]]
    return _rotations_x(local)


def _extended_local_rotations(poses, extensions, table) -> np.ndarray:
    """Joint rotations relative to the parent (K, 21, 3, 3) of an extended walk.

    The global rotations of :func:`walkfit.walk._walk_model.global_rotations`: ``Rx(-angle)`` of each
    segment, the hips and knees first tilted about the forward axis (``Rz(tilt) Rx(-angle)``),
    the torso joints (:data:`walkfit.walk._walk_model.TORSO_JOINTS`) ``Rz(-roll) Rx(pitch)``; the right
    step's mirrored (``M R M``, ``M = diag(-1, 1, 1)``) from the left step's pose of the mirror
    joint.
    """
    a = -poses.segment_angles[..., 0]                           # (10 segments, K)
    K = table.n_frames
    glob = np.broadcast_to(np.eye(3), (K, kernel.N_JOINTS, 3, 3)).copy()
    segment_of = {2: 0, 3: 2, 4: 4, 5: 4, 6: 4, 15: 6, 16: 8, 17: 8}   # left joint -> left segment
    for joint, segment in segment_of.items():
        for side, shift in ((0, 0), (1, 5 if joint < 15 else 3)):
            glob[:, joint + shift] = _rotations_x(a[segment + side])
    cos, sin = poses.extension.tilt[..., 0]                     # (2 legs, K) each
    for side, hip in ((0, 2), (1, 7)):                          # the hip and the knee tilt
        tilt = np.zeros((K, 3, 3))
        tilt[:, 0, 0], tilt[:, 0, 1], tilt[:, 1, 0], tilt[:, 1, 1], tilt[:, 2, 2] = (
            cos[side], -sin[side], sin[side], cos[side], 1.0)
        glob[:, hip:hip + 2] = tilt[:, None] @ glob[:, hip:hip + 2]
    pitch, roll = kernel.torso_angles(extensions, table)[..., 0]
    torso = _rotations_z(-roll) @ _rotations_x(pitch)
    glob[:, [kernel.LOA1_JOINTS.index(j) for j in TORSO_JOINTS]] = torso[:, None]
    glob = glob[np.arange(K)[:, None], table.source_joint]      # (K, 21, 3, 3) of each output joint
    mirror = np.diag([-1.0, 1.0, 1.0])
    right = table.in_right_step[:, 0] > 0
    glob[right] = mirror @ glob[right] @ mirror
    local = glob.copy()
    local[:, 1:] = np.swapaxes(glob[:, _PARENTS[1:]], -1, -2) @ glob[:, 1:]
    return local


def _rotations_z(angles):
    """Rotation matrices about +z (+x towards +y), shape angles.shape + (3, 3)."""
    c, s = np.cos(angles), np.sin(angles)
    R = np.zeros(angles.shape + (3, 3))
    R[..., 0, 0] = c
    R[..., 0, 1] = -s
    R[..., 1, 0] = s
    R[..., 1, 1] = c
    R[..., 2, 2] = 1.0
    return R


#: The extensions that turn joints about other axes than x (the torso, the legs' tilts).
_OFF_AXIS = ("torso_lean_forward", "torso_lean_left", "torso_pitch_cos", "torso_pitch_sin", "torso_roll_cos",
             "torso_roll_sin", "pelvis_sway_cos", "pelvis_sway_sin")


def _turns_only_about_x(extensions: Extensions) -> bool:
    """Whether every joint turns about x alone (no torso turn, no sway): rotations as the paper's."""
    return all(getattr(extensions, name) == 0.0 for name in _OFF_AXIS)


def _cycle_input(attributes, extensions) -> tuple:
    """The attributes, the extensions (None: the paper's walk) and the kernel's input vector of
    generate_cycle's arguments, checked."""
    if isinstance(attributes, WalkAttributes):
        attrs, values = attributes, None
    else:
        values = np.asarray(attributes, dtype=float)
        if values.shape == (kernel.N_EXTENDED,):
            attrs, values = WalkAttributes.from_vector(values[:kernel.N_PAPER]), values[kernel.N_PAPER:]
        else:
            attrs, values = WalkAttributes.from_vector(attributes), None
    if extensions is not None:
        if values is not None:
            raise InputError("generate_cycle: give the extensions either in a full extended vector "
                             "or as extensions=, not both")
        extensions = check_instance(extensions, "extensions", Extensions)
    elif values is not None:
        extensions = Extensions.from_vector(values)
    if extensions is None:
        return attrs, None, attrs.to_vector()
    return attrs, extensions, np.concatenate([attrs.to_vector(), extensions.to_vector()])


def generate_cycle(attributes, phase_frames, skeleton=None, frame_rate=120.0,
                   extensions: Extensions | None = None) -> WalkCycle:
    """Generate one full gait cycle with positions, rotations and key frames.

    Parameters
    ----------
    attributes : WalkAttributes, or array_like of shape (14,) or (14 + E,)
        The paper's attributes, or a full extended vector (:mod:`walkfit.walk._extensions`).
    phase_frames : PhaseFrames or (n1, n2, n3)
    skeleton : Skeleton, optional
        An LOA1 skeleton (default :func:`walkfit.walk.default_skeleton`).
    frame_rate : float
        Frames per second, in (0, 10000].
    extensions : walkfit.walk.Extensions, optional
        The extensions' values (default: the paper's walk, or those of a full extended vector).

    Returns
    -------
    WalkCycle

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes, PhaseFrames
    >>> cycle = generate_cycle(default_attributes(), PhaseFrames(26, 13, 26))
    >>> cycle.positions.shape, cycle.key_frames["K2_left"], cycle.any_unreachable
    ((130, 21, 3), 26, False)
    >>> lean = generate_cycle(default_attributes(), PhaseFrames(26, 13, 26),
    ...                       extensions=Extensions(torso_lean_forward=10.0))
    >>> bool((lean.positions[:, 14, 2] > cycle.positions[:, 14, 2]).all())   # the head is ahead
    True
    """
    attrs, extended, vector = _cycle_input(attributes, extensions)
    frame_rate = check_scalar(frame_rate, "frame_rate", min_val=0, max_val=10000,
                              include_boundaries="right", unit="frames per second")
    pf = _check_phase_frames(phase_frames)
    skeleton = _check_skeleton(skeleton)
    body = _body_geometry(skeleton)
    table = kernel.frame_table(pf, None, None)
    poses = kernel.evaluate(kernel.vector_constants(vector[None, :], body, table), body, table,
                            want_angles=True)
    positions = _world_positions(poses, body, table)[0]
    if extended is None or _turns_only_about_x(extended):
        rotations = _local_rotations(poses.segment_angles, table)
    else:
        rotations = _extended_local_rotations(poses, extended.to_vector()[:, None], table)
    if np.abs(body.skeleton.offsets - skeleton.offsets).max() > 1e-12:   # not built by loa1_skeleton
        skeleton = body.skeleton
    return WalkCycle(
        positions=positions, local_rotations=rotations,
        root_positions=positions[:, 0, :].copy(), key_frames=pf.key_frames,
        unreachable=poses.clamped.any(0)[:, 0], frame_rate=frame_rate, skeleton=skeleton,
        phase_frames=pf, attributes=attrs, extensions=NEUTRAL if extended is None else extended,
    )
