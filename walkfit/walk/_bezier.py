"""Cubic Bézier curves and the swing ankle's two-curve path.

The swing ankle travels from lift-off to landing along two cubic Bézier curves joined at the peak
(``docs/WALK_GENERATOR.md``, ``../shared/design/WALK_MODEL.md``):

* curve 1 (phase 3): lift, lift + Lift CP, peak + Peak CP 1, peak;
* curve 2 (phase 1): peak, peak + Peak CP 2, land + Land CP, land.

Points are (z, y) pairs in the sagittal plane, metres. Everything here evaluates on arrays of
parameters and broadcasts over leading dimensions, so the generator can use it on batches and the
plotting code on fine parameter grids.
"""
from __future__ import annotations

import numpy as np

from walkfit._validation import check_array, check_integer
from walkfit.errors import InputError


def cubic_bezier(control_points, u):
    """Points on a cubic Bézier curve (Bernstein form).

    Parameters
    ----------
    control_points : array_like, shape (..., 4, D)
        P0..P3 of the curve(s), any dimension D.
    u : array_like, shape (N,) or scalar
        Curve parameters in [0, 1] (values outside extrapolate the polynomial).

    Returns
    -------
    ndarray, shape (..., N, D)  (or (..., D) for a scalar `u`)

    Examples
    --------
    >>> P = np.array([[0, 0], [0, 1], [1, 1], [1, 0]], dtype=float)
    >>> cubic_bezier(P, [0.0, 0.5, 1.0])
    array([[0.  , 0.  ],
           [0.5 , 0.75],
           [1.  , 0.  ]])
    """
    P = check_array(control_points, "cubic_bezier: control_points", finite=False)
    if P.ndim < 2 or P.shape[-2] != 4:
        raise InputError(f"cubic_bezier: control_points must have shape (..., 4, D), got {P.shape}")
    uu = check_array(u, "cubic_bezier: u", finite=False)
    scalar = uu.ndim == 0
    uu = np.atleast_1d(uu)
    if uu.ndim != 1:
        raise InputError(f"cubic_bezier: u must be a scalar or a 1-D array, got shape {uu.shape}")
    w = 1.0 - uu
    basis = np.stack([w ** 3, 3 * w * w * uu, 3 * w * uu * uu, uu ** 3], axis=-1)  # (N, 4)
    out = np.einsum("nk,...kd->...nd", basis, P)
    return out[..., 0, :] if scalar else out


def power_coefficients(p0, p1, p2, p3):
    """Coefficients ``(c0, c1, c2, c3)`` with ``B(u) = c0 + u (c1 + u (c2 + u c3))``.

    The same cubic as :func:`cubic_bezier`, in the form the generator evaluates by Horner's rule.
    Works elementwise on arrays of any (broadcastable) shape.

    Examples
    --------
    >>> c = power_coefficients(0.0, 1.0, 1.0, 0.0)
    >>> u = 0.5
    >>> float(c[0] + u * (c[1] + u * (c[2] + u * c[3])))
    0.75
    """
    p0, p1, p2, p3 = (np.asarray(p, dtype=float) for p in (p0, p1, p2, p3))
    c1 = 3.0 * (p1 - p0)
    c2 = 3.0 * (p0 - 2.0 * p1 + p2)
    c3 = p3 - p0 + 3.0 * (p1 - p2)
    return p0, c1, c2, c3


def ankle_path_control_points(lift, peak, land, lift_cp, peak1_cp, peak2_cp, land_cp):
    """The control points of the two swing curves.

    Parameters
    ----------
    lift, peak, land : array_like, shape (..., 2)
        Lift-off point (the ankle at K3), peak (at K1, step height above standing) and landing
        point (at the next K2), (z, y) in metres.
    lift_cp, peak1_cp, peak2_cp, land_cp : array_like, shape (..., 2)
        The attribute offsets, relative to the anchor point each is added to.

    Returns
    -------
    ndarray, shape (..., 2, 4, 2)
        ``[curve 1 (lift -> peak), curve 2 (peak -> land)]``, each P0..P3.

    Examples
    --------
    >>> cps = ankle_path_control_points([0, 0.1], [0.3, 0.2], [0.6, 0.08],
    ...                                 [0.05, 0.05], [-0.1, 0], [0.1, 0], [-0.05, 0.04])
    >>> cps.shape
    (2, 4, 2)
    >>> cps[0, 3].tolist() == cps[1, 0].tolist() == [0.3, 0.2]
    True
    """
    lift, peak, land, lift_cp, peak1_cp, peak2_cp, land_cp = np.broadcast_arrays(
        *(np.asarray(p, dtype=float) for p in (lift, peak, land, lift_cp, peak1_cp, peak2_cp, land_cp)))
    if lift.shape[-1:] != (2,):
        raise InputError(f"ankle_path_control_points: points must have shape (..., 2), got {lift.shape}")
    curve1 = np.stack([lift, lift + lift_cp, peak + peak1_cp, peak], axis=-2)
    curve2 = np.stack([peak, peak + peak2_cp, land + land_cp, land], axis=-2)
    return np.stack([curve1, curve2], axis=-3)


def ankle_path(lift, peak, land, lift_cp, peak1_cp, peak2_cp, land_cp, n=50):
    """Sample the whole swing path, lift-off to landing, for plotting.

    Parameters
    ----------
    lift, peak, land, lift_cp, peak1_cp, peak2_cp, land_cp : array_like, shape (2,)
        As in :func:`ankle_path_control_points`.
    n : int
        Samples per curve, >= 2.

    Returns
    -------
    ndarray, shape (2 n - 1, 2)
        (z, y) points; the peak appears once.

    Examples
    --------
    >>> path = ankle_path([0, 0.1], [0.3, 0.2], [0.6, 0.08], [0.05, 0.05], [-0.1, 0], [0.1, 0],
    ...                   [-0.05, 0.04], n=5)
    >>> path.shape, path[0].tolist(), path[-1].tolist()
    ((9, 2), [0.0, 0.1], [0.6, 0.08])
    """
    n = check_integer(n, "ankle_path: n", min_val=2)
    points = {"lift": lift, "peak": peak, "land": land, "lift_cp": lift_cp, "peak1_cp": peak1_cp,
              "peak2_cp": peak2_cp, "land_cp": land_cp}
    cps = ankle_path_control_points(*(check_array(value, f"ankle_path: {name}", shape=(2,), finite=False)
                                      for name, value in points.items()))
    u = np.linspace(0.0, 1.0, n)
    first = cubic_bezier(cps[0], u)
    second = cubic_bezier(cps[1], u)
    return np.concatenate([first, second[1:]], axis=0)
