"""The fits behind the "What the model misses" page, kept per session.

The page diagnoses the paper model's best fit of the reference walk and refits it with the
extensions a reader ticks. The paper's fit is the stored one of ``data/extended_fits.json``
(``scripts/ablation.py``'s serious search) when the reference is the clip it was made on (same
:attr:`walkfit.reference.ReferenceWalk.fingerprint`), else a default fit run here (hill climbing +
simulated annealing, 1000 iterations, with ``st.progress``, polished as the refits are). The refits are
:func:`walkfit.diagnosis.refit` (hill climbing from the paper's fit, a second or two). Every fit
is kept in this session's ``st.session_state``, keyed by the reference and the model.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import streamlit as st

from walkfit.diagnosis import first_order_drops, refit
from walkfit.diagnosis import target_gap as walkfit_target_gap
from walkfit.extensions import PAPER_MODEL, ModelSpec
from walkfit.fitting import anneal
from walkfit.fitting.objective import WalkObjective
from walkfit.reference import ReferenceWalk

#: The serious search's best vectors (scripts/ablation.py).
STORED_FITS = Path(__file__).resolve().parents[1] / "data" / "extended_fits.json"
_STATE_KEY = "_wf_misses_fits"


@st.cache_data(show_spinner=False)
def stored_fits() -> dict:
    """``data/extended_fits.json``'s clips (empty when the file is missing)."""
    if not STORED_FITS.is_file():
        return {}
    return json.loads(STORED_FITS.read_text())["clips"]


def stored_fit(ref: ReferenceWalk, model: ModelSpec):
    """The stored best (vector, objective) of a model for this reference, or None."""
    clip = stored_fits().get(ref.name)
    name = "paper" if model.is_paper else ("all" if model == ModelSpec("all") else
                                           model.extensions[0] if len(model.extensions) == 1 else None)
    if clip is None or clip.get("fingerprint") != ref.fingerprint or name not in clip:
        return None
    entry = clip[name]
    return np.array([entry["vector"][n] for n in model.names]), float(entry["objective"])


def _fits() -> dict:
    return st.session_state.setdefault(_STATE_KEY, {})


def paper_fit(ref: ReferenceWalk):
    """The paper model's fitted vector for the reference and where it comes from."""
    key = (ref.fingerprint, "start")
    if key not in _fits():
        stored = stored_fit(ref, PAPER_MODEL)
        if stored is not None:
            _fits()[key] = (stored[0], "the stored best fit (scripts/ablation.py)")
        else:
            objective = WalkObjective(ref)
            bar = st.progress(0.0, text="Fitting the paper's model (1000 iterations)…")

            def report(info):
                if info.iteration % 20 == 0:
                    bar.progress(min((info.iteration + 1) / 1000, 1.0),
                                 text=f"Fitting the paper's model: iteration {info.iteration + 1} of 1000")
            result = anneal(objective, objective.default_vector(), seed=0, callback=report)
            bar.progress(1.0, text="Polishing the fit (hill climbing)…")
            _, x, _ = refit(ref, result.x)
            bar.empty()
            _fits()[key] = (x, "a default fit run here (hill climbing + annealing, 1000 iterations, seed 0, "
                               "then hill climbing with smaller steps)")
    return _fits()[key]


def model_fit(ref: ReferenceWalk, paper_x, model: ModelSpec):
    """The model's refit from the paper's fit: (vector, objective), kept for the session."""
    key = (ref.fingerprint, model.extensions)
    if key not in _fits():
        if model.is_paper:
            x = np.asarray(paper_x, dtype=float)
            _fits()[key] = (x, float(WalkObjective(ref)(x)))
        else:
            bar = st.progress(0.0, text="Refitting with the extensions…")
            count = [0]

            def report(info):
                count[0] += 1
                if count[0] % 25 == 0:
                    bar.progress(min(count[0] / 1500, 1.0),
                                 text=f"Refitting: hill climbing, best f = {info.best_fun:.4g}")
            _, x, fun = refit(ref, paper_x, PAPER_MODEL, model, callback=report)
            bar.empty()
            _fits()[key] = (x, fun)
    return _fits()[key]


@st.cache_data(show_spinner="Ranking the extensions…", max_entries=32)
def ranked_drops(_ref: ReferenceWalk, fingerprint: str, vector: tuple, extensions: tuple):
    """:func:`walkfit.diagnosis.first_order_drops` of a model's fit (cached by the fingerprint)."""
    del fingerprint  # cache key only
    return first_order_drops(_ref, np.array(vector), ModelSpec(extensions))


@st.cache_data(show_spinner=False, max_entries=16)
def target_gap(_ref: ReferenceWalk, fingerprint: str):
    """:func:`walkfit.diagnosis.target_gap` of the reference (cached by its fingerprint)."""
    del fingerprint  # cache key only
    return walkfit_target_gap(_ref)
