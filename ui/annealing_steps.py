"""The first decisions of a simulated-annealing run, laid out for reading one at a time.

The run is :func:`walkfit.fitting.anneal` itself (no local search, so every iteration is an SA
decision), stopped by its callback after :data:`N_DECISIONS` iterations. The random numbers it
used are drawn again with :func:`walkfit.fitting.neighbours.draw_moves` from the same seed, which
is how ``anneal`` draws them (all up front, in a documented order), so the table shows the very
draw that decided each move. With the ``'mixed'`` neighbour (the default) about half of the moves
change every attribute at once; their rows name no single attribute, leave ``from`` and ``to``
empty and give the move's size in neighbour ranges. The run is kept in this session's ``st.session_state`` (never shared
between sessions) and recomputed only when a setting changes.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import streamlit as st

from ui.fit_views import attribute_names, vector_units
from walkfit.attributes import VECTOR_NAMES, default_attributes
from walkfit.fitting import anneal
from walkfit.fitting.neighbours import (ALL_ATTRIBUTES, DEFAULT_NEIGHBOUR, check_neighbour,
                                        default_steps, draw_moves)
from walkfit.fitting.objective import WalkObjective
from walkfit.plotting.fitting import acceptance_probability
from walkfit.reference import ReferenceWalk

#: How many decisions are shown.
N_DECISIONS = 40

_STATE_KEY = "_wf_annealing_steps"


@dataclass(frozen=True)
class Decisions:
    """The first decisions of a run.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per iteration: ``iteration, attribute, from, to, step, step (ranges),
        f current, f neighbour, ΔE, T, probability, u, accepted``. ``attribute`` is the name of
        the attribute a one-attribute move changes, or :data:`ui.fit_views.ALL_LABEL` for a move
        of every attribute; ``from``, ``to`` and ``step`` (in the attribute's unit) are NaN for
        those. ``step (ranges)`` is the move's length counted in neighbour ranges,
        ``sqrt(sum_d (move_d / r_d)^2)``, for both kinds (for a one-attribute move ``|step| / r_d``).
    moves : ndarray, shape (len(table), 14)
        The move of each row (neighbour minus current), in the attributes' units.
    consistent : bool
        Whether every recorded decision agrees with the redrawn random numbers: the same
        attribute (or all of them) and ``u < probability`` exactly when accepted (it always should).
    neighbour : str
        The neighbour definition of the run.
    """

    table: pd.DataFrame
    moves: np.ndarray
    consistent: bool
    neighbour: str = DEFAULT_NEIGHBOUR

    def largest_change(self, row: int) -> tuple[str, float]:
        """The attribute that row ``row``'s move changes most, in neighbour ranges, and its change.

        Returns
        -------
        (name, change) : (str, float)
            ``change`` in the attribute's unit, signed.
        """
        move = self.moves[row]
        d = int(np.argmax(np.abs(move) / default_steps()))
        return VECTOR_NAMES[d], float(move[d])


def _compute(ref: ReferenceWalk, schedule: str, t0: float, n: int, c: float, seed: int,
             neighbour: str) -> Decisions:
    objective = WalkObjective(ref)
    x0 = default_attributes(ref.skeleton).to_vector()
    limit = min(N_DECISIONS, n)
    result = anneal(objective, x0, schedule=schedule, t0=t0, c=c, iterations=n, local_search=False,
                    seed=seed, neighbour=neighbour,
                    callback=lambda info: info.iteration >= limit - 1)
    trace = result.trace
    m = len(trace)
    steps = default_steps()
    dims, moves, uniforms = draw_moves(np.random.default_rng(seed), n, steps, neighbour)
    dims, moves, uniforms = dims[:m], moves[:m], uniforms[:m]
    before = np.vstack([x0[None, :], result.x_history[:-1]])[:m]
    f_before = np.concatenate([[result.fun0], trace["current"].to_numpy()[:-1]])[:m]
    d = trace["dimension"].to_numpy()
    rows = np.arange(m)
    de = trace["delta"].to_numpy()
    temps = trace["temperature"].to_numpy()
    prob = acceptance_probability(de, c, temps)
    accepted = trace["accepted"].to_numpy()
    consistent = bool(np.array_equal(dims, d) and np.array_equal(uniforms < prob, accepted))
    one = dims != ALL_ATTRIBUTES
    d_one = np.where(one, dims, 0)
    step = np.where(one, moves[rows, d_one], np.nan)
    start = np.where(one, before[rows, d_one], np.nan)
    table = pd.DataFrame({
        "iteration": rows,
        "attribute": attribute_names(dims),
        "from": start,
        "to": start + step,
        "step": step,
        "step (ranges)": np.sqrt(np.sum((moves / steps) ** 2, axis=1)),
        "f current": f_before,
        "f neighbour": f_before + de,
        "ΔE": de,
        "T": temps,
        "probability": prob,
        "u": uniforms,
        "accepted": accepted,
    })
    return Decisions(table, moves, consistent, neighbour)


def describe_move(decisions: Decisions, row: int) -> str:
    """The neighbour of row ``row`` in words (Markdown), for the sentence that explains a decision.

    One-attribute move: ``The neighbour changes **step_length** from 0.7 to 0.72 (a step of
    +0.02 m)``; all-attribute move: ``The neighbour moves **all 14 attributes** at once (a move
    0.52 neighbour ranges long; for its range, forward_angle changes most: +1.2 deg)``.
    """
    r = decisions.table.iloc[row]
    units = dict(zip(VECTOR_NAMES, vector_units()))
    if np.isnan(r["step"]):
        name, change = decisions.largest_change(row)
        return (f"The neighbour moves **{r['attribute']}** at once (a move "
                f"{r['step (ranges)']:.2f} neighbour ranges long; for its range, {name} changes "
                f"most: {change:+.4g}{' ' + units[name] if units[name] else ''})")
    unit = units[r["attribute"]]
    return (f"The neighbour changes **{r['attribute']}** from {r['from']:.4g} to {r['to']:.4g} "
            f"(a step of {r['step']:+.4g}{' ' + unit if unit else ''})")


def first_decisions(ref: ReferenceWalk, schedule: str, t0: float, n: int, c: float, seed: int,
                    neighbour: str = DEFAULT_NEIGHBOUR) -> Decisions:
    """The first :data:`N_DECISIONS` decisions of ``anneal`` on ``ref`` from the default attributes.

    Parameters
    ----------
    ref : ReferenceWalk
        The target.
    schedule : str
        Cooling schedule name.
    t0 : float
        Start temperature, > 0.
    n : int
        Iterations of the whole schedule (the run stops early, after the shown decisions).
    c : float
        Probability-suppress constant, > 0.
    seed : int
        Seed of the run.
    neighbour : {'mixed', 'one-attribute'}, default 'mixed'
        SA's neighbour definition (:mod:`walkfit.fitting.neighbours`).

    Returns
    -------
    Decisions
    """
    neighbour = check_neighbour(neighbour)
    key = (id(ref), schedule, float(t0), int(n), float(c), int(seed), neighbour)
    cached = st.session_state.get(_STATE_KEY)
    if cached is None or cached[0] != key:
        cached = (key, _compute(ref, schedule, float(t0), int(n), float(c), int(seed), neighbour))
        st.session_state[_STATE_KEY] = cached
    return cached[1]
