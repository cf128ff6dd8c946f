"""Gait key frames and the cut cycle on every walking clip; hand marks; overrides."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from conftest import clip_files
from test_mocap_clips import (
    PAIRED_TRIALS,
    STYLISED_CLIPS,
    STYLISED_MISSING,
    WALKING_CLIPS,
    available,
    clip,
)
from walkfit.errors import GaitDetectionError
from walkfit.mocap import (
    CYCLE_KEYS,
    cut_cycle,
    detect_gait_events,
    loa1_positions,
    measure_gait,
    normalise_heading,
    toe_tip_positions,
)
from walkfit.walk import LOA1_JOINTS, PhaseFrames

HAND = json.loads((Path(__file__).parent / "data" / "hand_marked_keyframes.json").read_text())
_cache = {}


def events_of(cmu_dir, name):
    if name not in _cache:
        m = normalise_heading(clip(str(cmu_dir), name))
        pos = m.positions()
        t = loa1_positions(m, pos)
        _cache[name] = (t, detect_gait_events(t, m.frame_rate, toe_tip_positions(m, pos)))
    return _cache[name]


@pytest.mark.parametrize("name", WALKING_CLIPS)
def test_cycle_of_every_walking_clip_is_plausible(cmu_dir, name):
    t, ev = events_of(cmu_dir, name)
    cyc = cut_cycle(ev)
    assert 0.8 <= cyc.duration <= 1.6
    assert 0.05 <= cyc.double_support_fraction <= 0.35
    left, right = cyc.step_frames["left"], cyc.step_frames["right"]
    assert abs(left - right) <= 0.15 * max(left, right)
    keys = [cyc.key_frames[k] for k in CYCLE_KEYS] + [cyc.stop]
    assert keys == sorted(keys) and keys[0] == cyc.start
    # K1: the legs really cross there, the left ankle coming from behind
    la, ra = LOA1_JOINTS.index("l_ankle"), LOA1_JOINTS.index("r_ankle")
    d = t[:, la, 2] - t[:, ra, 2]
    for frame, sign in ((cyc.start, 1), (cyc.key_frames["K1_right"], -1), (cyc.stop, 1)):
        assert abs(d[frame]) < 0.05 and sign * (d[min(frame + 5, len(d) - 1)] - d[frame - 5]) > 0
    # the phase frames are the means of the two steps
    for k, n in enumerate(cyc.phase_frames):
        assert n >= 2 and abs(n - (cyc.steps["left"][k] + cyc.steps["right"][k]) / 2) <= 0.5
    # at heel strike the landing foot is ahead; at toe off the other one is
    assert t[cyc.key_frames["K2_left"], la, 2] > t[cyc.key_frames["K2_left"], ra, 2]
    assert t[cyc.key_frames["K3_right"], ra, 2] > t[cyc.key_frames["K3_right"], la, 2]


@pytest.mark.parametrize("trial", [trial for trial, _ in PAIRED_TRIALS])
def test_bvh_and_amc_copies_give_the_same_cycle(cmu_dir, trial):
    a = cut_cycle(events_of(cmu_dir, f"{trial}.bvh")[1])
    b = cut_cycle(events_of(cmu_dir, f"{trial}.amc")[1])
    assert a.key_frames == b.key_frames and a.phase_frames == b.phase_frames


@pytest.mark.parametrize("name", sorted(set(HAND["clips"]) & set(clip_files())))
def test_detection_matches_frames_marked_by_hand(cmu_dir, name):
    marks = HAND["clips"][name]
    cyc = cut_cycle(events_of(cmu_dir, name)[1])
    found = dict(cyc.key_frames, end=cyc.stop)
    for key, frame in marks.items():
        assert abs(found[key] - frame) <= 3, (key, found[key], frame)


@pytest.mark.parametrize("name", STYLISED_CLIPS or STYLISED_MISSING)
def test_stylised_clips_are_not_regular_walks(cmu_dir, name):
    """131_* (Michael Jackson styled) are read, but their best cycle fails a walk's checks."""
    _, ev = events_of(cmu_dir, name)
    try:
        cyc = cut_cycle(ev)
    except GaitDetectionError:
        return
    left, right = cyc.step_frames["left"], cyc.step_frames["right"]
    assert abs(left - right) > 0.15 * max(left, right) or not 0.05 <= cyc.double_support_fraction <= 0.35


def test_overrides_replace_detected_frames(cmu_dir):
    _, ev = events_of(cmu_dir, "07_01.bvh")
    auto = cut_cycle(ev)
    k = auto.key_frames
    hand = cut_cycle(ev, overrides={"K2_left": k["K2_left"] + 4, "K3_right": k["K3_right"] - 2})
    assert hand.key_frames["K2_left"] == k["K2_left"] + 4
    assert hand.steps["left"][0] == auto.steps["left"][0] + 4
    assert hand.steps["left"][1] == auto.steps["left"][1] - 4
    assert hand.overridden == ("K2_left", "K3_right")
    n1 = (hand.steps["left"][0] + hand.steps["right"][0]) / 2
    assert hand.phase_frames.n1 == int(np.floor(n1 + 0.5))
    # choosing another cycle by its K1_left, and its end
    later = cut_cycle(ev, overrides={"K1_left": int(ev.crossings["left"][-2])})
    assert later.start == ev.crossings["left"][-2]
    short = cut_cycle(ev, overrides={"end": auto.stop - 1})
    assert short.n_frames == auto.n_frames - 1


@pytest.mark.parametrize("overrides,error,words", [
    ({"K2_left": 10_000}, ValueError, "outside"), ({"K9": 3}, ValueError, "unknown key frame"),
    ({"K2_left": 2.5}, TypeError, "integer"), ({"K2_left": 1}, ValueError, "out of order"),
])
def test_bad_overrides(cmu_dir, overrides, error, words):
    _, ev = events_of(cmu_dir, "07_01.bvh")
    with pytest.raises(error, match=words):
        cut_cycle(ev, overrides=overrides)


def test_cycle_choice(cmu_dir):
    _, ev = events_of(cmu_dir, available("08_04.bvh", "07_05.bvh"))
    first = cut_cycle(ev, cycle=0)
    assert first.start == min(c for c in ev.crossings["left"] if c >= first.start)
    with pytest.raises(ValueError, match="cycle"):
        cut_cycle(ev, cycle=99)


def test_a_clip_that_does_not_walk(cmu_dir):
    t, _ = events_of(cmu_dir, "07_01.bvh")
    still = np.repeat(t[:1], 200, axis=0)
    with pytest.raises(GaitDetectionError, match="not a walking clip"):
        detect_gait_events(still, 120.0)
    with pytest.raises(GaitDetectionError, match="no complete gait cycle"):
        cut_cycle(detect_gait_events(t[:60], 120.0))
    with pytest.raises(ValueError, match="frame_rate"):
        detect_gait_events(t, 0.0)


def test_measured_gait(cmu_dir):
    t, ev = events_of(cmu_dir, available("35_01.amc", "07_05.amc"))
    cyc = cut_cycle(ev)
    gait = measure_gait(t, cyc)
    root = t[:, 0]
    travel = root[cyc.stop - 1, 2] - root[cyc.start, 2]
    assert np.isclose(gait["walking_speed"], travel / ((cyc.n_frames - 1) / 120.0), rtol=1e-3)
    # two steps make one stride: the step length is about half the root's travel per cycle
    assert 0.8 < 2 * gait["step_length"] / travel < 1.2
    assert 0.05 < gait["step_height"] < 0.4
    assert isinstance(cyc.phase_frames, PhaseFrames)


def test_procedural_walk_legs_cross_where_the_generator_says():
    from walkfit.walk import default_attributes, generate_cycle

    cycle = generate_cycle(default_attributes(), PhaseFrames(24, 10, 28))
    pos = cycle.positions
    stride = 2 * cycle.attributes.step_length  # the root advances one step length per step
    walk = np.concatenate([pos + [0.0, 0.0, k * stride] for k in range(3)])
    ev = detect_gait_events(walk, cycle.frame_rate)
    n = pos.shape[0]
    for side in ("left", "right"):
        expect = cycle.key_frames[f"K1_{side}"]
        got = ev.crossings[side]
        assert len(got) >= 2 and np.all(np.abs((got - expect + n // 2) % n - n // 2) <= 1)
    cut = cut_cycle(ev)
    assert cut.n_frames == n and cut.start % n == cycle.key_frames["K1_left"]


@pytest.mark.parametrize("name", WALKING_CLIPS)
def test_without_toe_tips_the_toe_base_rule_is_a_little_later(cmu_dir, name):
    t, ev = events_of(cmu_dir, name)
    tips = cut_cycle(ev)
    base = cut_cycle(detect_gait_events(t, 120.0))
    assert 0.05 <= base.double_support_fraction <= 0.35
    for key in CYCLE_KEYS:
        delta = base.key_frames[key] - tips.key_frames[key]
        assert (0 <= delta <= 8) if key.startswith("K3") else delta == 0, (key, delta)


@pytest.mark.parametrize("name", ["07_01.bvh", "08_07.bvh"])
def test_key_frames_set_by_hand_give_the_detected_cycles_phase_frames(cmu_dir, name):
    from walkfit.mocap import cycle_from_key_frames

    _, ev = events_of(cmu_dir, name)
    detected = cut_cycle(ev)
    by_hand = cycle_from_key_frames(detected.relative_key_frames(), detected.n_frames, ev.frame_rate)
    assert by_hand.phase_frames == detected.phase_frames
    assert by_hand.steps == detected.steps
    assert by_hand.key_frames == detected.relative_key_frames()


def test_key_frames_set_by_hand_must_be_complete_and_in_order():
    from walkfit.mocap import cycle_from_key_frames

    keys = {"K1_left": 0, "K2_left": 26, "K3_left": 39, "K1_right": 65, "K2_right": 91,
            "K3_right": 104}
    with pytest.raises(ValueError, match="missing"):
        cycle_from_key_frames({k: v for k, v in keys.items() if k != "K3_left"}, 130, 120.0)
    with pytest.raises(ValueError, match="out of order"):
        cycle_from_key_frames({**keys, "K2_left": 50}, 130, 120.0)
    with pytest.raises(ValueError, match="outside"):
        cycle_from_key_frames({**keys, "K3_right": 131}, 130, 120.0)
