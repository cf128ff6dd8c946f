"""What every search asks of an objective: a batch in, one value per row out.

An objective is any callable mapping a batch of attribute vectors ``(B, D)`` to their values
``(B,)`` (:class:`walkfit.fitting.WalkObjective` does; so does ``lambda X: np.sum(X ** 2,
axis=1)``). An objective may say from which value on a result is only a penalty, in a ``penalty``
attribute (:data:`walkfit.fitting.objective.PENALTY` for the walk); a fit that ends there has not
succeeded.
"""
from __future__ import annotations

import numpy as np

from walkfit.errors import InputError
from walkfit.validation import check_array


def evaluate(objective, candidates: np.ndarray) -> np.ndarray:
    """Call ``objective`` on a batch and check what comes back.

    Parameters
    ----------
    objective : callable
        Maps ``(B, D)`` to ``(B,)``.
    candidates : ndarray, shape (B, D)

    Returns
    -------
    ndarray of float, shape (B,)

    Raises
    ------
    InputError
        The objective returned another shape.

    Examples
    --------
    >>> evaluate(lambda X: np.sum(X ** 2, axis=1), np.array([[1.0, 2.0], [0.0, 3.0]]))
    array([5., 9.])
    """
    out = np.asarray(objective(candidates), dtype=float)
    if out.shape != (candidates.shape[0],):
        raise InputError(f"objective must map shape {candidates.shape} to "
                         f"({candidates.shape[0]},), returned shape {out.shape}")
    return out


def check_start(x0, name: str = "x0") -> np.ndarray:
    """A start vector: finite floats of shape (D,), D >= 1, as a fresh array.

    Examples
    --------
    >>> check_start([1, 2])
    array([1., 2.])
    """
    x = check_array(x0, name, shape=("D",))
    if x.size == 0:
        raise InputError(f"{name} must hold at least one number, got an empty vector")
    return x


def penalty_level(objective) -> float:
    """The value from which ``objective``'s results are penalties (its ``penalty``; else inf).

    Examples
    --------
    >>> penalty_level(lambda X: X[:, 0])
    inf
    """
    return float(getattr(objective, "penalty", np.inf))
