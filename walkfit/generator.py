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
returned rotations (the tests check this). The skeleton's lateral limb offsets (knees and ankles
nearer the midline than the hips, elbows and wrists further out than the shoulders) are therefore
constant: each joint keeps its rest x, and the sagittal two-bone IK, the stance reach and the arm
swing work with the segments' sagittal projections. Leg angles (forward and backward angle) are
those of the sagittal projection of hip -> ankle with the vertical; the arm angle is that of
shoulder -> elbow.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from walkfit.attributes import PhaseFrames, WalkAttributes
from walkfit.skeleton import (LOA1_JOINTS, LOA1_MIRROR, LOA1_PARENTS, LimbLengths, Skeleton,
                              default_skeleton, limb_lengths, loa1_skeleton)

#: Sagittal hip-to-ankle distance of the stance leg at K1, K2, K3 and through single support, as a
#: fraction of the sagittal leg length (:attr:`~walkfit.skeleton.LimbLengths.sagittal_leg_length`;
#: a nearly straight leg: about 23 degrees of knee flexion when thigh = shank).
KEY_REACH = 0.98
#: The two-bone IK clamps the sagittal hip-ankle distance to [|t - s| + eps, t + s - eps] (t, s the
#: sagittal thigh and shank, eps = REACH_MARGIN * (t + s)) and flags the frame when it had to.
REACH_MARGIN = 1e-6
#: Centre of the arm swing (degrees from the vertical, forward positive): each upper arm swings
#: through A about this angle, so it goes further back than forward, as in real walks. The mean
#: upper-arm angle is behind the vertical in all 8 CMU walking trials of ../shared (-1.5 to -11.3
#: degrees, median -5.9; ``python scripts/arm_swing.py``).
ARM_CENTRE_DEG = -6.0
#: Elbow flexion (degrees) with the upper arm at its rearmost ...
ELBOW_REST_DEG = 15.0
#: ... plus this many degrees per degree the upper arm is ahead of its rearmost angle.
ELBOW_GAIN = 0.5
#: The ease exponent is clipped to this interval inside the generator (Table 1's range is [1, 10]),
#: so that any finite vector gives finite output.
EASE_LIMITS = (1e-3, 200.0)
#: Batches are evaluated in chunks of this many vectors (the temporaries then stay in cache).
BATCH_CHUNK = 128

_DEG = np.pi / 180.0
_N_JOINTS = len(LOA1_JOINTS)
_MIRROR = np.array(LOA1_MIRROR, dtype=np.intp)
_PARENTS = np.array(LOA1_PARENTS, dtype=np.intp)
_ARM_SET = frozenset(range(15, 21))   # l_shoulder .. r_wrist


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


# Planar forward kinematics of the 10 limb segments, rows
#   0-1 thigh l, r; 2-3 shank l, r; 4-5 half foot l, r; 6-7 upper arm l, r; 8-9 forearm l, r.
# Each segment has an angle a (the joint's global rotation is Rx(-a)) and a rest vector (oz, oy);
# its world (z, y) vector is (oz cos a - oy sin a, oy cos a + oz sin a). Every output row is a base
# (root z; hip height) plus a constant height plus a sum of segment vectors (_FK_ROWS), 18 rows:
#   0 root, 1 hips, 2 vl5, 3 skullbase, 4 head top, 5 shoulders, 6-7 knee l, r, 8-9 ankle,
#   10-11 midtarsal, 12-13 toe, 14-15 elbow, 16-17 wrist.
_ROW = np.array([0, 0, 1, 6, 8, 10, 12, 1, 7, 9, 11, 13, 2, 3, 4, 5, 14, 16, 5, 15, 17], dtype=np.intp)
_FK_ROWS = np.zeros((18, 10))
for _side in (0, 1):
    _FK_ROWS[6 + _side, [0 + _side]] = 1                       # knee = thigh
    _FK_ROWS[8 + _side, [0 + _side, 2 + _side]] = 1            # ankle = thigh + shank
    _FK_ROWS[10 + _side, [0 + _side, 2 + _side, 4 + _side]] = 1
    _FK_ROWS[12 + _side, [0 + _side, 2 + _side]] = 1
    _FK_ROWS[12 + _side, 4 + _side] = 2                       # toe = two half feet
    _FK_ROWS[14 + _side, 6 + _side] = 1                       # elbow = upper arm
    _FK_ROWS[16 + _side, [6 + _side, 8 + _side]] = 1          # wrist = upper arm + forearm
_FK_ROWS.flags.writeable = False


@dataclass(frozen=True)
class _Geometry:
    """Numbers the generator needs from the limb lengths (see LimbLengths)."""

    limbs: LimbLengths
    thigh: float
    shank: float
    r: float          # stance reach at the key frames and through single support
    dmin: float
    dmax: float
    ah: float         # ankle height
    foot: float
    rho: float        # ankle - toe distance
    beta0: float      # angle (from +z, in the (z, y) plane) of the flat ankle seen from the toe
    roll_c: float     # rho^2 - r^2
    ik_c1: np.ndarray     # (2, 1, 1, 1) law of cosines: cos = D c1 + c2 / D, for [hip, ankle] angle
    ik_c2: np.ndarray
    seg_m: np.ndarray     # (10, 2 (y, z), 2 (cos, sin)) rest vector of every segment as a matrix
    fk_const: np.ndarray  # (2, 18, 1) constant [height above the hips, 0] of every output row
    x: np.ndarray     # (21,) lateral offset of every joint
    fk_memo: dict     # rows.tobytes() -> _fk_rows of those rows (filled on use)
    curve_aug: np.ndarray   # (16, 17) affine map [vector, lift z, lift y, 1] -> Horner coefficients


def _check_skeleton(skeleton) -> Skeleton:
    if skeleton is None:
        return default_skeleton()
    if not isinstance(skeleton, Skeleton):
        raise ValueError(f"skeleton must be an LOA1 Skeleton, got {type(skeleton).__name__}")
    return skeleton


@functools.lru_cache(maxsize=64)
def _geometry(limbs: LimbLengths) -> _Geometry:
    # the limbs swing about x, so every segment's lateral component is constant: the sagittal
    # (y, z) geometry uses the projected segment lengths (bone lengths stay exact)
    L = limbs.sagittal_leg_length
    th, sh = limbs.sagittal_thigh, limbs.sagittal_shank
    ah, foot = limbs.ankle_height, limbs.foot
    rest = loa1_skeleton(limbs).rest_positions()
    pd, sp = limbs.pelvis_drop, limbs.spine
    shoulder = pd + sp - limbs.shoulder_drop
    above = np.array([pd, 0.0, pd + sp, pd + sp + limbs.neck, pd + sp + limbs.neck + limbs.head,
                      shoulder])[:, None, None]
    ua, fa = limbs.sagittal_upper_arm, limbs.sagittal_forearm
    oz = np.array([0, 0, 0, 0, foot / 2, foot / 2, 0, 0, 0, 0])
    oy = -np.array([th, th, sh, sh, ah / 2, ah / 2, ua, ua, fa, fa])
    seg_m = np.stack([np.stack([oy, oz], -1), np.stack([oz, -oy], -1)], 1)   # [y, z] x [cos, sin]
    const_y = np.zeros(18)
    const_y[:6] = above[:, 0, 0]
    const_y[14:] = shoulder
    fk_const = np.stack([const_y, np.zeros(18)])[:, :, None]
    r = KEY_REACH * L
    w, lift_m, c = _curve_maps(ah)
    geo = _Geometry(
        limbs=limbs, thigh=th, shank=sh, r=r, dmin=abs(th - sh) + REACH_MARGIN * L,
        dmax=L - REACH_MARGIN * L, ah=ah, foot=foot, rho=float(np.hypot(ah, foot)),
        beta0=float(np.arctan2(ah, -foot)), roll_c=float(ah * ah + foot * foot - r * r),
        ik_c1=np.array([1 / (2 * th), 1 / (2 * sh)])[:, None, None, None],
        ik_c2=np.array([(th * th - sh * sh) / (2 * th), (sh * sh - th * th) / (2 * sh)])[:, None, None, None],
        seg_m=seg_m, fk_const=fk_const, fk_memo={}, x=rest[:, 0].copy(),
        curve_aug=np.concatenate([w.T, lift_m.T, c[:, None]], axis=1),
    )
    for value in vars(geo).values():
        if isinstance(value, np.ndarray):
            value.flags.writeable = False
    return geo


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
    """Per-frame constants for a (phase frames, frames, joints) request.

    Shapes: (K, 1) per frame, (2, K, 1) per leg/arm and frame, so that the batch axis is last.
    """

    n_out: int
    right: np.ndarray      # (K, 1) 1.0 where the output frame belongs to the right step
    theta_t: np.ndarray    # (K, 2): theta = theta_t @ [aF, aB] (pendulum angle in single support)
    m3: np.ndarray         # (K, 1) 1.0 in phase 3
    has2: bool             # any frame in phase 2
    idx2: np.ndarray       # indices of the phase-2 frames
    herm2: np.ndarray      # (4, n2, 1) cubic Hermite basis h00, h10, h01, h11 at the phase-2 frames
    herm2_rows: tuple      # the same as Python floats, (h00, h10, h01, h11) per phase-2 frame
    tt: np.ndarray         # (2, K, 1) [phase time t, arm time]
    odds_tt: np.ndarray    # (2, K, 1) (1 - t) / t (inf at t = 0), for the ease in one power
    arm_sign: np.ndarray   # (2, K, 1) [+1, -1] while the left arm swings forward, [-1, +1] back
    swing: np.ndarray      # (2, K, 1) bool where the [left, right] leg swings
    roll: np.ndarray       # (2, K, 1) bool where the leg rolls about its toe (right leg, phase 2)
    npitch: np.ndarray     # (2, K, 1) -1.0 where the foot pitch follows the swing (right leg, phase 3)
    ratio1: float          # n2 / n1
    ratio3: float          # n2 / n3
    rows: np.ndarray       # (R,) the FK rows the output joints need (see _FK_ROWS), sorted
    flat: np.ndarray       # (K * Jsel,) flat (row in `rows`, frame) index of each output frame
                           # and joint, in (frame, joint) order (mirrored on the right step)
    src: np.ndarray        # (K, Jsel) LOA1 joint whose left-step pose gives each output joint
    joints: np.ndarray     # (Jsel,)
    arms: bool             # any arm joint needed
    knees: bool            # any knee row needed (else the legs need no angles, see _evaluate)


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
    g = f_out % N                                     # the frame in the left step
    p1, p2 = g < n1, (g >= n1) & (g < n1 + n2)
    p3 = ~(p1 | p2)
    t = np.where(p1, g / n1, np.where(p2, (g - n1) / n2, (g - n1 - n2) / n3))
    ta = ((g - n1) % N) / N
    herm = np.stack([2 * t ** 3 - 3 * t ** 2 + 1, t ** 3 - 2 * t ** 2 + t, -2 * t ** 3 + 3 * t ** 2,
                     t ** 3 - t ** 2], -1)
    jsel = np.arange(_N_JOINTS) if joints is None else np.array(joints, dtype=np.intp)
    src = np.where(right[:, None] > 0, _MIRROR[jsel][None, :], jsel[None, :])
    needed = set(src.ravel().tolist())
    rows = np.unique(_ROW[src])
    row_pos = np.zeros(len(_FK_ROWS), dtype=np.intp)
    row_pos[rows] = np.arange(len(rows))
    tt = np.stack([t, ta])[:, :, None]
    sign = np.where(g >= n1, 1.0, -1.0)
    tab = _FrameTable(
        n_out=K, right=right[:, None], m3=p3.astype(float)[:, None],
        theta_t=np.stack([np.where(p1, t, 0.0), -np.where(p3, 1.0 - t, 0.0)], -1),
        has2=bool(p2.any()), idx2=np.flatnonzero(p2),
        herm2=herm[p2].T[:, :, None].copy(), herm2_rows=tuple(map(tuple, herm[p2].tolist())), tt=tt,
        odds_tt=np.divide(1.0 - tt, tt, out=np.full_like(tt, np.inf), where=tt > 0),
        arm_sign=np.stack([sign, -sign])[:, :, None],
        swing=np.stack([p1, p3])[:, :, None], roll=np.stack([np.zeros_like(p2), p2])[:, :, None],
        npitch=-np.stack([np.zeros(K), p3.astype(float)])[:, :, None],
        ratio1=n2 / n1, ratio3=n2 / n3,
        rows=rows, flat=(row_pos[_ROW[src]] * K + np.arange(K)[:, None]).ravel(),
        src=src, joints=jsel, arms=bool(needed & _ARM_SET), knees=bool(np.isin(rows, (6, 7)).any()),
    )
    for value in vars(tab).values():
        if isinstance(value, np.ndarray):
            value.flags.writeable = False
    return tab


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
def _table_for_keys(pf: PhaseFrames, fkey, jkey) -> _FrameTable:
    return _frame_table(pf, _index_tuple("frames", _from_key(fkey), pf.cycle_frames),
                        _index_tuple("joints", _from_key(jkey), _N_JOINTS, LOA1_JOINTS))


class _ScalarMath:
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


def _roll(hz, hy, geo, xp):
    """Rear foot roll about its toe base: the hip at (hz, hy) from the toe -> (pitch, ankle z, y).

    The foot stays flat while the flat-foot ankle is within r = KEY_REACH * (sagittal leg length)
    of the hip (sagittally); beyond that it
    rolls just enough to keep that distance (the ankle on the circle of radius rho about the toe);
    beyond rho + r it points the ankle straight at the hip.
    """
    D = xp.hypot(hz, hy)
    cosd = (D * D + geo.roll_c) / ((2.0 * geo.rho) * xp.maximum(D, 1e-12))
    delta = xp.arccos(xp.minimum(xp.maximum(cosd, -1.0), 1.0))
    phi = xp.maximum(geo.beta0 - xp.arctan2(hy, hz) - delta, 0.0)
    beta = geo.beta0 - phi
    return phi, geo.foot + geo.rho * xp.cos(beta), geo.rho * xp.sin(beta)


def _per_vector(S, H, aF, aB, geo, tab, xp):
    """Per-vector constants of the left step (floats with _ScalarMath, (B,) arrays with numpy)."""
    r, ah = geo.r, geo.ah
    sF, cF, sB, cB = xp.sin(aF), xp.cos(aF), xp.sin(aB), xp.cos(aB)
    z2, z3, y2, y3 = r * sF, S - r * sB, r * cF, r * cB      # hip at K2 and K3, above ankle height
    mz0 = xp.maximum(r * cF * aF * tab.ratio1, 0.0)           # hip velocity at K2, K3 (phase-2 time)
    mz1 = xp.maximum(r * cB * aB * tab.ratio3, 0.0)
    my0 = -r * sF * aF * tab.ratio1
    my1 = r * sB * aB * tab.ratio3
    dz = z3 - z2
    norm = xp.sqrt(mz0 * mz0 + mz1 * mz1)                     # Fritsch-Carlson: monotone when dz > 0
    scale = xp.where(dz > 0, xp.minimum(1.0, 3.0 * dz / xp.maximum(norm, 1e-300)), 0.0)
    phi3, lift_z, lift_y = _roll(z3 - geo.foot, y3 + ah, geo, xp)   # rear foot at K3: lift-off
    # reach at the key frames: K1 swing ankle at the peak; K2 front foot; K3 rear foot at lift-off
    d1 = xp.maximum(r - H, H - r)
    d2 = xp.hypot(S - z2, y2)
    d3 = xp.hypot(z3 - lift_z, y3 + ah - lift_y)
    key_bad = ((d1 < geo.dmin) | (d1 > geo.dmax) | (d2 > geo.dmax) | (d2 < geo.dmin)
               | (d3 > geo.dmax) | (d3 < geo.dmin))
    return (z2, mz0 * scale, z3, mz1 * scale, y2 + ah, my0, y3 + ah, my1), phi3, lift_z, lift_y, key_bad


def _vector_part(V, geo: _Geometry, tab: _FrameTable):
    """The per-vector constants of a batch V (B, 14), computed once for all its chunks.

    -> (S, A, aFB (2, B), e, dbl, phi3, aug (17, B), key_bad): step length, arm angle (rad),
    leg angles (rad), ease exponent, the poses at the requested double-support frames
    (:func:`_double_support`, or None), the rear-foot pitch at K3, the input of the affine map to
    the swing curves' coefficients (applied per chunk), and the key-frame reach failures. Python
    floats for B = 1.
    """
    B = V.shape[0]
    # One vector takes the batch arithmetic with B = 1, except for the per-vector constants and
    # the rear-foot roll, computed with Python floats (_ScalarMath) in the same order and with
    # the same bits as the batch's arrays (much faster than numpy calls on one-element arrays).
    # So a row's output does not depend on the batch it is in (tests/test_generator.py checks).
    if B == 1:
        vals = V[0].tolist()
        S, H, A, aF, aB, e = vals[:6]
        A, aF, aB = A * _DEG, aF * _DEG, aB * _DEG
        e = np.array([min(max(e, EASE_LIMITS[0]), EASE_LIMITS[1])])   # an array, as in a batch
        (z2, mz0, z3, mz1, y2, my0, y3, my1), phi3, lift_z, lift_y, key_bad = _per_vector(
            S, H, aF, aB, geo, tab, _ScalarMath)
        aFB = np.array([[aF], [aB]])
        dbl = _double_support((z2, mz0, z3, mz1, y2, my0, y3, my1), geo, tab)
        aug = np.array(vals + [lift_z, lift_y, 1.0])[:, None]
        return S, A, aFB, e, dbl, phi3, aug, key_bad
    VT = np.ascontiguousarray(V.T)            # (14, B)
    aFB = VT[3:5] * _DEG                      # (2, B)
    A = VT[2] * _DEG
    S = VT[0]
    e = np.minimum(np.maximum(VT[5], EASE_LIMITS[0]), EASE_LIMITS[1])
    herm_p, phi3, lift_z, lift_y, key_bad = _per_vector(S, VT[1], aFB[0], aFB[1], geo, tab, np)
    dbl = _double_support(herm_p, geo, tab)
    aug = np.concatenate([VT, lift_z[None], lift_y[None], np.ones((1, B))])
    return S, A, aFB, e, dbl, phi3, aug, key_bad


_FLOAT_ROLLS = 4   # one vector's phase-2 frames computed with floats, at most (see below)


def _double_support(herm_p, geo, tab):
    """Root path and rear-foot roll at the requested double-support (phase-2) frames, per vector.

    herm_p = (z2, mz0, z3, mz1, y2, my0, y3, my1), the Hermite end points and tangents of the
    root path (floats for one vector, (B,) arrays for a batch) -> (5 [root z, hip y, rear ankle
    z, rear ankle y, minus the rear-foot pitch], n2, B), or None without phase-2 frames. One
    vector's Hermite sums and rolls are Python floats, in the batch's order (the same bits), for
    a few frames; for more (a full cycle has 2 n2), numpy calls on (n2, 1) arrays are faster.
    """
    if not tab.has2:
        return None
    z2, mz0, z3, mz1, y2, my0, y3, my1 = herm_p
    if isinstance(z2, float) and len(tab.herm2_rows) <= _FLOAT_ROLLS:
        out = []
        for h0, h1, h2, h3 in tab.herm2_rows:
            root_z = h0 * z2 + h1 * mz0 + h2 * z3 + h3 * mz1
            hip_y = h0 * y2 + h1 * my0 + h2 * y3 + h3 * my1
            phi, roll_z, roll_y = _roll(root_z - geo.foot, hip_y, geo, _ScalarMath)
            out.append((root_z, hip_y, roll_z, roll_y, -phi))
        return np.array(out).T[:, :, None]
    h0, h1, h2, h3 = tab.herm2
    root_z = h0 * z2 + h1 * mz0 + h2 * z3 + h3 * mz1          # (n2, B)
    hip_y = h0 * y2 + h1 * my0 + h2 * y3 + h3 * my1
    phi, roll_z, roll_y = _roll(root_z - geo.foot, hip_y, geo, np)
    return np.stack([root_z, hip_y, roll_z, roll_y, np.negative(phi, out=phi)])


def _chunk(part, b0, b1):
    """Columns b0:b1 of a batch's _vector_part (B > 1)."""
    S, A, aFB, e, dbl, phi3, aug, key_bad = part
    return (S[b0:b1], A[b0:b1], aFB[:, b0:b1], e[b0:b1],
            None if dbl is None else dbl[:, :, b0:b1], phi3[b0:b1], aug[:, b0:b1], key_bad[b0:b1])


def _chunks(V, geo, tab, relative=False):
    """Evaluate a batch in chunks of at most BATCH_CHUNK vectors (the temporaries then stay in
    cache: several times faster than one big batch), the per-vector constants once for all.

    Yields (b0, b1, yz, unreachable (b1 - b0,), S) per chunk (see _evaluate).
    """
    part = _vector_part(V, geo, tab)
    B = V.shape[0]
    for b0 in range(0, max(B, 1), BATCH_CHUNK):
        b1 = min(b0 + BATCH_CHUNK, B)
        yz, bad, key_bad, S, _ = _evaluate(part if b1 - b0 == B else _chunk(part, b0, b1), geo,
                                           tab, relative=relative)
        yield b0, b1, yz, bad.any(0) | key_bad, S


def _evaluate(part, geo: _Geometry, tab: _FrameTable, want_angles=False, relative=False):
    """Closed-form poses of the requested frames, in the left step's coordinates.

    part (_vector_part of B vectors) -> yz (2 (y, z), R rows, K, B) (rows ``tab.rows`` of
    _FK_ROWS), unreachable (K, B) per frame, key_bad (B,) reach failures at the key frames, S (B,),
    and, if asked, the segment angles (10, K, B). With ``relative``, yz is relative to the root
    (row 0) instead, which then holds for the right step too (its forward shift S cancels).
    """
    S, A, aFB, e, dbl, phi3, aug, key_bad = part
    B = aFB.shape[1]
    if B == 1:   # two equal columns: BLAS's product with one column (dgemv) rounds differently
        coef = (geo.curve_aug @ np.concatenate([aug, aug], axis=1))[:, :1]   # from dgemm's
    else:
        coef = geo.curve_aug @ np.ascontiguousarray(aug)
    r = geo.r

    # ease: u = t^e / (t^e + (1-t)^e) for the phase time and the arm time, (2, K, B)
    # (as 1 / (1 + ((1 - t) / t)^e): one power instead of two; 1 at t = 1, 0 at t = 0)
    uu = tab.odds_tt ** e
    uu += 1.0
    np.divide(1.0, uu, out=uu)
    u = uu[0]                                      # (K, B)

    # root (hip) path: pendulum about the stance ankle in single support, Hermite in double support
    # (the double-support frames' come from _vector_part)
    theta = tab.theta_t @ aFB                      # (K, B)
    root_z = tab.m3 * S + r * np.sin(theta)
    hip_y = r * np.cos(theta) + geo.ah
    if tab.has2:
        root_z[tab.idx2] = dbl[0]
        hip_y[tab.idx2] = dbl[1]

    # swing curves by Horner's rule: coefficients (4, 2 (z, y), 2 curves [left, right leg], 1, B)
    coef = coef.reshape(4, 2, 2, 1, B)
    sw = coef[0] + u * (coef[1] + u * (coef[2] + u * coef[3]))     # (2, 2, K, B)

    # ankle targets (2 legs, K, B): swing curve, planted (left at S, right at 0), or rolling
    tz = np.where(tab.swing, sw[0], S * _PLANT_Z)
    ty = np.where(tab.swing, sw[1], geo.ah)
    npitch = tab.npitch * (phi3 * (1.0 - u))        # minus the foot pitch, easing to flat in the swing
    if tab.has2:                # only the phase-2 frames roll (tz, ty, npitch are fresh arrays)
        tz[1, tab.idx2] = dbl[2]
        ty[1, tab.idx2] = dbl[3]
        npitch[1, tab.idx2] = dbl[4]

    # analytic two-bone IK in the sagittal plane, knee forward of the hip-ankle line, on the
    # segments' sagittal lengths (thigh = direction + hip angle, shank = direction - ankle angle)
    K = root_z.shape[0]
    dzl = tz - root_z
    dyl = hip_y - ty
    Draw = np.hypot(dzl, dyl)
    Dc = np.minimum(np.maximum(Draw, geo.dmin), geo.dmax)
    unreachable = (Dc != Draw).any(0)                              # (K, B)
    knees = tab.knees or want_angles
    if knees:
        ab = np.arccos(Dc * geo.ik_c1 + geo.ik_c2 / Dc)     # (2 [hip, ankle], 2, K, B)
        psid = np.arctan2(dzl, dyl)
    else:   # no knee wanted: the ankle is Dc along the hip-ankle line, no angle needed
        zero = Draw == 0.0
        if zero.any():      # straight down, as arctan2(0, 0) = 0 makes it
            dyl = np.where(zero, 1.0, dyl)
            Draw = np.where(zero, 1.0, Draw)
        scale = Dc / Draw
        leg = np.empty((2, 2, K * B))                  # (y, z) of hip -> ankle, (2, 2 legs, K B)
        np.multiply(dyl.reshape(2, K * B), scale.reshape(2, K * B), out=leg[0])
        np.negative(leg[0], out=leg[0])
        np.multiply(dzl.reshape(2, K * B), scale.reshape(2, K * B), out=leg[1])

    # arms: upper arm swings through A, opposite to the legs; elbow flexion rule
    if tab.arms or want_angles:
        psi = tab.arm_sign * (A * (uu[1] - 0.5)) + ARM_CENTRE_DEG * _DEG  # (2 arms, K, B)
        psif = (1.0 + ELBOW_GAIN) * psi + ((ELBOW_REST_DEG - ELBOW_GAIN * ARM_CENTRE_DEG) * _DEG
                                           + 0.5 * ELBOW_GAIN * A)
    else:    # the arm rows are not computed (see _fk_rows): any finite values do
        psi = psif = npitch
    # planar forward kinematics of the 10 segments (or of the 2 hip-ankle lines, the right foot
    # and the 4 arm segments), then only the output rows needed. The arithmetic must not depend on
    # the batch size (a batch and single evaluations agree bit for bit): each segment's (y, z)
    # vector is a 2-term product, each row a sum of segment vectors with coefficients 0, 1, 2
    # (folding the two products into one matrix lets BLAS reorder the sums by shape)
    if knees:
        seg = np.concatenate([psid + ab[0], psid - ab[1], npitch, psi, psif])  # (10, K, B)
        trig = _cos_sin(seg.reshape(10, K * B))                                # (10, [cos, sin], K B)
        d = (geo.seg_m @ trig).swapaxes(0, 1)                                   # (2 (y, z), 10, K B)
    else:   # and the left foot is flat in the left step (its row of npitch is 0): a constant
        seg = np.concatenate([npitch[1:], psi, psif])                          # (5, K, B)
        trig = _cos_sin(seg.reshape(5, K * B))
        d = np.concatenate((leg, (geo.seg_m[5:] @ trig).swapaxes(0, 1)), axis=1)  # (2, 7, K B)
    rows, const = _fk_rows(geo, tab.rows, relative, knees)
    yz = rows @ d                                                               # (2, R, K B)
    if not relative:     # relative to the root, the base (hip height, root z) cancels
        yz += np.concatenate((hip_y, root_z)).reshape(2, 1, K * B)
    yz += const
    yz = yz.reshape(2, const.shape[1], K, B)
    return yz, unreachable, key_bad, S, (seg if want_angles else None)


def _fk_rows(geo: _Geometry, rows: np.ndarray, relative=False, knees=True):
    """The rows of _FK_ROWS and the constants of the given output rows, ((R, 10), (2, R, 1)),
    the constants relative to the root row's if ``relative``; without ``knees``, the columns of
    the hip-ankle lines (those of the thighs, which the shanks' equal in every row but the
    knees'), of the right foot and of the 4 arm segments, (R, 7), the flat left foot's rest
    vector in the constants. Memoised per geometry (a handful of row sets: one per joint
    request)."""
    key = (rows.tobytes(), relative, knees)
    hit = geo.fk_memo.get(key)
    if hit is None:
        m = _FK_ROWS[rows]
        const = geo.fk_const[:, rows] - (geo.fk_const[:, :1] if relative else 0.0)
        if not knees:
            assert np.array_equal(m[:, :2], m[:, 2:4]), "knee rows need the knee path"
            const = const + m[:, 4][None, :, None] * geo.seg_m[4, :, 0][:, None, None]
            m = m[:, [0, 1, 5, 6, 7, 8, 9]]
        m = np.ascontiguousarray(m)
        m.flags.writeable = False
        const.flags.writeable = False
        hit = geo.fk_memo.setdefault(key, (m, const))
    return hit
_PLANT_Z = np.array([1.0, 0.0])[:, None, None]


def _cos_sin(a):
    """Cosines and sines of angles a (n, m) -> (n, 2 [cos, sin], m), by the tangent t of the half
    angle: numpy's tan is SIMD code, its sin and cos scalar C-library calls, several times slower.
    Good to a few units in the last place for the angles here (|a| < 2 pi; t is finite at every
    float)."""
    h = np.multiply(a, 0.5)
    np.tan(h, out=h)
    q = h * h
    q += 1.0
    out = np.empty((a.shape[0], 2, a.shape[1]))
    np.divide(2.0, q, out=out[:, 1])                  # 2 / (1 + t^2)
    np.subtract(out[:, 1], 1.0, out=out[:, 0])        # cos = 2 / (1 + t^2) - 1
    out[:, 1] *= h                                    # sin = 2 t / (1 + t^2)
    return out


def _assemble(yz, S, geo, tab, out=None):
    """Output frames and joints, mirroring the right step: (B, K, Jsel, 3), written into `out`."""
    B = yz.shape[-1]
    K, J = tab.n_out, len(tab.joints)
    picked = yz.reshape(2, yz.shape[1] * yz.shape[2], B).take(tab.flat, axis=1)  # (2, K Jsel, B)
    if out is None:
        out = np.empty((B, K, J, 3))
    out[..., 0] = geo.x[tab.joints]
    out[..., 1:] = picked.transpose(2, 1, 0).reshape(B, K, J, 2)
    out[..., 2] += tab.right * S if B == 1 else tab.right * S[:, None, None]
    return out


def _as_vectors(vectors):
    V = np.asarray(vectors, dtype=float)
    single = V.ndim == 1
    if single:
        V = V[None, :]
    if V.ndim != 2 or V.shape[1] != 14:
        raise ValueError(f"vectors must have shape (14,) or (B, 14), got {np.shape(vectors)}")
    finite = all(map(math.isfinite, V[0].tolist())) if len(V) == 1 else np.isfinite(V).all()
    if not finite:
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


def _request(vectors, phase_frames, skeleton, frames, joints):
    """Checked vectors (B, 14), whether one was given, the geometry and the frame table."""
    V, single = _as_vectors(vectors)
    pf = _check_phase_frames(phase_frames)
    geo = _geometry_of(skeleton)
    fkey, jkey = _request_key(frames), _request_key(joints)
    if fkey is not _UNHASHABLE and jkey is not _UNHASHABLE:
        tab = _table_for_keys(pf, fkey, jkey)
    else:
        tab = _frame_table(pf, _index_tuple("frames", frames, pf.cycle_frames),
                           _index_tuple("joints", joints, _N_JOINTS, LOA1_JOINTS))
    return V, single, geo, tab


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
    >>> from walkfit.attributes import default_attributes, PhaseFrames
    >>> v = default_attributes().to_vector()
    >>> yz, bad = generate_root_relative(v[None], PhaseFrames(26, 13, 26), frames=[0, 12],
    ...                                  joints=["HumanoidRoot", "l_ankle"])
    >>> yz.shape, float(yz[0, 0, 0]), bool(bad[0])
    ((2, 4, 1), 0.0, False)
    """
    parts = list(root_relative_chunks(vectors, phase_frames, skeleton, frames, joints))
    if len(parts) == 1:
        return parts[0][2], parts[0][3]
    return (np.concatenate([p[2] for p in parts], axis=2),
            np.concatenate([p[3] for p in parts]))


def root_relative_chunks(vectors, phase_frames, skeleton=None, frames=None, joints=None):
    """:func:`generate_root_relative` of a batch, one chunk of at most :data:`BATCH_CHUNK`
    vectors at a time, so that the caller can use each while it is in cache.

    The per-vector constants are computed once for the whole batch (faster than batch by batch).

    Yields
    ------
    b0, b1 : int
        The chunk's rows ``b0:b1`` of `vectors`.
    yz : ndarray, shape (2, K * Jsel, b1 - b0)
    unreachable : ndarray of bool, shape (b1 - b0,)
    """
    V, single, geo, tab = _request(vectors, phase_frames, skeleton, frames, joints)
    if single:
        raise ValueError(f"vectors must have shape (B, 14), got {np.shape(vectors)}")
    for b0, b1, yz, bad, _ in _chunks(V, geo, tab, relative=True):
        yield b0, b1, yz.reshape(2, yz.shape[1] * yz.shape[2], b1 - b0).take(tab.flat, axis=1), bad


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
        World positions in metres (a fresh array).
    unreachable : ndarray of bool, shape (B,), or a numpy bool for a single vector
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
    V, single, geo, tab = _request(vectors, phase_frames, skeleton, frames, joints)
    B = V.shape[0]
    out = np.empty((B, tab.n_out, len(tab.joints), 3))
    unreachable = np.empty(B, dtype=bool)
    for b0, b1, yz, bad, S in _chunks(V, geo, tab):
        _assemble(yz, S, geo, tab, out[b0:b1])
        unreachable[b0:b1] = bad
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
    yz, bad, _, S, seg = _evaluate(_vector_part(V, geo, tab), geo, tab, want_angles=True)
    positions = _assemble(yz, S, geo, tab)[0]
    K = tab.n_out
    # global x-rotation angle of every joint in the left-step pose (Rx(-segment angle)), mirrored
    # on the right step
    a = -seg[..., 0]                                   # (10 segments, K)
    glob = np.zeros((K, _N_JOINTS))
    for side, first in ((0, 2), (1, 7)):               # hip, knee, ankle, midtarsal, toe
        glob[:, first: first + 5] = a[[side, 2 + side, 4 + side, 4 + side, 4 + side]].T
    for side, first in ((0, 15), (1, 18)):             # shoulder, elbow, wrist
        glob[:, first: first + 3] = a[[6 + side, 8 + side, 8 + side]].T
    glob = np.take_along_axis(glob, tab.src, axis=1)
    local = glob.copy()
    local[:, 1:] = glob[:, 1:] - glob[:, _PARENTS[1:]]
    canonical = loa1_skeleton(geo.limbs)
    if not np.allclose(canonical.offsets, skeleton.offsets, rtol=0, atol=1e-12):
        skeleton = canonical
    return WalkCycle(
        positions=positions, local_rotations=_rotations_x(local),
        root_positions=positions[:, 0, :].copy(), key_frames=pf.key_frames,
        unreachable=bad[:, 0].copy(), frame_rate=float(frame_rate), skeleton=skeleton,
        phase_frames=pf, attributes=attrs,
    )
