"""Time the full Table 2 grid (4 clips x 6 settings x 10 runs x 1000 iterations).

    python benchmarks/bench_table2.py [--jobs 2] [--runs 10] [--iterations 1000] [--clips ...]

Prints the wall time of reading the clips, of the grid, and annealing iterations per second
(all chains together). The issue's target: the full grid in <= 60 s on a 2-core machine.
"""
from __future__ import annotations

import argparse
import os
import time

# run from a checkout without installing: the repository root is the folder above benchmarks/


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--iterations", type=int, default=1000)
    parser.add_argument("--clips", nargs="+")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)

    from walkfit.experiments import resolve_references, run_table2

    start = time.perf_counter()
    references = resolve_references(args.clips)
    loaded = time.perf_counter() - start
    result = run_table2(references, runs=args.runs, iterations=args.iterations, jobs=args.jobs,
                        seed=args.seed)
    total = time.perf_counter() - start
    n = len(result.runs)
    print(f"clips: {', '.join(r.name for r in references)} (read in {loaded:.1f} s)")
    print(f"grid: {len(result.table)} cells x {args.runs} runs = {n} runs x {args.iterations} "
          f"iterations, jobs={args.jobs}")
    print(f"grid wall time: {result.wall:.1f} s; with reading the clips: {total:.1f} s")
    print(f"annealing iterations per second (all chains): {n * args.iterations / result.wall:,.0f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
