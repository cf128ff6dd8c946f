"""How much simulated annealing improves after hill climbing, per clip and setting of C (docs/FITTING.md).

For every walking clip of a folder (default ``../shared/mocap/cmu``) and each candidate setting
of C, the four cooling schedules run from the default attributes with seeds 0..N-1
(:func:`walkfit.fitting.anneal_schedules`: local search first, T0 = 400, 1000 iterations, the
'mixed' neighbour). Printed per clip: the median over schedules and seeds of the annealing gain,
``1 - best after annealing / best after hill climbing`` (in %), and in brackets the share of runs
whose annealing improved at all. The settings:

* ``paper``: the paper's literal C = 2000;
* ``calibrated p``: :func:`walkfit.fitting.calibrate_c` at the default attributes, so that the
  median uphill neighbour is accepted with probability ``p`` at T0 (the Fit page's calibration).

Usage::

    python scripts/annealing_defaults.py [--cmu-dir ../shared/mocap/cmu] [--seeds 4]
        [--targets 0.5 0.2 0.05] [--markdown]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from walkfit.experiments import markdown_table
from walkfit.fitting import DEFAULT_C, DEFAULT_T0, WalkObjective, anneal_schedules, calibrate_c
from walkfit.mocap import SHARED_CLIP_FOLDER, resolve_clips

REPO = Path(__file__).resolve().parents[1]


def annealing_gain(result) -> float:
    """``1 - best after annealing / best after the hill climb`` of one run (0 when it climbed only)."""
    if result.n_local == 0:
        climbed = result.fun0
    else:
        climbed = float(result.trace["best"].iloc[result.n_local - 1])
    return 1.0 - result.fun / climbed


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cmu-dir", type=Path, default=SHARED_CLIP_FOLDER)
    parser.add_argument("--seeds", type=int, default=4, help="seeds 0..N-1 (default 4)")
    parser.add_argument("--targets", type=float, nargs="+", default=[0.5, 0.2, 0.05],
                        help="acceptance probabilities to calibrate C for (default 0.5 0.2 0.05)")
    parser.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = parser.parse_args(argv)
    if args.seeds < 1:
        parser.error("--seeds must be >= 1")
    if not args.cmu_dir.is_dir():
        parser.error(f"{args.cmu_dir} is not a folder (give --cmu-dir)")
    settings = [("paper (C = 2000)", None)] + [(f"calibrated p = {p:g}", p) for p in args.targets]
    rows = {name: {"setting": name} for name, _ in settings}
    for ref in resolve_clips([args.cmu_dir]):
        objective = WalkObjective(ref)
        x0 = objective.default_vector()
        for name, target in settings:
            c = DEFAULT_C if target is None else calibrate_c(objective, x0, t0=DEFAULT_T0,
                                                             target_acceptance=target)
            gains = np.array([annealing_gain(run) for seed in range(args.seeds)
                              for run in anneal_schedules(objective, x0, seed=seed, c=c).values()])
            rows[name][ref.name] = (f"{100 * np.median(gains):.2f} % ({np.mean(gains > 0):.0%})"
                                    + ("" if target is None else f", C = {c:.3g}"))
        print(f"{ref.name} done", file=sys.stderr)
    table = pd.DataFrame(list(rows.values()))
    print(markdown_table(table) if args.markdown else table.to_string(index=False))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
