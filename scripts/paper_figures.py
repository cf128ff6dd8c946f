"""The numbers behind the paper's Fig. 9 (the effect of C), Fig. 10 (local search) and Fig. 12.

    python scripts/paper_figures.py fig9  [--clips 07_01 08_07] [--seeds 5]
    python scripts/paper_figures.py fig10 [--clips 07_01 08_07] [--seeds 5]
    python scripts/paper_figures.py fig12 [--clips 07_01 08_07]

Each prints Markdown tables, once with walkfit's Table 2 settings (C calibrated per clip, the
'mixed' neighbour) and once with the paper's literal ones (C = 2000, the one-attribute
neighbour). Every run anneals 1000 iterations with the power schedule at T0 = 400 from the
default attributes; seeds are the master seeds 0..N-1 of :func:`walkfit.experiments.derive_seed`
(medians over them).

* ``fig9``: :func:`~walkfit.experiments._c_runs` without local search for C = 200, 2000,
  the calibrated C and 20000: final objective, uphill moves accepted, how far the curve climbs in
  all (the sum of its rises, m²) and the convergence point (relative tolerance 0.2 %, 200
  iterations; the window may run past the end, and how many runs converge with it inside).
* ``fig10``: :func:`~walkfit.experiments._local_search_runs`: the local search's length and
  the value where it ends, the final objective and the convergence point, with and without it.
* ``fig12``: :func:`~walkfit.experiments._fitted_walk_measures` for the default attributes,
  the seed-0 fit with local search under each setting and the best known vector of
  ``data/best_known.json``; the figure itself is
  :func:`~walkfit.experiments._fig12_fitted_walk` (``--html DIR`` writes it per clip).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from walkfit.experiments import (
    c_runs,
    calibrated_c,
    convergence_point,
    fitted_walk_measures,
    local_search_runs,
    markdown_table,
    resolve_references,
)
from walkfit.fitting import WalkObjective, anneal
from walkfit.plotting import fig12_fitted_walk
from walkfit.walk import VECTOR_NAMES

REPO = Path(__file__).resolve().parents[1]

#: The two settings every table is printed for: label -> (C or 'auto', neighbour).
SETTINGS = {"walkfit (calibrated C, mixed)": ("auto", "mixed"),
            "paper (C = 2000, one-attribute)": (2000.0, "one-attribute")}


def _c_of(c, reference, neighbour) -> float:
    return calibrated_c(reference, neighbour=neighbour) if c == "auto" else float(c)


def _curve_numbers(result) -> dict:
    """Final value, uphill moves accepted, total rise and the convergence points of one run."""
    trace = result.trace
    current = trace["current"].to_numpy(dtype=float)
    annealing = (trace["phase"] == "sa").to_numpy()
    uphill = annealing & (trace["delta"].to_numpy(dtype=float) > 0) & trace["accepted"].to_numpy(bool)
    iterations, _ = convergence_point(current, truncate=True)
    inside, _ = convergence_point(current, truncate=False)
    return {"final": current[-1], "uphill_accepted": int(uphill.sum()),
            "total_rise": float(np.clip(np.diff(current), 0, None).sum()),
            "iterations_to_converge": iterations, "converged_inside": int(np.isfinite(inside))}


def _summary(rows, keys) -> pd.DataFrame:
    frame = pd.DataFrame(rows)
    sums = frame.groupby(keys, sort=False)["converged_inside"].sum()
    medians = frame.drop(columns="converged_inside").groupby(keys, sort=False).median()
    medians["converged_inside"] = [f"{int(n)}/{len(frame) // len(sums)}" for n in sums]
    return medians.reset_index()


def fig9(references, seeds) -> pd.DataFrame:
    rows = []
    for neighbour in (setting[1] for setting in SETTINGS.values()):
        for ref in references:
            objective = WalkObjective(ref)
            x0 = objective.default_vector()
            calibrated = _c_of("auto", ref, neighbour)
            cs = sorted((200.0, 2000.0, calibrated, 20000.0))
            for seed in range(seeds):
                runs = c_runs(objective, x0, cs, schedule="power", neighbour=neighbour,
                                      seed=seed)
                for c_value, result in zip(cs, runs.values()):
                    rows.append({"neighbour": neighbour, "clip": ref.name,
                                 "C": round(c_value), **_curve_numbers(result)})
    return _summary(rows, ["neighbour", "clip", "C"])


def fig10(references, seeds) -> pd.DataFrame:
    rows = []
    for label, (c, neighbour) in SETTINGS.items():
        for ref in references:
            objective = WalkObjective(ref)
            x0 = objective.default_vector()
            c_value = _c_of(c, ref, neighbour)
            for seed in range(seeds):
                runs = local_search_runs(objective, x0, schedule="power", c=c_value,
                                                 neighbour=neighbour, seed=seed)
                for run_label, result in runs.items():
                    current = result.trace["current"].to_numpy(dtype=float)
                    n_local = int(result.n_local)
                    rows.append({"settings": label, "clip": ref.name, "run": run_label,
                                 "local_iterations": n_local,
                                 "value_after_local": current[n_local - 1] if n_local else np.nan,
                                 **_curve_numbers(result)})
    return _summary(rows, ["settings", "clip", "run"]).drop(columns=["uphill_accepted", "total_rise"])


def fig12(references, html=None) -> dict:
    best_known = json.loads((REPO / "data" / "best_known.json").read_text(encoding="utf-8"))["clips"]
    tables = {}
    for ref in references:
        objective = WalkObjective(ref)
        x0 = objective.default_vector()
        vectors = {"default": x0}
        for label, (c, neighbour) in SETTINGS.items():
            result = anneal(objective, x0, local_search=True, c=_c_of(c, ref, neighbour),
                            neighbour=neighbour, seed=0)
            vectors["fit, " + label.split(" (")[0]] = result.x
        if ref.name in best_known:
            named = best_known[ref.name]["best_vector"]
            vectors["best known"] = np.array([named[name] for name in VECTOR_NAMES], dtype=float)
        tables[ref.name] = fitted_walk_measures(objective, vectors)
        if html is not None:
            Path(html).mkdir(parents=True, exist_ok=True)
            fig12_fitted_walk(ref, vectors["fit, walkfit"]).write_html(
                Path(html) / f"fig12_{ref.name}.html", include_plotlyjs="cdn")
    return tables


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("figure", choices=("fig9", "fig10", "fig12"))
    parser.add_argument("--clips", nargs="+", default=["07_01", "08_07"],
                        help="clip names (default 07_01 08_07)")
    parser.add_argument("--clip-dir", help="folder for clip names")
    parser.add_argument("--seeds", type=int, default=5, help="master seeds 0..N-1 (default 5)")
    parser.add_argument("--html", metavar="DIR", help="fig12: also write the figures here")
    args = parser.parse_args(argv)
    if args.seeds < 1:
        parser.error(f"--seeds must be >= 1, got {args.seeds}")
    references = resolve_references(args.clips, args.clip_dir)
    if args.figure == "fig12":
        for clip, table in fig12(references, args.html).items():
            print(f"\n{clip}:\n" + markdown_table(table, ".4g"))
        return 0
    table = fig9(references, args.seeds) if args.figure == "fig9" else fig10(references, args.seeds)
    print(markdown_table(table, ".4g"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
