"""The Direct page's pieces: the fitted walk it starts from, and the directed walk it shows.

The fitted walk is the Fit page's last run in this session (its
:class:`ui.fit_views.FitRecord`, when it was run on the current reference walk), the stored best
fit of ``data/extended_fits.json`` (:func:`ui.misses.stored_fit`, for the CMU clips it was made
on), or a least-squares fit run here (:func:`walkfit.fitting.fit_least_squares`, cached per
reference walk and model). What the sliders change is computed by :func:`directed_view`, cached
(``st.cache_data``) by plain values, so a setting seen before answers at once.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import streamlit as st
from threadpoolctl import threadpool_limits

from ui import misses, reference
from walkfit.directing import (
    SPEED_RANGE,
    ManyStepWalk,
    WalkRequest,
    adapt_walk,
    adapted_objective,
    directed_walk,
    nearest_recording,
    performer_recordings,
    repeated_cycle,
    walk_gait,
)
from walkfit.errors import WalkfitError
from walkfit.fitting import WalkObjective, fit_least_squares
from walkfit.mocap import ReferenceWalk, save_bvh
from walkfit.plotting import MOCAP_COLOUR, PROCEDURAL_COLOUR, side_by_side_offsets, walk_steps_animation
from walkfit.walk import ModelSpec

#: Where the Fit page keeps its last run (app_pages/fit.py's RESULT_KEY).
FIT_PAGE_RESULT = "_wf_fit_result"
#: Where the fitted walk comes from.
SOURCES = ("the Fit page's last run", "the stored best fit", "a least-squares fit run here")
#: The models a fit here or a stored fit can be of: label -> ModelSpec extensions.
MODELS = {"the paper's model": (), "the paper's + all seven extensions": "all"}
#: Evaluations of a fit run here (about 0.1 s: docs/RESULTS.md, "A walk of many steps").
HERE_EVALUATIONS = 500
#: Metres between the directed walker and the recording, sideways.
SPACING = 0.9
#: Playback rate of the animation (frames per second).
PLAYBACK_FPS = 30.0
#: The chart's height (px): the sliders and the walkers on one screen at 1280 x 720.
CHART_HEIGHT = 470


@dataclass(frozen=True)
class FittedWalk:
    """The walk the page directs: a search vector of a model, and where it comes from."""

    vector: np.ndarray
    model: ModelSpec
    how: str


@st.cache_data(max_entries=16, show_spinner="Fitting by least squares…")
def _fit_here(_ref: ReferenceWalk, fingerprint: str, extensions) -> tuple:
    del fingerprint  # cache key only
    objective = WalkObjective(_ref, model=ModelSpec(extensions))
    start = time.perf_counter()
    # one BLAS thread: the fit's small SVDs are many times slower when OpenBLAS's threads compete
    # for a busy machine's cores (scripts/many_steps_checks.py times both)
    with threadpool_limits(limits=1):
        result = fit_least_squares(objective, objective.default_vector(), max_nfev=HERE_EVALUATIONS, seed=0)
    return result.x, result.fun, time.perf_counter() - start


def fitted_walk(ref: ReferenceWalk, source: str, model_label: str) -> FittedWalk | None:
    """The fitted walk of ``ref`` from ``source`` (one of :data:`SOURCES`), or None when there is none."""
    if source == SOURCES[0]:
        record = st.session_state.get(FIT_PAGE_RESULT)
        if record is None or record.reference_key != ref.fingerprint:
            return None
        result = record.result
        return FittedWalk(np.asarray(result.x, dtype=float), record.model,
                          f"the Fit page's run ({result.settings['method']}, objective {result.fun:.4g})")
    model = ModelSpec(MODELS[model_label])
    if source == SOURCES[1]:
        stored = misses.stored_fit(ref, model)
        if stored is None:
            return None
        return FittedWalk(stored[0], model, f"the stored best fit (objective {stored[1]:.4g})")
    x, fun, seconds = _fit_here(ref, ref.fingerprint, model.extensions)
    return FittedWalk(x, model, f"least squares here: {HERE_EVALUATIONS} evaluations in {seconds:.2f} s "
                                f"(objective {fun:.4g})")


def recordings(ref: ReferenceWalk) -> tuple:
    """The performer's own recordings (the CMU trials of its subject) that can be opened."""
    found = []
    for name in performer_recordings(ref.name):
        try:
            found.append(ref if name == ref.name else reference.load_choice(f"cmu:{name}"))
        except WalkfitError:
            continue
    return tuple(found)


@dataclass(frozen=True)
class DirectedView:
    """What the page shows for one setting of the sliders.

    Attributes
    ----------
    figure : plotly.graph_objects.Figure
        The directed walk (red) beside the recording (blue), several cycles.
    walk : ManyStepWalk
        The directed walk.
    speed, step_length, cadence : float
        The walk's: its root's speed (m/s), its step length attribute (m, what the root moves a
        step) and its steps per minute.
    clamped_frames : int
        Frames of a cycle where a leg is stretched to its reach (the walk is not repaired here).
    recording : str or None
        The recording beside it, at the nearest speed, when the performer has one.
    recording_speed : float or None
    error : dict or None
        ``'objective'`` and ``'rms_cm'`` of the directed walk against the recording, and
        ``'unchanged'``: the objective of the fitted walk carried unchanged.
    """

    figure: object
    walk: ManyStepWalk
    speed: float
    step_length: float
    cadence: float
    clamped_frames: int
    recording: str | None
    recording_speed: float | None
    error: dict | None


def directed_view(ref: ReferenceWalk, fitted: FittedWalk, speed: float, step_length: float | None,
                  cycles: int, performer: tuple, exact_speed: bool = False) -> DirectedView:
    """The fitted walk directed to ``speed`` (and ``step_length``, else the rule's), ``cycles``
    cycles, beside the recording of ``performer`` (:func:`recordings`) at the nearest speed.

    Raises
    ------
    walkfit.errors.WalkfitError
        A request the model cannot walk (:func:`walkfit.directing.adapt_walk` names the attribute).
    """
    return _directed_view(ref, ref.fingerprint, tuple(fitted.vector.tolist()), fitted.model.extensions,
                          speed, step_length, cycles, performer, tuple(r.fingerprint for r in performer),
                          exact_speed)


def speed_default(ref: ReferenceWalk) -> float:
    """The speed slider's start: the recording's own speed, to 0.05 m/s, within the request's range."""
    return min(max(round(walk_gait(ref).speed * 20) / 20, SPEED_RANGE[0]), SPEED_RANGE[1])


@st.cache_data(max_entries=64, show_spinner=False)
def _directed_view(_ref: ReferenceWalk, fingerprint: str, vector: tuple, extensions, speed: float,
                   step_length: float | None, cycles: int, _recordings: tuple,
                   recording_keys: tuple, exact_speed: bool) -> DirectedView:
    del fingerprint, recording_keys  # cache keys only
    model = ModelSpec(extensions)
    adapted = adapt_walk(np.array(vector), WalkRequest(speed, step_length=step_length), _ref, model=model,
                         repair_evaluations=0, exact_speed=exact_speed)
    walk = directed_walk(adapted, cycles)
    target = nearest_recording(speed, _recordings)
    motions, names = [walk.positions], [f"directed walk, {walk.speed:.2f} m/s"]
    error = None
    if target is not None:
        shown = np.array(adapted.vector)
        shown[:14] = walk.attributes.to_vector()
        objective = adapted_objective(adapted, target)
        error = {"objective": float(objective(shown)), "rms_cm": float(objective.rms_cm(shown)["all"]),
                 "unchanged": float(WalkObjective(target, model=model)(np.array(vector)))}
        motions.append(repeated_cycle(target.positions, cycles))
        names.append(f"recording {target.name}, {walk_gait(target).speed:.2f} m/s")
    figure = walk_steps_animation(motions, walk.skeleton.parents, frame_rate=walk.frame_rate,
                                  target_fps=PLAYBACK_FPS, names=names,
                                  colors=[PROCEDURAL_COLOUR, MOCAP_COLOUR][:len(motions)],
                                  offsets=side_by_side_offsets(len(motions), SPACING),
                                  uirevision="direct-walk")
    figure.update_layout(height=CHART_HEIGHT)
    clamped = int(walk.unreachable[:walk.cycle_frames].sum())
    if target is None:
        return DirectedView(figure, walk, walk.speed, walk.attributes.step_length, adapted.cadence, clamped,
                            None, None, None)
    return DirectedView(figure, walk, walk.speed, walk.attributes.step_length, adapted.cadence, clamped,
                        target.name, walk_gait(target).speed, error)


def bvh_text(walk: ManyStepWalk) -> str:
    """The directed walk as BVH text (every cycle)."""
    return save_bvh(walk)
