"""The best-known objective of each real test clip, by a long multi-start search.

For each clip: 20 starts (the default attributes, then 19 random reachable vectors within 4
neighbour ranges of them) x 10,000 iterations of hill climbing + simulated annealing (power
schedule, T0 = 400, C = 2000), run as batched chains once with each SA neighbour definition
('mixed' and 'one-attribute', so the yardstick does not depend on the default one), then a final
multi-sweep hill climb from the best vector. The result is written to ``data/best_known.json`` with the command, date, settings and
seeds, and is what ``tests/test_real_fits.py`` compares the default 1000-iteration fit against.

Usage::

    python scripts/best_known.py [--clips 07_01 07_05 07_12 08_07] [--starts 20]
        [--iterations 10000] [--seed 2026] [--cmu-dir DIR] [--out data/best_known.json]
"""
from __future__ import annotations

import argparse
import datetime as dt
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from walkfit.attributes import VECTOR_NAMES  # noqa: E402
from walkfit.fitting import WalkObjective, anneal_chains, hill_climb  # noqa: E402
from walkfit.fitting.neighbours import NEIGHBOURS  # noqa: E402
from walkfit.fitting.synthetic import random_hidden_vector  # noqa: E402

CLIPS = ("07_01", "07_05", "07_12", "08_07")


def clip_path(cmu_dir: Path, clip: str) -> Path:
    for ext in (".bvh", ".amc"):
        p = cmu_dir / f"{clip}{ext}"
        if p.is_file():
            return p
    raise SystemExit(f"best_known.py: no {clip}.bvh or {clip}.amc in {cmu_dir}")


def search(path: Path, starts: int, iterations: int, seed: int) -> dict:
    from walkfit.mocap import load_reference

    ref = load_reference(path)
    f = WalkObjective(ref)
    x_default = f.default_vector()
    rng = np.random.default_rng(seed)
    x0 = [x_default] + [random_hidden_vector(ref.skeleton, ref.phase_frames, spread=4.0, seed=rng)
                        for _ in range(starts - 1)]
    seeds = [seed * 1000 + k for k in range(starts)]
    t = time.perf_counter()
    runs = [r for neighbour in NEIGHBOURS
            for r in anneal_chains(f, np.array(x0), seeds=seeds, iterations=iterations,
                                   neighbour=neighbour)]
    best = min(runs, key=lambda r: r.fun)
    polish = hill_climb(f, best.x, sweeps=10)
    wall = time.perf_counter() - t
    final = polish if polish.fun < best.fun else best
    return {
        "file": path.name, "source": ref.source, "frames": int(ref.n_frames),
        "phase_frames": list(ref.phase_frames),
        "default_objective": float(f(x_default)),
        "best_objective": float(final.fun),
        "best_vector": dict(zip(VECTOR_NAMES, map(float, final.x))),
        "best_rms_cm": {k: float(v) for k, v in f.rms_cm(final.x).items()},
        "best_chain": int(runs.index(best) % starts),
        "best_neighbour": best.settings["neighbour"],
        "polished_by_hill_climb": bool(polish.fun < best.fun),
        "chain_objectives": {nb: [float(r.fun) for r in runs if r.settings["neighbour"] == nb]
                             for nb in NEIGHBOURS},
        "seconds": wall,
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--clips", nargs="+", default=list(CLIPS))
    ap.add_argument("--starts", type=int, default=20)
    ap.add_argument("--iterations", type=int, default=10_000)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--cmu-dir", type=Path, default=REPO.parent / "shared" / "mocap" / "cmu")
    ap.add_argument("--out", type=Path, default=REPO / "data" / "best_known.json")
    args = ap.parse_args(argv)
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO, capture_output=True,
                                text=True, check=True).stdout.strip()
        dirty = bool(subprocess.run(["git", "status", "--porcelain", "--", "walkfit"], cwd=REPO,
                                    capture_output=True, text=True, check=True).stdout.strip())
    except (OSError, subprocess.CalledProcessError):
        commit, dirty = None, None
    out = {
        "command": "python scripts/best_known.py " + " ".join(argv if argv is not None
                                                               else sys.argv[1:]),
        "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "git_commit": commit,
        "walkfit_has_uncommitted_changes": dirty,
        "settings": {"starts": args.starts, "iterations": args.iterations, "schedule": "power",
                     "t0": 400.0, "c": 2000.0, "local_search": True, "sampling_period": 12,
                     "weights": "default", "start_spread_neighbour_ranges": 4.0,
                     "final_hill_climb_sweeps": 10, "seed": args.seed,
                     "neighbours": list(NEIGHBOURS),
                     "starts_per_neighbour": args.starts,
                     "chain_seeds": f"seed * 1000 + k, k = 0..{args.starts - 1}"},
        "clips": {},
    }
    for clip in args.clips:
        res = search(clip_path(args.cmu_dir, clip), args.starts, args.iterations, args.seed)
        out["clips"][clip] = res
        print(f"{clip}: default {res['default_objective']:.6g}  best {res['best_objective']:.6g}"
              f"  ankle RMS {res['best_rms_cm']['ankles']:.2f} cm  ({res['seconds']:.1f} s)",
              flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=2) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
