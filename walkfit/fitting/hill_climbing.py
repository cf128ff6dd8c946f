"""Hill climbing one attribute at a time (the paper's Fig. 2).

For each attribute ``d`` in turn (Table 1's order), repeatedly evaluate the two neighbours of the
current vector along ``d`` (``x -+ r_d e_d``, see :mod:`walkfit.fitting.neighbours`) and move to
the better one while it is not worse than the current vector (``f(best) <= f(current)``, as in the
paper). Because equal values also move, a plateau (an attribute the objective does not see) would
walk forever: at most ``max_steps_per_attribute`` iterations are spent on each attribute.

**One hill-climbing iteration** is one such neighbourhood test: two candidates evaluated (2 of
``nfev``) and one move or the end of that attribute. This is how local search iterations are
counted against the total budget when it runs before simulated annealing (Fig. 10).
"""
from __future__ import annotations

import numpy as np

from walkfit.fitting.neighbours import axis_neighbours, resolve_steps
from walkfit.fitting.result import FitResult, IterationInfo, make_trace

#: Default cap of iterations spent on one attribute.
DEFAULT_MAX_STEPS_PER_ATTRIBUTE: int = 20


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
    """
    out = np.asarray(objective(candidates), dtype=float)
    if out.shape != (candidates.shape[0],):
        raise ValueError(f"objective must map shape {candidates.shape} to "
                         f"({candidates.shape[0]},), returned shape {out.shape}")
    return out


def check_start(x0) -> np.ndarray:
    """``x0`` as a finite float vector of shape (D,)."""
    x = np.array(x0, dtype=float)
    if x.ndim != 1 or x.size == 0:
        raise ValueError(f"x0 must be a vector of shape (D,), got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"x0 must be finite, got {x.tolist()}")
    return x


def check_count(name: str, value, minimum: int) -> int:
    """An integer parameter >= ``minimum``, or a ValueError naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def climb(objective, x, fx, steps, max_steps, max_iterations, sweeps=1, callback=None, chain=0):
    """The hill-climbing loop; returns its per-iteration records (used by :func:`anneal` too).

    Parameters
    ----------
    objective : callable
        ``(B, D) -> (B,)``.
    x : ndarray, shape (D,)
        Start.
    fx : float
        Objective of the start.
    steps : ndarray, shape (D,)
        Neighbour ranges.
    max_steps : int
        Cap of iterations per attribute.
    max_iterations : int
        Cap of iterations in total.
    sweeps : int
        Passes over the attributes (a pass that moves nothing ends the climb early).
    callback : callable or None
        ``callback(IterationInfo) -> bool``; True stops.
    chain : int
        Chain index reported to the callback.

    Returns
    -------
    dict
        ``x`` (D,), ``fun``, ``current``, ``delta`` (n,), ``accepted`` (n,), ``dimension`` (n,),
        ``x_history`` (n, D), ``nfev``, ``stopped`` (bool, by the callback), ``reason`` (str).
    """
    x = x.copy()
    dim = x.shape[0]
    current, deltas, accepted, dims, xs = [], [], [], [], []
    nfev = 0
    stopped = False
    reason = f"local search finished {sweeps} sweep(s) over the attributes"
    it = 0
    for _ in range(sweeps):
        improved = False
        for d in range(dim):
            for _ in range(max_steps):
                if it >= max_iterations:
                    reason = f"local search reached its budget of {max_iterations} iterations"
                    break
                cand = axis_neighbours(x, d, steps)
                fc = evaluate(objective, cand)
                nfev += 2
                j = int(np.argmin(fc))
                delta = float(fc[j] - fx)
                move = bool(delta <= 0.0)
                if move:
                    improved = improved or delta < 0.0
                    x = cand[j]
                    fx = float(fc[j])
                current.append(fx)
                deltas.append(delta)
                accepted.append(move)
                dims.append(d)
                xs.append(x.copy())
                it += 1
                if callback is not None and callback(IterationInfo(
                        iteration=it - 1, phase="local", chain=chain, x=x.copy(), fun=fx,
                        best_x=x.copy(), best_fun=fx, temperature=float("nan"), delta=delta,
                        accepted=move, dimension=d)):
                    stopped = True
                    reason = f"stopped by the callback at iteration {it - 1}"
                    break
                if not move:
                    break
            if stopped or it >= max_iterations:
                break
        if stopped or it >= max_iterations or not improved:
            break
    return {
        "x": x, "fun": fx, "current": np.array(current, dtype=float),
        "delta": np.array(deltas, dtype=float), "accepted": np.array(accepted, dtype=bool),
        "dimension": np.array(dims, dtype=np.int64),
        "x_history": np.array(xs, dtype=float).reshape(len(xs), dim),
        "nfev": nfev, "stopped": stopped, "reason": reason,
    }


def hill_climb(objective, x0, *, steps=None,
               max_steps_per_attribute: int = DEFAULT_MAX_STEPS_PER_ATTRIBUTE,
               max_iterations: int = 10_000, sweeps: int = 1, callback=None) -> FitResult:
    """Hill climbing one attribute at a time (Fig. 2).

    For each attribute d (in order), evaluate the two neighbours ``x -+ steps[d] e_d`` and move
    to the better one while it is not worse than the current vector; at most
    ``max_steps_per_attribute`` iterations per attribute, so plateaus end. One iteration = one
    neighbourhood test (two evaluations). Deterministic: there is no randomness.

    Parameters
    ----------
    objective : callable
        Maps a batch ``(B, D)`` to ``(B,)`` (e.g. :class:`WalkObjective`).
    x0 : array_like, shape (D,)
        Start vector.
    steps : array_like, shape (D,), optional
        Neighbour ranges; default Table 1's (``walkfit.attributes.NEIGHBOUR_STEPS``, D = 14).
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
        ``trace['phase']`` is ``'local'`` throughout; ``nfev = 1 + 2 nit``.

    Examples
    --------
    >>> f = lambda X: np.sum((X - 1.0) ** 2, axis=1)
    >>> r = hill_climb(f, [0.0, 0.0], steps=[0.25, 0.5])
    >>> r.x, r.nit, r.nfev  # 4 moves + 1 failed test on x[0], 2 moves + 1 test on x[1]
    (array([1., 1.]), 8, 17)
    """
    x = check_start(x0)
    steps = resolve_steps(steps, x.shape[0])
    max_steps = check_count("max_steps_per_attribute", max_steps_per_attribute, 1)
    max_iterations = check_count("max_iterations", max_iterations, 0)
    sweeps = check_count("sweeps", sweeps, 1)
    if callback is not None and not callable(callback):
        raise ValueError(f"callback must be callable or None, got {callback!r}")
    f0 = float(evaluate(objective, x[None, :])[0])
    rec = climb(objective, x, f0, steps, max_steps, max_iterations, sweeps, callback)
    n = len(rec["current"])
    trace = make_trace(["local"] * n, rec["current"], rec["current"], np.full(n, np.nan),
                       rec["delta"], rec["accepted"], rec["dimension"])
    penalty = float(getattr(objective, "penalty", np.inf))
    return FitResult(
        x=rec["x"], fun=rec["fun"], nit=n, nfev=1 + rec["nfev"], message=rec["reason"],
        success=bool(rec["fun"] < penalty), trace=trace, x_history=rec["x_history"], x0=x,
        fun0=f0, n_local=n,
        settings={"method": "hill_climb", "max_steps_per_attribute": max_steps,
                  "max_iterations": max_iterations, "sweeps": sweeps, "steps": steps.tolist()},
    )
