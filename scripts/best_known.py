"""The best-known objective of every walking clip, by the strongest method, confirmed by the others.

For each walking clip of the clip folder (every BVH and AMC trial but the stylised 131_* ones,
:func:`walkfit.experiments.walking_clips`): the least-squares fit
(:func:`walkfit.fitting.fit_least_squares`, the strongest method of the race in
``docs/RESULTS.md``) from ``--starts`` starts (the default attributes, then random reachable vectors
within 4 neighbour ranges of them: :func:`walkfit.fitting.fit_least_squares_multistart`), each with
``--evaluations`` evaluations (restarts included).
The best reachable vector of all is written to ``data/best_known.json`` with the command, date,
commit and settings. With ``--race DIR`` (a folder written by ``walkfit race``), every method of
the race is compared with it: its best run, and how far its median run at the largest budget
lies above the best known ("confirmations").

Usage::

    python scripts/best_known.py [--clips 07_01 ...] [--starts 10] [--evaluations 30000]
        [--seed 2026] [--cmu-dir DIR] [--race data/race] [--out data/best_known.json]
"""
from __future__ import annotations

import argparse
import datetime as dt
import json
import sys
import time
from pathlib import Path

import pandas as pd

from walkfit.experiments import git_commit, walking_clips
from walkfit.fitting import DEFAULT_START_SPREAD, WalkObjective, fit_least_squares_multistart
from walkfit.mocap import SHARED_CLIP_FOLDER, load_clip, locate_clip
from walkfit.walk import VECTOR_NAMES

REPO = Path(__file__).resolve().parents[1]


def search(clip: str, cmu_dir: Path, starts: int, evaluations: int, seed: int) -> dict:
    """The least-squares fits of one clip from ``starts`` starts; the best and every start's."""
    location = locate_clip(clip, folders=[cmu_dir])
    if location.path is None:
        raise SystemExit(f"best_known.py: clip {clip!r} is not a file in {cmu_dir}")
    ref = load_clip(location)
    f = WalkObjective(ref)
    x_default = f.default_vector()
    t = time.perf_counter()
    fit = fit_least_squares_multistart(f, x_default, starts=starts, seed=seed, max_nfev=evaluations)
    wall = time.perf_counter() - t
    assert f.reach_excess(fit.x) == 0.0
    return {
        "file": Path(location.path).name, "frames": int(ref.n_frames),
        "phase_frames": list(ref.phase_frames),
        "default_objective": float(f(x_default)),
        "best_objective": float(fit.fun),
        "best_vector": dict(zip(VECTOR_NAMES, map(float, fit.x))),
        "best_rms_cm": {k: float(v) for k, v in f.rms_cm(fit.x).items()},
        "best_start": fit.best_start,
        "start_objectives": [float(r.fun) for r in fit.runs],
        "start_seeds": list(fit.seeds),
        "seconds": wall,
    }


def confirmations(race_dir: Path, best: dict) -> dict:
    """Per clip and race method: its best run and its median run at its largest budget, relative."""
    runs = pd.read_csv(race_dir / "runs.csv")
    runs = runs[runs["reachable"]]
    out = {}
    for (clip, method), group in runs.groupby(["clip", "method"], sort=False):
        if clip not in best:
            continue
        largest = group[group["budget"] == group["budget"].max()]
        value = best[clip]
        out.setdefault(clip, {})[method] = {
            "best": float(group["fun"].min()),
            "best_above_best_known": float(group["fun"].min() / value - 1),
            "largest_budget": int(largest["budget"].iloc[0]),
            "median_above_best_known": float(largest["fun"].median() / value - 1)}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--clips", nargs="+", help="default: every walking clip of --cmu-dir")
    ap.add_argument("--starts", type=int, default=10)
    ap.add_argument("--evaluations", type=int, default=30_000)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--cmu-dir", type=Path, default=SHARED_CLIP_FOLDER)
    ap.add_argument("--race", type=Path, help="a folder written by 'walkfit race' to compare with")
    ap.add_argument("--out", type=Path, default=REPO / "data" / "best_known.json")
    args = ap.parse_args(argv)
    clips = args.clips or walking_clips(args.cmu_dir)
    out = {
        "command": "python scripts/best_known.py " + " ".join(argv if argv is not None
                                                               else sys.argv[1:]),
        "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "git_commit": git_commit(),
        "settings": {"method": "fit_least_squares", "starts": args.starts,
                     "evaluations_per_start": args.evaluations, "reach": "continuous",
                     "sampling_period": 12, "weights": "default",
                     "start_spread_neighbour_ranges": DEFAULT_START_SPREAD, "seed": args.seed,
                     "start_seeds": "drawn from seed after the random starts "
                                    "(fit_least_squares_multistart; each clip's start_seeds)"},
        "clips": {},
    }
    for clip in clips:
        res = search(clip, args.cmu_dir, args.starts, args.evaluations, args.seed)
        out["clips"][clip] = res
        print(f"{clip}: default {res['default_objective']:.6g}  best {res['best_objective']:.6g}"
              f"  ankle RMS {res['best_rms_cm']['ankles']:.2f} cm  starts within 0.1 %: "
              f"{sum(v <= 1.001 * res['best_objective'] for v in res['start_objectives'])}"
              f"/{args.starts}  ({res['seconds']:.1f} s)", flush=True)
    if args.race:
        best = {clip: entry["best_objective"] for clip, entry in out["clips"].items()}
        out["confirmations"] = confirmations(args.race, best)
        out["settings"]["confirmed_by"] = str(args.race)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=2) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
