"""The H-Anim LOA1 skeleton and forward kinematics.

A :class:`Skeleton` is a parents array (parent before child, root ``-1``) plus rest offsets. The
walk model uses the H-Anim Level of Articulation 1 skeleton with end sites for the top of the head
and the toe bases (:data:`LOA1_JOINTS`), built from a few limb lengths (:class:`LimbLengths`) so that
it can match any motion-capture performer.

Conventions: metres, +Y up, the walker faces +Z, +X is the walker's left, ground ``y = 0``.
The rest pose (all local rotations identity) stands upright with the arms hanging and the feet flat
on the ground, toes pointing along +Z.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from walkfit._validation import check_array, check_instance, check_scalar
from walkfit.errors import InputError, InputTypeError

#: LOA1 joint names in walkfit's fixed order (end sites included as joints).
LOA1_JOINTS: tuple[str, ...] = (
    "HumanoidRoot", "sacroiliac",
    "l_hip", "l_knee", "l_ankle", "l_midtarsal", "l_toe",
    "r_hip", "r_knee", "r_ankle", "r_midtarsal", "r_toe",
    "vl5", "skullbase", "head_top",
    "l_shoulder", "l_elbow", "l_wrist",
    "r_shoulder", "r_elbow", "r_wrist",
)

#: Parent of each joint of :data:`LOA1_JOINTS` (``-1`` for the root).
LOA1_PARENTS: tuple[int, ...] = (
    -1, 0,
    1, 2, 3, 4, 5,
    1, 7, 8, 9, 10,
    0, 12, 13,
    12, 15, 16,
    12, 18, 19,
)

#: For each LOA1 joint, the index of its mirror image (left <-> right; centre joints map to themselves).
LOA1_MIRROR: tuple[int, ...] = (
    0, 1,
    7, 8, 9, 10, 11,
    2, 3, 4, 5, 6,
    12, 13, 14,
    18, 19, 20,
    15, 16, 17,
)


@dataclass(frozen=True, eq=False)
class Skeleton:
    """A joint hierarchy: names, parents (parent before child) and rest offsets.

    Parameters
    ----------
    names : tuple of str, length J
        Joint names, end sites included.
    parents : array_like of int, shape (J,)
        ``parents[0] == -1`` and ``parents[j] < j`` for every other joint.
    offsets : array_like of float, shape (J, 3)
        Rest offset of joint ``j`` from its parent, in the parent's frame, in metres
        (``offsets[0]`` is ignored by :func:`forward_kinematics` and usually zero).

    Examples
    --------
    >>> sk = Skeleton(("root", "knee", "ankle"), [-1, 0, 1], [[0, 0, 0], [0, -0.4, 0], [0, -0.4, 0]])
    >>> sk.n_joints, sk.index("ankle")
    (3, 2)
    >>> sk.bone_lengths()
    array([0. , 0.4, 0.4])
    """

    names: tuple
    parents: np.ndarray
    offsets: np.ndarray

    def __post_init__(self):
        names = tuple(self.names)
        if not all(isinstance(n, str) for n in names):
            raise InputTypeError(f"Skeleton: names must be strings, got {names!r}")
        if len(set(names)) != len(names):
            raise InputError(f"Skeleton: joint names must be unique, got {names!r}")
        n = len(names)
        if n == 0:
            raise InputError("Skeleton: names must hold at least one joint, got none")
        parents = np.asarray(self.parents)
        if parents.size and not np.issubdtype(parents.dtype, np.integer):
            raise InputTypeError(f"Skeleton: parents must be {n} integers, got {parents!r}")
        if parents.shape != (n,):
            raise InputError(f"Skeleton: parents must be {n} integers, got {parents!r}")
        if parents[0] != -1:
            raise InputError(f"Skeleton: parents[0] must be -1 (the root), got {parents[0]}")
        bad = [j for j in range(1, n) if not 0 <= parents[j] < j]
        if bad:
            j = bad[0]
            raise InputError(f"Skeleton: parents[{j}] ({names[j]!r}) must be in [0, {j - 1}] "
                             f"(parent before child), got {parents[j]}")
        offsets = check_array(self.offsets, "Skeleton: offsets", shape=(n, 3))
        parents = parents.astype(np.intp).copy()
        parents.flags.writeable = False
        offsets.flags.writeable = False
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "parents", parents)
        object.__setattr__(self, "offsets", offsets)

    @property
    def n_joints(self) -> int:
        """Number of joints J (end sites included)."""
        return len(self.names)

    def index(self, name: str) -> int:
        """Index of the joint called `name`; InputError naming the known joints otherwise."""
        try:
            return self.names.index(name)
        except ValueError:
            raise InputError(f"Skeleton: no joint named {name!r}; joints are {self.names}") from None

    def indices(self, names) -> np.ndarray:
        """Indices of several joints, shape (len(names),), int."""
        return np.array([self.index(n) for n in names], dtype=np.intp)

    def bone_lengths(self) -> np.ndarray:
        """Length of each joint's offset from its parent, shape (J,), 0 for the root."""
        lengths = np.linalg.norm(self.offsets, axis=1)
        lengths[0] = 0.0
        return lengths

    def rest_positions(self) -> np.ndarray:
        """Joint positions of the rest pose with the root at the origin, shape (J, 3)."""
        pos = np.zeros((self.n_joints, 3))
        for j in range(1, self.n_joints):
            pos[j] = pos[self.parents[j]] + self.offsets[j]
        return pos


def forward_kinematics(skeleton: Skeleton, local_rotations, root_positions):
    """World joint positions and rotations from local rotations and the root's position.

    ``R_g[0] = R_l[0]``, ``R_g[j] = R_g[p] @ R_l[j]``, ``x[0] = root``,
    ``x[j] = x[p] + R_g[p] @ offsets[j]`` with ``p = parents[j]``. One loop over joints,
    broadcasting over any leading dimensions.

    Parameters
    ----------
    skeleton : Skeleton
        J joints.
    local_rotations : array_like, shape (..., J, 3, 3)
        Rotation of each joint relative to its parent.
    root_positions : array_like, shape (..., 3)
        World position of the root joint.

    Returns
    -------
    positions : ndarray, shape (..., J, 3)
        World joint positions.
    global_rotations : ndarray, shape (..., J, 3, 3)
        World rotation of each joint.

    Examples
    --------
    >>> sk = default_skeleton()
    >>> rot = np.broadcast_to(np.eye(3), (2, sk.n_joints, 3, 3))
    >>> pos, glob = forward_kinematics(sk, rot, np.zeros((2, 3)))
    >>> pos.shape, glob.shape
    ((2, 21, 3), (2, 21, 3, 3))
    >>> bool(np.allclose(pos[0], sk.rest_positions()))
    True
    """
    R = np.asarray(local_rotations, dtype=float)
    root = np.asarray(root_positions, dtype=float)
    J = skeleton.n_joints
    if R.ndim < 3 or R.shape[-3:] != (J, 3, 3):
        raise InputError(f"forward_kinematics: local_rotations must have shape (..., {J}, 3, 3), "
                         f"got {R.shape}")
    if root.shape[-1:] != (3,):
        raise InputError(f"forward_kinematics: root_positions must have shape (..., 3), got {root.shape}")
    lead = np.broadcast_shapes(R.shape[:-3], root.shape[:-1])
    R = np.broadcast_to(R, lead + (J, 3, 3))
    glob = np.empty(lead + (J, 3, 3))
    pos = np.empty(lead + (J, 3))
    glob[..., 0, :, :] = R[..., 0, :, :]
    pos[..., 0, :] = root
    parents = skeleton.parents
    offsets = skeleton.offsets
    for j in range(1, J):
        p = parents[j]
        glob[..., j, :, :] = glob[..., p, :, :] @ R[..., j, :, :]
        pos[..., j, :] = pos[..., p, :] + glob[..., p, :, :] @ offsets[j]
    return pos, glob


_LATERAL = ("knee_inset", "ankle_inset", "elbow_outset", "wrist_outset")
_SIGNED = ("pelvis_drop", "shoulder_drop")
_POSITIVE = ("thigh", "shank", "foot", "upper_arm", "forearm", "spine")


@dataclass(frozen=True)
class LimbLengths:
    """The limb lengths that build an LOA1 skeleton, in metres.

    Attributes
    ----------
    thigh, shank : float
        Hip to knee, knee to ankle.
    ankle_height : float
        Ankle above the ground when standing.
    foot : float
        Ankle to toe base, horizontally (the toe base is on the ground).
    hip_half_width : float
        Lateral offset of each hip from the root.
    pelvis_drop : float
        Root to hip, vertically.
    spine : float
        Root to vl5, vertically.
    neck : float
        vl5 to skullbase.
    head : float
        Skullbase to the top of the head.
    shoulder_half_width : float
        Lateral offset of each shoulder from vl5.
    shoulder_drop : float
        vl5 to shoulder, vertically (downwards).
    upper_arm, forearm : float
        Shoulder to elbow, elbow to wrist (bone lengths).
    knee_inset, ankle_inset : float
        How much nearer the midline than the hip the knee and the ankle hang in the rest pose
        (lateral, signed: negative is further out). ``|knee_inset|`` must be at most half the
        thigh and ``|ankle_inset - knee_inset|`` at most half the shank.
    elbow_outset, wrist_outset : float
        How much further from the midline than the shoulder the elbow hangs, and than the elbow
        the wrist (signed; each at most half its bone).

    Notes
    -----
    The lateral offsets tilt the legs and arms in the rest pose without changing any bone length:
    each bone's vertical (sagittal) component shrinks, e.g. the thigh's is
    ``sqrt(thigh**2 - knee_inset**2)`` (:attr:`sagittal_thigh`). The walk generator swings the
    limbs about the x axis, so these lateral components stay constant while walking.

    Examples
    --------
    >>> limbs = LimbLengths.default()
    >>> round(limbs.leg_length, 3)
    0.86
    >>> round(limbs.sagittal_thigh, 4), round(limbs.sagittal_leg_length, 4)
    (0.4295, 0.8585)
    """

    thigh: float
    shank: float
    ankle_height: float
    foot: float
    hip_half_width: float
    pelvis_drop: float
    spine: float
    neck: float
    head: float
    shoulder_half_width: float
    shoulder_drop: float
    upper_arm: float
    forearm: float
    knee_inset: float = 0.02
    ankle_inset: float = 0.05
    elbow_outset: float = 0.03
    wrist_outset: float = 0.0

    def __post_init__(self):
        for f in fields(self):
            if f.name in _LATERAL:       # signed, checked against their bones below
                value = check_scalar(getattr(self, f.name), f"LimbLengths: {f.name}", unit="m")
            elif f.name in _SIGNED:
                value = check_scalar(getattr(self, f.name), f"LimbLengths: {f.name}", min_val=-3.0,
                                     max_val=3.0, unit="m")
            else:
                value = check_scalar(getattr(self, f.name), f"LimbLengths: {f.name}",
                                     min_val=0.0, max_val=3.0, unit="m",
                                     include_boundaries="right" if f.name in _POSITIVE else "both")
            object.__setattr__(self, f.name, value)
        for name, bone in (("knee_inset", "thigh"), ("elbow_outset", "upper_arm"),
                           ("wrist_outset", "forearm")):
            value, limit = getattr(self, name), 0.5 * getattr(self, bone)
            if abs(value) > limit:
                raise InputError(f"LimbLengths: {name} = {value!r} is outside [-{limit:g}, {limit:g}] m "
                                 f"(half the {bone})")
        limit = 0.5 * self.shank
        if abs(self.ankle_inset - self.knee_inset) > limit:
            raise InputError(f"LimbLengths: ankle_inset = {self.ankle_inset!r} is outside "
                             f"[{self.knee_inset - limit:g}, {self.knee_inset + limit:g}] m "
                             "(knee_inset plus or minus half the shank)")

    @property
    def leg_length(self) -> float:
        """The paper's L: thigh + shank (bone lengths)."""
        return self.thigh + self.shank

    @property
    def sagittal_thigh(self) -> float:
        """The thigh's projection on the sagittal (y, z) plane: ``sqrt(thigh^2 - knee_inset^2)``."""
        return float(np.sqrt(self.thigh ** 2 - self.knee_inset ** 2))

    @property
    def sagittal_shank(self) -> float:
        """The shank's sagittal projection: ``sqrt(shank^2 - (ankle_inset - knee_inset)^2)``."""
        return float(np.sqrt(self.shank ** 2 - (self.ankle_inset - self.knee_inset) ** 2))

    @property
    def sagittal_upper_arm(self) -> float:
        """The upper arm's sagittal projection: ``sqrt(upper_arm^2 - elbow_outset^2)``."""
        return float(np.sqrt(self.upper_arm ** 2 - self.elbow_outset ** 2))

    @property
    def sagittal_forearm(self) -> float:
        """The forearm's sagittal projection: ``sqrt(forearm^2 - wrist_outset^2)``."""
        return float(np.sqrt(self.forearm ** 2 - self.wrist_outset ** 2))

    @property
    def sagittal_leg_length(self) -> float:
        """Sagittal thigh + sagittal shank: the longest sagittal hip -> ankle reach."""
        return self.sagittal_thigh + self.sagittal_shank

    @property
    def standing_root_height(self) -> float:
        """Height of the root in the rest pose: ankle height + sagittal shank and thigh + pelvis drop."""
        return self.ankle_height + self.sagittal_shank + self.sagittal_thigh + self.pelvis_drop

    @classmethod
    def default(cls) -> LimbLengths:
        """An adult of about 1.75 m (root 1.01 m, shoulders 1.44 m, head top 1.75 m above the ground).

        Knees 2 cm and ankles 5 cm inside the hips (feet 4 cm from the midline), elbows and
        wrists 3 cm outside the shoulders: about the means of the CMU walks 07_01, 07_05, 07_12
        and 08_07 (:func:`walkfit.mocap.measure_limbs`).
        """
        return cls(thigh=0.43, shank=0.43, ankle_height=0.08, foot=0.14, hip_half_width=0.09,
                   pelvis_drop=0.07, spine=0.50, neck=0.12, head=0.12, shoulder_half_width=0.19,
                   shoulder_drop=0.07, upper_arm=0.30, forearm=0.26, knee_inset=0.02,
                   ankle_inset=0.05, elbow_outset=0.03, wrist_outset=0.0)


def loa1_skeleton(limbs: LimbLengths) -> Skeleton:
    """The LOA1 skeleton with the given limb lengths, in its rest pose.

    The sacroiliac sits at the root; the midtarsal joint half-way between ankle and toe base. The
    knee and ankle hang ``knee_inset`` and ``ankle_inset`` nearer the midline than the hip, the
    elbow ``elbow_outset`` further out than the shoulder and the wrist ``wrist_outset`` further out
    than the elbow; every bone keeps its exact length (its vertical component shrinks).

    Parameters
    ----------
    limbs : LimbLengths

    Returns
    -------
    Skeleton
        21 joints in :data:`LOA1_JOINTS` order.

    Examples
    --------
    >>> sk = loa1_skeleton(LimbLengths.default())
    >>> rest = sk.rest_positions()
    >>> float(rest[sk.index("l_toe"), 1] + LimbLengths.default().standing_root_height)
    0.0
    """
    check_instance(limbs, "loa1_skeleton: limbs", LimbLengths)
    m = limbs
    half_foot = np.array([0.0, -m.ankle_height / 2, m.foot / 2])
    off = np.zeros((21, 3))
    off[2] = [m.hip_half_width, -m.pelvis_drop, 0.0]
    off[7] = [-m.hip_half_width, -m.pelvis_drop, 0.0]
    for hip, out in ((2, 1.0), (7, -1.0)):       # out: +x on the left, -x on the right
        off[hip + 1] = [-out * m.knee_inset, -m.sagittal_thigh, 0.0]
        off[hip + 2] = [-out * (m.ankle_inset - m.knee_inset), -m.sagittal_shank, 0.0]
        off[hip + 3] = half_foot
        off[hip + 4] = half_foot
    off[12] = [0.0, m.spine, 0.0]
    off[13] = [0.0, m.neck, 0.0]
    off[14] = [0.0, m.head, 0.0]
    off[15] = [m.shoulder_half_width, -m.shoulder_drop, 0.0]
    off[18] = [-m.shoulder_half_width, -m.shoulder_drop, 0.0]
    for sh, out in ((15, 1.0), (18, -1.0)):
        off[sh + 1] = [out * m.elbow_outset, -m.sagittal_upper_arm, 0.0]
        off[sh + 2] = [out * m.wrist_outset, -m.sagittal_forearm, 0.0]
    return Skeleton(LOA1_JOINTS, np.array(LOA1_PARENTS), off)


def default_skeleton() -> Skeleton:
    """The LOA1 skeleton of an adult of about 1.75 m (:meth:`LimbLengths.default`).

    Examples
    --------
    >>> sk = default_skeleton()
    >>> sk.names[:3]
    ('HumanoidRoot', 'sacroiliac', 'l_hip')
    """
    return loa1_skeleton(LimbLengths.default())


def limb_lengths(skeleton: Skeleton) -> LimbLengths:
    """The limb lengths of an LOA1 skeleton (the inverse of :func:`loa1_skeleton`).

    Lengths are read from the offsets; where :func:`loa1_skeleton` uses a single axis (e.g. the
    pelvis drop) the corresponding component is used, otherwise the offset's norm; the lateral
    offsets are the x components of the knee, ankle, elbow and wrist offsets (mirrored on the
    right). Left and right are averaged and rounded to 1e-12 m.

    Parameters
    ----------
    skeleton : Skeleton
        Must have the :data:`LOA1_JOINTS` names and parents.

    Returns
    -------
    LimbLengths

    Examples
    --------
    >>> limb_lengths(default_skeleton()) == LimbLengths.default()
    True
    """
    check_instance(skeleton, "limb_lengths: skeleton", Skeleton)
    if skeleton.names != LOA1_JOINTS or tuple(int(p) for p in skeleton.parents) != LOA1_PARENTS:
        raise InputError("limb_lengths: skeleton must be an LOA1 skeleton with joints "
                         f"{LOA1_JOINTS} and parents {LOA1_PARENTS}; got joints {skeleton.names}")
    off = skeleton.offsets
    norm = np.linalg.norm

    def pair(left, right):   # to the picometre, so that the round trip is exact despite sqrt
        return round(float(0.5 * (left + right)), 12)

    sacro_y = off[1, 1]
    foot_l = off[5] + off[6]
    foot_r = off[10] + off[11]
    return LimbLengths(
        thigh=pair(norm(off[3]), norm(off[8])),
        shank=pair(norm(off[4]), norm(off[9])),
        ankle_height=pair(-foot_l[1], -foot_r[1]),
        foot=pair(np.hypot(foot_l[0], foot_l[2]), np.hypot(foot_r[0], foot_r[2])),
        hip_half_width=pair(abs(off[2, 0]), abs(off[7, 0])),
        pelvis_drop=pair(-(sacro_y + off[2, 1]), -(sacro_y + off[7, 1])),
        spine=float(off[12, 1]) if off[12, 1] > 0 else float(norm(off[12])),
        neck=float(norm(off[13])),
        head=float(norm(off[14])),
        shoulder_half_width=pair(abs(off[15, 0]), abs(off[18, 0])),
        shoulder_drop=pair(-off[15, 1], -off[18, 1]),
        upper_arm=pair(norm(off[16]), norm(off[19])),
        forearm=pair(norm(off[17]), norm(off[20])),
        knee_inset=pair(-off[3, 0], off[8, 0]),
        ankle_inset=pair(-(off[3, 0] + off[4, 0]), off[8, 0] + off[9, 0]),
        elbow_outset=pair(off[16, 0], -off[19, 0]),
        wrist_outset=pair(off[17, 0], -off[20, 0]),
    )
