"""The optimisers a sceptical reader would try instead, on the same objective and the same budget.

Every peer minimises the same objective (for a clip, :class:`walkfit.fitting.WalkObjective`) inside
the same attribute box, starts from the same vector and gets the same number of objective
evaluations, ``budget``. The budget is passed to each optimiser's own limit (``maxfun``,
``maxfev``, ``maxiter``, ``maxfevals``) **and** enforced by :class:`BudgetedObjective`, a hard
wrapper that stops the optimiser once the objective has been evaluated ``budget`` times (a batch is
cut at the budget). Evaluations are always read from the objective's own ``nfev`` counter, never
from what the optimiser reports, and the best value ever evaluated is the peer's result (so an
optimiser stopped by the wrapper still reports what it found).

Peers (names in :data:`PEERS`):

``walkfit_sa``
    walkfit's own simulated annealing (power schedule, no local search, its default ``'mixed'``
    neighbour) with ``iterations = budget - 1`` (one evaluation per iteration plus the start). Needs
    :mod:`walkfit.fitting`.
``walkfit_sa_ls``
    the same after local search: :func:`walkfit.fitting.hill_climb` (at most ``budget // 4``
    iterations of two evaluations each, so at most half the budget), then annealing from its
    result with exactly the evaluations that are left.
``dual_annealing`` / ``dual_annealing_nols``
    :func:`scipy.optimize.dual_annealing` with its local search (L-BFGS-B) and with
    ``no_local_search=True``; ``maxfun=budget``.
``nelder_mead``, ``powell``
    :func:`scipy.optimize.minimize` with bounds, ``maxfev=budget``.
``differential_evolution``
    :func:`scipy.optimize.differential_evolution` with ``vectorized=True`` (the population arrives
    as a ``(14, S)`` array and is transposed for the objective), ``popsize=5`` (70 members),
    ``maxiter = ceil(budget / 70)`` (the wrapper cuts the last generation at the budget),
    ``polish=False``.
``cma_es``
    CMA-ES from the optional :mod:`cma` package (``maxfevals=budget``, sigma0 = 0.25 of the box);
    left out with a note when :mod:`cma` is not installed.

The scipy and CMA-ES peers search the unit box ``u in [0, 1]^14`` with ``x = lower + u (upper -
lower)``, so that metres, degrees and the ease exponent have comparable steps; the objective they
minimise is the same.
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import optimize

from walkfit.errors import InputError
from walkfit.validation import as_rng, check_callable, check_integer, check_option

__all__ = [
    "PEERS",
    "DEFAULT_BUDGET",
    "DEFAULT_SEEDS",
    "BudgetedObjective",
    "PeerResult",
    "available_peers",
    "run_peer",
    "compare_peers",
    "summarise_peers",
]

#: Every peer walkfit knows, in the order of the comparison table.
PEERS: tuple[str, ...] = (
    "walkfit_sa",
    "walkfit_sa_ls",
    "dual_annealing",
    "dual_annealing_nols",
    "nelder_mead",
    "powell",
    "differential_evolution",
    "cma_es",
)

#: Default evaluation budget per run: the evaluations of walkfit's default 1000-iteration
#: annealing without local search (one per iteration, plus the start).
DEFAULT_BUDGET: int = 1000
#: Default runs (seeds) per optimiser and clip.
DEFAULT_SEEDS: int = 5
#: Population size multiplier of differential evolution (population = 5 x 14 = 70).
DE_POPSIZE = 5
#: CMA-ES initial step size in the unit box.
CMA_SIGMA0 = 0.25


class _BudgetExhausted(Exception):
    """Raised inside an optimiser's loop by :class:`BudgetedObjective` (caught by :func:`run_peer`)."""


def _cma_module():
    """The :mod:`cma` module, or None when it is not installed."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # cma warns that matplotlib is missing
            import cma
    except ImportError:
        return None
    return cma


def _fitting_available() -> bool:
    try:
        from walkfit.fitting import anneal  # noqa: F401
    except ImportError:
        return False
    return True


def available_peers() -> tuple[str, ...]:
    """The peers that can run here: all of :data:`PEERS` less ``cma_es`` without :mod:`cma`.

    Examples
    --------
    >>> set(available_peers()) <= set(PEERS)
    True
    >>> 'nelder_mead' in available_peers()
    True
    """
    names = []
    for name in PEERS:
        if name == "cma_es" and _cma_module() is None:
            continue
        if name.startswith("walkfit_sa") and not _fitting_available():
            continue
        names.append(name)
    return tuple(names)


class BudgetedObjective:
    """A hard evaluation budget around an objective with an ``nfev`` counter.

    Counts come from the wrapped objective's own ``nfev``: the wrapper reads it before the first
    call and compares after. A call that would go beyond the budget evaluates only what is left
    (the first rows of a batch) and then raises an internal exception that :func:`run_peer`
    catches. The best point evaluated so far is kept.

    Parameters
    ----------
    objective : callable
        ``f(x)`` with ``x (14,)`` -> float and ``x (B, 14)`` -> ``(B,)``; must have ``nfev``.
    budget : int
        Maximum number of evaluations, >= 1.
    lower, upper : array_like of shape (D,) or None
        When given, calls are made in the unit box: ``x = lower + u (upper - lower)``.

    Attributes
    ----------
    best_x : ndarray of shape (D,) or None
        Best point evaluated, in the objective's coordinates.
    best_f : float
        Its value (``inf`` before the first call).

    Examples
    --------
    >>> class Sphere:
    ...     nfev = 0
    ...     def __call__(self, x):
    ...         x = np.asarray(x, float)
    ...         self.nfev += 1 if x.ndim == 1 else len(x)
    ...         return np.sum(x ** 2, axis=-1)
    >>> f = BudgetedObjective(Sphere(), budget=3)
    >>> f(np.ones(2)), f.used, f.remaining
    (2.0, 1, 2)
    """

    def __init__(self, objective, budget, lower=None, upper=None):
        check_callable(objective, "objective")
        if not hasattr(objective, "nfev"):
            raise InputError("objective must count its evaluations in an 'nfev' attribute")
        budget = check_integer(budget, "budget", min_val=1)
        if (lower is None) != (upper is None):
            raise InputError("lower and upper must be given together")
        self.objective = objective
        self.budget = budget
        self.lower = None if lower is None else np.asarray(lower, dtype=float)
        self.upper = None if upper is None else np.asarray(upper, dtype=float)
        self._start = int(objective.nfev)
        self.best_x = None
        self.best_f = np.inf
        self.exhausted = False

    @property
    def used(self) -> int:
        """Evaluations made so far, from the objective's own counter."""
        return int(self.objective.nfev) - self._start

    @property
    def remaining(self) -> int:
        """Evaluations left in the budget."""
        return self.budget - self.used

    @property
    def nfev(self) -> int:
        """The wrapped objective's counter (so code that reads ``nfev`` sees the real count)."""
        return self.objective.nfev

    def __getattr__(self, name):
        # Forward anything else (reference, bounds, ...) to the objective.
        if name == "objective":
            raise AttributeError(name)
        return getattr(self.objective, name)

    def to_x(self, u):
        """Map unit-box coordinates to the objective's (identity without a box)."""
        u = np.asarray(u, dtype=float)
        if self.lower is None:
            return u
        return self.lower + u * (self.upper - self.lower)

    def __call__(self, u):
        left = self.remaining
        if left <= 0:
            self.exhausted = True
            raise _BudgetExhausted
        x = self.to_x(u)
        if x.ndim == 1:
            f = float(self.objective(x))
            if f < self.best_f:
                self.best_f, self.best_x = f, x.copy()
            return f
        batch = x[:left]
        values = np.asarray(self.objective(batch), dtype=float).reshape(len(batch))
        if len(values):
            k = int(np.argmin(values))
            if values[k] < self.best_f:
                self.best_f, self.best_x = float(values[k]), batch[k].copy()
        if len(x) > left:
            self.exhausted = True
            raise _BudgetExhausted
        return values


@dataclass(frozen=True)
class PeerResult:
    """What one peer run found.

    Attributes
    ----------
    optimiser : str
        Name from :data:`PEERS`.
    x : ndarray of shape (D,)
        Best point evaluated.
    fun : float
        Its objective value.
    nfev : int
        Evaluations, from the objective's own counter (<= ``budget``).
    reported_nfev : int or None
        What the optimiser itself reported (None when it was stopped by the budget wrapper).
    budget : int
        The evaluation budget it was given.
    wall : float
        Wall time in seconds.
    seed : int
        The seed it ran with.
    stopped_by_budget : bool
        True when the hard wrapper stopped it.
    message : str
        The optimiser's message, or a note that the budget stopped it.
    """

    optimiser: str
    x: np.ndarray
    fun: float
    nfev: int
    reported_nfev: int | None
    budget: int
    wall: float
    seed: int
    stopped_by_budget: bool
    message: str


def _check_box(x0, lower, upper):
    x0 = np.asarray(x0, dtype=float)
    lower = np.asarray(lower, dtype=float)
    upper = np.asarray(upper, dtype=float)
    if x0.ndim != 1 or lower.shape != x0.shape or upper.shape != x0.shape:
        raise InputError(
            f"x0, lower and upper must be 1-D of the same length, got shapes {x0.shape}, "
            f"{lower.shape}, {upper.shape}"
        )
    if not np.all(upper > lower):
        raise InputError("upper must be greater than lower in every dimension")
    if not np.all((x0 >= lower) & (x0 <= upper)):
        raise InputError("x0 must lie inside [lower, upper]")
    return x0, lower, upper


def _run_walkfit_sa(f, x0, budget, seed, local_search):
    from walkfit.fitting import anneal, hill_climb
    from walkfit.fitting.annealing import DEFAULT_SCHEDULE

    check_integer(budget, "budget", min_val=3)   # the start and two SA iterations at least
    start, messages, spent = np.asarray(x0, dtype=float), [], 0
    if local_search:
        climbed = hill_climb(f, start, max_iterations=budget // 4)
        start, spent = climbed.x, int(climbed.nfev)
        messages.append(f"hill climbing: {climbed.nit} iterations, {climbed.nfev} evaluations")
    sa_iterations = budget - spent - 1
    if sa_iterations >= 2:
        result = anneal(f, start, schedule=DEFAULT_SCHEDULE, iterations=sa_iterations,
                        local_search=False, seed=seed)
        spent += int(result.nfev)
        messages.append(result.message)
    return "; ".join(messages), spent


def _run_dual_annealing(f, u0, budget, seed, local_search):
    res = optimize.dual_annealing(f, [(0.0, 1.0)] * len(u0), maxiter=budget, maxfun=budget, x0=u0,
                                  rng=np.random.default_rng(seed), no_local_search=not local_search)
    return str(res.message), int(res.nfev)


def _run_minimize(f, u0, budget, method):
    tolerances = ({"xtol": 1e-10, "ftol": 1e-12} if method == "Powell"
                  else {"xatol": 1e-10, "fatol": 1e-12})
    res = optimize.minimize(f, u0, method=method, bounds=[(0.0, 1.0)] * len(u0),
                            options={"maxfev": budget, "maxiter": budget, **tolerances})
    return str(res.message), int(res.nfev)


def _run_differential_evolution(f, u0, budget, seed):
    members = DE_POPSIZE * len(u0)
    maxiter = max(-(-budget // members), 1)  # one generation more than fits: the wrapper cuts it
    res = optimize.differential_evolution(
        lambda u: f(np.asarray(u).T), [(0.0, 1.0)] * len(u0), maxiter=maxiter, popsize=DE_POPSIZE,
        vectorized=True, updating="deferred", polish=False, x0=u0, tol=0.0,
        rng=np.random.default_rng(seed),
    )
    return str(res.message), int(res.nfev)


def _run_cma_es(f, u0, budget, seed):
    es = _cma_module().CMAEvolutionStrategy(
        u0, CMA_SIGMA0,
        {"bounds": [0.0, 1.0], "maxfevals": budget, "seed": seed, "verbose": -9,
         "tolfun": 0.0, "tolx": 0.0, "tolfunhist": 0.0, "tolflatfitness": 10**9},
    )
    while not es.stop():
        pop = es.ask()
        es.tell(pop, list(f(np.asarray(pop))))
    return ", ".join(f"{k}={v}" for k, v in es.stop().items()), int(es.countevals)


#: How each scipy or CMA-ES peer runs in the unit box: ``runner(f, u0, budget, seed)``.
_UNIT_BOX_RUNNERS = {
    "dual_annealing": lambda f, u0, budget, seed: _run_dual_annealing(f, u0, budget, seed, True),
    "dual_annealing_nols": lambda f, u0, budget, seed: _run_dual_annealing(f, u0, budget, seed,
                                                                           False),
    "nelder_mead": lambda f, u0, budget, seed: _run_minimize(f, u0, budget, "Nelder-Mead"),
    "powell": lambda f, u0, budget, seed: _run_minimize(f, u0, budget, "Powell"),
    "differential_evolution": _run_differential_evolution,
    "cma_es": _run_cma_es,
}


def run_peer(name, objective, x0, lower, upper, *, budget, seed=None) -> PeerResult:
    """Run one peer on ``objective`` with a hard evaluation budget.

    Parameters
    ----------
    name : str
        One of :func:`available_peers`.
    objective : callable
        ``f(x (D,)) -> float`` and ``f(x (B, D)) -> (B,)`` with an ``nfev`` counter.
    x0 : array_like of shape (D,)
        Start vector (inside the box).
    lower, upper : array_like of shape (D,)
        The box searched.
    budget : int
        Evaluation budget, >= 1.
    seed : int or None
        Seed of the peer's randomness; normalised with ``np.random.default_rng``, from which the
        optimiser's own seed is drawn.

    Returns
    -------
    PeerResult

    Examples
    --------
    >>> class Sphere:
    ...     nfev = 0
    ...     def __call__(self, x):
    ...         x = np.asarray(x, float)
    ...         self.nfev += 1 if x.ndim == 1 else len(x)
    ...         return np.sum((x - 0.3) ** 2, axis=-1)
    >>> f = Sphere()
    >>> r = run_peer('nelder_mead', f, [0.0, 0.0], [-1, -1], [1, 1], budget=50, seed=1)
    >>> r.nfev == f.nfev <= 50
    True
    """
    check_option(name, "name", PEERS)
    if name not in available_peers():
        raise InputError(f"peer {name!r} is not available here (optional dependency missing)")
    x0, lower, upper = _check_box(x0, lower, upper)
    run_seed = int(as_rng(seed).integers(1, 2**31 - 1))
    walkfit_sa = name.startswith("walkfit_sa")
    f = BudgetedObjective(objective, budget) if walkfit_sa else BudgetedObjective(
        objective, budget, lower, upper)
    start = time.perf_counter()
    try:
        if walkfit_sa:
            message, reported = _run_walkfit_sa(f, x0, budget, run_seed, name == "walkfit_sa_ls")
        else:
            u0 = (x0 - lower) / (upper - lower)
            message, reported = _UNIT_BOX_RUNNERS[name](f, u0, budget, run_seed)
    except _BudgetExhausted:
        message, reported = f"stopped by the evaluation budget ({budget})", None
    wall = time.perf_counter() - start
    if f.best_x is None:
        raise RuntimeError(f"peer {name!r} made no evaluation")  # pragma: no cover
    return PeerResult(
        optimiser=name, x=f.best_x, fun=float(f.best_f), nfev=f.used, reported_nfev=reported,
        budget=int(budget), wall=wall, seed=run_seed, stopped_by_budget=f.exhausted,
        message=message,
    )


@dataclass(frozen=True)
class _PeerTask:
    reference: object
    optimiser: str
    run: int
    seed: int
    budget: int
    objective_factory: object


def _run_peer_task(task: _PeerTask) -> dict:
    from walkfit.experiments.table2 import attribute_box, make_objective, start_vector

    objective = make_objective(task.reference, task.objective_factory)
    x0 = start_vector(task.reference)
    lower, upper = attribute_box(task.reference)
    before = int(objective.nfev)
    r = run_peer(task.optimiser, objective, x0, lower, upper, budget=task.budget, seed=task.seed)
    return {
        "clip": task.reference.name,
        "optimiser": task.optimiser,
        "run": task.run,
        "seed": task.seed,
        "budget": task.budget,
        "fun": r.fun,
        "nfev": int(objective.nfev) - before,
        "reported_nfev": r.reported_nfev,
        "wall": r.wall,
        "stopped_by_budget": r.stopped_by_budget,
        "message": r.message,
    }


def compare_peers(clips=None, *, budget=DEFAULT_BUDGET, seeds=DEFAULT_SEEDS, optimisers=None,
                  seed=0, jobs=1, scheduler=None, progress=None, objective_factory=None,
                  clip_dir=None) -> pd.DataFrame:
    """Run every peer on every clip with the same budget; one row per run.

    Parameters
    ----------
    clips : sequence of str or ReferenceWalk, or None
        As for :func:`walkfit.experiments.table2.run_table2` (default: the four CMU styles).
    budget : int, default 1000
        Evaluations per run, the same for every peer.
    seeds : int, default 5
        Runs (seeds) per peer and clip.
    optimisers : sequence of str or None
        Peers to run (default :func:`available_peers`).
    seed : int, default 0
        Master seed; each run's seed is derived from it keyed by clip, optimiser and run index.
    jobs, scheduler, progress
        As for :func:`walkfit.experiments.distributed.run_tasks`.
    objective_factory : callable or None
        ``factory(reference) -> objective``; default :class:`walkfit.fitting.WalkObjective`.
    clip_dir : str or Path or None
        Folder for clip names.

    Returns
    -------
    pandas.DataFrame
        Columns ``clip, optimiser, run, seed, budget, fun, nfev, reported_nfev, wall,
        stopped_by_budget, message``; ``nfev`` is the objective's own count.
    """
    from walkfit.experiments.distributed import run_tasks, validate_jobs
    from walkfit.experiments.table2 import derive_seed, resolve_references

    budget = check_integer(budget, "budget", min_val=1)
    seeds = check_integer(seeds, "seeds", min_val=1)
    check_integer(seed, "seed", min_val=0)
    validate_jobs(jobs)
    names = available_peers() if optimisers is None else tuple(optimisers)
    for name in names:
        check_option(name, "optimisers", PEERS)
    missing = [n for n in names if n not in available_peers()]
    if missing:
        raise InputError(f"optimisers {missing} are not available here (optional dependency)")
    references = resolve_references(clips, clip_dir)
    tasks = [
        _PeerTask(ref, name, k, derive_seed(seed, "peers", ref.name, name, k), budget,
                  objective_factory)
        for ref in references for name in names for k in range(seeds)
    ]
    rows = run_tasks(_run_peer_task, tasks, jobs=jobs, scheduler=scheduler, progress=progress)
    return pd.DataFrame(rows)


def summarise_peers(runs: pd.DataFrame) -> pd.DataFrame:
    """Per clip and optimiser: final objective mean/std over seeds, evaluations, wall time.

    Parameters
    ----------
    runs : pandas.DataFrame
        The output of :func:`compare_peers`.

    Returns
    -------
    pandas.DataFrame
        Columns ``clip, optimiser, runs, fun_mean, fun_std, fun_median, fun_best, nfev_mean,
        nfev_max, budget, wall_mean`` (std with ddof=1), in the order the runs came. The median
        is there because one run stuck on a penalty value (about 1e6) dominates a mean.

    Examples
    --------
    >>> runs = pd.DataFrame({'clip': ['a', 'a'], 'optimiser': ['powell'] * 2, 'fun': [1.0, 3.0],
    ...                      'nfev': [10, 10], 'budget': [10, 10], 'wall': [0.1, 0.3]})
    >>> summarise_peers(runs)[['fun_mean', 'fun_std', 'nfev_mean']].iloc[0].tolist()
    [2.0, 1.4142135623730951, 10.0]
    """
    grouped = runs.groupby(["clip", "optimiser"], sort=False)
    table = grouped.agg(
        runs=("fun", "size"),
        fun_mean=("fun", "mean"),
        fun_std=("fun", "std"),
        fun_median=("fun", "median"),
        fun_best=("fun", "min"),
        nfev_mean=("nfev", "mean"),
        nfev_max=("nfev", "max"),
        budget=("budget", "first"),
        wall_mean=("wall", "mean"),
    )
    return table.reset_index()
