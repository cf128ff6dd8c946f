"""What the fit compares against: the recorded joint positions, or the LOA1 skeleton posed by IK.

The objective (``walkfit.fitting.WalkObjective``) compares the procedural walk with
``ReferenceWalk.positions``: the recorded joints' positions copied onto the LOA1 joint names
(``walkfit.mocap.loa1_positions``). The paper's Fig. 6-7 pipeline instead fits against the LOA1
skeleton posed by inverse kinematics to follow the recording (``walkfit.mocap.retarget_to_loa1``).
For every walking clip this script measures both targets side by side:

* how far the IK-posed skeleton lies from the recorded positions at the objective's joints (the
  largest distance over the cycle, per joint group, in mm);
* the best objective found against each target by the same search (the least-squares fit,
  ``walkfit.fitting.fit_least_squares`` with restarts, from ``--starts`` starts: the default
  attributes and random vectors within 4 neighbour ranges of them), and each best vector scored
  against the other target.

Usage::

    python scripts/fit_targets.py [--clips 07_01 ...] [--starts 8] [--evaluations 10000] [--markdown]
"""
from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from walkfit.experiments import markdown_table
from walkfit.fitting import (
    GROUP_JOINTS,
    GROUPS,
    WalkObjective,
    fit_least_squares,
)
from walkfit.mocap import (
    WALKING_TRIALS,
    random_hidden_vector,
    resolve_clip,
    retarget_to_loa1,
)

REPO = Path(__file__).resolve().parents[1]


def best_fit(objective: WalkObjective, starts: int, evaluations: int, seed: int) -> np.ndarray:
    """The best reachable vector of least-squares fits from ``starts`` starts."""
    ref = objective.reference
    rng = np.random.default_rng(seed)
    x0 = [objective.default_vector()] + [
        random_hidden_vector(ref.skeleton, ref.phase_frames, spread=4.0, seed=rng) for _ in range(starts - 1)]
    runs = [fit_least_squares(objective, x, max_nfev=evaluations, seed=seed * 1000 + k)
            for k, x in enumerate(x0)]
    return min(runs, key=lambda r: r.fun).x


def compare(clip: str, starts: int, evaluations: int, seed: int) -> dict:
    copied = resolve_clip(clip)
    posed = replace(copied, positions=retarget_to_loa1(copied.motion).positions)
    distance = np.linalg.norm(posed.positions - copied.positions, axis=-1)       # (F, 21)
    row = {"clip": clip}
    for group in GROUPS:
        joints = copied.skeleton.indices(GROUP_JOINTS[group])
        row[f"{group}: max IK distance (mm)"] = 1000.0 * float(distance[:, joints].max())
    f_copied, f_posed = WalkObjective(copied), WalkObjective(posed)
    x_copied = best_fit(f_copied, starts, evaluations, seed)
    x_posed = best_fit(f_posed, starts, evaluations, seed)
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
