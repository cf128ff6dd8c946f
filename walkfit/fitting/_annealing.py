"""Simulated annealing (the paper's Fig. 3), one chain or several as one array computation.

The loop, for iterations ``t = 0 .. m-1`` with temperatures ``T_t`` from
:func:`walkfit.fitting.temperature_schedule` (``T_0 = T0``, ``T_{m-1} = 0``):

1. a random neighbour of the current vector (:mod:`walkfit.fitting._neighbours`; by default
   ``'mixed'``: half the time one dimension ``d`` chosen uniformly plus a step uniform in
   ``[-r_d, +r_d]``, Table 1's neighbour range, otherwise every dimension at once by a step
   uniform in ``[-a r_d, +a r_d]``, ``a = min(1, sqrt(3/D))``; ``'one-attribute'``: always the
   first kind),
   not clipped to the box (candidates outside it get the objective's penalty);
2. ``dE = f(candidate) - f(current)``; accept if ``dE < 0``, else with probability
   ``exp(-C dE / T_t)`` (so ``dE = 0`` is accepted while ``T > 0``); at ``T = 0`` (the last
   iteration) only downhill moves are accepted, and the run stops after it. Implemented as
   ``dE < -T ln(u) / C`` with ``u`` uniform in [0, 1) drawn for every iteration: the same event
   as ``u < exp(-C dE / T)``, without evaluating the exponential.

With ``local_search=True``, hill climbing (:func:`walkfit.fitting._hill_climbing.climb`) runs first
from ``x0`` and the budget of ``iterations`` covers both (Fig. 10): local search takes ``h``
iterations (at most ``local_search_max_iterations``, default half the budget) and SA the remaining
``m = iterations - h``, with its schedule stretched over those ``m``. The local search makes passes
over the attributes, at most ``max_steps_per_attribute`` (default 2) iterations per attribute and
pass, until a pass improves nothing (at most ``local_search_sweeps`` passes). The result's ``x``
and ``fun`` are the best feasible (reachable) vector evaluated
(:class:`walkfit.fitting._evaluation.BestFeasible`; the trace keeps the current one too).

:func:`anneal_chains` runs K independent chains in lock step: one objective call on a ``(K, 14)``
batch per iteration. Chain k draws all its random numbers from its own generator
``default_rng(seeds[k])`` in the same order as :func:`anneal` does, so chain k's result equals
``anneal(..., seed=seeds[k])`` exactly (given an objective whose rows do not depend on each other,
as :class:`~walkfit.fitting.WalkObjective`'s do not).

The search in named parts, as scipy's ``optimize/_dual_annealing.py`` splits its own:

* :class:`AnnealSettings`: the validated options of a run; :class:`ChainSettings`
  (:func:`chain_settings`) the settings of one chain, resolved against the objective;
* :class:`ChainDraws` (:func:`draw_chain`): the visiting distribution, one chain's temperatures,
  moves and acceptance uniforms drawn up front; :class:`LockstepPlan` lays the chains side by side;
* :class:`ChainStates`: the energy state, every chain's current vector and the record of each
  iteration, from which its best is read;
* :func:`lockstep_iteration`: one step of every running chain (evaluate, accept);
* :func:`local_search`: the hill climb inside the budget, which chains sharing a start can share;
* :func:`chain_result`: one chain's :class:`FitResult`.
"""
from __future__ import annotations

import dataclasses
import numbers
import warnings
from dataclasses import dataclass

import numpy as np

from walkfit._validation import (
    as_rng,
    check_array,
    check_bool,
    check_callable,
    check_instance,
    check_integer,
    check_option,
    check_positive,
    check_scalar,
    set_fields,
    with_options,
)
from walkfit.errors import InputError, InputTypeError, SearchWarning
from walkfit.fitting._evaluation import BestFeasible, check_start, evaluate, evaluate_reach, penalty_level
from walkfit.fitting._hill_climbing import ClimbRecord, ClimbSettings, climb
from walkfit.fitting._neighbours import DEFAULT_NEIGHBOUR, check_neighbour, draw_moves, resolve_steps
from walkfit.fitting._result import FitResult, IterationInfo, make_trace
from walkfit.fitting._schedules import SCHEDULES, temperature_schedule

#: The paper's start temperature T0.
DEFAULT_T0: float = 400.0
#: The paper's probability-suppress constant C.
DEFAULT_C: float = 2000.0
#: The paper's number of annealing iterations.
DEFAULT_ITERATIONS: int = 1000
#: The paper's cooling schedule (its fastest to converge).
DEFAULT_SCHEDULE: str = "power"
#: Largest budget of iterations of one chain. A run keeps every iteration (the trace's columns,
#: the current vector, the move, and the draws and records they are built from): about 0.7 KB
#: per iteration and chain (``benchmarks/bench_trace_memory.py``, docs/INPUTS.md), so 1,000,000
#: iterations stay near 0.85 GB and 10,000,000 would need about 7 GB, more than one user's share
#: of a classroom or CI machine.
MAX_ITERATIONS: int = 1_000_000
#: Cap on the local search's passes over the attributes (it stops after a pass that improves nothing).
DEFAULT_LOCAL_SEARCH_SWEEPS: int = 100
#: The local search's cap of iterations per attribute and pass. Small caps with repeated passes
#: interleave the attributes, which the reach limits (step length against the leg angles) need:
#: on the four CMU test clips the median 1000-iteration fit ends 0.2-2.8 % above the best known
#: with 2, 1.4-3.8 % with 20 (``python scripts/local_search_caps.py``, docs/FITTING.md).
DEFAULT_LOCAL_SEARCH_MAX_STEPS: int = 2
#: Iterations whose moves are gathered into one ``(block, K, D)`` array at a time. Each chain's
#: moves are drawn up front as its own ``(m, D)`` array; gathering one iteration's ``(K, D)`` row
#: from K arrays costs a Python loop over the chains, and gathering all ``m`` at once would hold
#: ``m K D`` floats (1.1 GB for 10,000 iterations of 1,000 chains). A block of 512 runs that loop
#: once per 512 iterations and holds at most 57 MB for 1,000 chains.
MOVE_BLOCK_ITERATIONS: int = 512


# --------------------------------------------------------------------------------------------
# The acceptance rule


def acceptance_thresholds(temperatures, uniforms, c: float) -> np.ndarray:
    """Accept a move iff ``dE < threshold``, ``threshold = -T ln(u) / C`` (0 where ``T = 0``).

    For ``T > 0`` the event ``dE < -T ln(u) / C`` is ``u < exp(-C dE / T)`` (always true for
    ``dE <= 0``, as ``-ln(u) >= 0``); at ``T = 0`` the threshold is 0: only downhill moves.

    Examples
    --------
    >>> acceptance_thresholds(np.array([400.0, 0.0]), np.array([np.exp(-1.0), 0.5]), 2000.0)
    array([0.2, 0. ])
    """
    with np.errstate(divide="ignore"):
        neg_log_u = -np.log(uniforms)
    hot = temperatures > 0.0
    with np.errstate(over="ignore"):   # T / c beyond the float range: every move is accepted
        return np.where(hot, neg_log_u * np.where(hot, temperatures, 1.0) / c, 0.0)


def acceptance_probability(delta_e, c, temperature) -> np.ndarray:
    """The probability that simulated annealing moves to a neighbour that is ``delta_e`` worse.

    The rule of :func:`anneal` (the paper's Fig. 3): ``p = 1`` when ``delta_e < 0`` (a better
    neighbour is always taken); while ``T > 0``, ``p = exp(-c * max(delta_e, 0) / T)`` (so an
    equal neighbour is taken too); and ``p = 0`` for ``delta_e >= 0`` once ``T <= 0`` (the search
    has frozen: only downhill moves).

    Parameters
    ----------
    delta_e : float or array_like
        Energy difference ``f(neighbour) - f(current)``.
    c : float
        The paper's "probability suppress" constant C, >= 0: larger C, fewer uphill moves.
    temperature : float or array_like
        Temperature(s) T; broadcast against ``delta_e``.

    Returns
    -------
    ndarray
        Probabilities in [0, 1], of the broadcast shape of ``delta_e`` and ``temperature``.

    Examples
    --------
    >>> acceptance_probability(0.01, 100.0, [1.0, 0.5, 0.0]).round(4)
    array([0.3679, 0.1353, 0.    ])
    >>> acceptance_probability([-1.0, 0.0], 100.0, 0.0).tolist()
    [1.0, 0.0]
    """
    c = check_scalar(c, "c", min_val=0)
    delta, temps = np.broadcast_arrays(np.asarray(delta_e, dtype=float),
                                       np.asarray(temperature, dtype=float))
    out = np.zeros(delta.shape)
    warm = temps > 0
    with np.errstate(over="ignore"):  # a tiny T overflows the exponent to -inf: exp gives 0
        out[warm] = np.exp(-c * np.maximum(delta[warm], 0.0) / temps[warm])
    out[delta < 0] = 1.0
    return out


# --------------------------------------------------------------------------------------------
# Settings


@dataclass(frozen=True)
class AnnealSettings:
    """The options of an annealing run (:func:`anneal`, :func:`anneal_chains`,
    :func:`anneal_schedules`), validated when made.

    Each search takes ``settings=AnnealSettings(...)`` and/or these fields as keyword options
    (``anneal(f, x0, t0=1.0)`` is ``anneal(f, x0, settings=AnnealSettings(t0=1.0))``).

    Parameters
    ----------
    schedule : {'linear', 'cos', 'power', 'tanh'}, default 'power'
        Cooling schedule (eq. 3-5, and walkfit's tanh).
    t0 : float, default 400
        Start temperature, > 0.
    c : float, default 2000
        Probability-suppress constant C, > 0 (see :func:`~walkfit.fitting.calibrate_c` for our
        units).
    iterations : int, default 1000
        Total budget of iterations per chain (local search included), in
        ``[1, MAX_ITERATIONS]`` (:data:`MAX_ITERATIONS`: the trace's memory).
    local_search : bool, default True
        Run hill climbing first, inside the budget.
    neighbour : {'mixed', 'one-attribute'}, default 'mixed'
        SA's random neighbour (:mod:`walkfit.fitting._neighbours`): one attribute moved within its
        neighbour range, or (``'mixed'``) that half the time and every attribute at once the other
        half. The trace's ``dimension`` is -1 for an all-attribute move.
    steps : array_like, shape (D,), optional
        Neighbour ranges; default the objective's (as :func:`~walkfit.fitting.hill_climb`).
    local_search_max_iterations : int, optional
        Cap on hill-climbing iterations, in ``[0, iterations - 1]``; default ``iterations // 2``.
    max_steps_per_attribute : int, default 2
        The local search's cap of iterations per attribute in one pass.
    local_search_sweeps : int, default DEFAULT_LOCAL_SEARCH_SWEEPS
        Hill climbing's passes over the attributes (it stops early after a pass that improves
        nothing, or at its iteration cap).

    Examples
    --------
    >>> AnnealSettings(t0=1, iterations=300).t0
    1.0
    >>> AnnealSettings(schedule="exp")
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: schedule = 'exp' is not one of ('linear', 'cos', 'power', 'tanh')
    """

    schedule: str = DEFAULT_SCHEDULE
    t0: float = DEFAULT_T0
    c: float = DEFAULT_C
    iterations: int = DEFAULT_ITERATIONS
    local_search: bool = True
    neighbour: str = DEFAULT_NEIGHBOUR
    steps: tuple | None = None
    local_search_max_iterations: int | None = None
    max_steps_per_attribute: int = DEFAULT_LOCAL_SEARCH_MAX_STEPS
    local_search_sweeps: int = DEFAULT_LOCAL_SEARCH_SWEEPS

    def __post_init__(self):
        iterations = check_integer(self.iterations, "iterations", min_val=1, max_val=MAX_ITERATIONS)
        cap = self.local_search_max_iterations
        set_fields(
            self, schedule=check_option(self.schedule, "schedule", SCHEDULES),
            t0=check_positive(self.t0, "t0"), c=check_positive(self.c, "c"), iterations=iterations,
            local_search=check_bool(self.local_search, "local_search"),
            neighbour=check_neighbour(self.neighbour),
            steps=None if self.steps is None else tuple(check_array(self.steps, "steps").tolist()),
            local_search_max_iterations=None if cap is None else check_integer(
                cap, "local_search_max_iterations", min_val=0, max_val=iterations - 1),
            max_steps_per_attribute=check_integer(self.max_steps_per_attribute,
                                                  "max_steps_per_attribute", min_val=1),
            local_search_sweeps=check_integer(self.local_search_sweeps, "local_search_sweeps",
                                              min_val=1))


@dataclass(frozen=True)
class ChainSettings:
    """The settings of one chain: :class:`AnnealSettings` resolved against the objective.

    Attributes
    ----------
    schedule : str
    t0, c : float
    iterations : int
        The whole budget, local search included.
    local_search : bool
    neighbour : str
    climb : ClimbSettings
        The neighbour ranges and the local search's caps (``max_iterations`` is
        ``local_search_max_iterations``).
    """

    schedule: str
    t0: float
    c: float
    iterations: int
    local_search: bool
    neighbour: str
    climb: ClimbSettings

    @property
    def steps(self) -> np.ndarray:
        """Neighbour ranges, shape (D,)."""
        return np.asarray(self.climb.steps, dtype=float)

    def report(self, seed) -> dict:
        """The settings as :attr:`FitResult.settings` records them (``seed``: an int or None)."""
        return {"method": "anneal", "schedule": self.schedule, "t0": self.t0, "c": self.c,
                "neighbour": self.neighbour, "iterations": self.iterations,
                "local_search": self.local_search,
                "local_search_max_iterations": self.climb.max_iterations,
                "max_steps_per_attribute": self.climb.max_steps_per_attribute,
                "local_search_sweeps": self.climb.sweeps, "steps": list(self.climb.steps),
                "seed": int(seed) if isinstance(seed, numbers.Integral) else None}


def chain_settings(options: AnnealSettings, dim: int, objective=None) -> ChainSettings:
    """A chain's settings for a D-dimensional search; the steps default to the objective's
    (:func:`walkfit.fitting._neighbours.resolve_steps`).

    Examples
    --------
    >>> chain_settings(AnnealSettings(steps=[0.1, 0.1]), 2).climb.max_iterations
    500
    """
    cap = options.local_search_max_iterations
    climb = ClimbSettings(
        steps=tuple(resolve_steps(options.steps, dim, objective).tolist()),
        max_steps_per_attribute=options.max_steps_per_attribute,
        max_iterations=options.iterations // 2 if cap is None else cap,
        sweeps=options.local_search_sweeps)
    return ChainSettings(schedule=options.schedule, t0=options.t0, c=options.c,
                         iterations=options.iterations, local_search=options.local_search,
                         neighbour=options.neighbour, climb=climb)


def check_chains(x0, seeds) -> tuple[np.ndarray, list]:
    """The chains' start vectors ``(K, D)`` and their seeds (one per chain), validated."""
    if (seeds is None or isinstance(seeds, (numbers.Integral, str, np.random.Generator,
                                            np.random.SeedSequence))
            or not hasattr(seeds, "__iter__")):
        raise InputTypeError(f"seeds must be a sequence with one seed per chain, got {seeds!r}")
    seeds = list(seeds)
    if not seeds:
        raise InputError("seeds must hold at least one seed (one per chain), got none")
    n_chains = len(seeds)
    starts = check_array(x0, "x0")
    if starts.ndim == 1:
        return np.repeat(check_start(starts)[None, :], n_chains, axis=0), seeds
    if starts.ndim == 2 and starts.shape[0] == n_chains and starts.shape[1] > 0:
        return starts, seeds
    raise InputError(f"x0 must have shape (D,) or ({n_chains}, D) for {n_chains} chains, "
                     f"got {starts.shape}")


# --------------------------------------------------------------------------------------------
# The visiting distribution: every chain's draws, up front


@dataclass(frozen=True, eq=False)
class ChainDraws:
    """One chain's simulated-annealing iterations, drawn before the first of them.

    Attributes
    ----------
    temperatures : ndarray, shape (m,)
        The schedule stretched over the chain's ``m`` SA iterations.
    dimensions : ndarray of int, shape (m,)
        The attribute each move changes, or -1 for a move of every attribute.
    moves : ndarray, shape (m, D)
        What each iteration adds to the current vector to make its candidate.
    uniforms : ndarray, shape (m,)
        The acceptance test's uniform of each iteration.
    """

    temperatures: np.ndarray
    dimensions: np.ndarray
    moves: np.ndarray
    uniforms: np.ndarray


def draw_chain(rng: np.random.Generator, n_iterations: int, settings: ChainSettings) -> ChainDraws:
    """The schedule and the random numbers of ``n_iterations`` SA iterations of one chain.

    Examples
    --------
    >>> s = chain_settings(AnnealSettings(schedule="linear", t0=1.0, c=5.0, iterations=4,
    ...                                   local_search=False, steps=[0.1, 0.1]), 2)
    >>> draws = draw_chain(np.random.default_rng(0), 4, s)
    >>> draws.temperatures.tolist(), draws.moves.shape
    ([1.0, 0.6666666666666667, 0.33333333333333337, 0.0], (4, 2))
    """
    if n_iterations == 0:
        dim = len(settings.climb.steps)
        return ChainDraws(np.zeros(0), np.zeros(0, dtype=np.int64), np.zeros((0, dim)), np.zeros(0))
    temperatures = temperature_schedule(settings.schedule, settings.t0, n_iterations)
    dimensions, moves, uniforms = draw_moves(rng, n_iterations, settings.steps, settings.neighbour)
    return ChainDraws(temperatures, dimensions, moves, uniforms)


@dataclass(frozen=True, eq=False)
class LockstepPlan:
    """Every chain's draws side by side, time-major ``(n_iterations, K)``: one row per iteration.

    Attributes
    ----------
    chains : list of ChainDraws
    lengths : ndarray of int, shape (K,)
        SA iterations of each chain.
    temperatures : ndarray, shape (n_iterations, K)
    dimensions : ndarray of int, shape (n_iterations, K)
    thresholds : ndarray, shape (n_iterations, K)
        :func:`acceptance_thresholds`; ``-inf`` past a chain's end (never accepted).
    """

    chains: list
    lengths: np.ndarray
    temperatures: np.ndarray
    dimensions: np.ndarray
    thresholds: np.ndarray

    @classmethod
    def from_draws(cls, chains: list, c: float) -> LockstepPlan:
        lengths = np.array([len(draws.temperatures) for draws in chains], dtype=np.int64)
        shape = (int(lengths.max()), len(chains))
        temperatures, dimensions = np.zeros(shape), np.zeros(shape, dtype=np.int64)
        thresholds = np.full(shape, -np.inf)
        for k, draws in enumerate(chains):
            m = lengths[k]
            temperatures[:m, k] = draws.temperatures
            dimensions[:m, k] = draws.dimensions
            thresholds[:m, k] = acceptance_thresholds(draws.temperatures, draws.uniforms, c)
        return cls(chains, lengths, temperatures, dimensions, thresholds)

    @property
    def n_iterations(self) -> int:
        """Iterations of the longest chain."""
        return self.thresholds.shape[0]

    def move_block(self, start: int) -> np.ndarray:
        """The moves of iterations ``start ..`` (at most :data:`MOVE_BLOCK_ITERATIONS`), (n, K, D)."""
        stop = min(start + MOVE_BLOCK_ITERATIONS, self.n_iterations)
        block = np.zeros((stop - start, len(self.chains), self.chains[0].moves.shape[1]))
        for k, draws in enumerate(self.chains):
            piece = draws.moves[start:stop]
            block[:piece.shape[0], k] = piece
        return block


# --------------------------------------------------------------------------------------------
# The energy state and one step


class ChainStates:
    """Every chain's current vector and value, and the record of every SA iteration.

    Parameters
    ----------
    x : ndarray, shape (K, D)
        Where the chains start annealing.
    values : ndarray, shape (K,)
        Their objective values.
    n_iterations : int
        Rows of the records.
    best : BestFeasible
        Each chain's best feasible vector before annealing (its start, or its local search's).

    Attributes
    ----------
    x, values
        Current vector and value per chain.
    current_record, delta_record : ndarray, shape (n_iterations, K)
        Value after each iteration; candidate minus current of each iteration.
    accepted_record : ndarray of bool, shape (n_iterations, K)
    x_record : ndarray, shape (n_iterations, K, D)
        Current vector after each iteration.
    best : BestFeasible
        Every chain's best feasible candidate so far (candidates, not only accepted ones).
    best_record : ndarray, shape (n_iterations, K)
        The best value after each iteration.
    """

    def __init__(self, x: np.ndarray, values: np.ndarray, n_iterations: int, best: BestFeasible):
        self.x, self.values = x.copy(), values.copy()
        self.best_so_far = best
        n_chains, dim = x.shape
        self.best_record = np.full((n_iterations, n_chains), np.nan)
        self.current_record = np.full((n_iterations, n_chains), np.nan)
        self.delta_record = np.full((n_iterations, n_chains), np.nan)
        self.accepted_record = np.zeros((n_iterations, n_chains), dtype=bool)
        self.x_record = np.zeros((n_iterations, n_chains, dim))

    def accept(self, t: int, candidates, candidate_values, thresholds, running,
               feasible) -> np.ndarray:
        """Iteration ``t``'s acceptance test (``dE < threshold``), the moves made and recorded.

        ``running`` (bool, (K,)) leaves the other chains where they are; None: all run.
        ``feasible`` (bool, (K,)): which candidates are feasible, for the best.
        """
        delta = np.subtract(candidate_values, self.values, out=self.delta_record[t])
        accepted = np.less(delta, thresholds, out=self.accepted_record[t])
        if running is not None:
            accepted &= running
        np.copyto(self.x, candidates, where=accepted[:, None])
        np.copyto(self.values, candidate_values, where=accepted)
        self.current_record[t] = self.values
        self.x_record[t] = self.x
        self.best_so_far.update(candidates, candidate_values, feasible, where=running)
        self.best_record[t] = self.best_so_far.values
        return accepted

    def best(self, k: int) -> tuple[np.ndarray, float, bool]:
        """Chain ``k``'s best feasible vector evaluated, its value and whether it is feasible.

        The first candidate with the lowest value: the best changes only on a strict
        improvement; an infeasible one only while no feasible one has been evaluated.
        """
        best = self.best_so_far
        return best.x[k].copy(), float(best.values[k]), bool(best.feasible[k])


def lockstep_iteration(objective, states: ChainStates, t: int, moves: np.ndarray,
                       thresholds: np.ndarray, running=None) -> np.ndarray:
    """One SA iteration of every running chain: candidates, one batched evaluation, acceptance.

    Parameters
    ----------
    objective : callable
        ``(B, D) -> (B,)``.
    states : ChainStates
    t : int
        The iteration.
    moves : ndarray, shape (K, D)
    thresholds : ndarray, shape (K,)
    running : ndarray of bool, shape (K,), or None
        The chains that still run (None: all); only their candidates are evaluated.

    Returns
    -------
    ndarray of bool, shape (K,)
        Which chains moved.
    """
    candidates = states.x + moves  # a fresh array: the objective may keep it
    if running is None:
        values, feasible = evaluate_reach(objective, candidates)
    else:
        values, feasible = states.values.copy(), np.zeros(len(candidates), dtype=bool)
        values[running], feasible[running] = evaluate_reach(objective, candidates[running])
    return states.accept(t, candidates, values, thresholds, running, feasible)


class _Reporter:
    """Tells the callback about every running chain after each iteration (with its best so far)."""

    def __init__(self, callback, states: ChainStates, plan: LockstepPlan, n_local: np.ndarray):
        self.callback, self.states, self.plan, self.n_local = callback, states, plan, n_local

    def report(self, t: int, running: np.ndarray) -> list:
        """The chains the callback stops after iteration ``t``."""
        states, plan = self.states, self.plan
        best = states.best_so_far
        stopping = []
        for k in np.flatnonzero(running):
            info = IterationInfo(
                iteration=int(self.n_local[k] + t), phase="sa", chain=int(k),
                x=states.x[k].copy(), fun=float(states.values[k]), best_x=best.x[k].copy(),
                best_fun=float(best.values[k]), temperature=float(plan.temperatures[t, k]),
                delta=float(states.delta_record[t, k]),
                accepted=bool(states.accepted_record[t, k]), dimension=int(plan.dimensions[t, k]))
            if self.callback(info):
                stopping.append(int(k))
        return stopping


def run_lockstep(objective, states: ChainStates, plan: LockstepPlan, callback,
                 n_local: np.ndarray) -> tuple[np.ndarray, dict]:
    """Every chain's SA iterations in lock step; the iterations each ran and why any stopped early.

    Returns
    -------
    done : ndarray of int, shape (K,)
        SA iterations each chain ran.
    stopped : dict of int to str
        The chains the callback stopped, with the message saying when.
    """
    done = plan.lengths.copy()
    stopped = {}
    ends = {}  # iteration -> the chains whose last iteration it is
    for k, m in enumerate(plan.lengths):
        if m > 0:
            ends.setdefault(int(m) - 1, []).append(k)
    running = plan.lengths > 0
    n_running = int(running.sum())
    all_running = n_running == len(running)
    reporter = None if callback is None else _Reporter(callback, states, plan, n_local)
    for t in range(plan.n_iterations):
        if n_running == 0:
            break
        if t % MOVE_BLOCK_ITERATIONS == 0:
            block = plan.move_block(t)
        lockstep_iteration(objective, states, t, block[t % MOVE_BLOCK_ITERATIONS],
                           plan.thresholds[t], None if all_running else running)
        ending = ends.get(t, [])
        if reporter is not None:
            for k in reporter.report(t, running):
                done[k] = t + 1
                stopped[k] = f"stopped by the callback at iteration {n_local[k] + t}"
                ending = [*ending, k]
        if ending:
            running = running.copy()
            running[ending] = False
            n_running = int(running.sum())
            all_running = False
    return done, stopped


# --------------------------------------------------------------------------------------------
# The local search


def local_search(objective, x0, *, settings: AnnealSettings | None = None,
                 **options) -> ClimbRecord:
    """The local search :func:`anneal` runs from ``x0`` within a budget of ``iterations``.

    It has no randomness, so chains that start at the same ``x0`` climb identically: pass its
    result to :func:`anneal_chains` (``local_search_result=``) to climb once for all of them.
    ``settings`` and ``options`` as :func:`anneal` (only ``iterations``, ``steps`` and the local
    search's caps matter here).

    Returns
    -------
    ClimbRecord
        With ``nit`` iterations and ``nfev`` evaluations (the start's not counted).

    Examples
    --------
    >>> f = lambda X: np.sum((X - 1.0) ** 2, axis=1)
    >>> record = local_search(f, [0.0, 0.0], iterations=100, steps=[0.5, 0.5])
    >>> record.x, record.nit, record.nfev
    (array([1., 1.]), 6, 12)
    """
    options = with_options(settings, AnnealSettings, options)
    x = check_start(x0)
    climb_settings = chain_settings(options, x.shape[0], objective).climb
    fx = float(evaluate(objective, x[None, :])[0])
    return climb(objective, x, fx, climb_settings)


def _check_shared_climb(record, starts: np.ndarray, settings: ChainSettings, callback) -> ClimbRecord:
    """A precomputed local search, if it is the one these chains would run."""
    check_instance(record, "local_search_result", ClimbRecord, "a ClimbRecord from local_search()")
    if not settings.local_search:
        raise InputError("local_search_result needs local_search=True")
    if callback is not None:
        raise InputError("local_search_result cannot be combined with a callback: its iterations "
                         "ran before this call and cannot be reported")
    if not np.array_equal(starts, np.broadcast_to(record.x0, starts.shape)):
        raise InputError("local_search_result was computed from another start than x0")
    if record.settings != settings.climb:
        raise InputError(f"local_search_result was computed with other settings "
                         f"({record.settings}) than this run's ({settings.climb})")
    return record


def _start_and_climb(objective, starts: np.ndarray, settings: ChainSettings, callback,
                     shared) -> list:
    """Each chain's local search (an empty record without one), from its start evaluated alone."""
    if shared is not None:
        return [_check_shared_climb(shared, starts, settings, callback)] * len(starts)
    climbs = []
    for k, start in enumerate(starts):
        # one evaluation per chain, as its own B=1 batch (as a single run does)
        values, feasible = evaluate_reach(objective, start[None, :])
        value, feasible = float(values[0]), bool(feasible[0])
        if settings.local_search and settings.climb.max_iterations > 0:
            climbs.append(climb(objective, start, value, settings.climb, callback, k, feasible))
        else:
            climbs.append(ClimbRecord.empty(start, value, settings.climb, feasible))
    return climbs


# --------------------------------------------------------------------------------------------
# Results


def _local_columns(record: ClimbRecord) -> dict:
    """The trace columns of a local search (its record's current and best reachable values)."""
    h = record.nit
    return {"current": record.current, "best": record.best, "temperature": np.full(h, np.nan),
            "delta": record.delta, "accepted": record.accepted, "dimension": record.dimension,
            "uniform": np.full(h, np.nan), "moves": record.moves, "x_history": record.x_history}


def _sa_columns(k: int, states: ChainStates, draws: ChainDraws, n_sa: int):
    """The trace columns of chain ``k``'s first ``n_sa`` SA iterations."""
    current = states.current_record[:n_sa, k]
    return {"current": current, "best": states.best_record[:n_sa, k],
            "temperature": draws.temperatures[:n_sa],
            "delta": states.delta_record[:n_sa, k], "accepted": states.accepted_record[:n_sa, k],
            "dimension": draws.dimensions[:n_sa], "uniform": draws.uniforms[:n_sa],
            "moves": draws.moves[:n_sa], "x_history": states.x_record[:n_sa, k]}


def chain_result(record: ClimbRecord, sa_columns: dict, *, best_x: np.ndarray, best_value: float,
                 message: str, settings: ChainSettings, seed, penalty: float,
                 feasible: bool = True) -> FitResult:
    """One chain's :class:`FitResult`: its local search (``record``), then its SA iterations."""
    h, m = record.nit, len(sa_columns["current"])
    local_columns = _local_columns(record)
    columns = {name: np.concatenate([local_columns[name], sa_columns[name]])
               for name in local_columns}
    trace = make_trace(["local"] * h + ["sa"] * m, columns["current"], columns["best"],
                       columns["temperature"], columns["delta"], columns["accepted"],
                       columns["dimension"], columns["uniform"])
    return FitResult(
        x=np.array(best_x, dtype=float), fun=float(best_value), nit=h + m,
        nfev=1 + record.nfev + m, message=message, success=bool(feasible and best_value < penalty),
        trace=trace, x_history=columns["x_history"], x0=record.x0.copy(), fun0=record.fun0,
        n_local=h, settings=settings.report(seed), moves=columns["moves"])


# --------------------------------------------------------------------------------------------
# The searches


#: :func:`warn_if_every_move_accepted` warns when a chain accepted more than this fraction of
#: its uphill moves. t0 = 400, C = 2000 accept 28-64 % by schedule, t0 = 1e308 97.6-100 %
#: (1000 iterations on the synthetic walk, seed 0: docs/INPUTS.md).
BLIND_FRACTION: float = 0.95
#: ... and when it made at least this many uphill moves (fewer tell nothing).
BLIND_MIN_UPHILL: int = 20


def uphill_acceptance(states: ChainStates, done: np.ndarray) -> np.ndarray:
    """The fraction of each chain's uphill SA moves (``dE > 0``) it accepted; NaN for a chain
    with fewer than :data:`BLIND_MIN_UPHILL` of them."""
    out = np.full(len(done), np.nan)
    for k, n in enumerate(done):
        uphill = states.delta_record[:n, k] > 0
        if uphill.sum() >= BLIND_MIN_UPHILL:
            out[k] = states.accepted_record[:n, k][uphill].mean()
    return out


def warn_if_every_move_accepted(states: ChainStates, done: np.ndarray,
                                settings: ChainSettings) -> bool:
    """Warn (:class:`~walkfit.errors.SearchWarning`) when ``t0`` and ``c`` accepted every move.

    When every chain accepted more than :data:`BLIND_FRACTION` of its uphill moves
    (:func:`uphill_acceptance`), annealing was a random walk: t0 far too large for c, or c far
    too small; the result is the best vector the walk happened to pass.

    Returns
    -------
    bool
        Whether it warned.
    """
    fractions = uphill_acceptance(states, done)
    if np.all(np.isnan(fractions)) or np.nanmin(fractions) <= BLIND_FRACTION:
        return False
    warnings.warn(SearchWarning(
        f"t0 = {settings.t0:g} with c = {settings.c:g}: the annealing accepted "
        f"{100 * np.nanmin(fractions):.1f} % of its uphill moves (more than "
        f"{100 * BLIND_FRACTION:g} %): it accepted almost every move and searched at random "
        f"(defaults: t0 = {DEFAULT_T0:g}, c = {DEFAULT_C:g})"),
        stacklevel=3)
    return True


def anneal_chains(objective, x0, *, seeds, callback=None,
                  local_search_result: ClimbRecord | None = None,
                  settings: AnnealSettings | None = None, **options) -> list[FitResult]:
    """Run K independent simulated-annealing chains as one batched computation.

    Parameters
    ----------
    objective : callable
        Maps ``(B, D)`` to ``(B,)`` (e.g. :class:`~walkfit.fitting.WalkObjective`; D = 14).
    x0 : array_like, shape (D,) or (K, D)
        Start vector shared by all chains, or one per chain.
    seeds : sequence of length K
        One seed per chain (int, ``numpy.random.Generator`` or None), each normalised with
        :func:`walkfit._validation.as_rng` (``numpy.random.default_rng``).
    callback : callable, optional
        ``callback(info)`` after every iteration of every chain, ``info`` an
        :class:`IterationInfo` (``info.chain`` says which); returning True stops that chain.
    local_search_result : ClimbRecord, optional
        The local search of these chains, run before by :func:`local_search` from the same
        ``x0`` with the same settings: every chain starts annealing where it ended instead of
        climbing itself. The results are those of chains that climbed (their ``nfev`` counts the
        climb's evaluations, ``fun0`` is the climb's start value), while the objective evaluates
        the climb once. Needs ``local_search=True`` and no ``callback``.
    settings : AnnealSettings, optional
        The schedule, ``t0``, ``c``, the budget of ``iterations``, the local search and the
        neighbour (default ``AnnealSettings()``: the paper's).
    **options
        Fields of :class:`AnnealSettings` that replace those of ``settings`` (``t0=1.0``, ...);
        any other name is an :class:`~walkfit.errors.InputTypeError`.

    Returns
    -------
    list of FitResult
        One per chain, in the order of ``seeds``.

    Examples
    --------
    >>> f = lambda X: np.sum(X ** 2, axis=1)
    >>> rs = anneal_chains(f, [1.0, -1.0], seeds=[1, 2], t0=1.0, c=10.0, iterations=300,
    ...                    steps=[0.2, 0.2])
    >>> [r.nit for r in rs], all(r.fun < 0.01 for r in rs)
    ([300, 300], True)
    """
    options = with_options(settings, AnnealSettings, options)
    starts, seeds = check_chains(x0, seeds)
    chain = chain_settings(options, starts.shape[1], objective)
    check_callable(callback, "callback", allow_none=True)
    climbs = _start_and_climb(objective, starts, chain, callback, local_search_result)
    return _run_chains(objective, climbs, seeds, [chain] * len(seeds), callback)


def _run_chains(objective, climbs: list, seeds: list, settings: list, callback) -> list[FitResult]:
    """Chains in lock step after their local searches ``climbs``, chain k with ``settings[k]``
    (the settings differ at most in the schedule: one C serves them all)."""
    rngs = [as_rng(seed, f"seeds[{k}]") for k, seed in enumerate(seeds)]
    n_local = np.array([record.nit for record in climbs], dtype=np.int64)
    lengths = [0 if record.stopped else s.iterations - record.nit for record, s in zip(climbs, settings)]
    plan = LockstepPlan.from_draws(
        [draw_chain(rng, m, s) for rng, m, s in zip(rngs, lengths, settings)], settings[0].c)
    best = BestFeasible(np.array([record.best_x for record in climbs]),
                        np.array([record.best_fun for record in climbs]),
                        np.array([record.best_feasible for record in climbs]))
    states = ChainStates(np.array([record.x for record in climbs]),
                         np.array([record.fun for record in climbs]), plan.n_iterations, best)
    done, stopped = run_lockstep(objective, states, plan, callback, n_local)
    warn_if_every_move_accepted(states, done, settings[0])   # one t0 and C serve every chain

    results = []
    for k, record in enumerate(climbs):
        n_sa = int(done[k])
        if record.stopped:
            message = record.message
        else:
            message = stopped.get(k, f"completed {record.nit + n_sa} iterations ({record.nit} local "
                                     f"search, {n_sa} simulated annealing); the temperature "
                                     "reached 0")
        best_x, best_value, feasible = states.best(k)
        results.append(chain_result(
            record, _sa_columns(k, states, plan.chains[k], n_sa),
            best_x=best_x, best_value=best_value, message=message, settings=settings[k],
            seed=seeds[k], penalty=penalty_level(objective), feasible=feasible))
    return results


def anneal_schedules(objective, x0, *, schedules=SCHEDULES, seed=None, callback=None,
                     settings: AnnealSettings | None = None, **options) -> dict[str, FitResult]:
    """One annealing run per cooling schedule, from the same start with the same seed, as batched chains.

    The paper's Table 2 for one seed: every schedule's chain draws its moves and uniforms from
    ``default_rng(seed)`` (so the runs differ only in their temperatures), starts from the same
    ``x0`` and, with ``local_search``, after the same hill climb (it has no randomness). The chains
    run in lock step as in :func:`anneal_chains`: one objective call per iteration for all of
    them. The run of schedule ``s`` equals ``anneal(..., schedule=s, seed=seed)``.

    Parameters
    ----------
    objective, x0
        As :func:`anneal_chains` (``x0`` of shape (D,)).
    schedules : sequence of str, default all four
        Distinct names of :data:`walkfit.fitting.SCHEDULES`.
    seed : int, Generator or None
        The one seed of every chain (a Generator is used as its state is, once per chain: pass an
        int for chains that share their draws).
    callback : callable, optional
        As :func:`anneal_chains`; ``info.chain`` is the schedule's position in ``schedules``
        (the hill climb, run once for all of them, reports as chain 0).
    settings : AnnealSettings, optional
        As :func:`anneal_chains`; its ``schedule`` gives way to each of ``schedules``.
    **options
        Fields of :class:`AnnealSettings` other than ``schedule``, as :func:`anneal_chains`.

    Returns
    -------
    dict of str to FitResult
        Schedule name -> its run, in the order of ``schedules``.

    Examples
    --------
    >>> f = lambda X: np.sum(X ** 2, axis=1)
    >>> runs = anneal_schedules(f, [1.0, -1.0], seed=3, t0=1.0, c=10.0, iterations=200, steps=[0.2, 0.2])
    >>> list(runs), all(r.fun < 0.05 for r in runs.values())
    (['linear', 'cos', 'power', 'tanh'], True)
    """
    if "schedule" in options:
        raise InputTypeError("anneal_schedules takes schedules=[...], not schedule=")
    options = with_options(settings, AnnealSettings, options)
    names = [check_option(name, "schedules", SCHEDULES) for name in schedules]
    if not names or len(set(names)) != len(names):
        raise InputError(f"schedules must name distinct cooling schedules, got {list(schedules)!r}")
    starts, seeds = check_chains(x0, [seed] * len(names))
    chain = chain_settings(options, starts.shape[1], objective)
    chains = [dataclasses.replace(chain, schedule=name) for name in names]
    check_callable(callback, "callback", allow_none=True)
    climbs = _start_and_climb(objective, starts[:1], chains[0], callback, None) * len(names)
    return dict(zip(names, _run_chains(objective, climbs, seeds, chains, callback)))


def anneal(objective, x0, *, seed=None, callback=None, settings: AnnealSettings | None = None,
           **options) -> FitResult:
    """Simulated annealing (Fig. 3), optionally after hill climbing, within ``iterations``.

    A random neighbour (default ``neighbour='mixed'``) is, half the time, one dimension chosen
    uniformly, moved by a step uniform in ``[-r_d, +r_d]`` (Table 1's neighbour range ``r_d``),
    and otherwise every dimension moved by a step uniform in ``[-a r_d, +a r_d]``,
    ``a = min(1, sqrt(3/D))``
    (``neighbour='one-attribute'``: always the first kind); not clipped: out-of-box candidates get
    the objective's penalty. Accept if ``dE < 0``, else with probability ``exp(-C dE / T)``; the
    last iteration has ``T = 0`` and accepts only downhill moves. See the module docstring for
    the budget with local search, :class:`AnnealSettings` for the options (``settings`` and/or
    its fields as keywords) and :func:`anneal_chains` for the rest (``seed`` here is one seed:
    int, Generator or None). This is ``anneal_chains(..., seeds=[seed])[0]``.

    Returns
    -------
    FitResult
        ``x``, ``fun``: best seen; ``trace``: per iteration (with each iteration's acceptance
        uniform); ``x_history``: current vectors; ``moves``: each iteration's move.

    Examples
    --------
    >>> f = lambda X: np.sum((X - 0.5) ** 2, axis=1)
    >>> r = anneal(f, [0.0], t0=1.0, c=10.0, iterations=200, steps=[0.1], seed=0)
    >>> r.nit, r.nfev == 1 + 2 * r.n_local + (r.nit - r.n_local), round(float(r.x[0]), 1)
    (200, True, 0.5)
    """
    return anneal_chains(objective, x0, seeds=[seed], callback=callback, settings=settings,
                         **options)[0]
