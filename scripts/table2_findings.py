"""The numbers behind each Table 2 finding of docs/RESULTS.md, from stored Table 2 folders.

    python scripts/table2_findings.py data/table2 [data/table2_paper ...]
    python scripts/table2_findings.py --paired data/table2_penalty data/table2

For each folder (written by ``walkfit table2 --out DIR``) it prints, per style and local search:
the three paper schedules' mean iterations to converge, how many of the 10 runs converge at all
with the whole 200-iteration window inside the run, and the mean final objective; then per style
the spread of the six settings' mean final values, which schedule ends lowest, the local search's
effect (iterations and value) per schedule, and the order of the styles. The runs' *final* value
(iteration 1000) is used for the values, so that grids where no run converges can be compared;
with the window past the end of the run the converged value is within the tolerance (0.2 %) of it.

``--paired A B`` compares two grids run by run (their seeds agree: the seeds depend only on the
clip, the local search, the schedule and the run): how many runs end lower in B, and the change
of each cell's mean final value from A to B.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from walkfit.experiments import PAPER_TABLE2_SCHEDULES, Table2Result, markdown_table

REPO = Path(__file__).resolve().parents[1]

KEYS = ["clip", "local_search", "schedule"]


def cells(runs: pd.DataFrame) -> pd.DataFrame:
    """Per cell: mean iterations (window past the end, or as the grid chose), converged inside, final."""
    grouped = runs.groupby(KEYS, sort=False)
    return pd.DataFrame({
        "iters": grouped["iterations_to_converge"].mean(),
        "iters_std": grouped["iterations_to_converge"].std(),
        "inside": grouped["iterations_window_inside"].count(),
        "runs": grouped.size(),
        "final": grouped["final_value"].mean(),
        "final_std": grouped["final_value"].std(),
    }).reset_index()


def speed_table(table: pd.DataFrame) -> pd.DataFrame:
    """Per style and local search: each schedule's iterations and converged-inside count."""
    rows = []
    for (clip, with_ls), part in table.groupby(["clip", "local_search"], sort=False):
        part = part.set_index("schedule")
        row = {"clip": clip, "L?": with_ls}
        for schedule in PAPER_TABLE2_SCHEDULES:
            cell = part.loc[schedule]
            row[f"{schedule}: iterations"] = ("-" if pd.isna(cell.iters) else
                                              f"{cell.iters:.1f} ± {cell.iters_std:.1f}")
            row[f"{schedule}: converge inside"] = f"{int(cell.inside)}/{int(cell.runs)}"
        others = min(part.loc["cos"].iters, part.loc["linear"].iters)
        row["power's lead"] = others - part.loc["power"].iters
        rows.append(row)
    return pd.DataFrame(rows)


def value_table(table: pd.DataFrame) -> pd.DataFrame:
    """Per style: the six settings' mean final values, their spread and the lowest schedule."""
    rows = []
    paper = table[table["schedule"].isin(PAPER_TABLE2_SCHEDULES)]
    for clip, part in paper.groupby("clip", sort=False):
        low, high = part["final"].min(), part["final"].max()
        lowest = [f"{'L' if r.local_search else 'no L'} {r.schedule}"
                  for r in part.loc[part.groupby("local_search")["final"].idxmin()[::-1]].itertuples()]
        ls = part.pivot_table(index="schedule", columns="local_search", values=["final", "iters"],
                             dropna=False)
        value_change = 100 * (ls[("final", True)] / ls[("final", False)] - 1)
        iters_change = ls[("iters", True)] - ls[("iters", False)]
        rows.append({"clip": clip, "six means": f"{low:.3f}-{high:.3f}",
                     "spread": f"{100 * (high / low - 1):.1f} %",
                     "mean std": part["final_std"].mean(),
                     "lowest (with L, without)": ", ".join(lowest),
                     "L: value change": ", ".join(f"{s} {value_change[s]:+.1f} %"
                                                  for s in PAPER_TABLE2_SCHEDULES),
                     "L: iterations change": ", ".join(f"{s} {iters_change[s]:+.0f}"
                                                       for s in PAPER_TABLE2_SCHEDULES)})
    return pd.DataFrame(rows)


def paired_table(a: pd.DataFrame, b: pd.DataFrame) -> pd.DataFrame:
    """Run by run: how many of a cell's runs end lower in ``b``, and the change of the means."""
    merged = a.merge(b, on=[*KEYS, "run", "seed"], suffixes=("_a", "_b"))
    if len(merged) != len(a) or len(merged) != len(b):
        raise SystemExit(f"the grids do not pair run by run: {len(a)} and {len(b)} runs, "
                         f"{len(merged)} with the same seed")
    grouped = merged.groupby(KEYS, sort=False)
    out = pd.DataFrame({
        "A: final": grouped["final_value_a"].mean(),
        "B: final": grouped["final_value_b"].mean(),
        "B lower": grouped.apply(lambda p: f"{int((p.final_value_b < p.final_value_a).sum())}/{len(p)}",
                                 include_groups=False),
        "A: iterations": grouped["iterations_to_converge_a"].mean(),
        "B: iterations": grouped["iterations_to_converge_b"].mean(),
    }).reset_index()
    out["change"] = [f"{100 * (b_ / a_ - 1):+.1f} %" for a_, b_ in zip(out["A: final"], out["B: final"])]
    total = int((merged.final_value_b < merged.final_value_a).sum())
    print(f"B lower in {total} of {len(merged)} paired runs; equal in "
          f"{int((merged.final_value_b == merged.final_value_a).sum())}")
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path, help="folders of 'walkfit table2 --out'")
    parser.add_argument("--paired", action="store_true", help="compare two folders run by run")
    args = parser.parse_args(argv)
    results = [(folder, Table2Result.read(folder)) for folder in args.folders]
    if args.paired:
        if len(results) != 2:
            parser.error("--paired takes exactly two folders")
        a, b = (r.runs for _, r in results)
        print(markdown_table(paired_table(a, b), ".4g"))
        return 0
    for folder, result in results:
        settings = result.settings
        print(f"\n## {folder}: {settings.get('command', '')} (commit {settings.get('git_commit')}, "
              f"{settings.get('date')}; C {settings['c']}, neighbour {settings['neighbour']}, "
              f"window {'past the end' if settings['truncate_window'] else 'inside the run'})\n")
        table = cells(result.runs)
        if not set(PAPER_TABLE2_SCHEDULES) <= set(table["schedule"]):
            print(markdown_table(table, ".4g"))   # not the paper's grid: the cells as they are
            continue
        print(markdown_table(speed_table(table), ".1f") + "\n")
        print(markdown_table(value_table(table), ".3f"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
