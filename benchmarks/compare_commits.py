"""Compare the speed of two commits, alternated in one sitting on this machine.

    python benchmarks/compare_commits.py OLD NEW [--rounds 3] [--seconds 2]

Checks out both commits into temporary git worktrees and, round after round (old, new, old, new,
...), runs in each ``python -m walkfit bench --seconds S --json`` (objective evaluations per
second, single and batched, and one annealing chain's iterations per second) and
``benchmarks/bench_generator.py`` (generator throughput; NEW's copy of the script in both trees,
so that both are timed by the same code). Prints every round's figures, then per figure the
median over the rounds of each commit and the ratio new / old of the medians (above 1: NEW is
faster), the smallest and largest ratio of a round's pair, and the ratio of the best rounds.

On a shared machine the figures move by 10-30 % with the load: alternating keeps both commits
under the same conditions, the median of several rounds damps single disturbed runs, and the
best round of each is the one least disturbed. The load average is printed with every round.

``--instructions`` adds a measure the load does not move: the instructions one call of the
generator executes (single vector, batch of 1024, full cycle), counted by valgrind's callgrind
(``apt-get install valgrind``) as the difference between a run of many calls and a run of one,
for each commit, with a fixed hash seed and one BLAS thread (the same count every run).

    python benchmarks/compare_commits.py OLD NEW --rounds 5 [--instructions]
"""
from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
GENERATOR_SCRIPT = Path("benchmarks") / "bench_generator.py"
# "single vector, 11 frames      9,774 evals/s (  102.31 us/eval best, ...)"
_GENERATOR_LINE = re.compile(r"^(?P<label>\S.*?)\s{2,}(?P<rate>[\d,]+) evals/s")
_BENCH_FIGURES = {"single_evals_per_s": "objective evaluations/s, single vector",
                  "batched_evals_per_s": "objective evaluations/s, batch of 1024",
                  "sa_iterations_per_s": "SA iterations/s, single chain"}


def _git(*args, cwd=REPO) -> str:
    return subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True,
                          text=True).stdout.strip()


def _run(args, cwd) -> str:
    result = subprocess.run([sys.executable, *args], cwd=cwd, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed in {cwd}:\n{result.stderr}")
    return result.stdout


def measure(tree: Path, seconds: float) -> dict:
    """One round of figures of the code in `tree`: {figure name: rate}."""
    bench = json.loads(_run(["-m", "walkfit", "bench", "--seconds", str(seconds), "--json"], tree))
    figures = {label: float(bench[key]) for key, label in _BENCH_FIGURES.items()}
    for line in _run([str(GENERATOR_SCRIPT)], tree).splitlines():
        match = _GENERATOR_LINE.match(line)
        if match:
            figures["generator: " + match["label"]] = float(match["rate"].replace(",", ""))
    return figures


# One generator call per workload, timed in instructions (the names are bench_generator's figures).
_WORKLOAD = """
import sys
import numpy as np
from walkfit.walk import DEFAULT_PHASE_FRAMES as pf, bounds, default_attributes
from walkfit.walk import generate_cycle, generate_positions, generate_root_relative
from walkfit.walk import default_skeleton, limb_lengths
sk = default_skeleton()
joints = ["HumanoidRoot", "head_top", "l_elbow", "r_elbow", "l_wrist", "r_wrist", "l_ankle",
          "r_ankle", "l_toe", "r_toe"]
frames = np.arange(0, pf.cycle_frames, 12)
v = default_attributes(sk).to_vector()
lo, hi = bounds(limb_lengths(sk).leg_length)
V = np.clip(v + np.random.default_rng(0).normal(size=(1024, 14)) * (hi - lo) * 0.01, lo, hi)
call = {"single vector, 11 frames": lambda: generate_positions(v, pf, sk, frames=frames, joints=joints),
        "root-relative, single vector": lambda: generate_root_relative(v[None], pf, sk, frames=frames,
                                                                      joints=joints[1:]),
        "root-relative, batch of 1024": lambda: generate_root_relative(V, pf, sk, frames=frames,
                                                                      joints=joints[1:]),
        "full cycle with rotations (130 frames)": lambda: generate_cycle(v, pf, sk)}[sys.argv[1]]
for _ in range(int(sys.argv[2])):
    call()
"""
_COUNTED_CALLS = {"single vector, 11 frames": 1000, "root-relative, single vector": 1000,
                  "root-relative, batch of 1024": 20, "full cycle with rotations (130 frames)": 200}
# A fixed hash seed and one BLAS thread (idle BLAS threads spin) make a count the same every run.
_DETERMINISTIC = {"PYTHONHASHSEED": "0", "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
_COLLECTED = re.compile(r"Collected\s*:\s*(\d+)")


def instructions_per_call(tree: Path, workload: str) -> float:
    """Instructions one call of `workload` executes with the code in `tree` (callgrind)."""
    def count(calls):
        result = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
                                 sys.executable, "-c", _WORKLOAD, workload, str(calls)],
                                cwd=tree, capture_output=True, text=True,
                                env={**os.environ, **_DETERMINISTIC})
        match = _COLLECTED.search(result.stderr)
        if result.returncode != 0 or not match:
            raise SystemExit(f"valgrind failed in {tree}:\n{result.stderr[-2000:]}")
        return int(match[1])
    calls = _COUNTED_CALLS[workload]
    return (count(calls + 1) - count(1)) / calls


def compare_instructions(trees: dict) -> list:
    """Rows (workload, old instructions, new instructions, new / old) per workload."""
    rows = []
    for workload in _COUNTED_CALLS:
        counts = {side: instructions_per_call(trees[side], workload) for side in ("old", "new")}
        print(f"    instructions per call, {workload}: old {counts['old']:,.0f}, new {counts['new']:,.0f}",
              flush=True)
        rows.append((workload, counts["old"], counts["new"], counts["new"] / counts["old"]))
    return rows


def _load() -> str:
    try:
        one, five, fifteen = os.getloadavg()
        return f"load average {one:.2f} {five:.2f} {fifteen:.2f}"
    except OSError:
        return "load average unknown"


def compare(old: str, new: str, rounds: int, seconds: float, instructions: bool = False):
    """Alternate the two commits for `rounds` rounds: the rows of the summary table, and those of
    the instruction counts (None without `instructions`)."""
    results = {"old": [], "new": []}
    counted = None
    with tempfile.TemporaryDirectory(prefix="walkfit-compare-") as tmp:
        trees = {"old": Path(tmp) / "old", "new": Path(tmp) / "new"}
        try:
            for side, commit in (("old", old), ("new", new)):
                _git("worktree", "add", "--detach", str(trees[side]), commit)
            shutil.copy(trees["new"] / GENERATOR_SCRIPT, trees["old"] / GENERATOR_SCRIPT)
            for round_ in range(1, rounds + 1):
                for side in ("old", "new"):
                    print(f"round {round_} {side} ({_load()})", flush=True)
                    results[side].append(measure(trees[side], seconds))
                    for name, value in results[side][-1].items():
                        print(f"    {name:<58s} {value:14,.0f}")
            if instructions:
                counted = compare_instructions(trees)
        finally:
            for tree in trees.values():
                if tree.exists():
                    _git("worktree", "remove", "--force", str(tree))
    rows = []
    for name in results["new"][0]:
        olds = [r[name] for r in results["old"] if name in r]
        news = [r[name] for r in results["new"]]
        if not olds:
            continue
        pairs = [n / o for o, n in zip(olds, news)]
        rows.append((name, statistics.median(olds), statistics.median(news),
                     statistics.median(news) / statistics.median(olds), min(pairs), max(pairs),
                     max(news) / max(olds)))
    return rows, counted


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", help="the commit to compare against (e.g. main)")
    parser.add_argument("new", help="the commit to measure (e.g. HEAD)")
    parser.add_argument("--rounds", type=int, default=3, help="old/new pairs (default 3)")
    parser.add_argument("--seconds", type=float, default=2.0,
                        help="seconds per figure of 'python -m walkfit bench' (default 2)")
    parser.add_argument("--instructions", action="store_true",
                        help="also count the instructions of one generator call (valgrind)")
    args = parser.parse_args(argv)
    if args.rounds < 1 or not args.seconds > 0:
        parser.error("--rounds must be >= 1 and --seconds > 0")
    old, new = (_git("rev-parse", "--short", c) for c in (args.old, args.new))
    print(f"comparing {old} (old) and {new} (new), {args.rounds} alternated rounds, {os.cpu_count()} CPUs")
    rows, counted = compare(old, new, args.rounds, args.seconds, args.instructions)
    print(f"\n| figure (per second) | {old} median | {new} median | new / old (medians) "
          "| a round's new / old | new / old (best rounds) |")
    print("|---|---|---|---|---|---|")
    for name, old_median, new_median, ratio, low, high, best in rows:
        print(f"| {name} | {old_median:,.0f} | {new_median:,.0f} | {ratio:.3f} | {low:.3f}-{high:.3f} "
              f"| {best:.3f} |")
    if counted:
        print(f"\n| generator call (instructions, callgrind) | {old} | {new} | new / old |")
        print("|---|---|---|---|")
        for workload, old_count, new_count, ratio in counted:
            print(f"| {workload} | {old_count:,.0f} | {new_count:,.0f} | {ratio:.3f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
