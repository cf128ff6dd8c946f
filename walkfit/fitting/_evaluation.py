"""What every search asks of an objective: a batch in, one value per row out.

An objective is any callable mapping a batch of attribute vectors ``(B, D)`` to their values
``(B,)`` (:class:`walkfit.fitting.WalkObjective` does; so does ``lambda X: np.sum(X ** 2,
axis=1)``). An objective may say from which value on a result is only a penalty, in a ``penalty``
attribute (:data:`walkfit.fitting.PENALTY` for the walk); a fit that ends there has not
succeeded.

An objective may also say which candidates are *feasible* (for the walk: reachable, the legs need
no clamping) through a method ``evaluate_reach(X) -> (values, excess)``, ``excess`` 0 exactly for
the feasible ones (:meth:`walkfit.fitting.WalkObjective.evaluate_reach`). Without one, a candidate
is feasible when its value lies below the penalty level. Every search reports the best feasible
candidate it evaluated (:class:`BestFeasible`), so that an infeasible walk never wins, whatever
the objective's value there.
"""
from __future__ import annotations

import numpy as np

from walkfit._validation import check_array
from walkfit.errors import InputError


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


def check_in_box(objective, x, name: str = "x0") -> np.ndarray:
    """``x`` (an array) when it has the objective's shape (D,) and lies in its box
    ``[objective.lower, objective.upper]``; else an InputError naming ``name``.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> check_in_box(SimpleNamespace(lower=[0.0], upper=[1.0]), np.array([0.5]))
    array([0.5])
    """
    lower, upper = np.asarray(objective.lower, float), np.asarray(objective.upper, float)
    if x.shape != lower.shape:
        raise InputError(f"{name} must have shape {lower.shape}, got {x.shape}")
    if not np.all((x >= lower) & (x <= upper)):
        raise InputError(f"{name} must lie inside the objective's box [lower, upper]")
    return x


def penalty_level(objective) -> float:
    """The value from which ``objective``'s results are penalties (its ``penalty``; else inf).

    Examples
    --------
    >>> penalty_level(lambda X: X[:, 0])
    inf
    """
    return float(getattr(objective, "penalty", np.inf))


def evaluate_reach(objective, candidates: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Call ``objective`` on a batch; the values and which candidates are feasible.

    Parameters
    ----------
    objective : callable
        Maps ``(B, D)`` to ``(B,)``; with an ``evaluate_reach`` method, that is called instead
        (one evaluation of each candidate either way).
    candidates : ndarray, shape (B, D)

    Returns
    -------
    values : ndarray of float, shape (B,)
    feasible : ndarray of bool, shape (B,)
        ``excess == 0`` from ``evaluate_reach``; else ``values < penalty_level(objective)``.

    Examples
    --------
    >>> values, feasible = evaluate_reach(lambda X: X[:, 0], np.array([[1.0], [2.0]]))
    >>> values.tolist(), feasible.tolist()
    ([1.0, 2.0], [True, True])
    """
    method = getattr(objective, "evaluate_reach", None)
    if method is None:
        values = evaluate(objective, candidates)
        return values, values < penalty_level(objective)
    values, excess = method(candidates)
    values = np.asarray(values, dtype=float)
    if values.shape != (candidates.shape[0],):
        raise InputError(f"objective.evaluate_reach must map shape {candidates.shape} to "
                         f"({candidates.shape[0]},) values, returned shape {values.shape}")
    return values, np.asarray(excess) == 0.0


def better_than(values, feasible, best_values, best_feasible, ties: bool = False) -> np.ndarray:
    """Where a candidate beats the best so far: feasible first, then a strictly lower value
    (``ties``: a lower or equal one).

    Examples
    --------
    >>> better_than(np.array([1.0, 5.0, 0.5]), np.array([True, True, False]),
    ...             np.array([2.0, 2.0, 2.0]), np.array([False, True, True])).tolist()
    [True, False, False]
    """
    feasible, best_feasible = np.asarray(feasible), np.asarray(best_feasible)
    lower = (np.asarray(values) <= best_values) if ties else (np.asarray(values) < best_values)
    return (feasible & ~best_feasible) | ((feasible == best_feasible) & lower)


class BestFeasible:
    """The best candidate of one search or of K chains: the lowest feasible one evaluated.

    While no feasible candidate has been seen, the lowest infeasible one stands in (and the
    search does not succeed). Parameters: the first candidates ``x (K, D)``, their ``values
    (K,)`` and ``feasible (K,)``.

    Examples
    --------
    >>> best = BestFeasible(np.zeros((1, 1)), np.array([3.0]), np.array([True]))
    >>> best.update(np.ones((1, 1)), np.array([1.0]), np.array([False]))
    >>> best.update(np.full((1, 1), 2.0), np.array([2.0]), np.array([True]))
    >>> best.x.tolist(), best.values.tolist()
    ([[2.0]], [2.0])
    """

    def __init__(self, x: np.ndarray, values: np.ndarray, feasible: np.ndarray):
        self.x = np.array(x, dtype=float)
        self.values = np.array(values, dtype=float)
        self.feasible = np.array(feasible, dtype=bool)

    def update(self, x: np.ndarray, values: np.ndarray, feasible: np.ndarray, where=None,
               ties: bool = False) -> None:
        """Take each chain's candidate where it is better (``where``: only those chains;
        ``ties``: an equal value wins too, as for a hill climb that moves on a plateau)."""
        better = better_than(values, feasible, self.values, self.feasible, ties)
        if where is not None:
            better &= where
        if better.any():
            np.copyto(self.x, x, where=better[:, None])
            np.copyto(self.values, values, where=better)
            np.copyto(self.feasible, feasible, where=better)

    def offer(self, x: np.ndarray, values: np.ndarray, feasible: np.ndarray) -> None:
        """One search (K = 1): take the best of a batch of candidates ``(B, D)`` if it is better.

        Examples
        --------
        >>> best = BestFeasible(np.zeros((1, 1)), np.array([3.0]), np.array([True]))
        >>> best.offer(np.array([[1.0], [2.0]]), np.array([0.5, 1.0]), np.array([False, True]))
        >>> best.x.tolist(), best.values.tolist()
        ([[2.0]], [1.0])
        """
        feasible = np.asarray(feasible, dtype=bool)
        pool = np.flatnonzero(feasible) if feasible.any() else np.arange(len(values))
        if len(pool) == 0:
            return
        k = int(pool[np.argmin(np.asarray(values)[pool])])
        self.update(x[k:k + 1], np.asarray(values)[k:k + 1], feasible[k:k + 1])
