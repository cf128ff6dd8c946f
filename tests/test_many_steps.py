"""A walk of many steps: forward along a line, walkable (no slide, above the ground, smooth
swing), exported as a BVH file that bvhio and Blender read back."""
from __future__ import annotations

import json
import math
import shutil
import subprocess
from dataclasses import replace
from functools import cache
from pathlib import Path

import bvhio
import numpy as np
import pytest

from conftest import clip_files
from walkfit.directing import (
    ManyStepWalk,
    WalkRequest,
    adapt_walk,
    check_walk,
    clean_swing,
    directed_walk,
    directed_walk_checks,
    performer_recordings,
    walk_gait,
    walk_many_steps,
)
from walkfit.fitting import WalkObjective, fit_least_squares
from walkfit.mocap import load_reference, save_bvh
from walkfit.walk import (
    LOA1_JOINTS,
    LimbLengths,
    PhaseFrames,
    WalkCycle,
    ankle_path_control_points,
    cubic_bezier,
    default_attributes,
    generate_cycle,
)

PHASES = PhaseFrames(26, 13, 26)
#: Joint positions read back from a BVH file must match walkfit's within 0.01 mm.
BVH_TOLERANCE = 1e-5
#: A smooth swing turns less than this at the peak from the frame before to the frame after.
SMOOTH_PEAK_TURN_DEG = 5.0
#: Given to Blender: import the BVH file, write the armature's bones and their heads at the frames
#: asked for as JSON. Debian's Blender 3.4 importer opens the file with mode 'rU', which Python 3.11
#: removed: the script drops the 'U' from open's mode before it imports (the file is left as it is).
BLENDER_SCRIPT = """
import builtins
import json
import sys

import bpy

_open = builtins.open


def _open_without_u(file, mode="r", *args, **kwargs):
    return _open(file, mode.replace("U", ""), *args, **kwargs)


builtins.open = _open_without_u
bvh_path, out_path, *frames = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.import_anim.bvh(filepath=bvh_path, update_scene_fps=True, update_scene_duration=True)
armature = bpy.context.object
scene = bpy.context.scene
heads = {}
for frame in map(int, frames):
    scene.frame_set(scene.frame_start + frame)
    heads[frame] = {bone.name: list(armature.matrix_world @ bone.head) for bone in armature.pose.bones}
with _open(out_path, "w") as out:
    json.dump({"bones": [bone.name for bone in armature.data.bones], "frame_start": scene.frame_start,
               "frame_end": scene.frame_end, "fps": scene.render.fps / scene.render.fps_base,
               "heads": heads}, out)
"""


def _curve2(attrs, limbs=None):
    """The landing curve (peak to landing) of a left step, (z, y) on a fine grid."""
    limbs = limbs or LimbLengths.default()
    ah = limbs.ankle_height
    cps = ankle_path_control_points((0.0, 0.0), (0.0, ah + attrs.step_height), (attrs.step_length, ah),
                                    attrs.lift_cp, attrs.peak1_cp, attrs.peak2_cp, attrs.land_cp)
    return cubic_bezier(cps[1], np.linspace(0.0, 1.0, 2001))


def test_cycles_follow_each_other_forward_along_a_line():
    attrs = default_attributes()
    walk = walk_many_steps(attrs, PHASES, cycles=3)
    cycle = generate_cycle(attrs, PHASES)
    F = cycle.n_frames
    assert isinstance(walk, WalkCycle) and walk.n_frames == 3 * F and walk.cycle_frames == F
    for c in range(3):
        moved = cycle.positions + [0.0, 0.0, 2 * c * attrs.step_length]
        assert np.abs(walk.positions[c * F:(c + 1) * F] - moved).max() < 1e-12
        assert np.array_equal(walk.local_rotations[c * F:(c + 1) * F], cycle.local_rotations)
    root = walk.root_positions
    assert np.all(np.diff(root[:, 2]) >= 0) and np.ptp(root[:, 0]) == 0.0   # forward, on a line
    measured = (root[2 * F, 2] - root[0, 2]) / (2 * F / walk.frame_rate)
    assert math.isclose(measured, walk.speed, rel_tol=1e-12)
    # the join between cycles moves no more than the frames inside a cycle do
    moves = np.linalg.norm(np.diff(walk.positions, axis=0), axis=2).max(axis=1)
    assert moves[F - 1] <= moves[:F - 1].max() + 1e-12


def test_a_dipping_cornered_swing_is_measured_and_cleaned():
    # curve 2 dives under the floor after the peak
    attrs = replace(default_attributes(), peak2_cp=(0.05, -0.2), land_cp=(-0.05, 0.03))
    lowest = _curve2(attrs)[:, 1].min() - LimbLengths.default().ankle_height
    corner = math.degrees(math.atan2(0.2, 0.05))                     # -peak1_cp is along +z
    raw = check_walk(walk_many_steps(attrs, PHASES, cycles=2, clean=False))
    # the flat foot's toe base is an ankle height below the ankle; the frames sample the curve,
    # and where the leg cannot reach that low its clamp holds the ankle nearer the hip, above it
    assert 100 * lowest - 1e-9 <= raw.lowest_foot_cm < 100 * lowest / 2 < 0
    assert raw.peak_turn_deg > 0.8 * corner
    cleaned = walk_many_steps(attrs, PHASES, cycles=2)
    assert _curve2(cleaned.attributes)[:, 1].min() >= LimbLengths.default().ankle_height - 1e-12
    checks = check_walk(cleaned)
    assert checks.lowest_foot_cm >= -1e-9 and checks.peak_turn_deg < SMOOTH_PEAK_TURN_DEG
    assert cleaned.attributes.peak2_cp != attrs.peak2_cp
    assert cleaned.attributes.step_length == attrs.step_length


def test_a_swing_that_goes_back_and_crosses_itself_is_measured_and_cleaned():
    # curve 2's inner control points swapped far over: the ankle overshoots, comes back, loops
    attrs = replace(default_attributes(), peak2_cp=(0.9, -0.02), land_cp=(-0.9, 0.12))
    path = _curve2(attrs)
    assert np.diff(path[:, 0]).min() < 0
    raw = check_walk(walk_many_steps(attrs, PHASES, cycles=2, clean=False))
    assert raw.backward_cm > 1.0 and raw.loops >= 1
    checks = check_walk(walk_many_steps(attrs, PHASES, cycles=2))
    assert checks.backward_cm <= 1e-9 and checks.loops == 0
    assert np.diff(_curve2(clean_swing(attrs))[:, 0]).min() >= -1e-12


def test_clean_swing_keeps_clean_walks_and_everything_but_the_control_points():
    attrs = default_attributes()
    assert clean_swing(attrs) is attrs
    odd = replace(attrs, peak1_cp=(-0.2, 0.1), peak2_cp=(0.1, 0.05), lift_cp=(-0.05, -0.02))
    cleaned = clean_swing(odd).to_vector()
    assert np.array_equal(cleaned[:6], odd.to_vector()[:6])
    into, out = -cleaned[10:12], cleaned[12:14]
    assert abs(into[0] * out[1] - into[1] * out[0]) < 1e-12 and into @ out > 0    # one tangent
    assert cleaned[8] >= 0 and cleaned[9] >= 0            # the lift control point forward and up


def test_bad_input():
    with pytest.raises(ValueError, match="cycles"):
        walk_many_steps(default_attributes(), PHASES, cycles=0)
    with pytest.raises(TypeError, match="clean"):
        walk_many_steps(default_attributes(), PHASES, clean="yes")
    with pytest.raises(TypeError, match="walk"):
        check_walk(generate_cycle(default_attributes(), PHASES))


@cache
def _fitted(folder: str, name: str, model_name: str = "paper"):
    from walkfit.walk import ModelSpec

    ref = load_reference(Path(folder) / f"{name}.bvh")
    model = ModelSpec() if model_name == "paper" else ModelSpec(model_name)
    objective = WalkObjective(ref, model=model)
    return ref, model, fit_least_squares(objective, objective.default_vector(), max_nfev=500, seed=0).x


def _adapted(folder, source, target):
    ref, model, x = _fitted(folder, source)
    target_ref = load_reference(Path(folder) / f"{target}.bvh")
    return adapt_walk(x, WalkRequest(walk_gait(target_ref).speed), ref, model=model,
                      skeleton=target_ref.skeleton), target_ref


# the pairs of the clip folder's BVH (offline: the shipped ones, so subject 08 has none)
PAIRS = [(s, t) for first in ("07_01", "08_01") for s in performer_recordings(first)
         for t in performer_recordings(first) if s != t and {f"{s}.bvh", f"{t}.bvh"} <= set(clip_files())]


@pytest.mark.data
@pytest.mark.slow
@pytest.mark.parametrize(("source", "target"), PAIRS)
def test_directed_walks_can_be_walked(cmu_dir, source, target):
    adapted, target_ref = _adapted(str(cmu_dir), source, target)
    checks = directed_walk_checks(adapted, target_ref, cycles=3)
    walk = directed_walk(adapted, cycles=3)
    clean = checks["cleaned"]
    assert clean["swings"] == 5 and math.isclose(walk.speed, adapted.speed, rel_tol=1e-12)
    assert clean["stance_slide_cm_s"] < 1e-6 and clean["root_backward_cm"] == 0.0
    assert clean["lowest_foot_cm"] >= -1e-6
    assert clean["peak_turn_deg"] < SMOOTH_PEAK_TURN_DEG
    assert clean["backward_cm"] <= 1e-9 and clean["loops"] == 0
    # cleaning moves only the swing's control points, so the walk stays near the adapted one
    assert clean["objective"] <= 1.1 * checks["as fitted"]["objective"]


def _bvh_walk(cmu_dir):
    adapted, _ = _adapted(str(cmu_dir), "07_01", "07_12")
    return directed_walk(adapted, cycles=3)


@pytest.mark.data
def test_bvh_of_many_steps_read_by_bvhio(cmu_dir, tmp_path):
    walk = _bvh_walk(cmu_dir)
    path = save_bvh(walk, tmp_path / "walk.bvh")
    root = bvhio.readAsHierarchy(str(path))
    joints = {joint.Name: joint for joint, _, _ in root.layout()}
    assert set(LOA1_JOINTS) <= set(joints)
    assert len(root.Keyframes) == walk.n_frames
    order = [joints[name] for name in LOA1_JOINTS]
    error = 0.0
    for frame in range(walk.n_frames):
        root.loadPose(frame, recursive=True)
        read = np.array([list(joint.PositionWorld) for joint in order])
        error = max(error, float(np.abs(read - walk.positions[frame]).max()))
    assert error < BVH_TOLERANCE


@pytest.mark.data
@pytest.mark.slow
@pytest.mark.skipif(shutil.which("blender") is None, reason="Blender is not installed")
def test_blender_imports_the_bvh_of_many_steps(cmu_dir, tmp_path):
    walk = _bvh_walk(cmu_dir)
    path = save_bvh(walk, tmp_path / "walk.bvh")
    frames = [0, walk.cycle_frames - 1, walk.cycle_frames, walk.n_frames - 1]
    out, script = tmp_path / "blender.json", tmp_path / "import_bvh.py"
    script.write_text(BLENDER_SCRIPT)
    run = subprocess.run([shutil.which("blender"), "--background", "--factory-startup",
                          "--python-exit-code", "1", "--python",
                          str(script), "--", str(path), str(out), *map(str, frames)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0 and out.is_file(), run.stdout[-2000:] + run.stderr[-2000:]
    seen = json.loads(out.read_text())
    assert seen["bones"] == list(LOA1_JOINTS)
    assert seen["frame_end"] - seen["frame_start"] == walk.n_frames
    assert math.isclose(seen["fps"], walk.frame_rate)
    for frame in frames:
        heads = np.array([seen["heads"][str(frame)][name] for name in LOA1_JOINTS])
        x, minus_z, y = heads.T                    # Blender is Z up: BVH (x, y, z) is (x, -z, y)
        assert np.abs(np.stack([x, y, -minus_z], axis=1) - walk.positions[frame]).max() < BVH_TOLERANCE


def test_many_step_walk_is_a_walk_cycle_for_the_exporter():
    walk = walk_many_steps(default_attributes(), PHASES, cycles=2)
    assert isinstance(walk, ManyStepWalk)
    text = save_bvh(walk)
    assert f"Frames: {walk.n_frames}" in text
