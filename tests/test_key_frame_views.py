"""The key-frame side views (Walk attributes' K2 and K3): every measure is written where it can be
read, neither on the bones nor past the plot's edge, for walks across the attribute box."""
from __future__ import annotations

import numpy as np
import plotly.graph_objects as go
import pytest
from plotly.io.json import to_json_plotly

from walkfit.plotting import key_frame_views
from walkfit.walk._attributes import PhaseFrames, bounds, default_attributes
from walkfit.walk._generator import generate_cycle
from walkfit.walk._measures import measure_key_frames
from walkfit.walk._skeleton import default_skeleton, limb_lengths

#: A label's box in metres per character (width) and its height: text at plotly's 12 px font in
#: a side view about 300 px wide showing about 1.5 m is about 0.03 m a character, 0.07 m tall.
CHAR_WIDTH, TEXT_HEIGHT = 0.03, 0.07


def walks(count=5, seed=3):
    """Reachable walks on the default skeleton: the default attributes, then random ones in the box."""
    skeleton = default_skeleton()
    lower, upper = bounds(limb_lengths(skeleton).leg_length)
    base = default_attributes(skeleton).to_vector()
    rng = np.random.default_rng(seed)
    found = []
    while len(found) < count:
        vector = base if not found else np.clip(base + rng.normal(0, 0.15, base.size) * (upper - lower),
                                                lower, upper)
        cycle = generate_cycle(vector, PhaseFrames(26, 13, 26), skeleton)
        if not cycle.any_unreachable:
            found.append((skeleton, cycle))
    return found


def bone_segments(fig) -> list[tuple[np.ndarray, np.ndarray]]:
    """The skeleton's bones as drawn: ((z, y), (z, y)) pairs of the 'K* frame' traces."""
    segments = []
    for trace in fig.data:
        if not (trace.name or "").startswith(("K2 frame", "K3 frame")):
            continue
        points = list(zip(trace.x, trace.y))
        for a, b in zip(points, points[1:]):
            if None not in a and None not in b:
                segments.append((np.array(a, float), np.array(b, float)))
    return segments


def box_meets_segment(low, high, a, b, samples=50) -> bool:
    """Whether the segment a-b passes through the axis-aligned box [low, high]."""
    points = a + np.linspace(0, 1, samples)[:, None] * (b - a)
    return bool(np.any(np.all((points >= low) & (points <= high), axis=1)))


def drawn_range(fig) -> tuple[np.ndarray, np.ndarray]:
    """The (z, y) extent of every trace: what the axes' autorange shows."""
    xs = np.array([v for t in fig.data for v in t.x if v is not None], float)
    ys = np.array([v for t in fig.data for v in t.y if v is not None], float)
    return np.array([xs.min(), ys.min()]), np.array([xs.max(), ys.max()])


@pytest.mark.parametrize("skeleton, cycle", walks())
def test_side_view_labels_are_off_the_bones_and_inside_the_plot(skeleton, cycle):
    measures = measure_key_frames(cycle.positions, cycle.key_frames)
    at_k2, at_k3 = key_frame_views(cycle.positions, skeleton.parents, measures)
    expected = {"K2": [f"step length {measures.step_length:.2f} m", "forward angle = ", "arm swing = "],
                "K3": ["backward angle = "]}
    for view, fig in (("K2", at_k2), ("K3", at_k3)):
        legend = [t.name for t in fig.data if t.showlegend is not False and t.name]
        in_plot = [a for a in fig.layout.annotations if (a.xref or "x") == "x"]
        for text in expected[view]:
            shown = [n for n in legend if text in n] + [a.text for a in in_plot if text in a.text]
            assert shown, f"{view}: {text!r} is written nowhere (legend {legend})"
        low, high = drawn_range(fig)
        bones = bone_segments(fig)
        assert bones, f"{view}: no skeleton drawn"
        for note in in_plot:
            centre = np.array([note.x, note.y], float)
            half = np.array([CHAR_WIDTH * len(note.text), TEXT_HEIGHT]) / 2
            box = (centre - half, centre + half)
            assert np.all(box[0] >= low) and np.all(box[1] <= high), \
                f"{view}: {note.text!r} runs past the plot ({box[0]}..{box[1]}, axes {low}..{high})"
            on = [k for k, (a, b) in enumerate(bones) if box_meets_segment(*box, a, b)]
            assert not on, f"{view}: {note.text!r} lies on bones {on}"


def test_the_measures_named_in_the_legend_are_the_walks_measures():
    skeleton, cycle = walks(count=1)[0]
    measures = measure_key_frames(cycle.positions, cycle.key_frames)
    at_k2, at_k3 = key_frame_views(cycle.positions, skeleton.parents, measures)
    names = [t.name for t in (*at_k2.data, *at_k3.data) if t.showlegend]
    for label, value in [("forward angle", measures.forward_angle), ("arm swing", measures.arm_swing),
                         ("backward angle", measures.backward_angle)]:
        assert f"{label} = {value:.1f}°" in names, names


def test_the_figure_dicts_are_the_figures():
    """``as_dict=True`` (the app's lean path) builds the same figures, unvalidated."""
    for skeleton, cycle in walks(count=2):
        measures = measure_key_frames(cycle.positions, cycle.key_frames)
        figures = key_frame_views(cycle.positions, skeleton.parents, measures)
        dicts = key_frame_views(cycle.positions, skeleton.parents, measures, as_dict=True)
        for fig, spec in zip(figures, dicts):
            assert isinstance(spec, dict)
            assert go.Figure(spec).to_dict() == fig.to_dict()
            assert to_json_plotly(spec)     # sendable as it is
