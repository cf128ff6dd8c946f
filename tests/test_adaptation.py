"""walkfit.directing._adaptation and walkfit.experiments._adaptation: the gait rule, the directed walk,
the baselines."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from walkfit.directing._adaptation import (
    DEFAULT_RULE,
    FORWARD_LENGTHS,
    Gait,
    WalkRequest,
    _kept_reach_angle,
    adapt_walk,
    adapted_objective,
    fit_gait_rule,
    performer_of,
    positions_objective,
    resampled_recording,
    walk_gait,
)
from walkfit.errors import InputError, InputTypeError
from walkfit.experiments._adaptation import (
    CANDIDATES,
    SPEED_CLIPS,
    compare_pair,
    fit_walk,
    leave_one_out_rules,
    rule_check,
)
from walkfit.fitting import WalkObjective
from walkfit.mocap import resolve_clip, synthetic_reference
from walkfit.walk import ModelSpec, PhaseFrames, generate_positions, key_frame_hips, limb_lengths

ALL = ModelSpec("all")


@pytest.fixture(scope="module")
def clips(cmu_dir):
    """The speed clips at hand: all six with ../shared, subject 07's three offline (the shipped
    clips hold no speed series of subject 08)."""
    held = {p.stem for p in cmu_dir.glob("*.bvh")} | {p.stem for p in cmu_dir.glob("*.amc")}
    found = {name: resolve_clip(name, folders=[cmu_dir]) for name in SPEED_CLIPS if name in held}
    assert {"07_01", "07_05", "07_12"} <= set(found)
    return found


def every_speed_clip(clips):
    """All of :data:`SPEED_CLIPS`, or a skip naming the missing ones (two performers are needed to
    leave one out)."""
    missing = [name for name in SPEED_CLIPS if name not in clips]
    if missing:
        pytest.skip(f"needs {', '.join(missing)} (../shared/mocap/cmu or `walkfit samples`)")
    return clips


@pytest.fixture(scope="module")
def synthetic():
    return synthetic_reference(seed=3)


# -- the request ---------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs, word", [
    ({"speed": 0.1}, "speed"), ({"speed": 1.2, "step_length": 5.0}, "step_length"),
    ({"speed": 1.2, "cadence": 500}, "cadence"), ({"speed": float("nan")}, "speed"),
    ({"speed": 1.2, "step_length": 0.7, "cadence": 100}, "not both"),
])
def test_a_bad_request_is_refused_naming_the_parameter(kwargs, word):
    with pytest.raises(InputError, match=word):
        WalkRequest(**kwargs)


def test_a_request_that_is_not_a_number_is_a_type_error():
    with pytest.raises(InputTypeError, match="speed"):
        WalkRequest("fast")


# -- the gait --------------------------------------------------------------------------------

def test_the_gait_of_a_generated_walk_is_its_step_per_step_time(synthetic):
    g = walk_gait(synthetic)
    assert g.step_length == pytest.approx(synthetic.hidden_vector[0], rel=0.01)
    assert g.cadence == pytest.approx(60 * synthetic.frame_rate / synthetic.phase_frames.step_frames)
    assert g.froude_speed == pytest.approx(g.speed / math.sqrt(9.81 * g.leg_length))


def test_performers_are_the_cmu_subjects():
    assert [performer_of(n) for n in ("07_01", "cmu:08_04", "upload")] == ["07", "08", "upload"]


# -- the rule ----------------------------------------------------------------------------------

def _gaits(exponent, slope, performers=("01", "02"), speeds=(0.9, 1.3, 1.8), leg=0.85, fps=120.0):
    """Walks whose step follows the power law exactly, each performer with its own factor."""
    out = []
    for p_index, p in enumerate(performers):
        for i, v in enumerate(speeds):
            froude = v / math.sqrt(9.81 * leg)
            step = leg * (0.8 + 0.1 * p_index) * froude ** exponent
            n = fps * step / v
            n2 = (0.25 + 0.05 * p_index + slope * froude) * n
            pf = PhaseFrames(10, 2, 10)     # placeholder, replaced below
            out.append((Gait(f"{p}_{i}", p, v, pf, fps, leg), n, n2))
    gaits = []
    for g, n, n2 in out:
        # whole frames: pick phase frames whose total and n2 round the exact ones; correct the
        # speed so that the step is exact
        total, support = int(round(n)), int(round(n2))
        pf = PhaseFrames((total - support) // 2, support, total - support - (total - support) // 2)
        speed = g.speed * n / total
        gaits.append(replace(g, phase_frames=pf, speed=speed))
    return gaits


def test_the_rule_recovers_a_power_law_with_one_factor_per_performer():
    gaits = _gaits(0.3, -0.2)
    rule = fit_gait_rule(gaits)
    # whole frames move the speeds and shares a little off the exact law
    assert rule.stride_exponent == pytest.approx(0.3, abs=0.03)
    assert rule.double_support_slope == pytest.approx(-0.2, abs=0.05)


def test_leaving_a_performer_out_changes_the_walks_the_rule_is_measured_on():
    gaits = _gaits(0.3, -0.2, performers=("01", "02", "03"))
    rule = fit_gait_rule(gaits, exclude_performer="02")
    assert not any(name.startswith("02_") for name in rule.clips)
    with pytest.raises(InputError, match="two walks"):
        fit_gait_rule([g for g in gaits if g.name.endswith("_0")])


def test_the_default_rule_is_the_rule_measured_on_the_cmu_speed_clips(clips):
    clips = every_speed_clip(clips)
    measured = fit_gait_rule([walk_gait(r) for r in clips.values()])
    assert measured.stride_exponent == pytest.approx(DEFAULT_RULE.stride_exponent, abs=5e-4)
    assert measured.double_support_slope == pytest.approx(DEFAULT_RULE.double_support_slope, abs=5e-4)
    assert measured.clips == DEFAULT_RULE.clips


def test_the_rule_predicts_the_same_step_at_the_source_speed(clips):
    g = walk_gait(clips["07_01"])
    assert DEFAULT_RULE.step_length(g, g.speed, g.leg_length) == pytest.approx(g.step_length)
    assert DEFAULT_RULE.double_support(g, g.speed, g.leg_length) == pytest.approx(g.double_support)


def test_the_leave_one_out_check_uses_rules_without_the_pairs_performer(clips):
    clips = every_speed_clip(clips)
    check = rule_check(clips.values())
    rules = leave_one_out_rules(clips.values())
    assert len(check) == 8
    for _, row in check.iterrows():
        rule = rules[performer_of(row["source"])]
        assert row["stride_exponent"] == rule.stride_exponent
        assert not any(performer_of(c) == performer_of(row["source"]) for c in rule.clips)
        assert row["cadence error %"] == pytest.approx(
            100 * (row["predicted cadence"] / row["cadence"] - 1))


# -- the adaptation ----------------------------------------------------------------------------

def test_the_kept_reach_angle_keeps_the_distance_between_hip_and_other_ankle():
    step, reach, angle = 0.6, 0.84, 20.0
    for new_step in (0.5, 0.6, 0.7):
        new = _kept_reach_angle(angle, step, new_step, reach)
        before = math.hypot(step - reach * math.sin(math.radians(angle)),
                            reach * math.cos(math.radians(angle)))
        after = math.hypot(new_step - reach * math.sin(math.radians(new)),
                           reach * math.cos(math.radians(new)))
        assert after == pytest.approx(before)
    assert _kept_reach_angle(angle, step, 0.7, reach) > angle > _kept_reach_angle(angle, step, 0.5, reach)


def test_the_request_at_the_source_gait_leaves_the_walk_as_fitted(synthetic):
    g = walk_gait(synthetic)
    ad = adapt_walk(synthetic.hidden_vector, WalkRequest(g.speed), synthetic)
    assert ad.stride_ratio == pytest.approx(1.0)
    assert tuple(ad.phase_frames) == tuple(synthetic.phase_frames)
    np.testing.assert_allclose(ad.vector, synthetic.hidden_vector, atol=1e-9)


def test_a_faster_request_moves_stride_and_timing_and_keeps_the_style(synthetic):
    g = walk_gait(synthetic)
    x = synthetic.hidden_vector
    ad = adapt_walk(x, WalkRequest(g.speed * 1.25), synthetic, repair_evaluations=0)
    names = ALL.names[:14]
    k = ad.stride_ratio
    assert k > 1 and ad.cadence > g.cadence
    for name in FORWARD_LENGTHS:
        i = names.index(name)
        assert ad.vector[i] == pytest.approx(x[i] * k)
    for name in ("step_height", "arm_angle", "ease_exponent", "land_y", "lift_y", "peak1_y", "peak2_y"):
        i = names.index(name)
        assert ad.vector[i] == x[i]
    assert ad.vector[3] > x[3] and ad.vector[4] > x[4]
    assert ad.phase_frames.n2 / ad.phase_frames.step_frames < g.double_support


def _other_leg_distances(vector, limbs):
    """Hip to the front ankle at K2 and to the rear ankle at K3 (both flat, at ankle height)."""
    from walkfit.walk import WalkAttributes

    hips = key_frame_hips(WalkAttributes.from_vector(vector), limbs)
    step = vector[0]
    return (math.hypot(step - hips.k2[0], hips.k2[1] - limbs.ankle_height),
            math.hypot(hips.k3[0], hips.k3[1] - limbs.ankle_height))


def test_the_leg_angles_keep_the_other_legs_reach_at_k2_and_k3(synthetic):
    g = walk_gait(synthetic)
    ad = adapt_walk(synthetic.hidden_vector, WalkRequest(g.speed, step_length=g.step_length * 1.2),
                    synthetic, repair_evaluations=0)
    limbs = limb_lengths(synthetic.skeleton)
    assert _other_leg_distances(ad.vector, limbs) == pytest.approx(
        _other_leg_distances(synthetic.hidden_vector, limbs))
    assert ad.vector[0] == pytest.approx(synthetic.hidden_vector[0] * ad.stride_ratio)


def test_copying_only_the_step_length_makes_the_legs_unable_to_reach_and_the_rule_does_not(clips):
    source, target = clips["07_01"], clips["07_12"]
    fit = fit_walk(source, ALL)
    g = walk_gait(target)
    ad = adapt_walk(fit.x, WalkRequest(g.speed, step_length=g.step_length), source, model=ALL,
                    skeleton=target.skeleton)
    naive = fit.x.copy()
    naive[0] = ad.vector[0]
    f = adapted_objective(ad, target)
    assert f.reach_excess(naive) > 10 * max(f.reach_excess(ad.vector), 1e-4)
    _, bad = generate_positions(ad.full_vector, ad.phase_frames, ad.skeleton)
    assert not bad
    assert f(ad.vector) < f(naive)


def test_the_repair_makes_a_clamped_walk_reachable_and_is_reported(clips):
    source = clips["07_01"]
    fit = fit_walk(source, ALL)
    g = walk_gait(clips["07_12"])
    raw = adapt_walk(fit.x, WalkRequest(g.speed, step_length=g.step_length), source, model=ALL,
                     repair_evaluations=0)
    _, clamped = generate_positions(raw.full_vector, raw.phase_frames, raw.skeleton)
    ad = adapt_walk(fit.x, WalkRequest(g.speed, step_length=g.step_length), source, model=ALL)
    _, still = generate_positions(ad.full_vector, ad.phase_frames, ad.skeleton)
    assert not still
    assert ad.repaired == bool(clamped)
    # the rule's column is the unrepaired walk; the rest of the table is what the repair moved
    np.testing.assert_allclose(ad.moved.loc[raw.moved.index, "rule"], raw.moved["after"])
    repaired_only = ad.moved.drop(index=raw.moved.index)
    np.testing.assert_array_equal(repaired_only["rule"], repaired_only["before"])


# -- the baselines -----------------------------------------------------------------------------

def test_the_resampled_recording_is_the_recording_at_its_own_timing(clips):
    ref = clips["07_01"]
    assert ref.n_frames == ref.phase_frames.cycle_frames
    same = resampled_recording(ref, ref.phase_frames, walk_gait(ref).step_length)
    np.testing.assert_allclose(same, ref.positions, atol=1e-9)


def test_the_resampled_recording_has_the_requested_frames_and_travel(clips):
    ref = clips["07_12"]
    pf = PhaseFrames(30, 20, 30)
    out = resampled_recording(ref, pf, 0.9)
    assert out.shape == (pf.cycle_frames, 21, 3)
    root = out[:, 0]
    per_step = (root[-1, 2] - root[0, 2]) / ((len(out) - 1) / pf.step_frames)
    assert per_step == pytest.approx(0.9, rel=0.02)


def test_positions_objective_is_the_walk_objective_for_generated_positions(synthetic):
    model = ModelSpec(["torso_sway"])
    x = model.search_vector(np.concatenate([synthetic.hidden_vector, ALL.default_vector()[14:]]))
    x[-1] = 3.0                                   # a roll: the x coordinates differ too
    f = WalkObjective(synthetic, model=model)
    positions, _ = generate_positions(model.full_vector(x), synthetic.phase_frames, synthetic.skeleton)
    value, rms = positions_objective(synthetic, positions, f.frames)
    assert value == pytest.approx(f(x), rel=1e-9)
    assert rms["all"] == pytest.approx(f.rms_cm(x)["all"], rel=1e-9)


def test_positions_objective_refuses_frames_beyond_the_cycles(synthetic):
    with pytest.raises(InputError, match="frames"):
        positions_objective(synthetic, synthetic.positions[:10], [0, 12])


@pytest.mark.slow
def test_a_pair_comparison_reports_every_candidate_as_its_own_objective(clips):
    source, target = clips["07_12"], clips["07_01"]
    pair = compare_pair(source, target, ALL, request="speed+step")
    assert list(pair.table.index) == list(CANDIDATES)
    floor = fit_walk(target, ALL)
    assert pair.table.loc[CANDIDATES[4], "objective"] == pytest.approx(floor.fun)
    carried = adapted_objective(pair.adapted, target)(fit_walk(source, ALL).x)
    assert pair.table.loc[CANDIDATES[3], "objective"] == pytest.approx(carried)
    assert pair.ratio_to_floor == pytest.approx(
        pair.table.loc["adapted", "objective"] / floor.fun)


def test_exact_speed_makes_the_generated_walk_move_at_the_requested_speed(synthetic):
    g = walk_gait(synthetic)
    request = WalkRequest(g.speed * 1.2)
    kept = adapt_walk(synthetic.hidden_vector, request, synthetic, repair_evaluations=0)
    exact = adapt_walk(synthetic.hidden_vector, request, synthetic, repair_evaluations=0,
                       exact_speed=True)
    # whole frames round the step's duration: the speed is exact to a frame's share of a step
    assert exact.speed == pytest.approx(request.speed, rel=1 / exact.phase_frames.step_frames)
    ratio = synthetic.hidden_vector[0] / g.step_length
    assert kept.speed == pytest.approx(request.speed * ratio, rel=1 / kept.phase_frames.step_frames)


def test_a_request_beyond_the_models_range_is_refused_naming_the_attribute(synthetic):
    g = walk_gait(synthetic)
    with pytest.raises(InputError, match="step_length = .* outside its range"):
        adapt_walk(synthetic.hidden_vector, WalkRequest(1.0, step_length=1.95), synthetic)
    assert g.leg_length < 1.0


@pytest.mark.slow
def test_the_results_pages_table_is_what_compare_pair_measures(clips):
    """docs/RESULTS.md, "Directing the walk": a row of the extended model's speed+step table."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "RESULTS.md").read_text(encoding="utf-8")
    section = text.split("#### model: all; request: speed+step", 1)[1]
    row = next(line for line in section.splitlines() if line.startswith("| 07_12 | 07_01 |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    pair = compare_pair(clips["07_12"], clips["07_01"], ALL, request="speed+step")
    measured = [f"{pair.table.loc[name, 'objective']:.3f}" for name in CANDIDATES]
    assert cells[2:7] == measured
    assert cells[7] == f"{pair.ratio_to_floor:.3f}"
