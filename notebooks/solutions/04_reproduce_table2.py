"""Solutions to the exercises of notebook 04_reproduce_table2.

Run from anywhere once walkfit is installed: ``python notebooks/solutions/04_reproduce_table2.py``
(two to three minutes on two cores). Uses the four CMU styles when at hand ($WALKFIT_MOCAP_DIR,
../shared/mocap/cmu, or the sample clips of ``walkfit samples``), else four synthetic targets.
"""

import pandas as pd

from walkfit.experiments import compare_peers, run_table2, summarise_peers
from walkfit.mocap import STYLE_OF_TRIAL, default_clip_folders, sample_folder

pd.set_option("display.width", 160)
CLIP_DIR = sample_folder(*default_clip_folders())
clips = list(STYLE_OF_TRIAL) if CLIP_DIR is not None else [f"synthetic:{k}" for k in range(1, 5)]
COMMON = dict(runs=3, iterations=1000, t0=400.0, jobs=2, clip_dir=CLIP_DIR)
SHOW = ["clip", "local_search", "schedule", "iters_mean", "iters_std", "value_mean", "value_std"]


def fastest(table):
    """The fastest schedule of each (clip, local search) pair."""
    best = table.loc[table.groupby(["clip", "local_search"])["iters_mean"].idxmin()]
    return best.set_index(["clip", "local_search"])["schedule"]


print("1. Another master seed")
seed0 = run_table2(clips, c="auto", seed=0, **COMMON).table
seed1 = run_table2(clips, c="auto", seed=1, **COMMON).table
both = pd.DataFrame({"seed 0": fastest(seed0), "seed 1": fastest(seed1)})
print(both.to_string())
print(f"   power fastest: seed 0 in {(both['seed 0'] == 'power').mean():.0%}, seed 1 in "
      f"{(both['seed 1'] == 'power').mean():.0%} of the pairs")
by_schedule = pd.DataFrame({"seed 0": seed0.groupby("schedule")["iters_mean"].mean(),
                            "seed 1": seed1.groupby("schedule")["iters_mean"].mean()}).round(0)
print("   mean iterations to converge by schedule:\n", by_schedule.to_string())
print("   What survives a new seed is the ordering by schedule; single cells with 3 runs move a lot.")

print("2. The paper's C = 2000 on one style")
paper_c = run_table2(clips[:1], c=2000.0, **COMMON).table
print(paper_c[SHOW].round(3).to_string(index=False))
print("   In m^2 a typical uphill move is ~0.01, so exp(-2000 * 0.01 / T) is close to 1 for most of the")
print("   run: SA is a random walk until T is small, and the curve settles only near the end, whatever")
print("   the schedule (compare seed 0's cells for the same clip above).")
print(seed0[seed0["clip"] == clips[0]][SHOW].round(3).to_string(index=False))

print("3. The optimisers on 1000 evaluations, 3 seeds, one clip")
peers = summarise_peers(compare_peers(clips[:1], budget=1000, seeds=3, jobs=2, clip_dir=CLIP_DIR))
peer_columns = ["clip", "optimiser", "fun_median", "fun_best", "fun_mean", "nfev_max"]
print(peers[peer_columns].round(4).to_string(index=False))
print("   ranking by median:", " < ".join(peers.sort_values("fun_median")["optimiser"]))

print("4. With the tanh schedule (one clip)")
tanh = run_table2(clips[:1], c="auto", schedules=("cos", "power", "linear", "tanh"), **COMMON).table
print(tanh[SHOW].round(3).to_string(index=False))
print("   mean iterations to converge:", tanh.groupby("schedule")["iters_mean"].mean().round(0).to_dict())
print("   tanh is flat near T0 at the start, falls fastest mid-run and is flat near 0 at the end: it spends")
print("   longer cold than cos and linear but far less than power (eq. 5 is below a tenth of T0 after the")
print("   first third of the run), so it converges between them.")

print("5. The paper's absolute tolerance 0.02 (one clip)")
absolute = run_table2(clips[:1], c="auto", tol=0.02, **COMMON).table
merged = absolute[SHOW[:4]].merge(seed0[SHOW[:4]], on=["clip", "local_search", "schedule"],
                                  suffixes=(" tol 0.02", " rtol 0.002"))
print(merged.round(1).to_string(index=False))
print("   0.02 m^2 is a few per cent of our converged values (the paper's 0.02 was 0.1-0.2 % of its),")
print("   a much looser band, so every curve counts as settled earlier.")
