"""The paper's experiment figures (Fig. 8-12), a T0 x C heat map and Table 2 box plots, in plotly.

Two kinds of functions:

* **runs** (``*_runs``, :func:`t0_c_grid`): run the fits a figure needs on one objective and
  return them (a dict label -> :class:`walkfit.fitting.FitResult`, or a DataFrame). Seeds come
  from one ``seed`` through :func:`walkfit.experiments.table2.derive_seed`, keyed by the setting.
* **figures** (``fig*``, :func:`heatmap_t0_c`, :func:`table2_boxes`): turn results into a
  :class:`plotly.graph_objects.Figure`; they run nothing, so the app and notebooks can draw
  results they already have. A result may be a ``FitResult``, a trace DataFrame (columns
  ``current``, optionally ``best``, ``temperature``, ``phase``) or a 1-D array of objective values.

| paper | runs | figure |
|---|---|---|
| Fig. 8, effect of the iteration count | :func:`iteration_count_runs` | :func:`fig8_iterations` |
| Fig. 9, effect of C | :func:`c_runs` | :func:`fig9_c` |
| Fig. 10, with and without local search | :func:`local_search_runs` | :func:`fig10_local_search` |
| Fig. 11, a failing T0/C pair | :func:`t0_c_grid`, :func:`failing_pair` | :func:`fig11_failure` |
| Fig. 12, the fitted walk and the mocap one | :func:`fitted_walk_measures` | :func:`fig12_fitted_walk` |
| T0 x C heat map | :func:`t0_c_grid` | :func:`heatmap_t0_c` |
| Table 2 spread | :func:`walkfit.experiments.run_table2` | :func:`table2_boxes` |
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
import plotly.graph_objects as go

from walkfit.errors import InputError, InputTypeError
from walkfit.experiments.table2 import PAPER_TABLE2_SCHEDULES, annealing_options, derive_seed
from walkfit.fitting.annealing import DEFAULT_ITERATIONS, DEFAULT_SCHEDULE
from walkfit.fitting.convergence import DEFAULT_WINDOW
from walkfit.fitting.schedules import SCHEDULES
from walkfit.validation import check_integer, check_positive

__all__ = [
    "iteration_count_runs",
    "c_runs",
    "local_search_runs",
    "t0_c_grid",
    "failing_pair",
    "fig8_iterations",
    "fig9_c",
    "fig10_local_search",
    "fig11_failure",
    "fitted_walk_measures",
    "fig12_fitted_walk",
    "heatmap_t0_c",
    "table2_boxes",
]

_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
            "#7f7f7f", "#bcbd22", "#17becf")


# --------------------------------------------------------------------------------------------
# Curves from results


def _curve(name, result) -> dict:
    """``current``, ``best``, ``temperature`` (or None) and ``n_local`` of a result."""
    n_local = 0
    if hasattr(result, "trace") and hasattr(result, "nit"):
        n_local = int(getattr(result, "n_local", 0))
        result = result.trace
    if isinstance(result, pd.DataFrame):
        if "current" not in result:
            raise InputError(f"{name}: a trace needs a 'current' column, got {list(result.columns)}")
        current = result["current"].to_numpy(dtype=float)
        best = result["best"].to_numpy(dtype=float) if "best" in result else None
        temp = result["temperature"].to_numpy(dtype=float) if "temperature" in result else None
        if "phase" in result and not n_local:
            n_local = int((result["phase"] == "local").sum())
    else:
        current = np.asarray(result, dtype=float)
        best = temp = None
    if current.ndim != 1 or current.size == 0:
        raise InputError(f"{name}: expected a non-empty 1-D objective curve, got shape {current.shape}")
    if best is None:
        best = np.minimum.accumulate(current)
    return {"current": current, "best": best, "temperature": temp, "n_local": n_local}


def _curves(name, results) -> dict:
    if not isinstance(results, Mapping):
        raise InputTypeError(f"{name}: expected a mapping label -> result, got {type(results).__name__}")
    if not results:
        raise InputError(f"{name}: expected a non-empty mapping label -> result, got an empty one")
    return {str(k): _curve(f"{name}[{k!r}]", v) for k, v in results.items()}


def _lines(curves, title, *, show_best=False, shade_local=False, log_y=False) -> go.Figure:
    fig = go.Figure()
    for i, (label, c) in enumerate(curves.items()):
        colour = _COLOURS[i % len(_COLOURS)]
        x = np.arange(c["current"].size)
        fig.add_trace(go.Scatter(x=x, y=c["current"], mode="lines", name=label,
                                 line=dict(color=colour, width=1.3)))
        if show_best:
            fig.add_trace(go.Scatter(x=x, y=c["best"], mode="lines", name=f"{label} (best)",
                                     line=dict(color=colour, width=1, dash="dot")))
        if shade_local and c["n_local"] > 0:
            fig.add_vrect(x0=0, x1=c["n_local"], fillcolor=colour, opacity=0.12, line_width=0,
                          annotation_text=f"local search ({c['n_local']} it.)",
                          annotation_position="top left")
    fig.update_layout(title=title, xaxis_title="iteration", yaxis_title="objective f (current)",
                      legend=dict(orientation="h", y=1.02, yanchor="bottom"),
                      margin=dict(l=50, r=20, t=70, b=40))
    if log_y:
        fig.update_yaxes(type="log")
    return fig


# --------------------------------------------------------------------------------------------
# Figures


def fig8_iterations(results, *, log_y=False) -> go.Figure:
    """Fig. 8: the objective curve for several iteration counts.

    Parameters
    ----------
    results : mapping of str to result
        Label (e.g. ``'500 iterations'``) -> FitResult, trace or curve.
    log_y : bool, default False
        Logarithmic objective axis.

    Returns
    -------
    plotly.graph_objects.Figure
        One line per result, named by its label.

    Examples
    --------
    >>> fig = fig8_iterations({'3 iterations': [3.0, 2.0, 1.0], '2 iterations': [3.0, 1.5]})
    >>> [t.name for t in fig.data], len(fig.data[0].x)
    (['3 iterations', '2 iterations'], 3)
    """
    return _lines(_curves("results", results), "Fig. 8: effect of the number of iterations",
                  log_y=log_y)


def fig9_c(results, *, log_y=False) -> go.Figure:
    """Fig. 9: the objective curve for several values of C (larger C: fewer uphill moves).

    Parameters and return as :func:`fig8_iterations` (labels such as ``'C = 2000'``).

    Examples
    --------
    >>> [t.name for t in fig9_c({'C = 1': [2.0, 1.0]}).data]
    ['C = 1']
    """
    return _lines(_curves("results", results), "Fig. 9: effect of the constant C", log_y=log_y)


def fig10_local_search(results, *, log_y=False) -> go.Figure:
    """Fig. 10: with and without local search; the local-search iterations are shaded.

    Parameters and return as :func:`fig8_iterations`; a result's local-search length comes from
    ``FitResult.n_local`` or the trace's ``phase`` column.

    Examples
    --------
    >>> trace = pd.DataFrame({'current': [3.0, 2.0, 1.5, 1.0], 'phase': ['local'] * 2 + ['sa'] * 2})
    >>> fig = fig10_local_search({'with local search': trace, 'without': [3.0, 2.5, 2.0, 1.0]})
    >>> len(fig.data), fig.layout.shapes[0].x1
    (2, 2)
    """
    return _lines(_curves("results", results), "Fig. 10: with and without local search",
                  shade_local=True, log_y=log_y)


def fig11_failure(failing, good=None, *, labels=("failing T0/C", "good T0/C"),
                  log_y=False) -> go.Figure:
    """Fig. 11: a T0/C pair for which the search climbs and never comes back down.

    Parameters
    ----------
    failing : result
        The failing run (FitResult, trace or curve); its temperature, when known, is drawn
        dashed on a second axis.
    good : result, optional
        A run with a good pair, for comparison.
    labels : (str, str)
        Legend names of the two runs.
    log_y : bool, default False
        Logarithmic objective axis.

    Returns
    -------
    plotly.graph_objects.Figure

    Examples
    --------
    >>> fig = fig11_failure([1.0, 2.0, 4.0, 4.0], good=[1.0, 0.8, 0.7, 0.7])
    >>> [t.name for t in fig.data]
    ['failing T0/C', 'good T0/C']
    """
    results = {labels[0]: failing}
    if good is not None:
        results[labels[1]] = good
    curves = _curves("failing", results)
    fig = _lines(curves, "Fig. 11: a failing start temperature / C pair", log_y=log_y)
    temp = curves[labels[0]]["temperature"]
    if temp is not None:
        fig.add_trace(go.Scatter(x=np.arange(temp.size), y=temp, mode="lines",
                                 name=f"{labels[0]}: temperature", yaxis="y2",
                                 line=dict(color="#7f7f7f", width=1, dash="dash")))
        fig.update_layout(yaxis2=dict(title="temperature T", overlaying="y", side="right",
                                      showgrid=False, rangemode="tozero"))
    return fig


def heatmap_t0_c(grid: pd.DataFrame, value: str = "final_value", *, log_colour=True) -> go.Figure:
    """Heat map of a value over start temperature (rows) and C (columns), mean over runs.

    Parameters
    ----------
    grid : pandas.DataFrame
        Output of :func:`t0_c_grid` (columns ``t0``, ``c`` and ``value``).
    value : str, default 'final_value'
        Column to show (``'final_value'``, ``'best_value'``, ``'converged_value'``,
        ``'iterations_to_converge'``).
    log_colour : bool, default True
        Colour by log10 of the value (objective values span decades); the hover shows the value.

    Returns
    -------
    plotly.graph_objects.Figure
        One heat map trace, ``z`` of shape (len(t0s), len(cs)).

    Examples
    --------
    >>> g = pd.DataFrame({'t0': [1, 1, 10, 10], 'c': [5, 50, 5, 50], 'final_value': [1., 2., 3., 4.]})
    >>> fig = heatmap_t0_c(g, log_colour=False)
    >>> np.asarray(fig.data[0].z).tolist()
    [[1.0, 2.0], [3.0, 4.0]]
    """
    for col in ("t0", "c", value):
        if col not in grid:
            raise InputError(f"grid needs a column {col!r}, got {list(grid.columns)}")
    table = grid.pivot_table(index="t0", columns="c", values=value, aggfunc="mean").sort_index()
    table = table.sort_index(axis=1)
    z = table.to_numpy(dtype=float)
    shown = np.log10(np.where(z > 0, z, np.nan)) if log_colour else z
    fig = go.Figure(go.Heatmap(
        z=shown, x=[f"{c:g}" for c in table.columns],
        y=[f"{t:g}" for t in table.index], customdata=z, colorscale="Viridis",
        colorbar=dict(title=f"log10 {value}" if log_colour else value),
        hovertemplate="T0=%{y}<br>C=%{x}<br>" + value + "=%{customdata:.4g}<extra></extra>",
    ))
    fig.update_layout(title=f"{value} over start temperature T0 and C (mean over runs)",
                      xaxis_title="C", yaxis_title="start temperature T0",
                      xaxis_type="category", yaxis_type="category",
                      margin=dict(l=60, r=20, t=60, b=40))
    return fig


def table2_boxes(runs: pd.DataFrame, value: str = "iterations_to_converge") -> go.Figure:
    """Box plots of Table 2's runs: one box per cell, grouped by clip, one colour per setting.

    Parameters
    ----------
    runs : pandas.DataFrame
        :attr:`walkfit.experiments.table2.Table2Result.runs` (columns ``clip``, ``local_search``,
        ``schedule`` and ``value``).
    value : str, default 'iterations_to_converge'
        Column to show (or ``'converged_value'``, ``'best_value'``).

    Returns
    -------
    plotly.graph_objects.Figure
        One box trace per setting (``'LS yes, power'`` ...), ``x`` = clip.

    Examples
    --------
    >>> runs = pd.DataFrame({'clip': ['a', 'a', 'b', 'b'], 'local_search': [True, False] * 2,
    ...                      'schedule': ['cos'] * 4, 'iterations_to_converge': [1., 2., 3., 4.]})
    >>> [t.name for t in table2_boxes(runs).data]
    ['LS yes, cos', 'LS no, cos']
    """
    for col in ("clip", "local_search", "schedule", value):
        if col not in runs:
            raise InputError(f"runs needs a column {col!r}, got {list(runs.columns)}")
    fig = go.Figure()
    settings = runs[["local_search", "schedule"]].drop_duplicates()
    settings = sorted(settings.itertuples(index=False),
                      key=lambda r: (not r.local_search, _schedule_rank(r.schedule)))
    for i, (with_local_search, sched) in enumerate(settings):
        part = runs[(runs["local_search"] == with_local_search) & (runs["schedule"] == sched)]
        fig.add_trace(go.Box(x=part["clip"], y=part[value],
                             name=f"LS {'yes' if with_local_search else 'no'}, {sched}",
                             marker_color=_COLOURS[i % len(_COLOURS)], boxpoints="all",
                             jitter=0.3, pointpos=0))
    fig.update_layout(boxmode="group", title=f"Table 2 runs: {value}", xaxis_title="clip",
                      yaxis_title=value, margin=dict(l=50, r=20, t=60, b=40))
    return fig


def _schedule_rank(name) -> int:
    """Table 2's order of schedules: the paper's, then walkfit's others, then unknown names."""
    if name in PAPER_TABLE2_SCHEDULES:
        return PAPER_TABLE2_SCHEDULES.index(name)
    if name in SCHEDULES:
        return len(PAPER_TABLE2_SCHEDULES) + SCHEDULES.index(name)
    return len(PAPER_TABLE2_SCHEDULES) + len(SCHEDULES)


# --------------------------------------------------------------------------------------------
# Runs


def iteration_count_runs(objective, x0, counts=(200, 500, 700, 1000), *, schedule=DEFAULT_SCHEDULE,
                         t0=None, c=None, local_search=False, seed=0) -> dict:
    """Fig. 8's runs: one annealing run per iteration count.

    Parameters
    ----------
    objective : callable
        ``(B, 14) -> (B,)`` objective (e.g. :class:`walkfit.fitting.WalkObjective`).
    x0 : array_like, shape (14,)
        Start vector.
    counts : sequence of int
        Iteration counts, each >= 2.
    schedule : str, default 'power'
    t0, c : float or None
        Start temperature and C (None: :func:`walkfit.fitting.anneal`'s defaults).
    local_search : bool, default False
    seed : int, default 0
        Master seed; a count's run seed is ``derive_seed(seed, 'fig8', count)``.

    Returns
    -------
    dict of str to FitResult
        ``'{n} iterations'`` -> result.
    """
    from walkfit.fitting import anneal

    out = {}
    for n in counts:
        n = check_integer(n, "counts", min_val=2)
        out[f"{n} iterations"] = anneal(objective, x0, schedule=schedule, iterations=n,
                                        local_search=local_search,
                                        seed=derive_seed(seed, "fig8", n), **annealing_options(t0, c))
    return out


def c_runs(objective, x0, cs, *, iterations=DEFAULT_ITERATIONS, schedule=DEFAULT_SCHEDULE, t0=None,
           local_search=False, neighbour=None, seed=0) -> dict:
    """Fig. 9's runs: one annealing run per value of C.

    Parameters
    ----------
    objective, x0, schedule, t0, local_search
        As :func:`iteration_count_runs`.
    cs : sequence of float
        Values of C, each > 0.
    iterations : int, default 1000
    neighbour : {'mixed', 'one-attribute'}, optional
        Simulated annealing's neighbour (default: ``anneal``'s, ``'mixed'``).
    seed : int, default 0
        Master seed.

    Returns
    -------
    dict of str to FitResult
        ``'C = {c:g}'`` -> result; run seed ``derive_seed(seed, 'fig9', str(c))``.
    """
    from walkfit.fitting import anneal

    out = {}
    for c in cs:
        c = check_positive(c, "cs")
        out[f"C = {c:g}"] = anneal(objective, x0, schedule=schedule, iterations=iterations,
                                   local_search=local_search, seed=derive_seed(seed, "fig9", f"{c:g}"),
                                   **annealing_options(t0, c, neighbour))
    return out


def local_search_runs(objective, x0, *, iterations=DEFAULT_ITERATIONS, schedule=DEFAULT_SCHEDULE,
                      t0=None, c=None, neighbour=None, seed=0) -> dict:
    """Fig. 10's runs: the same seed with and without local search.

    Parameters
    ----------
    objective, x0, schedule, t0, c
        As :func:`iteration_count_runs`.
    iterations : int, default 1000
        The budget of both runs (local search included, as in the paper's Fig. 10).
    neighbour : {'mixed', 'one-attribute'}, optional
        As :func:`c_runs`.
    seed : int, default 0
        Master seed; both runs use ``derive_seed(seed, 'fig10')``.

    Returns
    -------
    dict of str to FitResult
        ``'with local search'``, ``'without local search'``.
    """
    from walkfit.fitting import anneal

    run_seed = derive_seed(seed, "fig10")
    return {
        label: anneal(objective, x0, schedule=schedule, iterations=iterations,
                      local_search=with_local_search, seed=run_seed,
                      **annealing_options(t0, c, neighbour))
        for label, with_local_search in (("with local search", True),
                                         ("without local search", False))
    }


def t0_c_grid(objective, x0, t0s, cs, *, runs=3, iterations=DEFAULT_ITERATIONS,
              schedule=DEFAULT_SCHEDULE, local_search=False, window=DEFAULT_WINDOW, neighbour=None,
              seed=0, progress=None) -> pd.DataFrame:
    """Runs over a T0 x C grid, ``runs`` batched chains per pair; one row per run.

    Parameters
    ----------
    objective, x0
        As :func:`iteration_count_runs`.
    t0s, cs : sequence of float
        Start temperatures and C values, each > 0.
    runs : int, default 3
    iterations : int, default 1000
    schedule : str, default 'power'
    local_search : bool, default False
    window : int, default 200
        Convergence window for ``iterations_to_converge`` / ``converged_value``.
    neighbour : {'mixed', 'one-attribute'}, optional
        As :func:`c_runs`.
    seed : int, default 0
        Master seed; run seeds ``derive_seed(seed, 't0c', str(t0), str(c), k)``.
    progress : callable or None
        ``progress(done, total)`` after each pair.

    Returns
    -------
    pandas.DataFrame
        Columns ``t0, c, run, seed, start_value, final_value, best_value, max_value,
        iterations_to_converge, converged_value``.
    """
    from walkfit.experiments.table2 import convergence_point
    from walkfit.fitting import anneal_chains

    runs = check_integer(runs, "runs", min_val=1)
    for name, values in (("t0s", t0s), ("cs", cs)):
        if len(values) == 0:
            raise InputError(f"{name} must be a non-empty sequence of positive numbers, got none")
        for value in values:
            check_positive(value, name)
    rows = []
    total, done = len(t0s) * len(cs), 0
    for t0 in t0s:
        for c in cs:
            seeds = [derive_seed(seed, "t0c", f"{t0:g}", f"{c:g}", k) for k in range(runs)]
            results = anneal_chains(objective, x0, seeds=seeds, schedule=schedule,
                                    iterations=iterations, local_search=local_search,
                                    **annealing_options(t0, c, neighbour))
            for k, (run_seed, r) in enumerate(zip(seeds, results)):
                cur = r.trace["current"].to_numpy(dtype=float)
                to_converge, val = convergence_point(cur, window)
                rows.append({"t0": float(t0), "c": float(c), "run": k, "seed": run_seed,
                             "start_value": float(r.fun0), "final_value": float(cur[-1]),
                             "best_value": float(r.fun), "max_value": float(cur.max()),
                             "iterations_to_converge": to_converge, "converged_value": val})
            done += 1
            if progress is not None:
                progress(done, total)
    return pd.DataFrame(rows)


def failing_pair(grid: pd.DataFrame) -> tuple[float, float]:
    """The T0/C pair whose runs end worst relative to where they started (Fig. 11's example).

    The score is the mean over runs of ``final_value / start_value``: above 1 means the search
    climbed and did not come back down.

    Examples
    --------
    >>> g = pd.DataFrame({'t0': [1., 1., 9.], 'c': [2., 3., 2.], 'start_value': [1., 1., 1.],
    ...                   'final_value': [0.5, 3.0, 0.9]})
    >>> failing_pair(g)
    (1.0, 3.0)
    """
    score = (grid["final_value"] / grid["start_value"]).groupby([grid["t0"], grid["c"]]).mean()
    t0, c = score.idxmax()
    return float(t0), float(c)


# --------------------------------------------------------------------------------------------
# Fig. 12: the fitted walk beside the mocap one


def _cycle_of(reference, x):
    """The procedural gait cycle of ``x`` on the reference's skeleton and phase frames."""
    from walkfit.generator import generate_cycle

    return generate_cycle(np.asarray(x, dtype=float), reference.phase_frames, reference.skeleton,
                          frame_rate=reference.frame_rate)


def fitted_walk_measures(objective, vectors) -> pd.DataFrame:
    """Fig. 12 in numbers: how close the walks of some vectors come to the mocap walk.

    Parameters
    ----------
    objective : walkfit.fitting.WalkObjective
        The fit's objective; its ``reference`` is the mocap walk.
    vectors : mapping of str to array_like, shape (14,)
        Label -> attribute vector (e.g. ``{'default': x0, 'fitted': result.x}``).

    Returns
    -------
    pandas.DataFrame
        One row per quantity: the objective (m²), the RMS position error per joint group and
        over all joints (cm, :meth:`walkfit.fitting.WalkObjective.rms_cm`), then the step length
        (m), the forward angle (rear leg at K2), the backward angle (front leg at K3) and the arm
        swing (degrees) measured on each walk (:func:`walkfit.measures.measure_key_frames`).
        Columns ``quantity, unit, mocap`` (NaN for the objective and the errors) and one per
        label.

    Examples
    --------
    >>> from walkfit.fitting import WalkObjective
    >>> from walkfit.fitting.synthetic import synthetic_reference
    >>> f = WalkObjective(synthetic_reference(seed=1))
    >>> t = fitted_walk_measures(f, {'hidden': f.reference.hidden_vector})
    >>> bool(t.loc[t['quantity'] == 'RMS error: all', 'hidden'].item() < 1e-6)
    True
    """
    from walkfit.measures import measure_key_frames

    reference = objective.reference
    vectors = {label: np.asarray(x, dtype=float) for label, x in vectors.items()}
    rms = {label: objective.rms_cm(x) for label, x in vectors.items()}
    rows = [{"quantity": "objective", "unit": "m²", "mocap": float("nan"),
             **{label: float(objective(x[None, :])[0]) for label, x in vectors.items()}}]
    rows += [{"quantity": f"RMS error: {group}", "unit": "cm", "mocap": float("nan"),
              **{label: float(rms[label][group]) for label in vectors}}
             for group in next(iter(rms.values())).index]
    walks = {"mocap": measure_key_frames(reference.positions, reference.key_frames)}
    for label, x in vectors.items():
        cycle = _cycle_of(reference, x)
        walks[label] = measure_key_frames(cycle.positions, cycle.key_frames)
    for quantity, unit in (("step_length", "m"), ("forward_angle", "deg"),
                           ("backward_angle", "deg"), ("arm_swing", "deg")):
        rows.append({"quantity": quantity.replace("_", " "), "unit": unit,
                     **{label: float(getattr(m, quantity)) for label, m in walks.items()}})
    return pd.DataFrame(rows, columns=["quantity", "unit", "mocap", *vectors])


def fig12_fitted_walk(reference, x, *, key_frames=("K1_left", "K2_left", "K3_left"),
                      title=None) -> go.Figure:
    """Fig. 12: the fitted walk (red) over the mocap walk (blue), side view at the key frames.

    Parameters
    ----------
    reference : walkfit.reference.ReferenceWalk
        The mocap walk.
    x : array_like, shape (14,)
        The fitted attribute vector (generated on the reference's skeleton and phase frames).
    key_frames : sequence of str
        Key frames drawn, each in both walks' ``key_frames`` (K1 is frame 0 of both cycles).
    title : str, optional

    Returns
    -------
    plotly.graph_objects.Figure
        A side (sagittal) strobe view (:func:`walkfit.plotting.walk2d.side_view`): the ground, the
        mocap walk's frames (``'mocap <name> frame <k>'``), then the fitted walk's (``'fitted walk
        frame <k>'``).
    """
    from walkfit.plotting import MOCAP_COLOUR, PROCEDURAL_COLOUR
    from walkfit.plotting.walk2d import side_view

    cycle = _cycle_of(reference, x)
    frames = {}
    for label, walk_frames in (("mocap", reference.key_frames), ("fitted", cycle.key_frames)):
        known = {"K1_left": 0, **walk_frames}
        missing = [k for k in key_frames if k not in known]
        if missing:
            raise InputError(f"key_frames: {', '.join(missing)} not among the {label} walk's key "
                             f"frames {sorted(known)}")
        frames[label] = [int(known[k]) for k in key_frames]
    fig = side_view(reference.positions, reference.skeleton.parents, frames["mocap"],
                    color=MOCAP_COLOUR, name=f"mocap {reference.name}", fade=False,
                    title=title or f"Fig. 12: the fitted walk over the mocap walk {reference.name} "
                                   f"({', '.join(key_frames)})")
    fitted = side_view(cycle.positions, reference.skeleton.parents, frames["fitted"],
                       color=PROCEDURAL_COLOUR, name="fitted walk", fade=False)
    fig.add_traces(list(fitted.data)[1:])   # its own ground line is the mocap walk's
    return fig
