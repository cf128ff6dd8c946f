"""Speed of the fitting code: objective evaluations, annealing iterations, batched chains.

Prints numbers; never asserts. Usage::

    python benchmarks/bench_fitting.py [--seconds 1] [--json]

Measures, on a synthetic target (130-frame cycle, 11 sampled frames):
objective evaluations/s for one vector and for batches of 1, 16, 256 and 1024; the generator alone
as the objective calls it (:func:`walkfit.walk.generate_root_relative` with the objective's
frames and joints) for the same batches; the objective's own share of one evaluation and of a
batch of 1024 (timed alternately with the generator); SA iterations/s for one chain and for 20
chains in lock step; hill-climbing iterations/s.
Each rate is the best of three timing windows of ``--seconds`` (the machine is shared).
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np

from walkfit.fitting import WalkObjective, anneal, anneal_chains, hill_climb
from walkfit.mocap import synthetic_reference
from walkfit.walk import (
    NEIGHBOUR_STEPS,
    generate_root_relative,
)


def rate(fn, per_call, seconds, windows=3):
    """Best rate (``per_call`` units per call, per second) over ``windows`` windows of ``seconds``."""
    fn()
    best = 0.0
    for _ in range(windows):
        n, t = 0, time.perf_counter()
        while True:
            fn()
            n += 1
            el = time.perf_counter() - t
            if el >= seconds / windows:
                break
        best = max(best, n * per_call / el)
    return best


def own_share(whole, part, seconds):
    """Percent of ``whole()``'s time not spent in ``part()``, the two timed alternately.

    Alternating keeps both under the same machine load, so the share is steadier than a ratio
    of two rates measured one after the other.
    """
    clock = time.perf_counter
    t_whole = t_part = 0.0
    stop = clock() + seconds
    while clock() < stop:
        t0 = clock()
        whole()
        t1 = clock()
        part()
        t2 = clock()
        t_whole += t1 - t0
        t_part += t2 - t1
    return 100.0 * (1.0 - t_part / t_whole)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=1.0)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    s = args.seconds
    ref = synthetic_reference(seed=0)
    f = WalkObjective(ref)
    x0 = f.default_vector()
    rng = np.random.default_rng(0)
    out = {}
    def gen(c):  # the generator as the objective calls it (hashable frame and joint keys)
        return generate_root_relative(c, f.phase_frames, f.skeleton, frames=f._frames_key,
                                      joints=f._rel_joints_key)

    for b in (1, 16, 256, 1024):
        cands = x0 + rng.uniform(-1, 1, (b, 14)) * NEIGHBOUR_STEPS
        out[f"evals_per_s_batch_{b}"] = rate(lambda c=cands: f(c), b, s)
        out[f"generator_evals_per_s_batch_{b}"] = rate(lambda c=cands: gen(c), b, s)
    out["evals_per_s_single_vector"] = rate(lambda: f(x0), 1, s)
    out["objective_share_of_single_eval_pct"] = own_share(lambda: f(x0), lambda: gen(x0[None]), s)
    out["objective_share_of_batch_1024_pct"] = own_share(lambda c=cands: f(c),
                                                         lambda c=cands: gen(c), s)
    out["sa_iterations_per_s_one_chain"] = rate(
        lambda: anneal(f, x0, iterations=2000, local_search=False, seed=1), 2000, s)
    out["sa_iterations_per_s_20_chains_total"] = rate(
        lambda: anneal_chains(f, x0, seeds=range(20), iterations=500, local_search=False),
        20 * 500, s)
    hc = hill_climb(f, x0)
    out["hill_climb_iterations_per_s"] = rate(lambda: hill_climb(f, x0), hc.nit, s)
    out["sampled_frames"] = int(len(f.frames))
    report(out, args.json)
    return 0


def report(out: dict, as_json: bool) -> None:
    """Print the measured numbers, as JSON or one per line."""
    if as_json:
        print(json.dumps(out, indent=2))
    else:
        for k, v in out.items():
            print(f"{k:45s} {v:>14,.0f}")


if __name__ == "__main__":
    raise SystemExit(main())
