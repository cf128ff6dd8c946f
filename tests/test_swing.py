"""The swing ankle in the step frame: where the procedural curves are, and how far a recorded path is."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.mocap import synthetic_reference
from walkfit.mocap._swing import (
    LEGS,
    compare_swings,
    control_points,
    curve_points,
    distance_to_curve,
    swing_path,
)
from walkfit.walk import (
    LimbLengths,
    PhaseFrames,
    WalkAttributes,
    bounds,
    cubic_bezier,
    default_attributes,
    default_skeleton,
    generate_cycle,
    limb_lengths,
    loa1_skeleton,
)

PHASES = PhaseFrames(24, 11, 27)


def skeletons():
    tall = LimbLengths.default()
    return [default_skeleton(),
            loa1_skeleton(type(tall)(**{**tall.__dict__, "thigh": tall.thigh * 1.12,
                                        "shank": tall.shank * 1.08, "ankle_height": 0.07}))]


def vectors(skeleton, count=4, seed=0):
    """The default walk and random reachable ones inside Table 1's box."""
    lower, upper = bounds(limb_lengths(skeleton).leg_length)
    rng = np.random.default_rng(seed)
    out = [default_attributes(skeleton).to_vector()]
    while len(out) < count:
        v = out[0] + rng.uniform(-0.25, 0.25, size=14) * (upper - lower) * 0.3
        v = np.clip(v, lower, upper)
        if not generate_cycle(v, PHASES, skeleton).any_unreachable:
            out.append(v)
    return out


@pytest.mark.parametrize("sk", skeletons(), ids=["default", "tall"])
def test_procedural_ankle_lies_on_its_curves_for_both_legs(sk):
    for v in vectors(sk):
        attrs = WalkAttributes.from_vector(v)
        cycle = generate_cycle(attrs, PHASES, sk)
        ankle_height = limb_lengths(cycle.skeleton).ankle_height
        for leg in LEGS:
            path = swing_path(cycle.positions, cycle.key_frames, leg)
            polygons = control_points(attrs, path)
            assert path.points[path.peak] == pytest.approx([0.0, ankle_height + attrs.step_height], abs=1e-9)
            assert path.land == pytest.approx([attrs.step_length, ankle_height], abs=1e-9)
            assert distance_to_curve(path.points, curve_points(polygons)).max() < 1e-6


def test_the_left_swing_runs_past_the_cycle_end_and_mirrors_the_right():
    attrs = default_attributes()
    cycle = generate_cycle(attrs, PHASES)
    kf, n = cycle.key_frames, cycle.n_frames
    left, right = (swing_path(cycle.positions, kf, leg) for leg in LEGS)
    assert left.frames[0] == kf["K3_right"] and left.frames[-1] == n + kf["K2_left"]
    assert left.frames[left.peak] == n
    assert right.frames[0] == kf["K3_left"] and right.frames[-1] == kf["K2_right"]
    assert np.allclose(left.points, right.points, atol=1e-9)    # the right step mirrors the left


def test_step_frame_does_not_depend_on_where_the_walk_is():
    cycle = generate_cycle(default_attributes(), PHASES)
    moved = cycle.positions + np.array([0.3, 0.0, 7.5])
    for leg in LEGS:
        assert np.allclose(swing_path(moved, cycle.key_frames, leg).points,
                           swing_path(cycle.positions, cycle.key_frames, leg).points, atol=1e-12)


def test_a_walk_made_from_attributes_is_at_no_distance_from_their_curves():
    target = synthetic_reference(seed=3)
    fit = compare_swings(target.hidden_vector, target)
    off = compare_swings(default_attributes(target.skeleton), target)
    for leg in LEGS:
        assert fit[leg].max < 1e-6
        assert off[leg].rms > 100 * fit[leg].max + 0.005       # other attributes: centimetres away


def test_compare_swings_distances_are_those_to_the_bezier_curves(cmu_dir):
    from walkfit.mocap import load_reference

    ref = load_reference(cmu_dir / "07_01.bvh")
    swings = compare_swings(default_attributes(ref.skeleton), ref)
    u = np.linspace(0.0, 1.0, 20001)
    for swing in swings.values():
        dense = np.concatenate(cubic_bezier(swing.control_points, u))       # 40002 points on the curves
        brute = np.linalg.norm(swing.reference.points[:, None] - dense[None], axis=-1).min(axis=1)
        assert np.allclose(swing.distances, brute, atol=1e-5)
        assert swing.rms == pytest.approx(np.sqrt(np.mean(brute ** 2)), abs=1e-5)
        assert swing.max == pytest.approx(brute.max(), abs=1e-5)
    # in the step frame the right ankle at K1_right is measured from the left (stance) ankle then
    k1, j = ref.key_frames["K1_right"], ref.skeleton.index
    right = swings["right"].reference
    assert right.points[right.peak, 0] == pytest.approx(
        ref.positions[k1, j("r_ankle"), 2] - ref.positions[k1, j("l_ankle"), 2])
    assert right.points[right.peak, 1] == pytest.approx(ref.positions[k1, j("r_ankle"), 1])
    assert swings["left"].curve.shape == swings["right"].curve.shape
    assert not np.allclose(swings["left"].reference.points[:5], swings["right"].reference.points[:5])


def test_distance_to_a_polyline():
    line = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
    points = [[0.5, -0.2], [1.3, 0.5], [-1.0, 0.0], [2.0, 2.0], [0.9, 0.1]]
    assert distance_to_curve(points, line) == pytest.approx([0.2, 0.3, 1.0, np.sqrt(2.0), 0.1])


@pytest.mark.parametrize("call, name", [
    (lambda c: swing_path(c.positions, c.key_frames, "middle"), "leg"),
    (lambda c: swing_path(c.positions, {k: v for k, v in c.key_frames.items() if k != "K3_right"}, "left"),
     "K3_right"),
    (lambda c: swing_path(c.positions, {**c.key_frames, "K2_right": 999}, "right"), "K2_right"),
    (lambda c: swing_path(c.positions, {**c.key_frames, "K1_right": 3}, "right"), "time order"),
    (lambda c: swing_path(c.positions[:, :10], c.key_frames, "right"), "positions"),
    (lambda c: distance_to_curve([[0.0, 0.0]], [[1.0, 1.0]]), "curve"),
])
def test_bad_input_names_what_is_wrong(call, name):
    cycle = generate_cycle(default_attributes(), PHASES)
    with pytest.raises(ValueError, match=name):
        call(cycle)
