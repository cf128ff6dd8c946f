"""The first decisions of a simulated-annealing run, laid out for reading one at a time.

The run is :func:`walkfit.fitting.anneal` itself (no local search, so every iteration is an SA
decision), stopped by its callback after :data:`N_DECISIONS` iterations. The random numbers it
used are drawn again with :func:`walkfit.fitting.neighbours.draw_moves` from the same seed, which
is how ``anneal`` draws them (all up front, in a documented order), so the table shows the very
draw that decided each move. The run is kept in this session's ``st.session_state`` (never shared
between sessions) and recomputed only when a setting changes.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import streamlit as st

from walkfit.attributes import VECTOR_NAMES, default_attributes
from walkfit.fitting import anneal
from walkfit.fitting.neighbours import default_steps, draw_moves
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
        One row per iteration: ``iteration, attribute, from, to, step, f current, f neighbour,
        ΔE, T, probability, u, accepted``.
    consistent : bool
        Whether every recorded decision agrees with ``u < probability`` (it always should).
    """

    table: pd.DataFrame
    consistent: bool


def _compute(ref: ReferenceWalk, schedule: str, t0: float, n: int, c: float, seed: int) -> Decisions:
    objective = WalkObjective(ref)
    x0 = default_attributes(ref.skeleton).to_vector()
    limit = min(N_DECISIONS, n)
    result = anneal(objective, x0, schedule=schedule, t0=t0, c=c, iterations=n, local_search=False,
                    seed=seed, callback=lambda info: info.iteration >= limit - 1)
    trace = result.trace
    m = len(trace)
    dims, deltas, uniforms = draw_moves(np.random.default_rng(seed), n, default_steps())
    before = np.vstack([x0[None, :], result.x_history[:-1]])[:m]
    f_before = np.concatenate([[result.fun0], trace["current"].to_numpy()[:-1]])[:m]
    d = trace["dimension"].to_numpy()
    rows = np.arange(m)
    de = trace["delta"].to_numpy()
    temps = trace["temperature"].to_numpy()
    prob = acceptance_probability(de, c, temps)
    accepted = trace["accepted"].to_numpy()
    consistent = bool(np.all(dims[:m] == d) and np.all((uniforms[:m] < prob) == accepted))
    table = pd.DataFrame({
        "iteration": rows,
        "attribute": [VECTOR_NAMES[i] for i in d],
        "from": before[rows, d],
        "to": before[rows, d] + deltas[:m],
        "step": deltas[:m],
        "f current": f_before,
        "f neighbour": f_before + de,
        "ΔE": de,
        "T": temps,
        "probability": prob,
        "u": uniforms[:m],
        "accepted": accepted,
    })
    return Decisions(table, consistent)


def first_decisions(ref: ReferenceWalk, schedule: str, t0: float, n: int, c: float, seed: int) -> Decisions:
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

    Returns
    -------
    Decisions
    """
    key = (id(ref), schedule, float(t0), int(n), float(c), int(seed))
    cached = st.session_state.get(_STATE_KEY)
    if cached is None or cached[0] != key:
        cached = (key, _compute(ref, schedule, float(t0), int(n), float(c), int(seed)))
        st.session_state[_STATE_KEY] = cached
    return cached[1]
