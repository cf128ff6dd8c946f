"""The fits behind the "What the model misses" page, kept per session.

The page diagnoses the paper model's best fit of the reference walk and refits it with the
extensions a reader ticks. The paper's fit is the stored one of ``data/extended_fits.json``
(``scripts/ablation.py``'s serious search) when the reference is the clip it was made on (same
:attr:`walkfit.mocap.ReferenceWalk.fingerprint`), else a fit run here (the least-squares fit
from the default attributes, :func:`walkfit.fitting.refit`, with ``st.progress``). The refits
are :func:`walkfit.fitting.refit` too (least squares from the paper's fit, a second at most).
Every fit is kept in this session's ``st.session_state``, keyed by the reference and the model.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import streamlit as st

from ui.loaders import file_stamp
from walkfit.fitting import REFIT_EVALUATIONS, WalkObjective, first_order_drops, refit
from walkfit.fitting import target_gap as walkfit_target_gap
from walkfit.mocap import ReferenceWalk
from walkfit.walk import PAPER_MODEL, ModelSpec

#: The serious search's best vectors (scripts/ablation.py).
STORED_FITS = Path(__file__).resolve().parents[1] / "data" / "extended_fits.json"
_STATE_KEY = "_wf_misses_fits"
#: An objective below this (m²: RMS errors of a few micrometres) is an exact fit.
EXACT_FIT = 1e-9
#: A change of the objective smaller than this share of it is shown as no change.
NO_CHANGE = 1e-3


def change_text(fun: float, paper_fun: float, exact: bool) -> str | None:
    """The change from the paper's objective as a metric's delta (``'-12.3 %'``), or None (no
    arrow) for an exact fit or a change below :data:`NO_CHANGE` of the objective.

    Examples
    --------
    >>> change_text(0.5, 1.0, False), change_text(1.0 + 1e-6, 1.0, False), change_text(0.0, 1e-30, True)
    ('-50.0 %', None, None)
    """
    if exact or paper_fun <= 0 or abs(fun / paper_fun - 1) < NO_CHANGE:
        return None
    return f"{100 * (fun / paper_fun - 1):.1f} %"


def stored_fits() -> dict:
    """``data/extended_fits.json``'s clips (empty when the file is missing), read again when the
    file changes (the cache key holds its modification time and size: :func:`ui.loaders.file_stamp`)."""
    return _stored_fits(str(STORED_FITS), file_stamp([STORED_FITS]))


@st.cache_data(show_spinner=False)
def _stored_fits(path: str, stamp: tuple) -> dict:
    del stamp  # cache key only
    if not Path(path).is_file():
        return {}
    return json.loads(Path(path).read_text())["clips"]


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
            bar = st.progress(0.0, text="Fitting the paper's model (least squares)…")
            _, x, _ = refit(ref, WalkObjective(ref).default_vector(), callback=_progress(bar, "Fitting"))
            bar.empty()
            _fits()[key] = (x, f"a fit run here (least squares from the default attributes, "
                               f"{REFIT_EVALUATIONS} evaluations, seed 0)")
    return _fits()[key]


def _progress(bar, what: str):
    """A fit's callback that moves ``bar`` (about one iteration per 15 evaluations)."""
    total = REFIT_EVALUATIONS // 15

    def report(info):
        if info.iteration % 5 == 0:
            bar.progress(min((info.iteration + 1) / total, 1.0),
                         text=f"{what}: iteration {info.iteration + 1}, best f = {info.best_fun:.4g}")
    return report


def model_fit(ref: ReferenceWalk, paper_x, model: ModelSpec):
    """The model's refit from the paper's fit: (vector, objective), kept for the session."""
    key = (ref.fingerprint, model.extensions)
    if key not in _fits():
        if model.is_paper:
            x = np.asarray(paper_x, dtype=float)
            _fits()[key] = (x, float(WalkObjective(ref)(x)))
        else:
            bar = st.progress(0.0, text="Refitting with the extensions…")
            _, x, fun = refit(ref, paper_x, PAPER_MODEL, model, callback=_progress(bar, "Refitting"))
            bar.empty()
            _fits()[key] = (x, fun)
    return _fits()[key]


@st.cache_data(show_spinner="Ranking the extensions…", max_entries=32)
def ranked_drops(_ref: ReferenceWalk, fingerprint: str, vector: tuple, extensions: tuple):
    """:func:`walkfit.fitting.first_order_drops` of a model's fit (cached by the fingerprint)."""
    del fingerprint  # cache key only
    return first_order_drops(_ref, np.array(vector), ModelSpec(extensions))


@st.cache_data(show_spinner=False, max_entries=16)
def target_gap(_ref: ReferenceWalk, fingerprint: str):
    """:func:`walkfit.fitting.target_gap` of the reference (cached by its fingerprint)."""
    del fingerprint  # cache key only
    return walkfit_target_gap(_ref)
