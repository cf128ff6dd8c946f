"""The paper's experiment figures (Fig. 8-12), a T0 x C heat map and Table 2 box plots, in plotly.

They draw results and run nothing (the runs are :mod:`walkfit.experiments`'s ``*_runs`` and
``t0_c_grid``). A result may be a :class:`walkfit.fitting.FitResult`, a trace DataFrame (columns
``current``, optionally ``best``, ``temperature``, ``phase``) or a 1-D array of objective values.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
import plotly.graph_objects as go

from walkfit.errors import InputError, InputTypeError
from walkfit.experiments._table2 import PAPER_TABLE2_SCHEDULES
from walkfit.fitting._schedules import SCHEDULES
from walkfit.plotting._colours import MOCAP_COLOUR, PROCEDURAL_COLOUR
from walkfit.plotting._walk2d import side_view
from walkfit.walk._generator import generate_cycle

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
        :attr:`walkfit.experiments.Table2Result.runs` (columns ``clip``, ``local_search``,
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
# Fig. 12: the fitted walk beside the mocap one


def fig12_fitted_walk(reference, x, *, key_frames=("K1_left", "K2_left", "K3_left"),
                      title=None) -> go.Figure:
    """Fig. 12: the fitted walk (red) over the mocap walk (blue), side view at the key frames.

    Parameters
    ----------
    reference : walkfit.mocap.ReferenceWalk
        The mocap walk.
    x : array_like, shape (14,)
        The fitted attribute vector (generated on the reference's skeleton and phase frames).
    key_frames : sequence of str
        Key frames drawn, each in both walks' ``key_frames`` (K1 is frame 0 of both cycles).
    title : str, optional

    Returns
    -------
    plotly.graph_objects.Figure
        A side (sagittal) strobe view (:func:`walkfit.plotting.side_view`): the ground, the
        mocap walk's frames (``'mocap <name> frame <k>'``), then the fitted walk's (``'fitted walk
        frame <k>'``).
    """
    cycle = generate_cycle(np.asarray(x, dtype=float), reference.phase_frames, reference.skeleton,
                           frame_rate=reference.frame_rate)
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
