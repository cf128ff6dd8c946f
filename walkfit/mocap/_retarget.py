"""Retargeting a motion-capture clip to the H-Anim LOA1 skeleton.

Correspondences (``docs``: ``WALK_MODEL.md``): each LOA1 joint is located at a mocap joint found
by name (:data:`CORRESPONDENCE`; CMU BVH, CMU ASF/AMC and common BVH names, case-insensitive,
namespace prefixes like ``mixamorig:`` ignored). ``sacroiliac`` sits at the root and each
``midtarsal`` half-way between ankle and toe base. ``vl5`` is the base of the neck and
``skullbase`` the start of the head (the joints LOA1's torso hangs the head and arms from).

Two paths:

* :func:`loa1_positions` -- positions only: the corresponding mocap joint positions, (F, 21, 3).
  This is what the fitting objective compares with.
* :func:`retarget_to_loa1` -- inverse kinematics: an LOA1-topology skeleton with the performer's
  lengths measured per side, and local rotations whose forward kinematics land on those positions.
  Pelvis (from both hips) and upper torso (from skullbase and both shoulders) are fitted by
  Kabsch (least-squares rotation); every other joint aims its single child bone at its target by
  the smallest rotation relative to its parent (no twist added). Legs are rigid chains from the
  root in the mocap, so they land to rounding error; the torso and shoulder girdle of the mocap
  bend (spine, neck and clavicle joints that LOA1 does not have), so there the residual is the
  part of the motion the LOA1 topology cannot express. ``Retargeted.residual`` reports it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from walkfit._validation import check_array
from walkfit.errors import InputError, MocapFormatError
from walkfit.mocap._heading import yaw_matrix
from walkfit.mocap._motion import Motion
from walkfit.walk._skeleton import LOA1_JOINTS, LOA1_PARENTS, LimbLengths, Skeleton, forward_kinematics

#: For each LOA1 joint taken directly from the mocap: candidate mocap joint names, in order of
#: preference (compared case-insensitively after dropping any ``namespace:`` prefix).
CORRESPONDENCE: dict[str, tuple[str, ...]] = {
    "HumanoidRoot": ("Hips", "root", "Hip", "pelvis", "HumanoidRoot"),
    "l_hip": ("LeftUpLeg", "lfemur", "LeftHip", "LHip", "l_hip", "LeftThigh"),
    "l_knee": ("LeftLeg", "ltibia", "LeftKnee", "LKnee", "l_knee", "LeftShin"),
    "l_ankle": ("LeftFoot", "lfoot", "LeftAnkle", "LAnkle", "l_ankle"),
    "l_toe": ("LeftToeBase", "ltoes", "LeftToe", "LToe", "l_toe", "LeftToes"),
    "r_hip": ("RightUpLeg", "rfemur", "RightHip", "RHip", "r_hip", "RightThigh"),
    "r_knee": ("RightLeg", "rtibia", "RightKnee", "RKnee", "r_knee", "RightShin"),
    "r_ankle": ("RightFoot", "rfoot", "RightAnkle", "RAnkle", "r_ankle"),
    "r_toe": ("RightToeBase", "rtoes", "RightToe", "RToe", "r_toe", "RightToes"),
    "vl5": ("lowerneck", "Neck", "vl5", "Neck1"),
    "skullbase": ("head", "Head", "skullbase"),
    "head_top": ("head_end", "Head_End", "HeadTop_End", "head_top", "Head_End_End"),
    "l_shoulder": ("LeftArm", "lhumerus", "LeftUpperArm", "l_shoulder", "LShoulder"),
    "l_elbow": ("LeftForeArm", "lradius", "LeftElbow", "LeftLowerArm", "l_elbow", "LElbow"),
    "l_wrist": ("LeftHand", "lwrist", "LeftWrist", "l_wrist", "LWrist"),
    "r_shoulder": ("RightArm", "rhumerus", "RightUpperArm", "r_shoulder", "RShoulder"),
    "r_elbow": ("RightForeArm", "rradius", "RightElbow", "RightLowerArm", "r_elbow", "RElbow"),
    "r_wrist": ("RightHand", "rwrist", "RightWrist", "r_wrist", "RWrist"),
}
#: Candidate names of the toe TIPS (beyond LOA1's toe base), used to read toe off sharply.
TOE_TIPS: dict[str, tuple[str, ...]] = {
    "left": ("LeftToeBase_End", "ltoes_end", "LeftToe_End", "LeftToes_End", "l_toe_End"),
    "right": ("RightToeBase_End", "rtoes_end", "RightToe_End", "RightToes_End", "r_toe_End"),
}
#: LOA1 joints on the limbs (hips, knees, ankles, toe bases, elbows, wrists), where the issue's
#: 1 mm bar applies; shoulders are on the girdle, which LOA1 cannot bend.
LIMB_JOINTS = ("l_hip", "l_knee", "l_ankle", "l_midtarsal", "l_toe",
               "r_hip", "r_knee", "r_ankle", "r_midtarsal", "r_toe")
_J = {name: k for k, name in enumerate(LOA1_JOINTS)}
#: Rounds of fitting the upper-torso frame and re-averaging its offsets (a Procrustes mean).
PROCRUSTES_ITERATIONS = 3
#: Weight of the skullbase (the shoulders weigh 1) in the upper-torso Kabsch fit.
SKULL_WEIGHT = 0.01
#: Pull of skullbase towards the mocap's skullbase in the sphere fit of the head top's path (as a
#: fraction of the number of frames; keeps a short, nearly straight path well-posed).
NECK_PRIOR_WEIGHT = 0.05


def _plain(name: str) -> str:
    return name.rsplit(":", 1)[-1].lower()


def find_correspondence(skeleton: Skeleton, source: str = "") -> dict[str, int]:
    """Mocap joint index for each LOA1 joint of :data:`CORRESPONDENCE`.

    Parameters
    ----------
    skeleton : Skeleton
        The mocap skeleton.
    source : str
        Named in the error message.

    Returns
    -------
    dict of str to int

    Raises
    ------
    MocapFormatError
        When some LOA1 joint has no mocap joint of any candidate name.
    """
    lookup = {}
    for k, n in enumerate(skeleton.names):
        lookup.setdefault(_plain(n), k)
    found, missing = {}, []
    for loa, candidates in CORRESPONDENCE.items():
        for cand in candidates:
            if cand.lower() in lookup:
                found[loa] = lookup[cand.lower()]
                break
        else:
            missing.append(f"{loa} (tried {', '.join(candidates)})")
    if missing:
        raise MocapFormatError(
            source or None, None,
            "skeleton lacks joints needed for LOA1: " + "; ".join(missing))
    return found


def toe_tip_positions(motion: Motion, positions: np.ndarray | None = None) -> np.ndarray | None:
    """The mocap's left and right toe tips, shape (F, 2, 3), or None when the skeleton has none.

    Parameters
    ----------
    motion : Motion
    positions : ndarray of shape (F, J, 3) or None
        ``motion.positions()`` when already computed.
    """
    lookup = {_plain(n): k for k, n in enumerate(motion.skeleton.names)}
    idx = []
    for side in ("left", "right"):
        found = [lookup[c.lower()] for c in TOE_TIPS[side] if c.lower() in lookup]
        if not found:
            return None
        idx.append(found[0])
    return _clip_positions(motion, positions)[:, idx]


def _clip_positions(motion: Motion, positions) -> np.ndarray:
    """``motion.positions()``, or the given positions checked to be the motion's (F, J, 3)."""
    if positions is None:
        return motion.positions()
    return check_array(positions, "positions", shape=(motion.n_frames, motion.skeleton.n_joints, 3),
                       finite=False)


def loa1_positions(motion: Motion, positions: np.ndarray | None = None) -> np.ndarray:
    """LOA1 joint positions of a clip, straight from the corresponding mocap joints.

    Parameters
    ----------
    motion : Motion
        F frames.
    positions : ndarray of shape (F, J, 3) or None
        ``motion.positions()`` when already computed.

    Returns
    -------
    ndarray, shape (F, 21, 3)
        In :data:`walkfit.walk.LOA1_JOINTS` order; ``sacroiliac`` = root, ``midtarsal`` =
        midpoint of ankle and toe base.
    """
    idx = find_correspondence(motion.skeleton, motion.source)
    pos = _clip_positions(motion, positions)
    out = np.empty((pos.shape[0], len(LOA1_JOINTS), 3))
    for loa, j in idx.items():
        out[:, _J[loa]] = pos[:, j]
    out[:, _J["sacroiliac"]] = out[:, _J["HumanoidRoot"]]
    for side in "lr":
        out[:, _J[f"{side}_midtarsal"]] = 0.5 * (out[:, _J[f"{side}_ankle"]] + out[:, _J[f"{side}_toe"]])
    return out


def _loa1_targets(targets) -> np.ndarray:
    """LOA1 positions as a float array, checked to have shape (F, 21, 3)."""
    return check_array(targets, "targets", shape=("F", len(LOA1_JOINTS), 3), finite=False)


def _stance_mask(targets: np.ndarray, side: str) -> np.ndarray:
    """Frames where the foot is lowest and slowest (its 25 % lowest ankle heights)."""
    ankle_y = targets[:, _J[f"{side}_ankle"], 1]
    return ankle_y <= np.percentile(ankle_y, 25)


def measure_limbs(targets: np.ndarray) -> LimbLengths:
    """The performer's :class:`LimbLengths` from LOA1 target positions (left/right averaged).

    Parameters
    ----------
    targets : ndarray, shape (F, 21, 3)
        :func:`loa1_positions` output, +Y up.

    Returns
    -------
    LimbLengths
        Segment lengths are means over frames; ``ankle_height`` and ``foot`` are medians over
        stance frames (a side's 25 % lowest ankle heights) of the ankle's height above the floor
        and the horizontal ankle -> toe-base distance. The floor is the 5th percentile of the
        lowest toe base per frame. ``pelvis_drop`` and ``shoulder_drop`` are mean vertical
        distances (root -> hips, vl5 -> shoulders). The lateral offsets (``knee_inset``,
        ``ankle_inset``, ``elbow_outset``, ``wrist_outset``) are means over the clip of the
        lateral coordinates in the body frame (:func:`lateral_coordinates`): knee and ankle
        relative to the hip (positive nearer the midline), elbow relative to the shoulder and
        wrist relative to the elbow (positive further out), each limited to half its bone
        (the range :class:`~walkfit.walk.LimbLengths` accepts).
    """
    t = _loa1_targets(targets)
    if t.shape[0] < 1:
        raise InputError(f"targets must have shape (F, {len(LOA1_JOINTS)}, 3) with F >= 1, got {t.shape}")

    def seg(a, b):
        return float(np.mean([np.linalg.norm(t[:, _J[f"{s}_{b}"]] - t[:, _J[f"{s}_{a}"]], axis=-1).mean()
                              for s in "lr"]))

    floor = float(np.percentile(np.minimum(t[:, _J["l_toe"], 1], t[:, _J["r_toe"], 1]), 5))
    ankle_h, foot = [], []
    for s in "lr":
        m = _stance_mask(t, s)
        ankle_h.append(np.median(t[m, _J[f"{s}_ankle"], 1]) - floor)
        d = t[m, _J[f"{s}_toe"]] - t[m, _J[f"{s}_ankle"]]
        foot.append(np.median(np.hypot(d[:, 0], d[:, 2])))
    root = t[:, _J["HumanoidRoot"]]
    vl5 = t[:, _J["vl5"]]

    out = lateral_coordinates(t)

    def lateral(a, b):    # mean of out(b) - out(a), left/right averaged
        return float(np.mean(out[:, [_J[f"l_{b}"], _J[f"r_{b}"]]] - out[:, [_J[f"l_{a}"], _J[f"r_{a}"]]]))

    thigh, shank = seg("hip", "knee"), seg("knee", "ankle")
    upper_arm, forearm = seg("shoulder", "elbow"), seg("elbow", "wrist")
    knee_inset = float(np.clip(-lateral("hip", "knee"), -0.5 * thigh, 0.5 * thigh))
    ankle_inset = float(np.clip(-lateral("hip", "ankle"), knee_inset - 0.5 * shank, knee_inset + 0.5 * shank))
    return LimbLengths(
        thigh=thigh, shank=shank,
        ankle_height=max(float(np.mean(ankle_h)), 0.0), foot=float(np.mean(foot)),
        hip_half_width=0.5 * _mean_distance(t, "l_hip", "r_hip"),
        pelvis_drop=float(np.mean(root[:, 1] - 0.5 * (t[:, _J["l_hip"], 1] + t[:, _J["r_hip"], 1]))),
        spine=_mean_distance(t, "HumanoidRoot", "vl5"), neck=_mean_distance(t, "vl5", "skullbase"),
        head=_mean_distance(t, "skullbase", "head_top"),
        shoulder_half_width=0.5 * _mean_distance(t, "l_shoulder", "r_shoulder"),
        shoulder_drop=float(np.mean(vl5[:, 1] - 0.5 * (t[:, _J["l_shoulder"], 1]
                                                       + t[:, _J["r_shoulder"], 1]))),
        upper_arm=upper_arm, forearm=forearm, knee_inset=knee_inset, ankle_inset=ankle_inset,
        elbow_outset=float(np.clip(lateral("shoulder", "elbow"), -0.5 * upper_arm, 0.5 * upper_arm)),
        wrist_outset=float(np.clip(lateral("elbow", "wrist"), -0.5 * forearm, 0.5 * forearm)),
    )


def lateral_coordinates(targets: np.ndarray) -> np.ndarray:
    """How far out from the midline every joint is, per frame, in the body frame.

    The body frame has its origin at the root (every frame), y up and x the horizontal direction
    from the right hip to the left hip averaged over the clip (z = x cross y points forward): the
    pelvis's mean facing, one rotation for the whole clip, because the walk model's pelvis does not
    yaw and a per-frame hip axis would mix the feet's forward swing (with the pelvis's yaw swing,
    both at the step frequency) into their lateral offsets by 2-4 cm. The clip should walk
    straight (as heading-normalised walks do). The lateral coordinate is the x coordinate on the
    left side and minus it on the right (outwards positive on both sides); centre joints get their
    x coordinate.

    Parameters
    ----------
    targets : ndarray, shape (F, 21, 3)
        LOA1 positions (:func:`loa1_positions`), +Y up.

    Returns
    -------
    ndarray, shape (F, 21)
        Metres.

    Examples
    --------
    >>> from walkfit.walk._skeleton import default_skeleton
    >>> rest = default_skeleton().rest_positions()[None]
    >>> out = lateral_coordinates(rest)
    >>> float(round(out[0, 2] - out[0, 4], 6)), float(round(out[0, 7] - out[0, 9], 6))   # ankle insets
    (0.05, 0.05)
    """
    t = _loa1_targets(targets)
    across = (t[:, _J["l_hip"]] - t[:, _J["r_hip"]]).mean(axis=0)
    across[1] = 0.0
    norm = np.linalg.norm(across)
    x_axis = across / norm if norm > 1e-12 else np.array([1.0, 0.0, 0.0])
    x = (t - t[:, :1]) @ x_axis
    sign = np.ones(len(LOA1_JOINTS))
    sign[[_J[n] for n in LOA1_JOINTS if n.startswith("r_")]] = -1.0
    return x * sign


def minimal_rotation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The smallest rotation taking direction ``a`` to direction ``b``.

    Parameters
    ----------
    a, b : ndarray, shape (..., 3)
        Non-zero vectors (broadcast against each other).

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np
    >>> r = minimal_rotation(np.array([0, -1.0, 0]), np.array([0, 0, 2.0]))
    >>> np.round(r @ np.array([0, -1.0, 0]), 12).tolist()
    [0.0, 0.0, 1.0]
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    a, b = np.broadcast_arrays(a, b)
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    v = np.cross(a, b)
    c = np.sum(a * b, axis=-1)
    k = np.zeros(a.shape[:-1] + (3, 3))
    k[..., 0, 1], k[..., 0, 2], k[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    k[..., 1, 0], k[..., 2, 0], k[..., 2, 1] = v[..., 2], -v[..., 1], v[..., 0]
    opposite = c < -1 + 1e-9
    denom = np.where(opposite, 1.0, 1.0 + c)
    r = np.eye(3) + k + (k @ k) / denom[..., None, None]
    if np.any(opposite):
        # half turn about any axis perpendicular to a
        aa = a[opposite]
        helper = np.where(np.abs(aa[:, :1]) < 0.9, np.array([[1.0, 0, 0]]), np.array([[0, 1.0, 0]]))
        axis = np.cross(aa, helper)
        axis /= np.linalg.norm(axis, axis=-1, keepdims=True)
        r[opposite] = 2 * axis[:, :, None] * axis[:, None, :] - np.eye(3)
    return r


def kabsch(rest: np.ndarray, target: np.ndarray, weights=None) -> np.ndarray:
    """Least-squares rotation ``R`` minimising ``sum_c w_c |R rest_c - target_c|^2``.

    Parameters
    ----------
    rest : ndarray, shape (C, 3)
        Vectors in the rest frame.
    target : ndarray, shape (..., C, 3)
        The same vectors, observed.
    weights : ndarray of shape (C,) or None

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Proper rotations (determinant +1).

    Examples
    --------
    >>> import numpy as np
    >>> from scipy.spatial.transform import Rotation
    >>> r = Rotation.from_euler("y", 30, degrees=True).as_matrix()
    >>> rest = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    >>> bool(np.allclose(kabsch(rest, rest @ r.T), r))
    True
    """
    rest = check_array(rest, "rest", shape=("C", 3), finite=False)
    target = np.asarray(target, dtype=float)
    if target.shape[-2:] != rest.shape:
        raise InputError(f"target must have shape (..., {rest.shape[0]}, 3) as rest has "
                         f"{rest.shape[0]} points, got {target.shape}")
    w = np.ones(rest.shape[0]) if weights is None else np.asarray(weights, dtype=float)
    h = np.einsum("c,ci,...cj->...ij", w, rest, target)
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(vt.swapaxes(-1, -2) @ u.swapaxes(-1, -2)))
    d = np.where(d == 0, 1.0, d)
    fix = np.ones(h.shape[:-2] + (3,))
    fix[..., 2] = d
    return vt.swapaxes(-1, -2) @ (fix[..., :, None] * u.swapaxes(-1, -2))


def _sphere_centre(points: np.ndarray, prior: np.ndarray, prior_weight: float) -> np.ndarray:
    """Centre c of the sphere best through ``points`` (F, 3), ridge-pulled towards ``prior``.

    Linear least squares in (c, k): ``2 p.c + k = |p|^2`` per point (k = r^2 - |c|^2), plus
    ``sqrt(prior_weight * F) (c - prior) = 0`` so that a short, nearly straight path stays near
    the prior.
    """
    n = points.shape[0]
    scale = np.sqrt(prior_weight * n)
    a = np.zeros((n + 3, 4))
    b = np.zeros(n + 3)
    a[:n, :3] = 2 * points
    a[:n, 3] = 1.0
    b[:n] = np.sum(points ** 2, axis=1)
    a[n:, :3] = scale * np.eye(3)
    b[n:] = scale * prior
    return np.linalg.lstsq(a, b, rcond=None)[0][:3]


@dataclass(frozen=True, eq=False)
class Retargeted:
    """A clip retargeted to LOA1 by inverse kinematics.

    Attributes
    ----------
    skeleton : Skeleton
        LOA1 joints and parents, offsets measured from the performer per side (rest pose
        upright, legs and arms hanging, feet forward; pelvis and upper-torso offsets as in the
        mocap's own rest pose, turned so that the hips are level along x).
    local_rotations : ndarray, shape (F, 21, 3, 3)
    root_positions : ndarray, shape (F, 3)
    positions : ndarray, shape (F, 21, 3)
        Forward kinematics of the above.
    targets : ndarray, shape (F, 21, 3)
        :func:`loa1_positions` of the clip: where the joints should be.
    residual : ndarray, shape (F, 21)
        ``|positions - targets|`` per frame and joint, metres.
    limbs : LimbLengths
        Left/right-averaged lengths (:func:`measure_limbs`) for a symmetric LOA1 skeleton.
    frame_rate : float
        The clip's frame rate.
    source : str
        The clip's source.
    """

    skeleton: Skeleton
    local_rotations: np.ndarray
    root_positions: np.ndarray
    positions: np.ndarray
    targets: np.ndarray
    residual: np.ndarray
    limbs: LimbLengths
    frame_rate: float = 120.0
    source: str = ""

    def as_motion(self) -> Motion:
        """The retargeted clip as a :class:`Motion` on its LOA1 skeleton (e.g. for BVH export)."""
        return Motion(self.skeleton, self.root_positions, self.local_rotations, self.frame_rate,
                      self.source)

    def max_residual(self) -> dict[str, float]:
        """Largest residual over frames per LOA1 joint name, metres."""
        return {name: float(v) for name, v in zip(LOA1_JOINTS, self.residual.max(axis=0))}


def _rest_vectors(motion: Motion, idx: dict[str, int]):
    """Rest-pose positions of the corresponding joints, turned so the hips are level along x."""
    rest = motion.skeleton.rest_positions()
    pts = {loa: rest[j] - rest[idx["HumanoidRoot"]] for loa, j in idx.items()}
    across = pts["l_hip"] - pts["r_hip"]
    turn = yaw_matrix(np.arctan2(across[2], across[0]))  # takes `across` onto +x
    return {k: turn @ v for k, v in pts.items()}


def retarget_to_loa1(motion: Motion) -> Retargeted:
    """Inverse kinematics of a clip onto an LOA1 skeleton with the performer's lengths.

    The steps: the LOA1 targets and the limb offsets measured from them
    (:func:`_limb_offsets`); the pelvis and the root frame (:func:`_fit_pelvis`); the upper
    torso and the head (:func:`_fit_upper_torso`); every single-child bone aimed at its target
    (:func:`_aim_single_child_bones`); local rotations from the global ones, and forward
    kinematics for the positions and the residual.

    Parameters
    ----------
    motion : Motion
        F frames; its skeleton must have the joints of :data:`CORRESPONDENCE`.

    Returns
    -------
    Retargeted

    Raises
    ------
    MocapFormatError
        When the skeleton lacks a needed joint.
    """
    idx = find_correspondence(motion.skeleton, motion.source)
    targets = loa1_positions(motion)
    limbs = measure_limbs(targets)
    rest = _rest_vectors(motion, idx)
    offsets = _limb_offsets(targets, rest)
    n_frames = targets.shape[0]
    glob = np.empty((n_frames, len(LOA1_JOINTS), 3, 3))
    pos = np.empty((n_frames, len(LOA1_JOINTS), 3))
    _fit_pelvis(targets, offsets, glob, pos)
    _fit_upper_torso(targets, offsets, rest, glob, pos)
    _aim_single_child_bones(targets, offsets, glob, pos)
    skeleton = Skeleton(LOA1_JOINTS, np.array(LOA1_PARENTS), offsets)
    local = np.empty_like(glob)
    local[:, 0] = glob[:, 0]
    for j in range(1, len(LOA1_JOINTS)):
        local[:, j] = glob[:, LOA1_PARENTS[j]].swapaxes(-1, -2) @ glob[:, j]
    root = targets[:, _J["HumanoidRoot"]]
    fk, _ = forward_kinematics(skeleton, local, root)
    residual = np.linalg.norm(fk - targets, axis=-1)
    return Retargeted(skeleton, local, root.copy(), fk, targets, residual, limbs,
                      motion.frame_rate, motion.source)


def _mean_distance(targets: np.ndarray, a: str, b: str) -> float:
    """Mean over frames of the distance between LOA1 joints ``a`` and ``b``, metres."""
    return float(np.linalg.norm(targets[:, _J[b]] - targets[:, _J[a]], axis=-1).mean())


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _limb_offsets(targets: np.ndarray, rest: dict) -> np.ndarray:
    """LOA1 rest offsets (21, 3) of the hips, legs, feet, shoulders, arms and spine.

    Hips and shoulders sit where the mocap's rest pose has them; legs and arms hang straight
    down with their mean lengths; each foot points forward and down as it does in stance (the
    medians over stance frames, :func:`_stance_mask`), its midtarsal half-way; the spine points
    at the rest pose's neck base with its mean length. The upper torso and the head are filled
    by :func:`_fit_upper_torso`.
    """
    t = targets
    off = np.zeros((len(LOA1_JOINTS), 3))
    for s in "lr":
        off[_J[f"{s}_hip"]] = rest[f"{s}_hip"]
        off[_J[f"{s}_knee"]] = [0.0, -_mean_distance(t, f"{s}_hip", f"{s}_knee"), 0.0]
        off[_J[f"{s}_ankle"]] = [0.0, -_mean_distance(t, f"{s}_knee", f"{s}_ankle"), 0.0]
        m = _stance_mask(t, s)
        d = t[m, _J[f"{s}_toe"]] - t[m, _J[f"{s}_ankle"]]
        drop = max(float(np.median(-d[:, 1])), 0.0)
        fwd = float(np.median(np.hypot(d[:, 0], d[:, 2])))
        foot_dir = _unit(np.array([0.0, -drop, max(fwd, 1e-6)]))
        half = 0.5 * _mean_distance(t, f"{s}_ankle", f"{s}_toe")
        off[_J[f"{s}_midtarsal"]] = foot_dir * half
        off[_J[f"{s}_toe"]] = foot_dir * half
        off[_J[f"{s}_shoulder"]] = rest[f"{s}_shoulder"] - rest["vl5"]
        off[_J[f"{s}_elbow"]] = [0.0, -_mean_distance(t, f"{s}_shoulder", f"{s}_elbow"), 0.0]
        off[_J[f"{s}_wrist"]] = [0.0, -_mean_distance(t, f"{s}_elbow", f"{s}_wrist"), 0.0]
    off[_J["vl5"]] = _unit(rest["vl5"]) * _mean_distance(t, "HumanoidRoot", "vl5")
    return off


def _fit_pelvis(targets, off, glob, pos) -> None:
    """The pelvis by Kabsch on the two hips (rigid on the mocap's root), and the root frame: the
    pelvis frame swung to aim the spine at the mocap's neck base (vl5), whose distance from the
    root stays constant to a fraction of a millimetre in CMU walks.

    Fills ``glob`` and ``pos`` (shapes (F, 21, 3, 3) and (F, 21, 3)) for the root, the
    sacroiliac, vl5's position and the hips' positions.
    """
    t = targets
    root = t[:, _J["HumanoidRoot"]]
    pos[:, 0] = root
    hips = np.stack([t[:, _J["l_hip"]] - root, t[:, _J["r_hip"]] - root], axis=1)
    g_pelvis = kabsch(off[[_J["l_hip"], _J["r_hip"]]], hips)
    aim = minimal_rotation(g_pelvis @ off[_J["vl5"]], t[:, _J["vl5"]] - root)
    glob[:, 0] = aim @ g_pelvis
    glob[:, 1] = g_pelvis
    pos[:, 1] = root
    pos[:, _J["vl5"]] = root + glob[:, 0] @ off[_J["vl5"]]
    for s in "lr":
        pos[:, _J[f"{s}_hip"]] = root + g_pelvis @ off[_J[f"{s}_hip"]]


def _fit_upper_torso(targets, off, rest, glob, pos) -> None:
    """The upper torso's frame at vl5, the shoulders' and the head's offsets.

    The shoulders hang rigidly from vl5 (Kabsch, offsets = their mean shape seen from vl5, a
    Procrustes mean of :data:`PROCRUSTES_ITERATIONS` rounds). The head nods on the neck, which
    LOA1 lacks: skullbase is put at the point of the torso frame that the head top keeps the most
    constant distance from (a sphere fit of the head top's path, pulled towards the mocap
    skullbase by :data:`NECK_PRIOR_WEIGHT`), so that the head top, which the objective uses,
    lands closely and the skullbase takes the residual. The skullbase joins the Kabsch fit with a
    small weight, :data:`SKULL_WEIGHT`, only so that the frame stays defined when a skeleton's
    shoulders are in line with its neck base.

    Fills ``off`` for the shoulders, skullbase and head top, ``glob`` for vl5 and ``pos`` for
    the shoulders and skullbase.
    """
    t = targets
    n_frames = t.shape[0]
    vl5_pos = pos[:, _J["vl5"]]
    shoulders = [_J["l_shoulder"], _J["r_shoulder"]]
    torso = shoulders + [_J["skullbase"]]
    weights = np.array([1.0, 1.0, SKULL_WEIGHT])
    off[_J["skullbase"]] = rest["skullbase"] - rest["vl5"]
    seen = t[:, torso] - vl5_pos[:, None]
    for _ in range(PROCRUSTES_ITERATIONS):
        g_torso = kabsch(off[torso], seen, weights)
        off[torso] = np.einsum("fji,fcj->ci", g_torso, seen) / n_frames
    g_torso = kabsch(off[torso], seen, weights)
    glob[:, _J["vl5"]] = g_torso
    head_seen = np.einsum("fji,fj->fi", g_torso, t[:, _J["head_top"]] - vl5_pos)
    skull_seen = np.einsum("fji,fj->fi", g_torso, t[:, _J["skullbase"]] - vl5_pos).mean(axis=0)
    off[_J["skullbase"]] = _sphere_centre(head_seen, skull_seen, NECK_PRIOR_WEIGHT)
    head_len = float(np.linalg.norm(head_seen - off[_J["skullbase"]], axis=-1).mean())
    off[_J["head_top"]] = _unit(rest["head_top"] - rest["skullbase"]) * head_len
    for k in torso:
        pos[:, k] = vl5_pos + g_torso @ off[k]


#: Bones with a single child, parents before children: each is aimed at its child's target.
SINGLE_CHILD_BONES = (("skullbase", "head_top"),) + tuple(
    pair for s in "lr" for pair in (
        (f"{s}_hip", f"{s}_knee"), (f"{s}_knee", f"{s}_ankle"), (f"{s}_ankle", f"{s}_midtarsal"),
        (f"{s}_midtarsal", f"{s}_toe"), (f"{s}_shoulder", f"{s}_elbow"), (f"{s}_elbow", f"{s}_wrist")))
#: LOA1 joints without children: their frames are their parents' (no rotation of their own).
END_JOINTS = ("head_top", "l_wrist", "r_wrist", "l_toe", "r_toe")


def _aim_single_child_bones(targets, off, glob, pos) -> None:
    """Aim each of :data:`SINGLE_CHILD_BONES` at its child's target by the smallest rotation
    relative to its parent (no twist added); end joints take their parent's frame.

    Fills ``glob`` for those joints and ``pos`` for their children.
    """
    for joint, child in SINGLE_CHILD_BONES:
        j, c = _J[joint], _J[child]
        parent_glob = glob[:, LOA1_PARENTS[j]]
        want = targets[:, c] - pos[:, j]
        local_want = np.einsum("fji,fj->fi", parent_glob, want)
        glob[:, j] = parent_glob @ minimal_rotation(off[c], local_want)
        pos[:, c] = pos[:, j] + glob[:, j] @ off[c]
    for end in END_JOINTS:
        e = _J[end]
        glob[:, e] = glob[:, LOA1_PARENTS[e]]
