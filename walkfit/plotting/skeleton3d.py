"""Plotly 3-D figures of skeletons: still poses and animations of one or more walks.

A skeleton is drawn from joint positions and a parents array (parent before child, root ``-1``):
every joint with a parent gives one bone, a line segment from the parent; the bones of one pose
are one ``Scatter3d`` line trace with ``None`` between segments, and its joints a marker trace.

Axes: walkfit's positions are (x, y, z) with +Y up, the walker facing +Z and +X the walker's left.
Plotly's 3-D scene turns about its z axis, so walkfit's axes are drawn as plot axes
``(plot x, plot y, plot z) = (z, x, y)`` (a cyclic permutation, so handedness is kept): the walk
goes along the horizontal plot x axis, up is plot z, and the camera's ``up`` is ``(0, 0, 1)``.
The camera looks from the walker's right, slightly from above and ahead.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import plotly.graph_objects as go

#: Colours used throughout walkfit's figures: the procedural walk red, the mocap walk blue.
PROCEDURAL_COLOUR = "#d62728"
MOCAP_COLOUR = "#1f77b4"
_COLOURS = (PROCEDURAL_COLOUR, MOCAP_COLOUR, "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")

#: Where the camera looks from, in plotly's scene units (from the walker's right, a little above).
DEFAULT_EYE = {"x": 0.25, "y": -1.25, "z": 0.35}
_PAD = 0.1           # metres added around the motion's bounding box
_GROUND_STEP = 0.5   # metres between ground grid lines


def to_plot_axes(points) -> np.ndarray:
    """walkfit (x, y, z) -> plot axes (z, x, y); shape ``(..., 3)`` kept.

    Examples
    --------
    >>> to_plot_axes([1.0, 2.0, 3.0])
    array([3., 1., 2.])
    """
    points = np.asarray(points, dtype=float)
    return points[..., [2, 0, 1]]


def check_parents(parents, name="parents", n_joints=None) -> np.ndarray:
    """Validate a parents array: 1-D integers, ``parents[0] == -1``, ``parents[j] < j`` otherwise.

    Parameters
    ----------
    parents : array_like of int, shape (J,)
    name : str
        Parameter name for error messages.
    n_joints : int, optional
        Required length J.

    Returns
    -------
    np.ndarray of int, shape (J,)

    Raises
    ------
    ValueError
        Naming `name`, the bad value and what was expected.
    """
    arr = np.asarray(parents)
    if arr.ndim != 1 or arr.size == 0 or not (np.issubdtype(arr.dtype, np.integer)
                                             or (arr.dtype.kind == "f" and np.all(arr == np.round(arr)))):
        raise ValueError(f"{name}: expected a non-empty 1-D integer array of shape (J,), "
                         f"got shape {arr.shape} dtype {arr.dtype}")
    arr = arr.astype(int)
    if n_joints is not None and arr.size != n_joints:
        raise ValueError(f"{name}: has {arr.size} joints but the positions have {n_joints}")
    bad = [j for j in range(arr.size) if (j == 0 and arr[j] != -1) or (j > 0 and not 0 <= arr[j] < j)]
    if bad:
        j = bad[0]
        raise ValueError(f"{name}[{j}] = {arr[j]}: expected -1 for joint 0 and a parent index in "
                         f"[0, {j - 1}] for joint j > 0 (parent before child)")
    return arr


def check_positions(positions, name, shape_text) -> np.ndarray:
    """Validate finite positions whose last axis is xyz; ``shape_text`` is ``'(J, 3)'`` or
    ``'(F, J, 3)'`` and fixes the number of dimensions."""
    ndim = shape_text.count(",") + 1
    try:
        arr = np.asarray(positions, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: expected a float array of shape {shape_text}") from exc
    if arr.ndim != ndim or arr.shape[-1] != 3 or 0 in arr.shape:
        raise ValueError(f"{name}: expected shape {shape_text}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: holds NaN or infinite values")
    return arr


def bone_pairs(parents) -> np.ndarray:
    """The bones ``(child, parent)`` of a parents array, shape ``(B, 2)``, B = J - 1.

    Examples
    --------
    >>> bone_pairs([-1, 0, 1, 0]).tolist()
    [[1, 0], [2, 1], [3, 0]]
    """
    parents = check_parents(parents)
    children = np.flatnonzero(parents >= 0)
    return np.stack([children, parents[children]], axis=1)


def segment_coordinates(points, bones, decimals=4) -> list[np.ndarray]:
    """Coordinates of line segments with ``None`` separators, for one line trace.

    Parameters
    ----------
    points : array_like, shape (J, D)
        Joint coordinates (D = 2 or 3).
    bones : array_like of int, shape (B, 2)
        Joint index pairs.
    decimals : int
        Coordinates are rounded to this many decimals (4: 0.1 mm) to keep figures small.

    Returns
    -------
    list of D object arrays, each of shape (3 B,): ``[a, b, None, a, b, None, ...]``.

    Examples
    --------
    >>> [c.tolist() for c in segment_coordinates([[0, 0], [1, 2]], [[1, 0]])]
    [[1.0, 0.0, None], [2.0, 0.0, None]]
    """
    points = np.round(np.asarray(points, dtype=float), decimals)
    bones = np.asarray(bones, dtype=int).reshape(-1, 2)
    ends = points[bones]                               # (B, 2, D)
    out = []
    for d in range(points.shape[1]):
        column = np.full((len(bones), 3), None, dtype=object)
        column[:, :2] = ends[:, :, d]
        out.append(column.ravel())
    return out


def side_by_side_offsets(n, spacing=0.8) -> np.ndarray:
    """Sideways offsets (walkfit x) that place `n` skeletons next to each other, centred.

    Returns an array of shape ``(n, 3)``; the first skeleton is furthest to the walker's left (+x).

    Examples
    --------
    >>> side_by_side_offsets(2).tolist()
    [[0.4, 0.0, 0.0], [-0.4, 0.0, 0.0]]
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n={n!r}: expected an integer >= 1")
    if not np.isfinite(spacing) or spacing < 0:
        raise ValueError(f"spacing={spacing!r}: expected a finite number >= 0 (metres)")
    offsets = np.zeros((n, 3))
    offsets[:, 0] = ((n - 1) / 2 - np.arange(n)) * spacing
    return offsets


def sample_frames(n_frames, frame_rate, target_fps=30.0) -> tuple[np.ndarray, float]:
    """Frame indices that play an ``n_frames`` clip at about `target_fps`, and the rate they play at.

    Frames are taken at times ``k / fps`` (nearest frame), ``fps = min(target_fps, frame_rate)``,
    so a clip of duration ``(n_frames - 1) / frame_rate`` gives ``floor(duration * fps) + 1`` frames.

    Examples
    --------
    >>> idx, fps = sample_frames(13, 120.0)
    >>> idx.tolist(), fps
    ([0, 4, 8, 12], 30.0)
    """
    if isinstance(n_frames, bool) or not isinstance(n_frames, (int, np.integer)) or n_frames < 1:
        raise ValueError(f"n_frames={n_frames!r}: expected an integer >= 1")
    frame_rate = _positive(frame_rate, "frame_rate")
    fps = min(_positive(target_fps, "target_fps"), frame_rate)
    duration = (n_frames - 1) / frame_rate
    count = int(np.floor(duration * fps + 1e-9)) + 1
    idx = np.minimum(np.rint(np.arange(count) * frame_rate / fps).astype(int), n_frames - 1)
    return idx, fps


def _positive(value, name) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.number)) \
            or not 0 < float(value) < np.inf:
        raise ValueError(f"{name}={value!r}: expected a finite number > 0")
    return float(value)


def _check_labels(values, name, n, default):
    if values is None:
        return [default(i) for i in range(n)]
    if isinstance(values, str):
        values = [values]
    values = list(values)
    if len(values) != n or not all(isinstance(v, str) for v in values):
        raise ValueError(f"{name}={values!r}: expected {n} string(s), one per motion")
    return values


def scene_bounds(points_plot) -> np.ndarray:
    """Axis ranges ``(3, 2)`` (plot axes) around points ``(..., 3)``, padded, with the ground
    (plot z = 0) always inside."""
    flat = np.asarray(points_plot, dtype=float).reshape(-1, 3)
    low, high = flat.min(axis=0) - _PAD, flat.max(axis=0) + _PAD
    low[2], high[2] = min(low[2], 0.0), max(high[2], 0.0)
    return np.stack([low, high], axis=1)


def ground_grid(bounds, step=_GROUND_STEP) -> go.Scatter3d:
    """Grey grid lines on the ground (plot z = 0) covering the horizontal `bounds` ``(3, 2)``."""
    xs, ys = [], []
    gx = np.arange(np.ceil(bounds[0, 0] / step), np.floor(bounds[0, 1] / step) + 1) * step
    gy = np.arange(np.ceil(bounds[1, 0] / step), np.floor(bounds[1, 1] / step) + 1) * step
    for x in gx:
        xs += [float(x), float(x), None]
        ys += [float(bounds[1, 0]), float(bounds[1, 1]), None]
    for y in gy:
        xs += [float(bounds[0, 0]), float(bounds[0, 1]), None]
        ys += [float(y), float(y), None]
    zs = [None if v is None else 0.0 for v in xs]
    return go.Scatter3d(x=xs, y=ys, z=zs, mode="lines", name="ground", hoverinfo="skip",
                        line={"color": "#c8c8c8", "width": 2}, showlegend=False)


def _scene(bounds, uirevision) -> dict:
    span = bounds[:, 1] - bounds[:, 0]
    ratio = span / span.max()
    axis = {"showbackground": False, "zeroline": False}
    return {
        "xaxis": {**axis, "range": bounds[0].tolist(), "title": {"text": "z: forward (m)"}},
        "yaxis": {**axis, "range": bounds[1].tolist(), "title": {"text": "x: left (m)"}},
        "zaxis": {**axis, "range": bounds[2].tolist(), "title": {"text": "y: up (m)"}},
        "aspectmode": "manual",
        "aspectratio": {"x": float(ratio[0]), "y": float(ratio[1]), "z": float(ratio[2])},
        "camera": {"up": {"x": 0, "y": 0, "z": 1}, "eye": dict(DEFAULT_EYE),
                   "center": {"x": 0, "y": 0, "z": 0}, "projection": {"type": "perspective"}},
        "uirevision": uirevision,
    }


def _pose_traces(points_plot, bones, color, name, joint_names=None) -> list:
    """Bones (one line trace) and joints (one marker trace) of one pose, ``points_plot (J, 3)``."""
    bx, by, bz = segment_coordinates(points_plot, bones)
    joints = np.round(points_plot, 4)
    bone_trace = go.Scatter3d(x=bx, y=by, z=bz, mode="lines", name=name, legendgroup=name,
                              line={"color": color, "width": 6}, hoverinfo="skip")
    joint_trace = go.Scatter3d(x=joints[:, 0], y=joints[:, 1], z=joints[:, 2],
                               mode="markers", name=f"{name} joints", legendgroup=name,
                               showlegend=False, marker={"color": color, "size": 3},
                               text=None if joint_names is None else list(joint_names),
                               hovertemplate=None if joint_names is None else "%{text}<extra></extra>")
    return [bone_trace, joint_trace]


def _pose_frame_traces(points_plot, bones) -> list:
    """The coordinates-only traces a frame sends for one pose (bones, joints)."""
    bx, by, bz = segment_coordinates(points_plot, bones)
    joints = np.round(points_plot, 4)
    return [go.Scatter3d(x=bx, y=by, z=bz), go.Scatter3d(x=joints[:, 0], y=joints[:, 1], z=joints[:, 2])]


def skeleton_pose(positions, parents, *, color=MOCAP_COLOUR, name="skeleton", joint_names=None,
                  title=None, uirevision="skeleton-pose") -> go.Figure:
    """A still 3-D pose on a ground grid.

    Parameters
    ----------
    positions : array_like, shape (J, 3)
        Joint positions in walkfit's axes (metres, +Y up).
    parents : array_like of int, shape (J,)
        Parent of each joint, ``-1`` for the root, parent before child.
    color : str
        Colour of bones and joints.
    name : str
        Legend name.
    joint_names : sequence of str, length J, optional
        Shown when hovering over a joint.
    title : str, optional
    uirevision : str
        Keeps the camera where the user put it when the figure is redrawn.

    Returns
    -------
    plotly.graph_objects.Figure
        Traces: ground grid, bones (J - 1 segments), joints.

    Examples
    --------
    >>> fig = skeleton_pose([[0, 1, 0], [0, 0.5, 0], [0, 0, 0.1]], [-1, 0, 1])
    >>> [t.name for t in fig.data]
    ['ground', 'skeleton', 'skeleton joints']
    """
    points = check_positions(positions, "positions", "(J, 3)")
    bones = bone_pairs(check_parents(parents, "parents", points.shape[0]))
    if joint_names is not None and len(joint_names) != points.shape[0]:
        raise ValueError(f"joint_names: expected {points.shape[0]} names, got {len(joint_names)}")
    plot = to_plot_axes(points)
    bounds = scene_bounds(plot)
    fig = go.Figure([ground_grid(bounds), *_pose_traces(plot, bones, color, name, joint_names)])
    fig.update_layout(scene=_scene(bounds, uirevision), uirevision=uirevision,
                      title=title, margin={"l": 0, "r": 0, "t": 40 if title else 10, "b": 0})
    return fig


def _check_motions(motions, parents):
    """-> list of (F, J, 3) arrays, list of (B, 2) bone arrays."""
    if isinstance(motions, np.ndarray) or (isinstance(motions, Sequence) and len(motions) > 0
                                           and np.ndim(motions[0]) == 2):
        motions = [motions]
    if not isinstance(motions, Sequence) or len(motions) == 0:
        raise ValueError("motions: expected an array of shape (F, J, 3) or a non-empty "
                         "sequence of them")
    arrays = [check_positions(m, f"motions[{i}]", "(F, J, 3)") for i, m in enumerate(motions)]
    first = np.asarray(parents[0]) if isinstance(parents, Sequence) and len(parents) else None
    per_motion = first is not None and first.ndim == 1 and first.size > 1
    if per_motion:
        if len(parents) != len(arrays):
            raise ValueError(f"parents: got {len(parents)} parents arrays for {len(arrays)} motions")
        plist = list(parents)
    else:
        plist = [parents] * len(arrays)
    bones = [bone_pairs(check_parents(p, f"parents[{i}]" if per_motion else "parents",
                                      a.shape[1]))
             for i, (p, a) in enumerate(zip(plist, arrays))]
    return arrays, bones


def skeleton_animation(motions, parents, *, frame_rate, target_fps=30.0, names=None, colors=None,
                       offsets=None, title=None, joint_names=None,
                       uirevision="skeleton-animation") -> go.Figure:
    """One or more skeletons walking, as a 3-D plotly animation with play/pause and a slider.

    Frames are sampled to about `target_fps` (:func:`sample_frames`); a motion shorter than the
    longest holds its last pose. Axis ranges are fixed over every frame of every motion (plus
    offsets), the camera is fixed and ``uirevision`` keeps it where the user put it while playing
    and when the app reruns. A ground grid lies at y = 0.

    Parameters
    ----------
    motions : array_like (F, J, 3) or sequence of them
        Joint positions per frame in walkfit's axes (metres, +Y up, walking along +Z).
        Frame counts and joint counts may differ between motions.
    parents : array_like of int (J,), or a sequence of them, one per motion
        Parent of each joint (``-1`` for the root, parent before child).
    frame_rate : float
        Frames per second of the motions, > 0.
    target_fps : float
        Playback rate to sample to, > 0 (never above `frame_rate`).
    names : sequence of str, optional
        Legend names; default ``'skeleton 1'``, ...
    colors : sequence of str, optional
        One colour per motion; default red, blue, green, ... (procedural red, mocap blue).
    offsets : array_like, shape (M, 3) or (3,), optional
        Translation added to each motion (walkfit axes, metres). None overlays the motions (as in
        the paper's Fig. 7); :func:`side_by_side_offsets` places them side by side.
    title : str, optional
    joint_names : sequence of str, optional
        Hover names of the first motion's joints.
    uirevision : str
        Kept in the layout and scene so the camera survives reruns.

    Returns
    -------
    plotly.graph_objects.Figure
        ``data``: ground grid, then per motion a bones trace (J - 1 segments) and a joints trace;
        ``frames``: one per sampled time, updating the motion traces; ``layout.sliders`` and
        ``layout.updatemenus`` (Play / Pause).

    Examples
    --------
    >>> t = np.linspace(0, 1, 121)[:, None]
    >>> walk = np.stack([np.hstack([0 * t, 0.9 + 0 * t, t]), np.hstack([0 * t, 0 * t, t])], axis=1)
    >>> fig = skeleton_animation(walk, [-1, 0], frame_rate=120)
    >>> len(fig.frames), len(fig.data)
    (31, 3)
    """
    arrays, bones = _check_motions(motions, parents)
    m = len(arrays)
    names = _check_labels(names, "names", m, lambda i: f"skeleton {i + 1}")
    colors = _check_labels(colors, "colors", m, lambda i: _COLOURS[i % len(_COLOURS)])
    if offsets is None:
        shifts = np.zeros((m, 3))
    else:
        shifts = np.asarray(offsets, dtype=float)
        if shifts.shape == (3,):
            shifts = np.tile(shifts, (m, 1))
        if shifts.shape != (m, 3) or not np.all(np.isfinite(shifts)):
            raise ValueError(f"offsets: expected a finite array of shape ({m}, 3) or (3,), "
                             f"got shape {shifts.shape}")
    plots = [to_plot_axes(a + s) for a, s in zip(arrays, shifts)]
    n_frames = max(a.shape[0] for a in arrays)
    idx, fps = sample_frames(n_frames, frame_rate, target_fps)
    bounds = scene_bounds(np.concatenate([p.reshape(-1, 3) for p in plots]))

    first = []
    for i, plot in enumerate(plots):
        first += _pose_traces(plot[0], bones[i], colors[i], names[i],
                              joint_names if i == 0 else None)
    fig = go.Figure(data=[ground_grid(bounds), *first])
    motion_traces = list(range(1, 1 + 2 * m))
    frames = []
    for n, k in enumerate(idx):
        data = []
        for i, plot in enumerate(plots):
            data += _pose_frame_traces(plot[min(k, len(plot) - 1)], bones[i])
        frames.append(go.Frame(data=data, traces=motion_traces, name=str(n)))
    fig.frames = frames
    fig.update_layout(scene=_scene(bounds, uirevision), uirevision=uirevision, title=title,
                      margin={"l": 0, "r": 0, "t": 40 if title else 10, "b": 0},
                      updatemenus=[_play_buttons(1000.0 / fps)],
                      sliders=[_slider(idx / frame_rate)],
                      legend={"x": 0.01, "y": 0.99})
    return fig


def _play_buttons(frame_ms) -> dict:
    play = {"frame": {"duration": frame_ms, "redraw": True}, "fromcurrent": True,
            "transition": {"duration": 0}, "mode": "immediate"}
    pause = {"frame": {"duration": 0, "redraw": False}, "transition": {"duration": 0},
             "mode": "immediate"}
    return {"type": "buttons", "direction": "left", "showactive": False, "x": 0.0, "y": 0.0,
            "xanchor": "left", "yanchor": "top", "pad": {"t": 10, "r": 10},
            "buttons": [{"label": "▶ Play", "method": "animate", "args": [None, play]},
                        {"label": "❚❚ Pause", "method": "animate", "args": [[None], pause]}]}


def _slider(times) -> dict:
    step_args = {"frame": {"duration": 0, "redraw": True}, "transition": {"duration": 0},
                 "mode": "immediate"}
    steps = [{"label": f"{t:.2f}", "method": "animate", "args": [[str(n)], step_args]}
             for n, t in enumerate(times)]
    return {"active": 0, "x": 0.15, "len": 0.85, "y": 0.0, "yanchor": "top",
            "pad": {"t": 10}, "currentvalue": {"prefix": "t = ", "suffix": " s"}, "steps": steps}
