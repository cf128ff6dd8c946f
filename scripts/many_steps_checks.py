"""Can the directed walks be walked? Sliding, ground and swing-path checks of item 4 (issue 21).

First each clip's own fitted walk (the paper's model, fitted by least squares as below and by the
paper's simulated annealing with ``walkfit fit``'s defaults, seed 0), walked at its own speed on
its own skeleton. Then, for every ordered pair of recordings of one performer among the CMU
walking clips (07_01, 07_05, 07_12; 08_01, 08_04, 08_07): the source is fitted by least squares
(the paper's model, 1500 evaluations, or all seven extensions, 3000), directed to the target's
speed on the target's skeleton (:func:`walkfit.directing.adapt_walk`), and walked for
``--cycles`` cycles (:func:`walkfit.directing.directed_walk`). Each walk is walked once as it is
and once with its swing cleaned (:func:`walkfit.directing.clean_swing`). Prints
:func:`walkfit.directing.check_walk`'s measurements of both, and the objective (eq. 1-2) of
each against the clip or the target:

* slide: the stance foot's largest horizontal speed over its stance frames (cm/s);
* lowest: the lowest ankle, midtarsal or toe base (cm; negative is below the ground);
* peak turn: the swing ankle's turn at the peak, where its two curves meet (degrees);
* max turn: its largest turn from one frame to the next (degrees);
* back: its largest step backwards (cm); loops: where its path crosses itself.

Last, the seconds the Direct page's fit on the spot takes (least squares, ``--here-evaluations``).

Usage::

    python scripts/many_steps_checks.py [--model paper|all|both] [--cycles 4]
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import pandas as pd

from walkfit.directing import (
    WalkRequest,
    adapt_walk,
    cleaning_checks,
    directed_walk_checks,
    performer_recordings,
    walk_gait,
)
from walkfit.fitting import WalkObjective, anneal, fit_least_squares
from walkfit.mocap import resolve_clip
from walkfit.walk import ModelSpec

REPO = Path(__file__).resolve().parents[1]

#: The models and the least-squares budget each is fitted with (issue 21's measurement).
MODELS = {"paper": (ModelSpec(), 1500), "all": (ModelSpec("all"), 3000)}
COLUMNS = {"stance_slide_cm_s": "slide", "lowest_foot_cm": "lowest", "peak_turn_deg": "peak turn",
           "max_turn_deg": "max turn", "backward_cm": "back", "loops": "loops", "objective": "f"}


CLIPS = tuple(name for performer in ("07_01", "08_01") for name in performer_recordings(performer))


def _row(row: dict) -> dict:
    return {COLUMNS[k]: v for k, v in row.items() if k in COLUMNS}


def own_fits_table(refs, cycles: int) -> pd.DataFrame:
    """One row per (clip, fit, version): each clip's fitted walk (the paper's model) on its clip."""
    model, budget = MODELS["paper"]
    rows = []
    for name, ref in refs.items():
        objective = WalkObjective(ref, model=model)
        x0 = objective.default_vector()
        fits = {"least squares": fit_least_squares(objective, x0, max_nfev=budget, seed=0).x,
                "annealing": anneal(objective, x0, seed=0).x}
        for fit, x in fits.items():
            checks = cleaning_checks(x, model, ref.phase_frames, ref.skeleton, ref.frame_rate, cycles,
                                     objective)
            rows.extend({"clip": name, "fit": fit, "walk": version, **_row(row)}
                        for version, row in checks.items())
    return pd.DataFrame(rows)


def fit_seconds_table(refs, evaluations: int) -> pd.DataFrame:
    """Seconds of the Direct page's fit on the spot (least squares, `evaluations`) per clip and
    model, with one BLAS thread (as the page runs it) and with the BLAS library's own threads."""
    from threadpoolctl import threadpool_limits

    rows = []
    for name, ref in refs.items():
        for model_name, (model, _) in MODELS.items():
            objective = WalkObjective(ref, model=model)
            row = {"clip": name, "model": model_name}
            for label, limit in (("one thread (s)", 1), ("BLAS threads (s)", None)):
                with threadpool_limits(limits=limit):
                    start = time.perf_counter()
                    result = fit_least_squares(objective, objective.default_vector(), max_nfev=evaluations,
                                               seed=0)
                    row[label] = time.perf_counter() - start
            rows.append({**row, "f": result.fun})
    return pd.DataFrame(rows)


def checks_table(refs, models, cycles: int) -> pd.DataFrame:
    """One row per (model, source, target, version): the measurements named in COLUMNS."""
    clips = list(refs)
    rows = []
    for model_name in models:
        model, budget = MODELS[model_name]
        for source in clips:
            objective = WalkObjective(refs[source], model=model)
            fitted = fit_least_squares(objective, objective.default_vector(), max_nfev=budget, seed=0).x
            for target in performer_recordings(source):
                if target == source:
                    continue
                request = WalkRequest(walk_gait(refs[target]).speed)
                adapted = adapt_walk(fitted, request, refs[source], model=model,
                                     skeleton=refs[target].skeleton)
                for version, row in directed_walk_checks(adapted, refs[target], cycles).items():
                    rows.append({"model": model_name, "pair": f"{source} -> {target}",
                                 "speed": request.speed, "walk": version, **_row(row)})
    return pd.DataFrame(rows)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", choices=("paper", "all", "both"), default="both")
    parser.add_argument("--cycles", type=int, default=4, help="gait cycles walked (default 4)")
    parser.add_argument("--here-evaluations", type=int, default=500,
                        help="evaluations of the Direct page's fit on the spot, timed (default 500)")
    args = parser.parse_args(argv)
    models = list(MODELS) if args.model == "both" else [args.model]
    refs = {name: resolve_clip(name) for name in CLIPS}
    own = own_fits_table(refs, args.cycles)
    table = checks_table(refs, models, args.cycles)
    with pd.option_context("display.width", 160, "display.max_rows", 200,
                           "display.float_format", "{:.3g}".format):
        print("each clip's fitted walk on its own clip (the paper's model):")
        print(own.to_string(index=False))
        print("\nthe directed walks, source -> target's speed, on the target's skeleton:")
        print(table.to_string(index=False))
        seconds = fit_seconds_table(refs, args.here_evaluations)
        print(f"\nthe Direct page's fit on the spot: least squares, {args.here_evaluations} evaluations "
              f"(seconds; load average {os.getloadavg()[0]:.1f}):")
        print(seconds.to_string(index=False))
        print("\nworst over the pairs:")
        worst = table.groupby(["model", "walk"]).agg(
            slide=("slide", "max"), lowest=("lowest", "min"), peak_turn=("peak turn", "max"),
            max_turn=("max turn", "max"), back=("back", "max"), loops=("loops", "sum"),
            f_median=("f", "median"))
        print(worst.to_string())
    return 0


if __name__ == "__main__":
    sys.exit(main())
