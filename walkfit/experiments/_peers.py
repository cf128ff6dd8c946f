"""The optimisers a researcher would try instead, tuned as their users would tune them.

Every peer minimises the same objective (for a clip, :class:`walkfit.fitting.WalkObjective`, the
continuous reach by default), inside the same box (Table 1), from the same start (the default
attributes), with the same hard budget of objective evaluations, counted by the objective's own
``nfev`` (:class:`RecordedObjective` stops an optimiser at the budget; a batch is cut there). Each
peer's result is the best **reachable** vector it evaluated, read from that record, whatever the
optimiser itself reports; the record also keeps every improvement with its evaluation count and
wall time (the race's anytime curves, :mod:`walkfit.experiments._race`).

The black-box peers search coordinates scaled by the neighbour ranges, ``x = x0 + z * s``, with
``s`` = :data:`SEARCH_SCALE` neighbour ranges per unit: metres, degrees and the ease exponent then
have comparable steps, and a unit of ``z`` is about a quarter of the region where the best walks
lie (up to 8-30 neighbour ranges from the default walk on the CMU clips).

Peers (names in :data:`PEERS`):

``walkfit_least_squares``
    :func:`walkfit.fitting.fit_least_squares`: scipy's trust region on the residuals, Jacobians
    as one batch, the reach weight raised by continuation, restarts while budget remains.
``walkfit_sa_paper`` / ``walkfit_sa_mixed``
    walkfit's simulated annealing with the paper's settings (power schedule, T0 = 400, C = 2000,
    local search first) and the one-attribute neighbour, or the ``'mixed'`` one. Its schedule
    spans the budget: the local search (:func:`walkfit.fitting._annealing.local_search`, at most
    half the budget), then annealing over the evaluations left.
``cma_es``
    CMA-ES (the optional :mod:`cma` package, ``cma.fmin2``) from ``z = 0`` with ``sigma0 = 1``
    (cma's documentation: about a quarter of the width where the optimum is expected), the box as
    cma's ``bounds``, IPOP restarts (``restarts=9, incpopsize=2``: each restart doubles the
    population), every population evaluated as one batch (``parallel_objective``).
``ngopt``
    nevergrad's ``NGOpt`` (the optional :mod:`nevergrad` package), the recommended black-box
    optimiser, on ``ng.p.Array`` with the box as bounds (nevergrad's optimisers assume a centred,
    reduced prior: the scaled ``z``), told the budget, asked for :data:`NGOPT_WORKERS` candidates
    at a time (``num_workers``), evaluated as one batch.
``scipy_least_squares``
    :func:`scipy.optimize.least_squares` on the residuals as a user would call it: trust-region
    reflective, scipy's own finite differences (one evaluation per column), the box as bounds,
    ``x_scale`` the neighbour ranges; it stops when it converges.
``nelder_mead``
    :func:`scipy.optimize.minimize` (``method='Nelder-Mead'``, ``adaptive=True`` as scipy
    recommends for many dimensions, bounds), the initial simplex one neighbour range along each
    attribute; restarted from its best with a fresh simplex while budget remains.
``dual_annealing``
    :func:`scipy.optimize.dual_annealing` with its defaults (local search by L-BFGS-B), ``x0`` and
    ``maxfun`` the budget, on the scaled box.

The peers whose search depends on the budget they are given (:data:`BUDGET_AWARE`: the annealing
schedules, NGOpt's choice of algorithm) are run once per budget; the others' runs are anytime.
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import optimize

from walkfit._validation import (
    as_rng,
    check_callable,
    check_integer,
    check_option,
    set_fields,
    with_options,
)
from walkfit.errors import InputError
from walkfit.fitting import anneal, fit_least_squares
from walkfit.fitting._annealing import local_search
from walkfit.fitting._evaluation import BestFeasible, check_in_box

__all__ = [
    "PEERS",
    "PeerSettings",
    "BUDGET_AWARE",
    "DEFAULT_BUDGET",
    "DEFAULT_SEEDS",
    "RecordedObjective",
    "PeerResult",
    "available_peers",
    "run_peer",
    "compare_peers",
    "summarise_peers",
]

#: Every peer walkfit knows, walkfit's own first.
PEERS: tuple[str, ...] = (
    "walkfit_least_squares",
    "walkfit_sa_paper",
    "walkfit_sa_mixed",
    "cma_es",
    "ngopt",
    "scipy_least_squares",
    "nelder_mead",
    "dual_annealing",
)
#: walkfit's own methods (the rest are the peers proper).
WALKFIT_METHODS: tuple[str, ...] = PEERS[:3]
#: Peers that work in attribute units (the others in the scaled coordinates of RecordedObjective).
ATTRIBUTE_UNIT_PEERS: frozenset = frozenset({*WALKFIT_METHODS, "scipy_least_squares"})
#: Peers whose search depends on the budget they are told (run once per budget in the race).
BUDGET_AWARE: frozenset = frozenset({"walkfit_sa_paper", "walkfit_sa_mixed", "ngopt"})
#: The optional package each peer needs.
OPTIONAL_PACKAGE: dict = {"cma_es": "cma", "ngopt": "nevergrad"}
#: Default evaluation budget per run (about one Table 2 run).
DEFAULT_BUDGET: int = 1000
#: Default runs (seeds) per optimiser and clip.
DEFAULT_SEEDS: int = 5
#: Neighbour ranges per unit of the black-box peers' coordinates.
SEARCH_SCALE: float = 4.0
#: CMA-ES initial step size in those coordinates, and its IPOP restarts.
CMA_SIGMA0: float = 1.0
CMA_RESTARTS: int = 9
#: Candidates NGOpt is asked for at a time (one batch of the objective).
NGOPT_WORKERS: int = 14


class _BudgetExhausted(Exception):
    """Raised inside an optimiser's loop by :class:`RecordedObjective` (caught by :func:`run_peer`)."""


def _optional(module_name):
    """An optional module, or None when it is not installed."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # cma warns that matplotlib is missing
            return __import__(module_name)
    except ImportError:
        return None


def available_peers() -> tuple[str, ...]:
    """The peers that can run here: :data:`PEERS` less those whose optional package is missing.

    Examples
    --------
    >>> set(available_peers()) <= set(PEERS)
    True
    >>> 'walkfit_least_squares' in available_peers()
    True
    """
    return tuple(name for name in PEERS
                 if name not in OPTIONAL_PACKAGE or _optional(OPTIONAL_PACKAGE[name]) is not None)


class RecordedObjective:
    """A walk objective with a hard evaluation budget and a record of the best reachable vector.

    Counts come from the objective's own ``nfev``. A call that would go beyond the budget
    evaluates only what is left (the first rows of a batch) and then raises an internal exception
    that :func:`run_peer` catches. Every improvement of the best reachable vector is recorded with
    the evaluations and the wall time so far (:attr:`events`).

    Parameters
    ----------
    objective : WalkObjective
        Needs ``evaluate_reach``, ``nfev``, ``lower``, ``upper``, ``steps`` (and ``residuals`` for
        the least-squares peers).
    budget : int
        Maximum number of evaluations, >= 1.
    origin : array_like, shape (D,), optional
        With it, ``__call__`` takes the peers' coordinates ``z``: ``x = origin + z * scale``,
        ``scale`` = :data:`SEARCH_SCALE` neighbour ranges.

    Attributes
    ----------
    best : BestFeasible
        The best reachable vector evaluated (the lowest unreachable one while there is none).
    events : list of (int, float, float)
        ``(evaluations, wall seconds, best value)`` after each improvement.

    Examples
    --------
    >>> from walkfit.fitting import WalkObjective
    >>> from walkfit.mocap import synthetic_reference
    >>> f = WalkObjective(synthetic_reference(seed=0))
    >>> g = RecordedObjective(f, budget=3)
    >>> value = g(f.default_vector()); g.used, g.remaining, g.events[0][0]
    (1, 2, 1)
    """

    def __init__(self, objective, budget, origin=None):
        check_callable(objective, "objective")
        for name in ("nfev", "evaluate_reach", "lower", "upper", "steps"):
            if not hasattr(objective, name):
                raise InputError(f"objective must have {name!r} (a walkfit WalkObjective)")
        self.objective = objective
        self.budget = check_integer(budget, "budget", min_val=1)
        self.origin = None if origin is None else np.asarray(origin, dtype=float)
        self.scale = SEARCH_SCALE * np.asarray(objective.steps, dtype=float)
        self._start = int(objective.nfev)
        self._t0 = time.perf_counter()
        self.best = None
        self.events = []
        self.exhausted = False

    @property
    def used(self) -> int:
        """Evaluations made so far, from the objective's own counter."""
        return int(self.objective.nfev) - self._start

    @property
    def remaining(self) -> int:
        """Evaluations left in the budget."""
        return self.budget - self.used

    def __getattr__(self, name):
        # everything else (lower, upper, steps, reach_weight, nfev, ...) is the objective's
        if name == "objective":
            raise AttributeError(name)
        return getattr(self.objective, name)

    def to_x(self, z):
        """The peers' coordinates in attribute units (identity without an origin)."""
        z = np.asarray(z, dtype=float)
        return z if self.origin is None else self.origin + z * self.scale

    def to_z(self, x):
        """Attribute units in the peers' coordinates (identity without an origin)."""
        x = np.asarray(x, dtype=float)
        return x if self.origin is None else (x - self.origin) / self.scale

    def _take(self, X, values, excess) -> None:
        feasible = np.asarray(excess) == 0.0
        if self.best is None:
            self.best = BestFeasible(X[:1], values[:1], feasible[:1])
        before = (bool(self.best.feasible[0]), float(self.best.values[0]))
        self.best.offer(X, values, feasible)
        after = (bool(self.best.feasible[0]), float(self.best.values[0]))
        if after != before or not self.events:
            self.events.append((self.used, time.perf_counter() - self._t0, after[1]))

    def _rows(self, X):
        """The rows of X the budget still covers (raising when none is left)."""
        left = self.remaining
        if left <= 0:
            self.exhausted = True
            raise _BudgetExhausted
        return X[:left]

    def evaluate_reach(self, x):
        """The objective's ``evaluate_reach`` (attribute units), recorded and within the budget."""
        X = np.atleast_2d(np.asarray(x, dtype=float))
        rows = self._rows(X)
        values, excess = self.objective.evaluate_reach(rows)
        self._take(rows, values, excess)
        if len(rows) < len(X):
            self.exhausted = True
            raise _BudgetExhausted
        return (float(values[0]), float(excess[0])) if np.ndim(x) == 1 else (values, excess)

    def residuals(self, x, with_values=False):
        """The objective's ``residuals`` (attribute units), recorded and within the budget."""
        X = np.atleast_2d(np.asarray(x, dtype=float))
        if len(X) > self.remaining:
            self.exhausted = True
            raise _BudgetExhausted
        r, values, excess = self.objective.residuals(X, with_values=True)
        self._take(X, values, excess)
        single = np.ndim(x) == 1
        r = r[0] if single else r
        if not with_values:
            return r
        return (r, float(values[0]), float(excess[0])) if single else (r, values, excess)

    def __call__(self, z):
        """The objective at the peers' coordinates ``z`` (D,) or (B, D)."""
        values, _ = self.evaluate_reach(self.to_x(z))
        return values


@dataclass(frozen=True)
class PeerResult:
    """What one peer run found.

    Attributes
    ----------
    optimiser : str
        Name from :data:`PEERS`.
    x : ndarray of shape (D,)
        Best reachable vector evaluated.
    fun : float
        Its objective value.
    reachable : bool
        False when the run evaluated no reachable vector (``x`` is then the lowest unreachable).
    nfev : int
        Evaluations, from the objective's own counter (<= ``budget``).
    budget : int
    wall : float
        Wall time in seconds.
    seed : int
        The seed it ran with.
    stopped_by_budget : bool
        True when the hard budget stopped it.
    message : str
        The optimiser's message, or a note that the budget stopped it.
    events : list of (int, float, float)
        ``(evaluations, wall seconds, best value)`` at every improvement.
    """

    optimiser: str
    x: np.ndarray
    fun: float
    reachable: bool
    nfev: int
    budget: int
    wall: float
    seed: int
    stopped_by_budget: bool
    message: str
    events: list


def _run_walkfit_least_squares(f, x0, budget, seed):

    return fit_least_squares(f, x0, max_nfev=budget, seed=seed).message


def _run_walkfit_sa(f, x0, budget, seed, neighbour):

    check_integer(budget, "budget", min_val=4)   # the start, a climb's test and two SA iterations
    climbed = local_search(f, x0, iterations=max(budget // 2, 1))
    left = budget - 2 - climbed.nfev               # the start, the climb, the annealing's start
    messages = [f"local search: {climbed.nit} iterations, {climbed.nfev} evaluations"]
    if left >= 2:
        # the paper's T0 and C: anneal's defaults
        result = anneal(f, climbed.x, schedule="power", iterations=left, local_search=False,
                        seed=seed, neighbour=neighbour)
        messages.append(result.message)
    return "; ".join(messages)


def _run_cma_es(f, x0, budget, seed):
    cma = _optional("cma")
    lower, upper = f.to_z(f.lower), f.to_z(f.upper)
    options = {"bounds": [lower.tolist(), upper.tolist()], "maxfevals": budget, "seed": seed,
               "verbose": -9}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _, es = cma.fmin2(None, np.zeros(len(x0)), CMA_SIGMA0, options, restarts=CMA_RESTARTS,
                          incpopsize=2, parallel_objective=lambda Z: list(f(np.asarray(Z))))
    return ", ".join(f"{k}={v}" for k, v in es.stop().items())


def _run_ngopt(f, x0, budget, seed):
    ng = _optional("nevergrad")
    lower, upper = f.to_z(f.lower), f.to_z(f.upper)
    parametrization = ng.p.Array(init=np.zeros(len(x0))).set_bounds(lower, upper)
    parametrization.random_state = np.random.RandomState(seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        optimiser = ng.optimizers.NGOpt(parametrization=parametrization, budget=budget,
                                        num_workers=NGOPT_WORKERS)
        try:
            while f.remaining > 0:
                asked = [optimiser.ask() for _ in range(min(NGOPT_WORKERS, f.remaining))]
                values = f(np.array([c.value for c in asked]))
                for candidate, value in zip(asked, values):
                    optimiser.tell(candidate, float(value))
        except (TypeError, ValueError) as exc:   # nevergrad's own failures, reported as such
            return f"nevergrad raised {type(exc).__name__}: {exc}"
    return f"budget spent ({type(optimiser.optim).__name__})"


def _run_scipy_least_squares(f, x0, budget, seed):
    res = optimize.least_squares(f.residuals, x0, bounds=(f.lower, f.upper),
                                 x_scale=np.asarray(f.steps, dtype=float), max_nfev=budget)
    return str(res.message)


def _run_nelder_mead(f, x0, budget, seed):
    z = np.zeros(len(x0))
    bounds = list(zip(f.to_z(f.lower), f.to_z(f.upper)))
    messages = []
    while f.remaining > len(x0) + 1:
        simplex = np.vstack([z, z + np.eye(len(z)) / SEARCH_SCALE])
        simplex = np.clip(simplex, f.to_z(f.lower), f.to_z(f.upper))
        res = optimize.minimize(f, z, method="Nelder-Mead", bounds=bounds,
                                options={"maxfev": f.remaining, "adaptive": True,
                                         "initial_simplex": simplex})
        messages.append(str(res.message))
        z = f.to_z(f.best.x[0])
    return f"{len(messages)} start(s): {messages[-1] if messages else ''}"


def _run_dual_annealing(f, x0, budget, seed):
    bounds = list(zip(f.to_z(f.lower), f.to_z(f.upper)))
    res = optimize.dual_annealing(f, bounds, maxfun=budget, x0=np.zeros(len(x0)),
                                  rng=np.random.default_rng(seed))
    return str(res.message)


#: How each peer runs: ``runner(f, x0, budget, seed)``; ``f`` a :class:`RecordedObjective`.
_RUNNERS = {
    "walkfit_least_squares": _run_walkfit_least_squares,
    "walkfit_sa_paper": lambda f, x0, budget, seed: _run_walkfit_sa(f, x0, budget, seed,
                                                                     "one-attribute"),
    "walkfit_sa_mixed": lambda f, x0, budget, seed: _run_walkfit_sa(f, x0, budget, seed, "mixed"),
    "cma_es": _run_cma_es,
    "ngopt": _run_ngopt,
    "scipy_least_squares": _run_scipy_least_squares,
    "nelder_mead": _run_nelder_mead,
    "dual_annealing": _run_dual_annealing,
}


def run_peer(name, objective, x0, *, budget, seed=None) -> PeerResult:
    """Run one peer on a walk objective with a hard evaluation budget.

    Parameters
    ----------
    name : str
        One of :func:`available_peers`.
    objective : WalkObjective
        The objective (its box, neighbour ranges and counter are used).
    x0 : array_like of shape (D,)
        Start vector (inside the box).
    budget : int
        Evaluation budget, >= 1 (>= 4 for walkfit's annealing).
    seed : int or None
        Seed of the peer's randomness; normalised with ``np.random.default_rng``, from which the
        optimiser's own seed is drawn.

    Returns
    -------
    PeerResult

    Examples
    --------
    >>> from walkfit.fitting import WalkObjective
    >>> from walkfit.mocap import synthetic_reference
    >>> f = WalkObjective(synthetic_reference(seed=0))
    >>> r = run_peer('nelder_mead', f, f.default_vector(), budget=200, seed=1)
    >>> r.nfev == f.nfev <= 200, r.fun < f(f.default_vector()), r.reachable
    (True, True, True)
    """
    check_option(name, "name", PEERS)
    if name not in available_peers():
        raise InputError(f"peer {name!r} needs the optional package {OPTIONAL_PACKAGE[name]!r}, "
                         "which is not installed")
    x0 = check_in_box(objective, np.asarray(x0, dtype=float))
    run_seed = int(as_rng(seed).integers(1, 2**31 - 1))
    f = RecordedObjective(objective, budget,
                          origin=None if name in ATTRIBUTE_UNIT_PEERS else x0)
    start = time.perf_counter()
    try:
        message = _RUNNERS[name](f, x0, budget, run_seed)
    except _BudgetExhausted:
        message = f"stopped by the evaluation budget ({budget})"
    wall = time.perf_counter() - start
    if f.best is None:
        raise InputError(f"peer {name!r} made no evaluation within a budget of {budget}")
    return PeerResult(
        optimiser=name, x=f.best.x[0].copy(), fun=float(f.best.values[0]),
        reachable=bool(f.best.feasible[0]), nfev=f.used, budget=int(budget), wall=wall,
        seed=run_seed, stopped_by_budget=f.exhausted, message=message, events=list(f.events))


@dataclass(frozen=True)
class _PeerTask:
    reference: object
    optimiser: str
    run: int
    seed: int
    budget: int
    objective_factory: object


def _run_peer_task(task: _PeerTask) -> dict:
    from walkfit.experiments._table2 import make_objective, start_vector

    objective = make_objective(task.reference, task.objective_factory)
    x0 = start_vector(task.reference)
    r = run_peer(task.optimiser, objective, x0, budget=task.budget, seed=task.seed)
    return {
        "clip": task.reference.name,
        "optimiser": task.optimiser,
        "run": task.run,
        "seed": task.seed,
        "budget": task.budget,
        "fun": r.fun,
        "reachable": r.reachable,
        "nfev": r.nfev,
        "wall": r.wall,
        "stopped_by_budget": r.stopped_by_budget,
        "message": r.message,
    }


@dataclass(frozen=True)
class PeerSettings:
    """The runs of :func:`compare_peers`, validated when made.

    Parameters
    ----------
    budget : int, default 1000
        Evaluations per run, the same for every peer.
    seeds : int, default 5
        Runs (seeds) per peer and clip.
    optimisers : sequence of str or None
        Peers to run, names of :data:`PEERS` (default :func:`available_peers`).
    seed : int, default 0
        Master seed; each run's seed is derived from it keyed by clip, optimiser and run index.

    Examples
    --------
    >>> PeerSettings(budget=200, optimisers=["nelder_mead"]).optimisers
    ('nelder_mead',)
    """

    budget: int = DEFAULT_BUDGET
    seeds: int = DEFAULT_SEEDS
    optimisers: tuple | None = None
    seed: int = 0

    def __post_init__(self):
        names = None if self.optimisers is None else tuple(
            check_option(name, "optimisers", PEERS) for name in self.optimisers)
        set_fields(self, budget=check_integer(self.budget, "budget", min_val=1),
                   seeds=check_integer(self.seeds, "seeds", min_val=1),
                   optimisers=names, seed=check_integer(self.seed, "seed", min_val=0))

    def available_optimisers(self) -> tuple[str, ...]:
        """The peers to run; an :class:`~walkfit.errors.InputError` for one not installed here."""
        names = available_peers() if self.optimisers is None else self.optimisers
        missing = [n for n in names if n not in available_peers()]
        if missing:
            raise InputError(f"optimisers {missing} are not available here (optional package missing)")
        return names


def compare_peers(clips=None, *, settings: PeerSettings | None = None, jobs=1, scheduler=None,
                  progress=None, objective_factory=None, clip_dir=None, **options) -> pd.DataFrame:
    """Run every peer on every clip with the same budget; one row per run.

    Parameters
    ----------
    clips : sequence of str or ReferenceWalk, or None
        As for :func:`walkfit.experiments.run_table2` (default: the four CMU styles).
    settings : PeerSettings, optional
        The budget, the seeds per peer and clip, the peers and the master seed (default
        ``PeerSettings()``).
    jobs, scheduler, progress
        As for :func:`walkfit.experiments.run_tasks`.
    objective_factory : callable or None
        ``factory(reference) -> objective``; default :class:`walkfit.fitting.WalkObjective`.
    clip_dir : str or Path or None
        Folder for clip names.
    **options
        Fields of :class:`PeerSettings` that replace those of ``settings`` (``budget=250``, ...);
        any other name is an :class:`~walkfit.errors.InputTypeError`.

    Returns
    -------
    pandas.DataFrame
        Columns ``clip, optimiser, run, seed, budget, fun, reachable, nfev, wall,
        stopped_by_budget, message``; ``nfev`` is the objective's own count.
    """
    from walkfit.experiments._distributed import run_tasks, validate_jobs
    from walkfit.experiments._table2 import derive_seed, resolve_references

    settings = with_options(settings, PeerSettings, options)
    validate_jobs(jobs)
    names = settings.available_optimisers()
    references = resolve_references(clips, clip_dir)
    tasks = [
        _PeerTask(ref, name, k, derive_seed(settings.seed, "peers", ref.name, name, k),
                  settings.budget, objective_factory)
        for ref in references for name in names for k in range(settings.seeds)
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
        is there because one run stuck far from the others dominates a mean.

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
