"""Speed of the annealing loop itself: SA iterations/s on the walk and on a trivial objective.

Prints numbers; never asserts. Usage::

    python benchmarks/bench_annealing.py [--seconds 1] [--json]

Measures :func:`walkfit.fitting.anneal` (one chain) and :func:`walkfit.fitting.anneal_chains`
(20 chains in lock step), local search off, on the walk objective (a synthetic target) and on a
trivial objective (``sum(X**2)``), where nearly all the time is the loop's own; and hill climbing
on the walk. Each rate is the best of three timing windows of ``--seconds``.

To compare two checkouts, run each one's copy of this script alternately in one sitting (the
script imports the ``walkfit`` of the checkout it sits in).
"""
from __future__ import annotations

import argparse

import numpy as np
from bench_fitting import rate, report

from walkfit.fitting import WalkObjective, anneal, anneal_chains, hill_climb
from walkfit.mocap import synthetic_reference


def trivial(X):
    """A cheap objective: the loop's own cost dominates."""
    return np.sum(X * X, axis=1)


def measure(seconds: float) -> dict:
    f = WalkObjective(synthetic_reference(seed=0))
    x0 = f.default_vector()
    steps = np.full(14, 0.05)
    return {
        "walk_sa_iterations_per_s_one_chain": rate(
            lambda: anneal(f, x0, iterations=2000, local_search=False, seed=1), 2000, seconds),
        "walk_sa_iterations_per_s_20_chains_total": rate(
            lambda: anneal_chains(f, x0, seeds=range(20), iterations=500, local_search=False),
            20 * 500, seconds),
        "trivial_sa_iterations_per_s_one_chain": rate(
            lambda: anneal(trivial, x0, iterations=5000, local_search=False, seed=1, steps=steps),
            5000, seconds),
        "trivial_sa_iterations_per_s_20_chains_total": rate(
            lambda: anneal_chains(trivial, x0, seeds=range(20), iterations=2000,
                                  local_search=False, steps=steps), 20 * 2000, seconds),
        "walk_hill_climb_iterations_per_s": rate(
            lambda: hill_climb(f, x0), hill_climb(f, x0).nit, seconds),
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=1.0)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    report(measure(args.seconds), args.json)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
