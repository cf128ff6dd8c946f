"""A walk of many steps as a 3-D animation, built fast enough to follow a slider.

:func:`walk_steps_animation` draws what :func:`walkfit.plotting.skeleton_animation`
draws (the ground, the footprints, each walker's bones and joints, Play / Pause and a time
slider, the camera following the walkers) for walks of several cycles. The scene is that
function's; the animation's frames are written here as plain numpy arrays instead of plotly
objects, which plotly would check one property at a time: a few hundred frames are built in a
few tens of milliseconds instead of seconds, and travel to the browser as binary arrays.

Each skeleton's bones are one line through a walk around the tree (down each branch and back up
it), so the line needs no breaks: the way back retraces the bones already drawn.
"""
from __future__ import annotations

import numpy as np
import plotly.graph_objects as go

from walkfit._validation import check_positive, with_options
from walkfit.errors import InputError
from walkfit.plotting import _scene3d as scene3d
from walkfit.plotting import _skeleton3d as skeleton3d
from walkfit.plotting._colours import MOTION_COLOURS
from walkfit.plotting._scene3d import check_labels, to_plot_axes
from walkfit.plotting._skeleton3d import AnimationSettings

__all__ = ["PlainFramesFigure", "bone_walk", "walk_steps_animation"]


def bone_walk(parents) -> np.ndarray:
    """Joint indices of a walk around a skeleton's tree that passes along every bone.

    Depth first from the root: each child is visited and the walk comes back to its parent, so
    consecutive joints of the walk are always a bone (a parent and its child).

    Parameters
    ----------
    parents : array_like of int, shape (J,)
        Parent of each joint (-1 for the root, parent before child).

    Returns
    -------
    ndarray of int, shape (2 J - 1,)

    Examples
    --------
    >>> bone_walk([-1, 0, 1, 0]).tolist()
    [0, 1, 2, 1, 0, 3, 0]
    """
    parents = skeleton3d.check_parents(parents)
    children = [[] for _ in parents]
    for joint, parent in enumerate(parents[1:], start=1):
        children[parent].append(joint)
    walk, stack = [], [(0, False)]
    while stack:
        joint, back = stack.pop()
        walk.append(joint if not back else parents[joint])
        if not back:
            for child in reversed(children[joint]):
                stack.extend([(child, True), (child, False)])
    return np.array(walk)


def _frames(plots, walks, idx, windows, first_trace, decimals=4) -> list:
    traces = list(range(first_trace, first_trace + 2 * len(plots)))
    frames = []
    for n, k in enumerate(idx):
        data = []
        for plot, walk in zip(plots, walks):
            pose = np.round(plot[min(k, len(plot) - 1)], decimals)
            line = pose[walk]
            data += [{"type": "scatter3d", "x": line[:, 0], "y": line[:, 1], "z": line[:, 2]},
                     {"type": "scatter3d", "x": pose[:, 0], "y": pose[:, 1], "z": pose[:, 2]}]
        frame = {"data": data, "traces": traces, "name": str(n)}
        if windows is not None:
            frame["layout"] = {"scene": {"xaxis": {"range": np.round(windows[n], 4).tolist()}}}
        frames.append(frame)
    return frames


class PlainFramesFigure(go.Figure):
    """A plotly figure whose animation frames are kept as plain dicts of numpy arrays.

    Its data and layout are an ordinary figure's; :meth:`to_dict` (what ``st.plotly_chart`` and
    ``plotly.io.to_json`` read) adds the frames as they are, without turning each into checked
    plotly objects.
    """

    def __init__(self, figure: dict):
        figure = dict(figure)
        frames = figure.pop("frames", [])
        super().__init__(figure)
        self._plain_frames = frames

    def to_dict(self) -> dict:
        out = super().to_dict()
        out["frames"] = self._plain_frames
        return out

    def to_plotly_json(self) -> dict:
        return self.to_dict()


#: :func:`walk_steps_animation`'s own default ``uirevision``.
_WALK_STEPS_SETTINGS = AnimationSettings(uirevision="walk-steps")
#: The fields of :class:`~walkfit.plotting.AnimationSettings` this animation has no use for.
_FIXED_FIELDS = ("joint_names", "camera", "trails", "feet", "as_dict")


def walk_steps_animation(motions, parents, *, frame_rate, settings: AnimationSettings | None = None,
                         **options) -> go.Figure:
    """Walks of several cycles, animated: :func:`~walkfit.plotting.skeleton_animation`'s
    picture, built fast.

    Parameters
    ----------
    motions : sequence of array_like, each (F, J, 3)
        Joint positions per frame (walkfit axes, metres), frame counts may differ.
    parents : array_like of int (J,)
        One skeleton's parents, shared by every motion.
    frame_rate : float
        As for :func:`~walkfit.plotting.skeleton_animation`.
    settings : AnimationSettings, optional
        Its ``target_fps``, ``names``, ``colors``, ``offsets``, ``title`` and ``uirevision``
        (default ``'walk-steps'``), as for :func:`~walkfit.plotting.skeleton_animation`; the
        camera follows, the footprints of LOA1 skeletons are drawn, and the other fields must
        keep their defaults.
    **options
        Those fields of :class:`~walkfit.plotting.AnimationSettings`, replacing ``settings``'s.

    Returns
    -------
    PlainFramesFigure
        The same traces as :func:`~walkfit.plotting.skeleton_animation` and, in
        ``to_dict()['frames']``, one frame per sampled time (each bones trace a line along
        :func:`bone_walk`).

    Examples
    --------
    >>> t = np.linspace(0, 1, 121)[:, None]
    >>> walk = np.stack([np.hstack([0 * t, 0.9 + 0 * t, t]), np.hstack([0 * t, 0 * t, t])], axis=1)
    >>> frames = walk_steps_animation([walk], [-1, 0], frame_rate=120).to_dict()["frames"]
    >>> len(frames), frames[30]["data"][0]["z"].tolist()
    (31, [1.0, 0.0, 1.0])
    """
    settings = with_options(settings, AnimationSettings, options, default=_WALK_STEPS_SETTINGS)
    changed = [name for name in _FIXED_FIELDS
               if getattr(settings, name) != getattr(_WALK_STEPS_SETTINGS, name)]
    if changed:
        raise InputError(f"walk_steps_animation draws with the default {', '.join(changed)}; "
                         f"got {', '.join(f'{n}={getattr(settings, n)!r}' for n in changed)}")
    names, colors, offsets = settings.names, settings.colors, settings.offsets
    target_fps, title, uirevision = settings.target_fps, settings.title, settings.uirevision
    arrays, bones = skeleton3d._check_motions(list(motions), parents)
    frame_rate = check_positive(frame_rate, "frame_rate")
    m = len(arrays)
    names = check_labels(names, "names", m, lambda i: f"skeleton {i + 1}")
    colors = check_labels(colors, "colors", m, lambda i: MOTION_COLOURS[i % len(MOTION_COLOURS)])
    plots = [to_plot_axes(a + s) for a, s in zip(arrays, skeleton3d._check_offsets(offsets, m))]
    idx, fps = skeleton3d.sample_frames(max(len(p) for p in plots), frame_rate, target_fps)
    bounds, windows = skeleton3d._view(plots, idx, frame_rate, "follow")
    world = scene3d.ground_traces(*scene3d.ground_extent(
        np.concatenate([p.reshape(-1, 3) for p in plots]), [windows.min(), windows.max()]))
    poses = []
    for plot, bone, colour, name in zip(plots, bones, colors, names):
        if skeleton3d._is_loa1(bone):
            prints = scene3d.foot_contacts(plot, skeleton3d.LOA1_FEET, frame_rate)
            world.append(scene3d.footprint_trace(prints, colour, name))
        poses += skeleton3d.pose_traces(plot[0], bone, colour, name)
    layout = skeleton3d._figure_layout(scene3d.scene_layout(bounds, uirevision), title, uirevision)
    figure = go.Figure(data=[*world, *poses], layout=layout).to_dict()
    figure["layout"]["updatemenus"] = [skeleton3d.play_buttons(1000.0 / fps)]
    figure["layout"]["sliders"] = [skeleton3d.time_slider(idx / frame_rate)]
    figure["frames"] = _frames(plots, [bone_walk(parents)] * m, idx, windows, len(world))
    return PlainFramesFigure(figure)
