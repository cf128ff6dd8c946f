"""Calibrating the probability-suppress constant C from a target initial acceptance probability.

The paper's C = 2000 with T0 = 400 (so ``C / T0 = 5``) bridges its objective's units (unstated) and
its temperatures; it cannot carry over to ours (m^2, with a different model and skeleton). Instead
of guessing, choose the probability ``p`` with which a *typical* uphill move should be accepted at
the start (``T = T0``), and solve ``exp(-C dE_typ / T0) = p``:

    ``C = -T0 ln(p) / median(dE+)``

where ``dE+`` are the positive changes of objective of ``n_samples`` random SA neighbours of
``x0`` (the same neighbour definition as :func:`walkfit.fitting.anneal`), drawn from a fixed seed
so the calibration is deterministic. Candidates whose value is a penalty (at or above the
objective's ``penalty`` attribute, when it has one) or that are infeasible (unreachable walks, see
:func:`walkfit.fitting._evaluation.evaluate_reach`) are left out: they would otherwise dominate the
median, and C is the same whichever way the objective counts the reach.
"""
from __future__ import annotations

import numpy as np

from walkfit._validation import as_rng, check_integer, check_positive, check_scalar
from walkfit.errors import InputError
from walkfit.fitting._evaluation import check_start, evaluate_reach, penalty_level
from walkfit.fitting._neighbours import DEFAULT_NEIGHBOUR, check_neighbour, draw_moves, resolve_steps

#: Default acceptance probability of the median uphill move at T0.
DEFAULT_TARGET_ACCEPTANCE: float = 0.5
#: Default number of random neighbour moves sampled.
DEFAULT_SAMPLES: int = 256
#: The fewest moves a median is taken over.
MIN_SAMPLES: int = 8


def check_target_acceptance(target_acceptance) -> float:
    """A target acceptance probability, in the open interval (0, 1).

    Examples
    --------
    >>> check_target_acceptance(0.5)
    0.5
    """
    return check_scalar(target_acceptance, "target_acceptance", min_val=0, max_val=1,
                        include_boundaries="neither")


def calibrate_c(objective, x0, *, t0: float, target_acceptance: float = DEFAULT_TARGET_ACCEPTANCE,
                n_samples: int = DEFAULT_SAMPLES, steps=None, seed=0,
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
        Random neighbour moves sampled, >= 8 (:data:`MIN_SAMPLES`).
    steps : array_like, shape (D,), optional
        Neighbour ranges; default the objective's (as :func:`~walkfit.fitting.hill_climb`).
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
    t0 = check_positive(t0, "t0")
    target_acceptance = check_target_acceptance(target_acceptance)
    n_samples = check_integer(n_samples, "n_samples", min_val=MIN_SAMPLES)
    steps = resolve_steps(steps, x.shape[0], objective)
    _, moves, _ = draw_moves(as_rng(seed), n_samples, steps, check_neighbour(neighbour))
    values, feasible = evaluate_reach(objective, np.concatenate([x[None, :], x[None, :] + moves]))
    start_value, candidate_values = values[0], values[1:]
    penalty = penalty_level(objective)
    if not (start_value < penalty and feasible[0]):
        raise InputError(f"x0 has a penalty value ({start_value:.6g}) or is unreachable: it is "
                         "outside the attribute box or a leg cannot reach; calibrate from a valid start")
    delta = candidate_values - start_value
    uphill = delta[(delta > 0) & (candidate_values < penalty) & feasible[1:]]
    if uphill.size == 0:
        raise InputError(f"none of the {n_samples} sampled neighbour moves of x0 goes uphill "
                         "within the box: cannot calibrate C (is the objective flat here?)")
    return float(-t0 * np.log(target_acceptance) / np.median(uphill))
