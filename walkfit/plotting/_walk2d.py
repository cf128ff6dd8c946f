"""Plotly 2-D figures of walks in the sagittal plane (z forward, y up), and of foot events.

* :func:`side_view`: a strobe picture of selected frames of a walk seen from the side, with
  optional markers and annotations; :func:`add_measure` and :func:`add_angle` draw the
  step length, leg angles and arm swing range on it.
* :func:`ankle_path_figure`: the swing ankle's two cubic Bézier curves, their control polygons,
  the ankle position at every frame (their spacing shows the ease) and a reference path.
* :func:`foot_events_figure`: foot height and speed against time with the key frames K1, K2, K3
  of each leg marked.

Sagittal coordinates are ``(z, y)`` in metres: forward along the horizontal axis, up along the
vertical one, drawn at equal scale.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from walkfit._validation import with_options
from walkfit.errors import InputError
from walkfit.plotting._colours import MOCAP_COLOUR, PROCEDURAL_COLOUR, SECOND_CURVE_COLOUR
from walkfit.plotting._skeleton3d import bone_pairs, check_parents, check_positions, segment_coordinates
from walkfit.walk._measures import sagittal_angle

#: Colours of the two legs in foot-event plots.
LEG_COLOURS: Mapping[str, str] = {"left": "#1f77b4", "right": "#ff7f0e"}
#: Marker symbol of each key frame.
KEY_SYMBOLS: Mapping[str, str] = {"K1": "circle", "K2": "triangle-down", "K3": "triangle-up"}
_KEY_MEANING = {"K1": "legs cross", "K2": "heel strike", "K3": "toe off"}


def _points2(values, name, rows=None) -> np.ndarray:
    """A finite ``(N, 2)`` array of (z, y) points (``rows`` fixes N)."""
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name}: expected a float array of shape (N, 2)") from exc
    want = "(N, 2)" if rows is None else f"({rows}, 2)"
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] == 0 or (rows and arr.shape[0] != rows):
        raise InputError(f"{name}: expected shape {want} of (z, y) points, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name}: holds NaN or infinite values")
    return arr


def _sagittal_layout_dict(title, uirevision, xtitle="z: forward (m)", ytitle="y: up (m)") -> dict:
    """The layout of a side view: equal metres on both axes, light grid, legend below."""
    axis = {"showgrid": True, "gridcolor": "#eeeeee", "zeroline": False}
    layout = {"uirevision": uirevision, "plot_bgcolor": "white",
              "margin": {"l": 50, "r": 10, "t": 40 if title else 10, "b": 40},
              "legend": {"orientation": "h", "y": -0.15},
              "xaxis": {"title": {"text": xtitle}, **axis},
              "yaxis": {"title": {"text": ytitle}, **axis, "scaleanchor": "x", "scaleratio": 1}}
    if title is not None:
        layout["title"] = {"text": title}
    return layout


def _sagittal_layout(fig, title, uirevision, xtitle="z: forward (m)", ytitle="y: up (m)"):
    fig.update_layout(_sagittal_layout_dict(title, uirevision, xtitle, ytitle))
    return fig


def _add_trace(fig, trace: dict) -> None:
    """Append a trace dict to a ``go.Figure`` (validated) or to a figure dict (as it is)."""
    if isinstance(fig, dict):
        fig.setdefault("data", []).append(trace)
    else:
        fig.add_trace(trace)


def _add_annotation(fig, annotation: dict) -> None:
    """Append an annotation dict to a ``go.Figure`` or to a figure dict."""
    if isinstance(fig, dict):
        fig.setdefault("layout", {}).setdefault("annotations", []).append(annotation)
    else:
        fig.add_annotation(annotation)


@dataclass(frozen=True)
class SideViewSettings:
    """How :func:`side_view` draws a walk; pass it as ``settings=`` and/or its fields as options.

    Parameters
    ----------
    color : str
        Colour of the skeletons.
    name : str
        Legend name of the skeleton traces.
    markers : mapping of str to array_like (N, 2), optional
        Extra points in (z, y), one marker trace per entry named by its key
        (e.g. ``{'ankle at K2': [[0.7, 0.08]]}``).
    annotations : sequence, optional
        Text labels: ``(z, y, text)`` tuples, or dicts passed to ``fig.add_annotation``.
    fade : bool
        Earlier frames lighter (opacity 0.25 -> 1).
    title : str, optional
    uirevision : str
        Keeps zoom when the figure is redrawn.
    """

    color: str = MOCAP_COLOUR
    name: str = "walk"
    markers: object = None
    annotations: object = None
    fade: bool = True
    title: str | None = None
    uirevision: str = "side-view"


def side_view(positions, parents, frames=None, *, settings: SideViewSettings | None = None,
              **options) -> go.Figure:
    """A side (sagittal) strobe view of selected frames of a walk.

    Each selected frame is drawn as one line trace of its bones, projected on the (z, y) plane;
    with `fade` earlier frames are lighter. The ground is the line y = 0.

    Parameters
    ----------
    positions : array_like, shape (F, J, 3)
        Joint positions in walkfit's axes (metres, +Y up, walking along +Z).
    parents : array_like of int, shape (J,)
        Parent of each joint (``-1`` for the root, parent before child).
    frames : sequence of int, optional
        Frame indices to draw (each in ``[0, F)``); default 8 frames spread over the clip.
    settings : SideViewSettings, optional
        The colour, name, markers, annotations, fading, title and ``uirevision``.
    **options
        Fields of :class:`SideViewSettings` that replace those of ``settings``.

    Returns
    -------
    plotly.graph_objects.Figure
        Traces: ground, one per selected frame (named ``'{name} frame k'``, J - 1 segments
        each), then one per marker entry.

    Examples
    --------
    >>> pos = np.zeros((10, 3, 3))
    >>> pos[:, :, 1] = [1.0, 0.5, 0.0]; pos[:, :, 2] = np.arange(10)[:, None] * 0.1
    >>> fig = side_view(pos, [-1, 0, 1], frames=[0, 9])
    >>> [t.name for t in fig.data]
    ['ground', 'walk frame 0', 'walk frame 9']
    """
    return go.Figure(side_view_spec(positions, parents, frames, settings=settings, **options))


def side_view_spec(positions, parents, frames=None, *, settings: SideViewSettings | None = None,
                   **options) -> dict:
    """:func:`side_view` as plotly's figure dict, built without plotly's validation
    (``go.Figure(d)`` of it is :func:`side_view`'s figure), for an app that redraws it at every
    change; :func:`add_measure` and :func:`add_angle` draw on either."""
    settings = with_options(settings, SideViewSettings, options)
    color, name, fade = settings.color, settings.name, settings.fade
    pos = check_positions(positions, "positions", "(F, J, 3)")
    bones = bone_pairs(check_parents(parents, "parents", pos.shape[1]))
    n_frames = pos.shape[0]
    if frames is None:
        frames = np.unique(np.linspace(0, n_frames - 1, min(8, n_frames)).round().astype(int))
    frames = _frame_indices(frames, "frames", n_frames)
    sag = pos[..., [2, 1]]                                   # (F, J, 2): (z, y)
    z_low, z_high = float(sag[frames, :, 0].min()) - 0.1, float(sag[frames, :, 0].max()) + 0.1
    spec = {"data": [{"type": "scatter", "x": [z_low, z_high], "y": [0.0, 0.0], "mode": "lines",
                      "name": "ground", "line": {"color": "#888888", "width": 1}, "hoverinfo": "skip",
                      "showlegend": False}],
            "layout": _sagittal_layout_dict(settings.title, settings.uirevision)}
    opacities = np.linspace(0.25, 1.0, len(frames)) if fade and len(frames) > 1 \
        else np.ones(len(frames))
    for k, opacity in zip(frames, opacities):
        zs, ys = segment_coordinates(sag[k], bones)
        spec["data"].append({"type": "scatter", "x": zs.tolist(), "y": ys.tolist(), "mode": "lines+markers",
                             "name": f"{name} frame {k}", "legendgroup": name,
                             "showlegend": bool(k == frames[-1]), "opacity": float(opacity),
                             "line": {"color": color, "width": 2}, "marker": {"color": color, "size": 4},
                             "hoverinfo": "name"})
    _add_markers(spec, settings.markers)
    _add_annotations(spec, settings.annotations)
    return spec


def _frame_indices(frames, name, n_frames) -> np.ndarray:
    arr = np.asarray(frames)
    if arr.ndim != 1 or arr.size == 0 or not np.issubdtype(arr.dtype, np.integer):
        raise InputError(f"{name}={frames!r}: expected a non-empty 1-D sequence of frame indices")
    if arr.min() < 0 or arr.max() >= n_frames:
        raise InputError(f"{name}={arr.tolist()}: every index must be in [0, {n_frames - 1}]")
    return arr.astype(int)


def _add_markers(fig, markers, **trace_kwargs):
    if markers is None:
        return
    if not isinstance(markers, Mapping):
        raise InputError(f"markers: expected a mapping of name -> (N, 2) points, got "
                         f"{type(markers).__name__}")
    for label, points in markers.items():
        pts = _points2(points, f"markers[{label!r}]")
        _add_trace(fig, {"type": "scatter", "x": pts[:, 0].tolist(), "y": pts[:, 1].tolist(),
                         "mode": "markers", "name": str(label), "marker": {"size": 9, "symbol": "x"},
                         **trace_kwargs})


def _add_annotations(fig, annotations):
    for i, item in enumerate(annotations or ()):
        if isinstance(item, Mapping):
            _add_annotation(fig, dict(item))
        elif isinstance(item, Sequence) and len(item) == 3 and isinstance(item[2], str):
            _add_annotation(fig, {"x": float(item[0]), "y": float(item[1]), "text": item[2],
                                  "showarrow": False})
        else:
            raise InputError(f"annotations[{i}]={item!r}: expected (z, y, text) or a dict")


def add_measure(fig, start, end, label, *, color="black", lift=0.0, legend=False) -> go.Figure:
    """Draw a labelled dimension line from `start` to `end` (each (z, y)), e.g. a step length.

    Parameters
    ----------
    fig : plotly.graph_objects.Figure or dict
        A 2-D figure, e.g. from :func:`side_view` (or its dict, :func:`side_view_spec`); changed in
        place and returned.
    start, end : array_like, shape (2,)
        End points (z, y) in metres.
    label : str
        Text written at the middle, e.g. ``'S = 0.71 m'``.
    color : str
    lift : float
        The line is drawn this far above the points (metres), with thin leaders down to them.
    legend : bool
        Write `label` in the legend (beside the line's symbol) instead of over the line's
        middle, where it could cover the skeleton or run past the plot's edge.

    Examples
    --------
    >>> fig = add_measure(go.Figure(), (0.0, 0.0), (0.7, 0.0), "S = 0.70 m", lift=0.05)
    >>> fig.data[0].name, fig.data[0].y
    ('S = 0.70 m', (0.05, 0.05))
    """
    a = _points2([start], "start", 1)[0]
    b = _points2([end], "end", 1)[0]
    if not np.isfinite(lift):
        raise InputError(f"lift={lift!r}: expected a finite number (metres)")
    up = np.array([0.0, float(lift)])
    p, q = a + up, b + up
    _add_trace(fig, {"type": "scatter", "x": [float(p[0]), float(q[0])], "y": [float(p[1]), float(q[1])],
                     "mode": "lines+markers", "name": label, "line": {"color": color, "width": 1.5},
                     "marker": {"symbol": "line-ns-open", "size": 10, "color": color},
                     "showlegend": bool(legend), "hoverinfo": "name"})
    if lift:
        _add_trace(fig, {"type": "scatter", "x": [float(a[0]), float(p[0]), None, float(b[0]), float(q[0])],
                         "y": [float(a[1]), float(p[1]), None, float(b[1]), float(q[1])], "mode": "lines",
                         "line": {"color": color, "width": 0.5, "dash": "dot"}, "showlegend": False,
                         "hoverinfo": "skip"})
    if not legend:
        mid = (p + q) / 2
        _add_annotation(fig, {"x": float(mid[0]), "y": float(mid[1]), "text": label, "showarrow": False,
                              "yshift": 10, "font": {"color": color}})
    return fig


#: The angle at a vertex between two rays, in the side view (:func:`walkfit.walk._measures.sagittal_angle`).
angle_between = sagittal_angle


def add_angle(fig, vertex, a, b=None, label=None, *, radius=0.15, color="black",
              legend=False) -> go.Figure:
    """Mark the angle at `vertex` between the rays to `a` and to `b` (default: the vertical).

    Draws both rays (the vertical one dashed, as long as the other) and an arc of `radius`
    between them, labelled ``'{label} = {angle:.1f}°'`` (e.g. a leg angle at the hip, or the arm
    swing range at the shoulder between the two extreme wrist positions).

    Parameters
    ----------
    fig : plotly.graph_objects.Figure or dict
        Changed in place and returned.
    vertex, a, b : array_like, shape (2,)
        Points (z, y); `b` None means straight down from `vertex`.
    label : str, optional
        Name written before the angle.
    radius : float
        Arc radius in metres, > 0.
    color : str
    legend : bool
        Write the label in the legend (beside the arc's colour) instead of next to the arc, where
        it may lie on the bones.

    Examples
    --------
    >>> fig = add_angle(go.Figure(), (0.0, 0.9), (0.3, 0.1), label="a_F")
    >>> fig.layout.annotations[0].text
    'a_F = 20.6°'
    """
    if not (np.isfinite(radius) and radius > 0):
        raise InputError(f"radius={radius!r}: expected a finite number > 0 (metres)")
    angle = angle_between(vertex, a, b)
    v = np.asarray(vertex, dtype=float)
    pa = np.asarray(a, dtype=float)
    pb = v + np.array([0.0, -np.linalg.norm(pa - v)]) if b is None else np.asarray(b, dtype=float)
    t0 = np.arctan2(*(pa - v)[::-1])
    t1 = np.arctan2(*(pb - v)[::-1])
    sweep = (t1 - t0 + np.pi) % (2 * np.pi) - np.pi          # the short way round
    ts = t0 + np.linspace(0.0, 1.0, 24) * sweep
    ray = {"type": "scatter", "mode": "lines", "showlegend": False, "hoverinfo": "skip"}
    _add_trace(fig, {**ray, "x": [float(v[0]), float(pa[0])], "y": [float(v[1]), float(pa[1])],
                     "line": {"color": color, "width": 1}})
    _add_trace(fig, {**ray, "x": [float(v[0]), float(pb[0])], "y": [float(v[1]), float(pb[1])],
                     "line": {"color": color, "width": 1, **({"dash": "dash"} if b is None else {})}})
    text = f"{angle:.1f}°" if label is None else f"{label} = {angle:.1f}°"
    _add_trace(fig, {"type": "scatter", "x": (v[0] + radius * np.cos(ts)).tolist(),
                     "y": (v[1] + radius * np.sin(ts)).tolist(), "mode": "lines", "name": text,
                     "showlegend": bool(legend), "line": {"color": color, "width": 1 + bool(legend)},
                     "hoverinfo": "name"})
    if not legend:
        mid = t0 + sweep / 2
        _add_annotation(fig, {"x": float(v[0] + 1.4 * radius * np.cos(mid)),
                              "y": float(v[1] + 1.4 * radius * np.sin(mid)), "text": text,
                              "showarrow": False, "font": {"color": color}})
    return fig


def ankle_path_figure(curve1, curve2, control_polygons, ankle_samples=None, reference=None, *,
                      title=None, uirevision="ankle-path") -> go.Figure:
    """The swing ankle's path: two cubic Bézier curves with their control polygons.

    Parameters
    ----------
    curve1 : array_like, shape (N, 2)
        Curve 1 (phase 3: lift point -> peak) sampled densely, (z, y) in metres.
    curve2 : array_like, shape (M, 2)
        Curve 2 (phase 1: peak -> land point).
    control_polygons : array_like, shape (2, 4, 2)
        The four control points of each curve (P0..P3), (z, y).
    ankle_samples : array_like, shape (K, 2), optional
        The ankle at each frame of the swing; their spacing shows the ease.
    reference : array_like of shape (R, 2), or a mapping of name to such arrays, optional
        Reference ankle paths (e.g. the mocap's) to overlay, in blue (the first dotted, the next
        solid, dashed, ...); a single array is named ``'reference ankle'``.
    title : str, optional
    uirevision : str

    Returns
    -------
    plotly.graph_objects.Figure
        Traces: curve 1, curve 2, control polygon 1, control polygon 2, then the ankle samples
        and the references when given.

    Examples
    --------
    >>> polys = [[[0, 0], [0.1, 0.1], [0.2, 0.2], [0.3, 0.2]], [[0.3, 0.2], [0.4, 0.2], [0.5, 0.1], [0.6, 0]]]
    >>> fig = ankle_path_figure(np.array(polys[0]), np.array(polys[1]), polys)
    >>> [t.name for t in fig.data]
    ['curve 1 (lift → peak)', 'curve 2 (peak → land)', 'control polygon 1', 'control polygon 2']
    """
    c1 = _points2(curve1, "curve1")
    c2 = _points2(curve2, "curve2")
    polys = np.asarray(control_polygons, dtype=float) if _is_numeric(control_polygons) else None
    if polys is None or polys.shape != (2, 4, 2) or not np.all(np.isfinite(polys)):
        shape = None if polys is None else polys.shape
        raise InputError(f"control_polygons: expected shape (2, 4, 2) (two curves x four (z, y) "
                         f"control points), got {shape}")
    fig = go.Figure()
    for curve, colour, label in [(c1, PROCEDURAL_COLOUR, "curve 1 (lift → peak)"),
                                 (c2, SECOND_CURVE_COLOUR, "curve 2 (peak → land)")]:
        fig.add_trace(go.Scatter(x=curve[:, 0], y=curve[:, 1], mode="lines", name=label,
                                 line={"color": colour, "width": 3}))
    for k, colour in enumerate([PROCEDURAL_COLOUR, SECOND_CURVE_COLOUR]):
        poly = polys[k]
        fig.add_trace(go.Scatter(x=poly[:, 0], y=poly[:, 1], mode="lines+markers+text",
                                 name=f"control polygon {k + 1}",
                                 text=[f"P{i}" for i in range(4)], textposition="top center",
                                 line={"color": colour, "width": 1, "dash": "dash"},
                                 marker={"color": colour, "size": 8, "symbol": "square-open"}))
    if ankle_samples is not None:
        pts = _points2(ankle_samples, "ankle_samples")
        fig.add_trace(go.Scatter(x=pts[:, 0], y=pts[:, 1], mode="markers",
                                 name="ankle at each frame",
                                 marker={"color": "black", "size": 6}))
    references = {} if reference is None else (
        dict(reference) if isinstance(reference, Mapping) else {"reference ankle": reference})
    for (label, path), dash in zip(references.items(), ("dot", "solid", "dash", "dashdot")):
        ref = _points2(path, f"reference[{label!r}]" if isinstance(reference, Mapping) else "reference")
        fig.add_trace(go.Scatter(x=ref[:, 0], y=ref[:, 1], mode="lines+markers", name=str(label),
                                 marker={"size": 4, "color": MOCAP_COLOUR},
                                 line={"color": MOCAP_COLOUR, "width": 2, "dash": dash}))
    return _sagittal_layout(fig, title, uirevision)


def _is_numeric(values) -> bool:
    try:
        np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        return False
    return True


def _key_frame_table(key_frames, n_frames) -> dict:
    """Normalise key frames to ``{(leg, key): int array}``.

    Accepts ``{'K1_left': 0, 'K2_left': [14, 140], ...}`` or ``{'left': {'K1': [...]}, ...}``.
    """
    if not isinstance(key_frames, Mapping):
        raise InputError(f"key_frames: expected a mapping such as {{'K2_left': 14}}, got "
                         f"{type(key_frames).__name__}")
    flat = {}
    for key, value in key_frames.items():
        if key in LEG_COLOURS and isinstance(value, Mapping):
            for sub, frames in value.items():
                flat[f"{sub}_{key}"] = frames
        else:
            flat[key] = value
    table = {}
    for key, value in flat.items():
        parts = str(key).split("_")
        if len(parts) != 2 or parts[0] not in KEY_SYMBOLS or parts[1] not in LEG_COLOURS:
            raise InputError(f"key_frames: unknown key {key!r}; expected K1/K2/K3 and left/right, "
                             "e.g. 'K2_left'")
        frames = np.atleast_1d(np.asarray(value))
        if frames.size == 0:
            continue
        table[(parts[1], parts[0])] = _frame_indices(frames, f"key_frames[{key!r}]", n_frames)
    return table


def foot_events_figure(time, left_height, right_height, left_speed, right_speed, key_frames, *,
                       title=None, uirevision="foot-events") -> go.Figure:
    """Foot height and speed of both legs against time, with the key frames of each leg marked.

    Parameters
    ----------
    time : array_like, shape (F,)
        Time of each frame in seconds.
    left_height, right_height : array_like, shape (F,)
        Height of each foot (e.g. ankle or toe) above the ground, metres.
    left_speed, right_speed : array_like, shape (F,)
        Speed of each foot, m/s.
    key_frames : mapping
        Frame indices (into `time`) of the key frames: keys ``'K1_left'``, ``'K2_left'``,
        ``'K3_left'``, ``'K1_right'``, ... (as in ``WalkCycle.key_frames``), or
        ``{'left': {'K1': ...}, 'right': {...}}``; each value an int or a sequence of ints.
        K1 = legs cross, K2 = heel strike, K3 = toe off.
    title : str, optional
    uirevision : str

    Returns
    -------
    plotly.graph_objects.Figure
        Two rows sharing the time axis: heights (top), speeds (bottom). Traces: left height,
        right height, left speed, right speed, then per (leg, key) one marker trace on each row
        (named e.g. ``'left K2'``); a dotted vertical line per event.

    Examples
    --------
    >>> t = np.arange(5) / 120
    >>> fig = foot_events_figure(t, [0, 1, 2, 1, 0], [0] * 5, [1] * 5, [0] * 5, {'K2_left': [4]})
    >>> [tr.name for tr in fig.data][4:], bool(fig.data[4].x[0] == t[4])
    (['left K2', 'left K2'], True)
    """
    t = np.asarray(time, dtype=float) if _is_numeric(time) else np.empty((0, 0))
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)):
        raise InputError(f"time: expected a finite 1-D array of shape (F,), got shape {t.shape}")
    n = t.size
    curves = {}
    for label, values in [("left_height", left_height), ("right_height", right_height),
                          ("left_speed", left_speed), ("right_speed", right_speed)]:
        arr = np.asarray(values, dtype=float) if _is_numeric(values) else np.empty((0, 0))
        if arr.shape != (n,) or not np.all(np.isfinite(arr)):
            raise InputError(f"{label}: expected a finite array of shape ({n},) like time, "
                             f"got shape {arr.shape}")
        curves[label] = arr
    table = _key_frame_table(key_frames, n)
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, vertical_spacing=0.06,
                        subplot_titles=("foot height", "foot speed"))
    for row, quantity in [(1, "height"), (2, "speed")]:
        for leg, colour in LEG_COLOURS.items():
            fig.add_trace(go.Scatter(x=t, y=curves[f"{leg}_{quantity}"], mode="lines",
                                     name=f"{leg} {quantity}", legendgroup=leg,
                                     line={"color": colour, "width": 2}), row=row, col=1)
    for (leg, key), frames in sorted(table.items()):
        for row, quantity in [(1, "height"), (2, "speed")]:
            fig.add_trace(go.Scatter(x=t[frames], y=curves[f"{leg}_{quantity}"][frames],
                                     mode="markers+text", name=f"{leg} {key}",
                                     legendgroup=f"{leg} {key}", showlegend=row == 1,
                                     text=[key] * len(frames), textposition="top center",
                                     hovertext=[f"{leg} {key} ({_KEY_MEANING[key]}), frame {f}"
                                                for f in frames], hoverinfo="text",
                                     marker={"color": LEG_COLOURS[leg], "size": 10,
                                             "symbol": KEY_SYMBOLS[key],
                                             "line": {"color": "black", "width": 1}}),
                          row=row, col=1)
        for f in frames:
            fig.add_vline(x=float(t[f]), line={"color": LEG_COLOURS[leg], "width": 1,
                                               "dash": "dot"}, opacity=0.6)
    fig.update_layout(title=title, uirevision=uirevision, plot_bgcolor="white",
                      margin={"l": 50, "r": 10, "t": 60 if title else 30, "b": 40})
    fig.update_xaxes(showgrid=True, gridcolor="#eeeeee")
    fig.update_xaxes(title_text="time (s)", row=2, col=1)
    fig.update_yaxes(title_text="height (m)", showgrid=True, gridcolor="#eeeeee", row=1, col=1)
    fig.update_yaxes(title_text="speed (m/s)", showgrid=True, gridcolor="#eeeeee", row=2, col=1)
    return fig
