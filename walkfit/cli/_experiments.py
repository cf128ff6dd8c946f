"""``walkfit table2`` and ``walkfit compare``: the paper's experiments.

``table2`` runs the Table 2 grid (clips x local search x schedule x runs) and prints the per-cell
table as Markdown; ``--csv``/``--markdown`` write it, ``--runs-csv`` writes the per-run table with
the seed of every run. ``--jobs N`` uses N processes, ``--scheduler ADDRESS`` a Dask cluster.

``compare`` runs the peers (walkfit's least squares and SA, CMA-ES and NGOpt when installed,
scipy's optimisers) on the same objective with the same evaluation budget and prints their table.

``race`` runs every method on every walking clip with several seeds and budgets up to 30,000
evaluations, and writes the anytime curves, the time to 1 % and 0.1 % of the best known and their
figures (:mod:`walkfit.experiments._race`).

Both show a tqdm progress bar on stderr (:class:`walkfit._progress.TerminalProgress`), except with
``--quiet`` or when stderr is not a terminal.

Clips are names in ``--clip-dir`` (default ``$WALKFIT_MOCAP_DIR`` or ``../shared/mocap/cmu``),
paths to ``.bvh``/``.amc`` files, folders, or ``synthetic`` / ``synthetic:K``.
"""
from __future__ import annotations

import functools
import shlex
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

from walkfit._progress import TerminalProgress
from walkfit.cli._arguments import number
from walkfit.errors import InputError
from walkfit.experiments._figure_runs import t0_c_grid
from walkfit.experiments._peers import PEERS, available_peers, compare_peers, summarise_peers
from walkfit.experiments._race import RaceResult, replace_methods, run_race
from walkfit.experiments._stored import write_results
from walkfit.experiments._table2 import (
    PAPER_TABLE2_SCHEDULES,
    beside_paper,
    make_objective,
    markdown_table,
    resolve_references,
    run_table2,
)
from walkfit.fitting import WalkObjective
from walkfit.fitting._neighbours import DEFAULT_NEIGHBOUR, NEIGHBOURS
from walkfit.fitting._objective import REACH_MODES
from walkfit.fitting._schedules import SCHEDULES
from walkfit.mocap._destinations import check_destination, write_atomic
from walkfit.plotting import write_race_figures

__all__ = ["register", "run_table2_command", "run_compare_command", "run_race_command",
           "run_t0c_command", "t0c_pivot"]


_positive_int = number(int, at_least=1)
#: The repository's best known objectives (scripts/best_known.py writes them).
_DEFAULT_BEST_KNOWN = Path(__file__).resolve().parents[2] / "data" / "best_known.json"
_c_value = number(float, above=0, keywords=("auto",))


def _add_common(p):

    p.add_argument("--clips", nargs="+", metavar="CLIP",
                   help="clip names, files, folders or synthetic[:K] "
                        "(default: 07_01 07_05 07_12 08_07)")
    p.add_argument("--clip-dir", metavar="DIR", help="folder for clip names")
    p.add_argument("--seed", type=int, default=0, help="master seed (default 0)")
    p.add_argument("--jobs", type=_positive_int, default=1, help="worker processes (default 1)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on this Dask scheduler (e.g. tcp://127.0.0.1:8786)")
    p.add_argument("--csv", metavar="PATH", help="write the table as CSV")
    p.add_argument("--markdown", metavar="PATH", help="write the table as Markdown")
    p.add_argument("--quiet", action="store_true",
                   help="no progress bar (there is none either when stderr is not a terminal)")
    p.add_argument("--reach", choices=REACH_MODES, default=REACH_MODES[0],
                   help="how a clamped reach enters the objective: 'continuous' (default: the "
                        "clamped pose plus a penalty growing from 0 with the clamped length) or "
                        "'penalty' (the cliff: 1e6 + f)")


def register(subparsers) -> None:
    """Add the ``table2`` and ``compare`` subcommands."""

    p = subparsers.add_parser(
        "table2", help="reproduce the paper's Table 2",
        description="Run the Table 2 grid: clips x local search x cooling schedule x runs.")
    _add_common(p)
    p.add_argument("--runs", type=_positive_int, default=10, help="runs per cell (default 10)")
    p.add_argument("--iterations", type=_positive_int, default=1000,
                   help="iterations per run, local search included (default 1000)")
    p.add_argument("--schedules", nargs="+", choices=SCHEDULES, default=list(PAPER_TABLE2_SCHEDULES),
                   help="cooling schedules (default: cos power linear)")
    p.add_argument("--local-search", choices=("both", "yes", "no"), default="both",
                   help="with local search, without, or both (default)")
    p.add_argument("--t0", type=float, help="start temperature (default: anneal's, 400)")
    p.add_argument("--c", type=_c_value, default="auto",
                   help="acceptance constant C, or 'auto' (default) to calibrate it per clip so "
                        "that a median uphill move is accepted with probability 0.5 at T0")
    p.add_argument("--neighbour", choices=NEIGHBOURS, default=DEFAULT_NEIGHBOUR,
                   help="simulated annealing's random neighbour: 'mixed' (default: half the moves "
                        "change one attribute, half change all at once) or 'one-attribute' "
                        "(always one); also used to calibrate C")
    p.add_argument("--window", type=_positive_int, default=200,
                   help="convergence window in iterations (default 200)")
    group = p.add_mutually_exclusive_group()
    group.add_argument("--tol", type=float, help="absolute convergence tolerance")
    group.add_argument("--rtol", type=float,
                       help="relative convergence tolerance (default: convergence()'s, 0.002)")
    p.add_argument("--window-inside", action="store_true",
                   help="the whole convergence window must lie inside the run (a run of N "
                        "iterations cannot converge after N - window); default: the window may run "
                        "past the last iteration, as the paper's numbers imply")
    p.add_argument("--runs-csv", metavar="PATH", help="write the per-run table (with seeds) as CSV")
    _add_out(p, "table.csv, runs.csv and table2.json")
    p.add_argument("--beside-paper", metavar="PATH",
                   help="also write our cells beside the paper's Table 2 as Markdown "
                        "(cells of the four default styles only)")
    p.set_defaults(func=run_table2_command)

    q = subparsers.add_parser(
        "compare", help="compare with other optimisers on the same budget",
        description="Run scipy's optimisers, CMA-ES (when installed) and walkfit's SA on the same "
                    "objective with the same evaluation budget.")
    _add_common(q)
    q.add_argument("--budget", type=_positive_int, default=1000,
                   help="objective evaluations per run (default 1000, about what one Table 2 run uses)")
    q.add_argument("--seeds", type=_positive_int, default=5, help="runs per optimiser (default 5)")
    q.add_argument("--optimisers", nargs="+", choices=PEERS, metavar="NAME",
                   help=f"peers to run (default: all available of {', '.join(PEERS)})")
    q.add_argument("--runs-csv", metavar="PATH", help="write the per-run table as CSV")
    _add_out(q, "table.csv, runs.csv and compare.json")
    q.set_defaults(func=run_compare_command)
    _register_race(subparsers, PEERS)
    _register_t0c(subparsers, SCHEDULES, NEIGHBOURS)


def _register_t0c(subparsers, schedules, neighbours) -> None:

    g = subparsers.add_parser(
        "t0c", help="the T0 x C grid of the paper's Fig. 11",
        description="Anneal one clip over a grid of start temperatures T0 and constants C, a few "
                    "runs per pair and schedule, and print the mean final objective per pair.")
    g.add_argument("--clip", default="07_01", help="clip name, file or synthetic[:K] (default 07_01)")
    g.add_argument("--clip-dir", metavar="DIR", help="folder for clip names")
    g.add_argument("--t0", nargs="+", type=number(float, above=0), default=[100.0, 400.0, 1000.0],
                   help="start temperatures (default 100 400 1000)")
    g.add_argument("--c", nargs="+", type=number(float, above=0),
                   default=[2.0, 20.0, 200.0, 2000.0, 20000.0],
                   help="values of C (default 2 20 200 2000 20000)")
    g.add_argument("--schedules", nargs="+", choices=schedules, default=["power", "linear"],
                   help="cooling schedules (default: power linear)")
    g.add_argument("--runs", type=_positive_int, default=3, help="runs per pair (default 3)")
    g.add_argument("--iterations", type=_positive_int, default=1000,
                   help="iterations per run (default 1000)")
    g.add_argument("--neighbour", choices=neighbours, default=None,
                   help="simulated annealing's random neighbour (default: anneal's, 'mixed')")
    g.add_argument("--seed", type=int, default=0, help="master seed (default 0)")
    g.add_argument("--reach", choices=REACH_MODES, default=REACH_MODES[0],
                   help="how a clamped reach enters the objective (default continuous)")
    g.add_argument("--quiet", action="store_true",
                   help="no progress bar (there is none either when stderr is not a terminal)")
    _add_out(g, "grid.csv and t0c.json")
    g.set_defaults(func=run_t0c_command)


def _add_out(parser, files) -> None:
    parser.add_argument("--out", metavar="DIR",
                        help=f"also store the results in DIR ({files}: the tables, the settings, the "
                             "command, the commit and the date), as the app's Experiments page reads "
                             "them from data/")


def _record(args) -> dict:
    """What a stored result records of the command that made it."""
    return {"command": "walkfit " + shlex.join(sys.argv[1:]) if sys.argv[1:2] == [args.command]
            else f"walkfit {args.command}",
            "date": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "reach": getattr(args, "reach", None)}


def _register_race(subparsers, peers) -> None:
    r = subparsers.add_parser(
        "race", help="anytime curves of walkfit's methods and the tuned peers",
        description="Run every method on every walking clip (seeds x budgets) and write the "
                    "best-so-far curves against evaluations and wall time, the time to 1 %% and "
                    "0.1 %% of the best known, and their figures.")
    r.add_argument("--clips", nargs="+", metavar="CLIP",
                   help="clip names, files or folders (default: every walking clip of the clip "
                        "folder, the stylised 131_* trials left out)")
    r.add_argument("--clip-dir", metavar="DIR", help="folder for clip names")
    r.add_argument("--methods", nargs="+", choices=peers, metavar="NAME",
                   help=f"methods to run (default: all available of {', '.join(peers)})")
    r.add_argument("--seeds", type=_positive_int, default=5, help="seeds per method (default 5)")
    r.add_argument("--max-budget", type=number(int, at_least=4), default=30000,
                   help="evaluations of the longest run (default 30000)")
    r.add_argument("--seed", type=int, default=0, help="master seed (default 0)")
    r.add_argument("--jobs", type=_positive_int, default=1, help="worker processes (default 1)")
    r.add_argument("--out", metavar="DIR", default="race",
                   help="folder for the CSV tables, the figures and race.json (default ./race)")
    r.add_argument("--best-known", metavar="JSON", default=str(_DEFAULT_BEST_KNOWN),
                   help="best known objectives (default: the repository's data/best_known.json)")
    r.add_argument("--tables-only", action="store_true",
                   help="run nothing: derive the tables and figures again from the race stored "
                        "in --out (e.g. after the best known objectives changed)")
    r.add_argument("--update", action="store_true",
                   help="run only --methods and put their rows in place of those methods' rows "
                        "of the race stored in --out (the other methods' rows are kept; race.json "
                        "records the sitting of each method's rows)")
    r.add_argument("--quiet", action="store_true",
                   help="no progress bar (there is none either when stderr is not a terminal)")
    r.set_defaults(func=run_race_command)


def _write(args, table, markdown_text, runs):

    if args.csv:
        write_atomic(args.csv, table.to_csv(index=False), "--csv")
    if args.markdown:
        write_atomic(args.markdown, markdown_text + "\n", "--markdown")
    if getattr(args, "runs_csv", None):
        write_atomic(args.runs_csv, runs.to_csv(index=False), "--runs-csv")


def objective_factory(args):
    """The objective of ``--reach`` (a picklable factory ``reference -> WalkObjective``)."""

    return functools.partial(WalkObjective, reach=args.reach)


def check_output_files(args) -> None:
    """The file options a command writes after its runs (``--csv``, ``--markdown``,
    ``--runs-csv``, ``--beside-paper``), checked before the runs
    (:func:`walkfit.mocap._destinations.check_destination`), so no result is lost to a bad path."""

    for option in ("csv", "markdown", "runs_csv", "beside_paper"):
        path = getattr(args, option, None)
        if path:
            check_destination(path, f"--{option.replace('_', '-')}")


def run_table2_command(args) -> int:
    """``walkfit table2``."""

    check_output_files(args)

    local_search = {"both": (True, False), "yes": (True,), "no": (False,)}[args.local_search]
    try:
        with TerminalProgress("table2", quiet=args.quiet) as progress:
            result = run_table2(
                args.clips, runs=args.runs, iterations=args.iterations,
                schedules=tuple(args.schedules), local_search=local_search, t0=args.t0, c=args.c,
                seed=args.seed, window=args.window, tol=args.tol, rtol=args.rtol,
                neighbour=args.neighbour, truncate_window=not args.window_inside, jobs=args.jobs,
                scheduler=args.scheduler, clip_dir=args.clip_dir, progress=progress,
                objective_factory=objective_factory(args),
            )
    except ValueError as exc:
        print(f"walkfit table2: error: {exc}", file=sys.stderr)
        return 2
    text = result.to_markdown()
    _write(args, result.table, text, result.runs)
    if args.out:
        result.write(args.out, **_record(args))
    print(text)
    if args.beside_paper:

        side = markdown_table(beside_paper(result.table))
        write_atomic(args.beside_paper, side + "\n", "--beside-paper")
        print("\nbeside the paper's Table 2:\n" + side)
    n_runs = len(result.runs)
    cs = result.runs.groupby("clip", sort=False)[["t0", "c"]].first()
    print("\nT0 and C per clip: " + ", ".join(f"{clip} T0={row.t0:g} C={row.c:.4g}"
                                            for clip, row in cs.iterrows())
          + f"; neighbour {result.settings['neighbour']}")
    print(f"{n_runs} runs x {args.iterations} iterations in {result.wall:.1f} s wall "
          f"(jobs={args.jobs}{', scheduler=' + args.scheduler if args.scheduler else ''}, "
          f"seed={args.seed})")
    return 0


def run_compare_command(args) -> int:
    """``walkfit compare``."""

    check_output_files(args)
    start = time.perf_counter()
    try:
        with TerminalProgress("compare", unit="run", quiet=args.quiet) as progress:
            runs = compare_peers(args.clips, budget=args.budget, seeds=args.seeds,
                                 optimisers=args.optimisers, seed=args.seed, jobs=args.jobs,
                                 scheduler=args.scheduler, progress=progress,
                                 clip_dir=args.clip_dir, objective_factory=objective_factory(args))
    except ValueError as exc:
        print(f"walkfit compare: error: {exc}", file=sys.stderr)
        return 2
    table = summarise_peers(runs)
    text = markdown_table(table)
    _write(args, table, text, runs)
    if args.out:

        write_results(args.out, {"table.csv": table, "runs.csv": runs}, "compare.json",
                      {"settings": {"budget": args.budget, "seeds": args.seeds, "seed": args.seed,
                                    "clips": sorted(runs["clip"].unique().tolist())},
                       "wall_seconds": round(time.perf_counter() - start, 1), **_record(args)})
    print(text)

    if "cma_es" not in available_peers():
        print("\nnote: cma_es left out: the optional package 'cma' is not installed")
    print(f"\n{len(runs)} runs of {args.budget} evaluations in {time.perf_counter() - start:.1f} s wall")
    return 0


def _race_result(args):
    """The race: run now, or (``--tables-only``) the one stored in ``--out``."""

    if args.tables_only:
        return RaceResult.read(args.out)
    if args.update and not args.methods:
        raise InputError("--update needs --methods: the methods whose rows are run again")
    stored = RaceResult.read(args.out) if args.update else None
    start = time.perf_counter()
    with TerminalProgress("race", unit="run", quiet=args.quiet) as progress:
        result = run_race(args.clips, methods=args.methods, seeds=args.seeds,
                          max_budget=args.max_budget, seed=args.seed, jobs=args.jobs,
                          progress=progress, clip_dir=args.clip_dir)
    result.settings.update({"command": "walkfit race " + shlex.join(sys.argv[2:]),
                            "date": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
                            "wall_seconds": round(time.perf_counter() - start, 1)})
    if stored is not None:
        result = replace_methods(stored, result)
    result.write(args.out)
    return result


def run_race_command(args) -> int:
    """``walkfit race``."""
    from walkfit.experiments._race import (
        best_known_values,
        budget_table,
        race_tables,
        speed_ratios,
        stored_best_known,
        walkfit_against_peers,
        write_race_tables,
    )

    start = time.perf_counter()
    try:
        result = _race_result(args)
    except ValueError as exc:
        print(f"walkfit race: error: {exc}", file=sys.stderr)
        return 2
    best_known = best_known_values(result, stored_best_known(args.best_known))
    tables = race_tables(result, best_known)
    paths = {**write_race_tables(result, args.out, best_known, tables),
             **write_race_figures(tables, args.out)}
    curves, targets = tables["curves"], tables["targets"]
    at_budgets = (100 * budget_table(curves)).reset_index()
    at_budgets.columns = [str(c) for c in at_budgets.columns]
    print("median excess over the best known (%), by budget:\n"
          + markdown_table(at_budgets, floatfmt=".3g"))
    print("\nwalkfit's best method against the best tuned peer, median over seeds:\n"
          + markdown_table(walkfit_against_peers(curves), ".6g"))
    print("\ntime to 1 % and 0.1 % of the best known (median over seeds):\n"
          + markdown_table(targets))
    print("\nwalkfit's fastest method against the fastest peer, to 1 %:\n"
          + markdown_table(speed_ratios(targets)))
    print(f"\n{len(result.runs)} runs; {time.perf_counter() - start:.1f} s wall; written to "
          f"{args.out} ({', '.join(p.name for p in paths.values())})")
    return 0


def t0c_pivot(grid):
    """The mean final objective per schedule and T0 (rows) and C (columns) of a T0 x C grid."""
    return grid.pivot_table(index=["schedule", "t0"], columns="c", values="final_value",
                            aggfunc="mean").reset_index()


def run_t0c_command(args) -> int:
    """``walkfit t0c``."""
    import pandas as pd


    start = time.perf_counter()
    try:
        reference = resolve_references([args.clip], args.clip_dir)[0]
        objective = make_objective(reference, objective_factory(args))
        x0 = objective.default_vector()
        frames = []
        with TerminalProgress("t0c", unit="pair", quiet=args.quiet) as progress:
            for schedule in args.schedules:
                grid = t0_c_grid(objective, x0, args.t0, args.c, runs=args.runs,
                                 iterations=args.iterations, schedule=schedule,
                                 neighbour=args.neighbour, seed=args.seed, progress=progress)
                frames.append(grid.assign(schedule=schedule))
    except ValueError as exc:
        print(f"walkfit t0c: error: {exc}", file=sys.stderr)
        return 2
    grid = pd.concat(frames, ignore_index=True)
    grid.insert(0, "clip", reference.name)
    table = t0c_pivot(grid)
    table.columns = [f"C = {c:g}" if isinstance(c, float) else c for c in table.columns]
    print(f"mean final objective of {args.runs} runs on {reference.name} "
          f"(start {float(objective(x0[None, :])[0]):.4g}):\n" + markdown_table(table))
    wall = time.perf_counter() - start
    if args.out:

        write_results(args.out, {"grid.csv": grid}, "t0c.json",
                      {"settings": {k: getattr(args, k) for k in
                                    ("clip", "t0", "c", "schedules", "runs", "iterations",
                                     "neighbour", "seed")},
                       "wall_seconds": round(wall, 1), **_record(args)})
    print(f"\n{len(grid)} runs x {args.iterations} iterations in {wall:.1f} s wall")
    return 0
