"""Fitting as the least-squares problem it is: eq. (1)-(2) is ``sum r_i^2`` in 14 numbers.

:meth:`walkfit.fitting.WalkObjective.residuals` gives the weighted residual vector ``r`` of a walk
(``sum r^2`` is the continuous objective): every sampled joint coordinate's weighted difference
from the reference, and last ``sqrt(w) e``, the reach excess ``e`` (how much the legs were clamped,
in metres) times the square root of a weight. :func:`fit_least_squares` minimises it with scipy's
trust-region reflective method (:func:`scipy.optimize.least_squares`, ``method='trf'``) inside
Table 1's box, in three parts:

1. **The Jacobian as one batch.** ``jac(x)`` perturbs each attribute by ``diff_step`` times its
   neighbour range (forward, or backward where the box ends) and evaluates the 14 perturbed
   vectors as one ``(14, 14)`` batch of the objective: 14 evaluations, one generator call
   (:class:`ResidualProblem`). The residuals at ``x`` itself are the ones scipy has just asked for.
2. **The edge of reach by continuation.** The best walks lie at the edge of reach. The reach
   weight grows over the stages (:data:`REACH_WEIGHTS`: 1e2, 1e4, 1e6), each stage starting where
   the one before ended: the first finds the valley with a soft edge, the last pushes the excess
   to a fraction of a micrometre. (One stage at 1e6 from the default walk stalls on the stiff edge:
   docs/FITTING.md.)
3. **Back to reachable.** The last iterate usually lies a hair beyond the edge (the penalised
   optimum always does when the edge is active). One batch of :data:`BACK_OFF_CANDIDATES`
   candidates goes back: multiples of the Gauss-Newton step on ``e(x) = 0`` (the excess's
   gradient from the last Jacobian) and points on the segment to the best reachable vector so far.

The result's ``x`` is the best **reachable** vector evaluated (:class:`BestFeasible`), so an
unreachable walk is never returned while a reachable one was seen. When the budget is not spent,
the search restarts from the best vector moved at random by up to ``restart_spread`` neighbour
ranges per attribute (drawn from ``seed``), and keeps the best over all starts.

``nfev`` counts every evaluation: the trial points, every Jacobian's stencil and the back-off
batch; it equals what the objective's own counter adds. One **iteration** is one trial point of
the trust-region method (or one back-off batch); the trace has a row per iteration and the
callback is called after each.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize

from walkfit._validation import (
    as_rng,
    check_bool,
    check_callable,
    check_integer,
    check_positive,
    check_scalar,
    set_fields,
    with_options,
)
from walkfit.errors import InputError
from walkfit.fitting._evaluation import BestFeasible, check_in_box, check_start, penalty_level
from walkfit.fitting._result import FitResult, IterationInfo, make_trace

#: Default budget of objective evaluations (Jacobians included).
DEFAULT_MAX_NFEV: int = 500
#: Largest budget of evaluations: at the 2,000-3,300 single-vector evaluations per second that
#: ``python -m walkfit bench`` measures on the 2-core development machine, 1,000,000 take 5 to 8
#: minutes; the trace keeps one row per iteration.
MAX_NFEV: int = 1_000_000
#: The reach weights of the continuation stages (m^2 of objective per m^2 of clamped length).
REACH_WEIGHTS: tuple[float, ...] = (1e2, 1e4, 1e6)
#: Finite-difference step, in neighbour ranges of each attribute.
DIFF_STEP: float = 1e-6
#: Candidates of the back-off batch: as many Gauss-Newton multiples as segment points.
BACK_OFF_CANDIDATES: int = 24
#: How far a restart moves each attribute from the best vector at most, in neighbour ranges.
RESTART_SPREAD: float = 2.0
#: The smallest budget left for a restart to be worth it (about three Jacobians).
MIN_RESTART_EVALUATIONS: int = 50
#: Relative tolerances of each stage (scipy's ftol and xtol).
STAGE_TOLERANCE: float = 1e-10
#: Trust-region iterations of a stage at most (each a trial point and, mostly, a Jacobian): a
#: stage does not spend a long budget on the stiff edge before the next, stiffer one.
STAGE_ITERATIONS: int = 10
_MULTIPLES = np.array([1.0, 1.1, 1.25, 1.5, 2.0, 3.0, 4.0, 6.0, 10.0, 20.0, 50.0, 100.0])


class _Stop(Exception):
    """Raised inside scipy's loop: the budget is spent or the callback asked to stop."""


@dataclass(frozen=True)
class LeastSquaresSettings:
    """The options of :func:`fit_least_squares`, validated when made.

    Parameters
    ----------
    max_nfev : int, default 500
        Budget of objective evaluations, Jacobians and the back-off included, in
        ``[D + 2, MAX_NFEV]``: one step takes the start, D evaluations of the Jacobian and the
        trial (:data:`MAX_NFEV`).
    reach_weights : sequence of float, default (1e2, 1e4, 1e6)
        The reach weights of the continuation stages, each > 0.
    diff_step : float, default 1e-6
        Finite-difference step, in neighbour ranges.
    restarts : bool, default True
        Spend the budget left after a start on restarts near the best vector.
    restart_spread : float, default 2
        A restart moves each attribute by a uniform draw of up to this many neighbour ranges.

    Examples
    --------
    >>> LeastSquaresSettings(max_nfev=100, reach_weights=[10]).reach_weights
    (10.0,)
    """

    max_nfev: int = DEFAULT_MAX_NFEV
    reach_weights: tuple = REACH_WEIGHTS
    diff_step: float = DIFF_STEP
    restarts: bool = True
    restart_spread: float = RESTART_SPREAD

    def __post_init__(self):
        weights = tuple(check_positive(w, f"reach_weights[{k}]")
                        for k, w in enumerate(self.reach_weights))
        if not weights:
            raise InputError("reach_weights must hold at least one weight, got none")
        set_fields(
            self, max_nfev=check_integer(self.max_nfev, "max_nfev", min_val=2, max_val=MAX_NFEV),
            reach_weights=weights, diff_step=check_positive(self.diff_step, "diff_step"),
            restarts=check_bool(self.restarts, "restarts"),
            restart_spread=check_scalar(self.restart_spread, "restart_spread", min_val=0))

    def report(self, seed) -> dict:
        """The settings as :attr:`FitResult.settings` records them."""
        return {"method": "least_squares", "max_nfev": self.max_nfev,
                "reach_weights": list(self.reach_weights), "diff_step": self.diff_step,
                "restarts": self.restarts, "restart_spread": self.restart_spread,
                "seed": int(seed) if isinstance(seed, (int, np.integer)) else None}


class _Trace:
    """The rows of the trace: one per iteration (a trial point, or a back-off batch)."""

    def __init__(self):
        self.rows = []   # (phase, current, best, delta, accepted, x, move)

    def add(self, phase, current, best, delta, accepted, x, move):
        self.rows.append((phase, float(current), float(best), float(delta), bool(accepted),
                          np.array(x, dtype=float), np.array(move, dtype=float)))

    def __len__(self):
        return len(self.rows)


class ResidualProblem:
    """The objective's residuals as scipy asks for them, with the reach weight of a stage.

    ``fun(x)`` evaluates one vector, ``jac(x)`` the forward-difference stencil of ``x`` as one
    batch. Every evaluation updates the best reachable vector (:attr:`best`) and the current
    iterate (the trust-region method accepts a trial point whose cost is lower); a call that the
    budget cannot cover raises :class:`_Stop` instead.

    Parameters
    ----------
    objective : WalkObjective
        Needs ``residuals(X, with_values=True)``, ``reach_weight``, ``lower``, ``upper``, ``steps``.
    budget : int
        Evaluations this problem may make.
    diff_step : float
        Finite-difference step in neighbour ranges.
    callback : callable or None
        ``callback(IterationInfo)`` after every trial point; True stops.
    """

    def __init__(self, objective, budget: int, diff_step: float, callback, trace: _Trace,
                 best: BestFeasible):
        self.objective, self.budget, self.callback, self.trace = objective, budget, callback, trace
        self.used = 0
        self.best = best
        self.h = diff_step * np.asarray(objective.steps, dtype=float)
        self.weight_scale = 1.0
        self.stopped_by_callback = False
        self.current_x = self.current_r = self.current_value = None
        self.last = (None, None)          # (x, unscaled residuals) of the last fun call
        self.reach_gradient = None        # d excess / dx from the last Jacobian

    def set_reach_weight(self, weight: float) -> None:
        """The reach weight of the next stage."""
        self.weight_scale = float(np.sqrt(weight / self.objective.reach_weight))

    def _evaluate(self, X):
        n = X.shape[0]
        if self.used + n > self.budget:
            raise _Stop
        R, values, excess = self.objective.residuals(X, with_values=True)
        self.used += n
        self.best.offer(X, values, excess == 0.0)
        return R, values

    def _scaled(self, r):
        r = r.copy()
        r[..., -1] *= self.weight_scale
        return r

    def _cost(self, r) -> float:
        return float(np.sum(self._scaled(r) ** 2))

    @property
    def current_excess(self) -> float:
        """The reach excess (m) of the current iterate."""
        return float(self.current_r[-1]) / float(np.sqrt(self.objective.reach_weight))

    def start_at(self, x, r, value):
        """Make ``x`` (residuals ``r``, objective ``value``) the current iterate."""
        self.current_x, self.current_r, self.current_value = x.copy(), r, float(value)
        self.last = (self.current_x, r)

    def fun(self, x):
        if np.array_equal(x, self.current_x):      # a stage's first call: known, not evaluated
            self.last = (self.current_x, self.current_r)
            return self._scaled(self.current_r)
        R, values = self._evaluate(x[None, :])
        r, value = R[0], float(values[0])
        before_x, before_value = self.current_x, self.current_value
        accepted = self._cost(r) < self._cost(self.current_r)
        if accepted:
            self.start_at(x, r, value)
        self.last = (x.copy(), r)
        self._report(value - before_value, x - before_x, accepted)
        return self._scaled(r)

    def _report(self, delta: float, move, accepted: bool):
        best_value = float(self.best.values[0])
        self.trace.add("least_squares", self.current_value, best_value, delta, accepted,
                       self.current_x, move)
        if self.callback is not None and self.callback(IterationInfo(
                iteration=len(self.trace) - 1, phase="least_squares", chain=0,
                x=self.current_x.copy(), fun=self.current_value, best_x=self.best.x[0].copy(),
                best_fun=best_value, temperature=float("nan"), delta=float(delta),
                accepted=accepted, dimension=-1)):
            self.stopped_by_callback = True
            raise _Stop

    def jac(self, x):
        x_last, r0 = self.last
        if x_last is None or not np.array_equal(x_last, x):
            R0, _ = self._evaluate(x[None, :])
            r0 = R0[0]
        steps = np.where(x + self.h <= self.objective.upper, self.h, -self.h)
        R, _ = self._evaluate(x + np.diag(steps))
        J = ((R - r0) / steps[:, None]).T             # (M, D), unscaled
        self.reach_gradient = J[-1] / np.sqrt(self.objective.reach_weight)
        J[-1] *= self.weight_scale
        return J


def _back_off(problem: ResidualProblem, x, excess: float, anchor):
    """One batch back to reachable from ``x`` (excess ``excess`` > 0): Gauss-Newton multiples
    on ``e = 0`` in neighbour-range coordinates, and the segment towards ``anchor``."""
    objective = problem.objective
    candidates = []
    g = problem.reach_gradient
    n_newton = len(_MULTIPLES) if g is not None and np.any(g != 0) else 0
    if n_newton:
        scale = np.asarray(objective.steps, dtype=float) ** 2
        step = -excess * scale * g / float(np.sum(scale * g * g))
        candidates.append(x + _MULTIPLES[:, None] * step)
    fractions = 4.0 ** -np.arange(1, BACK_OFF_CANDIDATES - n_newton + 1)
    candidates.append(x + fractions[:, None] * (anchor - x))
    X = np.clip(np.concatenate(candidates), objective.lower, objective.upper)
    left = problem.budget - problem.used
    if left <= 0:
        return
    problem._evaluate(X[:left])


def _stage(problem: ResidualProblem, x0, weight: float, iterations: int = STAGE_ITERATIONS) -> None:
    """One continuation stage from ``x0`` with reach weight ``weight``, at most ``iterations``
    trust-region iterations long (it ends at the current iterate of the problem)."""
    problem.set_reach_weight(weight)
    objective = problem.objective
    optimize.least_squares(problem.fun, x0, jac=problem.jac,
                           bounds=(objective.lower, objective.upper),
                           x_scale=np.asarray(objective.steps, dtype=float), method="trf",
                           ftol=STAGE_TOLERANCE, xtol=STAGE_TOLERANCE, gtol=STAGE_TOLERANCE,
                           max_nfev=iterations)


def _back_to_reach(problem: ResidualProblem) -> None:
    """The back-off batch from the current iterate when it is unreachable, as one iteration."""
    excess = problem.current_excess
    if excess > 0.0 and problem.used < problem.budget:
        before = float(problem.best.values[0])
        _back_off(problem, problem.current_x, excess, problem.best.x[0].copy())
        after = float(problem.best.values[0])
        problem.trace.add("back_off", problem.current_value, after, after - before, after < before,
                          problem.current_x, np.zeros_like(problem.current_x))


def _one_start(problem: ResidualProblem, settings: LeastSquaresSettings, reserve: int) -> str:
    """The stages, each followed by a back-off, from the current iterate; how it ended."""
    budget = problem.budget
    note = "converged"
    for weight in settings.reach_weights:
        problem.budget = budget - reserve
        try:
            _stage(problem, problem.current_x, weight)
        except _Stop:
            note = "budget spent"
        finally:
            problem.budget = budget
        if problem.stopped_by_callback:
            return "stopped by the callback"
        _back_to_reach(problem)
        if note != "converged":
            break
    return note


def _starts_message(notes) -> str:
    """How the starts ended, in words: ``'1 start, converged'``, ``'4 starts, all converged'``,
    ``'3 starts: 2 converged, 1 budget spent'``."""
    counts = {note: notes.count(note) for note in dict.fromkeys(notes)}
    starts = f"{len(notes)} start{'s' if len(notes) != 1 else ''}"
    if len(counts) == 1:
        (note, _), = counts.items()
        return f"{starts}, {note}" if len(notes) == 1 else f"{starts}, all {note}"
    return f"{starts}: " + ", ".join(f"{n} {note}" for note, n in counts.items())


def _result(problem, trace, x0, fun0, settings, seed, message, ended_normally) -> FitResult:
    rows = trace.rows
    phase, current, best, delta, accepted, xs, moves = (list(c) for c in zip(*rows)) if rows else \
        ([], [], [], [], [], [], [])
    n, dim = len(rows), x0.shape[0]
    frame = make_trace(phase, current, best, np.full(n, np.nan), delta, accepted,
                       np.full(n, -1), np.full(n, np.nan))
    best_value = float(problem.best.values[0])
    feasible = bool(problem.best.feasible[0])
    success = ended_normally and feasible and best_value < penalty_level(problem.objective)
    if not feasible:
        message += "; no reachable vector was evaluated"
    return FitResult(
        x=problem.best.x[0].copy(), fun=best_value, nit=n, nfev=problem.used, message=message,
        success=bool(success), trace=frame,
        x_history=np.array(xs, dtype=float).reshape(n, dim), x0=x0.copy(), fun0=fun0, n_local=0,
        settings=settings.report(seed), moves=np.array(moves, dtype=float).reshape(n, dim))


def fit_least_squares(objective, x0, *, seed=None, callback=None,
                      settings: LeastSquaresSettings | None = None, **options) -> FitResult:
    """Fit by nonlinear least squares: scipy's trust region on the residuals, batched Jacobians.

    Parameters
    ----------
    objective : WalkObjective
        The walk objective (or anything with its ``residuals(X, with_values=True)``,
        ``reach_weight``, ``reach_excess``, ``lower``, ``upper`` and ``steps``).
    x0 : array_like, shape (D,)
        Start, inside ``[objective.lower, objective.upper]``.
    seed : None, int or Generator
        Randomness of the restarts (:func:`walkfit._validation.as_rng`); the first start has none.
    callback : callable, optional
        ``callback(info)`` after every iteration, ``info`` an :class:`IterationInfo` (phase
        ``'least_squares'``; ``best_fun`` the best reachable so far); returning True stops.
    settings : LeastSquaresSettings, optional
        The budget ``max_nfev``, the reach weights, the finite-difference step and the restarts
        (default ``LeastSquaresSettings()``).
    **options
        Fields of :class:`LeastSquaresSettings` that replace those of ``settings``
        (``max_nfev=400``, ...); any other name is an :class:`~walkfit.errors.InputTypeError`.

    Returns
    -------
    FitResult
        ``x``, ``fun``: the best reachable vector evaluated; ``nfev`` every evaluation;
        ``trace``: one row per iteration (``phase`` ``'least_squares'`` or ``'back_off'``;
        ``current`` the trust region's current iterate, ``best`` the best reachable so far).

    Examples
    --------
    >>> from walkfit.fitting import WalkObjective
    >>> from walkfit.mocap import synthetic_reference
    >>> ref = synthetic_reference(seed=1)
    >>> f = WalkObjective(ref)
    >>> r = fit_least_squares(f, f.default_vector(), max_nfev=400, seed=0)
    >>> r.nfev == f.nfev <= 400, r.fun < 1e-6, bool(np.abs(r.x - ref.hidden_vector).max() < 1e-3)
    (True, True, True)
    """
    settings = with_options(settings, LeastSquaresSettings, options)
    x = check_in_box(objective, check_start(x0))
    if settings.max_nfev < x.size + 2:
        raise InputError(f"max_nfev = {settings.max_nfev} is too small for one step: a step takes "
                         f"{x.size + 2} evaluations (the start, {x.size} for the Jacobian, the "
                         "trial)")
    check_callable(callback, "callback", allow_none=True)
    rng = as_rng(seed)
    trace = _Trace()
    best = BestFeasible(x[None, :], np.array([np.inf]), np.array([False]))
    problem = ResidualProblem(objective, settings.max_nfev, settings.diff_step, callback, trace, best)
    R0, values0 = problem._evaluate(x[None, :])
    fun0 = float(values0[0])
    problem.start_at(x, R0[0], fun0)
    notes = _run_starts(problem, settings, rng)
    return _result(problem, trace, x, fun0, settings, seed, _starts_message(notes),
                   ended_normally=not problem.stopped_by_callback)


def _run_starts(problem: ResidualProblem, settings: LeastSquaresSettings, rng) -> list[str]:
    """The first start (already set on ``problem``), then restarts near the best vector while the
    budget lasts; how each start ended."""
    objective = problem.objective
    dim = problem.best.x.shape[1]
    lower, upper = np.asarray(objective.lower, float), np.asarray(objective.upper, float)
    reserve = min(BACK_OFF_CANDIDATES, max(settings.max_nfev - 1 - dim - 1, 0))
    notes = []
    while True:
        notes.append(_one_start(problem, settings, reserve))
        left = problem.budget - problem.used
        if problem.stopped_by_callback or not settings.restarts or left < MIN_RESTART_EVALUATIONS:
            return notes
        spread = settings.restart_spread * np.asarray(objective.steps, dtype=float)
        start = np.clip(problem.best.x[0] + rng.uniform(-1.0, 1.0, dim) * spread, lower, upper)
        try:
            R, values = problem._evaluate(start[None, :])
        except _Stop:
            return notes
        problem.start_at(start, R[0], values[0])
        problem.reach_gradient = None
