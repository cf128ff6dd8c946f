"""The procedural walk: attributes + phase frames + skeleton -> one gait cycle of LOA1 poses.

A cycle is two steps: the left step (frames ``0 .. N-1``, ``N = n1 + n2 + n3``; frame 0 is K1 with
the left leg swinging), then the right step, which is the left step mirrored (x -> -x, left and
right swapped) and moved forward by the step length, N frames later. The rules that fill in the
frames between the key frames (root path, foot roll, knee direction, arm swing, elbow flexion,
clamping) are written down in ``docs/WALK_GENERATOR.md``; the constants below are the ones it
names.

Every frame is computed in closed form (no recursion over frames), vectorised over a batch of
attribute vectors and a set of frames, so that the fitting objective can evaluate a few sampled
frames of many candidates quickly (:func:`generate_positions`). :func:`generate_cycle` builds the
full cycle with joint rotations for display and export.

All joint rotations are rotations about the x axis (every limb moves in its sagittal plane), so
positions are computed directly from the limb angles; they equal forward kinematics of the
returned rotations (the tests check this).
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from walkfit.attributes import PhaseFrames, WalkAttributes
from walkfit.skeleton import (LOA1_JOINTS, LOA1_MIRROR, LOA1_PARENTS, LimbLengths, Skeleton,
                              default_skeleton, limb_lengths, loa1_skeleton)

#: Hip-to-ankle distance of the stance leg at K1, K2, K3 and through single support, as a fraction
#: of the leg length L (a nearly straight leg: about 23 degrees of knee flexion when thigh = shank).
KEY_REACH = 0.98
#: The two-bone IK clamps the hip-ankle distance to [|thigh - shank| + eps, thigh + shank - eps],
#: eps = REACH_MARGIN * L, and flags the frame as unreachable when it had to.
REACH_MARGIN = 1e-6
#: Elbow flexion (degrees) with the upper arm at its rearmost ...
ELBOW_REST_DEG = 15.0
#: ... plus this many degrees per degree the upper arm is ahead of its rearmost angle.
ELBOW_GAIN = 0.5
#: The ease exponent is clipped to this interval inside the generator (Table 1's range is [1, 10]),
#: so that any finite vector gives finite output.
EASE_LIMITS = (1e-3, 200.0)

_DEG = np.pi / 180.0
_N_JOINTS = len(LOA1_JOINTS)
_MIRROR = np.array(LOA1_MIRROR, dtype=np.intp)
_PARENTS = np.array(LOA1_PARENTS, dtype=np.intp)
_LEG_JOINTS = slice(2, 12)     # l_hip .. r_toe, as (2 legs, 5 joints)
_ARM_JOINTS = slice(15, 21)    # l_shoulder .. r_wrist, as (2 arms, 3 joints)
_ARM_SET = frozenset(range(15, 21))


@dataclass(frozen=True)
class _Geometry:
    """Floats the generator needs from the limb lengths (see LimbLengths)."""

    limbs: LimbLengths
    thigh: float
    shank: float
    L: float
    r: float          # stance reach at the key frames
    dmin: float
    dmax: float
    ah: float         # ankle height
    foot: float
    rho: float        # ankle - toe distance
    beta0: float      # angle (from +z, in the (z, y) plane) of the flat ankle seen from the toe
    hf_y: float       # half-foot offset (ankle -> midtarsal -> toe), y and z
    hf_z: float
    pd: float
    torso_dy: np.ndarray   # (5,) heights above the root of root, sacroiliac, vl5, skullbase, head top
    shoulder_dy: float
    upper_arm: float
    forearm: float
    x: np.ndarray     # (21,) lateral offset of every joint
    curve_w: np.ndarray   # (14, 16) linear map vector -> Horner coefficients of both swing curves
    curve_lift: np.ndarray  # (2, 16) linear map lift point (z, y) -> coefficients
    curve_c: np.ndarray   # (16,) constant part


def _check_skeleton(skeleton) -> Skeleton:
    if skeleton is None:
        return default_skeleton()
    if not isinstance(skeleton, Skeleton):
        raise ValueError(f"skeleton must be an LOA1 Skeleton, got {type(skeleton).__name__}")
    return skeleton


@functools.lru_cache(maxsize=64)
def _geometry(limbs: LimbLengths) -> _Geometry:
    L = limbs.leg_length
    ah, foot = limbs.ankle_height, limbs.foot
    rest = loa1_skeleton(limbs).rest_positions()
    torso_dy = np.array([0.0, 0.0, limbs.spine, limbs.spine + limbs.neck,
                         limbs.spine + limbs.neck + limbs.head])
    w, lift_m, c = _curve_maps(ah)
    return _Geometry(
        limbs=limbs, thigh=limbs.thigh, shank=limbs.shank, L=L, r=KEY_REACH * L,
        dmin=abs(limbs.thigh - limbs.shank) + REACH_MARGIN * L,
        dmax=L - REACH_MARGIN * L, ah=ah, foot=foot, rho=float(np.hypot(ah, foot)),
        beta0=float(np.arctan2(ah, -foot)), hf_y=-ah / 2, hf_z=foot / 2, pd=limbs.pelvis_drop,
        torso_dy=torso_dy, shoulder_dy=limbs.spine - limbs.shoulder_drop,
        upper_arm=limbs.upper_arm, forearm=limbs.forearm, x=rest[:, 0].copy(),
        curve_w=w, curve_lift=lift_m, curve_c=c,
    )


def _control_points(v, lift, ah):
    """Control points of [curve 2 (left leg, phase 1), curve 1 (right leg, phase 3)] of the left step.

    v (B, 14), lift (B, 2) -> (B, 4 points, 2 (z, y), 2 curves). The stance (right) ankle of the
    left step is at z = 0; the left foot lands at z = S; the right foot's peak is at z = S.
    """
    S, H = v[:, 0], v[:, 1]
    zero = np.zeros_like(S)
    peak_l = np.stack([zero, ah + H], -1)           # peak of curve 2, above the stance ankle
    land = np.stack([S, zero + ah], -1)
    peak_r = np.stack([S, ah + H], -1)              # peak of curve 1, above the new stance ankle
    land_cp, lift_cp, peak1_cp, peak2_cp = v[:, 6:8], v[:, 8:10], v[:, 10:12], v[:, 12:14]
    curve2 = np.stack([peak_l, peak_l + peak2_cp, land + land_cp, land], 1)
    curve1 = np.stack([lift, lift + lift_cp, peak_r + peak1_cp, peak_r], 1)
    return np.stack([curve2, curve1], -1)


# Bernstein -> power basis: coefficient k = sum_j _POWER[k, j] P_j
_POWER = np.array([[1, 0, 0, 0], [-3, 3, 0, 0], [3, -6, 3, 0], [-1, 3, -3, 1]], dtype=float)


def _curve_maps(ah):
    """The swing curves' Horner coefficients are affine in (vector, lift point): find the maps."""
    def coefs(v, lift):
        cp = _control_points(v, lift, ah)                     # (B, 4, 2, 2)
        return np.einsum("kj,bjdc->bkdc", _POWER, cp).reshape(len(v), 16)

    zero_v, zero_l = np.zeros((1, 14)), np.zeros((1, 2))
    c = coefs(zero_v, zero_l)[0]
    w = coefs(np.eye(14), np.zeros((14, 2))) - c
    lift_m = coefs(np.zeros((2, 14)), np.eye(2)) - c
    for arr in (w, lift_m, c):
        arr.flags.writeable = False
    return w, lift_m, c


@dataclass(frozen=True)
class _FrameTable:
    """Per-frame constants for a (phase frames, frames, joints) request; Kc = K + 3 key frames."""

    n_out: int
    right: np.ndarray      # (K, 1) float 1.0 where the frame belongs to the right step
    t: np.ndarray          # (Kc, 1) normalised time inside the frame's phase
    t1: np.ndarray         # (Kc, 1) t in phase 1, else 0
    t3: np.ndarray         # (Kc, 1) 1 - t in phase 3, else 0
    m3: np.ndarray         # (Kc, 1) 1.0 in phase 3
    in2: np.ndarray        # (Kc, 1) bool, phase 2
    herm: np.ndarray       # (4, Kc, 1) cubic Hermite basis h00, h10, h01, h11 at t
    tt: np.ndarray         # (Kc, 2) [t, arm time]
    one_minus_tt: np.ndarray
    arm_sign: np.ndarray   # (Kc, 1) +1 while the left arm swings forward, -1 back
    swing: np.ndarray      # (Kc, 2) 1.0 where [left, right] leg swings
    roll: np.ndarray       # (Kc, 2) 1.0 where the leg rolls about its toe (right leg, phase 2)
    plant: np.ndarray      # (Kc, 2) 1.0 where the leg's foot is flat on the ground
    swing_r: np.ndarray    # (Kc, 2) swing mask of the right leg only (foot pitch in phase 3)
    ratio1: float          # n2 / n1
    ratio3: float          # n2 / n3
    kk: np.ndarray         # (K, 1) arange(K)
    jj: np.ndarray         # (K, Jsel) source joint of each output joint (mirrored on the right step)
    joints: np.ndarray     # (Jsel,)
    arms: bool             # any arm joint needed


def _check_phase_frames(phase_frames) -> PhaseFrames:
    if isinstance(phase_frames, PhaseFrames):
        return phase_frames
    try:
        n1, n2, n3 = phase_frames
    except (TypeError, ValueError):
        raise ValueError(f"phase_frames must be a PhaseFrames (n1, n2, n3), got {phase_frames!r}") from None
    return PhaseFrames(n1, n2, n3)


def _index_tuple(name, values, size, names=None):
    if values is None:
        return None
    arr = np.asarray(values)
    if names is not None and arr.dtype.kind in "US":
        lookup = {n: i for i, n in enumerate(names)}
        bad = [v for v in arr.ravel().tolist() if v not in lookup]
        if bad:
            raise ValueError(f"{name}: no joint named {bad[0]!r}; joints are {names}")
        arr = np.array([lookup[v] for v in arr.ravel().tolist()], dtype=np.intp)
    if arr.ndim != 1 or (arr.size and arr.dtype.kind not in "iu"):
        raise ValueError(f"{name} must be a 1-D sequence of integer indices in [0, {size - 1}], "
                         f"got {values!r}")
    if arr.size and (arr.min() < 0 or arr.max() >= size):
        bad = arr[(arr < 0) | (arr >= size)][0]
        raise ValueError(f"{name}: index {int(bad)} is outside [0, {size - 1}]")
    return tuple(arr.tolist())


@functools.lru_cache(maxsize=256)
def _frame_table(pf: PhaseFrames, frames: tuple | None, joints: tuple | None) -> _FrameTable:
    n1, n2, n3 = pf
    N = pf.step_frames
    F = pf.cycle_frames
    f_out = np.arange(F) if frames is None else np.array(frames, dtype=np.intp)
    K = len(f_out)
    right = (f_out >= N).astype(float)
    g = np.concatenate([f_out % N, [0, n1, n1 + n2]])   # left-step frame; + the three key frames
    p1, p2 = g < n1, (g >= n1) & (g < n1 + n2)
    p3 = ~(p1 | p2)
    t = np.where(p1, g / n1, np.where(p2, (g - n1) / n2, (g - n1 - n2) / n3))
    ta = ((g - n1) % N) / N
    h = np.stack([2 * t ** 3 - 3 * t ** 2 + 1, t ** 3 - 2 * t ** 2 + t, -2 * t ** 3 + 3 * t ** 2,
                  t ** 3 - t ** 2])
    zeros = np.zeros_like(t)
    swing = np.stack([p1, p3], -1).astype(float)
    roll = np.stack([zeros, p2], -1).astype(float)
    jsel = np.arange(_N_JOINTS) if joints is None else np.array(joints, dtype=np.intp)
    jj = np.where(right[:, None] > 0, _MIRROR[jsel][None, :], jsel[None, :])
    needed = set(jj.ravel().tolist())
    col = lambda a: np.ascontiguousarray(a, dtype=float)[:, None]  # noqa: E731
    tab = _FrameTable(
        n_out=K, right=col(right), t=col(t), t1=col(np.where(p1, t, 0.0)),
        t3=col(np.where(p3, 1.0 - t, 0.0)), m3=col(p3), in2=p2[:, None].copy(),
        herm=h[:, :, None].copy(), tt=np.stack([t, ta], -1),
        one_minus_tt=1.0 - np.stack([t, ta], -1),
        arm_sign=col(np.where(g >= n1, 1.0, -1.0)), swing=swing, roll=roll,
        plant=1.0 - swing - roll, swing_r=swing * [0.0, 1.0], ratio1=n2 / n1, ratio3=n2 / n3,
        kk=np.arange(K)[:, None], jj=jj, joints=jsel, arms=bool(needed & _ARM_SET),
    )
    for value in vars(tab).values():
        if isinstance(value, np.ndarray):
            value.flags.writeable = False
    return tab


def _evaluate(V, geo: _Geometry, tab: _FrameTable, want_angles=False):
    """Closed-form poses of the left-step-equivalent frames.

    V (B, 14) -> Z, Y (B, Kc, 21) positions in the left step's coordinates, unreachable (B, Kc)
    per frame, and (if asked) the global x-rotation angle of every joint (B, Kc, 21).
    """
    B = V.shape[0]
    Kc = tab.t.shape[0]
    c = V.T[:, :, None, None]                      # (14, B, 1, 1)
    S, H = c[0], c[1]
    A, aF, aB = c[2:5] * _DEG
    e = np.clip(c[5], *EASE_LIMITS)
    r = geo.r

    # ease: u = t^e / (t^e + (1-t)^e) for the phase time and the arm time, (B, Kc, 2)
    pt = tab.tt ** e
    uu = pt / (pt + tab.one_minus_tt ** e)
    u = uu[..., :1]
    u_arm = uu[..., 1:]

    # root (hip) path: pendulum about the stance ankle in single support, Hermite in double support
    sF, cF, sB, cB = np.sin(aF), np.cos(aF), np.sin(aB), np.cos(aB)
    theta = aF * tab.t1 - aB * tab.t3
    zp = tab.m3 * S + r * np.sin(theta)
    yp = r * np.cos(theta)
    z2, z3, y2, y3 = r * sF, S - r * sB, r * cF, r * cB
    mz0 = np.maximum(r * cF * aF * tab.ratio1, 0.0)
    mz1 = np.maximum(r * cB * aB * tab.ratio3, 0.0)
    my0 = -r * sF * aF * tab.ratio1
    my1 = r * sB * aB * tab.ratio3
    dz = z3 - z2
    norm = np.sqrt(mz0 * mz0 + mz1 * mz1)
    scale = np.where(dz > 0, np.minimum(1.0, 3.0 * dz / np.maximum(norm, 1e-300)), 0.0)
    h00, h10, h01, h11 = tab.herm
    zh = h00 * z2 + h10 * (scale * mz0) + h01 * z3 + h11 * (scale * mz1)
    yh = h00 * y2 + h10 * my0 + h01 * y3 + h11 * my1
    root_z = np.where(tab.in2, zh, zp)             # (B, Kc, 1)
    hip_y = np.where(tab.in2, yh, yp) + geo.ah     # (B, Kc, 1)

    # rear foot roll about its toe base (toe at (foot, 0)); evaluated at every frame and at K3
    hz = np.concatenate([root_z, np.broadcast_to(z3, (B, 1, 1))], 1) - geo.foot
    hy = np.concatenate([hip_y, np.broadcast_to(y3 + geo.ah, (B, 1, 1))], 1)
    D = np.sqrt(hz * hz + hy * hy)
    cosd = (D * D + (geo.rho * geo.rho - r * r)) / (2.0 * geo.rho * np.maximum(D, 1e-12))
    delta = np.arccos(np.clip(cosd, -1.0, 1.0))
    phi_all = np.maximum(geo.beta0 - np.arctan2(hy, hz) - delta, 0.0)
    ang = geo.beta0 - phi_all
    roll_z = geo.foot + geo.rho * np.cos(ang)
    roll_y = geo.rho * np.sin(ang)
    phi_roll, phi3 = phi_all[:, :Kc], phi_all[:, Kc:]
    lift = np.concatenate([roll_z[:, Kc, :], roll_y[:, Kc, :]], -1)   # (B, 2)

    # swing curves: Horner coefficients (B, 4, 2 (z, y), 2 curves [left leg, right leg])
    coef = (V @ geo.curve_w + lift @ geo.curve_lift + geo.curve_c).reshape(B, 4, 2, 1, 2)
    c0, c1, c2, c3 = coef[:, 0], coef[:, 1], coef[:, 2], coef[:, 3]      # (B, 2, 1, 2)
    sw = c0 + u[:, None] * (c1 + u[:, None] * (c2 + u[:, None] * c3))   # (B, 2, Kc, 2)
    swz, swy = sw[:, 0], sw[:, 1]

    # ankle targets and foot pitch of both legs, (B, Kc, 2)
    tz = tab.swing * swz + tab.roll * roll_z[:, :Kc] + tab.plant * (S * [1.0, 0.0])
    ty = tab.swing * swy + tab.roll * roll_y[:, :Kc] + tab.plant * geo.ah
    phi = tab.roll * phi_roll + tab.swing_r * (phi3 * (1.0 - u))

    # analytic two-bone IK in the sagittal plane, knee forward of the hip-ankle line
    dzl = tz - root_z
    dyl = ty - hip_y
    Draw = np.sqrt(dzl * dzl + dyl * dyl)
    Dc = np.minimum(np.maximum(Draw, geo.dmin), geo.dmax)
    unreachable = ((Draw > geo.dmax) | (Draw < geo.dmin)).any(-1)      # (B, Kc)
    psid = np.arctan2(dzl, -dyl)
    t2, s2 = geo.thigh * geo.thigh, geo.shank * geo.shank
    D2 = Dc * Dc
    alpha = np.arccos((D2 + (t2 - s2)) / (2.0 * geo.thigh * Dc))
    beta = np.arccos((D2 + (s2 - t2)) / (2.0 * geo.shank * Dc))
    psit = psid + alpha
    psis = psid - beta
    knee_z = root_z + geo.thigh * np.sin(psit)
    knee_y = hip_y - geo.thigh * np.cos(psit)
    ank_z = knee_z + geo.shank * np.sin(psis)
    ank_y = knee_y - geo.shank * np.cos(psis)
    cphi, sphi = np.cos(phi), np.sin(phi)
    fdz = geo.hf_y * sphi + geo.hf_z * cphi
    fdy = geo.hf_y * cphi - geo.hf_z * sphi
    mid_z, mid_y = ank_z + fdz, ank_y + fdy
    hipz2 = np.broadcast_to(root_z, knee_z.shape)
    hipy2 = np.broadcast_to(hip_y, knee_z.shape)

    Z = np.empty((B, Kc, _N_JOINTS))
    Y = np.empty((B, Kc, _N_JOINTS))
    root_y = hip_y + geo.pd
    Z[:, :, 0:2] = root_z
    Z[:, :, 12:15] = root_z
    Y[:, :, 0:2] = root_y
    Y[:, :, 12:15] = root_y + geo.torso_dy[2:]
    Z[:, :, _LEG_JOINTS] = np.stack([hipz2, knee_z, ank_z, mid_z, mid_z + fdz], -1).reshape(B, Kc, 10)
    Y[:, :, _LEG_JOINTS] = np.stack([hipy2, knee_y, ank_y, mid_y, mid_y + fdy], -1).reshape(B, Kc, 10)

    want_arms = tab.arms or want_angles
    if want_arms:
        psi_l = tab.arm_sign * A * (u_arm - 0.5)                  # (B, Kc, 1)
        psi = psi_l * [1.0, -1.0]                                  # (B, Kc, 2)
        psif = psi + (ELBOW_REST_DEG * _DEG + ELBOW_GAIN * (psi + 0.5 * A))
        sh_y = root_y + geo.shoulder_dy
        el_z = root_z + geo.upper_arm * np.sin(psi)
        el_y = sh_y - geo.upper_arm * np.cos(psi)
        wr_z = el_z + geo.forearm * np.sin(psif)
        wr_y = el_y - geo.forearm * np.cos(psif)
        Z[:, :, _ARM_JOINTS] = np.stack([np.broadcast_to(root_z, el_z.shape), el_z, wr_z],
                                        -1).reshape(B, Kc, 6)
        Y[:, :, _ARM_JOINTS] = np.stack([np.broadcast_to(sh_y, el_z.shape), el_y, wr_y],
                                        -1).reshape(B, Kc, 6)
    else:
        Z[:, :, _ARM_JOINTS] = 0.0
        Y[:, :, _ARM_JOINTS] = 0.0

    angles = None
    if want_angles:
        angles = np.zeros((B, Kc, _N_JOINTS))
        legs = np.stack([-psit, -psis, phi, phi, phi], -1).reshape(B, Kc, 10)
        angles[:, :, _LEG_JOINTS] = legs
        angles[:, :, _ARM_JOINTS] = np.stack([-psi, -psif, -psif], -1).reshape(B, Kc, 6)
    return Z, Y, unreachable, angles, S


def _as_vectors(vectors):
    V = np.asarray(vectors, dtype=float)
    single = V.ndim == 1
    if single:
        V = V[None, :]
    if V.ndim != 2 or V.shape[1] != 14:
        raise ValueError(f"vectors must have shape (14,) or (B, 14), got {np.shape(vectors)}")
    if not np.isfinite(V).all():
        from walkfit.attributes import VECTOR_NAMES
        b, i = np.argwhere(~np.isfinite(V))[0]
        raise ValueError(f"vectors[{b}] has {VECTOR_NAMES[i]} = {V[b, i]!r}; every component "
                         "must be finite")
    return V, single


@functools.lru_cache(maxsize=64)
def _geometry_of_skeleton(skeleton: Skeleton) -> _Geometry:
    return _geometry(limb_lengths(skeleton))


@functools.lru_cache(maxsize=1)
def _default_geometry() -> _Geometry:
    return _geometry(LimbLengths.default())


def _geometry_of(skeleton) -> _Geometry:
    if skeleton is None:
        return _default_geometry()
    return _geometry_of_skeleton(_check_skeleton(skeleton))


def generate_positions(vectors, phase_frames, skeleton=None, frames=None, joints=None):
    """World joint positions of selected frames and joints, for one or a batch of vectors.

    Only the requested frames are posed (plus the key frames K1, K2, K3 of the left step, for the
    reach check) and only the requested joints are returned. This is the fitting objective's hot
    path.

    Parameters
    ----------
    vectors : array_like, shape (14,) or (B, 14)
        Attribute vectors in :data:`walkfit.attributes.VECTOR_NAMES` order. Any finite values are
        accepted (out-of-range ones give a finite, possibly odd walk); NaN or inf raise ValueError.
    phase_frames : PhaseFrames or (n1, n2, n3)
    skeleton : Skeleton, optional
        An LOA1 skeleton (default :func:`walkfit.skeleton.default_skeleton`); its limb lengths are
        used (:func:`walkfit.skeleton.limb_lengths`).
    frames : sequence of int, optional
        Cycle frame indices in ``[0, 2 (n1 + n2 + n3))``, any order, repeats allowed (default all).
    joints : sequence of int or str, optional
        LOA1 joint indices or names (default all 21).

    Returns
    -------
    positions : ndarray, shape (B, K, Jsel, 3), or (K, Jsel, 3) for a single vector
        World positions in metres.
    unreachable : ndarray of bool, shape (B,), or a bool scalar for a single vector
        True where a reach had to be clamped in a returned frame or at a key frame.

    Examples
    --------
    >>> from walkfit.attributes import default_attributes, PhaseFrames
    >>> v = default_attributes().to_vector()
    >>> pos, bad = generate_positions(v, PhaseFrames(26, 13, 26), frames=[0, 12, 24],
    ...                               joints=["l_ankle", "r_ankle"])
    >>> pos.shape, bool(bad)
    ((3, 2, 3), False)
    >>> pos, bad = generate_positions(np.stack([v, v]), PhaseFrames(26, 13, 26))
    >>> pos.shape, bad.shape
    ((2, 130, 21, 3), (2,))
    """
    V, single = _as_vectors(vectors)
    pf = _check_phase_frames(phase_frames)
    geo = _geometry_of(skeleton)
    F = pf.cycle_frames
    ftuple = _index_tuple("frames", frames, F)
    jtuple = _index_tuple("joints", joints, _N_JOINTS, LOA1_JOINTS)
    tab = _frame_table(pf, ftuple, jtuple)
    Z, Y, bad, _, S = _evaluate(V, geo, tab)
    out = _assemble(Z, Y, S, geo, tab)
    unreachable = bad.any(-1)
    if single:
        return out[0], unreachable[0]
    return out, unreachable


def _assemble(Z, Y, S, geo, tab):
    """Pick the output frames and joints, mirroring the right step: (B, K, Jsel, 3)."""
    K = tab.n_out
    B = Z.shape[0]
    out = np.empty((B, K, len(tab.joints), 3))
    out[..., 0] = geo.x[tab.joints]
    out[..., 1] = Y[:, tab.kk, tab.jj]
    out[..., 2] = Z[:, tab.kk, tab.jj] + tab.right * S
    return out


@dataclass(frozen=True, eq=False)
class WalkCycle:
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

    @property
    def n_frames(self) -> int:
        """Frames in the cycle, F."""
        return self.positions.shape[0]

    @property
    def duration(self) -> float:
        """Length of the cycle in seconds."""
        return self.n_frames / self.frame_rate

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


def generate_cycle(attributes, phase_frames, skeleton=None, frame_rate=120.0) -> WalkCycle:
    """Generate one full gait cycle with positions, rotations and key frames.

    Parameters
    ----------
    attributes : WalkAttributes or array_like of shape (14,)
    phase_frames : PhaseFrames or (n1, n2, n3)
    skeleton : Skeleton, optional
        An LOA1 skeleton (default :func:`walkfit.skeleton.default_skeleton`).
    frame_rate : float
        Frames per second, in (0, 10000].

    Returns
    -------
    WalkCycle

    Examples
    --------
    >>> from walkfit.attributes import default_attributes, PhaseFrames
    >>> cycle = generate_cycle(default_attributes(), PhaseFrames(26, 13, 26))
    >>> cycle.positions.shape, cycle.key_frames["K2_left"], cycle.any_unreachable
    ((130, 21, 3), 26, False)
    """
    if isinstance(attributes, WalkAttributes):
        attrs = attributes
    else:
        attrs = WalkAttributes.from_vector(attributes)
    if isinstance(frame_rate, bool) or not isinstance(frame_rate, (int, float, np.integer, np.floating)) \
            or not np.isfinite(frame_rate) or not 0 < frame_rate <= 10000:
        raise ValueError(f"frame_rate = {frame_rate!r} is outside (0, 10000] frames per second")
    pf = _check_phase_frames(phase_frames)
    skeleton = _check_skeleton(skeleton)
    geo = _geometry_of(skeleton)
    V = attrs.to_vector()[None, :]
    tab = _frame_table(pf, None, None)
    Z, Y, bad, angles, S = _evaluate(V, geo, tab, want_angles=True)
    positions = _assemble(Z, Y, S, geo, tab)[0]
    K = tab.n_out
    right = tab.right[:, 0] > 0
    glob = angles[0, :K]
    glob = np.where(right[:, None], glob[:, _MIRROR], glob)
    local = glob.copy()
    local[:, 1:] = glob[:, 1:] - glob[:, _PARENTS[1:]]
    canonical = loa1_skeleton(geo.limbs)
    if not np.allclose(canonical.offsets, skeleton.offsets, rtol=0, atol=1e-12):
        skeleton = canonical
    return WalkCycle(
        positions=positions, local_rotations=_rotations_x(local),
        root_positions=positions[:, 0, :].copy(), key_frames=pf.key_frames,
        unreachable=bad[0, :K].copy(), frame_rate=float(frame_rate), skeleton=skeleton,
        phase_frames=pf, attributes=attrs,
    )
