"""The extensions of the paper's walk (walkfit.walk._extensions, walk_model's rules, the kernel's).

* With every extension at its neutral value the walk is the paper's bit for bit: the kernel's
  extended path against its paper path (single vectors, batches, batches mixing neutral and
  extended rows, the root-relative form, full cycles with rotations), and the model's rules
  against the paper's formulas.
* The kernel equals the model within 1e-9 m for extended vectors over the whole box (Table 1's and
  the extensions' ranges), single and batched, on three skeletons, the clamp flags too: in
  tests/test_walk_model.py, beside the paper's vectors.
* Each extension's effect, measured back from the generated walk (as the 13 attributes' are in
  test_generator.py).
* ModelSpec: names, bounds, steps and defaults from one place; the error contract.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from walkfit.errors import InputError, InputTypeError
from walkfit.walk import (
    LOA1_JOINTS,
    NEIGHBOUR_STEPS,
    VECTOR_NAMES,
    Extensions,
    LimbLengths,
    PhaseFrames,
    bounds,
    default_attributes,
    generate_cycle,
    generate_positions,
    generate_root_relative,
)
from walkfit.walk import _walk_model as model
from walkfit.walk._extensions import (
    COMPONENT_NAMES,
    COMPONENTS,
    EXTENDED_SIZE,
    EXTENSIONS,
    NEUTRAL_VALUES,
    PAPER_MODEL,
    ModelSpec,
    split_vector,
)

J = {name: i for i, name in enumerate(LOA1_JOINTS)}
PF = PhaseFrames(20, 9, 23)
N = PF.step_frames
F = PF.cycle_frames
A = default_attributes()
LIMBS = LimbLengths.default()
def extended(vector, extensions: Extensions) -> np.ndarray:
    return np.concatenate([vector, extensions.to_vector()])


# ---------------------------------------------------------------------------------------------
# Neutral: the paper's walk, bit for bit
# ---------------------------------------------------------------------------------------------

def _paper_vectors(n=9, seed=3):
    rng = np.random.default_rng(seed)
    lo, hi = bounds(LIMBS.leg_length)
    return np.concatenate([A.to_vector()[None], rng.uniform(lo, hi, size=(n - 1, 14))])


def test_neutral_extensions_give_the_papers_walk_bit_for_bit_single_and_batched():
    paper = _paper_vectors()
    neutral = np.concatenate([paper, np.tile(NEUTRAL_VALUES, (len(paper), 1))], axis=1)
    frames = [0, 3, PF.n1, PF.n1 + 2, PF.n1 + PF.n2, N + 1, F - 1]
    for kwargs in ({}, {"frames": frames}, {"frames": frames, "joints": [0, 9, 14, 17]}):
        want, want_flags = generate_positions(paper, PF, **kwargs)
        got, got_flags = generate_positions(neutral, PF, **kwargs)
        assert np.array_equal(got, want) and np.array_equal(got_flags, want_flags)
        for v, w, want_v in zip(neutral, paper, want):
            single, _ = generate_positions(v, PF, **kwargs)
            assert np.array_equal(single, want_v)
            assert np.array_equal(single, generate_positions(w, PF, **kwargs)[0])


def test_neutral_rows_of_a_batch_with_extended_rows_are_the_papers_walk_bit_for_bit():
    paper = _paper_vectors(6)
    rows = np.concatenate([paper, np.tile(NEUTRAL_VALUES, (6, 1))], axis=1)
    rows[1::2, 14:] = Extensions(arm_lag=0.1, crossing_lead=3.0, torso_lean_left=2.0,
                                 pelvis_sway_cos=-0.02).to_vector()
    frames = np.arange(0, F, 7)
    joints = [0, 14, 16, 17, 19, 20, 4, 9, 6, 11]
    got, _ = generate_positions(rows, PF, frames=frames, joints=joints)
    want, _ = generate_positions(paper, PF, frames=frames, joints=joints)
    assert np.array_equal(got[0::2], want[0::2])
    assert not np.allclose(got[1::2], want[1::2])
    xyz, _ = generate_root_relative(rows, PF, frames=frames, joints=joints[1:])
    yz, _ = generate_root_relative(paper, PF, frames=frames, joints=joints[1:])
    assert np.array_equal(xyz[1:, :, 0::2], yz[:, :, 0::2])


def test_a_neutral_full_cycle_has_the_papers_rotations_and_positions():
    for v in _paper_vectors(4):
        paper = generate_cycle(v, PF)
        for cycle in (generate_cycle(extended(v, Extensions()), PF),
                      generate_cycle(v, PF, extensions=Extensions())):
            assert np.array_equal(cycle.positions, paper.positions)
            assert np.array_equal(cycle.local_rotations, paper.local_rotations)
            assert cycle.extensions.is_neutral


def test_the_models_rules_at_their_neutral_values_are_the_papers_formulas():
    aF, aB = math.radians(A.forward_angle), math.radians(A.backward_angle)
    for t in (0.0, 0.3, 0.999):
        assert model.pendulum_angle(1, t, A) == t * aF
        assert model.pendulum_angle(3, t, A) == -(1.0 - t) * aB
    for frame in range(0, N, 5):
        phase = model.frame_phase(frame, PF)
        clock = model.arm_clock(phase)
        assert clock == (phase.arm_time, phase.phase > 1)
        assert model.torso_angles(phase) == (0.0, 0.0) and model.pelvis_sway(phase) == 0.0
    assert model.leg_plane((0.1, 0.9), (0.3, 0.08), -0.05, 0.0) == (0.0, (0.3, 0.08))
    swing = model.arm_swing(A)
    assert swing.left == swing.right == (math.radians(A.arm_angle), math.radians(model.ARM_CENTRE_DEG))


# ---------------------------------------------------------------------------------------------
# Each extension, measured back from the walk
# ---------------------------------------------------------------------------------------------

def cycle_of(**values):
    return generate_cycle(A, PF, extensions=Extensions(**values))


def sagittal_angle(v):
    """Degrees of vectors (..., 3) from the downward vertical in the sagittal plane, forward +."""
    return np.degrees(np.arctan2(v[..., 2], -v[..., 1]))


def upper_arm_angle(positions, side):
    return sagittal_angle(positions[:, J[f"{side}_elbow"]] - positions[:, J[f"{side}_shoulder"]])


def test_the_arm_lag_moves_the_arms_extremes_behind_the_heel_strikes():
    for lag in (0.1, -0.15):
        c = cycle_of(arm_lag=lag)
        left = upper_arm_angle(c.positions, "l")
        rearmost = PF.n1 + lag * N                          # frames after the left heel strike
        assert int(np.argmin(left)) == round(rearmost) % F
        assert int(np.argmax(left)) == round(rearmost + N) % F
        assert np.ptp(left) == pytest.approx(A.arm_angle, abs=0.2)


def test_the_crossing_lead_puts_the_hip_ahead_of_the_stance_ankle_at_k1_and_keeps_the_foot_planted():
    lead = 5.0
    c = cycle_of(crossing_lead=lead)
    ahead = c.positions[0, J["HumanoidRoot"], 2] - c.positions[0, J["r_ankle"], 2]
    assert ahead == pytest.approx(model.stance_reach(LIMBS) * math.sin(math.radians(lead)), abs=1e-12)
    stance = c.positions[:PF.n1 + 1, J["r_ankle"]]            # the right foot stands in phase 1
    assert np.ptp(stance, axis=0).max() < 1e-12
    assert not c.any_unreachable


def test_the_torso_lean_tilts_the_head_about_the_root_to_the_same_side_in_both_steps():
    c = cycle_of(torso_lean_forward=8.0, torso_lean_left=3.0)
    head = c.positions[:, J["head_top"]] - c.positions[:, J["HumanoidRoot"]]
    forward = np.degrees(np.arctan2(head[:, 2], np.hypot(head[:, 1], head[:, 0])))
    np.testing.assert_allclose(forward, 8.0, atol=1e-9)
    np.testing.assert_allclose(np.degrees(np.arctan2(head[:, 0], head[:, 1])), 3.0, atol=1e-9)
    paper = generate_cycle(A, PF)
    hips = [J["l_hip"], J["r_hip"]]
    np.testing.assert_allclose(c.positions[:, hips], paper.positions[:, hips], atol=1e-12)  # the pelvis stays


def test_the_arm_asymmetry_gives_each_arm_its_own_range_and_centre():
    c = cycle_of(arm_swing_difference=20.0, arm_centre_difference=6.0)
    left, right = upper_arm_angle(c.positions, "l"), upper_arm_angle(c.positions, "r")
    assert np.ptp(left) == pytest.approx(A.arm_angle + 10.0, abs=0.2)
    assert np.ptp(right) == pytest.approx(A.arm_angle - 10.0, abs=0.2)
    centres = [(a.max() + a.min()) / 2 for a in (left, right)]
    assert centres[0] - centres[1] == pytest.approx(6.0, abs=0.2)


def test_the_pelvis_sway_moves_the_root_sideways_while_the_feet_keep_their_tracks():
    a, b = -0.03, 0.01
    c = cycle_of(pelvis_sway_cos=a, pelvis_sway_sin=b)
    f = np.arange(F)
    wave = a * np.cos(2 * np.pi * f / F) + b * np.sin(2 * np.pi * f / F)
    np.testing.assert_allclose(c.positions[:, 0, 0], wave, atol=1e-12)
    paper = generate_cycle(A, PF)
    for joint in ("l_ankle", "r_ankle", "l_toe", "r_toe"):        # every frame, stance and swing
        np.testing.assert_allclose(c.positions[:, J[joint], 0], paper.positions[:, J[joint], 0], atol=1e-12)
        np.testing.assert_allclose(c.positions[:, J[joint], 1:], paper.positions[:, J[joint], 1:], atol=1e-12)
    for bone, length in (("knee", LIMBS.thigh), ("ankle", LIMBS.shank)):
        parent = "hip" if bone == "knee" else "knee"
        for side in "lr":
            bone_vectors = c.positions[:, J[f"{side}_{bone}"]] - c.positions[:, J[f"{side}_{parent}"]]
            lengths = np.linalg.norm(bone_vectors, axis=1)
            np.testing.assert_allclose(lengths, length, atol=1e-12)


def test_the_elbow_flexion_adds_its_offsets_to_the_papers_rest_and_gain():
    rest_offset, gain_offset = 10.0, -0.2
    rest, gain = model.ELBOW_REST_DEG + rest_offset, model.ELBOW_GAIN + gain_offset     # 25, 0.3
    c = cycle_of(elbow_rest_offset=rest_offset, elbow_gain_offset=gain_offset)
    p = c.positions
    upper = upper_arm_angle(p, "l")
    flexion = sagittal_angle(p[:, J["l_wrist"]] - p[:, J["l_elbow"]]) - upper
    np.testing.assert_allclose(flexion, rest + gain * (upper - upper.min()), atol=1e-9)


def test_the_torso_sway_pitches_twice_and_rolls_once_a_cycle():
    pc, ps, rc, rs = 3.0, -2.0, 4.0, 1.5
    c = cycle_of(torso_pitch_cos=pc, torso_pitch_sin=ps, torso_roll_cos=rc, torso_roll_sin=rs)
    head = c.positions[:, J["head_top"]] - c.positions[:, J["HumanoidRoot"]]
    w = 2 * np.pi * np.arange(F) / F
    pitch = np.degrees(np.arctan2(head[:, 2], np.hypot(head[:, 1], head[:, 0])))
    roll = np.degrees(np.arctan2(head[:, 0], head[:, 1]))
    np.testing.assert_allclose(pitch, pc * np.cos(2 * w) + ps * np.sin(2 * w), atol=1e-9)
    np.testing.assert_allclose(roll, rc * np.cos(w) + rs * np.sin(w), atol=1e-9)


# ---------------------------------------------------------------------------------------------
# The catalogue and ModelSpec
# ---------------------------------------------------------------------------------------------

def test_every_component_has_a_meaning_a_unit_a_range_a_step_and_its_neutral_inside_the_range():
    assert COMPONENT_NAMES == tuple(f.name for f in dataclasses.fields(Extensions))
    for c in COMPONENTS:
        assert c.label and c.description and c.unit in ("deg", "m", "step", "")
        assert c.lower <= c.neutral <= c.upper and c.step > 0
    assert {e.name for e in EXTENSIONS} == {name for e in EXTENSIONS for name in [e.name]}
    assert sum(len(e.components) for e in EXTENSIONS) == len(COMPONENTS)


def test_a_model_spec_gives_names_bounds_steps_and_defaults_from_one_place():
    spec = ModelSpec(["pelvis_sway", "arm_lag"])
    assert spec.extensions == ("arm_lag", "pelvis_sway")           # the catalogue's order
    assert spec.names == VECTOR_NAMES + ("arm_lag", "pelvis_sway_cos", "pelvis_sway_sin")
    lower, upper = spec.bounds(LIMBS.leg_length)
    paper_lower, paper_upper = bounds(LIMBS.leg_length)
    assert np.array_equal(lower[:14], paper_lower) and np.array_equal(upper[:14], paper_upper)
    assert lower[14:].tolist() == [-0.5, -0.1, -0.1] and upper[14:].tolist() == [0.5, 0.1, 0.1]
    assert np.array_equal(spec.steps[:14], NEIGHBOUR_STEPS)
    assert spec.steps[14:].tolist() == [0.02, 0.005, 0.005]
    x = spec.default_vector()
    assert x.shape == (spec.dim,) and np.array_equal(x[:14], A.to_vector()) and not x[14:].any()
    x[14:] = [0.1, -0.02, 0.01]
    full = spec.full_vector(x)
    assert full.shape == (EXTENDED_SIZE,)
    assert split_vector(full)[1] == Extensions(arm_lag=0.1, pelvis_sway_cos=-0.02, pelvis_sway_sin=0.01)
    assert np.array_equal(spec.search_vector(full), x)
    assert np.array_equal(PAPER_MODEL.full_vector(A.to_vector()), A.to_vector())
    assert ModelSpec("all").extensions == tuple(e.name for e in EXTENSIONS)
    assert ModelSpec(["arm_lag"]) == ModelSpec(("arm_lag",)) != PAPER_MODEL


def test_bad_extension_input_names_the_parameter():
    with pytest.raises(InputError, match="no_such"):
        ModelSpec(["arm_lag", "no_such"])
    with pytest.raises(InputTypeError, match="extensions"):
        ModelSpec(3)
    with pytest.raises(InputError, match="arm_lag = nan"):
        Extensions(arm_lag=float("nan"))
    with pytest.raises(InputTypeError, match="crossing_lead"):
        Extensions(crossing_lead=True)
    bad = extended(A.to_vector(), Extensions())
    bad[14 + COMPONENT_NAMES.index("torso_lean_left")] = np.inf
    with pytest.raises(InputError, match="torso_lean_left"):
        generate_positions(bad, PF)
    with pytest.raises(InputError, match="28"):
        generate_positions(np.zeros(20), PF)
    with pytest.raises(InputError, match="shape"):
        ModelSpec(["arm_lag"]).full_vectors(np.zeros((2, 14)))
    with pytest.raises(InputError, match="both"):
        generate_cycle(extended(A.to_vector(), Extensions()), PF, extensions=Extensions())
