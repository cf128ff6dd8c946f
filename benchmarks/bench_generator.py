"""Generator throughput: evaluations per second for 11 sampled frames, single and batched.

The fitting objective samples every 12th frame of a cycle (about 11 frames) and the joints it
compares (head, elbows, wrists, ankles, feet, plus the root it subtracts). This script times
exactly that call of :func:`walkfit.walk.generate_positions`, for one vector at a time (a
single annealing chain) and for a batch (independent chains or candidate sets), the same two in
the form the objective uses (:func:`walkfit.walk.generate_root_relative`: root-relative
(y, z), batch axis last, no world placement), and a full :func:`walkfit.walk.generate_cycle`
for comparison.

    python benchmarks/bench_generator.py [--batch 1024] [--repeat 7]

Timings are the best of many short rounds (the machine may be shared: the best round is the one
least disturbed by other processes); the median is printed too, with the load average and the
cost of one small numpy call at the time, to compare machines.
"""
from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from walkfit.walk import (
    DEFAULT_PHASE_FRAMES,
    bounds,
    default_attributes,
    default_skeleton,
    generate_cycle,
    generate_positions,
    generate_root_relative,
    limb_lengths,
)

OBJECTIVE_JOINTS = ["HumanoidRoot", "head_top", "l_elbow", "r_elbow", "l_wrist", "r_wrist",
                    "l_ankle", "r_ankle", "l_toe", "r_toe"]


def rounds(fn, number, repeat):
    """Seconds per call of `fn` in each of `repeat` rounds of `number` calls."""
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        out.append((time.perf_counter() - t0) / number)
    return out


def report(label, per_call, evaluations_per_call):
    best, median = min(per_call), statistics.median(per_call)
    print(f"{label:<44s} {evaluations_per_call / best:12,.0f} evals/s "
          f"({best / evaluations_per_call * 1e6:8.2f} us/eval best, "
          f"{median / evaluations_per_call * 1e6:8.2f} median)")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=1024, help="batch size (default 1024)")
    parser.add_argument("--repeat", type=int, default=7, help="timing rounds (default 7)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.batch < 1 or args.repeat < 1:
        parser.error("--batch and --repeat must be >= 1")

    sk = default_skeleton()
    pf = DEFAULT_PHASE_FRAMES
    frames = np.arange(0, pf.cycle_frames, 12)
    rng = np.random.default_rng(args.seed)
    lo, hi = bounds(limb_lengths(sk).leg_length)
    v = default_attributes(sk).to_vector()
    steps = (hi - lo) * 0.01
    V = np.clip(v + rng.normal(size=(args.batch, 14)) * steps, lo, hi)

    try:
        one, five, fifteen = os.getloadavg()
        load = f", load average {one:.2f} {five:.2f} {fifteen:.2f}"
    except OSError:
        load = ""
    print(f"walkfit generator benchmark: {len(frames)} sampled frames of a {pf.cycle_frames}-frame "
          f"cycle, {len(OBJECTIVE_JOINTS)} joints; {os.cpu_count()} CPUs{load}")

    def single():
        generate_positions(v, pf, sk, frames=frames, joints=OBJECTIVE_JOINTS)

    def batched():
        generate_positions(V, pf, sk, frames=frames, joints=OBJECTIVE_JOINTS)

    def relative_single():
        generate_root_relative(v[None], pf, sk, frames=frames, joints=OBJECTIVE_JOINTS[1:])

    def relative_batched():
        generate_root_relative(V, pf, sk, frames=frames, joints=OBJECTIVE_JOINTS[1:])

    def cycle():
        generate_cycle(v, pf, sk)

    small = np.ones(11)

    def numpy_call():
        np.add(small, small)

    single()
    batched()
    calib = rounds(numpy_call, 20000, args.repeat)
    print(f"(machine speed now: one small numpy call costs {min(calib) * 1e6:.2f} us best, "
          f"{statistics.median(calib) * 1e6:.2f} median)")
    # many short rounds: on a shared machine the best round is the one nobody else interrupted
    report("single vector, 11 frames", rounds(single, 50, 10 * args.repeat), 1)
    n_batch = max(1, 4096 // args.batch)
    report(f"batch of {args.batch}, 11 frames", rounds(batched, n_batch, 4 * args.repeat), args.batch)
    report("root-relative, single vector", rounds(relative_single, 50, 10 * args.repeat), 1)
    report(f"root-relative, batch of {args.batch}", rounds(relative_batched, n_batch, 4 * args.repeat),
           args.batch)
    report(f"full cycle with rotations ({pf.cycle_frames} frames)", rounds(cycle, 10, 4 * args.repeat), 1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
