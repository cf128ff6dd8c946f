"""Watching a search: the best walk so far at iterations spread over a run, as one animation.

:func:`search_animation` shows a run of :func:`walkfit.fitting.anneal` (or
:func:`walkfit.fitting.hill_climb`) as a plotly figure with frames: on the left, the best walk
found so far (red) over the reference walk (blue), both at one pose of the cycle and with the
paths of their ankles and wrists relative to the root, which is what the objective compares
(:mod:`walkfit.fitting._objective`); on the right, the objective per iteration with a marker at
the frame's iteration. Play runs the search from the default attributes to the fit.

Examples
--------
>>> snapshot_iterations(1000, 5).tolist()
[-1, 249, 499, 749, 999]
"""
from __future__ import annotations

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from walkfit._validation import check_instance, check_integer
from walkfit.errors import InputError
from walkfit.fitting._result import FitResult
from walkfit.mocap._reference import ReferenceWalk
from walkfit.plotting import _scene3d as scene3d
from walkfit.plotting._colours import MOCAP_COLOUR, PROCEDURAL_COLOUR, lighter
from walkfit.plotting._skeleton3d import (
    LOA1_TRAILS,
    bone_pairs,
    on_root_path,
    play_buttons,
    pose_traces,
    segment_coordinates,
    time_slider,
    to_plot_axes,
)
from walkfit.walk._extensions import ModelSpec
from walkfit.walk._generator import generate_positions

#: Snapshots of a run an animation shows by default: enough for the marker to glide along the
#: objective curve (and the walk to change at each improvement) over about six seconds of play.
DEFAULT_SNAPSHOTS = 120
#: Milliseconds each snapshot is shown while playing (20 frames per second).
SNAPSHOT_MS = 50
#: Points per ankle or wrist path of the best walk (the paths are resampled to this many).
TRAIL_POINTS = 40
#: Pixels left of the slider, where the Play / Pause buttons sit.
SLIDER_LEFT_PX = 175
#: Height of the figure, pixels.
FIGURE_HEIGHT = 560


def snapshot_iterations(nit, count=DEFAULT_SNAPSHOTS) -> np.ndarray:
    """`count` iterations spread evenly over a run of `nit`, from -1 (the start) to ``nit - 1``.

    Fewer when the run is shorter than `count`; every iteration then appears once.
    """
    nit = check_integer(nit, "nit", min_val=1)
    count = check_integer(count, "count", min_val=2)
    return np.unique(np.rint(np.linspace(-1, nit - 1, count)).astype(int))


def best_so_far(result: FitResult, iterations) -> tuple[np.ndarray, np.ndarray]:
    """The best vector found up to each of `iterations`, and its objective.

    The best after iteration ``k`` is the current vector of the iteration ``i <= k`` with the
    lowest objective, or the start when none is lower than it (iteration -1 is the start).

    Parameters
    ----------
    result : FitResult
    iterations : array_like of int, in [-1, nit)

    Returns
    -------
    vectors : ndarray, shape (S, D)
    values : ndarray, shape (S,)
        Equal to ``result.trace['best']`` at those iterations (the start's ``fun0`` at -1).
    """
    check_instance(result, "result", FitResult)
    its = np.asarray(iterations, dtype=int).ravel()
    if its.size and (its.min() < -1 or its.max() >= result.nit):
        raise InputError(f"iterations must be in [-1, {result.nit}), got {its.tolist()}")
    values = np.concatenate([[result.fun0], result.trace["current"].to_numpy(dtype=float)])
    history = np.concatenate([result.x0[None], result.x_history])
    best = np.zeros(len(values), dtype=int)               # index (into values) of the best so far
    for i in range(1, len(values)):
        best[i] = i if values[i] < values[best[i - 1]] else best[i - 1]
    rows = best[its + 1]
    return history[rows].copy(), values[rows].copy()


def search_animation(result: FitResult, reference: ReferenceWalk, *, count=DEFAULT_SNAPSHOTS,
                     pose_frame=None, title=None, uirevision="search", model=None) -> go.Figure:
    """A run as an animation: the best walk so far over the reference, and the objective curve.

    Parameters
    ----------
    result : FitResult
        A run against `reference` (attribute vectors of 14 components, or search vectors of
        `model`).
    reference : ReferenceWalk
        Its skeleton and phase frames pose the procedural walks; it is drawn in blue.
    count : int
        Snapshots, spread over the run (:func:`snapshot_iterations`).
    pose_frame : int, optional
        The cycle frame both walkers are drawn at; default the reference's K2 (the left heel
        strikes: the legs furthest apart, the arms at their extremes).
    title : str, optional
    uirevision : str
    model : walkfit.walk.ModelSpec, optional
        The model the run searched (default the paper's).

    Returns
    -------
    plotly.graph_objects.Figure
        A 3-D scene (ground; reference bones, joints, trails; best walk's bones, joints, trails)
        beside the objective per iteration (current, best, marker). One frame per snapshot
        updates the best walk and the marker; Play / Pause and a slider labelled with the
        iteration and its best objective.
    """
    check_instance(reference, "reference", ReferenceWalk)
    iterations = snapshot_iterations(result.nit, count)
    vectors, values = best_so_far(result, iterations)
    if model is not None:
        vectors = check_instance(model, "model", ModelSpec).full_vectors(vectors)
    walks, _ = generate_positions(vectors, reference.phase_frames, reference.skeleton)
    frame = reference.key_frames.get("K2_left", 0) if pose_frame is None else pose_frame
    frame = check_integer(frame, "pose_frame", min_val=0, max_val=reference.n_frames - 1)
    bones = bone_pairs(reference.skeleton.parents)
    blue = _walker(reference.positions, reference.positions, frame)
    reds = [_walker(on_root_path(walk, reference.positions[:, 0]), reference.positions, frame)
            for walk in walks]
    fig = make_subplots(rows=1, cols=2, column_widths=[0.55, 0.45], horizontal_spacing=0.06,
                        specs=[[{"type": "scene"}, {"type": "xy"}]])
    reds = [(pose, _resampled(trails)) for pose, trails in reds]
    everything = np.concatenate([blue[0], blue[1].reshape(-1, 3), *[r[0] for r in reds],
                                 *[r[1].reshape(-1, 3) for r in reds]])
    bounds = scene3d.scene_bounds(everything)
    for trace in scene3d.ground_traces(*scene3d.ground_extent(everything, bounds[0])):
        fig.add_trace(trace, row=1, col=1)
    for trace in _walker_traces(*blue, bones, MOCAP_COLOUR, f"reference {reference.name}"):
        fig.add_trace(trace, row=1, col=1)
    for trace in _walker_traces(*reds[0], bones, PROCEDURAL_COLOUR, "best walk so far"):
        fig.add_trace(trace, row=1, col=1)
    moving = list(range(len(fig.data) - 3, len(fig.data))) + [len(fig.data) + 2]
    _add_objective(fig, result, iterations, values)
    labels = [("start (default attributes)" if k < 0 else f"{k}") + f" · best f = {v:.4g}"
              for k, v in zip(iterations, values)]
    fig.update_layout(scene=scene3d.scene_layout(bounds, uirevision), uirevision=uirevision,
                      height=FIGURE_HEIGHT, title=title,
                      margin={"l": 0, "r": 10, "t": 40 if title else 10, "b": 0},
                      legend={"x": 0.01, "y": 0.99, "bgcolor": "rgba(255,255,255,0.7)"},
                      updatemenus=[play_buttons(SNAPSHOT_MS)],
                      sliders=[time_slider(iterations, prefix="iteration ", suffix="", labels=labels)])
    # the slider (and its current value, written above its left end) starts right of the Play /
    # Pause buttons, whatever the figure's width
    fig.layout.sliders[0].update(x=0.0, len=1.0, pad={"l": SLIDER_LEFT_PX, "t": 10, "b": 0})
    # the frames carry coordinates only, as plain dicts: plotly validates nothing per frame
    fig._validate = False
    fig.frames = [{"name": str(n), "traces": moving,
                   "data": [*_walker_coordinates(*red, bones),
                            {"type": "scatter", "x": [int(max(k, 0))], "y": [float(v)]}]}
                  for n, (red, k, v) in enumerate(zip(reds, iterations, values))]
    fig._validate = True
    return fig


def _walker(positions, reference_positions, frame) -> tuple[np.ndarray, np.ndarray]:
    """One walker at `frame` (plot axes, (J, 3)) and its trails relative to the reference's root,
    drawn about the root at `frame` (plot axes, (T, F, 3))."""
    root = reference_positions[:, :1]
    relative = positions - root[np.minimum(np.arange(len(positions)), len(root) - 1)] + root[frame]
    trails = np.stack([relative[:, j] for j in LOA1_TRAILS])
    return to_plot_axes(positions[min(frame, len(positions) - 1)]), to_plot_axes(trails)


def _resampled(trails, points=TRAIL_POINTS) -> np.ndarray:
    """Paths ``(T, F, 3)`` at ``points`` evenly spaced frames each (the last included)."""
    rows = np.unique(np.rint(np.linspace(0, trails.shape[1] - 1, min(points, trails.shape[1]))).astype(int))
    return trails[:, rows]


def _coordinates(x, y, z) -> dict:
    return {"type": "scatter3d", "x": x, "y": y, "z": z}


def _walker_coordinates(pose, trails, bones) -> list[dict]:
    """The coordinates of :func:`_walker_traces`' three traces, for a frame."""
    joints = np.round(pose, 4)
    paths = np.round(trails, 4)
    gaps = np.full((len(paths), 1), None, dtype=object)
    trail_xyz = [np.concatenate([paths[:, :, d].astype(object), gaps], axis=1).ravel().tolist()
                 for d in range(3)]
    return [_coordinates(*(c.tolist() for c in segment_coordinates(pose, bones))),
            _coordinates(*(joints[:, d].tolist() for d in range(3))), _coordinates(*trail_xyz)]


def _walker_traces(pose, trails, bones, colour, name) -> list:
    """Bones, joints and trails of one walker (:func:`walkfit.plotting._skeleton3d.pose_traces`)."""
    return [*pose_traces(pose, bones, colour, name), scene3d.trail_trace(trails, colour, name)]


def _add_objective(fig, result, iterations, values):
    """The objective panel: current and best per iteration, the local search shaded, the marker."""
    current = result.trace["current"].to_numpy(dtype=float)
    best = result.trace["best"].to_numpy(dtype=float)
    x = np.arange(result.nit)
    fig.add_trace(go.Scatter(x=x, y=current, mode="lines", name="objective f (current)",
                             line={"color": lighter(PROCEDURAL_COLOUR, 0.5), "width": 1}), row=1, col=2)
    fig.add_trace(go.Scatter(x=x, y=best, mode="lines", name="best so far",
                             line={"color": "black", "width": 2}), row=1, col=2)
    fig.add_trace(go.Scatter(x=[max(iterations[0], 0)], y=[values[0]], mode="markers",
                             name="shown on the left", marker={"color": PROCEDURAL_COLOUR, "size": 14,
                                                               "line": {"color": "black", "width": 1}}),
                  row=1, col=2)
    if result.n_local > 0:
        fig.add_vrect(x0=0, x1=result.n_local, fillcolor="#bcbd22", opacity=0.15, line_width=0,
                      annotation_text="hill climbing", annotation_position="top left", row=1, col=2)
    top = float(np.nanmax(np.r_[current, values])) if np.isfinite(current).any() else 1.0
    fig.update_xaxes(title_text="iteration", range=[-0.02 * result.nit, 1.02 * result.nit], row=1, col=2)
    fig.update_yaxes(title_text="objective f (m²)", range=[0.0, 1.05 * top], row=1, col=2)
