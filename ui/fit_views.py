"""What the Fit page shows of its runs: the records it keeps, their curves, the walks compared, the downloads.

The session's runs (:class:`FitRecord`, numbered in the order they ran) live in this browser
session's ``st.session_state`` only, in a :class:`RunBook`; nothing of a search is cached across
sessions.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import plotly.graph_objects as go

from walkfit.fitting import ALL_ATTRIBUTES, DEFAULT_WINDOW, FitResult, convergence
from walkfit.mocap import ReferenceWalk, save_bvh
from walkfit.plotting import compare_walks, search_animation
from walkfit.walk import (
    ATTRIBUTES,
    EXTENSION_BY_NAME,
    EXTENSIONS,
    PAPER_MODEL,
    VECTOR_NAMES,
    ModelSpec,
    generate_cycle,
    generate_positions,
)


@dataclass(frozen=True)
class FitRecord:
    """A finished run as the Fit page keeps it.

    Attributes
    ----------
    result : FitResult
    reference_key : str
        :attr:`~walkfit.mocap.ReferenceWalk.fingerprint` of the reference walk it was run
        against (a new walk hides old results).
    reference_name : str
    c : float
        The C used (given or calibrated).
    seconds : float
        Wall-clock time of the run.
    search : plotly.graph_objects.Figure or None
        The run as an animation (:func:`walkfit.plotting.search_animation`), once made.
    model : ModelSpec
        The walk model the run searched (the paper's by default).
    number : int
        The run's number in the session (1, 2, ...), which its label shows.
    group : int or None
        Runs made together by "compare the four schedules" share a group number.
    """

    result: FitResult
    reference_key: str
    reference_name: str
    c: float
    seconds: float
    search: go.Figure | None = None
    model: ModelSpec = PAPER_MODEL
    number: int = 1
    group: int | None = None

    @property
    def is_annealing(self) -> bool:
        """Whether the run is simulated annealing (else the least-squares fit)."""
        return self.result.settings["method"] == "anneal"

    @property
    def label(self) -> str:
        """How charts and lists name the run: its number, method and settings in words.

        Examples: ``'#3 annealing, power, T0 400, C 2000, seed 0'``,
        ``'#4 least squares, seed 0, + torso lean'``.
        """
        settings = self.result.settings
        seed = settings.get("seed")
        parts = ([f"annealing, {settings['schedule']}", f"T0 {settings['t0']:g}", f"C {self.c:.4g}"]
                 if self.is_annealing else ["least squares"])
        parts.append(f"seed {seed}" if seed is not None else "unseeded")
        if not self.model.is_paper:
            parts.append("+ " + ", ".join(model_label(name) for name in self.model.extensions))
        return f"#{self.number} " + ", ".join(parts)

    def curve(self) -> np.ndarray:
        """The objective curve the runs chart draws: the current objective per iteration of an
        annealing run (the paper's curves), the best so far of a least-squares fit (whose
        current values include its trial steps)."""
        column = "current" if self.is_annealing else "best"
        return self.result.trace[column].to_numpy(dtype=float)


#: The most runs a session keeps; the oldest goes first.
MAX_RUNS = 16


class RunBook:
    """The session's runs, in the order they ran, and the one the page shows in detail.

    Examples
    --------
    >>> book = RunBook()
    >>> book.next_number, book.shown is None
    (1, True)
    """

    def __init__(self):
        self.runs: list[FitRecord] = []
        self.shown_number: int | None = None
        self._next = 1
        self._next_group = 1

    @property
    def next_number(self) -> int:
        """The number the next run gets."""
        return self._next

    def new_group(self) -> int:
        """A fresh group number for runs made together."""
        self._next_group += 1
        return self._next_group - 1

    def add(self, record: FitRecord) -> FitRecord:
        """Keep ``record`` (numbered by :attr:`next_number`), show it, drop the oldest beyond
        :data:`MAX_RUNS`; returns it as kept."""
        from dataclasses import replace

        record = replace(record, number=self._next)
        self._next += 1
        self.runs = [*self.runs, record][-MAX_RUNS:]
        self.shown_number = record.number
        return record

    def of_reference(self, reference_key: str) -> list[FitRecord]:
        """The runs made against the reference walk with this fingerprint."""
        return [r for r in self.runs if r.reference_key == reference_key]

    def get(self, number: int) -> FitRecord:
        """The run numbered ``number``."""
        for record in self.runs:
            if record.number == number:
                return record
        raise KeyError(f"no run #{number} in this session")

    def remove(self, number: int) -> None:
        """Forget run ``number`` (the one shown becomes the latest left)."""
        self.runs = [r for r in self.runs if r.number != number]
        if self.shown_number == number:
            self.shown_number = self.runs[-1].number if self.runs else None

    def clear(self) -> None:
        """Forget every run."""
        self.runs, self.shown_number = [], None

    @property
    def shown(self) -> FitRecord | None:
        """The run shown in detail, or None."""
        return None if self.shown_number is None else self.get(self.shown_number)

    def set_search(self, number: int, figure) -> None:
        """Keep run ``number``'s search animation, once made (only the shown run's is kept)."""
        from dataclasses import replace

        self.runs = [replace(r, search=figure) if r.number == number else replace(r, search=None)
                     for r in self.runs]

    def last_group(self, reference_key: str) -> list[FitRecord]:
        """The runs of the latest "compare the four schedules" on that reference walk (may be empty)."""
        groups = [r.group for r in self.of_reference(reference_key) if r.group is not None]
        return [] if not groups else [r for r in self.of_reference(reference_key) if r.group == groups[-1]]


#: Column headers of the runs table (plain words).
RUNS_COLUMNS = ("run", "method", "schedule", "T0", "C", "seed", "model", "best f", "iterations",
                "seconds")


def runs_table(records) -> pd.DataFrame:
    """The runs in a table with plain-word headers :data:`RUNS_COLUMNS`, one row per run."""
    rows = []
    for r in records:
        settings = r.result.settings
        rows.append((f"#{r.number}", "annealing" if r.is_annealing else "least squares",
                     settings.get("schedule", "") if r.is_annealing else "",
                     settings["t0"] if r.is_annealing else None, r.c if r.is_annealing else None,
                     settings.get("seed"), model_description(r.model), r.result.fun, r.result.nit,
                     round(r.seconds, 2)))
    return pd.DataFrame(rows, columns=list(RUNS_COLUMNS))


#: Column headers of the schedules' comparison (plain words; the paper's Table 2 for one seed).
SCHEDULE_COLUMNS = ("schedule", "iterations to converge", "converged value", "best value",
                    "annealing gain (%)")


def convergence_iteration(record: FitRecord, window: int = DEFAULT_WINDOW):
    """Where the run's objective curve converged (paper, section 6, with the window allowed to
    run past the end as in its Table 2), or None."""
    out = convergence(record.result.trace["current"].to_numpy(dtype=float), window=window, truncate=True)
    return out.iteration if out.converged else None


def after_climb(result: FitResult) -> float:
    """The best objective when the hill climb ended (the start's when there was none)."""
    return float(result.trace["best"].iloc[result.n_local - 1]) if result.n_local else float(result.fun0)


def schedules_table(records, window: int = DEFAULT_WINDOW) -> pd.DataFrame:
    """The paper's Table 2 for one seed: per schedule the iterations to converge, the converged
    value, the best value and annealing's gain over the best after the hill climb (%)."""
    rows = []
    for r in records:
        res = r.result
        curve = res.trace["current"].to_numpy(dtype=float)
        k = convergence_iteration(r, window)
        rows.append((res.settings["schedule"], k, None if k is None else float(curve[k]), res.fun,
                     round(100.0 * (1.0 - res.fun / after_climb(res)), 3)))
    return pd.DataFrame(rows, columns=list(SCHEDULE_COLUMNS))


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
        :data:`walkfit.fitting.ALL_ATTRIBUTES` (-1) for an all-attribute move.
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


def compare_figure(x, ref: ReferenceWalk, layout: str, *, phase_frames=None, title=None) -> dict:
    """The procedural walk of ``x`` (red) with the reference walk (blue), animated at ~30 fps.

    Parameters
    ----------
    x : array_like, shape (14,) or (14 + E,)
        Attribute vector, or a full extended one (:meth:`walkfit.walk.ModelSpec.full_vector`).
    ref : ReferenceWalk
        Supplies the skeleton, the phase frames and the blue walk.
    layout : {'overlay', 'side by side'}
        See :func:`walkfit.plotting.compare_walks`.
    phase_frames : PhaseFrames, optional
        Of the procedural walk; default the reference's.
    title : str, optional

    Returns
    -------
    dict
        The figure as a plain dict (``as_dict=True``: built unvalidated, for
        :func:`ui.charts.skeleton_chart`).
    """
    frames = ref.phase_frames if phase_frames is None else phase_frames
    positions, _ = generate_positions(np.asarray(x, dtype=float), frames, ref.skeleton)
    return compare_walks(positions, ref.positions, ref.skeleton.parents, frame_rate=ref.frame_rate,
                         layout=layout, names=("procedural walk", f"reference {ref.name}"), title=title,
                         uirevision=f"fit-skeletons-{layout}", as_dict=True)


def search_figure(result: FitResult, ref: ReferenceWalk, model: ModelSpec = PAPER_MODEL) -> go.Figure:
    """The run as an animation of the best walk so far (:func:`walkfit.plotting.search_animation`)."""
    return search_animation(result, ref, title="The search: the best walk so far (red) over the "
                                                "reference (blue), at K2", model=model)


def fitted_bvh(x, ref: ReferenceWalk, model: ModelSpec = PAPER_MODEL) -> str:
    """The procedural walk of ``x`` (a search vector of ``model``; one cycle, the reference's
    skeleton) as BVH text."""
    cycle = generate_cycle(model.full_vector(x), ref.phase_frames, ref.skeleton, frame_rate=ref.frame_rate)
    return save_bvh(cycle)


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
