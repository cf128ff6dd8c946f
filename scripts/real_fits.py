"""The default fit on each real test clip, beside the best known (the README's table).

For each clip: the default settings (hill climbing + SA, power schedule, T0 = 400, C = 2000, 1000
iterations, the 'mixed' SA neighbour, from the default attributes) with seeds 0..N-1 (default 15)
run as batched chains, as in ``tests/test_real_fits.py``; prints the default-attribute objective,
the median and range of the fits, the best known from ``data/best_known.json``, how far the median
and the worst run end above it, the share of runs within 5 % of it, and the median run's ankle RMS
error. ``--neighbour one-attribute`` runs the same fits with walkfit's earlier SA neighbour (one
attribute per move), ``--reach penalty`` on the objective with the cliff at the edge of reach, for
comparison.

Usage::

    python scripts/real_fits.py [--cmu-dir ../shared/mocap/cmu] [--seeds 15]
        [--neighbour {mixed,one-attribute}] [--reach {continuous,penalty}] [--clips ...] [--markdown]
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from walkfit.experiments import markdown_table
from walkfit.fitting import DEFAULT_NEIGHBOUR, NEIGHBOURS, REACH_MODES, WalkObjective, anneal_chains
from walkfit.mocap import SHARED_CLIP_FOLDER, load_reference

REPO = Path(__file__).resolve().parents[1]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cmu-dir", type=Path, default=SHARED_CLIP_FOLDER)
    parser.add_argument("--seeds", type=int, default=15, help="number of seeds 0..N-1 (default 15)")
    parser.add_argument("--neighbour", choices=NEIGHBOURS, default=DEFAULT_NEIGHBOUR,
                        help=f"SA neighbour definition (default {DEFAULT_NEIGHBOUR})")
    parser.add_argument("--reach", choices=REACH_MODES, default=REACH_MODES[0],
                        help="how a clamped reach enters the objective (default continuous)")
    parser.add_argument("--clips", nargs="+", help="default: every clip of data/best_known.json")
    parser.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = parser.parse_args(argv)
    if args.seeds < 1:
        parser.error(f"--seeds must be >= 1, got {args.seeds}")
    best_known = json.loads((REPO / "data" / "best_known.json").read_text())
    rows = []
    for clip, entry in best_known["clips"].items():
        if args.clips and clip not in args.clips:
            continue
        path = args.cmu_dir / entry["file"]
        if not path.is_file():
            parser.error(f"{path} not found (give --cmu-dir)")
        f = WalkObjective(load_reference(path), reach=args.reach)
        x0 = f.default_vector()
        runs = anneal_chains(f, x0, seeds=range(args.seeds), iterations=1000,
                             neighbour=args.neighbour)
        funs = np.array([r.fun for r in runs])
        median = runs[int(np.argsort(funs)[len(runs) // 2])]
        f0, best = float(f(x0)), entry["best_objective"]
        rows.append({
            "clip": clip, "default objective (m²)": f0,
            "fit, median (m²)": median.fun, "fit, min-max (m²)": f"{funs.min():.3f}-{funs.max():.3f}",
            "fit / default": median.fun / f0, "best known (m²)": best,
            "above best known": f"{100 * (median.fun / best - 1):+.1f} %",
            "worst run above": f"{100 * (funs.max() / best - 1):+.1f} %",
            "runs within 5 %": f"{int(np.sum(funs <= 1.05 * best))}/{len(funs)}",
            "ankle RMS (cm)": f.rms_cm(median.x)["ankles"],
        })
    table = pd.DataFrame(rows).set_index("clip")
    with pd.option_context("display.float_format", "{:.3f}".format, "display.width", 160):
        print(markdown_table(table.reset_index(), ".3f") if args.markdown else table.to_string())
    return 0


if __name__ == "__main__":
    sys.exit(main())
