"""Plotly figures of the search: cooling schedules, acceptance probability, objective curves.

Every function takes plain arrays (or mappings of them) and returns a :class:`plotly.graph_objects.Figure`;
nothing here runs an optimiser or imports Streamlit, so notebooks and the app draw the same
pictures. Each figure sets ``layout.uirevision`` (the ``uirevision`` argument) so that a viewer's
zoom and legend choices survive when the figure is redrawn with new data.

Functions
---------
schedules_figure
    Temperature against iteration for several cooling schedules.
acceptance_figure
    :func:`walkfit.fitting.acceptance_probability`, the chance that simulated annealing
    accepts a worse neighbour, over the iterations of each schedule.
objective_figure
    Current and best objective value per iteration, with the temperature on a second axis.
joint_group_error_figure
    Error per joint group (head, elbows, wrists, ankles, feet), optionally for two walks.
attribute_comparison_figure
    Fitted against default (and, for synthetic targets, hidden) attribute values, each placed
    inside its allowed range.
peers_figure
    Final objective of every peer run, per clip.
race_figure
    The race's anytime curves (:mod:`walkfit.experiments._race`), one panel per clip.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import plotly.graph_objects as go

from walkfit.errors import InputError
from walkfit.fitting._annealing import acceptance_probability
from walkfit.plotting._colours import MOCAP_COLOUR, MUTED_COLOUR, PROCEDURAL_COLOUR
from walkfit.plotting._colours import SERIES_COLOURS as _SCHEDULE_COLOURS


def _as_curve(name, values) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if arr.ndim != 1 or arr.size == 0:
        raise InputError(f"{name}: expected a non-empty 1-D array, got shape {arr.shape}")
    return arr


def _check_mapping(name, curves) -> dict[str, np.ndarray]:
    if not isinstance(curves, Mapping) or len(curves) == 0:
        raise InputError(f"{name}: expected a non-empty mapping of name -> 1-D array, "
                         f"got {type(curves).__name__}")
    return {str(key): _as_curve(f"{name}[{key!r}]", val) for key, val in curves.items()}


def schedules_figure(temperatures, *, title="Cooling schedules", uirevision="schedules") -> go.Figure:
    """Temperature against iteration, one line per schedule.

    Parameters
    ----------
    temperatures : mapping of str to array_like, each of shape (n,)
        Schedule name -> temperature at iterations ``0 .. n-1``.
    title : str
        Figure title.
    uirevision : str
        Kept in ``layout.uirevision`` so zoom survives a redraw.

    Returns
    -------
    plotly.graph_objects.Figure
        One ``Scatter`` line per schedule, x = iteration, y = temperature.

    Examples
    --------
    >>> fig = schedules_figure({"linear": [400.0, 200.0, 0.0], "cos": [400.0, 200.0, 0.0]})
    >>> [trace.name for trace in fig.data]
    ['linear', 'cos']
    >>> fig.layout.yaxis.title.text
    'temperature T'
    """
    curves = _check_mapping("temperatures", temperatures)
    fig = go.Figure()
    for i, (name, temps) in enumerate(curves.items()):
        fig.add_trace(go.Scatter(x=np.arange(temps.size), y=temps, mode="lines", name=name,
                                 line=dict(color=_SCHEDULE_COLOURS[i % len(_SCHEDULE_COLOURS)], width=2)))
    fig.update_layout(title=title, xaxis_title="iteration i", yaxis_title="temperature T",
                      uirevision=uirevision, legend=dict(orientation="h", y=1.02, yanchor="bottom"),
                      margin=dict(l=50, r=20, t=60, b=40))
    return fig


def acceptance_figure(temperatures, delta_e, c, *, uirevision="acceptance") -> go.Figure:
    """``exp(-C dE / T_i)`` over the iterations ``i`` of each schedule, for one fixed ``dE``.

    Parameters
    ----------
    temperatures : mapping of str to array_like, each of shape (n,)
        Schedule name -> temperature per iteration.
    delta_e : float
        How much worse the proposed neighbour is (``> 0`` for an interesting picture).
    c : float
        The constant C (>= 0).
    uirevision : str
        Kept in ``layout.uirevision``.

    Returns
    -------
    plotly.graph_objects.Figure
        One line per schedule, y in [0, 1].

    Examples
    --------
    >>> fig = acceptance_figure({"linear": [2.0, 1.0, 0.0]}, delta_e=0.01, c=100.0)
    >>> np.round(fig.data[0].y, 3).tolist()
    [0.607, 0.368, 0.0]
    """
    curves = _check_mapping("temperatures", temperatures)
    de = float(delta_e)
    if not np.isfinite(de):
        raise InputError(f"delta_e must be finite, got {delta_e!r}")
    fig = go.Figure()
    for i, (name, temps) in enumerate(curves.items()):
        fig.add_trace(go.Scatter(x=np.arange(temps.size), y=acceptance_probability(de, c, temps),
                                 mode="lines", name=name,
                                 line=dict(color=_SCHEDULE_COLOURS[i % len(_SCHEDULE_COLOURS)], width=2)))
    fig.update_layout(title=f"Acceptance probability exp(-C·ΔE/T) for ΔE = {de:g}, C = {float(c):g}",
                      xaxis_title="iteration i", yaxis_title="probability of accepting",
                      yaxis_range=[0, 1.05], uirevision=uirevision,
                      legend=dict(orientation="h", y=1.02, yanchor="bottom"),
                      margin=dict(l=50, r=20, t=60, b=40))
    return fig


def objective_figure(current, best=None, temperature=None, *, iteration=None, local_search_end=None,
                     uirevision="objective") -> go.Figure:
    """Objective value per iteration (current and best so far), temperature on a second axis.

    Parameters
    ----------
    current : array_like, shape (n,)
        Objective of the current walk after each iteration.
    best : array_like of shape (n,), optional
        Best objective so far; computed as the running minimum of ``current`` when omitted.
    temperature : array_like of shape (n,), optional
        Temperature per iteration, drawn dashed on the right axis; NaN (e.g. during local
        search, which has no temperature) leaves a gap.
    iteration : int, optional
        Marks one iteration with a vertical line (the replay slider's position).
    local_search_end : int, optional
        Iteration where hill climbing ended and annealing began; shaded.
    uirevision : str
        Kept in ``layout.uirevision``.

    Returns
    -------
    plotly.graph_objects.Figure
        Traces named ``'current'``, ``'best'`` and, with ``temperature``, ``'temperature'``.

    Examples
    --------
    >>> fig = objective_figure([3.0, 2.0, 2.5, 1.0], temperature=[3, 2, 1, 0])
    >>> [trace.name for trace in fig.data]
    ['current', 'best', 'temperature']
    >>> np.asarray(fig.data[1].y).tolist()
    [3.0, 2.0, 2.0, 1.0]
    """
    cur = _as_curve("current", current)
    best_arr = np.minimum.accumulate(cur) if best is None else _as_curve("best", best)
    if best_arr.shape != cur.shape:
        raise InputError(f"best must have the shape of current {cur.shape}, got {best_arr.shape}")
    x = np.arange(cur.size)
    fig = go.Figure()
    fig.add_trace(go.Scatter(x=x, y=cur, mode="lines", name="current",
                             line=dict(color=PROCEDURAL_COLOUR, width=1)))
    fig.add_trace(go.Scatter(x=x, y=best_arr, mode="lines", name="best",
                             line=dict(color="black", width=2)))
    if temperature is not None:
        temps = _as_curve("temperature", temperature)
        if temps.shape != cur.shape:
            raise InputError(f"temperature must have the shape of current {cur.shape}, got {temps.shape}")
        if np.any(np.isfinite(temps)):
            fig.add_trace(go.Scatter(x=x, y=temps, mode="lines", name="temperature", yaxis="y2",
                                     line=dict(color="#7f7f7f", width=1, dash="dash")))
            top = float(np.nanmax(temps))
            fig.update_layout(yaxis2=dict(title="temperature T", overlaying="y", side="right",
                                          showgrid=False, range=[0.0, 1.05 * max(top, 1e-12)]))
    if local_search_end is not None:
        end = int(local_search_end)
        if not 0 <= end <= cur.size:
            raise InputError(f"local_search_end must be in [0, {cur.size}], got {local_search_end!r}")
        if end > 0:
            fig.add_vrect(x0=0, x1=end, fillcolor="#bcbd22", opacity=0.15, line_width=0,
                          annotation_text="hill climbing", annotation_position="top left")
    if iteration is not None:
        k = int(iteration)
        if not 0 <= k < cur.size:
            raise InputError(f"iteration must be in [0, {cur.size - 1}], got {iteration!r}")
        fig.add_vline(x=k, line=dict(color="#17becf", width=2))
    fig.update_layout(title="Objective f (metres², weighted) per iteration", xaxis_title="iteration",
                      yaxis_title="objective f", uirevision=uirevision,
                      yaxis_range=robust_range([best_arr], [cur]),
                      legend=dict(orientation="h", y=1.02, yanchor="bottom"),
                      margin=dict(l=50, r=60, t=60, b=40))
    return fig


#: Share of a wandering curve's values (the current objective) that :func:`robust_range` keeps
#: inside the y axis; the rest, a few trial steps far uphill, run off the top.
ROBUST_SHARE = 0.98
#: How far above the kept curves (as a share of their span) :func:`robust_range` lets a wandering
#: curve stretch the axis.
HEADROOM = 0.5


def robust_range(kept, wandering=()) -> list[float]:
    """A y range that holds every value of the curves ``kept`` and most of ``wandering``.

    The least-squares fit's trial steps (and SA's rare far-uphill walks) put a few values of the
    current objective tens of times above the rest; an axis stretched to hold them flattens the
    curve that matters. The range holds all of ``kept`` (e.g. the best so far) and the
    :data:`ROBUST_SHARE` quantile of ``wandering``, but reaches at most :data:`HEADROOM` times
    the span of ``kept`` above it; a 5 % margin is added. NaN and infinite values are left out.

    Examples
    --------
    >>> robust_range([[1.0, 0.5]], [[1.0, 86.0] + [0.6] * 98])
    [0.475, 1.025]
    >>> robust_range([[1.0, 0.5]], [[4.9, 1.9, 0.6, 0.5]])
    [0.4625, 1.2875]
    """
    def finite(curves):
        values = [np.asarray(c, dtype=float).ravel() for c in curves]
        values = np.concatenate(values) if values else np.zeros(0)
        return values[np.isfinite(values)]

    sure, loose = finite(kept), finite(wandering)
    if sure.size == 0 and loose.size == 0:
        return [0.0, 1.0]
    low = min(sure.min() if sure.size else np.inf, loose.min() if loose.size else np.inf)
    high = max(sure.max() if sure.size else -np.inf,
               np.quantile(loose, ROBUST_SHARE) if loose.size else -np.inf)
    if sure.size:
        high = min(high, sure.max() + HEADROOM * (sure.max() - sure.min()))
    pad = 0.05 * max(high - low, abs(high) * 1e-6, 1e-12)
    return [float(low - pad), float(high + pad)]


def runs_figure(curves, *, temperatures=None, marks=None, local_search_end=None,
                uirevision="runs") -> go.Figure:
    """Several runs' objective curves overlaid, each labelled; optionally their temperatures.

    Parameters
    ----------
    curves : mapping of str to array_like, each of shape (n_k,)
        Run label -> its objective per iteration (the current objective of an annealing run,
        the best so far of a least-squares fit). Drawn in :data:`SERIES_COLOURS` order. An empty
        mapping gives the empty axes, marked "no run yet".
    temperatures : mapping of str to array_like, optional
        Run label -> temperature per iteration (NaN where there is none), dashed in the run's
        colour on a second y axis "temperature T". Labels must be among ``curves``'.
    marks : mapping of str to int or None, optional
        Run label -> an iteration to mark on its curve (e.g. where it converged); None marks none.
    local_search_end : int, optional
        Where the runs' shared hill climb ended: shaded, and the y range fitted to the
        iterations after it (annealing's part, which the climb's fall would flatten).
    uirevision : str
        Kept in ``layout.uirevision``.

    Returns
    -------
    plotly.graph_objects.Figure
        One line per run named by its label, then (with ``temperatures``) one named
        ``label + ' · T'`` per run, then (with ``marks``) one marker trace named
        ``label + ' · converged'`` per marked run (the legend lists the runs only). The y range is
        :func:`robust_range` of the curves (after ``local_search_end``).

    Examples
    --------
    >>> fig = runs_figure({"linear": [3.0, 2.0, 1.0], "cos": [3.0, 1.5, 1.2]},
    ...                   temperatures={"linear": [2.0, 1.0, 0.0], "cos": [2.0, 1.5, 0.0]},
    ...                   marks={"linear": 2, "cos": None})
    >>> [t.name for t in fig.data]
    ['linear', 'cos', 'linear · T', 'cos · T', 'linear · converged']
    >>> fig.layout.yaxis2.title.text
    'temperature T'
    """
    lines = {} if isinstance(curves, Mapping) and not curves else _check_mapping("curves", curves)
    colour = {name: _SCHEDULE_COLOURS[i % len(_SCHEDULE_COLOURS)] for i, name in enumerate(lines)}
    fig = go.Figure()
    for name, values in lines.items():
        fig.add_trace(go.Scatter(x=np.arange(values.size), y=values, mode="lines", name=name,
                                 line=dict(color=colour[name], width=2)))
    temps = {} if temperatures is None else _check_mapping("temperatures", temperatures)
    _add_temperatures(fig, lines, temps, colour)
    _add_marks(fig, lines, {} if marks is None else dict(marks), colour)
    start = _shade_local_search(fig, lines, local_search_end)
    if not lines:
        fig.add_annotation(text="no run yet", showarrow=False, xref="paper", yref="paper", x=0.5, y=0.5,
                           font=dict(size=16, color=MUTED_COLOUR))
    fig.update_layout(title="Objective f per iteration, run by run", xaxis_title="iteration",
                      yaxis_title="objective f", uirevision=uirevision,
                      yaxis_range=robust_range([], [v[start:] for v in lines.values()]),
                      legend=dict(orientation="h", y=1.02, yanchor="bottom", x=0),
                      margin=dict(l=50, r=60 if temps else 20, t=80, b=40))
    return fig


def _add_temperatures(fig: go.Figure, lines: dict, temps: dict, colour: dict) -> None:
    """:func:`runs_figure`'s temperatures: dashed, on a second y axis."""
    for name, values in temps.items():
        if name not in lines:
            raise InputError(f"temperatures[{name!r}] names no curve; curves are {list(lines)}")
        fig.add_trace(go.Scatter(x=np.arange(values.size), y=values, mode="lines", name=f"{name} · T",
                                 yaxis="y2", line=dict(color=colour[name], width=1, dash="dash"),
                                 showlegend=False, hovertemplate=f"{name}: T = %{{y:.4g}}<extra></extra>"))
    if temps:
        top = max(float(np.nanmax(v)) if np.isfinite(v).any() else 0.0 for v in temps.values())
        fig.update_layout(yaxis2=dict(title="temperature T", overlaying="y", side="right",
                                      showgrid=False, range=[0.0, 1.05 * max(top, 1e-12)]))


def _add_marks(fig: go.Figure, lines: dict, marks: dict, colour: dict) -> None:
    """:func:`runs_figure`'s marks: a diamond on each marked run's curve."""
    for name, k in marks.items():
        if k is None:
            continue
        if name not in lines:
            raise InputError(f"marks[{name!r}] names no curve; curves are {list(lines)}")
        k = int(k)
        if not 0 <= k < lines[name].size:
            raise InputError(f"marks[{name!r}] must be in [0, {lines[name].size - 1}], got {k}")
        fig.add_trace(go.Scatter(x=[k], y=[lines[name][k]], mode="markers", name=f"{name} · converged",
                                 marker=dict(color=colour[name], size=12, symbol="diamond",
                                             line=dict(color="black", width=1)), showlegend=False,
                                 hovertemplate=f"{name}: converged at iteration %{{x}}, "
                                               "f = %{y:.5g}<extra></extra>"))


def _shade_local_search(fig: go.Figure, lines: dict, local_search_end) -> int:
    """:func:`runs_figure`'s shaded hill climb; the iteration its y range starts at."""
    if local_search_end is None:
        return 0
    start = int(local_search_end)
    longest = max((v.size for v in lines.values()), default=0)
    if not 0 <= start < max(longest, 1):
        raise InputError(f"local_search_end must be in [0, {max(longest - 1, 0)}], "
                         f"got {local_search_end!r}")
    if start > 0:
        fig.add_vrect(x0=0, x1=start, fillcolor="#bcbd22", opacity=0.15, line_width=0,
                      annotation_text="hill climbing", annotation_position="top left")
    return start


def joint_group_error_figure(errors, *, compare=None, labels=("fitted", "default"),
                             unit="objective share", uirevision="joint-error") -> go.Figure:
    """Bar chart of the error per joint group.

    Parameters
    ----------
    errors : mapping of str to float
        Joint group -> error (e.g. from ``WalkObjective.breakdown``).
    compare : mapping of str to float, optional
        A second walk's errors (e.g. the default attributes) drawn beside; same keys.
    labels : tuple of two str
        Legend names of ``errors`` and ``compare``.
    unit : str
        Y-axis title.
    uirevision : str
        Kept in ``layout.uirevision``.

    Returns
    -------
    plotly.graph_objects.Figure
        One ``Bar`` trace (two with ``compare``), x = joint group.

    Examples
    --------
    >>> fig = joint_group_error_figure({"head": 1.0, "wrists": 2.0}, compare={"head": 3.0, "wrists": 4.0})
    >>> [list(bar.x) for bar in fig.data]
    [['head', 'wrists'], ['head', 'wrists']]
    """
    if not isinstance(errors, Mapping) or len(errors) == 0:
        raise InputError("errors: expected a non-empty mapping of joint group -> error")
    groups = [str(k) for k in errors]
    values = np.array([float(errors[k]) for k in errors])
    fig = go.Figure()
    fig.add_trace(go.Bar(x=groups, y=values, name=labels[0], marker_color=PROCEDURAL_COLOUR))
    if compare is not None:
        missing = [k for k in errors if k not in compare]
        if missing:
            raise InputError(f"compare is missing joint groups {missing}")
        fig.add_trace(go.Bar(x=groups, y=[float(compare[k]) for k in errors], name=labels[1],
                             marker_color=MUTED_COLOUR))
    fig.update_layout(title="Error per joint group", yaxis_title=unit, barmode="group",
                      uirevision=uirevision, legend=dict(orientation="h", y=1.02, yanchor="bottom"),
                      margin=dict(l=50, r=20, t=60, b=40))
    return fig


def attribute_comparison_figure(names, fitted, default, lower, upper, *, hidden=None,
                                units=None, uirevision="attributes") -> go.Figure:
    """Fitted, default (and hidden) attribute values, each drawn at its place in its allowed range.

    The x axis is the position inside the attribute's range, ``(v - lower) / (upper - lower)``, so
    centimetres and degrees share one picture; hovering shows the actual values.

    Parameters
    ----------
    names : sequence of str, length D
        Attribute names (e.g. ``walkfit.walk.VECTOR_NAMES``).
    fitted, default : array_like, shape (D,)
        The fitted and the default attribute vectors.
    lower, upper : array_like, shape (D,)
        The allowed range of each attribute, ``upper > lower``.
    hidden : array_like of shape (D,), optional
        The answer, for synthetic targets.
    units : sequence of str of length D, optional
        Units shown on hover.
    uirevision : str
        Kept in ``layout.uirevision``.

    Returns
    -------
    plotly.graph_objects.Figure
        Marker traces named ``'default'``, ``'fitted'`` and, with ``hidden``, ``'hidden'``;
        y = attribute name.

    Examples
    --------
    >>> fig = attribute_comparison_figure(["a", "b"], [1.0, 5.0], [0.0, 0.0], [0.0, 0.0], [2.0, 10.0])
    >>> [np.asarray(t.x).tolist() for t in fig.data]
    [[0.0, 0.0], [0.5, 0.5]]
    """
    labels = [str(n) for n in names]
    d = len(labels)
    arrays = {}
    for key, val in (("fitted", fitted), ("default", default), ("lower", lower), ("upper", upper),
                     ("hidden", hidden)):
        if val is None:
            continue
        arr = np.asarray(val, dtype=float)
        if arr.shape != (d,):
            raise InputError(f"{key} must have shape ({d},) like names, got {arr.shape}")
        arrays[key] = arr
    span = arrays["upper"] - arrays["lower"]
    if np.any(span <= 0):
        bad = labels[int(np.argmax(span <= 0))]
        raise InputError(f"upper must exceed lower for every attribute; not for {bad!r}")
    unit_list = [""] * d if units is None else [str(u) for u in units]
    if len(unit_list) != d:
        raise InputError(f"units must have length {d}, got {len(unit_list)}")
    fig = go.Figure()
    styles = (("default", MUTED_COLOUR, "circle-open"), ("fitted", PROCEDURAL_COLOUR, "circle"),
              ("hidden", MOCAP_COLOUR, "x"))
    for key, colour, symbol in styles:
        if key not in arrays:
            continue
        vals = arrays[key]
        frac = (vals - arrays["lower"]) / span
        text = [f"{n} = {v:.4g} {u}".rstrip() for n, v, u in zip(labels, vals, unit_list)]
        fig.add_trace(go.Scatter(x=frac, y=labels, mode="markers", name=key, text=text,
                                 hovertemplate="%{text}<extra>" + key + "</extra>",
                                 marker=dict(color=colour, size=11, symbol=symbol, line=dict(width=2))))
    fig.update_layout(title="Attributes inside their ranges (0 = lower bound, 1 = upper bound)",
                      xaxis=dict(title="position in range", range=[-0.05, 1.05]),
                      yaxis=dict(autorange="reversed"), uirevision=uirevision, height=80 + 28 * d,
                      legend=dict(orientation="h", y=1.02, yanchor="bottom"),
                      margin=dict(l=120, r=20, t=70, b=40))
    return fig



def peers_figure(runs, value="fun", *, uirevision="peers") -> go.Figure:
    """Box plots of the optimiser comparison: one box per optimiser, one colour per clip.

    Parameters
    ----------
    runs : pandas.DataFrame
        One row per run with columns ``clip``, ``optimiser`` and ``value`` (e.g. the output of
        :func:`walkfit.experiments.compare_peers`).
    value : str, default 'fun'
        Column to show: the final objective of each run.
    uirevision : str
        Kept in ``layout.uirevision``.

    Returns
    -------
    plotly.graph_objects.Figure
        One ``Box`` trace per clip, x = optimiser, y = ``value``.

    Examples
    --------
    >>> import pandas as pd
    >>> runs = pd.DataFrame({"clip": ["a", "a", "b"], "optimiser": ["powell", "cma_es", "powell"],
    ...                      "fun": [1.0, 2.0, 3.0]})
    >>> [(t.name, list(t.x)) for t in peers_figure(runs).data]
    [('a', ['powell', 'cma_es']), ('b', ['powell'])]
    """
    for col in ("clip", "optimiser", value):
        if col not in getattr(runs, "columns", ()):
            raise InputError(f"runs needs a column {col!r}, got {list(getattr(runs, 'columns', []))}")
    fig = go.Figure()
    for i, (clip, part) in enumerate(runs.groupby("clip", sort=False)):
        fig.add_trace(go.Box(x=list(part["optimiser"]), y=part[value].to_numpy(dtype=float), name=str(clip),
                             marker_color=_SCHEDULE_COLOURS[i % len(_SCHEDULE_COLOURS)],
                             boxpoints="all", jitter=0.3, pointpos=0))
    fig.update_layout(title=f"Optimisers on the same evaluation budget: {value} per run (lower is better)",
                      boxmode="group", xaxis_title="optimiser", yaxis_title=value, yaxis_type="log",
                      uirevision=uirevision, legend=dict(orientation="h", y=1.02, yanchor="bottom"),
                      margin=dict(l=50, r=20, t=60, b=40))
    return fig


#: Line colours of the race's methods: walkfit's own in red and the paper's annealing in oranges,
#: the peers in the other series colours.
RACE_COLOURS = {
    "walkfit_least_squares": PROCEDURAL_COLOUR, "walkfit_sa_paper": "#ff7f0e",
    "walkfit_sa_mixed": "#e6a817", "cma_es": "#1f77b4", "ngopt": "#9467bd",
    "scipy_least_squares": "#8c564b", "nelder_mead": "#2ca02c", "dual_annealing": "#7f7f7f",
}
#: The smallest relative excess drawn (a log axis has no 0).
RACE_FLOOR = 1e-6


def race_figure(curves, *, x="evaluations", clips=None, uirevision="race") -> go.Figure:
    """The race's anytime curves: excess over the best known against evaluations or wall time.

    Parameters
    ----------
    curves : pandas.DataFrame
        :func:`walkfit.experiments.anytime_curves` (``x='evaluations'``) or
        :func:`walkfit.experiments.time_curves` (``x='wall'``), with the ``*_excess`` columns.
    x : {'evaluations', 'wall'}
    clips : sequence of str, optional
        The clips to draw, one panel each (default all).

    Returns
    -------
    plotly.graph_objects.Figure
        One panel per clip; per method the median over seeds (line) and the quartiles (band),
        both axes of every panel logarithmic with powers-of-ten ticks; excesses below
        :data:`RACE_FLOOR` are drawn at it. The legend sits above the panels.
    """
    from plotly.subplots import make_subplots

    needed = {"clip", "method", x, "median_excess", "q25_excess", "q75_excess"}
    if not needed <= set(getattr(curves, "columns", ())):
        raise InputError(f"curves must be a DataFrame with columns {sorted(needed)}")
    clips = list(dict.fromkeys(curves["clip"])) if clips is None else list(clips)
    cols = min(2, max(len(clips), 1))
    rows = -(-len(clips) // cols)
    fig = make_subplots(rows=rows, cols=cols, subplot_titles=clips, shared_xaxes=True,
                        vertical_spacing=0.3 / max(rows, 1), horizontal_spacing=0.08)
    for i, clip in enumerate(clips):
        row, col = i // cols + 1, i % cols + 1
        for method, part in curves[curves["clip"] == clip].groupby("method", sort=False):
            part = part.sort_values(x)
            colour = RACE_COLOURS.get(method, MUTED_COLOUR)
            low, mid, high = (np.maximum(part[c].to_numpy(), RACE_FLOOR)
                              for c in ("q25_excess", "median_excess", "q75_excess"))
            fig.add_trace(go.Scatter(x=np.concatenate([part[x], part[x][::-1]]),
                                     y=np.concatenate([high, low[::-1]]), fill="toself",
                                     fillcolor=colour, opacity=0.15, line={"width": 0},
                                     hoverinfo="skip", showlegend=False, legendgroup=method),
                          row=row, col=col)
            fig.add_trace(go.Scatter(x=part[x], y=mid, mode="lines+markers", name=method,
                                     line={"color": colour, "width": 2}, marker={"size": 4},
                                     legendgroup=method, showlegend=i == 0),
                          row=row, col=col)
    # every panel on the same log axes, ticks as powers of ten (not SI prefixes such as "100µ")
    fig.update_xaxes(type="log", exponentformat="power")
    fig.update_xaxes(title_text="evaluations" if x == "evaluations" else "wall time (s)", row=rows)
    fig.update_yaxes(type="log", exponentformat="power")
    fig.update_yaxes(title_text="best / best known - 1", col=1)
    against = "evaluations" if x == "evaluations" else "wall time"
    # the legend above the panels, clear of the x axis titles below them
    fig.update_layout(title={"text": f"Best reachable objective against {against} (median and quartiles "
                                     "over seeds)", "y": 1.0, "yanchor": "top", "yref": "container",
                             "pad": {"t": 10}},
                      height=300 * rows + 170, uirevision=uirevision,
                      legend={"orientation": "h", "x": 0, "xanchor": "left", "y": 1.04,
                              "yanchor": "bottom"},
                      margin={"t": 130, "b": 60})
    return fig


def write_race_figures(tables: dict, folder) -> dict:
    """The race's two figures as HTML in ``folder`` (``race_evaluations.html``, ``race_time.html``);
    their paths by name.

    ``tables``: :func:`walkfit.experiments.race_tables`'s ``curves`` and ``time_curves``.
    """
    from pathlib import Path

    paths = {}
    for name, frame, x in (("race_evaluations", tables["curves"], "evaluations"),
                           ("race_time", tables["time_curves"], "wall")):
        paths[name] = Path(folder) / f"{name}.html"
        race_figure(frame, x=x).write_html(paths[name], include_plotlyjs="cdn")
    return paths
