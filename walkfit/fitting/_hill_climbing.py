"""Hill climbing one attribute at a time (the paper's Fig. 2).

For each attribute ``d`` in turn (Table 1's order), repeatedly evaluate the two neighbours of the
current vector along ``d`` (``x -+ r_d e_d``, see :mod:`walkfit.fitting._neighbours`) and move to
the better one while it is not worse than the current vector (``f(best) <= f(current)``, as in the
paper). Because equal values also move, a plateau (an attribute the objective does not see) would
walk forever: at most ``max_steps_per_attribute`` iterations are spent on each attribute.

**One hill-climbing iteration** is one such neighbourhood test: two candidates evaluated (2 of
``nfev``) and one move or the end of that attribute. This is how local search iterations are
counted against the total budget when it runs before simulated annealing (Fig. 10).

The parts: :func:`axis_test` is one iteration; :func:`climb` runs the passes over the attributes
and returns a :class:`ClimbRecord` (where the climb ended, its counts and one row per iteration);
:func:`hill_climb` is the public search, the record turned into a :class:`FitResult`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from walkfit._validation import check_callable, check_integer
from walkfit.fitting._evaluation import BestFeasible, check_start, evaluate_reach, penalty_level
from walkfit.fitting._neighbours import axis_neighbours, resolve_steps
from walkfit.fitting._result import FitResult, IterationInfo, make_trace

#: Default cap of iterations spent on one attribute.
DEFAULT_MAX_STEPS_PER_ATTRIBUTE: int = 20
#: Default cap of iterations in total.
DEFAULT_MAX_ITERATIONS: int = 10_000
#: Objective evaluations of one hill-climbing iteration (the two neighbours along one attribute).
EVALUATIONS_PER_ITERATION: int = 2


@dataclass(frozen=True)
class ClimbSettings:
    """The caps a climb ran with (a precomputed climb is only reused with the same ones).

    Attributes
    ----------
    steps : tuple of float
        Neighbour ranges, one per dimension.
    max_steps_per_attribute : int
        Cap of iterations per attribute and pass.
    max_iterations : int
        Cap of iterations in total.
    sweeps : int
        Cap of passes over the attributes.
    """

    steps: tuple
    max_steps_per_attribute: int
    max_iterations: int
    sweeps: int


@dataclass(slots=True)
class AxisTest:
    """One hill-climbing iteration: the better neighbour along one attribute, and the verdict.

    Attributes
    ----------
    candidate : ndarray, shape (D,)
        The better of the two neighbours.
    value : float
        Its objective.
    delta : float
        ``value - f(current)``.
    dimension : int
        The attribute tested.
    step : float
        ``candidate - current`` along it: ``-r_d`` or ``+r_d`` (0 along the others).
    moved : bool
        ``delta <= 0`` (the paper's "not worse"): the candidate becomes current.
    tested, tested_values, tested_feasible : ndarray, shapes (2, D), (2,), (2,)
        Both neighbours, their values and whether each is feasible (for the best feasible).
    """

    candidate: np.ndarray
    value: float
    delta: float
    dimension: int
    step: float
    moved: bool
    tested: np.ndarray
    tested_values: np.ndarray
    tested_feasible: np.ndarray

    @property
    def move(self) -> np.ndarray:
        """``candidate - current``, shape (D,)."""
        move = np.zeros(self.candidate.shape)
        move[self.dimension] = self.step
        return move


def axis_test(objective, x: np.ndarray, fx: float, dimension: int, steps: np.ndarray) -> AxisTest:
    """Evaluate the two neighbours of ``x`` along ``dimension`` and decide (one iteration).

    Examples
    --------
    >>> test = axis_test(lambda X: np.sum((X - 1.0) ** 2, axis=1), np.zeros(2), 2.0, 0,
    ...                  np.array([0.5, 0.5]))
    >>> test.candidate, test.delta, test.moved, test.move
    (array([0.5, 0. ]), -0.75, True, array([0.5, 0. ]))
    """
    candidates = axis_neighbours(x, dimension, steps)
    values, feasible = evaluate_reach(objective, candidates)
    better = int(np.argmin(values))
    delta = float(values[better] - fx)
    step = -steps[dimension] if better == 0 else steps[dimension]
    return AxisTest(candidates[better], float(values[better]), delta, dimension, float(step),
                    delta <= 0.0, candidates, values, feasible)


@dataclass(frozen=True, eq=False)
class ClimbRecord:
    """What one climb did: where it started and ended, its counts, and one row per iteration.

    Attributes
    ----------
    x0 : ndarray, shape (D,)
        Start.
    fun0 : float
        Objective of the start.
    x : ndarray, shape (D,)
        Where the climb ended.
    fun : float
        Its objective.
    best_x : ndarray, shape (D,)
        The best feasible vector evaluated, the start included (:class:`BestFeasible`).
    best_fun : float
        Its objective.
    best_feasible : bool
        False when no feasible vector was evaluated (``best_x`` is then the lowest infeasible).
    best : ndarray of float, shape (nit,)
        ``best_fun`` after each iteration.
    current, delta : ndarray of float, shape (nit,)
        Objective after each iteration, and the better neighbour's value minus the current one.
    accepted : ndarray of bool, shape (nit,)
    dimension : ndarray of int, shape (nit,)
        The attribute tested.
    moves : ndarray, shape (nit, D)
        The better neighbour minus the current vector (``-+r_d`` at the attribute tested).
    x_history : ndarray, shape (nit, D)
        Current vector after each iteration.
    nfev : int
        Evaluations of the climb, 2 per iteration (the start's not included).
    message : str
        Why the climb ended.
    stopped : bool
        True when the callback stopped it.
    settings : ClimbSettings
    """

    x0: np.ndarray
    fun0: float
    x: np.ndarray
    fun: float
    best_x: np.ndarray
    best_fun: float
    best_feasible: bool
    best: np.ndarray
    current: np.ndarray
    delta: np.ndarray
    accepted: np.ndarray
    dimension: np.ndarray
    moves: np.ndarray
    x_history: np.ndarray
    nfev: int
    message: str
    stopped: bool
    settings: ClimbSettings

    @property
    def nit(self) -> int:
        """Iterations run."""
        return len(self.current)

    @classmethod
    def empty(cls, x0: np.ndarray, fun0: float, settings: ClimbSettings,
              feasible: bool = True) -> ClimbRecord:
        """The record of no climb at all (a run without local search): it ends at its start."""
        dim = x0.shape[0]
        return cls(x0=x0, fun0=fun0, x=x0, fun=fun0, best_x=x0, best_fun=fun0,
                   best_feasible=bool(feasible), best=np.zeros(0), current=np.zeros(0), delta=np.zeros(0),
                   accepted=np.zeros(0, dtype=bool), dimension=np.zeros(0, dtype=np.int64),
                   moves=np.zeros((0, dim)), x_history=np.zeros((0, dim)), nfev=0,
                   message="no local search", stopped=False, settings=settings)


@dataclass
class _Climber:
    """The state of a running climb: the current vector and the rows recorded so far."""

    objective: object
    x: np.ndarray
    fx: float
    steps: np.ndarray
    settings: ClimbSettings
    callback: object = None
    chain: int = 0
    best: BestFeasible = None
    rows: list = field(default_factory=list)   # (fx, delta, accepted, dimension, step, x, best)
    stopped: bool = False
    message: str = ""

    @property
    def out_of_budget(self) -> bool:
        return len(self.rows) >= self.settings.max_iterations

    def iterate(self, dimension: int) -> AxisTest:
        """One iteration along ``dimension``: test, move if not worse, record, tell the callback."""
        test = axis_test(self.objective, self.x, self.fx, dimension, self.steps)
        if test.moved:
            self.x, self.fx = test.candidate, test.value
        for k in np.argsort(-test.tested_values, kind="stable"):   # the chosen neighbour last
            chosen = test.moved and np.array_equal(test.tested[k], test.candidate)
            self.best.update(test.tested[k:k + 1], test.tested_values[k:k + 1],
                             test.tested_feasible[k:k + 1], ties=chosen)
        best_fun = float(self.best.values[0])
        self.rows.append((self.fx, test.delta, test.moved, dimension, test.step, self.x.copy(),
                          best_fun))
        iteration = len(self.rows) - 1
        if self.callback is not None and self.callback(IterationInfo(
                iteration=iteration, phase="local", chain=self.chain, x=self.x.copy(),
                fun=self.fx, best_x=self.best.x[0].copy(), best_fun=best_fun,
                temperature=float("nan"), delta=test.delta, accepted=test.moved,
                dimension=dimension)):
            self.stopped = True
            self.message = f"stopped by the callback at iteration {iteration}"
        return test

    def attribute(self, dimension: int) -> bool:
        """Climb along one attribute until a test fails, the cap, the budget or a stop; improved?"""
        improved = False
        for _ in range(self.settings.max_steps_per_attribute):
            if self.out_of_budget:
                break
            test = self.iterate(dimension)
            improved = improved or (test.moved and test.delta < 0.0)
            if self.stopped or not test.moved:
                break
        return improved

    def run(self) -> None:
        """Passes over the attributes until one improves nothing, the pass cap, budget or a stop."""
        sweeps = self.settings.sweeps
        for done in range(1, sweeps + 1):
            improved = False
            for dimension in range(self.x.shape[0]):
                improved = self.attribute(dimension) or improved
                if self.stopped or self.out_of_budget:
                    break
            if self.stopped:
                return
            if self.out_of_budget:
                self.message = (f"local search reached its budget of {self.settings.max_iterations}"
                                " iterations")
                return
            if not improved:
                self.message = f"local search ended after pass {done}: it improved nothing"
                return
        self.message = f"local search finished its {sweeps} pass(es) over the attributes"

    def record(self, x0: np.ndarray, fun0: float) -> ClimbRecord:
        dim = x0.shape[0]
        columns = list(zip(*self.rows)) if self.rows else [()] * 7
        current, delta, accepted, dimension, step, xs, best = columns
        dimension = np.array(dimension, dtype=np.int64)
        moves = np.zeros((len(dimension), dim))
        moves[np.arange(len(dimension)), dimension] = step
        return ClimbRecord(
            x0=x0, fun0=fun0, x=self.x, fun=self.fx, best_x=self.best.x[0].copy(),
            best_fun=float(self.best.values[0]), best_feasible=bool(self.best.feasible[0]),
            best=np.array(best, dtype=float), current=np.array(current, dtype=float),
            delta=np.array(delta, dtype=float),
            accepted=np.array(accepted, dtype=bool), dimension=dimension, moves=moves,
            x_history=np.array(xs, dtype=float).reshape(len(xs), dim),
            nfev=EVALUATIONS_PER_ITERATION * len(self.rows), message=self.message,
            stopped=self.stopped, settings=self.settings)


def climb(objective, x, fx, settings: ClimbSettings, callback=None, chain: int = 0,
          feasible: bool = True) -> ClimbRecord:
    """The hill-climbing loop from ``x`` (objective ``fx``); used by :func:`~walkfit.fitting.anneal` too.

    Parameters
    ----------
    objective : callable
        ``(B, D) -> (B,)``.
    x : ndarray, shape (D,)
        Start.
    fx : float
        Objective of the start.
    settings : ClimbSettings
        Neighbour ranges and caps.
    callback : callable or None
        ``callback(IterationInfo) -> bool``; True stops.
    chain : int
        Chain index reported to the callback.
    feasible : bool, default True
        Whether the start is feasible (reachable).

    Returns
    -------
    ClimbRecord
    """
    start = np.array(x, dtype=float)
    best = BestFeasible(start[None, :], np.array([float(fx)]), np.array([bool(feasible)]))
    climber = _Climber(objective, start.copy(), float(fx), np.asarray(settings.steps, dtype=float),
                       settings, callback, chain, best)
    climber.run()
    return climber.record(start, float(fx))


def hill_climb(objective, x0, *, steps=None,
               max_steps_per_attribute: int = DEFAULT_MAX_STEPS_PER_ATTRIBUTE,
               max_iterations: int = DEFAULT_MAX_ITERATIONS, sweeps: int = 1,
               callback=None) -> FitResult:
    """Hill climbing one attribute at a time (Fig. 2).

    For each attribute d (in order), evaluate the two neighbours ``x -+ steps[d] e_d`` and move
    to the better one while it is not worse than the current vector; at most
    ``max_steps_per_attribute`` iterations per attribute, so plateaus end. One iteration = one
    neighbourhood test (two evaluations). Deterministic: there is no randomness.

    Parameters
    ----------
    objective : callable
        Maps a batch ``(B, D)`` to ``(B,)`` (e.g. :class:`~walkfit.fitting.WalkObjective`).
    x0 : array_like, shape (D,)
        Start vector.
    steps : array_like, shape (D,), optional
        Neighbour ranges; default the objective's ``steps`` (a
        :class:`~walkfit.fitting.WalkObjective`'s: Table 1's, then its model's components'), else
        Table 1's (``walkfit.walk.NEIGHBOUR_STEPS``, D = 14).
    max_steps_per_attribute : int, default 20
        Cap of iterations per attribute, >= 1.
    max_iterations : int, default 10000
        Cap of iterations in total, >= 0.
    sweeps : int, default 1
        Passes over all attributes (the paper: 1); stops early after a pass without improvement.
    callback : callable, optional
        Called after every iteration with an :class:`IterationInfo`; returning True stops.

    Returns
    -------
    FitResult
        ``trace['phase']`` is ``'local'`` throughout; ``nfev = 1 + 2 nit``; ``moves`` holds the
        better neighbour minus the current vector of every iteration.

    Examples
    --------
    >>> f = lambda X: np.sum((X - 1.0) ** 2, axis=1)
    >>> r = hill_climb(f, [0.0, 0.0], steps=[0.25, 0.5])
    >>> r.x, r.nit, r.nfev  # 4 moves + 1 failed test on x[0], 2 moves + 1 test on x[1]
    (array([1., 1.]), 8, 17)
    """
    x = check_start(x0)
    settings = ClimbSettings(
        steps=tuple(resolve_steps(steps, x.shape[0], objective).tolist()),
        max_steps_per_attribute=check_integer(max_steps_per_attribute, "max_steps_per_attribute",
                                              min_val=1),
        max_iterations=check_integer(max_iterations, "max_iterations", min_val=0),
        sweeps=check_integer(sweeps, "sweeps", min_val=1))
    check_callable(callback, "callback", allow_none=True)
    values, feasible = evaluate_reach(objective, x[None, :])
    f0 = float(values[0])
    record = climb(objective, x, f0, settings, callback, feasible=bool(feasible[0]))
    n = record.nit
    trace = make_trace(["local"] * n, record.current, record.best, np.full(n, np.nan),
                       record.delta, record.accepted, record.dimension, np.full(n, np.nan))
    return FitResult(
        x=record.best_x, fun=record.best_fun, nit=n, nfev=1 + record.nfev, message=record.message,
        success=bool(record.best_feasible and record.best_fun < penalty_level(objective)), trace=trace,
        x_history=record.x_history, x0=x, fun0=f0, n_local=n,
        settings={"method": "hill_climb", "max_steps_per_attribute": settings.max_steps_per_attribute,
                  "max_iterations": settings.max_iterations, "sweeps": settings.sweeps,
                  "steps": list(settings.steps)},
        moves=record.moves,
    )
