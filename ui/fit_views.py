"""What the Fit page shows of a run: the record it keeps, the side-by-side walk, the downloads.

A run's :class:`FitRecord` lives in this browser session's ``st.session_state`` only; nothing
of a search is cached across sessions.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from walkfit.attributes import ATTRIBUTES, VECTOR_NAMES, WalkAttributes
from walkfit.fitting.neighbours import ALL_ATTRIBUTES
from walkfit.fitting.result import FitResult
from walkfit.generator import generate_cycle, generate_positions
from walkfit.mocap import write_bvh
from walkfit.plotting import skeleton3d
from walkfit.reference import ReferenceWalk


@dataclass(frozen=True)
class FitRecord:
    """A finished run as the Fit page keeps it.

    Attributes
    ----------
    result : FitResult
    reference_id : int
        ``id`` of the session's reference walk it was run against (a new walk hides old results).
    reference_name : str
    c : float
        The C used (given or calibrated).
    seconds : float
        Wall-clock time of the run.
    """

    result: FitResult
    reference_id: int
    reference_name: str
    c: float
    seconds: float


#: How a move of every attribute at once (trace ``dimension`` -1) is named.
ALL_LABEL = f"all {len(VECTOR_NAMES)} attributes"


def attribute_names(dimensions, all_label: str = ALL_LABEL) -> list[str]:
    """The attribute each move changed, by name: ``VECTOR_NAMES[d]``, or ``all_label`` for -1.

    Parameters
    ----------
    dimensions : array_like of int
        A trace's ``dimension`` column: an index into ``VECTOR_NAMES``, or
        :data:`walkfit.fitting.neighbours.ALL_ATTRIBUTES` (-1) for an all-attribute move.
    all_label : str
        Name of an all-attribute move.

    Returns
    -------
    list of str
    """
    out = []
    for d in np.asarray(dimensions, dtype=int).ravel().tolist():
        if d == ALL_ATTRIBUTES:
            out.append(all_label)
        elif 0 <= d < len(VECTOR_NAMES):
            out.append(VECTOR_NAMES[d])
        else:
            raise ValueError(f"dimensions must be in [0, {len(VECTOR_NAMES) - 1}] or "
                             f"{ALL_ATTRIBUTES} (all attributes), got {d}")
    return out


def iteration_caption(result: FitResult, iteration: int) -> str:
    """What iteration ``iteration`` of a run tried, in words: its phase, the attribute, the verdict.

    Parameters
    ----------
    result : FitResult
        A run of :func:`walkfit.fitting.anneal`.
    iteration : int
        In ``[-1, result.nit)``; -1 is the start.

    Returns
    -------
    str
    """
    if not -1 <= iteration < result.nit:
        raise ValueError(f"iteration must be in [-1, {result.nit}), got {iteration}")
    if iteration == -1:
        return "Iteration -1: the start, the default attributes."
    row = result.trace.iloc[iteration]
    name = attribute_names([row["dimension"]])[0]
    if row["phase"] == "local":
        what = f"hill climbing tried the two neighbours along {name}"
    else:
        what = (f"annealing tried a neighbour moving {name}" if name == ALL_LABEL else
                f"annealing tried a neighbour changing {name}")
    verdict = "moved there" if row["accepted"] else "stayed"
    return f"Iteration {iteration}: {what} (ΔE = {row['delta']:+.4g}) and {verdict}."


def vector_units() -> list[str]:
    """The unit of each of the 14 vector components (``'m'``, ``'deg'`` or ``''``)."""
    unit = {}
    for attr in ATTRIBUTES:
        for comp in attr.components:
            unit[comp] = attr.unit
    return [unit[name] for name in VECTOR_NAMES]


def side_by_side_figure(x, ref: ReferenceWalk, *, title=None):
    """The procedural walk of ``x`` (red) beside the reference walk (blue), animated at ~30 fps.

    Parameters
    ----------
    x : array_like, shape (14,)
        Attribute vector.
    ref : ReferenceWalk
        Supplies the skeleton, the phase frames and the blue walk.
    title : str, optional

    Returns
    -------
    plotly.graph_objects.Figure
    """
    positions, _ = generate_positions(np.asarray(x, dtype=float), ref.phase_frames, ref.skeleton)
    parents = ref.skeleton.parents
    return skeleton3d.skeleton_animation(
        [positions, ref.positions], [parents, parents], frame_rate=ref.frame_rate,
        names=["procedural", f"reference {ref.name}"],
        colors=[skeleton3d.PROCEDURAL_COLOUR, skeleton3d.MOCAP_COLOUR],
        offsets=skeleton3d.side_by_side_offsets(2), title=title, uirevision="fit-skeletons")


def fitted_bvh(x, ref: ReferenceWalk) -> str:
    """The procedural walk of ``x`` (one cycle, the reference's skeleton) as BVH text."""
    cycle = generate_cycle(WalkAttributes.from_vector(x), ref.phase_frames, ref.skeleton,
                           frame_rate=ref.frame_rate)
    return write_bvh(cycle)


def result_dict(result: FitResult, ref: ReferenceWalk, record: FitRecord) -> dict:
    """A JSON-ready summary of a run: settings, attributes, values and the per-iteration trace."""
    trace = result.trace
    return {
        "reference": {"name": ref.name, "source": ref.source, "phase_frames": list(ref.phase_frames),
                      "frame_rate": ref.frame_rate},
        "settings": {**{k: (v if isinstance(v, (int, float, str, bool)) or v is None else str(v))
                        for k, v in result.settings.items()}, "c": record.c},
        "x": dict(zip(VECTOR_NAMES, np.asarray(result.x, dtype=float).tolist())),
        "x0": dict(zip(VECTOR_NAMES, np.asarray(result.x0, dtype=float).tolist())),
        "fun": float(result.fun), "fun0": float(result.fun0), "nit": int(result.nit),
        "nfev": int(result.nfev), "n_local": int(result.n_local), "message": result.message,
        "success": bool(result.success), "seconds": record.seconds,
        "trace": {**{col: [None if isinstance(v, float) and not np.isfinite(v) else v
                           for v in trace[col].tolist()]
                     for col in ("phase", "current", "best", "temperature", "accepted", "dimension")},
                  "attribute": attribute_names(trace["dimension"], all_label="all")},
    }
