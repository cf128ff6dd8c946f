"""Peak memory of one annealing run by its budget: what ``MAX_ITERATIONS`` bounds.

For each budget, a fresh interpreter runs ``anneal`` on the synthetic walk (seed 0, the paper's
settings) and its convergence reading, and prints its peak resident set size
(``resource.getrusage``) and the growth per iteration over the smallest budget.

``python3 benchmarks/bench_trace_memory.py [--iterations 1000 100000 ...]``; docs/INPUTS.md
quotes its output.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
RUN = """
import resource, sys
from walkfit.fitting import WalkObjective, anneal
from walkfit.mocap import synthetic_reference
f = WalkObjective(synthetic_reference(seed=0))
r = anneal(f, f.default_vector(), iterations=int(sys.argv[1]), seed=0)
r.convergence(); r.convergence(truncate=True)
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, nargs="+", default=[1000, 100000])
    args = parser.parse_args(argv)
    env = dict(os.environ, PYTHONPATH=str(REPO))
    first = None
    for n in args.iterations:
        out = subprocess.run([sys.executable, "-c", RUN, str(n)], capture_output=True, text=True,
                             env=env, cwd=REPO, check=True).stdout
        mb = int(out.split()[-1]) / 1000
        first = (n, mb) if first is None else first
        growth = (f"  ({(mb - first[1]) * 1e6 / (n - first[0]):,.0f} bytes per iteration over "
                  f"{first[0]:,})" if n > first[0] else "")
        print(f"iterations {n:>9,}: peak RSS {mb:8.1f} MB{growth}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
