"""Simulated annealing (the paper's Fig. 3), one chain or several as one array computation.

The loop, for iterations ``t = 0 .. m-1`` with temperatures ``T_t`` from
:func:`walkfit.fitting.temperature_schedule` (``T_0 = T0``, ``T_{m-1} = 0``):

1. a random neighbour of the current vector (:mod:`walkfit.fitting.neighbours`; by default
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

With ``local_search=True``, hill climbing (:func:`walkfit.fitting.hill_climb`'s loop) runs first
from ``x0`` and the budget of ``iterations`` covers both (Fig. 10): local search takes ``h``
iterations (at most ``local_search_max_iterations``, default half the budget) and SA the remaining
``m = iterations - h``, with its schedule stretched over those ``m``. The local search makes passes
over the attributes, at most ``max_steps_per_attribute`` (default 2) iterations per attribute and
pass, until a pass improves nothing (at most ``local_search_sweeps`` passes). The result's ``x`` and ``fun`` are the best
vector seen (the trace keeps the current one too).

:func:`anneal_chains` runs K independent chains in lock step: one objective call on a ``(K, 14)``
batch per iteration. Chain k draws all its random numbers from its own generator
``default_rng(seeds[k])`` in the same order as :func:`anneal` does, so chain k's result equals
``anneal(..., seed=seeds[k])`` exactly (given an objective whose rows do not depend on each other,
as :class:`WalkObjective`'s do not).
"""
from __future__ import annotations

import numpy as np

from walkfit.fitting.hill_climbing import check_count, check_start, climb, evaluate
from walkfit.fitting.neighbours import (DEFAULT_NEIGHBOUR, check_neighbour, draw_moves,
                                        resolve_steps)
from walkfit.fitting.result import FitResult, IterationInfo, make_trace
from walkfit.fitting.schedules import SCHEDULES, temperature_schedule

#: The paper's defaults.
DEFAULT_T0: float = 400.0
DEFAULT_C: float = 2000.0
DEFAULT_ITERATIONS: int = 1000
DEFAULT_SCHEDULE: str = "power"
#: Cap on the local search's passes over the attributes (it stops after a pass that improves nothing).
DEFAULT_LOCAL_SEARCH_SWEEPS: int = 100
#: The local search's cap of iterations per attribute and pass. Small caps with repeated passes
#: interleave the attributes, which the reach limits (step length against the leg angles) need:
#: on the four CMU test clips the median 1000-iteration fit ends 0.2-3.4 % above the best known
#: with 2, 2-9 % with 20 (docs/FITTING.md).
DEFAULT_LOCAL_SEARCH_MAX_STEPS: int = 2


def _check_positive(name, value):
    if isinstance(value, bool) or not np.isscalar(value) or not np.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


def anneal_chains(objective, x0, *, seeds, schedule: str = DEFAULT_SCHEDULE,
                  t0: float = DEFAULT_T0, c: float = DEFAULT_C,
                  iterations: int = DEFAULT_ITERATIONS, local_search: bool = True,
                  steps=None, local_search_max_iterations: int | None = None,
                  max_steps_per_attribute: int = DEFAULT_LOCAL_SEARCH_MAX_STEPS,
                  local_search_sweeps: int = DEFAULT_LOCAL_SEARCH_SWEEPS,
                  neighbour: str = DEFAULT_NEIGHBOUR, callback=None) -> list[FitResult]:
    """Run K independent simulated-annealing chains as one batched computation.

    Parameters
    ----------
    objective : callable
        Maps ``(B, D)`` to ``(B,)`` (e.g. :class:`WalkObjective`; D = 14).
    x0 : array_like, shape (D,) or (K, D)
        Start vector shared by all chains, or one per chain.
    seeds : sequence of length K
        One seed per chain (int, ``numpy.random.Generator`` or None), each normalised with
        ``numpy.random.default_rng``.
    schedule : {'linear', 'cos', 'power', 'tanh'}, default 'power'
        Cooling schedule (eq. 3-5, and walkfit's tanh).
    t0 : float, default 400
        Start temperature, > 0.
    c : float, default 2000
        Probability-suppress constant C, > 0 (see :func:`calibrate_c` for our units).
    iterations : int, default 1000
        Total budget of iterations per chain (local search included), >= 1.
    local_search : bool, default True
        Run hill climbing first, inside the budget.
    steps : array_like, shape (D,), optional
        Neighbour ranges; default Table 1's.
    local_search_max_iterations : int, optional
        Cap on hill-climbing iterations, in ``[0, iterations - 1]``; default ``iterations // 2``.
    max_steps_per_attribute : int, default 2
        The local search's cap of iterations per attribute in one pass.
    local_search_sweeps : int, default DEFAULT_LOCAL_SEARCH_SWEEPS
        Hill climbing's passes over the attributes (it stops early after a pass that improves
        nothing, or at its iteration cap).
    neighbour : {'mixed', 'one-attribute'}, default 'mixed'
        SA's random neighbour (:mod:`walkfit.fitting.neighbours`): one attribute moved within its
        neighbour range, or (``'mixed'``) that half the time and every attribute at once the other
        half. The trace's ``dimension`` is -1 for an all-attribute move.
    callback : callable, optional
        ``callback(info)`` after every iteration of every chain, ``info`` an
        :class:`IterationInfo` (``info.chain`` says which); returning True stops that chain.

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
    if schedule not in SCHEDULES:
        raise ValueError(f"schedule must be one of {SCHEDULES}, got {schedule!r}")
    t0 = _check_positive("t0", t0)
    c = _check_positive("c", c)
    iterations = check_count("iterations", iterations, 1)
    max_steps = check_count("max_steps_per_attribute", max_steps_per_attribute, 1)
    sweeps = check_count("local_search_sweeps", local_search_sweeps, 1)
    if local_search_max_iterations is None:
        hc_cap = iterations // 2
    else:
        hc_cap = check_count("local_search_max_iterations", local_search_max_iterations, 0)
        if hc_cap > iterations - 1:
            raise ValueError(f"local_search_max_iterations must be in [0, {iterations - 1}] "
                             f"(iterations - 1), got {hc_cap}")
    if not isinstance(local_search, (bool, np.bool_)):
        raise ValueError(f"local_search must be True or False, got {local_search!r}")
    neighbour = check_neighbour(neighbour)
    if callback is not None and not callable(callback):
        raise ValueError(f"callback must be callable or None, got {callback!r}")
    if isinstance(seeds, (int, np.integer, np.random.Generator)) or seeds is None:
        raise ValueError(f"seeds must be a sequence with one seed per chain, got {seeds!r}")
    seeds = list(seeds)
    n_chains = len(seeds)
    if n_chains == 0:
        raise ValueError("seeds must hold at least one seed (one per chain), got none")
    x0 = np.array(x0, dtype=float)
    if x0.ndim == 1:
        starts = np.repeat(check_start(x0)[None, :], n_chains, axis=0)
    elif x0.ndim == 2 and x0.shape[0] == n_chains and x0.shape[1] > 0:
        starts = np.array([check_start(row) for row in x0])
    else:
        raise ValueError(f"x0 must have shape (D,) or ({n_chains}, D) for {n_chains} chains, "
                         f"got {x0.shape}")
    dim = starts.shape[1]
    steps = resolve_steps(steps, dim)
    rngs = [np.random.default_rng(s) for s in seeds]

    # Start values: one evaluation per chain, each as its own B=1 batch (as a single run does).
    f0 = np.array([evaluate(objective, starts[k:k + 1])[0] for k in range(n_chains)])
    cur_x = starts.copy()
    cur_f = f0.copy()
    nfev = np.ones(n_chains, dtype=np.int64)
    stopped = np.zeros(n_chains, dtype=bool)
    reasons = [""] * n_chains

    # Local search, chain by chain (deterministic: chains sharing x0 climb identically).
    local = [None] * n_chains
    n_local = np.zeros(n_chains, dtype=np.int64)
    if local_search and hc_cap > 0:
        for k in range(n_chains):
            rec = climb(objective, cur_x[k], cur_f[k], steps, max_steps, hc_cap, sweeps,
                        callback, k)
            local[k] = rec
            n_local[k] = len(rec["current"])
            cur_x[k] = rec["x"]
            cur_f[k] = rec["fun"]
            nfev[k] += rec["nfev"]
            stopped[k] = rec["stopped"]
            if rec["stopped"]:
                reasons[k] = rec["reason"]
    sa_start_x = cur_x.copy()
    sa_start_f = cur_f.copy()

    # SA: schedules and random moves per chain, drawn up front from the chain's own generator.
    # Arrays are time-major, (m_max, K), so that one iteration reads and writes whole rows.
    n_sa = np.where(stopped, 0, iterations - n_local)
    m_max = int(n_sa.max())
    temps = np.zeros((m_max, n_chains))
    dims = np.zeros((m_max, n_chains), dtype=np.int64)
    chain_moves = [None] * n_chains  # (m_k, D) moves of chain k
    # Acceptance threshold: accept iff dE < thr, thr = -ln(u) T / C >= 0 (u uniform in [0, 1)).
    # For T > 0 this is u < exp(-C dE / T) (always true for dE <= 0); for T = 0, thr = 0: only
    # dE < 0. Iterations past a chain's end get thr = -inf (never accept; not evaluated).
    thr = np.full((m_max, n_chains), -np.inf)
    for k in range(n_chains):
        m = int(n_sa[k])
        if m > 0:
            temps[:m, k] = temperature_schedule(schedule, t0, m)
            dims[:m, k], chain_moves[k], u = draw_moves(rngs[k], m, steps, neighbour)
            with np.errstate(divide="ignore"):
                nlog = -np.log(u)
            hot = temps[:m, k] > 0.0
            thr[:m, k] = np.where(hot, nlog * np.where(hot, temps[:m, k], 1.0) / c, 0.0)
    rec_cur = np.full((m_max, n_chains), np.nan)
    rec_delta = np.full((m_max, n_chains), np.nan)
    rec_acc = np.zeros((m_max, n_chains), dtype=bool)
    rec_x = np.zeros((m_max, n_chains, dim))
    done = n_sa.copy()  # SA iterations run per chain (lowered if the callback stops a chain)
    finish_at = {}  # iteration t -> chains whose last SA iteration it is
    for k in range(n_chains):
        if n_sa[k] > 0:
            finish_at.setdefault(int(n_sa[k]) - 1, []).append(k)
    active = np.flatnonzero(n_sa > 0)
    all_active = active.size == n_chains
    if callback is not None:
        best_x, best_f = cur_x.copy(), cur_f.copy()
    block = 512  # moves are expanded to (block, K, D) arrays a block at a time
    for t in range(m_max):
        if active.size == 0:
            break
        if t % block == 0:
            stop = min(t + block, m_max)
            moves = np.zeros((stop - t, n_chains, dim))
            for k in range(n_chains):
                if chain_moves[k] is not None:
                    piece = chain_moves[k][t:stop]
                    moves[:piece.shape[0], k] = piece
        cand = cur_x + moves[t % block]  # a fresh array: the objective may keep it
        if all_active:
            fc = evaluate(objective, cand)
        else:
            fc = cur_f.copy()
            fc[active] = evaluate(objective, cand[active])
        de = np.subtract(fc, cur_f, out=rec_delta[t])
        acc = np.less(de, thr[t], out=rec_acc[t])
        np.copyto(cur_x, cand, where=acc[:, None])
        np.copyto(cur_f, fc, where=acc)
        rec_cur[t] = cur_f
        rec_x[t] = cur_x
        ended = finish_at.get(t, ())
        if callback is not None:
            better = cur_f < best_f
            np.copyto(best_x, cur_x, where=better[:, None])
            np.copyto(best_f, cur_f, where=better)
            for k in active:
                info = IterationInfo(
                    iteration=int(n_local[k] + t), phase="sa", chain=int(k),
                    x=cur_x[k].copy(), fun=float(cur_f[k]), best_x=best_x[k].copy(),
                    best_fun=float(best_f[k]), temperature=float(temps[t, k]),
                    delta=float(de[k]), accepted=bool(acc[k]), dimension=int(dims[t, k]))
                if callback(info):
                    stopped[k] = True
                    done[k] = t + 1
                    thr[t + 1:, k] = -np.inf
                    ended = [*ended, k]
                    reasons[k] = f"stopped by the callback at iteration {n_local[k] + t}"
        if ended:
            active = np.setdiff1d(active, ended)
            all_active = False

    penalty = float(getattr(objective, "penalty", np.inf))
    results = []
    for k in range(n_chains):
        m = int(done[k])
        rec = local[k]
        h = int(n_local[k])
        nfev[k] += m
        sa_cur = rec_cur[:m, k]
        # best over the run: the first occurrence of the minimum (the best only changes on a
        # strict improvement); hill climbing never goes up, so the SA start is its best
        run = np.concatenate([[sa_start_f[k]], sa_cur])
        sa_best = np.minimum.accumulate(run)[1:]
        i_best = int(np.argmin(run))
        bx = sa_start_x[k] if i_best == 0 else rec_x[i_best - 1, k]
        bf = float(run[i_best])
        if rec is not None:
            cur = np.concatenate([rec["current"], sa_cur])
            best = np.concatenate([rec["current"], sa_best])
            dl = np.concatenate([rec["delta"], rec_delta[:m, k]])
            ac = np.concatenate([rec["accepted"], rec_acc[:m, k]])
            dm = np.concatenate([rec["dimension"], dims[:m, k]])
            xh = np.concatenate([rec["x_history"], rec_x[:m, k]])
        else:
            cur, best, dl = sa_cur, sa_best, rec_delta[:m, k]
            ac, dm, xh = rec_acc[:m, k], dims[:m, k], rec_x[:m, k]
        tt = np.concatenate([np.full(h, np.nan), temps[:m, k]])
        trace = make_trace(["local"] * h + ["sa"] * m, cur, best, tt, dl, ac, dm)
        if not reasons[k]:
            reasons[k] = (f"completed {h + m} iterations ({h} local search, {m} simulated "
                          f"annealing); the temperature reached 0")
        results.append(FitResult(
            x=np.array(bx, dtype=float), fun=bf, nit=h + m, nfev=int(nfev[k]),
            message=reasons[k], success=bool(bf < penalty), trace=trace,
            x_history=xh.copy(), x0=starts[k].copy(), fun0=float(f0[k]), n_local=h,
            settings={"method": "anneal", "schedule": schedule, "t0": t0, "c": c,
                      "neighbour": neighbour,
                      "iterations": iterations, "local_search": bool(local_search),
                      "local_search_max_iterations": hc_cap,
                      "max_steps_per_attribute": max_steps, "local_search_sweeps": sweeps,
                      "steps": steps.tolist(),
                      "seed": seeds[k] if isinstance(seeds[k], (int, np.integer)) else None},
        ))
    return results


def anneal(objective, x0, *, schedule: str = DEFAULT_SCHEDULE, t0: float = DEFAULT_T0,
           c: float = DEFAULT_C, iterations: int = DEFAULT_ITERATIONS, local_search: bool = True,
           seed=None, callback=None, steps=None, local_search_max_iterations: int | None = None,
           max_steps_per_attribute: int = DEFAULT_LOCAL_SEARCH_MAX_STEPS,
           local_search_sweeps: int = DEFAULT_LOCAL_SEARCH_SWEEPS,
           neighbour: str = DEFAULT_NEIGHBOUR) -> FitResult:
    """Simulated annealing (Fig. 3), optionally after hill climbing, within ``iterations``.

    A random neighbour (default ``neighbour='mixed'``) is, half the time, one dimension chosen
    uniformly, moved by a step uniform in ``[-r_d, +r_d]`` (Table 1's neighbour range ``r_d``),
    and otherwise every dimension moved by a step uniform in ``[-a r_d, +a r_d]``,
    ``a = min(1, sqrt(3/D))``
    (``neighbour='one-attribute'``: always the first kind); not clipped: out-of-box candidates get
    the objective's penalty. Accept if ``dE < 0``, else with probability ``exp(-C dE / T)``; the
    last iteration has ``T = 0`` and accepts only downhill moves. See the module docstring for
    the budget with local search, and :func:`anneal_chains` for the parameters (``seed`` here is
    one seed: int, Generator or None). This is ``anneal_chains(..., seeds=[seed])[0]``.

    Returns
    -------
    FitResult
        ``x``, ``fun``: best seen; ``trace``: per iteration; ``x_history``: current vectors.

    Examples
    --------
    >>> f = lambda X: np.sum((X - 0.5) ** 2, axis=1)
    >>> r = anneal(f, [0.0], t0=1.0, c=10.0, iterations=200, steps=[0.1], seed=0)
    >>> r.nit, r.nfev == 1 + 2 * r.n_local + (r.nit - r.n_local), round(float(r.x[0]), 1)
    (200, True, 0.5)
    """
    return anneal_chains(objective, x0, seeds=[seed], schedule=schedule, t0=t0, c=c,
                         iterations=iterations, local_search=local_search, steps=steps,
                         local_search_max_iterations=local_search_max_iterations,
                         max_steps_per_attribute=max_steps_per_attribute,
                         local_search_sweeps=local_search_sweeps, neighbour=neighbour,
                         callback=callback)[0]
