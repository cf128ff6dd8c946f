"""Solutions to the exercises of notebook 06_direct_the_walk.

Run from anywhere once walkfit is installed: ``python notebooks/solutions/06_direct_the_walk.py``
(about half a minute). Uses subject 07's CMU clips 07_01, 07_05 and 07_12 when at hand
($WALKFIT_MOCAP_DIR, ../shared/mocap/cmu, or the sample clips of ``walkfit samples``), and 08_01 and
08_04 for exercise 3 when there; without the clips it says so and stops.
"""
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

from walkfit.directing import WalkRequest, adapt_walk, directed_walk, fit_gait_rule, walk_gait
from walkfit.experiments import CANDIDATES, compare_pair, fit_walk
from walkfit.mocap import default_clip_folders, load_motion, load_reference, sample_folder, save_bvh
from walkfit.walk import ModelSpec, generate_positions

CLIP_DIR = sample_folder(*default_clip_folders())
EXTENDED = ModelSpec("all")
pd.set_option("display.width", 120)

if CLIP_DIR is None:
    raise SystemExit("the exercises need subject 07's CMU clips: run `walkfit samples` first")
walks = {name: load_reference(CLIP_DIR / f"{name}.bvh") for name in ("07_01", "07_05", "07_12")}
normal, slow = walks["07_01"], walks["07_05"]

print("1. The slow walk (07_01 -> 07_05, speed and step)")
pair = compare_pair(normal, slow, EXTENDED, request="speed+step")
table = pair.table
print(table.round(3))
closer = table.loc["adapted", "objective"] < table.loc[CANDIDATES[3], "objective"]
gap = (table.loc["adapted"] - table.loc[CANDIDATES[4]]).drop(["objective", "all"])
print(f"   adapted below the fit carried unchanged: {closer}; furthest from the floor: "
      f"{gap.idxmax()} ({gap.max():.1f} cm more)")

print("\n2. Speed alone")
alone = compare_pair(normal, slow, EXTENDED, request="speed")
real = walk_gait(slow).cadence
print(f"   rule's cadence {alone.adapted.cadence:.1f} against {real:.1f} steps/min "
      f"({100 * (alone.adapted.cadence / real - 1):+.0f} %); objective "
      f"{alone.table.loc['adapted', 'objective']:.3f} against {table.loc['adapted', 'objective']:.3f} "
      f"with the step given")
g_normal, g_slow = walk_gait(normal), walk_gait(slow)
print(f"   07_05 is slower ({g_slow.speed:.2f} against {g_normal.speed:.2f} m/s) with a longer step "
      f"({g_slow.step_length:.3f} against {g_normal.step_length:.3f} m): no power law with a "
      f"positive exponent passes through both")

print("\n3. The rule's exponent")
gaits = [walk_gait(w) for w in walks.values()]
rules = {"subject 07": fit_gait_rule(gaits)}
if all((CLIP_DIR / f"{c}.bvh").is_file() for c in ("08_01", "08_04")):
    gaits_08 = [walk_gait(load_reference(CLIP_DIR / f"{c}.bvh")) for c in ("08_01", "08_04")]
    rules["subjects 07 and 08"] = fit_gait_rule(gaits + gaits_08)
for label, rule in rules.items():
    step = rule.step_length(g_normal, 1.8, g_normal.leg_length)
    print(f"   {label}: exponent {rule.stride_exponent:.3f}; 07_01's performer at 1.8 m/s: step "
          f"{step:.3f} m, {60 * 1.8 / step:.0f} steps/min")

print("\n4. Reach")
fit = fit_walk(normal, EXTENDED)
request = WalkRequest(g_normal.speed, step_length=1.3 * g_normal.step_length)
raw = adapt_walk(fit.x, request, normal, model=EXTENDED, repair_evaluations=0)
_, clamped = generate_positions(raw.full_vector, raw.phase_frames, raw.skeleton)
repaired = adapt_walk(fit.x, request, normal, model=EXTENDED)
print(f"   the rule's walk needs a clamp: {bool(clamped)}; repaired: {repaired.repaired}")
change = (repaired.moved["after"] - repaired.moved["rule"]).abs().sort_values(ascending=False)
print("   largest repair moves:", ", ".join(f"{k} {v:.3g}" for k, v in change.head(4).items()))

print("\n5. Export")
goal = walk_gait(walks["07_12"])
adapted = adapt_walk(fit.x, WalkRequest(goal.speed, step_length=goal.step_length), normal,
                     model=EXTENDED, skeleton=walks["07_12"].skeleton)
path = save_bvh(directed_walk(adapted, cycles=6), Path(tempfile.mkdtemp()) / "six.bvh")
motion = load_motion(path)
travel = motion.root_positions[-1, 2] - motion.root_positions[0, 2]
print(f"   {motion.n_frames} frames (6 x {adapted.phase_frames.cycle_frames}); the root travels "
      f"{travel:.2f} m, {travel / (6 * 2 - 1 / adapted.phase_frames.step_frames):.3f} m per step "
      f"(step length attribute {adapted.full_vector[0]:.3f} m)")
assert np.isfinite(travel)
