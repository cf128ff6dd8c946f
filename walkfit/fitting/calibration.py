"""Calibrating the probability-suppress constant C from a target initial acceptance probability.

The paper's C = 2000 with T0 = 400 (so ``C / T0 = 5``) bridges its objective's units (unstated) and
its temperatures; it cannot carry over to ours (m^2, with a different model and skeleton). Instead
of guessing, choose the probability ``p`` with which a *typical* uphill move should be accepted at
the start (``T = T0``), and solve ``exp(-C dE_typ / T0) = p``:

    ``C = -T0 ln(p) / median(dE+)``

where ``dE+`` are the positive changes of objective of ``n_samples`` random SA neighbours of
``x0`` (the same neighbour definition as :func:`walkfit.fitting.anneal`), drawn from a fixed seed
so the calibration is deterministic. Candidates whose value is a penalty (at or above the
objective's ``penalty`` attribute, when it has one) are left out: they would otherwise dominate the
median.
"""
from __future__ import annotations

import numpy as np

from walkfit.fitting.hill_climbing import check_count, check_start, evaluate
from walkfit.fitting.neighbours import DEFAULT_NEIGHBOUR, draw_moves, resolve_steps


def calibrate_c(objective, x0, *, t0: float, target_acceptance: float = 0.5,
                n_samples: int = 256, steps=None, seed=0,
                neighbour: str = DEFAULT_NEIGHBOUR) -> float:
    """C such that a median uphill neighbour move of ``x0`` is accepted with ``target_acceptance`` at T0.

    Parameters
    ----------
    objective : callable
        ``(B, D) -> (B,)``; one batch of ``n_samples + 1`` candidates is evaluated.
    x0 : array_like, shape (D,)
        Where the moves are sampled (the search's start, e.g. after local search).
    t0 : float
        Start temperature, > 0.
    target_acceptance : float, default 0.5
        Acceptance probability of the median uphill move at ``T = t0``, in (0, 1).
    n_samples : int, default 256
        Random neighbour moves sampled, >= 8.
    steps : array_like, shape (D,), optional
        Neighbour ranges; default Table 1's.
    seed : int, Generator or None, default 0
        Seed of the sampled moves (fixed by default: deterministic).
    neighbour : {'mixed', 'one-attribute'}, default 'mixed'
        The SA neighbour definition whose moves are sampled (use the one the search will use).

    Returns
    -------
    float
        ``C = -t0 ln(target_acceptance) / median(dE+)``.

    Examples
    --------
    >>> f = lambda X: np.sum(X ** 2, axis=1)
    >>> c = calibrate_c(f, [1.0, 1.0], t0=400.0, steps=[0.1, 0.1])
    >>> c == calibrate_c(f, [1.0, 1.0], t0=400.0, steps=[0.1, 0.1]), c > 0
    (True, True)
    """
    x = check_start(x0)
    if isinstance(t0, bool) or not np.isscalar(t0) or not np.isfinite(t0) or t0 <= 0:
        raise ValueError(f"t0 must be a finite number > 0, got {t0!r}")
    if (isinstance(target_acceptance, bool) or not np.isscalar(target_acceptance)
            or not 0.0 < target_acceptance < 1.0):
        raise ValueError(f"target_acceptance must be in (0, 1), got {target_acceptance!r}")
    n_samples = check_count("n_samples", n_samples, 8)
    steps = resolve_steps(steps, x.shape[0])
    rng = np.random.default_rng(seed)
    _, moves, _ = draw_moves(rng, n_samples, steps, neighbour)
    cand = np.concatenate([x[None, :], x[None, :] + moves])
    values = evaluate(objective, cand)
    f0, fc = values[0], values[1:]
    penalty = float(getattr(objective, "penalty", np.inf))
    if not f0 < penalty:
        raise ValueError(f"x0 has a penalty value ({f0:.6g}): it is outside the attribute box or "
                         "unreachable; calibrate from a valid start")
    de = fc - f0
    uphill = de[(de > 0) & (fc < penalty)]
    if uphill.size == 0:
        raise ValueError(f"none of the {n_samples} sampled neighbour moves of x0 goes uphill "
                         "within the box: cannot calibrate C (is the objective flat here?)")
    return float(-float(t0) * np.log(target_acceptance) / np.median(uphill))
