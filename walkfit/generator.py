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




def ease(t, exponent):
    """The ease curve: progress ``u = t^e / (t^e + (1 - t)^e)`` through a phase at normalised time t.

    ``e = 1`` is uniform (u = t); larger e is slower at the ends and faster in the middle. The
    generator applies it to the swing ankle's Bézier parameter and to the arm swing.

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
    t = np.asarray(t, dtype=float)
    if np.any((t < 0) | (t > 1)) or not np.all(np.isfinite(t)):
        raise ValueError(f"ease: t must lie in [0, 1], got values in [{np.min(t)}, {np.max(t)}]")
    e = np.clip(np.asarray(exponent, dtype=float), *EASE_LIMITS)
    pt = t ** e
    return pt / (pt + (1.0 - t) ** e)


# Internal rows of the stacked z and y arrays built by _evaluate (the batch axis is last):
#   z rows: 0 root; 1-2 knee (l, r); 3-4 ankle; 5-6 midtarsal; 7-8 toe; 9-10 elbow; 11-12 wrist
#   y rows: 0 root; 1 hips; 2 vl5; 3 skullbase; 4 head top; 5 shoulders; 6-7 knee; 8-9 ankle;
#           10-11 midtarsal; 12-13 toe; 14-15 elbow; 16-17 wrist
_Z_ROW = np.array([0, 0, 0, 1, 3, 5, 7, 0, 2, 4, 6, 8, 0, 0, 0, 0, 9, 11, 0, 10, 12], dtype=np.intp)
_Y_ROW = np.array([0, 0, 1, 6, 8, 10, 12, 1, 7, 9, 11, 13, 2, 3, 4, 5, 14, 16, 5, 15, 17],
                  dtype=np.intp)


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
    y_above_hip: np.ndarray   # (6, 1, 1) heights above the hips of y rows 0-5
    upper_arm: float
    forearm: float
    x: np.ndarray     # (21,) lateral offset of every joint
    curve_wt: np.ndarray    # (16, 14) linear map vector -> Horner coefficients of both swing curves
    curve_lift_t: np.ndarray  # (16, 2) linear map lift point (z, y) -> coefficients
    curve_c: np.ndarray     # (16, 1) constant part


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
    pd, sp = limbs.pelvis_drop, limbs.spine
    above = np.array([pd, 0.0, pd + sp, pd + sp + limbs.neck, pd + sp + limbs.neck + limbs.head,
                      pd + sp - limbs.shoulder_drop])[:, None, None]
    w, lift_m, c = _curve_maps(ah)
    return _Geometry(
        limbs=limbs, thigh=limbs.thigh, shank=limbs.shank, L=L, r=KEY_REACH * L,
        dmin=abs(limbs.thigh - limbs.shank) + REACH_MARGIN * L,
        dmax=L - REACH_MARGIN * L, ah=ah, foot=foot, rho=float(np.hypot(ah, foot)),
        beta0=float(np.arctan2(ah, -foot)), hf_y=-ah / 2, hf_z=foot / 2, y_above_hip=above,
        upper_arm=limbs.upper_arm, forearm=limbs.forearm, x=rest[:, 0].copy(),
        curve_wt=np.ascontiguousarray(w.T), curve_lift_t=np.ascontiguousarray(lift_m.T),
        curve_c=c[:, None].copy(),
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

    c = coefs(np.zeros((1, 14)), np.zeros((1, 2)))[0]
    w = coefs(np.eye(14), np.zeros((14, 2))) - c
    lift_m = coefs(np.zeros((2, 14)), np.eye(2)) - c
    return w, lift_m, c


@dataclass(frozen=True)
class _FrameTable:
    """Per-frame constants for a (phase frames, frames, joints) request; Kc = K + 3 key frames.

    Shapes: (Kc, 1) per frame, (2, Kc, 1) per leg/arm and frame, so that the batch axis is last.
    """

    n_out: int
    right: np.ndarray      # (K, 1) 1.0 where the output frame belongs to the right step
    t1: np.ndarray         # (Kc, 1) phase time t in phase 1, else 0
    t3: np.ndarray         # (Kc, 1) 1 - t in phase 3, else 0
    m3: np.ndarray         # (Kc, 1) 1.0 in phase 3
    in2: np.ndarray        # (Kc, 1) bool, phase 2
    herm: np.ndarray       # (Kc, 4) cubic Hermite basis h00, h10, h01, h11 at t
    tt: np.ndarray         # (2, Kc, 1) [phase time t, arm time]
    one_minus_tt: np.ndarray
    arm_sign: np.ndarray   # (Kc, 1) +1 while the left arm swings forward, -1 back
    swing: np.ndarray      # (2, Kc, 1) 1.0 where the [left, right] leg swings
    roll: np.ndarray       # (2, Kc, 1) 1.0 where the leg rolls about its toe (right leg, phase 2)
    plant: np.ndarray      # (2, Kc, 1) 1.0 where the leg's foot is flat on the ground
    swing_r: np.ndarray    # (2, Kc, 1) swing mask of the right leg only (foot pitch in phase 3)
    ratio1: float          # n2 / n1
    ratio3: float          # n2 / n3
    kk: np.ndarray         # (1, K) arange(K)
    zrow: np.ndarray       # (Jsel, K) z row of each output joint and frame (mirrored on the right step)
    yrow: np.ndarray       # (Jsel, K)
    src: np.ndarray        # (K, Jsel) LOA1 joint whose left-step pose gives each output joint
    joints: np.ndarray     # (Jsel,)
    x: np.ndarray | None = None
    arms: bool = True      # any arm joint needed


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
    herm = np.stack([2 * t ** 3 - 3 * t ** 2 + 1, t ** 3 - 2 * t ** 2 + t, -2 * t ** 3 + 3 * t ** 2,
                     t ** 3 - t ** 2], -1)
    zeros = np.zeros_like(t)
    swing = np.stack([p1, p3]).astype(float)[:, :, None]
    roll = np.stack([zeros, p2]).astype(float)[:, :, None]
    jsel = np.arange(_N_JOINTS) if joints is None else np.array(joints, dtype=np.intp)
    src = np.where(right[:, None] > 0, _MIRROR[jsel][None, :], jsel[None, :])
    needed = set(src.ravel().tolist())
    col = lambda a: np.ascontiguousarray(a, dtype=float)[:, None]  # noqa: E731
    tt = np.stack([t, ta])[:, :, None]
    tab = _FrameTable(
        n_out=K, right=col(right), t1=col(np.where(p1, t, 0.0)),
        t3=col(np.where(p3, 1.0 - t, 0.0)), m3=col(p3), in2=p2[:, None].copy(),
        herm=herm, tt=tt, one_minus_tt=1.0 - tt,
        arm_sign=col(np.where(g >= n1, 1.0, -1.0)), swing=swing, roll=roll,
        plant=1.0 - swing - roll, swing_r=swing * np.array([0.0, 1.0])[:, None, None],
        ratio1=n2 / n1, ratio3=n2 / n3, kk=np.arange(K)[None, :],
        zrow=np.ascontiguousarray(_Z_ROW[src].T), yrow=np.ascontiguousarray(_Y_ROW[src].T),
        src=src, joints=jsel, arms=bool(needed & _ARM_SET),
    )
    for value in vars(tab).values():
        if isinstance(value, np.ndarray):
            value.flags.writeable = False
    return tab


def _evaluate(V, geo: _Geometry, tab: _FrameTable, want_angles=False):
    """Closed-form poses of the left-step-equivalent frames (plus the three key frames).

    V (B, 14) -> Zs (13, Kc, B), Ys (18, Kc, B) stacked rows (see _Z_ROW, _Y_ROW) in the left
    step's coordinates, unreachable (Kc, B) per frame, S (B,), and, if asked, a dict of limb angles.
    """
    VT = np.ascontiguousarray(V.T)                # (14, B)
    B = VT.shape[1]
    Kc = tab.t1.shape[0]
    S = VT[0]
    ang = VT[2:5] * _DEG
    A, aF, aB = ang
    e = np.minimum(np.maximum(VT[5], EASE_LIMITS[0]), EASE_LIMITS[1])
    r = geo.r
    ah = geo.ah

    # ease: u = t^e / (t^e + (1-t)^e) for the phase time and the arm time, (2, Kc, B)
    pt = tab.tt ** e
    uu = pt / (pt + tab.one_minus_tt ** e)
    u = uu[0]                                      # (Kc, B)

    # root (hip) path: pendulum about the stance ankle in single support, Hermite in double support
    sFB = np.sin(ang[1:])
    cFB = np.cos(ang[1:])
    sF, sB = sFB
    cF, cB = cFB
    theta = aF * tab.t1 - aB * tab.t3               # (Kc, B)
    zp = tab.m3 * S + r * np.sin(theta)
    yp = r * np.cos(theta)
    rs, rc = r * sFB, r * cFB
    z2, z3, y2, y3 = rs[0], S - rs[1], rc[0], rc[1]
    slope = ang[1:] * [[tab.ratio1], [tab.ratio3]]  # dtheta over phase 2, at K2 and K3
    mz = np.maximum(rc * slope, 0.0)
    my = rs * slope
    dz = z3 - z2
    norm = np.sqrt(mz[0] * mz[0] + mz[1] * mz[1])
    scale = np.where(dz > 0, np.minimum(1.0, 3.0 * dz / np.maximum(norm, 1e-300)), 0.0)
    mz = mz * scale
    zh = tab.herm @ np.stack([z2, mz[0], z3, mz[1]])
    yh = tab.herm @ np.stack([y2, -my[0], y3, my[1]])
    root_z = np.where(tab.in2, zh, zp)             # (Kc, B)
    hip_y = np.where(tab.in2, yh, yp) + ah         # (Kc, B)

    # rear foot roll about its toe base (toe at (foot, 0)); evaluated at every frame and at K3
    hz = np.concatenate([root_z, z3[None]]) - geo.foot
    hy = np.concatenate([hip_y, y3[None] + ah])
    D = np.sqrt(hz * hz + hy * hy)
    cosd = (D * D + (geo.rho * geo.rho - r * r)) / (2.0 * geo.rho * np.maximum(D, 1e-12))
    delta = np.arccos(np.minimum(np.maximum(cosd, -1.0), 1.0))
    phi_all = np.maximum(geo.beta0 - np.arctan2(hy, hz) - delta, 0.0)
    beta = geo.beta0 - phi_all
    roll_z = geo.foot + geo.rho * np.cos(beta)
    roll_y = geo.rho * np.sin(beta)
    lift = np.stack([roll_z[Kc], roll_y[Kc]])     # (2, B)
    phi3 = phi_all[Kc]

    # swing curves by Horner's rule: coefficients (4, 2 (z, y), 2 curves [left, right leg], 1, B)
    coef = (geo.curve_wt @ VT + geo.curve_lift_t @ lift + geo.curve_c).reshape(4, 2, 2, 1, B)
    sw = coef[0] + u * (coef[1] + u * (coef[2] + u * coef[3]))     # (2, 2, Kc, B)

    # ankle targets and foot pitch of both legs, (2, Kc, B)
    tz = tab.swing * sw[0] + tab.roll * roll_z[:Kc] + tab.plant * (S * [[[1.0]], [[0.0]]])
    ty = tab.swing * sw[1] + tab.roll * roll_y[:Kc] + tab.plant * ah
    phi = tab.roll * phi_all[:Kc] + tab.swing_r * (phi3 * (1.0 - u))

    # analytic two-bone IK in the sagittal plane, knee forward of the hip-ankle line
    dzl = tz - root_z
    dyl = ty - hip_y
    Draw = np.sqrt(dzl * dzl + dyl * dyl)
    Dc = np.minimum(np.maximum(Draw, geo.dmin), geo.dmax)
    unreachable = ((Draw > geo.dmax) | (Draw < geo.dmin)).any(0)     # (Kc, B)
    psid = np.arctan2(dzl, -dyl)
    th, sh = geo.thigh, geo.shank
    D2 = Dc * Dc
    psit = psid + np.arccos((D2 + (th * th - sh * sh)) / (2.0 * th * Dc))
    psis = psid - np.arccos((D2 + (sh * sh - th * th)) / (2.0 * sh * Dc))
    knee_z = root_z + th * np.sin(psit)
    knee_y = hip_y - th * np.cos(psit)
    ank_z = knee_z + sh * np.sin(psis)
    ank_y = knee_y - sh * np.cos(psis)
    cphi, sphi = np.cos(phi), np.sin(phi)
    fdz = geo.hf_y * sphi + geo.hf_z * cphi
    fdy = geo.hf_y * cphi - geo.hf_z * sphi
    mid_z = ank_z + fdz
    mid_y = ank_y + fdy
    z_rows = [root_z[None], knee_z, ank_z, mid_z, mid_z + fdz]
    y_rows = [hip_y + geo.y_above_hip, knee_y, ank_y, mid_y, mid_y + fdy]

    angles = None
    if tab.arms or want_angles:
        psi = (tab.arm_sign * A) * (uu[1] - 0.5) * [[[1.0]], [[-1.0]]]   # (2, Kc, B), [left, right]
        psif = psi + (ELBOW_REST_DEG * _DEG + ELBOW_GAIN * (psi + 0.5 * A))
        el_z = root_z + geo.upper_arm * np.sin(psi)
        el_y = y_rows[0][5] - geo.upper_arm * np.cos(psi)
        z_rows += [el_z, el_z + geo.forearm * np.sin(psif)]
        y_rows += [el_y, el_y - geo.forearm * np.cos(psif)]
        if want_angles:
            angles = dict(psit=psit, psis=psis, phi=phi, psi=psi, psif=psif)
    return np.concatenate(z_rows), np.concatenate(y_rows), unreachable, angles, S


def _assemble(Zs, Ys, S, geo, tab):
    """Output frames and joints, mirroring the right step: a (B, K, Jsel, 3) view."""
    B = Zs.shape[-1]
    out = np.empty((len(tab.joints), 3, tab.n_out, B))
    out[:, 0] = geo.x[tab.joints][:, None, None]
    out[:, 1] = Ys[tab.yrow, tab.kk]
    np.add(Zs[tab.zrow, tab.kk], tab.right * S, out=out[:, 2])
    return out.transpose(3, 2, 0, 1)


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
    Zs, Ys, bad, _, S = _evaluate(V, geo, tab)
    out = _assemble(Zs, Ys, S, geo, tab)
    unreachable = bad.any(0)
    if single:
        return out[0], unreachable[0]
    return out, unreachable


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
    Zs, Ys, bad, ang, S = _evaluate(V, geo, tab, want_angles=True)
    positions = np.ascontiguousarray(_assemble(Zs, Ys, S, geo, tab)[0])
    K = tab.n_out
    # global x-rotation angle of every joint in the left-step pose, then mirrored on the right step
    glob = np.zeros((K, _N_JOINTS))
    legs = np.stack([-ang["psit"], -ang["psis"], ang["phi"], ang["phi"], ang["phi"]], 1)  # (2, 5, Kc, 1)
    glob[:, _LEG_JOINTS] = legs[:, :, :K, 0].reshape(10, K).T
    arms = np.stack([-ang["psi"], -ang["psif"], -ang["psif"]], 1)
    glob[:, _ARM_JOINTS] = arms[:, :, :K, 0].reshape(6, K).T
    glob = np.take_along_axis(glob, tab.src, axis=1)
    local = glob.copy()
    local[:, 1:] = glob[:, 1:] - glob[:, _PARENTS[1:]]
    canonical = loa1_skeleton(geo.limbs)
    if not np.allclose(canonical.offsets, skeleton.offsets, rtol=0, atol=1e-12):
        skeleton = canonical
    return WalkCycle(
        positions=positions, local_rotations=_rotations_x(local),
        root_positions=positions[:, 0, :].copy(), key_frames=pf.key_frames,
        unreachable=bad[:K, 0].copy(), frame_rate=float(frame_rate), skeleton=skeleton,
        phase_frames=pf, attributes=attrs,
    )
