"""The 3-D scene of walkfit's skeleton figures: axes, a camera that follows the walkers, the ground
with the feet's contacts, and trails.

Axes: walkfit's positions are (x, y, z) with +Y up, the walker facing +Z and +X the walker's left.
Plotly's 3-D scene turns about its z axis, so walkfit's axes are drawn as plot axes
``(plot x, plot y, plot z) = (z, x, y)`` (a cyclic permutation, so handedness is kept): the walk
goes along the horizontal plot x axis, up is plot z, and the camera's ``up`` is ``(0, 0, 1)``.

The camera looks from the walker's right, a little ahead and above, with an orthographic
projection (lengths at the front and the back of the scene are drawn alike, so two walkers can
be compared by eye). A camera that **follows** the walkers moves along the walk at a constant
speed (the least-squares line through the roots' forward positions against time, see
:func:`camera_track`): each animation frame sets the forward axis range to a window around it,
so the scene is only as long as the walkers need and they fill its height, while the world (the
ground, the footprints, the trails) stays put and the axis ticks give true positions.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from walkfit._validation import check_positive
from walkfit.errors import InputError
from walkfit.plotting._colours import GRID_COLOUR, GROUND_COLOUR, lighter

#: The direction the camera looks from (plot axes: ahead, the walker's left, up).
VIEW_DIRECTION = np.array([0.28, -1.0, 0.16])
#: The box's height in plotly's aspect-ratio units. An orthographic view's size does not depend on
#: the eye's distance; the aspect ratio scales it instead, and at 1.75 the box's height (the walkers'
#: plus a pad) fills about nine tenths of the scene's height, whatever the box's length.
BOX_HEIGHT = 1.75
#: Height of a 3-D skeleton chart, pixels.
CHART_HEIGHT = 560
#: Metres added around what the scene shows.
PAD = 0.1
#: Metres between the ground's grid lines.
GROUND_STEP = 0.5
#: Metres the ground reaches beside the walkers.
GROUND_MARGIN = 0.3
#: A foot touches the ground while its contact joint is at most this far (m) above its lowest point
#: in the motion ...
CONTACT_HEIGHT = 0.03
#: ... and moves slower than this over the ground (m/s).
CONTACT_SPEED = 0.5
#: How much lighter than their walker trails and footprints are (0: the same colour, 1: white).
TRAIL_LIGHTNESS = 0.45
FOOTPRINT_LIGHTNESS = 0.3
#: Camera modes of :func:`walkfit.plotting.skeleton_animation`.
CAMERAS = ("follow", "fixed")


def to_plot_axes(points) -> np.ndarray:
    """walkfit (x, y, z) -> plot axes (z, x, y); shape ``(..., 3)`` kept.

    Examples
    --------
    >>> to_plot_axes([1.0, 2.0, 3.0])
    array([3., 1., 2.])
    """
    points = np.asarray(points, dtype=float)
    return points[..., [2, 0, 1]]


def scene_bounds(points_plot) -> np.ndarray:
    """Axis ranges ``(3, 2)`` (plot axes) around points ``(..., 3)``, padded, with the ground
    (plot z = 0) inside and the top a pad above the highest point.

    Examples
    --------
    >>> scene_bounds([[0.0, 0.0, 1.7], [1.0, 0.2, 0.1]]).round(2).tolist()
    [[-0.1, 1.1], [-0.1, 0.3], [0.0, 1.8]]
    """
    flat = np.asarray(points_plot, dtype=float).reshape(-1, 3)
    low, high = flat.min(axis=0) - PAD, flat.max(axis=0) + PAD
    low[2] = min(flat[:, 2].min(), 0.0)
    return np.stack([low, high], axis=1)


def camera_track(roots, frame_rate) -> np.ndarray:
    """Where a camera moving at constant speed along the walk is, at every frame.

    Parameters
    ----------
    roots : array_like, shape (F,)
        Forward position (plot x = walkfit z, metres) of the walkers' roots at each frame (the
        mean over the walkers).
    frame_rate : float
        Frames per second, > 0.

    Returns
    -------
    ndarray, shape (F,)
        The least-squares line through ``roots`` against time, at each frame: the walkers swing
        a few centimetres about it as they speed up and slow down within a step.

    Examples
    --------
    >>> camera_track([0.0, 0.15, 0.2, 0.35], 10.0).round(3).tolist()
    [0.01, 0.12, 0.23, 0.34]
    """
    roots = np.asarray(roots, dtype=float).ravel()
    frame_rate = check_positive(frame_rate, "frame_rate")
    if roots.size < 2:
        return roots.copy()
    times = np.arange(roots.size) / frame_rate
    speed, start = np.polyfit(times, roots, 1)
    return start + speed * times


def follow_window(plots, frames, track) -> np.ndarray:
    """The forward window ``[low, high]`` about the camera that holds every walker at every frame.

    Parameters
    ----------
    plots : sequence of array_like, each (F_i, J_i, 3)
        The walkers in plot axes.
    frames : array_like of int, shape (N,)
        The frames shown (a walker shorter than a frame holds its last pose).
    track : array_like, shape (F,)
        :func:`camera_track`, one position per frame.

    Returns
    -------
    ndarray, shape (2,)
        Offsets from the camera's position, padded by :data:`PAD`.
    """
    frames = np.asarray(frames, dtype=int)
    track = np.asarray(track, dtype=float)
    low, high = np.inf, -np.inf
    for plot in plots:
        ahead = plot[np.minimum(frames, len(plot) - 1), :, 0] - track[frames][:, None]
        low, high = min(low, ahead.min()), max(high, ahead.max())
    return np.array([low - PAD, high + PAD])


def foot_contacts(positions_plot, feet, frame_rate) -> list[np.ndarray]:
    """The footprints of a walk: where each foot rests on the ground, as a heel-to-toe segment.

    A foot rests while its contact joint (the second of its pair, the toe) is within
    :data:`CONTACT_HEIGHT` of its lowest point in the motion and slower than
    :data:`CONTACT_SPEED` over the ground. Each run of such frames leaves one footprint: the
    ground points below the pair's joints, their medians over the run.

    Parameters
    ----------
    positions_plot : array_like, shape (F, J, 3)
        The walk in plot axes.
    feet : sequence of (int, int)
        Per foot, the joints that bound its print (e.g. ankle and toe base).
    frame_rate : float
        Frames per second, > 0.

    Returns
    -------
    list of ndarray, each (2, 3)
        Footprint segments on the ground (plot z = 0), in time order per foot.
    """
    pos = np.asarray(positions_plot, dtype=float)
    frame_rate = check_positive(frame_rate, "frame_rate")
    prints = []
    for back, front in feet:
        height = pos[:, front, 2]
        speed = np.linalg.norm(np.gradient(pos[:, front, :2], axis=0), axis=1) * frame_rate \
            if len(pos) > 1 else np.zeros(1)
        resting = (height <= height.min() + CONTACT_HEIGHT) & (speed <= CONTACT_SPEED)
        for start, stop in _runs(resting):
            ground = np.median(pos[start:stop][:, [back, front]], axis=0)
            ground[:, 2] = 0.0
            prints.append(ground)
    return prints


def _runs(mask) -> list[tuple[int, int]]:
    """``[start, stop)`` of each run of True in a 1-D boolean array."""
    edges = np.diff(np.concatenate([[0], np.asarray(mask, dtype=int), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)))


def _depth(value) -> int:
    """How deeply sequences nest in `value` (0 for a number; an empty sequence counts as one level)."""
    if isinstance(value, (list, tuple, np.ndarray)):
        return 1 + max((_depth(v) for v in value), default=0)
    return 0


def check_joint_lists(values, name, n_motions, n_joints, pairs=False) -> list:
    """Per motion, a list of joint indices (or index pairs) that exist in it.

    ``values`` is None (nothing for any motion), one list for every motion (of indices, or of
    pairs), or one such list per motion.
    """
    if values is None:
        return [[] for _ in range(n_motions)]
    items = list(values)
    shared = 2 if pairs else 1
    per_motion = len(items) > 0 and _depth(items) == shared + 1
    lists = items if per_motion else [items] * n_motions
    if len(lists) != n_motions:
        raise InputError(f"{name}: got {len(lists)} lists for {n_motions} motions")
    out = []
    for i, (joints, count) in enumerate(zip(lists, n_joints)):
        try:
            arr = np.asarray(joints, dtype=int).reshape((-1, 2) if pairs else (-1,))
        except (TypeError, ValueError) as exc:
            raise InputError(f"{name}: expected joint indices{' in pairs' if pairs else ''}, got "
                             f"{joints!r}") from exc
        if arr.size and (arr.min() < 0 or arr.max() >= count):
            raise InputError(f"{name}: joint indices of motion {i} must be in [0, {count - 1}], "
                             f"got {arr.tolist()}")
        out.append([tuple(p) for p in arr.tolist()] if pairs else arr.tolist())
    return out


def ground_traces(x_range, y_range, step=GROUND_STEP) -> list[dict]:
    """The ground (plot z = 0) under `x_range` x `y_range`: a plane and grid lines every `step` m.

    Like every trace of this module, a plotly trace dict (``type`` and properties, plain lists):
    ``go.Figure`` takes them as they are, and a page can send them unvalidated (``as_dict``).
    """
    (x0, x1), (y0, y1) = x_range, y_range
    plane = dict(type="mesh3d", x=[x0, x1, x1, x0], y=[y0, y0, y1, y1], z=[-0.002] * 4, i=[0, 0],
                 j=[1, 2], k=[2, 3], color=GROUND_COLOUR, opacity=1.0, hoverinfo="skip", name="ground",
                 showlegend=False, flatshading=True, lighting={"ambient": 1.0, "diffuse": 0.0,
                                                               "specular": 0.0})
    xs, ys = [], []
    for x in np.arange(np.ceil(x0 / step), np.floor(x1 / step) + 1) * step:
        xs += [float(x), float(x), None]
        ys += [float(y0), float(y1), None]
    for y in np.arange(np.ceil(y0 / step), np.floor(y1 / step) + 1) * step:
        xs += [float(x0), float(x1), None]
        ys += [float(y), float(y), None]
    zs = [None if v is None else 0.0 for v in xs]
    grid = dict(type="scatter3d", x=xs, y=ys, z=zs, mode="lines", name="ground grid", hoverinfo="skip",
                line={"color": GRID_COLOUR, "width": 2}, showlegend=False)
    return [plane, grid]


def paths_trace(paths, colour, name, width, legendgroup) -> dict:
    """One line trace through each of `paths` (each ``(N, 3)``, plot axes), ``None`` between them."""
    xs, ys, zs = [], [], []
    for path in paths:
        for coords, out in zip(np.round(np.asarray(path, dtype=float), 4).T, (xs, ys, zs)):
            out += [*coords.tolist(), None]
    return dict(type="scatter3d", x=xs, y=ys, z=zs, mode="lines", name=name, legendgroup=legendgroup,
                showlegend=False, hoverinfo="skip", line={"color": colour, "width": width})


def footprint_trace(prints, colour, name) -> dict:
    """The footprints (heel-to-toe segments) of one walker, in a lighter shade of its colour."""
    return paths_trace(prints, lighter(colour, FOOTPRINT_LIGHTNESS), f"{name} footprints", 14, name)


def trail_trace(paths, colour, name) -> dict:
    """Paths of joints (each ``(N, 3)``) in a lighter shade of their walker's `colour`."""
    return paths_trace(paths, lighter(colour, TRAIL_LIGHTNESS), f"{name} trails", 3, name)


def joint_paths(plot, joints, max_points=120) -> list[np.ndarray]:
    """The paths of `joints` over the motion ``plot (F, J, 3)``, at most `max_points` each."""
    every = max(1, int(np.ceil(len(plot) / max_points)))
    rows = np.unique(np.r_[np.arange(0, len(plot), every), len(plot) - 1])
    return [plot[rows, j] for j in joints]


def scene_layout(bounds, uirevision) -> dict:
    """The scene: axis ranges ``bounds (3, 2)`` drawn at equal scale, the box's height
    :data:`BOX_HEIGHT`, seen orthographically from :data:`VIEW_DIRECTION`; the forward axis has
    no title (it would overlap its tick labels), its ticks read in metres.

    Examples
    --------
    >>> scene = scene_layout(np.array([[0.0, 2.0], [-0.3, 0.3], [0.0, 1.8]]), "u")
    >>> scene["xaxis"]["title"]["text"], scene["xaxis"]["ticksuffix"], scene["zaxis"]["title"]["text"]
    ('', ' m', 'up (m)')
    """
    span = bounds[:, 1] - bounds[:, 0]
    ratio = span / span[2] * BOX_HEIGHT
    eye = VIEW_DIRECTION / np.linalg.norm(VIEW_DIRECTION) * 2.0
    axis = {"showbackground": False, "zeroline": False, "showspikes": False}
    return {
        # plotly puts a 3-D axis title on top of its tick labels under this camera: the forward
        # axis says its unit on the ticks instead, and the direction is the walk's own
        "xaxis": {**axis, "range": bounds[0].tolist(), "title": {"text": ""}, "ticksuffix": " m",
                  "showgrid": False},
        "yaxis": {**axis, "range": bounds[1].tolist(), "title": {"text": ""}, "showgrid": False,
                  "showticklabels": False},
        "zaxis": {**axis, "range": bounds[2].tolist(), "title": {"text": "up (m)"},
                  "gridcolor": "#e6e6e6", "dtick": 0.5},
        "aspectmode": "manual",
        "aspectratio": {"x": float(ratio[0]), "y": float(ratio[1]), "z": float(ratio[2])},
        "camera": {"up": {"x": 0, "y": 0, "z": 1},
                   "eye": {"x": float(eye[0]), "y": float(eye[1]), "z": float(eye[2])},
                   "center": {"x": 0, "y": 0, "z": 0}, "projection": {"type": "orthographic"}},
        "uirevision": uirevision,
    }


def ground_extent(points_plot, forward) -> tuple[list[float], list[float]]:
    """The ground's forward and sideways ranges: `forward` ``(2,)`` and the points' sideways extent
    with :data:`GROUND_MARGIN` either side."""
    flat = np.asarray(points_plot, dtype=float).reshape(-1, 3)
    side = [float(flat[:, 1].min() - GROUND_MARGIN), float(flat[:, 1].max() + GROUND_MARGIN)]
    return [float(forward[0]), float(forward[1])], side


def check_labels(values, name, n, default) -> list[str]:
    """`n` strings, one per motion (`default(i)` for each when None)."""
    if values is None:
        return [default(i) for i in range(n)]
    if isinstance(values, str):
        values = [values]
    values = list(values) if isinstance(values, Sequence) else [values]
    if len(values) != n or not all(isinstance(v, str) for v in values):
        raise InputError(f"{name}={values!r}: expected {n} string(s), one per motion")
    return values
