"""The decisions of a simulated-annealing run, one row per iteration, read back from its result.

Each SA iteration of :func:`walkfit.fitting.anneal` (the paper's Fig. 3) proposes a random
neighbour (a *move* added to the current vector), measures how much worse it is,
``dE = f(neighbour) - f(current)``, and accepts it when its uniform draw ``u`` is below the
acceptance probability ``exp(-C dE / T)`` (1 for a better neighbour, 0 at ``T = 0`` for one that
is not better). A :class:`~walkfit.fitting.FitResult` keeps every part of that: ``moves``, and the
trace's ``delta``, ``temperature``, ``uniform`` and ``accepted``. :func:`decision_table` lays them
out with the arithmetic between them, so a run can be followed step by step without running it
again or drawing its random numbers a second time.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from walkfit._validation import check_instance
from walkfit.errors import InputError
from walkfit.fitting._annealing import acceptance_probability
from walkfit.fitting._neighbours import ALL_ATTRIBUTES
from walkfit.fitting._result import FitResult

#: Columns of :func:`decision_table`.
DECISION_COLUMNS: tuple[str, ...] = (
    "iteration", "dimension", "from", "to", "step", "step_ranges", "f_current", "f_neighbour",
    "delta", "temperature", "probability", "uniform", "accepted",
)


def decision_table(result: FitResult) -> pd.DataFrame:
    """One row per simulated-annealing iteration of ``result``: the move, ΔE, T, p, u, the verdict.

    Parameters
    ----------
    result : FitResult
        A result of :func:`walkfit.fitting.anneal` or :func:`walkfit.fitting.anneal_chains`
        (its local-search iterations, which draw nothing, are left out).

    Returns
    -------
    pandas.DataFrame
        Columns :data:`DECISION_COLUMNS`:

        * ``iteration``: the iteration's number in the whole run;
        * ``dimension``: the attribute a one-attribute move changes, or -1 for a move of every
          attribute;
        * ``from``, ``to``, ``step``: that attribute before, in the neighbour, and the
          difference (NaN for a move of every attribute);
        * ``step_ranges``: the move's length counted in neighbour ranges,
          ``sqrt(sum_d (move_d / r_d)^2)`` (for a one-attribute move ``|step| / r_d``);
        * ``f_current``, ``f_neighbour``, ``delta``: the objective before the iteration, at the
          neighbour, and their difference ``dE``;
        * ``temperature``: ``T``; ``probability``: ``exp(-C dE / T)`` by the rule of
          :func:`walkfit.fitting.acceptance_probability`; ``uniform``: the draw ``u``;
        * ``accepted``: whether the neighbour became current: the event ``u < probability``,
          which the search tests as ``dE < -T ln(u) / C``.

    Examples
    --------
    >>> from walkfit.fitting import anneal
    >>> r = anneal(lambda X: np.sum(X ** 2, axis=1), [1.0, 1.0], t0=1.0, c=5.0, iterations=50,
    ...            steps=[0.2, 0.2], local_search=False, seed=0)
    >>> table = decision_table(r)
    >>> len(table), bool((table["accepted"] == (table["uniform"] < table["probability"])).all())
    (50, True)
    """
    check_instance(result, "result", FitResult)
    if result.moves is None or "c" not in result.settings:
        raise InputError("result must come from anneal or anneal_chains (it records no moves "
                         "or no C)")
    trace = result.trace
    sa = (trace["phase"] == "sa").to_numpy()
    before = np.vstack([result.x0[None, :], result.x_history[:-1]])[sa]
    f_before = np.concatenate([[result.fun0], trace["current"].to_numpy()[:-1]])[sa]
    moves = result.moves[sa]
    dimensions = trace["dimension"].to_numpy()[sa]
    delta = trace["delta"].to_numpy()[sa]
    temperature = trace["temperature"].to_numpy()[sa]
    steps = np.asarray(result.settings["steps"], dtype=float)
    rows = np.arange(len(moves))
    one = dimensions != ALL_ATTRIBUTES
    changed = np.where(one, dimensions, 0)
    step = np.where(one, moves[rows, changed], np.nan)
    start = np.where(one, before[rows, changed], np.nan)
    return pd.DataFrame({
        "iteration": trace["iteration"].to_numpy()[sa],
        "dimension": dimensions,
        "from": start,
        "to": start + step,
        "step": step,
        "step_ranges": np.sqrt(np.sum((moves / steps) ** 2, axis=1)),
        "f_current": f_before,
        "f_neighbour": f_before + delta,
        "delta": delta,
        "temperature": temperature,
        "probability": acceptance_probability(delta, result.settings["c"], temperature),
        "uniform": trace["uniform"].to_numpy()[sa],
        "accepted": trace["accepted"].to_numpy()[sa],
    })
