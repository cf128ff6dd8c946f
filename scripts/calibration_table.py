"""What C = 2000 means in walkfit's units, and whether a calibrated C fits better (docs/FITTING.md).

For each target (the four CMU test clips, and noise-free synthetic targets) from the default
attributes:

* the calibration (:func:`walkfit.fitting.calibrate_c`, T0 = 400, target acceptance 0.5, the
  default 'mixed' neighbour): the median uphill move ``dE`` it measured (``T0 ln 2 / C``), the
  calibrated C, and the probability that the paper's C = 2000 accepts that move at T0
  (``exp(-2000 dE / T0)``);
* with ``--seeds N`` (default 15; 0 skips): N default fits (local search, power schedule,
  1000 iterations, seeds 0..N-1, batched chains) with C = 2000 and N with the calibrated C, and
  the median and worst best objective of each.

Usage::

    python scripts/calibration_table.py [--cmu-dir ../shared/mocap/cmu] [--seeds 15]
        [--synthetic 0 1 2] [--markdown]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from walkfit.experiments import markdown_table
from walkfit.fitting import DEFAULT_C, DEFAULT_T0, WalkObjective, anneal_chains, calibrate_c
from walkfit.mocap import SHARED_CLIP_FOLDER, STYLE_OF_TRIAL, load_reference, synthetic_reference


def targets(cmu_dir: Path, synthetic_seeds) -> list:
    """The CMU test clips found in ``cmu_dir`` and the synthetic targets of the given seeds."""
    refs = [load_reference(cmu_dir / f"{clip}.bvh") for clip in STYLE_OF_TRIAL
            if (cmu_dir / f"{clip}.bvh").is_file()]
    return refs + [synthetic_reference(seed=s, name=f"synthetic:{s}") for s in synthetic_seeds]


def row(reference, seeds: int) -> dict:
    f = WalkObjective(reference)
    x0 = f.default_vector()
    c = calibrate_c(f, x0, t0=DEFAULT_T0)
    median_uphill = DEFAULT_T0 * np.log(2.0) / c
    out = {"target": reference.name, "median uphill dE (m²)": median_uphill,
           "C for p = 0.5": c,
           f"p of that move at T0 with C = {DEFAULT_C:g}": np.exp(-DEFAULT_C * median_uphill
                                                                  / DEFAULT_T0)}
    if seeds:
        for label, value in ((f"C = {DEFAULT_C:g}", DEFAULT_C), ("calibrated C", c)):
            best = np.array([r.fun for r in anneal_chains(f, x0, seeds=range(seeds), c=value)])
            out[f"{label}: median best (m²)"] = float(np.median(best))
            out[f"{label}: worst best (m²)"] = float(best.max())
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cmu-dir", type=Path, default=SHARED_CLIP_FOLDER)
    parser.add_argument("--seeds", type=int, default=15,
                        help="fits per target and C (default 15; 0: the calibration only)")
    parser.add_argument("--synthetic", type=int, nargs="*", default=[0, 1, 2],
                        help="seeds of the synthetic targets (default 0 1 2)")
    parser.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = parser.parse_args(argv)
    if args.seeds < 0:
        parser.error(f"--seeds must be >= 0, got {args.seeds}")
    table = pd.DataFrame([row(ref, args.seeds) for ref in targets(args.cmu_dir, args.synthetic)])
    if args.markdown:
        print(markdown_table(table, floatfmt=".3g"))
    else:
        with pd.option_context("display.width", 200, "display.max_columns", None):
            print(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
