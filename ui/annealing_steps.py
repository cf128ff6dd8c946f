"""The first decisions of a simulated-annealing run, laid out for reading one at a time.

The run is :func:`walkfit.fitting.anneal` itself (no local search, so every iteration is an SA
decision), stopped by its callback after :data:`N_DECISIONS` iterations. Its result records every
iteration's move and random draw; :func:`walkfit.fitting.decision_table` lays them out,
so the table shows the very draw that decided each move. With the ``'mixed'`` neighbour (the
default) about half of the moves change every attribute at once; their rows name no single
attribute, leave ``from`` and ``to`` empty and give the move's size in neighbour ranges. The run is
kept in this session's ``st.session_state`` (never shared between sessions) and recomputed only
when a setting or the reference changes.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import streamlit as st

from ui.fit_views import attribute_names, vector_units
from walkfit.fitting import (
    DEFAULT_NEIGHBOUR,
    WalkObjective,
    anneal,
    check_neighbour,
    decision_table,
    default_steps,
    largest_component,
)
from walkfit.mocap import ReferenceWalk
from walkfit.walk import VECTOR_NAMES, default_attributes

#: How many decisions are shown.
N_DECISIONS = 40

#: The table's column headers, from :func:`walkfit.fitting.decision_table`'s columns.
HEADERS = {"step_ranges": "step (ranges)", "f_current": "f current", "f_neighbour": "f neighbour",
           "delta": "ΔE", "temperature": "T", "uniform": "u"}

_STATE_KEY = "_wf_annealing_steps"


@dataclass(frozen=True)
class Decisions:
    """The first decisions of a run.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per iteration: ``iteration, attribute, from, to, step, step (ranges),
        f current, f neighbour, ΔE, T, probability, u, accepted`` (the decision table with
        :data:`HEADERS`). ``attribute`` is the name of the attribute a one-attribute move
        changes, or :data:`ui.fit_views.ALL_LABEL` for a move of every attribute.
    moves : ndarray, shape (len(table), 14)
        The move of each row (neighbour minus current), in the attributes' units.
    neighbour : str
        The neighbour definition of the run.
    """

    table: pd.DataFrame
    moves: np.ndarray
    neighbour: str = DEFAULT_NEIGHBOUR

    def largest_change(self, row: int) -> tuple[str, float]:
        """The attribute that row ``row``'s move changes most, in neighbour ranges, and its change.

        Returns
        -------
        (name, change) : (str, float)
            ``change`` in the attribute's unit, signed.
        """
        move = self.moves[row]
        changed = largest_component(move, default_steps())
        return VECTOR_NAMES[changed], float(move[changed])


def _compute(ref: ReferenceWalk, schedule: str, t0: float, n: int, c: float, seed: int,
             neighbour: str) -> Decisions:
    objective = WalkObjective(ref)
    x0 = default_attributes(ref.skeleton).to_vector()
    limit = min(N_DECISIONS, n)
    result = anneal(objective, x0, schedule=schedule, t0=t0, c=c, iterations=n, local_search=False,
                    seed=seed, neighbour=neighbour,
                    callback=lambda info: info.iteration >= limit - 1)
    decisions = decision_table(result)
    table = decisions.rename(columns=HEADERS).drop(columns="dimension")
    table.insert(1, "attribute", attribute_names(decisions["dimension"]))
    return Decisions(table, result.moves, neighbour)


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
        SA's neighbour definition (:mod:`walkfit.fitting._neighbours`).

    Returns
    -------
    Decisions
    """
    neighbour = check_neighbour(neighbour)
    key = (ref.fingerprint, schedule, float(t0), int(n), float(c), int(seed), neighbour)
    cached = st.session_state.get(_STATE_KEY)
    if cached is None or cached[0] != key:
        cached = (key, _compute(ref, schedule, float(t0), int(n), float(c), int(seed), neighbour))
        st.session_state[_STATE_KEY] = cached
    return cached[1]
