"""Solutions to the exercises of notebook 02_mocap_and_key_frames (they need the CMU clips).

Run from anywhere once walkfit is installed: ``python notebooks/solutions/02_mocap_and_key_frames.py``.
The clips: ``$WALKFIT_MOCAP_DIR``, ``../shared/mocap/cmu`` beside the repository, or the sample clips
that ``walkfit samples`` downloads.
"""
import sys

import numpy as np
import pandas as pd

from walkfit.mocap import (
    cut_cycle,
    default_clip_folders,
    detect_gait_events,
    loa1_positions,
    load_motion,
    normalise_heading,
    reference_from_motion,
    retarget_to_loa1,
    sample_folder,
    toe_tip_positions,
)

CLIP_DIR = sample_folder(*default_clip_folders())
if CLIP_DIR is None:
    sys.exit("these solutions need the CMU clips: set WALKFIT_MOCAP_DIR, put them in ../shared/mocap/cmu, "
             "or download the sample clips with `walkfit samples`")

print("1. Phase frames, durations and speeds of the four styles")
rows = []
for clip in ("07_01", "07_05", "07_12", "08_07"):
    ref = reference_from_motion(load_motion(CLIP_DIR / f"{clip}.bvh"), clip)
    travel = ref.positions[-1, 0, 2] - ref.positions[0, 0, 2]
    n1, n2, n3 = ref.phase_frames
    rows.append({"clip": clip, "n1": n1, "n2": n2, "n3": n3, "cycle (s)": ref.duration,
                 "speed (m/s)": travel / ((ref.n_frames - 1) / ref.frame_rate),
                 "double support": 2 * n2 / ref.n_frames})
table = pd.DataFrame(rows)
print(table.round(3).to_string(index=False))
print("   Slower walks have longer cycles in every phase, but phase 2 (double support) changes most:")
shares = table["double support"]
print(f"   its share of the cycle goes from {shares.min():.0%} to {shares.max():.0%}.")

print("2. 07_05 from BVH and from ASF/AMC")
if not (CLIP_DIR / "07_05.amc").is_file():
    print("   07_05.amc and 07.asf are not in", CLIP_DIR, "(the clips shipped with walkfit are BVH only;")
    print("   `walkfit samples` downloads the ASF/AMC files): skipped")
else:
    from_bvh = reference_from_motion(load_motion(CLIP_DIR / "07_05.bvh"), "07_05 bvh")
    from_amc = reference_from_motion(load_motion(CLIP_DIR / "07_05.amc"), "07_05 amc")
    print(f"   phase frames: BVH {tuple(from_bvh.phase_frames)}, AMC {tuple(from_amc.phase_frames)}")
    a = loa1_positions(normalise_heading(load_motion(CLIP_DIR / "07_05.bvh")))
    b = loa1_positions(normalise_heading(load_motion(CLIP_DIR / "07_05.amc")))
    gap = np.abs(a - b).max(axis=(0, 2)) * 1000              # per LOA1 joint, mm
    print(f"   largest LOA1 position difference, legs: {gap[:12].max():.3f} mm, "
          f"upper body: {gap[12:].max():.1f} mm")
    print("   The legs (which the key frames are read from) agree, so the phase frames agree. The upper body")
    print("   joints come from differently named joints in the two skeletons (BVH Neck/Head/LeftArm vs ASF")
    print("   lowerneck/head/lhumerus ends), so they need not be the same points.")

print("3. 07_01: first complete cycle vs the middle one")
motion = load_motion(CLIP_DIR / "07_01.bvh")
first = reference_from_motion(motion, "07_01", cycle=0)
middle = reference_from_motion(motion, "07_01")
print(f"   first {tuple(first.phase_frames)}, middle {tuple(middle.phase_frames)}")

print("4. Leg length L of subjects 07 and 08")
for clip in ("07_01", "08_07"):
    limbs = retarget_to_loa1(normalise_heading(load_motion(CLIP_DIR / f"{clip}.bvh"))).limbs
    print(f"   {clip}: L = {limbs.leg_length:.3f} m")
print("   L scales Table 1's box (step length and height in [0, 2L], control points in [-2L, 2L]) and")
print("   the default attributes, and it sets which step lengths the legs can reach.")

print("5. K3_left one frame earlier")
walk = normalise_heading(motion)
gait = cut_cycle(detect_gait_events(loa1_positions(walk), walk.frame_rate, toe_tip_positions(walk)))
moved = reference_from_motion(motion, "07_01", overrides={"K3_left": gait.key_frames["K3_left"] - 1})
print(f"   detected {tuple(middle.phase_frames)} -> with K3_left - 1: {tuple(moved.phase_frames)}")
print("   Only the left step changes (its n2 one frame shorter, its n3 one longer); the phase frames are")
print("   the means of both steps, rounded, so n2 and n3 move by half a frame and may or may not change.")
