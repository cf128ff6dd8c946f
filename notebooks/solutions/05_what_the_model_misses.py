"""Solutions to the exercises of notebook 05_what_the_model_misses.

Run from anywhere once walkfit is installed: ``python notebooks/solutions/05_what_the_model_misses.py``
(about a minute). Uses the CMU clips 07_01, 07_05, 07_12 and 08_07 when at hand ($WALKFIT_MOCAP_DIR,
../shared/mocap/cmu, or the sample clips of ``walkfit samples``); without them exercises 1, 2, 4
and 5 are skipped and exercise 3 (a synthetic walk) still runs.
"""

import numpy as np
import pandas as pd

from walkfit.fitting import (
    WalkObjective,
    diagnose,
    first_order_drops,
    fit_least_squares,
    rank_extensions,
    refit,
)
from walkfit.mocap import ReferenceWalk, default_clip_folders, sample_folder, synthetic_reference
from walkfit.walk import Extensions, ModelSpec, generate_positions

CLIP_DIR = sample_folder(*default_clip_folders())
pd.set_option("display.width", 120)


def paper_fit(reference, evaluations=5000, seed=0):
    """The paper model's best vector: the least-squares fit from the default attributes, with restarts."""
    f = WalkObjective(reference)
    best = fit_least_squares(f, f.default_vector(), max_nfev=evaluations, seed=seed)
    return best.x, best.fun


def sagittal_angle(v):
    """Degrees of vectors (F, 3) from the downward vertical in the sagittal plane, forward +."""
    return np.degrees(np.arctan2(v[:, 2], -v[:, 1]))


if CLIP_DIR is not None:
    from walkfit.mocap import load_reference

    print("1. The brisk walk (07_12)")
    brisk = load_reference(CLIP_DIR / "07_12.bvh")
    x_brisk, f_brisk = paper_fit(brisk)
    table = diagnose(brisk, x_brisk).group_table().drop("all")
    print(table.round(1))
    print(f"   largest varying part: {table['varying'].idxmax()} ({table['varying'].max():.1f} cm); "
          f"largest constant offset: {table['constant'].idxmax()} ({table['constant'].max():.1f} cm)")
    drops = first_order_drops(brisk, x_brisk)
    print(f"   first-order ranking: {', '.join(drops.index)} "
          f"(first: {100 * drops.iloc[0] / f_brisk:.0f} % of f)")

    print("\n2. Style 4's lean (08_07)")
    stride = load_reference(CLIP_DIR / "08_07.bvh")
    x_stride, f_stride = paper_fit(stride)
    model, x_lean, f_lean = refit(stride, x_stride, target="torso_lean")
    before = diagnose(stride, x_stride).joint_table().loc["head_top", "mean forward"]
    after = diagnose(stride, model.full_vector(x_lean)).joint_table().loc["head_top", "mean forward"]
    lean = dict(zip(model.names[14:], x_lean[14:]))
    print(f"   head's constant forward offset {before:.1f} cm -> {after:.1f} cm; the fit leans "
          f"{lean['torso_lean_forward']:.1f} deg forward ({lean['torso_lean_left']:.1f} deg to the left); "
          f"f {f_stride:.3f} -> {f_lean:.3f} m^2 ({100 * f_lean / f_stride:.0f} % left)")

print("\n3. A known answer: a walk with an arm lag of 0.15 step")
base = synthetic_reference(seed=3)
walked, _ = generate_positions(np.concatenate([base.hidden_vector, Extensions(arm_lag=0.15).to_vector()]),
                               base.phase_frames, base.skeleton)
lagging = ReferenceWalk(name="lagging arms", positions=walked, skeleton=base.skeleton,
                        phase_frames=base.phase_frames, frame_rate=base.frame_rate, source="synthetic",
                        key_frames=base.key_frames)
x_lag, f_lag = paper_fit(lagging)
ranking = rank_extensions(lagging, x_lag, refit_each=True)
print(ranking.round(5))
model, x_found, f_found = refit(lagging, x_lag, target="arm_lag")
print(f"   ranked first: {ranking.index[0]}; the refit finds arm_lag = {x_found[14]:.3f} "
      f"(f {f_lag:.2e} -> {f_found:.2e} m^2)")

if CLIP_DIR is not None:
    print("\n4. Left and right arms of the slow walk (07_05)")
    slow = load_reference(CLIP_DIR / "07_05.bvh")
    P, sk = slow.positions, slow.skeleton
    ranges = {side: np.ptp(sagittal_angle(P[:, sk.index(f"{side}_elbow")]
                                          - P[:, sk.index(f"{side}_shoulder")])) for side in "lr"}
    x_slow, _ = paper_fit(slow)
    model, x_asym, _ = refit(slow, x_slow, target="arm_asymmetry")
    fitted = dict(zip(model.names, x_asym))
    print(f"   the recorded upper arms swing through {ranges['l']:.0f} deg (left) and {ranges['r']:.0f} deg "
          f"(right): {ranges['l'] - ranges['r']:.0f} deg apart; the fit: arm angle {fitted['arm_angle']:.0f} "
          f"deg, difference {fitted['arm_swing_difference']:.0f} deg")

    print("\n5. What is left on 07_01 with every extension")
    walk = load_reference(CLIP_DIR / "07_01.bvh")
    x_walk, _ = paper_fit(walk)
    every = ModelSpec("all")
    _, x_every, _ = refit(walk, x_walk, target=every)
    left = diagnose(walk, every.full_vector(x_every)).group_table().drop("all")
    print(left.round(1))
    worst = left["rms"].idxmax()
    kind = "constant" if left.loc[worst, "constant"] > left.loc[worst, "varying"] else "varying"
    print(f"   largest: {worst} ({left.loc[worst, 'rms']:.1f} cm, mostly {kind}). The feet's error is the "
          "toe base's: the model lands the foot flat, so a heel strike (the foot landing toe up, "
          "rolling down about the heel) is the next candidate; the stance knee flexion paid next in "
          "the forward selection.")
