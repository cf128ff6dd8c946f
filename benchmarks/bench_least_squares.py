"""The least-squares fit's choices, measured: the solver and the continuation on the reach weight.

``walkfit.fitting.fit_least_squares`` runs each continuation stage with
:func:`scipy.optimize.least_squares` (trust-region reflective). Variants (``--variants``):

``scipy trf``
    the fit as it is (stages with reach weights 1e2, 1e4, 1e6);
``own LM``
    each stage by a plain projected Levenberg-Marquardt of our own instead (steps in
    neighbour-range units, damping ``lambda diag(J^T J)``, divided by 3 after a success and
    multiplied by 4 after a failure, the step clipped to the box), everything else the same (the
    one-batch Jacobians, the stages, the back-off, the restarts, the budget);
``one stage 1e4`` / ``one stage 1e6``
    scipy's trust region without the continuation: one stage with the objective's reach weight,
    or with the stiffest one;
``last stage 100``
    the last stage (1e6) allowed 100 trust-region iterations instead of ``STAGE_ITERATIONS``: a
    polish to convergence;
``short restarts``
    the restarts run two stages (1e3, 1e6) instead of all three (the first start runs all three):
    cheaper restarts, more of them;
``spread 0.5`` / ``spread 8`` / ``diff step 1e-8``
    the fit with another ``restart_spread`` (default 2) or ``diff_step`` (default 1e-6).

For each clip and budget it prints the objective each reaches relative to the best known
(``data/best_known.json``) and the wall time; the variants are alternated, ``--rounds`` times
(the seed of the restarts changes with the round).

Usage::

    python benchmarks/bench_least_squares.py [--budgets 200 500 1000] [--rounds 3] [--clips ...]
        [--variants ...]
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

import numpy as np
import pandas as pd

from walkfit.experiments import walking_clips
from walkfit.fitting import WalkObjective, fit_least_squares
from walkfit.fitting import _least_squares as lsq
from walkfit.mocap import resolve_clip

REPO = Path(__file__).resolve().parents[1]


def lm_stage(problem, x0, weight: float) -> None:
    """One continuation stage by projected Levenberg-Marquardt (the same budget of iterations)."""
    problem.set_reach_weight(weight)
    objective = problem.objective
    steps = np.asarray(objective.steps, dtype=float)
    x = np.array(x0, dtype=float)
    r = problem.fun(x)
    J = problem.jac(x)
    damping = 1e-3
    for _ in range(lsq.STAGE_ITERATIONS):
        Js = J * steps
        A = Js.T @ Js
        g = Js.T @ r
        dz = np.linalg.solve(A + damping * np.diag(np.diag(A)) + 1e-12 * np.eye(len(x)), -g)
        trial = np.clip(x + dz * steps, objective.lower, objective.upper)
        r_trial = problem.fun(trial)
        if np.sum(r_trial ** 2) < np.sum(r ** 2):
            x, r = trial, r_trial
            J = problem.jac(x)
            damping /= 3.0
        else:
            damping *= 4.0
        if damping > 1e10:
            break


#: The fit's own pieces, which the variants below stand in for.
ONE_START, ORIGINAL_STAGE = lsq._one_start, lsq._stage


def polished_stage(problem, x0, weight: float) -> None:
    """scipy's stage; the last (stiffest) one with up to 100 trust-region iterations."""
    iterations = 100 if weight >= lsq.REACH_WEIGHTS[-1] else lsq.STAGE_ITERATIONS
    ORIGINAL_STAGE(problem, x0, weight, iterations)


#: Reach weights of a restart in the ``short restarts`` variant.
SHORT_RESTART_WEIGHTS = (1e3, 1e6)


def short_restart(problem, settings, reserve: int) -> str:
    """One start; a restart (a trace already written) runs the stages of SHORT_RESTART_WEIGHTS."""
    if len(problem.trace):
        settings = dataclasses.replace(settings, reach_weights=SHORT_RESTART_WEIGHTS)
    return ONE_START(problem, settings, reserve)


#: The variants: (stage function or None for scipy's, start function or None, fit_least_squares
#: keywords).
VARIANTS = {"scipy trf": (None, None, {}),
            "own LM": (lm_stage, None, {}),
            "one stage 1e4": (None, None, {"reach_weights": (1e4,)}),
            "one stage 1e6": (None, None, {"reach_weights": (1e6,)}),
            "last stage 100": (polished_stage, None, {}),
            "short restarts": (None, short_restart, {}),
            "spread 0.5": (None, None, {"restart_spread": 0.5}),
            "spread 8": (None, None, {"restart_spread": 8.0}),
            "diff step 1e-8": (None, None, {"diff_step": 1e-8})}


def run(variant: str, f, budget: int, seed: int):
    stage, one_start, keywords = VARIANTS[variant]
    lsq._stage = stage or ORIGINAL_STAGE
    lsq._one_start = one_start or ONE_START
    try:
        t = time.perf_counter()
        result = fit_least_squares(f, f.default_vector(), max_nfev=budget, seed=seed, **keywords)
        return result.fun, time.perf_counter() - t
    finally:
        lsq._stage, lsq._one_start = ORIGINAL_STAGE, ONE_START


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clips", nargs="+")
    ap.add_argument("--budgets", nargs="+", type=int, default=[200, 500, 1000])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--variants", nargs="+", choices=list(VARIANTS), default=list(VARIANTS))
    args = ap.parse_args(argv)
    best = {clip: entry["best_objective"] for clip, entry in
            json.loads((REPO / "data" / "best_known.json").read_text())["clips"].items()}
    clips = args.clips or walking_clips()
    rows = []
    for clip in clips:
        ref = resolve_clip(clip)
        for budget in args.budgets:
            for k in range(args.rounds):
                order = args.variants if k % 2 == 0 else args.variants[::-1]
                for solver in order:
                    fun, wall = run(solver, WalkObjective(ref), budget, seed=k)
                    rows.append({"clip": clip, "budget": budget, "solver": solver, "round": k,
                                 "excess_percent": 100 * (fun / best[clip] - 1), "wall": wall})
    frame = pd.DataFrame(rows)
    table = frame.groupby(["budget", "solver"]).agg(
        median_excess_percent=("excess_percent", "median"),
        worst_excess_percent=("excess_percent", "max"),
        median_wall_s=("wall", "median")).reset_index()
    per_clip = frame.pivot_table(index=["clip", "budget"], columns="solver", values="excess_percent",
                                 aggfunc="median")
    with pd.option_context("display.width", 160, "display.float_format", "{:.4f}".format):
        print(per_clip.to_string())
        print()
        print(table.to_string(index=False))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
