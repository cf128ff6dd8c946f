"""Solutions to the exercises of notebook 03_annealing.

Run from anywhere once walkfit is installed: ``python notebooks/solutions/03_annealing.py`` (about
half a minute). Uses the CMU clip 07_01 when at hand ($WALKFIT_MOCAP_DIR, ../shared/mocap/cmu, or
the sample clips of ``walkfit samples``), else a synthetic reference.
"""

import numpy as np
import pandas as pd

from walkfit.experiments import convergence_point
from walkfit.fitting import ALL_ATTRIBUTES, SCHEDULES, WalkObjective, anneal, anneal_chains, calibrate_c
from walkfit.mocap import default_clip_folders, load_reference, sample_folder, synthetic_reference
from walkfit.walk import NEIGHBOUR_STEPS, VECTOR_NAMES

CLIP_DIR = sample_folder(*default_clip_folders())
if CLIP_DIR is not None:
    reference = load_reference(CLIP_DIR / "07_01.bvh")
else:
    reference = synthetic_reference(seed=7, noise=0.005, name="synthetic (no CMU clips found)")
f = WalkObjective(reference)
x0 = f.default_vector()
T0 = 400.0
C = calibrate_c(f, x0, t0=T0)

print("1. SA on the synthetic reference with a known answer")
synthetic = synthetic_reference(seed=0)
fs = WalkObjective(synthetic)
cs = calibrate_c(fs, fs.default_vector(), t0=T0)
fit = anneal(fs, fs.default_vector(), schedule="power", t0=T0, c=cs, iterations=1000, seed=0)
off = (fit.x - synthetic.hidden_vector) / NEIGHBOUR_STEPS
rms = fs.rms_cm(fit.x)["all"]
print(f"   f: {fit.fun0:.4f} -> {fit.fun:.5f} m^2 (0 is the answer); RMS error {rms:.2f} cm")
print("   furthest from the hidden vector, in neighbour steps:")
print(pd.Series(off, index=VECTOR_NAMES).abs().sort_values(ascending=False).head(4).round(2).to_string())
print("   Attributes that barely change the sampled joint positions (control points, the ease) are the")
print("   hardest to pin down: the objective is flat along them.")

print("2. Neighbour ranges halved and doubled (3 chains each, power, 1000 iterations)")
for factor in (0.5, 1.0, 2.0):
    runs = anneal_chains(f, x0, seeds=[1, 2, 3], schedule="power", t0=T0, c=C, iterations=1000,
                         steps=NEIGHBOUR_STEPS * factor)
    best = [r.fun for r in runs]
    print(f"   steps x {factor}: best {np.mean(best):.4f} +- {np.std(best, ddof=1):.4f}")
print("   Small steps refine well but travel slowly; large steps travel far but rarely land on a better")
print("   point once the search is close. Table 1's ranges sit in between.")

print("3. Target acceptance of the median uphill move at T0")
for target in (0.1, 0.5, 0.9):
    c = calibrate_c(f, x0, t0=T0, target_acceptance=target)
    r = anneal(f, x0, schedule="power", t0=T0, c=c, iterations=1000, local_search=False, seed=5)
    tr = r.trace
    uphill = int(((tr["delta"] > 0) & tr["accepted"]).sum())
    wobble = tr["current"].iloc[100:500].std()
    print(f"   target {target}: C = {c:9.4g}, uphill moves accepted {uphill:4d}, "
          f"std of the curve over iterations 100-500 {wobble:.4f}, best {r.fun:.4f}")
print("   The highest target acceptance (smallest C) oscillates most.")

print("4. Legs and head only (wrists and elbows weight 0)")
legs = WalkObjective(reference, weights={"wrists": 0.0, "elbows": 0.0})
cl = calibrate_c(legs, x0, t0=T0)
r_all = anneal(f, x0, t0=T0, c=C, iterations=1000, seed=2)
r_legs = anneal(legs, x0, t0=T0, c=cl, iterations=1000, seed=2)
i = VECTOR_NAMES.index("arm_angle")
print(f"   arm angle: default {x0[i]:.1f} deg, full objective {r_all.x[i]:.1f} deg, "
      f"legs only {r_legs.x[i]:.1f} deg")
print("   With the arm joints weighted 0 nothing measures the arms: the arm angle wanders freely (only")
print("   the head term is left above the hips, and the arm swing does not move the head).")

print("5. Convergence with other tolerances (the 12 chains of section 7)")
rows = []
for name in SCHEDULES:
    for r in anneal_chains(f, x0, seeds=[10, 11, 12], schedule=name, t0=T0, c=C, iterations=1000):
        curve = r.trace["current"]
        row = {"schedule": name}
        for label, kw in [("rtol 0.001", {"rtol": 0.001}), ("rtol 0.002", {"rtol": 0.002}),
                          ("rtol 0.005", {"rtol": 0.005}), ("tol 0.02", {"tol": 0.02})]:
            row[label] = convergence_point(curve, window=200, truncate=True, **kw)[0]
        rows.append(row)
table = pd.DataFrame(rows).groupby("schedule").mean()
print(table.round(0).to_string())
shift = (table["rtol 0.002"] - table["tol 0.02"]).round(0)
print("   iterations saved by the paper's absolute 0.02 instead of the default:", shift.to_dict())
print("   fastest schedule under each tolerance:", table.idxmin().to_dict())
print("   An absolute 0.02 m^2 is a few per cent of our converged values (the paper's 0.02 was 0.1-0.2 %")
print("   of its values), so every curve counts as settled hundreds of iterations earlier. The looser")
print("   the tolerance, the more the iterations to converge measure the tolerance rather than the search.")

print("6. The two SA neighbour definitions (5 chains each, same seeds, power, 1000 iterations)")
seeds = [21, 22, 23, 24, 25]
by_neighbour = {}
for neighbour in ("mixed", "one-attribute"):
    c_n = calibrate_c(f, x0, t0=T0, neighbour=neighbour)
    by_neighbour[neighbour] = anneal_chains(f, x0, seeds=seeds, schedule="power", t0=T0, c=c_n,
                                            iterations=1000, neighbour=neighbour)
    best = np.array([r.fun for r in by_neighbour[neighbour]])
    print(f"   {neighbour:>13}: C = {c_n:.4g}, best {best.mean():.4f} +- {best.std(ddof=1):.4f} "
          f"(min {best.min():.4f}, max {best.max():.4f})")
wins = sum(m.fun < o.fun for m, o in zip(by_neighbour["mixed"], by_neighbour["one-attribute"]))
print(f"   'mixed' ends lower in {wins} of the {len(seeds)} seed pairs")
rows = []
for r in by_neighbour["mixed"]:
    sa = r.trace[r.trace["phase"] == "sa"]
    late = np.arange(len(sa)) >= len(sa) // 2
    every = (sa["dimension"] == ALL_ATTRIBUTES).to_numpy()
    accepted, delta = sa["accepted"].to_numpy(), sa["delta"].to_numpy()
    for half, mask in (("first half", ~late), ("second half", late)):
        for kind, sel in (("all attributes", every), ("one attribute", ~every)):
            part = mask & sel
            rows.append({"half": half, "kind": kind, "proposed": int(part.sum()),
                         "accepted": int((part & accepted).sum()),
                         "descent": float(-delta[part & accepted & (delta < 0)].sum())})
acc = pd.DataFrame(rows).groupby(["half", "kind"]).sum()
acc["acceptance"] = acc["accepted"] / acc["proposed"]
acc["descent per accepted move"] = acc["descent"] / acc["accepted"].clip(lower=1)
print(acc.round(4).to_string())
late_rates = acc.loc["second half", "acceptance"]
print(f"   In the second half {late_rates['all attributes']:.1%} of the all-attribute moves and "
      f"{late_rates['one attribute']:.1%} of the one-attribute moves are accepted.")
print("   A move in a random direction of all 14 attributes is usually uphill near a good walk, so")
print("   all-attribute moves are accepted less often than one-attribute ones. Acceptance is not what")
print("   counts, though: compare the descent per accepted move (the objective gained by the accepted")
print("   downhill moves) and where the chains end. An accepted all-attribute move can go down a valley")
print("   along which several attributes must change together, which one-attribute moves can only")
print("   zig-zag along.")
