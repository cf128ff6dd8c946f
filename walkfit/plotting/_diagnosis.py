"""Figures of a fit's residual (:mod:`walkfit.fitting._diagnosis`): what the model misses.

* :func:`error_parts_figure`: per joint group, the squared error split into its constant and
  varying parts (they add up to the RMS squared), for one or more models side by side;
* :func:`offsets_figure`: each joint's constant offset in the walker's forward, up and left axes;
* :func:`error_strip_figure`: the frame x joint error strip (distance from the recorded joint);
* :func:`drops_figure`: what each extension would lower the objective by.
"""
from __future__ import annotations

import numpy as np
import pandas as pd
import plotly.graph_objects as go

from walkfit.plotting._colours import SERIES_COLOURS, lighter

#: The axes of :func:`offsets_figure`, in the walker's words.
AXIS_LABELS = {"forward": "forward (+) / back", "up": "up (+) / down", "left": "left (+) / right"}


def error_parts_figure(tables: dict, *, title="Error per joint group: constant and varying parts",
                       uirevision="error-parts") -> go.Figure:
    """Squared RMS error per joint group, as the constant part squared plus the varying part squared.

    Parameters
    ----------
    tables : dict of str to pandas.DataFrame
        Per model label, a :meth:`walkfit.fitting.Diagnosis.group_table` (cm).
    title, uirevision : str

    Returns
    -------
    plotly.graph_objects.Figure
        One bar per group and model: the constant part squared (solid) under the varying part
        squared (light); the bar's top is the RMS squared, labelled with the RMS in cm.
    """
    fig = go.Figure()
    for k, (label, table) in enumerate(tables.items()):
        colour = SERIES_COLOURS[k % len(SERIES_COLOURS)]
        groups = list(table.index)
        constant2, varying2 = table["constant"] ** 2, table["varying"] ** 2
        fig.add_bar(x=groups, y=constant2, name=f"{label}: constant", offsetgroup=label, marker_color=colour,
                    customdata=table["constant"],
                    hovertemplate="%{x}: constant %{customdata:.1f} cm<extra></extra>")
        fig.add_bar(x=groups, y=varying2, base=constant2, name=f"{label}: varying", offsetgroup=label,
                    marker_color=lighter(colour, 0.55), customdata=table["varying"],
                    text=[f"{v:.1f}" for v in table["rms"]], textposition="outside",
                    hovertemplate="%{x}: varying %{customdata:.1f} cm<extra></extra>")
    fig.update_layout(title=title, barmode="group", uirevision=uirevision,
                      yaxis_title="error² (cm²): constant² + varying² = RMS²",
                      legend=dict(orientation="h", y=-0.2), margin=dict(t=60))
    return fig


def offsets_figure(joint_table: pd.DataFrame, *,
                   title="Constant offset of each joint (generated − recorded)",
                   uirevision="offsets") -> go.Figure:
    """Each joint's mean error in the walker's forward, up and left axes (cm, signed).

    Parameters
    ----------
    joint_table : pandas.DataFrame
        :meth:`walkfit.fitting.Diagnosis.joint_table`.
    title, uirevision : str
    """
    fig = go.Figure()
    for k, axis in enumerate(("forward", "up", "left")):
        fig.add_bar(x=list(joint_table.index), y=joint_table[f"mean {axis}"], name=AXIS_LABELS[axis],
                    marker_color=SERIES_COLOURS[k],
                    hovertemplate=f"%{{x}}: %{{y:.1f}} cm {axis}<extra></extra>")
    fig.update_layout(title=title, barmode="group", yaxis_title="mean error (cm)", uirevision=uirevision,
                      legend=dict(orientation="h", y=-0.25), margin=dict(t=60))
    return fig


def error_strip_figure(distances: pd.DataFrame, *, key_frames=None,
                       title="Error of every joint at every frame", uirevision="error-strip") -> go.Figure:
    """The frame x joint error strip: each joint's distance from its recorded position (cm).

    Parameters
    ----------
    distances : pandas.DataFrame
        :meth:`walkfit.fitting.Diagnosis.distances` (frames x joints).
    key_frames : dict of str to int, optional
        Key frames to mark (e.g. ``ReferenceWalk.key_frames``).
    title, uirevision : str
    """
    fig = go.Figure(go.Heatmap(x=distances.index, y=list(distances.columns), z=distances.to_numpy().T,
                               colorscale="Reds", zmin=0.0, colorbar=dict(title="cm"),
                               hovertemplate="frame %{x}, %{y}: %{z:.1f} cm<extra></extra>"))
    for name, frame in (key_frames or {}).items():
        if distances.index.min() <= frame <= distances.index.max():
            fig.add_vline(x=frame, line=dict(color="#555555", dash="dot", width=1),
                          annotation_text=name.replace("_", " "), annotation_position="top")
    fig.update_layout(title=title, xaxis_title="cycle frame", uirevision=uirevision, margin=dict(t=80))
    return fig


def drops_figure(drops: pd.Series, objective: float, *,
                 title="What each extension would lower the objective by", uirevision="drops") -> go.Figure:
    """Horizontal bars: each extension's drop of the objective, as a share of it (%).

    Parameters
    ----------
    drops : pandas.Series
        Drop (m²) per extension (e.g. :func:`walkfit.fitting.first_order_drops`).
    objective : float
        The objective the drops are shares of (m²).
    title, uirevision : str
    """
    ordered = drops.sort_values()
    share = 100.0 * ordered / objective
    fig = go.Figure(go.Bar(x=share, y=list(ordered.index), orientation="h", marker_color=SERIES_COLOURS[0],
                           text=[f"{s:.0f} %" for s in share], textposition="outside",
                           customdata=ordered,
                           hovertemplate="%{y}: %{customdata:.3g} m² (%{x:.1f} %)<extra></extra>"))
    fig.update_layout(title=title, xaxis_title="drop of the objective (%)", uirevision=uirevision,
                      xaxis_range=[0, max(float(np.nanmax(share)) * 1.25, 1.0)], margin=dict(t=60))
    return fig
