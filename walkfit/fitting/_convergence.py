"""Convergence of an objective curve, as defined in the paper's section 6.

A curve ``v`` has converged at iteration ``i`` when every value of the window
``v[i], v[i+1], ..., v[i+window-1]`` lies within ``+-tol_i`` of ``v[i]``; the smallest such ``i``
is the *iterations to converge* and ``v[i]`` the *converged value*. A window must fit entirely in
the curve (``i + window <= len(v)``), so the last ``window - 1`` values can never be a convergence
point on their own.

The paper's tolerance is an absolute 0.02 on values of about 10-18 (units unstated), i.e. about
0.1-0.2 % of the converged value. walkfit's objective is in m^2 and its values differ from the
paper's, so the default is relative: ``tol_i = rtol * |v[i]|`` with ``rtol = 0.002`` (0.2 %).
An absolute ``tol`` can be given instead.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from walkfit._validation import check_array, check_integer, check_scalar
from walkfit.errors import InputError

#: Default relative tolerance (fraction of the value at i).
DEFAULT_RTOL: float = 0.002
#: Default window length, iterations (the paper's 200).
DEFAULT_WINDOW: int = 200


@dataclass(frozen=True)
class Convergence:
    """Result of :func:`convergence`.

    Attributes
    ----------
    converged : bool
        Whether some window satisfied the tolerance.
    iteration : int or None
        Iterations to converge (the smallest such i), None if it did not converge.
    value : float or None
        The converged value ``v[i]``, None if it did not converge.
    message : str
        ``'converged at iteration i'`` or ``'did not converge'`` with the reason.
    """

    converged: bool
    iteration: int | None
    value: float | None
    message: str


def convergence(values, window: int = DEFAULT_WINDOW, tol: float | None = None,
                rtol: float | None = None, truncate: bool = False) -> Convergence:
    """Iterations to converge and converged value of a curve (paper, section 6).

    Parameters
    ----------
    values : array_like, shape (N,)
        The curve, e.g. the current objective per iteration (``FitResult.trace['current']``).
    window : int, default 200
        Window length, >= 1.
    tol : float, optional
        Absolute tolerance, >= 0. Give at most one of ``tol`` and ``rtol``.
    rtol : float, optional
        Relative tolerance, >= 0: ``tol_i = rtol * |v[i]|``. Default 0.002 when neither is given.
    truncate : bool, default False
        Let the window run past the end of the curve: ``i`` has converged when the values from
        ``i`` to ``min(i + window, N) - 1`` stay within the tolerance. This is the paper's reading
        (its Table 2 reports up to 957 of 1000 iterations with a 200-iteration window); every
        non-empty curve then converges, at the latest at its last iteration.

    Returns
    -------
    Convergence

    Examples
    --------
    >>> v = [5.0, 3.0, 2.0, 1.001, 1.0, 1.0005, 1.0]
    >>> convergence(v, window=3, tol=0.01)
    Convergence(converged=True, iteration=3, value=1.001, message='converged at iteration 3')
    >>> convergence(v, window=10).converged
    False
    >>> convergence(v, window=10, tol=0.01, truncate=True).iteration
    3
    """
    v = check_array(values, "values", finite=False)
    if v.ndim != 1:
        raise InputError(f"values must be one-dimensional, got shape {v.shape}")
    window = check_integer(window, "window", min_val=1)
    if tol is not None and rtol is not None:
        raise InputError(f"give at most one of tol and rtol, got tol={tol!r}, rtol={rtol!r}")
    tol = None if tol is None else check_scalar(tol, "tol", min_val=0)
    rtol = None if rtol is None else check_scalar(rtol, "rtol", min_val=0)
    if truncate and v.size:
        # Padding with copies of the last value leaves every window's spread unchanged.
        v = np.concatenate([v, np.full(window - 1, v[-1])])
    if len(v) < window:
        return Convergence(False, None, None,
                           f"did not converge: {len(v)} values are fewer than the window {window}")
    windows = sliding_window_view(v, window)  # (N - window + 1, window)
    start = windows[:, 0]
    if tol is not None:
        limit = np.full(start.shape, tol)
    else:
        limit = (DEFAULT_RTOL if rtol is None else rtol) * np.abs(start)
    # Every value within ``limit`` of the window's first <=> its largest and smallest are (exact:
    # rounding is monotone); reducing the strided view holds no (N, window) array.
    ok = (windows.max(axis=1) - start <= limit) & (start - windows.min(axis=1) <= limit)
    hits = np.flatnonzero(ok)
    if hits.size == 0:
        return Convergence(False, None, None,
                           f"did not converge: no window of {window} iterations stays within "
                           "the tolerance")
    i = int(hits[0])
    return Convergence(True, i, float(v[i]), f"converged at iteration {i}")
