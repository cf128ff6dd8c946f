"""The least-squares fit from several starts: given starts, then random ones near the defaults.

:func:`fit_least_squares_multistart` runs :func:`walkfit.fitting.fit_least_squares` from every
start and keeps the best. The starts are the vectors the caller gives (``x0``), then random
reachable vectors near the model's defaults until there are ``starts``: the paper's 14 numbers
drawn by :func:`walkfit.mocap.random_hidden_vector` (each within ``spread`` neighbour ranges of
the skeleton's default, redrawn while unreachable), every extension component uniform within
``spread`` neighbour steps of its neutral value, the whole clipped to the objective's box.

One ``seed`` serves it all (normalised once by :func:`walkfit._validation.as_rng`): the random
starts are drawn first, in order, then one integer seed per start for the restarts of its fit
(:attr:`MultiStartResult.seeds`), so that start ``k`` alone is
``fit_least_squares(objective, result.runs[k].x0, seed=result.seeds[k], ...)``.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from walkfit._validation import as_rng, check_array, check_integer, check_scalar, with_options
from walkfit.errors import InputError
from walkfit.fitting._evaluation import check_in_box
from walkfit.fitting._least_squares import LeastSquaresSettings, fit_least_squares
from walkfit.fitting._result import FitResult
from walkfit.mocap import random_hidden_vector

#: How far the random starts lie from the defaults at most, in neighbour ranges (steps).
DEFAULT_START_SPREAD: float = 4.0


@dataclass(frozen=True, eq=False)
class MultiStartResult(FitResult):
    """The best start's :class:`FitResult`, with every start's.

    ``x``, ``fun``, ``trace``, ``x_history``, ``x0`` and ``fun0`` are the best start's; ``nfev``
    counts the evaluations of all starts.

    Attributes
    ----------
    runs : tuple of FitResult
        Every start's fit, in the order of the starts.
    best_start : int
        The index of the best one in ``runs`` (the first of equal ones).
    seeds : tuple of int
        The seed of every start's fit (its restarts).
    """

    runs: tuple = ()
    best_start: int = 0
    seeds: tuple = ()

    def __repr__(self) -> str:
        return (f"MultiStartResult(fun={self.fun:.6g}, starts={len(self.runs)}, "
                f"best_start={self.best_start}, nfev={self.nfev}, success={self.success})")


def _random_start(objective, spread: float, rng: np.random.Generator) -> np.ndarray:
    """A random reachable start near the defaults (see the module docstring), shape (D,)."""
    paper = random_hidden_vector(objective.skeleton, objective.phase_frames, spread=spread, seed=rng)
    components = np.array([c.neutral for c in objective.model.components], dtype=float)
    steps = np.asarray(objective.steps, dtype=float)[paper.size:]
    extra = components + rng.uniform(-spread, spread, components.shape) * steps
    return np.clip(np.concatenate([paper, extra]), objective.lower, objective.upper)


def _given_starts(objective, x0) -> np.ndarray:
    """``x0`` as (S, D) starts, each in the objective's box."""
    given = check_array(x0, "x0")
    if given.ndim == 1:
        given = given[None, :]
    if given.ndim != 2 or given.shape[0] == 0:
        raise InputError(f"x0 must be one start (D,) or starts (S, D) with S >= 1, got shape "
                         f"{given.shape}")
    return np.array([check_in_box(objective, x, f"x0[{k}]") for k, x in enumerate(given)])


def fit_least_squares_multistart(objective, x0, *, starts: int | None = None, seed=None,
                                 spread: float = DEFAULT_START_SPREAD, callback=None,
                                 settings: LeastSquaresSettings | None = None,
                                 **options) -> MultiStartResult:
    """Fit by least squares from several starts and keep the best.

    Parameters
    ----------
    objective : WalkObjective
        The walk objective (its ``skeleton``, ``phase_frames``, ``model``, ``steps`` and box give
        the random starts).
    x0 : array_like, shape (D,) or (S, D)
        The first start, or the first S starts; each inside the objective's box.
    starts : int, optional
        How many starts in all, >= S (default S); those after ``x0``'s are random (the module
        docstring).
    seed : None, int, sequence of int, SeedSequence or Generator
        The randomness of it all: the random starts, then every start's seed
        (:attr:`MultiStartResult.seeds`).
    spread : float, default 4
        How far the random starts lie from the defaults at most, in neighbour ranges, >= 0.
    callback, settings, **options
        :func:`fit_least_squares`'s, for every start: the callback, a :class:`LeastSquaresSettings`
        and its fields (``max_nfev``: the budget of each start, ``reach_weights``, ``diff_step``,
        ``restarts``, ``restart_spread``), checked once.

    Returns
    -------
    MultiStartResult
        The best start's fit (lowest ``fun``) with ``runs``, every start's, and ``seeds``.

    Examples
    --------
    >>> from walkfit.fitting import WalkObjective
    >>> from walkfit.mocap import synthetic_reference
    >>> f = WalkObjective(synthetic_reference(seed=1))
    >>> r = fit_least_squares_multistart(f, f.default_vector(), starts=3, seed=0, max_nfev=60)
    >>> len(r.runs), r.fun == min(run.fun for run in r.runs), r.nfev == f.nfev
    (3, True, True)
    >>> again = fit_least_squares_multistart(f, f.default_vector(), starts=3, seed=0, max_nfev=60)
    >>> bool(np.array_equal(again.x, r.x)), again.seeds == r.seeds
    (True, True)
    """
    settings = with_options(settings, LeastSquaresSettings, options)
    given = _given_starts(objective, x0)
    n = given.shape[0] if starts is None else check_integer(starts, "starts", min_val=given.shape[0])
    spread = check_scalar(spread, "spread", min_val=0)
    rng = as_rng(seed)
    x_starts = list(given) + [_random_start(objective, spread, rng) for _ in range(n - given.shape[0])]
    seeds = tuple(int(s) for s in rng.integers(0, 2 ** 63 - 1, size=n))
    runs = tuple(fit_least_squares(objective, x, seed=s, callback=callback, settings=settings)
                 for x, s in zip(x_starts, seeds))
    best_start = min(range(n), key=lambda k: runs[k].fun)
    best = runs[best_start]
    return MultiStartResult(
        **{f.name: getattr(best, f.name) for f in fields(FitResult)} | {
            "nfev": sum(run.nfev for run in runs),
            "message": f"best of {n} start{'s' if n != 1 else ''}: start {best_start}, {best.message}",
            "settings": {"method": "least_squares_multistart", "starts": n, "spread": spread,
                         "seeds": list(seeds), "least_squares": best.settings}},
        runs=runs, best_start=best_start, seeds=seeds)
