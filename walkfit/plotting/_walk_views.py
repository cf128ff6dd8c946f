"""The pictures that explain the walk attributes: key-frame side views with the attributes measured
on the skeleton, the ease, and the swing curves over a recorded ankle's path.

* :func:`key_frame_views`: the walk at K2 and at K3 from the side, with the step length, the leg
  angles and the arm swing drawn where :mod:`walkfit.walk._measures` measures them.
* :func:`ease_figure`: the ease ``u = t^e / (t^e + (1 - t)^e)`` of one exponent beside uniform
  progress.
* :func:`swing_figure`: the procedural swing curves with their control points over the recorded
  ankle's path of both legs, in the step frame (:mod:`walkfit.mocap._swing`), with their distances.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import plotly.graph_objects as go

from walkfit._validation import check_instance, check_scalar
from walkfit.errors import InputError
from walkfit.mocap._swing import LEGS, SwingComparison
from walkfit.plotting._colours import MEASURE_COLOURS, MUTED_COLOUR, PROCEDURAL_COLOUR
from walkfit.plotting._walk2d import add_angle, add_measure, ankle_path_figure, side_view_spec
from walkfit.walk._bezier import cubic_bezier
from walkfit.walk._measures import KeyFrameMeasures
from walkfit.walk._walk_model import ease

#: Parameter samples per swing curve when drawn.
_CURVE_POINTS = 100


def key_frame_views(positions, parents, measures: KeyFrameMeasures, *, color=PROCEDURAL_COLOUR,
                    uirevision="key-frames", as_dict=False) -> tuple[go.Figure | dict, go.Figure | dict]:
    """The walk at K2 and at K3 from the side, each attribute drawn where it is measured.

    Parameters
    ----------
    positions : array_like, shape (F, J, 3)
        The walk (e.g. a :class:`walkfit.walk.WalkCycle`'s positions).
    parents : array_like of int, shape (J,)
    measures : KeyFrameMeasures
        Of the same walk (:func:`walkfit.walk.measure_key_frames`).
    color : str
        The skeleton's colour.
    uirevision : str
        Prefix of the two figures' ``uirevision``.
    as_dict : bool
        Return plotly's figure dicts, built without validation (``go.Figure(d)`` of each is the
        figure returned otherwise).

    Returns
    -------
    (plotly.graph_objects.Figure, plotly.graph_objects.Figure), or two dicts with `as_dict`
        K2 with the step length, the forward angle and the arm swing; K3 with the backward angle.
        Each value is written in the legend beside its colour, off the skeleton.
    """
    m = check_instance(measures, "measures", KeyFrameMeasures)
    at_k2 = side_view_spec(positions, parents, frames=[m.k2], color=color, name="K2", fade=False,
                           title="K2: the left heel strikes", uirevision=f"{uirevision}-k2")
    add_measure(at_k2, m.rear_ankle, m.front_ankle, f"step length {m.step_length:.2f} m", lift=-0.06,
                color=MEASURE_COLOURS["step length"], legend=True)
    add_angle(at_k2, m.rear_hip, m.rear_ankle, label="forward angle",
              color=MEASURE_COLOURS["forward angle"], legend=True)
    add_angle(at_k2, m.shoulder, m.elbow_front, m.elbow_back, label="arm swing",
              color=MEASURE_COLOURS["arm swing"], legend=True)
    at_k3 = side_view_spec(positions, parents, frames=[m.k3], color=color, name="K3", fade=False,
                           title="K3: the right toe leaves", uirevision=f"{uirevision}-k3")
    add_angle(at_k3, m.front_hip, m.front_ankle_k3, label="backward angle",
              color=MEASURE_COLOURS["backward angle"], legend=True)
    return (at_k2, at_k3) if as_dict else (go.Figure(at_k2), go.Figure(at_k3))


def ease_figure(exponent, *, samples=101, uirevision="ease") -> go.Figure:
    """Progress ``u`` against time ``t`` in a phase: the ease of `exponent` and uniform progress.

    Examples
    --------
    >>> fig = ease_figure(2.0, samples=3)
    >>> [t.name for t in fig.data], np.asarray(fig.data[0].y).tolist()
    (['progress u (e = 2.00)', 'uniform (e = 1)'], [0.0, 0.5, 1.0])
    """
    exponent = check_scalar(exponent, "exponent", min_val=0.0, include_boundaries="neither")
    t = np.linspace(0.0, 1.0, samples)
    fig = go.Figure([
        go.Scatter(x=t, y=ease(t, exponent), mode="lines", name=f"progress u (e = {exponent:.2f})",
                   line={"color": PROCEDURAL_COLOUR, "width": 3}),
        go.Scatter(x=t, y=t, mode="lines", name="uniform (e = 1)",
                   line={"color": MUTED_COLOUR, "width": 2, "dash": "dash"})])
    fig.update_layout(height=240, margin={"l": 50, "r": 10, "t": 10, "b": 40}, uirevision=uirevision,
                      xaxis_title="time in the phase t", yaxis_title="progress u",
                      legend={"orientation": "h", "y": 1.12}, plot_bgcolor="white")
    fig.update_xaxes(showgrid=True, gridcolor="#eeeeee")
    fig.update_yaxes(showgrid=True, gridcolor="#eeeeee")
    return fig


def swing_figure(comparisons, *, title=None, uirevision="swing") -> go.Figure:
    """The procedural swing curves and control points over both legs' recorded ankle paths.

    Parameters
    ----------
    comparisons : mapping of str to SwingComparison
        :func:`walkfit.mocap.compare_swings`' result (both legs).
    title : str, optional
    uirevision : str

    Returns
    -------
    plotly.graph_objects.Figure
        :func:`walkfit.plotting.ankle_path_figure` of the curves (red, purple), their control
        polygons, the procedural ankle at each frame (black) and one blue path per leg, named
        with its RMS and largest distance to the curves.
    """
    check_instance(comparisons, "comparisons", Mapping, "a mapping of leg to SwingComparison")
    if set(comparisons) != set(LEGS):
        raise InputError(f"comparisons: expected the legs {LEGS}, got {sorted(comparisons)}")
    legs = [check_instance(comparisons[leg], f"comparisons[{leg!r}]", SwingComparison) for leg in LEGS]
    u = np.linspace(0.0, 1.0, _CURVE_POINTS)
    polygons = legs[0].control_points
    recorded = {f"{c.leg} ankle, recorded: {100 * c.rms:.1f} cm RMS, {100 * c.max:.1f} cm max from "
                "the curves": c.reference.points for c in legs}
    return ankle_path_figure(cubic_bezier(polygons[0], u), cubic_bezier(polygons[1], u), polygons,
                             ankle_samples=legs[0].procedural.points, reference=recorded,
                             title=title, uirevision=uirevision)
