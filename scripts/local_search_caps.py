"""The local search's cap of iterations per attribute and pass, against the best known (docs/FITTING.md).

For each CMU test clip of ``data/best_known.json`` and each cap (default 2, 3, 5 and 20): the
default fit (local search with passes until one improves nothing, power schedule, T0 = 400,
C = 2000, 1000 iterations, the 'mixed' neighbour, from the default attributes) with seeds
0..N-1 as batched chains, ``max_steps_per_attribute`` set to the cap; prints the median and the
worst of best objective / best known, and the median local-search iterations.

Usage::

    python scripts/local_search_caps.py [--cmu-dir ../shared/mocap/cmu] [--seeds 16]
        [--caps 2 3 5 20] [--markdown]
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pandas as pd

from walkfit.experiments import markdown_table
from walkfit.fitting import WalkObjective, anneal_chains
from walkfit.mocap import SHARED_CLIP_FOLDER, load_reference

REPO = Path(__file__).resolve().parents[1]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cmu-dir", type=Path, default=SHARED_CLIP_FOLDER)
    parser.add_argument("--seeds", type=int, default=16, help="seeds 0..N-1 (default 16)")
    parser.add_argument("--caps", type=int, nargs="+", default=[2, 3, 5, 20],
                        help="caps of iterations per attribute and pass (default 2 3 5 20)")
    parser.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = parser.parse_args(argv)
    if args.seeds < 1 or min(args.caps) < 1:
        parser.error("--seeds and --caps must be >= 1")
    best_known = json.loads((REPO / "data" / "best_known.json").read_text())
    rows = []
    for cap in args.caps:
        row = {"cap per attribute and pass": cap}
        for clip, entry in best_known["clips"].items():
            path = args.cmu_dir / entry["file"]
            if not path.is_file():
                parser.error(f"{path} not found (give --cmu-dir)")
            f = WalkObjective(load_reference(path))
            runs = anneal_chains(f, f.default_vector(), seeds=range(args.seeds),
                                 max_steps_per_attribute=cap)
            ratio = np.array([r.fun for r in runs]) / entry["best_objective"]
            local = int(np.median([r.n_local for r in runs]))
            row[clip] = f"{np.median(ratio):.3f} ({ratio.max():.2f}), {local} it."
        rows.append(row)
    table = pd.DataFrame(rows)
    print(markdown_table(table) if args.markdown else table.to_string(index=False))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
