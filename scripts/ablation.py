"""The ablation table: every walking clip fitted by the paper's model, by the paper's model plus
each extension alone, and by the paper's model plus all of them.

For each clip (``walkfit.mocap.cmu.WALKING_TRIALS``, read from ``../shared/mocap/cmu``) and model,
a multi-start search for the best objective (eq. 1-2, ``walkfit.fitting.WalkObjective`` with ``model=``):

1. starts: the paper model's best vector for the clip (the first row's, every extension neutral),
   the default attributes, and random vectors within 3 neighbour steps of the paper's best; for
   the model with every extension also the components each extension found alone;
2. ``--chains`` annealing chains of ``--iterations`` iterations from these starts, batched
   (``anneal_chains``: hill climbing, then simulated annealing, power schedule, T0 = 400,
   C = 2000, the 'mixed' neighbour, the model's neighbour steps);
3. polishing hill climbs from the best vector with the steps divided by 4, then by 16;
4. a confirmation: ``--confirm`` more annealing chains from the polished vector with other seeds
   (the ``confirm gain`` column: how much lower they ended, 0 when they found nothing better).

Prints one row per (clip, model): the best objective, its drop below the paper model's, the RMS
error per joint group (cm, root relative, over the sampled frames), and writes the best vectors to
``--json`` (default ``data/extended_fits.json``, with each clip's ``ReferenceWalk.fingerprint``;
the app's "What the model misses" page and notebook 05 start from them).

Usage::

    python scripts/ablation.py [--clips 07_01 ...] [--models paper arm_lag ... all]
        [--chains 12] [--iterations 6000] [--confirm 4] [--seed 2026] [--markdown] [--json PATH]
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
import pandas as pd

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from walkfit.clips import resolve_clip  # noqa: E402
from walkfit.experiments.table2 import markdown_table  # noqa: E402
from walkfit.extensions import EXTENSIONS, ModelSpec  # noqa: E402
from walkfit.fitting import anneal_chains, hill_climb  # noqa: E402
from walkfit.fitting.objective import WalkObjective  # noqa: E402
from walkfit.mocap.cmu import WALKING_TRIALS  # noqa: E402

MODELS = ("paper",) + tuple(e.name for e in EXTENSIONS) + ("all",)


def model_of(name: str) -> ModelSpec:
    return ModelSpec() if name == "paper" else ModelSpec(name)


def search(objective: WalkObjective, starts: np.ndarray, chains: int, iterations: int,
           confirm: int, seed: int):
    """The best vector of a multi-start search, and the confirmation's gain (see the docstring)."""
    rng = np.random.default_rng(seed)
    x_start = starts[0]
    spread = [np.clip(x_start + rng.uniform(-3.0, 3.0, x_start.shape) * objective.steps,
                      objective.lower, objective.upper) for _ in range(max(chains - len(starts), 0))]
    x0 = np.concatenate([starts, np.array(spread).reshape(-1, objective.model.dim)])
    runs = anneal_chains(objective, x0, seeds=[seed * 1000 + k for k in range(len(x0))],
                         iterations=iterations, steps=objective.steps)
    best = min(runs, key=lambda r: r.fun)
    x, fun = best.x, best.fun
    for divisor in (4.0, 16.0):
        polish = hill_climb(objective, x, steps=objective.steps / divisor, sweeps=20)
        if polish.fun < fun:
            x, fun = polish.x, polish.fun
    gain = 0.0
    if confirm:
        checks = anneal_chains(objective, x, seeds=[seed * 1000 + 500 + k for k in range(confirm)],
                               iterations=iterations // 2, steps=objective.steps / 4)
        check = min(checks, key=lambda r: r.fun)
        if check.fun < fun:
            gain = (fun - check.fun) / fun
            x, fun = check.x, check.fun
    return x, float(fun), gain


def clip_rows(clip: str, models, args) -> tuple[list, dict]:
    reference = resolve_clip(clip)
    rows, vectors = [], {"fingerprint": reference.fingerprint}
    paper_x = paper_fun = None
    alone = {}
    for name in ("paper",) + tuple(m for m in models if m != "paper"):
        model = model_of(name)
        f = WalkObjective(reference, model=model)
        start = f.default_vector()
        starts = [start]
        if paper_x is not None:
            first = start.copy()
            first[:14] = paper_x
            starts.insert(0, first)
            if name == "all":
                combined = first.copy()
                for component, value in alone.items():
                    combined[model.names.index(component)] = value
                starts.insert(1, combined)
        t = time.perf_counter()
        x, fun, gain = search(f, np.array(starts), args.chains, args.iterations, args.confirm, args.seed)
        if name == "paper":
            paper_x, paper_fun = x[:14], fun
        else:
            alone.update({n: v for n, v in zip(model.names[14:], x[14:]) if name != "all"})
        vectors[name] = {"objective": fun, "vector": dict(zip(model.names, map(float, x)))}
        if name in models:
            rms = f.rms_cm(x)
            rows.append({"clip": clip, "model": name, "objective (m²)": fun,
                         "drop below paper": f"{100 * (1 - fun / paper_fun):.1f} %",
                         **{f"{g} (cm)": float(rms[g]) for g in rms.index},
                         "confirm gain": f"{100 * gain:.2f} %", "seconds": time.perf_counter() - t})
            print(pd.DataFrame(rows[-1:]).to_string(index=False, header=len(rows) == 1), flush=True)
    return rows, vectors


def git_commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO, capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clips", nargs="+", default=list(WALKING_TRIALS))
    parser.add_argument("--models", nargs="+", default=list(MODELS), choices=MODELS)
    parser.add_argument("--chains", type=int, default=12)
    parser.add_argument("--iterations", type=int, default=6000)
    parser.add_argument("--confirm", type=int, default=4, help="confirming annealing chains (0: none)")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--markdown", action="store_true", help="print the table as Markdown at the end")
    parser.add_argument("--json", type=Path, default=REPO / "data" / "extended_fits.json",
                        help="where to write the best vectors (merged into what is there)")
    args = parser.parse_args(argv)
    if args.chains < 1 or args.iterations < 2 or args.confirm < 0:
        parser.error("--chains >= 1, --iterations >= 2 and --confirm >= 0")
    rows, fits = [], {}
    for clip in args.clips:
        clip_table, vectors = clip_rows(clip, args.models, args)
        rows += clip_table
        fits[clip] = vectors
    stored = json.loads(args.json.read_text()) if args.json.is_file() else {"clips": {}}
    stored["clips"].update(fits)
    arguments = argv if argv is not None else sys.argv[1:]
    stored.update({"command": "python scripts/ablation.py " + " ".join(arguments),
                   "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
                   "git_commit": git_commit()})
    args.json.write_text(json.dumps(stored, indent=1) + "\n")
    if args.markdown:
        print(markdown_table(pd.DataFrame(rows).drop(columns="seconds"), floatfmt=".3g"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
