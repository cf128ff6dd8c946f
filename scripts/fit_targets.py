"""What the fit compares against: the recorded joint positions, or the LOA1 skeleton posed by IK.

The objective (``walkfit.fitting.WalkObjective``) compares the procedural walk with
``ReferenceWalk.positions``: the recorded joints' positions copied onto the LOA1 joint names
(``walkfit.mocap.loa1_positions``). The paper's Fig. 6-7 pipeline instead fits against the LOA1
skeleton posed by inverse kinematics to follow the recording (``walkfit.mocap.retarget_to_loa1``).
For every walking clip this script measures both targets side by side:

* how far the IK-posed skeleton lies from the recorded positions at the objective's joints (the
  largest distance over the cycle, per joint group, in mm: ``walkfit.fitting.target_gap``);
* the best objective found against each target by the same search (the least-squares fit with
  restarts, from ``--starts`` starts: the default attributes and random vectors within 4
  neighbour ranges of them, ``walkfit.fitting.fit_least_squares_multistart``), and each best
  vector scored against the other target.

Usage::

    python scripts/fit_targets.py [--clips 07_01 ...] [--starts 8] [--evaluations 10000] [--markdown]
"""
from __future__ import annotations

import argparse
from dataclasses import replace

import pandas as pd

from walkfit.experiments import markdown_table
from walkfit.fitting import GROUPS, WalkObjective, fit_least_squares_multistart, target_gap
from walkfit.mocap import WALKING_TRIALS, resolve_clip, retarget_to_loa1


def compare(clip: str, starts: int, evaluations: int, seed: int) -> dict:
    copied = resolve_clip(clip)
    posed = replace(copied, positions=retarget_to_loa1(copied.motion).positions)
    gaps = target_gap(copied)
    row = {"clip": clip, **{f"{group}: max IK distance (mm)": gaps[group] for group in GROUPS}}
    f_copied, f_posed = WalkObjective(copied), WalkObjective(posed)
    x_copied, x_posed = (fit_least_squares_multistart(f, f.default_vector(), starts=starts, seed=seed,
                                                      max_nfev=evaluations).x
                         for f in (f_copied, f_posed))
    row.update({
        "best vs recorded (m²)": f_copied(x_copied), "best vs IK pose (m²)": f_posed(x_posed),
        "IK-pose best scored vs recorded (m²)": f_copied(x_posed),
        "recorded best scored vs IK pose (m²)": f_posed(x_copied),
    })
    return row


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clips", nargs="+", default=list(WALKING_TRIALS))
    parser.add_argument("--starts", type=int, default=8, help="least-squares starts per target (default 8)")
    parser.add_argument("--evaluations", type=int, default=10000,
                        help="evaluations per start, restarts included (default 10000)")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = parser.parse_args(argv)
    if args.starts < 1 or args.evaluations < 100:
        parser.error("--starts must be >= 1 and --evaluations >= 100")
    table = pd.DataFrame([compare(clip, args.starts, args.evaluations, args.seed) for clip in args.clips])
    print(markdown_table(table) if args.markdown else table.to_string(index=False))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
