"""Check that two commits give the same Table 2 runs (the per-run CSV, wall times aside).

    python scripts/compare_table2.py OLD [NEW] [--clip-dir DIR] [-- TABLE2 OPTIONS]

Checks out OLD (and NEW; default: this working tree as it is) into temporary git worktrees, runs
``python -m walkfit table2 --jobs 2 --quiet --runs-csv ...`` in each (any options after ``--``
are passed to both), and compares the two CSVs column by column, leaving out the columns whose
names end in ``wall`` (seconds, which differ from run to run). Exit code 0 when every other value
is identical, 1 otherwise (the first differing rows are printed).

Both runs read the clips from the same folder (``--clip-dir``, default the first of
:func:`walkfit.mocap.default_clip_folders`), given to each as ``$WALKFIT_MOCAP_DIR``: a temporary
worktree has no ``../shared`` beside it.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parents[1]


def _table2_runs(tree: Path, out: Path, clip_dir: Path, options: list[str]) -> pd.DataFrame:
    env = {**os.environ, "WALKFIT_MOCAP_DIR": str(clip_dir)}
    command = [sys.executable, "-m", "walkfit", "table2", "--jobs", "2", "--quiet",
               "--runs-csv", str(out), *options]
    result = subprocess.run(command, cwd=tree, env=env, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"table2 failed in {tree}:\n{result.stderr}")
    return pd.read_csv(out)


def compare(old: pd.DataFrame, new: pd.DataFrame) -> list[str]:
    """What differs between two per-run tables, wall-time columns aside (empty: identical)."""
    if list(old.columns) != list(new.columns):
        return [f"columns differ: {list(old.columns)} against {list(new.columns)}"]
    if len(old) != len(new):
        return [f"{len(old)} runs against {len(new)}"]
    columns = [c for c in old.columns if not c.endswith("wall")]
    problems = []
    for column in columns:
        same = (old[column] == new[column]) | (old[column].isna() & new[column].isna())
        for row in same.index[~same][:5]:
            problems.append(f"row {row}, {column}: {old.at[row, column]!r} against "
                            f"{new.at[row, column]!r}")
    return problems


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    options = argv[argv.index("--") + 1:] if "--" in argv else []
    argv = argv[:argv.index("--")] if "--" in argv else argv
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", help="the commit to compare against")
    parser.add_argument("new", nargs="?", help="the other commit (default: this working tree)")
    parser.add_argument("--clip-dir", type=Path, help="folder of the CMU clips for both runs")
    args = parser.parse_args(argv)
    from walkfit.mocap import default_clip_folders

    clip_dir = args.clip_dir or next(iter(default_clip_folders()), None)
    if clip_dir is None:
        parser.error("no clip folder found: give --clip-dir")
    with tempfile.TemporaryDirectory(prefix="walkfit-table2-") as tmp:
        tmp = Path(tmp)
        trees = {}
        for label, commit in (("old", args.old), ("new", args.new)):
            if commit is None:
                trees[label] = REPO
                continue
            trees[label] = tmp / label
            subprocess.run(["git", "worktree", "add", "--detach", str(trees[label]), commit],
                           cwd=REPO, check=True, capture_output=True)
        try:
            runs = {label: _table2_runs(tree, tmp / f"{label}.csv", clip_dir.resolve(), options)
                    for label, tree in trees.items()}
        finally:
            for tree in trees.values():
                if tree != REPO:
                    subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=REPO,
                                   capture_output=True)
    problems = compare(runs["old"], runs["new"])
    name = args.new or "the working tree"
    if problems:
        print(f"Table 2 runs of {args.old} and {name} differ:")
        print("\n".join(problems))
        return 1
    print(f"Table 2 runs of {args.old} and {name}: {len(runs['old'])} runs, identical "
          "(wall-time columns aside)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
