"""The readable reference model (walkfit.walk._walk_model): each rule's geometry, and the fast kernel
behind walkfit.walk._generator equal to it, for the paper's vectors and for vectors with every extension
(walkfit.walk._extensions; their own geometry and neutral values: tests/test_extensions.py).

Tolerances: 1e-9 m between kernel and model (they compute the same rules in different ways:
Horner's rule against the Bernstein form, half-angle tangents against sin and cos, a planar
forward kinematics against rotation matrices); 1e-12 where a rule holds by construction.
"""
from __future__ import annotations

import ast
import dataclasses
import importlib
import json
import math
from pathlib import Path

import numpy as np
import pytest

from walkfit.walk import (
    LOA1_JOINTS,
    LimbLengths,
    PhaseFrames,
    WalkAttributes,
    bounds,
    default_attributes,
    default_skeleton,
    generate_cycle,
    generate_positions,
    generate_root_relative,
    limb_lengths,
    loa1_skeleton,
)
from walkfit.walk import _bezier as bezier
from walkfit.walk import _generator as generator
from walkfit.walk import _walk_kernel as _walk_kernel
from walkfit.walk import _walk_model as model
from walkfit.walk._extensions import COMPONENTS, NEUTRAL_VALUES, split_vector

REPO = Path(__file__).resolve().parents[1]
J = {name: i for i, name in enumerate(LOA1_JOINTS)}
PF = PhaseFrames(20, 9, 23)
#: Other limb lengths and lateral offsets than the default skeleton's.
OTHER_LIMBS = LimbLengths(0.38, 0.36, 0.07, 0.12, 0.08, 0.06, 0.45, 0.11, 0.11, 0.17, 0.06, 0.27,
                          0.23, knee_inset=0.04, ankle_inset=0.07, elbow_outset=0.05, wrist_outset=-0.02)
SKELETONS = {"default": default_skeleton(), "other": loa1_skeleton(OTHER_LIMBS)}
CONSTANTS = ("KEY_REACH", "REACH_MARGIN", "ARM_CENTRE_DEG", "ELBOW_REST_DEG", "ELBOW_GAIN",
             "EASE_LIMITS")


def box_vectors(limbs, n, seed, extended=False):
    """Vectors spread over the whole Table 1 box, plus natural ones near the default walk; with
    ``extended``, full extended vectors (the 14 components of walkfit.walk._extensions after them: mild
    values with the natural walks, anything in their ranges with the others)."""
    rng = np.random.default_rng(seed)
    lo, hi = bounds(limbs.leg_length)
    default = default_attributes(loa1_skeleton(limbs)).to_vector()
    natural = np.clip(default + rng.normal(size=(n // 2, 14)) * (hi - lo) * 0.02, lo, hi)
    vectors = np.concatenate([default[None], natural, rng.uniform(lo, hi, size=(n - n // 2, 14))])
    if not extended:
        return vectors
    low = np.array([c.lower for c in COMPONENTS])
    high = np.array([c.upper for c in COMPONENTS])
    values = rng.uniform(low, high, size=(len(vectors), len(COMPONENTS)))
    values[: n // 2 + 1] = NEUTRAL_VALUES + (values[: n // 2 + 1] - NEUTRAL_VALUES) * 0.3
    return np.concatenate([vectors, values], axis=1)


def model_cycles(vectors, phase_frames, limbs):
    cycles = []
    for v in vectors:
        paper, extensions = split_vector(v)
        cycles.append(model.walk_cycle(WalkAttributes.from_vector(paper), phase_frames, limbs, extensions))
    return cycles


# ---------------------------------------------------------------------------------------------
# One home for each constant and for the functions the app draws
# ---------------------------------------------------------------------------------------------

def _module_assignments(path):
    tree = ast.parse(Path(path).read_text())
    return {target.id for node in tree.body if isinstance(node, (ast.Assign, ast.AnnAssign))
            for target in (node.targets if isinstance(node, ast.Assign) else [node.target])
            if isinstance(target, ast.Name)}


def test_each_constant_is_defined_in_the_model_only_and_used_from_there():
    for module in (generator, _walk_kernel):
        assert not set(CONSTANTS) & _module_assignments(module.__file__), module.__name__
    for name in CONSTANTS:
        assert name in _module_assignments(model.__file__)
        assert getattr(_walk_kernel, name) is getattr(model, name)
        assert getattr(generator, name) is getattr(model, name)
    assert generator.ease is model.ease


def test_the_model_does_not_import_the_kernel_or_the_generator():
    tree = ast.parse(Path(model.__file__).read_text())
    imported = {alias.name for node in ast.walk(tree) if isinstance(node, ast.Import) for alias in node.names}
    imported |= {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)}
    imported |= {f"{node.module}.{alias.name}" for node in ast.walk(tree)
                 if isinstance(node, ast.ImportFrom) for alias in node.names}
    assert not any("_walk_kernel" in name or "generator" in name for name in imported), imported


_DRAWN = ("ease", "cubic_bezier", "ankle_path_control_points", "ankle_path")


def _sources():
    """(file, Python source) of the app, walkfit (but the model and bezier) and the notebooks."""
    own = {Path(model.__file__).resolve(), Path(bezier.__file__).resolve()}
    for pattern in ("app.py", "app_pages/*.py", "ui/*.py", "walkfit/**/*.py", "notebooks/solutions/*.py"):
        for path in sorted(REPO.glob(pattern)):
            if path.resolve() not in own:
                yield path, path.read_text()
    for path in sorted(REPO.glob("notebooks/*.ipynb")):
        cells = json.loads(path.read_text())["cells"]
        code = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
        yield path, "\n".join(line for line in code.splitlines() if not line.lstrip().startswith(("%", "!")))


def test_the_ease_and_bezier_functions_the_app_draws_are_the_models():
    the_models = {"ease": model.ease, "cubic_bezier": bezier.cubic_bezier,
                  "ankle_path_control_points": bezier.ankle_path_control_points,
                  "ankle_path": bezier.ankle_path}
    seen = set()
    for path, source in _sources():
        tree = ast.parse(source)
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef):
                assert node.name not in _DRAWN, f"{path.name} defines its own {node.name}"
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("walkfit"):
                for alias in node.names:
                    if alias.name in _DRAWN:
                        imported = getattr(importlib.import_module(node.module), alias.name)
                        assert imported is the_models[alias.name], (path.name, node.module, alias.name)
                        seen.add((path.name, alias.name))
    # the figures of the ease (Walk attributes page) and of the swing curves (Ankle path page)
    assert {("_walk_views.py", "ease"), ("_walk_views.py", "cubic_bezier"), ("_swing.py", "cubic_bezier"),
            ("_swing.py", "ankle_path_control_points")} <= seen, seen


def test_the_model_poses_the_swing_with_the_bezier_and_ease_functions(monkeypatch):
    calls = []

    def spy(name, function):
        def wrapped(*args, **kwargs):
            calls.append(name)
            return function(*args, **kwargs)
        return wrapped

    monkeypatch.setattr(bezier, "cubic_bezier", spy("cubic_bezier", bezier.cubic_bezier))
    monkeypatch.setattr(bezier, "ankle_path_control_points",
                        spy("ankle_path_control_points", bezier.ankle_path_control_points))
    monkeypatch.setattr(model, "ease", spy("ease", model.ease))
    a, limbs = default_attributes(), LimbLengths.default()
    for frame in (3, PF.n1 + PF.n2 + 4):             # phase 1 (left swing), phase 3 (right swing)
        calls.clear()
        model.frame_pose(frame, a, PF, limbs)
        assert {"cubic_bezier", "ankle_path_control_points", "ease"} <= set(calls), frame


# ---------------------------------------------------------------------------------------------
# The kernel equals the model
# ---------------------------------------------------------------------------------------------

@pytest.fixture(scope="module", params=[(name, kind) for name in SKELETONS for kind in ("paper", "extended")],
                ids=lambda p: "-".join(p))
def walks(request):
    """Vectors over the box on one skeleton (the paper's, or with every extension), with the
    model's cycles (some clamped, some not)."""
    name, kind = request.param
    skeleton = SKELETONS[name]
    limbs = limb_lengths(skeleton)
    vectors = box_vectors(limbs, 24 if kind == "paper" else 16, seed=len(name), extended=kind == "extended")
    cycles = model_cycles(vectors, PF, limbs)
    clamped = [bool(c.clamped.any() or c.key_frames_clamped) for c in cycles]
    assert 2 <= sum(clamped) <= len(clamped) - 2, "want both reachable and clamped vectors"
    return skeleton, vectors, cycles


def test_the_kernel_equals_the_model_at_every_joint_and_frame_single_and_batched(walks):
    skeleton, vectors, cycles = walks
    batch, flags = generate_positions(vectors, PF, skeleton)
    for v, m, positions, flag in zip(vectors, cycles, batch, flags):
        np.testing.assert_allclose(positions, m.positions, rtol=0, atol=1e-9)
        single, single_flag = generate_positions(v, PF, skeleton)
        assert np.array_equal(single, positions)            # the same bits whatever the batch
        assert bool(flag) == bool(single_flag) == bool(m.clamped.any() or m.key_frames_clamped)


def test_the_kernels_cycle_and_rotations_equal_the_models_and_so_do_the_clamped_frames(walks):
    skeleton, vectors, cycles = walks
    for v, m in zip(vectors, cycles):
        c = generate_cycle(v, PF, skeleton)
        np.testing.assert_allclose(c.positions, m.positions, rtol=0, atol=1e-9)
        np.testing.assert_allclose(c.local_rotations, m.local_rotations, rtol=0, atol=1e-9)
        np.testing.assert_array_equal(c.unreachable, m.clamped)


def test_sampled_frames_and_the_root_relative_form_equal_the_model(walks):
    skeleton, vectors, cycles = walks
    frames = [0, 5, PF.n1, PF.n1 + 4, PF.n1 + PF.n2, PF.cycle_frames - 1, 60, 5]
    joints = ["head_top", "l_knee", "r_ankle", "l_toe", "r_elbow", "l_wrist", "HumanoidRoot"]
    index = [J[j] for j in joints]
    pos, flags = generate_positions(vectors, PF, skeleton, frames=frames, joints=joints)
    relative_form, rel_flags = generate_root_relative(vectors, PF, skeleton, frames=frames, joints=joints)
    axes = slice(1, 3) if len(relative_form) == 2 else slice(0, 3)   # (y, z), or (x, y, z) when extended
    for b, m in enumerate(cycles):
        want = m.positions[frames][:, index]
        np.testing.assert_allclose(pos[b], want, rtol=0, atol=1e-9)
        relative = (want - m.positions[frames][:, [0]])[..., axes].transpose(2, 0, 1)
        relative = relative.reshape(len(relative_form), -1)
        np.testing.assert_allclose(relative_form[:, :, b], relative, rtol=0, atol=1e-9)
        # the flag: a clamp in a sampled frame, or at a key frame whatever is sampled
        assert flags[b] == rel_flags[b] == bool(m.clamped[frames].any() or m.key_frames_clamped)


@pytest.mark.data
def test_the_kernel_equals_the_model_for_a_real_performer_with_and_without_extensions(cmu_dir):
    from walkfit.mocap import load_reference

    reference = load_reference(cmu_dir / "07_01.bvh")
    limbs = limb_lengths(reference.skeleton)
    assert limbs != LimbLengths.default()
    vectors = box_vectors(limbs, 6, seed=7)
    batch, flags = generate_positions(vectors, reference.phase_frames, reference.skeleton)
    for b, m in enumerate(model_cycles(vectors, reference.phase_frames, limbs)):
        np.testing.assert_allclose(batch[b], m.positions, rtol=0, atol=1e-9)
        assert flags[b] == bool(m.clamped.any() or m.key_frames_clamped)
    vectors = box_vectors(limbs, 6, seed=8, extended=True)
    batch, flags = generate_positions(vectors, reference.phase_frames, reference.skeleton)
    for b, m in enumerate(model_cycles(vectors, reference.phase_frames, limbs)):
        np.testing.assert_allclose(batch[b], m.positions, rtol=0, atol=1e-9)
        assert flags[b] == bool(m.clamped.any() or m.key_frames_clamped)


# ---------------------------------------------------------------------------------------------
# The rules, one by one
# ---------------------------------------------------------------------------------------------

LIMBS = LimbLengths.default()
A = default_attributes()


def test_frame_phase_follows_fig1():
    pf = PhaseFrames(4, 2, 3)
    got = [model.frame_phase(f, pf) for f in range(pf.cycle_frames)]
    assert [p.phase for p in got] == [1, 1, 1, 1, 2, 2, 3, 3, 3] * 2
    assert [p.right_step for p in got] == [False] * 9 + [True] * 9
    assert [p.time for p in got[:9]] == [0, 0.25, 0.5, 0.75, 0, 0.5, 0, 1 / 3, 2 / 3]
    assert got[4].arm_time == 0.0 and got[3].arm_time == pytest.approx(8 / 9)
    with pytest.raises(ValueError, match="frame"):
        model.frame_phase(18, pf)


def test_the_pendulum_keeps_the_hip_at_the_stance_reach_with_the_leg_angles_at_the_key_frames():
    r = model.stance_reach(LIMBS)
    assert r == pytest.approx(model.KEY_REACH * LIMBS.sagittal_leg_length)
    for phase, ankle_z in ((1, 0.0), (3, A.step_length)):
        for t in np.linspace(0, 1, 7):
            z, y = model.single_support_hip(phase, t, A, LIMBS)
            assert math.hypot(z - ankle_z, y - LIMBS.ankle_height) == pytest.approx(r, abs=1e-12)
    k1, k2, k3 = model.key_frame_hips(A, LIMBS)
    assert k1 == (0.0, LIMBS.ankle_height + r)                     # leg vertical at K1
    assert math.degrees(math.atan2(k2[0], k2[1] - LIMBS.ankle_height)) == pytest.approx(A.forward_angle)
    assert math.degrees(math.atan2(A.step_length - k3[0], k3[1] - LIMBS.ankle_height)) == pytest.approx(
        A.backward_angle)


def test_the_hermite_curve_meets_its_end_points_and_tangents():
    rng = np.random.default_rng(0)
    for p0, m0, p1, m1 in rng.normal(size=(10, 4)):
        assert model.hermite(p0, m0, p1, m1, 0.0) == pytest.approx(p0)
        assert model.hermite(p0, m0, p1, m1, 1.0) == pytest.approx(p1)
        h = 1e-6
        assert (model.hermite(p0, m0, p1, m1, h) - p0) / h == pytest.approx(m0, abs=1e-4)
        assert (p1 - model.hermite(p0, m0, p1, m1, 1 - h)) / h == pytest.approx(m1, abs=1e-4)


def test_fritsch_carlson_tangents_keep_a_rising_curve_monotone():
    rng = np.random.default_rng(1)
    t = np.linspace(0, 1, 201)
    for rise, m0, m1 in zip(rng.uniform(0.01, 1, 200), rng.uniform(0, 5, 200), rng.uniform(0, 5, 200)):
        s0, s1 = model.fritsch_carlson(rise, m0, m1)
        assert 0 <= s0 <= m0 and 0 <= s1 <= m1
        values = [model.hermite(0.0, s0, rise, s1, x) for x in t]
        assert np.all(np.diff(values) >= -1e-15)
    assert model.fritsch_carlson(0.0, 1.0, 2.0) == (0.0, 0.0)


def test_the_double_support_hip_joins_the_pendulum_smoothly_at_k2_and_k3():
    pf = PhaseFrames(26, 13, 26)
    _, k2, k3 = model.key_frame_hips(A, LIMBS)
    assert model.double_support_hip(0.0, A, LIMBS, pf) == pytest.approx(k2, abs=1e-12)
    assert model.double_support_hip(1.0, A, LIMBS, pf) == pytest.approx(k3, abs=1e-12)
    # the same velocity per frame on both sides of K2 and K3 (the default tangents are not limited)
    h = 1e-6
    for side, t_single, phase, n_single in ((0, 1.0, 1, pf.n1), (1, 0.0, 3, pf.n3)):
        t_double = float(side)
        d_single = np.subtract(model.single_support_hip(phase, t_single + (h if side else -h), A, LIMBS),
                               model.single_support_hip(phase, t_single, A, LIMBS)) / (h * n_single)
        d_double = np.subtract(model.double_support_hip(t_double + (h if side else -h), A, LIMBS, pf),
                               model.double_support_hip(t_double, A, LIMBS, pf)) / (h * pf.n2)
        np.testing.assert_allclose(d_double, d_single, rtol=1e-4)
    z = [model.double_support_hip(t, A, LIMBS, pf)[0] for t in np.linspace(0, 1, 50)]
    assert np.all(np.diff(z) > 0)                                  # the root moves forward


def test_the_rear_foot_rolls_about_its_toe_to_keep_the_stance_reach():
    r, rho = model.stance_reach(LIMBS), math.hypot(LIMBS.ankle_height, LIMBS.foot)
    toe = LIMBS.foot
    flat = model.rear_foot_roll((0.05, LIMBS.ankle_height + 0.8 * r), toe, LIMBS)
    assert flat.pitch == 0.0 and flat.ankle == pytest.approx((0.0, LIMBS.ankle_height), abs=1e-12)
    for hip_z in np.linspace(0.35, 0.65, 8):          # the flat ankle out of reach, the toe not
        roll = model.rear_foot_roll((hip_z, 0.85), toe, LIMBS)
        assert math.dist(roll.ankle, (toe, 0.0)) == pytest.approx(rho, abs=1e-12)   # the toe stays put
        assert roll.pitch > 0
        assert math.dist(roll.ankle, (hip_z, 0.85)) == pytest.approx(r, abs=1e-12)
    far = model.rear_foot_roll((toe + 2 * (r + rho), 0.5), toe, LIMBS)       # beyond reach: points at the hip
    direction = np.subtract(far.ankle, (toe, 0.0))
    to_hip = np.subtract((toe + 2 * (r + rho), 0.5), (toe, 0.0))
    assert direction[0] * to_hip[1] - direction[1] * to_hip[0] == pytest.approx(0.0, abs=1e-12)


def test_the_swing_ankle_follows_the_curves_from_lift_off_over_the_peak_to_landing():
    ah, H, S = LIMBS.ankle_height, A.step_height, A.step_length
    lift = model.lift_off(A, LIMBS)
    assert model.swing_ankle(3, 0.0, A, LIMBS) == pytest.approx(lift.ankle, abs=1e-12)
    assert model.swing_ankle(1, 0.0, A, LIMBS) == pytest.approx((0.0, ah + H), abs=1e-12)
    assert model.swing_ankle(3, 1 - 1e-9, A, LIMBS) == pytest.approx((S, ah + H), abs=1e-6)
    assert model.swing_ankle(1, 1 - 1e-9, A, LIMBS) == pytest.approx((S, ah), abs=1e-6)
    uniform = dataclasses.replace(A, ease_exponent=1.0)
    curve = model.swing_control_points(uniform, LIMBS, 0.0, (-0.3, 0.1))[1]      # curve 2: no lift point
    for t in (0.1, 0.4, 0.8):       # ease 1: the Bézier parameter is the normalised time
        assert model.swing_ankle(1, t, uniform, LIMBS) == pytest.approx(tuple(bezier.cubic_bezier(curve, t)))
    assert model.swing_foot_pitch(0.0, A, LIMBS) == lift.pitch
    assert model.swing_foot_pitch(1.0, A, LIMBS) == 0.0


def test_two_bone_ik_reaches_the_target_with_the_knee_forward_or_clamps_and_flags():
    thigh, shank = LIMBS.sagittal_thigh, LIMBS.sagittal_shank
    hip = (0.1, 0.9)
    rng = np.random.default_rng(2)
    for _ in range(50):
        target = (hip[0] + rng.uniform(-0.6, 0.6), hip[1] - rng.uniform(0.05, 0.85))
        leg = model.leg_ik(hip, target, LIMBS)
        knee = (hip[0] + thigh * math.sin(leg.thigh), hip[1] - thigh * math.cos(leg.thigh))
        ankle = (knee[0] + shank * math.sin(leg.shank), knee[1] - shank * math.cos(leg.shank))
        low, high = model.reach_limits(LIMBS)
        distance = math.dist(hip, target)
        assert leg.clamped == (not low <= distance <= high)
        assert math.dist(hip, ankle) == pytest.approx(min(max(distance, low), high), abs=1e-12)
        if not leg.clamped:
            assert ankle == pytest.approx(target, abs=1e-12)
        assert leg.thigh >= leg.shank                   # the knee bends forward, never back


def test_the_arms_swing_through_the_arm_angle_opposite_to_the_legs_with_the_elbow_rule():
    pf = PhaseFrames(26, 13, 26)
    angles = np.array([model.upper_arm_angles(model.frame_phase(f, pf), A) for f in range(pf.step_frames)])
    left, right = np.degrees(angles.T)
    cycle = np.concatenate([left, right])          # the left arm's cycle: the right step mirrors
    assert cycle.max() - cycle.min() == pytest.approx(A.arm_angle, abs=0.1)
    assert cycle.max() == pytest.approx(right[pf.n1])             # foremost at the right heel strike
    assert left[pf.n1] == pytest.approx(model.ARM_CENTRE_DEG - A.arm_angle / 2)    # rearmost at K2
    np.testing.assert_allclose(left + right, 2 * model.ARM_CENTRE_DEG, atol=1e-12)  # opposite arms
    for upper in np.radians(left):
        flexion = math.degrees(model.forearm_angle(upper, model.arm_swing(A).left) - upper)
        rearmost = model.ARM_CENTRE_DEG - A.arm_angle / 2
        ahead = math.degrees(upper) - rearmost
        assert flexion == pytest.approx(model.ELBOW_REST_DEG + model.ELBOW_GAIN * ahead)


def test_the_right_step_is_the_mirrored_left_step():
    pose = model.left_step_pose(model.frame_phase(7, PF), A, LIMBS, PF)
    mirrored = model.mirrored_pose(pose, A.step_length)
    assert mirrored.thigh == pose.thigh.swapped() and mirrored.forearm == pose.forearm.swapped()
    assert mirrored.root == (pose.root[0] + A.step_length, pose.root[1])
    assert model.mirrored_pose(mirrored, A.step_length).thigh == pose.thigh
    left = model.pose_positions(pose, LIMBS)
    right = model.pose_positions(mirrored, LIMBS)
    mirror = [LOA1_JOINTS.index(n.replace("l_", "#").replace("r_", "l_").replace("#", "r_"))
              for n in LOA1_JOINTS]
    np.testing.assert_allclose(right, left[mirror] * [-1, 1, 1] + [0, 0, A.step_length], atol=1e-12)


def test_the_models_bones_keep_their_lengths():
    sk = loa1_skeleton(OTHER_LIMBS)
    for frame in range(0, PF.cycle_frames, 5):
        pos = model.pose_positions(model.frame_pose(frame, default_attributes(sk), PF, OTHER_LIMBS),
                                   OTHER_LIMBS)
        bones = np.linalg.norm(pos[1:] - pos[sk.parents[1:]], axis=-1)
        np.testing.assert_allclose(bones, sk.bone_lengths()[1:], atol=1e-12)


def test_the_model_checks_its_inputs():
    with pytest.raises(TypeError, match="attributes"):
        model.walk_cycle(A.to_vector(), PF, LIMBS)
    with pytest.raises(TypeError, match="limbs"):
        model.walk_cycle(A, PF, default_skeleton())
    with pytest.raises(ValueError, match="t must lie in"):
        model.ease(1.5, 2.0)
    with pytest.raises(ValueError, match="phase must be 1 or 3"):
        model.swing_ankle(2, 0.5, A, LIMBS)
