"""Plotly 3-D figures of skeletons: still poses, walking animations, and two walks compared.

A skeleton is drawn from joint positions and a parents array (parent before child, root ``-1``):
every joint with a parent gives one bone, a line segment from the parent; the bones of one pose
are one ``Scatter3d`` line trace with ``None`` between segments, and its joints a marker trace.
The scene (axes, the camera that follows the walkers, the ground, footprints and trails) is
:mod:`walkfit.plotting._scene3d`'s.

* :func:`skeleton_pose`: one still pose.
* :func:`skeleton_animation`: one or more walks playing, with Play / Pause and a time slider.
* :func:`compare_walks`: the procedural walk (red) and a motion-capture walk (blue), overlaid on
  one root path (as the paper's Fig. 7) or side by side (as its Fig. 12).
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import plotly.graph_objects as go

from walkfit._validation import (
    check_bool,
    check_integer,
    check_option,
    check_positive,
    check_scalar,
    set_fields,
    with_options,
)
from walkfit.errors import InputError
from walkfit.plotting import _scene3d as scene3d
from walkfit.plotting._colours import MOCAP_COLOUR, MOTION_COLOURS, PROCEDURAL_COLOUR
from walkfit.plotting._scene3d import check_labels, to_plot_axes
from walkfit.walk._skeleton import LOA1_JOINTS, LOA1_PARENTS

__all__ = ["AnimationSettings", "LOA1_FEET", "LOA1_TRAILS", "MOCAP_COLOUR", "PROCEDURAL_COLOUR", "bone_pairs",
           "check_parents", "check_positions", "compare_walks", "on_root_path", "sample_frames",
           "segment_coordinates", "side_by_side_offsets", "skeleton_animation", "skeleton_pose",
           "to_plot_axes"]

#: The feet of an LOA1 skeleton as (ankle, toe base) joint pairs: their footprints on the ground.
LOA1_FEET = tuple((LOA1_JOINTS.index(f"{side}_ankle"), LOA1_JOINTS.index(f"{side}_toe"))
                  for side in "lr")
#: The LOA1 joints whose paths are drawn as trails: the ankles and the wrists.
LOA1_TRAILS = tuple(LOA1_JOINTS.index(name) for name in ("l_ankle", "r_ankle", "l_wrist", "r_wrist"))
#: The two layouts of :func:`compare_walks`.
COMPARE_LAYOUTS = ("overlay", "side by side")
#: Metres between the two walkers of a side-by-side comparison, along the walk.
SIDE_BY_SIDE_SPACING = 1.3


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
    InputError
        Naming `name`, the bad value and what was expected.
    """
    arr = np.asarray(parents)
    if arr.ndim != 1 or arr.size == 0 or not (np.issubdtype(arr.dtype, np.integer)
                                             or (arr.dtype.kind == "f" and np.all(arr == np.round(arr)))):
        raise InputError(f"{name}: expected a non-empty 1-D integer array of shape (J,), "
                         f"got shape {arr.shape} dtype {arr.dtype}")
    arr = arr.astype(int)
    if n_joints is not None and arr.size != n_joints:
        raise InputError(f"{name}: has {arr.size} joints but the positions have {n_joints}")
    bad = [j for j in range(arr.size) if (j == 0 and arr[j] != -1) or (j > 0 and not 0 <= arr[j] < j)]
    if bad:
        j = bad[0]
        raise InputError(f"{name}[{j}] = {arr[j]}: expected -1 for joint 0 and a parent index in "
                         f"[0, {j - 1}] for joint j > 0 (parent before child)")
    return arr


def check_positions(positions, name, shape_text) -> np.ndarray:
    """Validate finite positions whose last axis is xyz; ``shape_text`` is ``'(J, 3)'`` or
    ``'(F, J, 3)'`` and fixes the number of dimensions."""
    ndim = shape_text.count(",") + 1
    try:
        arr = np.asarray(positions, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name}: expected a float array of shape {shape_text}") from exc
    if arr.ndim != ndim or arr.shape[-1] != 3 or 0 in arr.shape:
        raise InputError(f"{name}: expected shape {shape_text}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name}: holds NaN or infinite values")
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


def side_by_side_offsets(n, spacing=0.8, axis="x") -> np.ndarray:
    """Offsets (walkfit axes) that place `n` skeletons next to each other, centred.

    Parameters
    ----------
    n : int
        Number of skeletons, >= 1.
    spacing : float
        Metres between neighbours, >= 0.
    axis : {'x', 'z'}
        ``'x'``: sideways, the first furthest to the walker's left (+x). ``'z'``: along the walk,
        the first furthest back; seen from the side (walkfit's camera), that puts them side by
        side on the screen, the first on the left.

    Returns
    -------
    ndarray, shape (n, 3)

    Examples
    --------
    >>> side_by_side_offsets(2).tolist()
    [[0.4, 0.0, 0.0], [-0.4, 0.0, 0.0]]
    >>> side_by_side_offsets(2, 1.0, axis="z").tolist()
    [[0.0, 0.0, -0.5], [0.0, 0.0, 0.5]]
    """
    n = check_integer(n, "n", min_val=1)
    spacing = check_scalar(spacing, "spacing", min_val=0.0, unit="m")
    check_option(axis, "axis", ("x", "z"))
    offsets = np.zeros((n, 3))
    centred = ((n - 1) / 2 - np.arange(n)) * spacing
    if axis == "x":
        offsets[:, 0] = centred
    else:
        offsets[:, 2] = -centred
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
    n_frames = check_integer(n_frames, "n_frames", min_val=1)
    frame_rate = check_positive(frame_rate, "frame_rate")
    fps = min(check_positive(target_fps, "target_fps"), frame_rate)
    duration = (n_frames - 1) / frame_rate
    count = int(np.floor(duration * fps + 1e-9)) + 1
    idx = np.minimum(np.rint(np.arange(count) * frame_rate / fps).astype(int), n_frames - 1)
    return idx, fps


def on_root_path(positions, root_path) -> np.ndarray:
    """A walk moved, frame by frame, so that its root follows `root_path`.

    The joints keep their places relative to the root, which is what the objective compares
    (:mod:`walkfit.fitting._objective`); two walks on one root path differ only there.

    Parameters
    ----------
    positions : array_like, shape (F, J, 3)
        The walk; joint 0 is the root.
    root_path : array_like, shape (F', 3)
        The root positions to follow; frames past its end keep its last position.

    Returns
    -------
    ndarray, shape (F, J, 3)

    Examples
    --------
    >>> walk = np.array([[[0.0, 1.0, 0.0], [0.1, 0.5, 0.0]]])
    >>> on_root_path(walk, [[0.0, 0.9, 2.0]]).tolist()
    [[[0.0, 0.9, 2.0], [0.1, 0.4, 2.0]]]
    """
    pos = check_positions(positions, "positions", "(F, J, 3)")
    path = check_positions(root_path, "root_path", "(F, 3)")
    target = path[np.minimum(np.arange(len(pos)), len(path) - 1)]
    return pos - pos[:, :1] + target[:, None]


def pose_traces(points_plot, bones, color, name, joint_names=None) -> list[dict]:
    """Bones (one line trace) and joints (one marker trace) of one pose, ``points_plot (J, 3)``
    (plotly trace dicts, as :func:`walkfit.plotting._scene3d.ground_traces`)."""
    bx, by, bz = (c.tolist() for c in segment_coordinates(points_plot, bones))
    joints = np.round(points_plot, 4)
    bone_trace = dict(type="scatter3d", x=bx, y=by, z=bz, mode="lines", name=name, legendgroup=name,
                      line={"color": color, "width": 7}, hoverinfo="skip")
    joint_trace = dict(type="scatter3d", x=joints[:, 0].tolist(), y=joints[:, 1].tolist(),
                       z=joints[:, 2].tolist(), mode="markers", name=f"{name} joints", legendgroup=name,
                       showlegend=False, marker={"color": color, "size": 3.5})
    if joint_names is not None:
        joint_trace.update(text=list(joint_names), hovertemplate="%{text}<extra></extra>")
    return [bone_trace, joint_trace]


def _pose_frame_traces(points_plot, bones) -> list[dict]:
    """The coordinates-only traces a frame sends for one pose (bones, joints)."""
    bx, by, bz = (c.tolist() for c in segment_coordinates(points_plot, bones))
    joints = np.round(points_plot, 4)
    return [dict(type="scatter3d", x=bx, y=by, z=bz),
            dict(type="scatter3d", x=joints[:, 0].tolist(), y=joints[:, 1].tolist(), z=joints[:, 2].tolist())]


def _figure_layout(scene, title, uirevision) -> dict:
    """The layout of a skeleton figure around its `scene`."""
    layout = {"scene": scene, "uirevision": uirevision, "height": scene3d.CHART_HEIGHT,
              "margin": {"l": 0, "r": 0, "t": 40 if title else 10, "b": 0},
              "legend": {"x": 0.01, "y": 0.99, "bgcolor": "rgba(255,255,255,0.7)"}}
    if title is not None:
        layout["title"] = {"text": title}
    return layout


def _figure(spec: dict, as_dict: bool):
    """`spec` as the caller asked: the dict itself, or a (validated) ``go.Figure``."""
    return spec if as_dict else go.Figure(spec)


def skeleton_pose(positions, parents, *, color=MOCAP_COLOUR, name="skeleton", joint_names=None,
                  title=None, uirevision="skeleton-pose") -> go.Figure:
    """A still 3-D pose on the ground.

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
        Traces: ground plane, ground grid, bones (J - 1 segments), joints.

    Examples
    --------
    >>> fig = skeleton_pose([[0, 1, 0], [0, 0.5, 0], [0, 0, 0.1]], [-1, 0, 1])
    >>> [t.name for t in fig.data]
    ['ground', 'ground grid', 'skeleton', 'skeleton joints']
    """
    points = check_positions(positions, "positions", "(J, 3)")
    bones = bone_pairs(check_parents(parents, "parents", points.shape[0]))
    if joint_names is not None and len(joint_names) != points.shape[0]:
        raise InputError(f"joint_names: expected {points.shape[0]} names, got {len(joint_names)}")
    plot = to_plot_axes(points)
    bounds = scene3d.scene_bounds(plot)
    ground = scene3d.ground_traces(*scene3d.ground_extent(plot, bounds[0]))
    return go.Figure({"data": [*ground, *pose_traces(plot, bones, color, name, joint_names)],
                      "layout": _figure_layout(scene3d.scene_layout(bounds, uirevision), title, uirevision)})


def _check_motions(motions, parents):
    """-> list of (F, J, 3) arrays, list of (B, 2) bone arrays."""
    if isinstance(motions, np.ndarray) or (isinstance(motions, Sequence) and len(motions) > 0
                                           and np.ndim(motions[0]) == 2):
        motions = [motions]
    if not isinstance(motions, Sequence) or len(motions) == 0:
        raise InputError("motions: expected an array of shape (F, J, 3) or a non-empty "
                         "sequence of them")
    arrays = [check_positions(m, f"motions[{i}]", "(F, J, 3)") for i, m in enumerate(motions)]
    first = np.asarray(parents[0]) if isinstance(parents, Sequence) and len(parents) else None
    per_motion = first is not None and first.ndim == 1 and first.size > 1
    if per_motion:
        if len(parents) != len(arrays):
            raise InputError(f"parents: got {len(parents)} parents arrays for {len(arrays)} motions")
        plist = list(parents)
    else:
        plist = [parents] * len(arrays)
    bones = [bone_pairs(check_parents(p, f"parents[{i}]" if per_motion else "parents",
                                      a.shape[1]))
             for i, (p, a) in enumerate(zip(plist, arrays))]
    return arrays, bones


def _check_offsets(offsets, m) -> np.ndarray:
    if offsets is None:
        return np.zeros((m, 3))
    shifts = np.asarray(offsets, dtype=float)
    if shifts.shape == (3,):
        shifts = np.tile(shifts, (m, 1))
    if shifts.shape != (m, 3) or not np.all(np.isfinite(shifts)):
        raise InputError(f"offsets: expected a finite array of shape ({m}, 3) or (3,), "
                         f"got shape {shifts.shape}")
    return shifts


@dataclass(frozen=True)
class AnimationSettings:
    """How :func:`skeleton_animation` (and :func:`compare_walks`, :func:`walk_steps_animation`)
    draw their walkers, validated when made; pass it as ``settings=`` and/or its fields as
    keyword options.

    Parameters
    ----------
    target_fps : float, default 30
        Playback rate to sample to, > 0 (never above the motions' frame rate).
    names : sequence of str, optional
        Legend names; default ``'skeleton 1'``, ...
    colors : sequence of str, optional
        One colour per motion; default red, blue, green, ... (procedural red, mocap blue).
    offsets : array_like, shape (M, 3) or (3,), optional
        Translation added to each motion (walkfit axes, metres). None overlays the motions;
        :func:`side_by_side_offsets` places them side by side.
    title : str, optional
    joint_names : sequence of str, optional
        Hover names of the first motion's joints.
    camera : {'follow', 'fixed'}, default 'follow'
    trails : sequence of int, or one such sequence per motion, optional
        Joints whose paths over the whole motion are drawn (e.g. :data:`LOA1_TRAILS`).
    feet : 'auto', sequence of (int, int), one such sequence per motion, or None
        Per foot, the joints bounding its footprint (:func:`walkfit.plotting._scene3d.foot_contacts`).
        ``'auto'``: :data:`LOA1_FEET` for the motions of LOA1 skeletons (their parents are
        :data:`walkfit.walk.LOA1_PARENTS`), none for others.
    uirevision : str, default 'skeleton-animation'
        Kept in the layout and scene so the camera survives reruns.
    as_dict : bool, default False
        Return the figure as plotly's dict (``data``, ``layout``, ``frames``), built without
        plotly's validation (many times faster; ``go.Figure(d)`` of it is the figure returned
        otherwise), for an app that redraws it at every change.

    Examples
    --------
    >>> AnimationSettings(camera="fixed").camera
    'fixed'
    >>> AnimationSettings(camera="orbit")
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: camera = 'orbit' is not one of ('follow', 'fixed')
    """

    target_fps: float = 30.0
    names: Sequence[str] | None = None
    colors: Sequence[str] | None = None
    offsets: object = None
    title: str | None = None
    joint_names: Sequence[str] | None = None
    camera: str = "follow"
    trails: object = None
    feet: object = "auto"
    uirevision: str = "skeleton-animation"
    as_dict: bool = False

    def __post_init__(self):
        set_fields(self, target_fps=check_positive(self.target_fps, "target_fps"),
                   camera=check_option(self.camera, "camera", scene3d.CAMERAS),
                   as_dict=check_bool(self.as_dict, "as_dict"))


def skeleton_animation(motions, parents, *, frame_rate, settings: AnimationSettings | None = None,
                       **options) -> go.Figure | dict:
    """One or more skeletons walking, as a 3-D plotly animation with play/pause and a slider.

    Frames are sampled to about `target_fps` (:func:`sample_frames`); a motion shorter than the
    longest holds its last pose. With ``camera='follow'`` the forward axis range of each frame is
    a window about a camera moving along the walk at constant speed
    (:func:`walkfit.plotting._scene3d.camera_track`), so the walkers fill the scene's height; with
    ``'fixed'`` the ranges hold every frame of every motion. ``uirevision`` keeps the camera's
    direction and zoom where the user put them while playing and when the app reruns. The
    ground lies at y = 0 with, for the `feet` given, the walkers' footprints.

    Parameters
    ----------
    motions : array_like (F, J, 3) or sequence of them
        Joint positions per frame in walkfit's axes (metres, +Y up, walking along +Z).
        Frame counts and joint counts may differ between motions.
    parents : array_like of int (J,), or a sequence of them, one per motion
        Parent of each joint (``-1`` for the root, parent before child).
    frame_rate : float
        Frames per second of the motions, > 0.
    settings : AnimationSettings, optional
        The playback rate, names, colours, offsets, title, camera, trails, feet, ``uirevision``
        and ``as_dict`` (default ``AnimationSettings()``).
    **options
        Fields of :class:`AnimationSettings` that replace those of ``settings``
        (``names=['walk']``, ...); any other name is an :class:`~walkfit.errors.InputTypeError`.

    Returns
    -------
    plotly.graph_objects.Figure, or dict with `as_dict`
        ``data``: ground plane, ground grid, per motion its footprints and trails (when asked
        for), then per motion a bones trace (J - 1 segments) and a joints trace; ``frames``: one
        per sampled time, updating the bones and joints (and, following, the forward range);
        ``layout.sliders`` and ``layout.updatemenus`` (Play / Pause).

    Examples
    --------
    >>> t = np.linspace(0, 1, 121)[:, None]
    >>> walk = np.stack([np.hstack([0 * t, 0.9 + 0 * t, t]), np.hstack([0 * t, 0 * t, t])], axis=1)
    >>> fig = skeleton_animation(walk, [-1, 0], frame_rate=120)
    >>> len(fig.frames), len(fig.data), fig.frames[0].layout.scene.xaxis.range
    (31, 4, (-0.1, 0.1))
    """
    settings = with_options(settings, AnimationSettings, options)
    arrays, bones = _check_motions(motions, parents)
    m = len(arrays)
    names = check_labels(settings.names, "names", m, lambda i: f"skeleton {i + 1}")
    colors = check_labels(settings.colors, "colors", m,
                          lambda i: MOTION_COLOURS[i % len(MOTION_COLOURS)])
    plots = [to_plot_axes(a + s) for a, s in zip(arrays, _check_offsets(settings.offsets, m))]
    world = _marks(plots, bones, settings, colors, names, frame_rate)
    idx, fps = sample_frames(max(len(p) for p in plots), frame_rate, settings.target_fps)
    bounds, windows = _view(plots, idx, frame_rate, settings.camera)
    world[:0] = scene3d.ground_traces(*scene3d.ground_extent(
        np.concatenate([p.reshape(-1, 3) for p in plots]), [windows.min(), windows.max()]))
    first = []
    for i, plot in enumerate(plots):
        first += pose_traces(plot[0], bones[i], colors[i], names[i],
                             settings.joint_names if i == 0 else None)
    layout = _figure_layout(scene3d.scene_layout(bounds, settings.uirevision), settings.title,
                            settings.uirevision)
    layout.update(updatemenus=[play_buttons(1000.0 / fps)], sliders=[time_slider(idx / frame_rate)])
    follow = windows if settings.camera == "follow" else None
    spec = {"data": [*world, *first], "layout": layout,
            "frames": _frames(plots, bones, idx, follow, len(world))}
    return _figure(spec, settings.as_dict)


def _marks(plots, bones, settings: AnimationSettings, colors, names, frame_rate) -> list:
    """Each motion's footprints and trails (as ``settings`` asks for them), in plot axes."""
    n_joints = [p.shape[1] for p in plots]
    trail_joints = scene3d.check_joint_lists(settings.trails, "trails", len(plots), n_joints)
    feet = settings.feet
    if isinstance(feet, str):
        check_option(feet, "feet", ("auto",))
        feet = [LOA1_FEET if _is_loa1(b) else [] for b in bones]
    foot_pairs = scene3d.check_joint_lists(feet, "feet", len(plots), n_joints, pairs=True)
    marks = []
    for plot, joints, pairs, colour, name in zip(plots, trail_joints, foot_pairs, colors, names):
        if pairs:
            marks.append(scene3d.footprint_trace(scene3d.foot_contacts(plot, pairs, frame_rate),
                                                 colour, name))
        if joints:
            marks.append(scene3d.trail_trace(scene3d.joint_paths(plot, joints), colour, name))
    return marks


def _is_loa1(bones) -> bool:
    """Whether bones ``(B, 2)`` (child, parent) are those of the LOA1 skeleton."""
    return len(bones) == len(LOA1_PARENTS) - 1 and bool(np.all(bones[:, 1] == np.asarray(LOA1_PARENTS)[1:]))


def _view(plots, idx, frame_rate, camera):
    """Axis ranges ``(3, 2)`` of the first frame, and the forward window ``(N, 2)`` of each frame."""
    everything = np.concatenate([p.reshape(-1, 3) for p in plots])
    bounds = scene3d.scene_bounds(everything)
    if camera == "fixed":
        return bounds, np.tile(bounds[0], (len(idx), 1))
    n_frames = max(len(p) for p in plots)
    roots = np.mean([p[np.minimum(np.arange(n_frames), len(p) - 1), 0, 0] for p in plots], axis=0)
    track = scene3d.camera_track(roots, frame_rate)
    window = scene3d.follow_window(plots, idx, track)
    windows = track[idx][:, None] + window
    bounds[0] = windows[0]
    return bounds, windows


def _frames(plots, bones, idx, windows, first_trace) -> list:
    traces = list(range(first_trace, first_trace + 2 * len(plots)))
    frames = []
    for n, k in enumerate(idx):
        data = []
        for plot, bone in zip(plots, bones):
            data += _pose_frame_traces(plot[min(k, len(plot) - 1)], bone)
        window = None if windows is None else np.round(windows[n], 4).tolist()
        frame = {"data": data, "traces": traces, "name": str(n)}
        if window is not None:
            frame["layout"] = {"scene": {"xaxis": {"range": window}}}
        frames.append(frame)
    return frames


#: :func:`compare_walks`'s own defaults: the two walks' names and its ``uirevision``.
_COMPARE_SETTINGS = AnimationSettings(names=("procedural walk", "motion capture"),
                                      uirevision="compare-walks")


def compare_walks(procedural, mocap, parents, *, frame_rate, layout="overlay", trails=True,
                  settings: AnimationSettings | None = None, **options) -> go.Figure | dict:
    """The procedural walk (red) and a motion-capture walk (blue) of LOA1 skeletons, animated.

    Parameters
    ----------
    procedural, mocap : array_like, shape (F, 21, 3)
        LOA1 joint positions (walkfit axes, metres), both one gait cycle from K1.
    parents : array_like of int (21,), or a pair of them
    frame_rate : float
    layout : {'overlay', 'side by side'}
        ``'overlay'``: the procedural walk on the mocap walk's root path
        (:func:`on_root_path`), so the picture shows what the objective compares, as in the
        paper's Fig. 7. ``'side by side'``: each on its own root path, the procedural walk
        :data:`SIDE_BY_SIDE_SPACING` behind, so that it stands on the left (Fig. 12).
    trails : bool
        Draw the paths of the ankles and the wrists (:data:`LOA1_TRAILS`).
    settings : AnimationSettings, optional
        The names (a pair; default ``('procedural walk', 'motion capture')``), title, joint
        names, playback rate, camera, ``uirevision`` (default ``'compare-walks'``) and
        ``as_dict``, as :func:`skeleton_animation`'s; the colours, offsets and trails are this
        function's.
    **options
        Fields of :class:`AnimationSettings` that replace those of ``settings``.

    Returns
    -------
    plotly.graph_objects.Figure, or dict with `as_dict`
        :func:`skeleton_animation` of the two walks, with their footprints.
    """
    settings = with_options(settings, AnimationSettings, options, default=_COMPARE_SETTINGS)
    check_option(layout, "layout", COMPARE_LAYOUTS)
    procedural = check_positions(procedural, "procedural", "(F, J, 3)")
    mocap = check_positions(mocap, "mocap", "(F, J, 3)")
    if layout == "overlay":
        procedural, offsets = on_root_path(procedural, mocap[:, 0]), None
    else:
        offsets = side_by_side_offsets(2, SIDE_BY_SIDE_SPACING, axis="z")
    names = _COMPARE_SETTINGS.names if settings.names is None else settings.names
    return skeleton_animation([procedural, mocap], parents, frame_rate=frame_rate, settings=settings,
                              names=list(names), colors=[PROCEDURAL_COLOUR, MOCAP_COLOUR],
                              offsets=offsets, trails=LOA1_TRAILS if trails else None)


def play_buttons(frame_ms) -> dict:
    """Play / Pause buttons that play a figure's frames at `frame_ms` milliseconds each."""
    play = {"frame": {"duration": frame_ms, "redraw": True}, "fromcurrent": True,
            "transition": {"duration": 0}, "mode": "immediate"}
    pause = {"frame": {"duration": 0, "redraw": False}, "transition": {"duration": 0},
             "mode": "immediate"}
    return {"type": "buttons", "direction": "left", "showactive": False, "x": 0.0, "y": 0.0,
            "xanchor": "left", "yanchor": "top", "pad": {"t": 10, "r": 10},
            "buttons": [{"label": "▶ Play", "method": "animate", "args": [None, play]},
                        {"label": "❚❚ Pause", "method": "animate", "args": [[None], pause]}]}


def time_slider(times, prefix="t = ", suffix=" s", labels=None) -> dict:
    """A slider with one step per frame (frame names ``'0'``, ``'1'``, ...), labelled by `times`."""
    step_args = {"frame": {"duration": 0, "redraw": True}, "transition": {"duration": 0},
                 "mode": "immediate"}
    labels = [f"{t:.2f}" for t in times] if labels is None else list(labels)
    steps = [{"label": label, "method": "animate", "args": [[str(n)], step_args]}
             for n, label in enumerate(labels)]
    # the steps' own labels are transparent (dozens of them only clutter): the current one is
    # written above the slider
    return {"active": 0, "x": 0.15, "len": 0.85, "y": 0.0, "yanchor": "top", "pad": {"t": 10, "b": 0},
            "ticklen": 4, "minorticklen": 2, "font": {"color": "rgba(0,0,0,0)", "size": 8},
            "currentvalue": {"prefix": prefix, "suffix": suffix, "font": {"color": "#444", "size": 13}},
            "steps": steps}
