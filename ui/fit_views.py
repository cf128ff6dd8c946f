"""What the Fit page shows of a run: the record it keeps, the walks compared, the downloads.

A run's :class:`FitRecord` lives in this browser session's ``st.session_state`` only; nothing
of a search is cached across sessions.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import plotly.graph_objects as go

from walkfit.attributes import ATTRIBUTES, VECTOR_NAMES
from walkfit.extensions import EXTENSION_BY_NAME, EXTENSIONS, PAPER_MODEL, ModelSpec
from walkfit.fitting.neighbours import ALL_ATTRIBUTES
from walkfit.fitting.result import FitResult
from walkfit.generator import generate_cycle, generate_positions
from walkfit.mocap import write_bvh
from walkfit.plotting import compare_walks, search_animation
from walkfit.reference import ReferenceWalk


@dataclass(frozen=True)
class FitRecord:
    """A finished run as the Fit page keeps it.

    Attributes
    ----------
    result : FitResult
    reference_key : str
        :attr:`~walkfit.reference.ReferenceWalk.fingerprint` of the reference walk it was run
        against (a new walk hides old results).
    reference_name : str
    c : float
        The C used (given or calibrated).
    seconds : float
        Wall-clock time of the run.
    search : plotly.graph_objects.Figure
        The run as an animation (:func:`walkfit.plotting.search_animation`), made once.
    model : ModelSpec
        The walk model the run searched (the paper's by default).
    """

    result: FitResult
    reference_key: str
    reference_name: str
    c: float
    seconds: float
    search: go.Figure
    model: ModelSpec = PAPER_MODEL


def model_label(name: str) -> str:
    """How the model selector names an extension (its label)."""
    return EXTENSION_BY_NAME[name].label


def model_description(model: ModelSpec) -> str:
    """The model in words: "the paper's", or "the paper's + " its extensions' labels."""
    return " + ".join(["the paper's"] + [model_label(name) for name in model.extensions])


#: The extensions the model selector offers, in order.
EXTENSION_CHOICES: tuple = tuple(e.name for e in EXTENSIONS)


#: How a move of every attribute at once (trace ``dimension`` -1) is named.
ALL_LABEL = f"all {len(VECTOR_NAMES)} attributes"


def all_label(model: ModelSpec = PAPER_MODEL) -> str:
    """How a move of every number of the model's vector at once is named."""
    return ALL_LABEL if model.is_paper else f"all {model.dim} numbers"


def attribute_names(dimensions, all_label: str = ALL_LABEL, names=VECTOR_NAMES) -> list[str]:
    """The attribute each move changed, by name: ``names[d]``, or ``all_label`` for -1.

    Parameters
    ----------
    dimensions : array_like of int
        A trace's ``dimension`` column: an index into ``names``, or
        :data:`walkfit.fitting.neighbours.ALL_ATTRIBUTES` (-1) for an all-attribute move.
    all_label : str
        Name of an all-attribute move.
    names : sequence of str
        The search vector's names (default the paper's 14; a model's ``ModelSpec.names``).

    Returns
    -------
    list of str
    """
    out = []
    for d in np.asarray(dimensions, dtype=int).ravel().tolist():
        if d == ALL_ATTRIBUTES:
            out.append(all_label)
        elif 0 <= d < len(names):
            out.append(names[d])
        else:
            raise ValueError(f"dimensions must be in [0, {len(names) - 1}] or "
                             f"{ALL_ATTRIBUTES} (all attributes), got {d}")
    return out


def iteration_caption(result: FitResult, iteration: int, model: ModelSpec = PAPER_MODEL) -> str:
    """What iteration ``iteration`` of a run tried, in words: its phase, the attribute, the verdict.

    Parameters
    ----------
    result : FitResult
        A run of :func:`walkfit.fitting.anneal` or :func:`walkfit.fitting.fit_least_squares`.
    iteration : int
        In ``[-1, result.nit)``; -1 is the start.
    model : ModelSpec
        The model the run searched (default the paper's).

    Returns
    -------
    str
    """
    if not -1 <= iteration < result.nit:
        raise ValueError(f"iteration must be in [-1, {result.nit}), got {iteration}")
    if iteration == -1:
        return "Iteration -1: the start, the default attributes."
    row = result.trace.iloc[iteration]
    everything = all_label(model)
    name = attribute_names([row["dimension"]], everything, model.names)[0]
    verdict = "moved there" if row["accepted"] else "stayed"
    if row["phase"] == "least_squares":
        return (f"Iteration {iteration}: the trust region tried a step of all attributes "
                f"(ΔE = {row['delta']:+.4g}) and {verdict}.")
    if row["phase"] == "back_off":
        return (f"Iteration {iteration}: one batch back to reachable walks from beyond the edge of "
                f"reach (best reachable {row['best']:.5g}).")
    if row["phase"] == "local":
        what = f"hill climbing tried the two neighbours along {name}"
    else:
        what = (f"annealing tried a neighbour moving {name}" if name == everything else
                f"annealing tried a neighbour changing {name}")
    return f"Iteration {iteration}: {what} (ΔE = {row['delta']:+.4g}) and {verdict}."


def vector_units(model: ModelSpec = PAPER_MODEL) -> list[str]:
    """The unit of each number of the model's search vector (``'m'``, ``'deg'``, ``'step'`` or
    ``''``): the 14 attributes' by default."""
    unit = {comp: attr.unit for attr in ATTRIBUTES for comp in attr.components}
    unit.update({c.name: c.unit for c in model.components})
    return [unit[name] for name in model.names]


def compare_figure(x, ref: ReferenceWalk, layout: str, *, phase_frames=None, title=None):
    """The procedural walk of ``x`` (red) with the reference walk (blue), animated at ~30 fps.

    Parameters
    ----------
    x : array_like, shape (14,) or (14 + E,)
        Attribute vector, or a full extended one (:meth:`walkfit.extensions.ModelSpec.full_vector`).
    ref : ReferenceWalk
        Supplies the skeleton, the phase frames and the blue walk.
    layout : {'overlay', 'side by side'}
        See :func:`walkfit.plotting.compare_walks`.
    phase_frames : PhaseFrames, optional
        Of the procedural walk; default the reference's.
    title : str, optional

    Returns
    -------
    plotly.graph_objects.Figure
    """
    frames = ref.phase_frames if phase_frames is None else phase_frames
    positions, _ = generate_positions(np.asarray(x, dtype=float), frames, ref.skeleton)
    return compare_walks(positions, ref.positions, ref.skeleton.parents, frame_rate=ref.frame_rate,
                         layout=layout, names=("procedural walk", f"reference {ref.name}"), title=title,
                         uirevision=f"fit-skeletons-{layout}")


def search_figure(result: FitResult, ref: ReferenceWalk, model: ModelSpec = PAPER_MODEL):
    """The run as an animation of the best walk so far (:func:`walkfit.plotting.search_animation`)."""
    return search_animation(result, ref, title="The search: the best walk so far (red) over the "
                                                "reference (blue), at K2", model=model)


def fitted_bvh(x, ref: ReferenceWalk, model: ModelSpec = PAPER_MODEL) -> str:
    """The procedural walk of ``x`` (a search vector of ``model``; one cycle, the reference's
    skeleton) as BVH text."""
    cycle = generate_cycle(model.full_vector(x), ref.phase_frames, ref.skeleton, frame_rate=ref.frame_rate)
    return write_bvh(cycle)


def result_dict(result: FitResult, ref: ReferenceWalk, record: FitRecord) -> dict:
    """A JSON-ready summary of a run: settings, attributes, values and the per-iteration trace."""
    trace = result.trace
    return {
        "reference": {"name": ref.name, "source": ref.source, "phase_frames": list(ref.phase_frames),
                      "frame_rate": ref.frame_rate},
        "settings": {**{k: (v if isinstance(v, (int, float, str, bool)) or v is None else str(v))
                        for k, v in result.settings.items()}, "c": record.c},
        "extensions": list(record.model.extensions),
        "x": dict(zip(record.model.names, np.asarray(result.x, dtype=float).tolist())),
        "x0": dict(zip(record.model.names, np.asarray(result.x0, dtype=float).tolist())),
        "fun": float(result.fun), "fun0": float(result.fun0), "nit": int(result.nit),
        "nfev": int(result.nfev), "n_local": int(result.n_local), "message": result.message,
        "success": bool(result.success), "seconds": record.seconds,
        "trace": {**{col: [None if isinstance(v, float) and not np.isfinite(v) else v
                           for v in trace[col].tolist()]
                     for col in ("phase", "current", "best", "temperature", "accepted", "dimension")},
                  "attribute": attribute_names(trace["dimension"], "all", record.model.names)},
    }
