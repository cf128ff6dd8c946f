"""Cooling schedules for simulated annealing: the paper's eq. (3)-(5) and walkfit's tanh.

Every schedule runs over ``n`` iterations from ``T[0] = T0`` to ``T[n-1] = 0`` exactly and never
increases. The annealing loop stops after the iteration whose temperature is 0 (at that last
iteration only downhill moves are accepted).

With ``u = i / (n - 1)``:

* ``linear`` (eq. 3): ``T_i = T0 - i T0 / (n - 1)``
* ``cos`` (eq. 4): ``T_i = 0.5 T0 (1 + cos(i pi / (n - 1)))``
* ``power`` (eq. 5): ``T_i = (T0 + 0.1) (0.1 / (T0 + 0.1)) ** u - 0.1``
* ``tanh`` (walkfit's; the paper draws it in Fig. 4d but does not define it):
  ``T_i = 0.5 T0 (1 - tanh(k (2u - 1)) / tanh(k))`` with steepness ``k = 3``: a sigmoid that is
  flat near T0 at the start, falls fastest at mid-run (``T = T0/2`` at ``u = 1/2``) and is flat
  near 0 at the end; dividing by ``tanh(k)`` makes it pass exactly through (0, T0) and (n-1, 0).

Floating-point rounding could leave eq. (5) a hair away from 0 at ``i = n - 1``; the end points
are therefore set to exactly ``T0`` and ``0`` (and values clipped to ``[0, T0]``).
"""
from __future__ import annotations

import numpy as np

from walkfit._validation import check_integer, check_option, check_positive

#: Schedule names accepted by :func:`temperature_schedule`.
SCHEDULES: tuple[str, ...] = ("linear", "cos", "power", "tanh")

#: Steepness ``k`` of the tanh schedule.
TANH_STEEPNESS: float = 3.0


def temperature_schedule(name: str, t0: float, n: int) -> np.ndarray:
    """Temperatures of ``n`` annealing iterations.

    Parameters
    ----------
    name : {'linear', 'cos', 'power', 'tanh'}
        The schedule (see the module docstring for the formulas).
    t0 : float
        Start temperature, > 0.
    n : int
        Number of iterations, >= 1. For ``n = 1`` the single temperature is 0 (a greedy step).

    Returns
    -------
    ndarray, shape (n,)
        ``T[0] = t0`` (for ``n >= 2``), ``T[n-1] = 0``, non-increasing.

    Examples
    --------
    >>> temperature_schedule("linear", 400.0, 5)
    array([400., 300., 200., 100.,   0.])
    >>> t = temperature_schedule("tanh", 400.0, 101)
    >>> float(t[0]), float(t[50]), float(t[100])
    (400.0, 200.0, 0.0)
    """
    name = check_option(name, "schedule", SCHEDULES)
    t0 = check_positive(t0, "t0")
    n = check_integer(n, "n (iterations)", min_val=1)
    if n == 1:
        return np.zeros(1)
    i = np.arange(n, dtype=float)
    u = i / (n - 1)
    if name == "linear":
        with np.errstate(over="ignore", invalid="ignore"):
            t = t0 - i * t0 / (n - 1)
        if not np.all(np.isfinite(t)):     # i * t0 overflows for t0 near the float maximum
            t = t0 * (1.0 - u)
    elif name == "cos":
        t = 0.5 * t0 * (1.0 + np.cos(i * np.pi / (n - 1)))
    elif name == "power":
        t = (t0 + 0.1) * (0.1 / (t0 + 0.1)) ** u - 0.1
    else:
        k = TANH_STEEPNESS
        t = 0.5 * t0 * (1.0 - np.tanh(k * (2.0 * u - 1.0)) / np.tanh(k))
    t = np.clip(t, 0.0, t0)
    t[0] = t0
    t[-1] = 0.0
    return t
