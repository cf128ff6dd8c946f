"""What a fit returns: :class:`FitResult`, and :class:`IterationInfo`, what a callback sees.

Both searches (:func:`walkfit.fitting.hill_climb`, :func:`walkfit.fitting.anneal`) return a
:class:`FitResult`, modelled on :class:`scipy.optimize.OptimizeResult` (``x, fun, nit, nfev,
message, success``) plus a per-iteration trace and the current vector at every iteration, so that
a run can be plotted and replayed: every iteration's move (``moves``) and random draw (the trace's
``uniform``) are kept, so the decision of any iteration can be read back from the result.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from walkfit._validation import check_integer
from walkfit.fitting._convergence import DEFAULT_WINDOW, convergence

#: Columns of :attr:`FitResult.trace`, one row per iteration.
TRACE_COLUMNS: tuple[str, ...] = (
    "iteration", "phase", "current", "best", "temperature", "delta", "accepted", "dimension",
    "uniform",
)


@dataclass(frozen=True)
class IterationInfo:
    """What a search's ``callback`` receives after every iteration.

    Attributes
    ----------
    iteration : int
        0-based iteration number inside the whole run (local search and SA counted together).
    phase : str
        ``'local'`` (hill climbing) or ``'sa'`` (simulated annealing).
    chain : int
        Chain index (0 for a single run; ``k`` for chain ``k`` of :func:`~walkfit.fitting.anneal_chains`).
    x : ndarray, shape (D,)
        Current vector after the iteration (a copy).
    fun : float
        Objective of ``x``.
    best_x : ndarray, shape (D,)
        Best vector so far (a copy).
    best_fun : float
        Its objective.
    temperature : float
        Temperature of the iteration (NaN during local search).
    delta : float
        Proposed change of objective, candidate minus current (for local search: the best
        neighbour along the attribute minus current).
    accepted : bool
        Whether the candidate became current.
    dimension : int
        Index of the attribute that was changed (-1: a simulated-annealing move of every
        attribute).
    """

    iteration: int
    phase: str
    chain: int
    x: np.ndarray
    fun: float
    best_x: np.ndarray
    best_fun: float
    temperature: float
    delta: float
    accepted: bool
    dimension: int


@dataclass(frozen=True, eq=False)
class FitResult:
    """Result of a search, in the style of :class:`scipy.optimize.OptimizeResult`.

    Attributes
    ----------
    x : ndarray, shape (D,)
        Best vector found (D = 14 for a walk).
    fun : float
        Its objective.
    nit : int
        Iterations run (local search and SA together).
    nfev : int
        Candidates evaluated (the start included; a batch of B counts B).
    message : str
        Why the run ended.
    success : bool
        True when the run ended normally (schedule finished, local search done, or stopped by the
        callback) and ``fun`` is not a penalty value.
    trace : pandas.DataFrame
        One row per iteration, columns :data:`TRACE_COLUMNS`: ``iteration`` (int), ``phase``
        (``'local'``/``'sa'``), ``current`` and ``best`` objective after the iteration,
        ``temperature`` (NaN for local search), ``delta`` (proposed change of objective),
        ``accepted`` (bool), ``dimension`` (attribute changed; -1 for a simulated-annealing move
        of every attribute) and ``uniform`` (the acceptance test's uniform draw ``u`` in [0, 1);
        NaN for local search, which draws nothing).
    x_history : ndarray, shape (nit, D)
        Current vector after every iteration, to replay the search.
    x0 : ndarray, shape (D,)
        Start vector.
    fun0 : float
        Objective of the start.
    n_local : int
        How many of the ``nit`` iterations were local search (they come first).
    settings : dict
        The settings of the run (schedule, t0, c, iterations, ...), for reports.
    moves : ndarray, shape (nit, D), or None
        The move of every iteration: the candidate minus the current vector before the
        iteration (for simulated annealing the random neighbour's step, for local search the
        better neighbour's ``-+r_d`` along the attribute tested), accepted or not. So the
        candidate of iteration ``k`` is ``x_at(k - 1) + moves[k]``.
    """

    x: np.ndarray
    fun: float
    nit: int
    nfev: int
    message: str
    success: bool
    trace: pd.DataFrame
    x_history: np.ndarray
    x0: np.ndarray
    fun0: float
    n_local: int = 0
    settings: dict = field(default_factory=dict)
    moves: np.ndarray | None = None

    def x_at(self, iteration: int) -> np.ndarray:
        """Current vector after ``iteration`` (``-1``: the start), for replaying the search.

        Parameters
        ----------
        iteration : int
            In ``[-1, nit)``.

        Returns
        -------
        ndarray, shape (D,)
        """
        iteration = check_integer(iteration, "iteration", min_val=-1, max_val=self.nit - 1)
        return self.x0.copy() if iteration == -1 else self.x_history[iteration].copy()

    def convergence(self, window: int = DEFAULT_WINDOW, tol: float | None = None,
                    rtol: float | None = None, truncate: bool = False):
        """Convergence of the current-objective curve (see :func:`walkfit.fitting._convergence`)."""

        return convergence(self.trace["current"].to_numpy(), window=window, tol=tol, rtol=rtol,
                           truncate=truncate)

    def __repr__(self) -> str:
        return (f"FitResult(fun={self.fun:.6g}, nit={self.nit}, nfev={self.nfev}, "
                f"success={self.success}, message={self.message!r})")


def make_trace(phase, current, best, temperature, delta, accepted, dimension,
               uniform) -> pd.DataFrame:
    """Build a trace DataFrame from per-iteration arrays of equal length.

    Parameters
    ----------
    phase : array_like of str, shape (N,)
    current, best, temperature, delta : array_like of float, shape (N,)
    accepted : array_like of bool, shape (N,)
    dimension : array_like of int, shape (N,)
    uniform : array_like of float, shape (N,)

    Returns
    -------
    pandas.DataFrame
        Columns :data:`TRACE_COLUMNS`, N rows.
    """
    n = len(current)
    return pd.DataFrame({
        "iteration": np.arange(n, dtype=np.int64),
        "phase": np.asarray(phase, dtype=object),
        "current": np.asarray(current, dtype=float),
        "best": np.asarray(best, dtype=float),
        "temperature": np.asarray(temperature, dtype=float),
        "delta": np.asarray(delta, dtype=float),
        "accepted": np.asarray(accepted, dtype=bool),
        "dimension": np.asarray(dimension, dtype=np.int64),
        "uniform": np.asarray(uniform, dtype=float),
    })
