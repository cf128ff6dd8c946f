"""Plotly figures of skeletons and walks: shapes, frame counts, ranges, bones, colours, errors."""
from __future__ import annotations

import json
import re

import numpy as np
import plotly.graph_objects as go
import pytest
from scipy.spatial.transform import Rotation

from walkfit.plotting import (
    MOCAP_COLOUR,
    PROCEDURAL_COLOUR,
    add_angle,
    add_measure,
    ankle_path_figure,
    foot_events_figure,
    side_by_side_offsets,
    side_view,
    skeleton_animation,
    skeleton_pose,
)
from walkfit.plotting._skeleton3d import sample_frames, to_plot_axes
from walkfit.plotting._walk2d import angle_between
from walkfit.walk import LOA1_PARENTS, default_skeleton, forward_kinematics

HAND_PARENTS = np.array([-1, 0, 1, 2, 0, 4, 0, 6])          # root, two legs, a spine


def loa1_walk(n_frames=240, frame_rate=120.0, seed=0):
    """A moving LOA1 skeleton (F, 21, 3): the root walks along +Z at 1.3 m/s, joints wobble."""
    rng = np.random.default_rng(seed)
    sk = default_skeleton()
    t = np.arange(n_frames) / frame_rate
    amp = rng.uniform(0.05, 0.4, size=(sk.n_joints, 3))
    phase = rng.uniform(0, 2 * np.pi, size=(sk.n_joints, 3))
    angles = amp * np.sin(2 * np.pi * t[:, None, None] + phase)        # (F, J, 3) radians
    rot = Rotation.from_rotvec(angles.reshape(-1, 3)).as_matrix().reshape(n_frames, -1, 3, 3)
    root = np.stack([0.02 * np.sin(t), 0.95 + 0.02 * np.cos(4 * t), 1.3 * t], axis=1)
    positions, _ = forward_kinematics(sk, rot, root)
    return positions, sk


def bone_count(trace) -> int:
    """Segments in a line trace: coordinates come in (a, b, None) triples."""
    xs = list(trace.x)
    assert len(xs) % 3 == 0 and all(v is None for v in xs[2::3])
    assert not any(v is None for i, v in enumerate(xs) if i % 3 != 2)
    return len(xs) // 3


def all_frame_points(fig, trace_indices):
    """Every (x, y, z) point of the given traces over all animation frames."""
    points = []
    for frame in fig.frames:
        for data, index in zip(frame.data, frame.traces):
            if index in trace_indices:
                pts = np.array([[a, b, c] for a, b, c in zip(data.x, data.y, data.z)
                                if a is not None], dtype=float)
                points.append(pts)
    return np.concatenate(points)


# --- axes ------------------------------------------------------------------------------------

def test_plot_axes_put_y_up_and_z_along_the_walk():
    pts = np.array([[0.1, 1.7, 3.0]])                        # x left, y up, z forward
    assert to_plot_axes(pts).tolist() == [[3.0, 0.1, 1.7]]
    # a cyclic permutation keeps right-handedness: det = +1
    perm = to_plot_axes(np.eye(3))
    assert np.isclose(np.linalg.det(perm), 1.0)


def traces_named(fig, name):
    return [t for t in fig.data if t.name == name]


def frame_ranges(fig):
    """The forward range of every frame, (N, 2)."""
    return np.array([frame.layout.scene.xaxis.range for frame in fig.frames], dtype=float)


# --- skeleton_animation ----------------------------------------------------------------------

def test_animation_of_loa1_walk_frames_bones_and_ground():
    positions, sk = loa1_walk(n_frames=240, frame_rate=120.0)
    fig = skeleton_animation(positions, sk.parents, frame_rate=120.0, title="walk")
    duration = (positions.shape[0] - 1) / 120.0
    assert abs(len(fig.frames) - duration * 30) <= 1
    names = [t.name for t in fig.data]
    assert names[:2] == ["ground", "ground grid"] and names[-2:] == ["skeleton 1", "skeleton 1 joints"]
    bones, joints = fig.data[-2], fig.data[-1]
    assert bone_count(bones) == int(np.sum(np.asarray(sk.parents) >= 0)) == 20
    assert len(joints.x) == sk.n_joints
    moving = [len(fig.data) - 2, len(fig.data) - 1]
    for frame in fig.frames:
        assert list(frame.traces) == moving
        assert bone_count(frame.data[0]) == 20
    scene = fig.layout.scene
    # sideways and up: every point of every frame inside; the ground (y = 0) at the bottom
    pts = to_plot_axes(positions).reshape(-1, 3)
    for axis, column in ((scene.yaxis, 1), (scene.zaxis, 2)):
        assert axis.range[0] <= pts[:, column].min() and axis.range[1] >= pts[:, column].max()
    assert scene.zaxis.range[0] == pytest.approx(min(0.0, positions[..., 1].min()))
    assert {v for v in traces_named(fig, "ground grid")[0].z if v is not None} == {0.0}
    # Y up: the plot's vertical axis is walkfit's y, the camera's up is plot z
    assert scene.camera.up.to_plotly_json() == {"x": 0, "y": 0, "z": 1}
    assert scene.camera.projection.type == "orthographic"
    assert scene.uirevision and fig.layout.uirevision and scene.aspectmode == "manual"


def test_follow_camera_holds_each_frame_in_a_window_moving_at_constant_speed():
    positions, sk = loa1_walk(n_frames=240, frame_rate=120.0)
    fig = skeleton_animation(positions, sk.parents, frame_rate=120.0)
    ranges = frame_ranges(fig)
    idx, _ = sample_frames(240, 120.0)
    for (low, high), k in zip(ranges, idx):                 # each frame's walker is inside its window
        forward = to_plot_axes(positions[k])[:, 0]
        assert low <= forward.min() and forward.max() <= high
    widths = ranges[:, 1] - ranges[:, 0]
    assert np.allclose(widths, widths[0], atol=1e-3)       # one window, moved
    centres = ranges.mean(axis=1)
    assert np.allclose(np.diff(centres, 2), 0.0, atol=2e-4)  # at constant speed
    travel = positions[-1, 0, 2] - positions[0, 0, 2]
    assert centres[-1] - centres[0] == pytest.approx(travel, rel=0.05)
    assert widths[0] < 0.5 * (np.ptp(positions[..., 2]) + 0.2)   # much shorter than the whole walk
    assert fig.layout.scene.xaxis.range == pytest.approx(ranges[0], abs=1e-4)
    # the ground covers every window
    ground = traces_named(fig, "ground")[0]
    assert min(ground.x) <= ranges[:, 0].min() and max(ground.x) >= ranges[:, 1].max()


def test_fixed_camera_holds_every_frame_of_every_motion():
    positions, sk = loa1_walk(n_frames=240)
    fig = skeleton_animation(positions, sk.parents, frame_rate=120, camera="fixed")
    assert all(frame.layout.scene is None or frame.layout.scene.xaxis.range is None for frame in fig.frames)
    scene = fig.layout.scene
    ranges = np.array([scene.xaxis.range, scene.yaxis.range, scene.zaxis.range])
    pts = np.concatenate([all_frame_points(fig, {len(fig.data) - 2, len(fig.data) - 1}),
                          to_plot_axes(positions).reshape(-1, 3)])
    assert np.all(pts >= ranges[:, 0]) and np.all(pts <= ranges[:, 1])


def test_scene_box_has_the_same_height_whatever_its_length():
    from walkfit.plotting._scene3d import BOX_HEIGHT

    positions, sk = loa1_walk(n_frames=240)
    short = skeleton_animation(positions, sk.parents, frame_rate=120)
    long = skeleton_animation(positions, sk.parents, frame_rate=120, camera="fixed")
    for fig in (short, long):
        ratio = fig.layout.scene.aspectratio
        assert ratio.z == pytest.approx(BOX_HEIGHT)
        scene = fig.layout.scene
        spans = [np.ptp(scene.xaxis.range), np.ptp(scene.yaxis.range), np.ptp(scene.zaxis.range)]
        assert ratio.x / ratio.z == pytest.approx(spans[0] / spans[2])   # equal scale on the axes
        assert ratio.y / ratio.z == pytest.approx(spans[1] / spans[2])
    assert long.layout.scene.aspectratio.x > short.layout.scene.aspectratio.x


def test_animation_frames_follow_the_motion_at_sampled_times():
    positions, sk = loa1_walk(n_frames=121, frame_rate=120.0, seed=3)
    fig = skeleton_animation(positions, sk.parents, frame_rate=120.0, target_fps=30)
    idx, fps = sample_frames(121, 120.0, 30)
    assert fps == 30 and len(fig.frames) == len(idx) == 31
    for frame, k in zip(fig.frames, idx):
        joints = np.array([frame.data[1].x, frame.data[1].y, frame.data[1].z]).T
        assert np.allclose(joints, to_plot_axes(positions[k]), atol=1e-4)
    # Play advances at the sampled rate; the slider has one step per frame, named after it
    steps = fig.layout.sliders[0].steps
    assert [list(step.args[0]) for step in steps] == [[str(n)] for n in range(len(idx))]
    assert [float(step.label) for step in steps] == pytest.approx(np.round(idx / 120.0, 2))
    play, pause = fig.layout.updatemenus[0].buttons
    assert play.label.endswith("Play") and pause.label.endswith("Pause")
    assert play.args[1]["frame"]["duration"] == pytest.approx(1000 / 30)


@pytest.mark.parametrize("n_frames, frame_rate, target", [(317, 120.0, 30), (100, 50.0, 30),
                                                          (64, 24.0, 30), (1, 120.0, 30)])
def test_sample_frames_count_is_duration_times_fps(n_frames, frame_rate, target):
    idx, fps = sample_frames(n_frames, frame_rate, target)
    duration = (n_frames - 1) / frame_rate
    assert fps == min(target, frame_rate)
    assert len(idx) == int(np.floor(duration * fps + 1e-9)) + 1
    assert idx[0] == 0 and idx.max() <= n_frames - 1 and np.all(np.diff(idx) > 0)
    assert np.allclose(idx / frame_rate, np.arange(len(idx)) / fps, atol=0.5 / frame_rate)


def test_side_by_side_and_overlaid_two_skeletons_with_colours():
    positions, sk = loa1_walk(n_frames=120)
    hand = positions[:, :8] * 0.9                            # a second skeleton with other parents
    offsets = side_by_side_offsets(2, spacing=1.0)
    fig = skeleton_animation([positions, hand], [sk.parents, HAND_PARENTS], frame_rate=120,
                             names=["procedural", "mocap"],
                             colors=[PROCEDURAL_COLOUR, MOCAP_COLOUR], offsets=offsets)
    assert [t.name for t in fig.data][-4:] == ["procedural", "procedural joints", "mocap", "mocap joints"]
    pro, pro_joints, mocap, mocap_joints = fig.data[-4:]
    assert pro.line.color == pro_joints.marker.color == PROCEDURAL_COLOUR
    assert mocap.line.color == mocap_joints.marker.color == MOCAP_COLOUR
    assert bone_count(pro) == 20 and bone_count(mocap) == 7
    assert list(fig.frames[0].traces) == list(range(len(fig.data) - 4, len(fig.data)))
    # side by side: walkfit x (plot y) shifted by the offsets
    first = np.array([pro_joints.x, pro_joints.y, pro_joints.z]).T
    assert np.allclose(first, to_plot_axes(positions[0] + offsets[0]), atol=1e-4)
    second = np.array([mocap_joints.x, mocap_joints.y, mocap_joints.z]).T
    assert np.allclose(second, to_plot_axes(hand[0] + offsets[1]), atol=1e-4)
    ranges = np.array([fig.layout.scene.yaxis.range])
    assert ranges[0, 0] <= (hand[..., 0] + offsets[1, 0]).min()
    assert ranges[0, 1] >= (positions[..., 0] + offsets[0, 0]).max()
    # only the LOA1 skeleton gets footprints by default
    assert [t.name for t in fig.data if "footprints" in t.name] == ["procedural footprints"]
    # overlaid: same parents for both, no offsets, default colours red then blue
    over = skeleton_animation([positions, positions + [0, 0, 0.05]], sk.parents, frame_rate=120)
    assert over.data[-4].line.color == PROCEDURAL_COLOUR and over.data[-2].line.color == MOCAP_COLOUR
    a = np.array([over.data[-3].x, over.data[-3].y, over.data[-3].z]).T
    b = np.array([over.data[-1].x, over.data[-1].y, over.data[-1].z]).T
    assert np.allclose(b - a, [0.05, 0, 0], atol=2e-4)


def test_side_by_side_offsets_along_the_walk_put_the_first_behind():
    along = side_by_side_offsets(3, spacing=1.2, axis="z")
    assert np.allclose(along[:, :2], 0.0) and np.allclose(np.diff(along[:, 2]), 1.2)
    assert along[:, 2].sum() == pytest.approx(0.0)
    with pytest.raises(ValueError, match="axis"):
        side_by_side_offsets(2, axis="y")


def test_shorter_motion_holds_its_last_pose():
    positions, sk = loa1_walk(n_frames=240)
    fig = skeleton_animation([positions, positions[:60]], sk.parents, frame_rate=120)
    assert abs(len(fig.frames) - 239 / 120 * 30) <= 1
    last = fig.frames[-1].data[3]
    joints = np.array([last.x, last.y, last.z]).T
    assert np.allclose(joints, to_plot_axes(positions[59]), atol=1e-4)


def test_animation_serialises_to_json_with_none_separators():
    positions, sk = loa1_walk(n_frames=30)
    fig = skeleton_animation(positions, sk.parents, frame_rate=120)
    data = json.loads(fig.to_json())
    xs = data["frames"][0]["data"][0]["x"]
    assert xs[2] is None and len(xs) == 60


def test_real_bvh_clip_animation(cmu_dir):
    from walkfit.mocap import load_bvh

    motion = load_bvh(cmu_dir / "07_01.bvh")
    positions = motion.positions()
    fig = skeleton_animation(positions, motion.skeleton.parents, frame_rate=motion.frame_rate,
                             joint_names=motion.skeleton.names)
    duration = (positions.shape[0] - 1) / motion.frame_rate
    assert abs(len(fig.frames) - duration * 30) <= 1
    assert bone_count(fig.data[-2]) == positions.shape[1] - 1
    scene = fig.layout.scene
    pts = to_plot_axes(positions).reshape(-1, 3)
    assert scene.zaxis.range[1] >= pts[:, 2].max() and scene.yaxis.range[0] <= pts[:, 1].min()
    assert list(fig.data[-1].text) == list(motion.skeleton.names)


# --- footprints and trails -------------------------------------------------------------------

def procedural_cycle(vector=None):
    from walkfit.walk import PhaseFrames, default_attributes, generate_cycle

    return generate_cycle(default_attributes() if vector is None else vector, PhaseFrames(26, 13, 26))


def test_footprints_lie_under_the_resting_feet():
    cycle = procedural_cycle()
    sk, kf = cycle.skeleton, cycle.key_frames
    fig = skeleton_animation(cycle.positions, sk.parents, frame_rate=cycle.frame_rate, names=["walk"])
    prints = np.array([[a, b, c] for a, b, c in zip(*(traces_named(fig, "walk footprints")[0][k]
                                                      for k in "xyz")) if a is not None]).reshape(-1, 2, 3)
    # the right foot rests at the cycle's start and again after K2_right, the left between its
    # K2 and the right step's K3: three prints, each under that foot's ankle and toe mid-stance
    resting = [("r", kf["K1_left"]), ("l", kf["K1_right"]), ("r", cycle.n_frames - 1)]
    assert len(prints) == len(resting)
    for (side, frame), footprint in zip(resting, sorted(prints, key=lambda p: p[1, 0])):
        ankle, toe = (to_plot_axes(cycle.positions[frame, sk.index(f"{side}_{j}")]) for j in ("ankle", "toe"))
        assert footprint[1] == pytest.approx([toe[0], toe[1], 0.0], abs=1e-4)
        assert footprint[0, :2] == pytest.approx(ankle[:2], abs=1e-4) and footprint[0, 2] == 0.0


def test_trails_are_the_joints_paths_in_a_lighter_colour():
    from walkfit.plotting import LOA1_TRAILS, lighter
    from walkfit.plotting._scene3d import TRAIL_LIGHTNESS

    cycle = procedural_cycle()
    fig = skeleton_animation(cycle.positions, cycle.skeleton.parents, frame_rate=120, names=["walk"],
                             colors=[PROCEDURAL_COLOUR], trails=LOA1_TRAILS)
    trail = traces_named(fig, "walk trails")[0]
    assert trail.line.color == lighter(PROCEDURAL_COLOUR, TRAIL_LIGHTNESS) != PROCEDURAL_COLOUR
    xs = list(trail.x)
    breaks = [i for i, v in enumerate(xs) if v is None]
    assert len(breaks) == len(LOA1_TRAILS)                 # one path per joint
    paths = np.split(np.array([trail.x, trail.y, trail.z], dtype=object).T, np.array(breaks) + 1)[:-1]
    for joint, path in zip(LOA1_TRAILS, paths):
        points = path[:-1].astype(float)
        expected = to_plot_axes(cycle.positions[:, joint])
        assert np.allclose(points[[0, -1]], expected[[0, -1]], atol=1e-4)
        distance = np.linalg.norm(points[:, None] - expected[None], axis=-1).min(axis=1)
        assert distance.max() < 1e-4                        # every point is a frame's position


def test_camera_track_is_the_least_squares_line_of_the_roots():
    from walkfit.plotting._scene3d import camera_track

    t = np.arange(50) / 10.0
    assert np.allclose(camera_track(0.3 + 1.2 * t, 10.0), 0.3 + 1.2 * t)
    wobble = 1.2 * t + 0.05 * np.sin(2 * np.pi * t)
    track = camera_track(wobble, 10.0)
    assert np.allclose(np.diff(track, 2), 0.0)
    assert np.polyfit(t, wobble - track, 1) == pytest.approx([0.0, 0.0], abs=1e-12)


# --- comparing two walks ---------------------------------------------------------------------

def test_compare_walks_overlay_puts_the_procedural_walk_on_the_mocap_root_path():
    from walkfit.plotting import compare_walks
    from walkfit.plotting._skeleton3d import on_root_path

    mocap, sk = loa1_walk(n_frames=130)
    procedural = procedural_cycle().positions
    fig = compare_walks(procedural, mocap, sk.parents, frame_rate=120, trails=False)
    moved = on_root_path(procedural, mocap[:, 0])
    assert np.allclose(moved[:, 0], mocap[:, 0])
    assert np.allclose(moved - moved[:, :1], procedural - procedural[:, :1])   # the pose is kept
    for frame, k in zip(fig.frames, sample_frames(130, 120.0)[0]):
        red = np.array([frame.data[1].x, frame.data[1].y, frame.data[1].z]).T
        blue = np.array([frame.data[3].x, frame.data[3].y, frame.data[3].z]).T
        assert np.allclose(red[0], blue[0], atol=1e-4)                          # one root
        assert np.allclose(red, to_plot_axes(moved[k]), atol=1e-4)
    assert fig.data[-4].line.color == PROCEDURAL_COLOUR and fig.data[-2].line.color == MOCAP_COLOUR
    assert not [t for t in fig.data if "trails" in t.name]


def test_compare_walks_side_by_side_puts_the_procedural_walk_behind_on_its_own_path():
    from walkfit.plotting import compare_walks
    from walkfit.plotting._skeleton3d import SIDE_BY_SIDE_SPACING

    mocap, sk = loa1_walk(n_frames=130)
    procedural = procedural_cycle().positions
    fig = compare_walks(procedural, mocap, sk.parents, frame_rate=120, layout="side by side")
    red = np.array([fig.data[-3].x, fig.data[-3].y, fig.data[-3].z]).T
    blue = np.array([fig.data[-1].x, fig.data[-1].y, fig.data[-1].z]).T
    assert np.allclose(red, to_plot_axes(procedural[0] - [0, 0, SIDE_BY_SIDE_SPACING / 2]), atol=1e-4)
    assert np.allclose(blue, to_plot_axes(mocap[0] + [0, 0, SIDE_BY_SIDE_SPACING / 2]), atol=1e-4)
    assert {t.name for t in fig.data if "trails" in t.name} == {"procedural walk trails",
                                                                "motion capture trails"}
    with pytest.raises(ValueError, match="layout"):
        compare_walks(procedural, mocap, sk.parents, frame_rate=120, layout="stacked")


def test_one_source_for_the_walk_colours():
    from walkfit.plotting import _colours as colours
    from walkfit.plotting import _fitting as fitting
    from walkfit.plotting import _skeleton3d as skeleton3d
    from walkfit.plotting import _walk2d as walk2d

    for module in (fitting, skeleton3d, walk2d):
        assert module.PROCEDURAL_COLOUR is colours.PROCEDURAL_COLOUR
        assert module.MOCAP_COLOUR is colours.MOCAP_COLOUR
    assert colours.MOTION_COLOURS[:2] == (colours.PROCEDURAL_COLOUR, colours.MOCAP_COLOUR)


def test_lighter_mixes_with_white():
    from walkfit.plotting import lighter

    assert lighter("#d62728", 0.0) == "rgb(214,39,40)" and lighter("#d62728", 1.0) == "rgb(255,255,255)"
    with pytest.raises(ValueError, match="colour"):
        lighter("red", 0.5)
    with pytest.raises(ValueError, match="amount"):
        lighter("#d62728", 1.5)


# --- skeleton_pose ---------------------------------------------------------------------------

def test_pose_of_default_skeleton():
    positions, sk = loa1_walk(n_frames=2)
    fig = skeleton_pose(positions[0], LOA1_PARENTS, color="#123456", name="rest",
                        joint_names=sk.names)
    bones = traces_named(fig, "rest")[0]
    assert bone_count(bones) == 20 and bones.line.color == "#123456"
    scene = fig.layout.scene
    ranges = np.array([scene.xaxis.range, scene.yaxis.range, scene.zaxis.range])
    pts = to_plot_axes(positions[0])
    assert np.all(pts >= ranges[:, 0]) and np.all(pts <= ranges[:, 1])
    assert not fig.frames


# --- bad input -------------------------------------------------------------------------------

@pytest.mark.parametrize("call, name", [
    (lambda p, s: skeleton_animation(p[..., :2], s.parents, frame_rate=120), "motions[0]"),
    (lambda p, s: skeleton_animation(p[0], s.parents, frame_rate=120), "motions"),
    (lambda p, s: skeleton_animation([p, p[:, :8]], s.parents, frame_rate=120), "parents"),
    (lambda p, s: skeleton_animation(p, s.parents[:-1], frame_rate=120), "parents"),
    (lambda p, s: skeleton_animation(p, np.r_[0, s.parents[1:]], frame_rate=120), "parents[0]"),
    (lambda p, s: skeleton_animation(p, s.parents, frame_rate=0), "frame_rate"),
    (lambda p, s: skeleton_animation(p, s.parents, frame_rate=120, target_fps=-1), "target_fps"),
    (lambda p, s: skeleton_animation(p, s.parents, frame_rate=120, colors=["red", "blue"]), "colors"),
    (lambda p, s: skeleton_animation(p, s.parents, frame_rate=120, names=["a", "b"]), "names"),
    (lambda p, s: skeleton_animation([p, p], s.parents, frame_rate=120, offsets=np.zeros((3, 3))),
     "offsets"),
    (lambda p, s: skeleton_animation(np.where(p > 1, np.nan, p), s.parents, frame_rate=120), "NaN"),
    (lambda p, s: skeleton_animation(p, s.parents, frame_rate=120, camera="orbit"), "camera"),
    (lambda p, s: skeleton_animation(p, s.parents, frame_rate=120, trails=[4, 99]), "trails"),
    (lambda p, s: skeleton_animation(p, s.parents, frame_rate=120, feet=[(4, 99)]), "feet"),
    (lambda p, s: skeleton_animation(p, s.parents, frame_rate=120, feet="all"), "feet"),
    (lambda p, s: skeleton_pose(p, s.parents), "positions"),
    (lambda p, s: side_view(p[0], s.parents), "positions"),
    (lambda p, s: side_view(p, s.parents, frames=[0, 99]), "frames"),
    (lambda p, s: side_view(p, s.parents, markers={"m": [1, 2, 3]}), "markers"),
])
def test_bad_input_raises_value_error_naming_the_parameter(call, name):
    positions, sk = loa1_walk(n_frames=20)
    with pytest.raises(ValueError, match=re.escape(name)):
        call(positions, sk)


# --- side_view and its measures --------------------------------------------------------------

def test_side_view_strobe_of_selected_frames():
    positions, sk = loa1_walk(n_frames=120)
    frames = [0, 30, 60, 90]
    fig = side_view(positions, sk.parents, frames=frames, color="#aa0000",
                    markers={"ankle": positions[frames, 4][:, [2, 1]]},
                    annotations=[(0.5, 1.0, "note"), {"x": 0, "y": 0, "text": "origin"}])
    strobe = [t for t in fig.data if t.name.startswith("walk frame")]
    assert [t.name for t in strobe] == [f"walk frame {k}" for k in frames]
    opacities = [t.opacity for t in strobe]
    assert opacities == sorted(opacities) and opacities[-1] == 1.0
    for t, k in zip(strobe, frames):
        assert bone_count(t) == 20 and t.line.color == "#aa0000"
        pts = np.array([(a, b) for a, b in zip(t.x, t.y) if a is not None])
        expected = positions[k][:, [2, 1]]
        # every drawn point is a joint's (z, y), and every joint is drawn
        assert all(np.min(np.abs(expected - p).sum(axis=1)) < 1e-3 for p in pts)
        assert all(np.min(np.abs(pts - q).sum(axis=1)) < 1e-3 for q in expected)
    ankle = next(t for t in fig.data if t.name == "ankle")
    assert np.allclose(ankle.x, positions[frames, 4, 2])
    assert [a.text for a in fig.layout.annotations] == ["note", "origin"]
    assert fig.layout.yaxis.scaleanchor == "x"                 # metres equal on both axes


def test_side_view_default_frames_spread_over_clip():
    positions, sk = loa1_walk(n_frames=50)
    fig = side_view(positions, sk.parents)
    names = [t.name for t in fig.data if t.name.startswith("walk frame")]
    assert names[0] == "walk frame 0" and names[-1] == "walk frame 49" and len(names) == 8


def test_measure_and_angle_annotations():
    fig = go.Figure()
    add_measure(fig, (0.1, 0.0), (0.8, 0.0), "S = 0.70 m", color="green", lift=0.05)
    assert fig.data[0].x == (0.1, 0.8) and fig.data[0].y == (0.05, 0.05)
    assert fig.layout.annotations[0].text == "S = 0.70 m"
    hip, ankle = np.array([0.0, 0.9]), np.array([0.3, 0.1])
    add_angle(fig, hip, ankle, label="a_F")
    expected = np.degrees(np.arctan2(0.3, 0.8))
    assert fig.layout.annotations[1].text == f"a_F = {expected:.1f}°"
    arc = fig.data[-1]
    radii = np.hypot(np.array(arc.x) - hip[0], np.array(arc.y) - hip[1])
    assert np.allclose(radii, 0.15)
    # arm swing range between two wrist extremes at the shoulder
    assert angle_between((0, 1.4), (0.3, 0.9), (-0.2, 0.9)) == pytest.approx(
        np.degrees(np.arctan2(0.3, 0.5) + np.arctan2(0.2, 0.5)))
    with pytest.raises(ValueError, match="radius"):
        add_angle(fig, hip, ankle, radius=0)
    with pytest.raises(ValueError, match="start"):
        add_measure(fig, (0, 0, 0), (1, 0), "x")


# --- ankle path ------------------------------------------------------------------------------

def cubic(control, n):
    t = np.linspace(0, 1, n)[:, None]
    p = np.asarray(control, dtype=float)
    return (1 - t) ** 3 * p[0] + 3 * (1 - t) ** 2 * t * p[1] + 3 * (1 - t) * t ** 2 * p[2] + t ** 3 * p[3]


def test_ankle_path_figure():
    polys = np.array([[[0, 0.08], [0.05, 0.2], [0.3, 0.25], [0.4, 0.25]],
                      [[0.4, 0.25], [0.5, 0.25], [0.75, 0.15], [0.8, 0.08]]])
    c1, c2 = cubic(polys[0], 40), cubic(polys[1], 50)
    samples = np.concatenate([cubic(polys[0], 12), cubic(polys[1], 10)])
    reference = c2 + [0.0, 0.01]
    fig = ankle_path_figure(c1, c2, polys, ankle_samples=samples, reference=reference)
    names = [t.name for t in fig.data]
    assert names == ["curve 1 (lift → peak)", "curve 2 (peak → land)", "control polygon 1",
                     "control polygon 2", "ankle at each frame", "reference ankle"]
    assert np.allclose(np.c_[fig.data[0].x, fig.data[0].y], c1)
    assert np.allclose(np.c_[fig.data[3].x, fig.data[3].y], polys[1])
    assert list(fig.data[2].text) == ["P0", "P1", "P2", "P3"]
    assert len(fig.data[4].x) == len(samples)
    assert np.allclose(fig.data[5].y, reference[:, 1])
    with pytest.raises(ValueError, match="control_polygons"):
        ankle_path_figure(c1, c2, polys[:, :3])
    with pytest.raises(ValueError, match="curve2"):
        ankle_path_figure(c1, c2[:, :1], polys)
    with pytest.raises(ValueError, match="ankle_samples"):
        ankle_path_figure(c1, c2, polys, ankle_samples=np.ones((3, 3)))
    both = ankle_path_figure(c1, c2, polys, reference={"left": reference, "right": reference + 0.01})
    left, right = both.data[-2:]
    assert (left.name, right.name) == ("left", "right") and left.line.dash != right.line.dash
    assert left.line.color == right.line.color == MOCAP_COLOUR
    assert np.allclose(right.y, reference[:, 1] + 0.01)
    with pytest.raises(ValueError, match="right"):
        ankle_path_figure(c1, c2, polys, reference={"right": np.ones((3, 3))})


# --- foot events -----------------------------------------------------------------------------

def test_foot_events_figure_marks_each_key_frame_per_leg():
    t = np.arange(240) / 120.0
    lh, rh = 0.1 + 0.1 * np.sin(2 * np.pi * t), 0.1 + 0.1 * np.cos(2 * np.pi * t)
    ls, rs = np.abs(np.cos(2 * np.pi * t)), np.abs(np.sin(2 * np.pi * t))
    keys = {"K1_left": 0, "K2_left": [14, 134], "K3_left": 40,
            "right": {"K1": [60], "K2": [74], "K3": [100, 220]}}
    fig = foot_events_figure(t, lh, rh, ls, rs, keys)
    assert [tr.name for tr in fig.data[:4]] == ["left height", "right height", "left speed",
                                               "right speed"]
    markers = {}
    for tr in fig.data[4:]:
        markers.setdefault(tr.name, []).append(tr)
    assert set(markers) == {"left K1", "left K2", "left K3", "right K1", "right K2", "right K3"}
    for name, (top, bottom) in markers.items():
        leg, key = name.split()
        frames = np.atleast_1d(keys[f"{key}_{leg}"] if f"{key}_{leg}" in keys else keys[leg][key])
        assert np.allclose(top.x, t[frames]) and np.allclose(bottom.x, t[frames])
        height, speed = (lh, ls) if leg == "left" else (rh, rs)
        assert np.allclose(top.y, height[frames]) and np.allclose(bottom.y, speed[frames])
        assert top.marker.color == ("#1f77b4" if leg == "left" else "#ff7f0e")
        assert top.yaxis == "y" and bottom.yaxis == "y2"
    n_events = 1 + 2 + 1 + 1 + 1 + 2
    lines = [s for s in fig.layout.shapes if s.type == "line"]
    assert len(lines) == 2 * n_events                      # one per event on each row
    assert sorted({round(s.x0, 9) for s in lines}) == sorted(
        round(float(t[f]), 9) for f in [0, 14, 134, 40, 60, 74, 100, 220])


@pytest.mark.parametrize("kwargs, name", [
    ({"left_height": np.zeros(9)}, "left_height"),
    ({"time": np.zeros((10, 2))}, "time"),
    ({"key_frames": {"K4_left": 1}}, "key_frames"),
    ({"key_frames": {"K1_left": 10}}, "key_frames"),
    ({"key_frames": {"K1_left": 1.5}}, "key_frames"),
    ({"right_speed": [np.nan] * 10}, "right_speed"),
])
def test_foot_events_bad_input(kwargs, name):
    args = dict(time=np.arange(10) / 120, left_height=np.zeros(10), right_height=np.zeros(10),
                left_speed=np.zeros(10), right_speed=np.zeros(10), key_frames={"K1_left": 0})
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        foot_events_figure(**args)


# --- with the procedural walk ----------------------------------------------------------------

def test_figures_of_a_generated_cycle():
    from walkfit.walk import PhaseFrames, default_attributes, generate_cycle

    cycle = generate_cycle(default_attributes(), PhaseFrames(26, 13, 26), frame_rate=120.0)
    pos, sk = cycle.positions, cycle.skeleton
    fig = skeleton_animation(pos, sk.parents, frame_rate=cycle.frame_rate,
                             colors=[PROCEDURAL_COLOUR], joint_names=sk.names)
    assert abs(len(fig.frames) - (len(pos) - 1) / 120 * 30) <= 1
    assert bone_count(fig.data[-2]) == len(sk.names) - 1
    t = np.arange(len(pos)) / cycle.frame_rate
    la, ra = pos[:, sk.index("l_ankle")], pos[:, sk.index("r_ankle")]
    speed = [np.linalg.norm(np.gradient(p, axis=0), axis=1) * 120 for p in (la, ra)]
    events = foot_events_figure(t, la[:, 1], ra[:, 1], *speed, cycle.key_frames)
    marked = {tr.name for tr in events.data[4:]}
    assert marked == {f"{leg} {key}" for key in ("K1", "K2", "K3") for leg in ("left", "right")}
    k2 = cycle.key_frames["K2_left"]
    side = side_view(pos, sk.parents, frames=[k2])
    strobe = side.data[1]
    assert bone_count(strobe) == len(sk.names) - 1


# --- in a real browser -----------------------------------------------------------------------

@pytest.mark.browser
@pytest.mark.slow
def test_animation_plays_in_chromium_camera_kept_window_following(tmp_path):
    """Play advances the slider through the frames; the camera stays where it was, the height range
    stays, and the forward range is the active frame's window."""
    from pathlib import Path

    chromium = Path("/usr/bin/chromium")
    if not chromium.is_file():
        pytest.skip("needs Debian's Chromium at /usr/bin/chromium")
    sync_api = pytest.importorskip("playwright.sync_api")
    positions, sk = loa1_walk(n_frames=240)
    fig = skeleton_animation(positions, sk.parents, frame_rate=120)
    page_file = tmp_path / "anim.html"
    fig.write_html(page_file, include_plotlyjs=True, div_id="anim", auto_play=False)
    state = """() => { const gd = document.getElementById('anim');
        const s = gd._fullLayout.scene;
        return {active: gd._fullLayout.sliders[0].active, eye: s.camera.eye, up: s.camera.up,
                x: s.xaxis.range, z: s.zaxis.range}; }"""
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(chromium),
                                    args=["--no-sandbox", "--use-gl=swiftshader",
                                          "--enable-unsafe-swiftshader"])
        try:
            page = browser.new_page(viewport={"width": 900, "height": 600})
            page.goto(page_file.as_uri())
            page.wait_for_function("() => document.getElementById('anim')._fullLayout")
            before = page.evaluate(state)
            page.get_by_text("Play").click()
            page.wait_for_function("() => document.getElementById('anim')._fullLayout"
                                   ".sliders[0].active > 5", timeout=20000)
            page.get_by_text("Pause").click()
            page.wait_for_timeout(300)
            after = page.evaluate(state)
        finally:
            browser.close()
    assert before["active"] == 0 and after["active"] > 5
    assert after["eye"] == before["eye"] and after["up"] == {"x": 0, "y": 0, "z": 1}
    assert np.allclose(after["z"], before["z"])
    assert np.allclose(before["x"], fig.layout.scene.xaxis.range, atol=1e-4)
    assert np.allclose(after["x"], fig.frames[after["active"]].layout.scene.xaxis.range, atol=1e-4)


def test_3d_axis_titles_cannot_overlap_the_forward_tick_labels():
    """Plotly draws a 3-D axis title over its tick labels under the side camera: the forward axis
    has none and reads in metres on its ticks; no axis title is a code name ("z: ...")."""
    walk = np.zeros((4, 2, 3))
    walk[:, 1, 1] = 1.0
    walk[:, :, 2] = np.linspace(0, 1, 4)[:, None]
    for fig in (skeleton_animation(walk, [-1, 0], frame_rate=30),
                go.Figure(skeleton_animation(walk, [-1, 0], frame_rate=30, as_dict=True))):
        scene = fig.layout.scene
        assert not scene.xaxis.title.text and scene.xaxis.ticksuffix == " m"
        for axis in (scene.xaxis, scene.yaxis, scene.zaxis):
            assert ":" not in (axis.title.text or ""), axis.title.text


def test_as_dict_is_the_figure_unvalidated():
    """``as_dict=True`` gives the dict whose go.Figure is the figure returned otherwise."""
    walk = np.zeros((40, 2, 3))
    walk[:, 1, 1] = 1.0
    walk[:, :, 2] = np.linspace(0, 1, 40)[:, None]
    for build in (skeleton_animation, ):
        fig = build([walk, walk + 0.1], [-1, 0], frame_rate=60, names=["a", "b"], title="t")
        spec = build([walk, walk + 0.1], [-1, 0], frame_rate=60, names=["a", "b"], title="t", as_dict=True)
        assert isinstance(spec, dict) and set(spec) == {"data", "layout", "frames"}
        assert go.Figure(spec).to_plotly_json() == fig.to_plotly_json()

