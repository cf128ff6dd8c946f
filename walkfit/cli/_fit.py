"""``python -m walkfit fit`` and ``python -m walkfit bench``: fit a walk, measure the speed.

``fit TARGET`` fits the procedural walk to ``TARGET``, a clip name of :mod:`walkfit.mocap._clips`:
``synthetic`` / ``synthetic:K`` (a synthetic walk with seed K), ``cmu:07_01`` or ``07_01`` (a CMU
trial from the clip folders, the download cache or CMU's site), a ``.bvh``/``.amc`` file, or a
clip in the clip folders (``$WALKFIT_MOCAP_DIR``, else ``../shared/mocap/cmu`` beside the
repository). It prints the objective
before and after, the RMS error per joint group in cm, the iterations to converge, the fitted
attributes and the run's iterations per second (``--json`` for one JSON document instead).
``--method least-squares`` fits by :func:`walkfit.fitting.fit_least_squares` instead of the paper's
annealing; ``--model`` fits the walk model with extensions (:class:`walkfit.walk.ModelSpec`:
``paper``, ``all``, or names such as ``arm_lag,torso_lean``). A long fit shows a tqdm progress bar
on a terminal; ``--quiet`` prints nothing on stderr but errors.

``bench`` prints objective evaluations per second (single vector, batch of 1024) and simulated
annealing iterations per second (single chain) on a synthetic target.
"""
from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np
import pandas as pd

from walkfit._progress import TerminalProgress
from walkfit._validation import check_integer, check_scalar
from walkfit.cli._arguments import number
from walkfit.errors import InputError, OutputError
from walkfit.fitting import WalkObjective, anneal, calibrate_c, fit_least_squares
from walkfit.fitting._least_squares import DEFAULT_MAX_NFEV, MAX_NFEV
from walkfit.fitting._neighbours import DEFAULT_NEIGHBOUR, NEIGHBOURS
from walkfit.fitting._objective import REACH_MODES
from walkfit.fitting._schedules import SCHEDULES
from walkfit.mocap import save_bvh, synthetic_reference
from walkfit.mocap._clips import resolve_clip
from walkfit.mocap._destinations import check_destination
from walkfit.walk._attributes import NEIGHBOUR_STEPS
from walkfit.walk._extensions import EXTENSIONS, ModelSpec
from walkfit.walk._generator import generate_cycle

#: Bounds of ``bench``: a measurement of at most 10 minutes (there are three), a batch whose
#: evaluation peaks near 0.2 GB (65,536 vectors: docs/INPUTS.md).
MAX_BENCH_SECONDS: float = 600.0
MAX_BENCH_BATCH: int = 65_536


def load_target(spec: str, *, noise: float = 0.0, sway: float = 0.0, quiet: bool = False):
    """The reference walk named by ``spec``: :func:`walkfit.mocap.resolve_clip`, downloads allowed.

    Parameters
    ----------
    spec : str
        A clip name (:mod:`walkfit.mocap._clips`): ``'synthetic'``, ``'synthetic:K'``, ``'cmu:07_01'``, a
        trial id, a file, or a clip in the clip folders.
    noise, sway : float
        For synthetic targets: position noise (m) and torso sway (deg).
    quiet : bool
        Say nothing on stderr when the clip downloads.

    Returns
    -------
    ReferenceWalk

    Raises
    ------
    walkfit.errors.WalkfitError
        A name that names nothing, an unreadable clip, a failed download.
    """

    return resolve_clip(spec, noise=noise, sway=sway, download=True,
                        progress=None if quiet else _download_notice(spec))


def _download_notice(spec):
    """A download progress callback that says once, on stderr, that ``spec`` is downloading."""
    told = []

    def progress(done, total):
        if not told:
            told.append(True)
            print(f"walkfit: downloading {spec} ...", file=sys.stderr)

    return progress


def _progress_callback(progress, total, every):
    """A search callback that reports ``progress(done, total)`` every ``every`` iterations."""
    def callback(info):
        if info.iteration % every == 0:
            progress(min(info.iteration + 1, total) if total else info.iteration + 1, total)
        return False

    return callback


def _search(args, objective, x0, callback):
    """The fit the arguments ask for: (result, C or None)."""

    if args.method == "least-squares":
        return fit_least_squares(objective, x0, max_nfev=args.max_nfev, seed=args.seed,
                                 callback=callback), None
    c = args.c
    if args.calibrate is not None:
        c = calibrate_c(objective, x0, t0=args.t0, target_acceptance=args.calibrate,
                        neighbour=args.neighbour)
    objective.nfev = 0
    return anneal(objective, x0, schedule=args.schedule, t0=args.t0, c=c,
                  iterations=args.iterations, local_search=args.local_search, seed=args.seed,
                  neighbour=args.neighbour, callback=callback), c


def _run_fit(args, objective, x0):
    """Run the search with a progress bar on a terminal (unless ``--quiet``): result, C, wall."""

    shown = not args.quiet and hasattr(sys.stderr, "isatty") and sys.stderr.isatty()
    with TerminalProgress("fit", unit="it", quiet=not shown) as progress:
        total = args.iterations if args.method == "anneal" else None
        every = max(1, (args.iterations if total else args.max_nfev) // 200)
        callback = _progress_callback(progress, total, every) if shown else None
        start = time.perf_counter()
        result, c = _search(args, objective, x0, callback)
        wall = time.perf_counter() - start
        if shown:
            progress(result.nit, total)
    return result, c, wall


def _fit_report(args, ref, objective, x0, f_before, result, c, wall) -> dict:
    conv = result.convergence()
    paper_conv = result.convergence(truncate=True)
    rms = pd.DataFrame({"before": objective.rms_cm(x0), "after": objective.rms_cm(result.x)})
    names = objective.model.names
    table = pd.DataFrame({"default": x0, "fitted": result.x}, index=pd.Index(names, name="attribute"))
    if ref.hidden_vector is not None and len(ref.hidden_vector) == len(names):
        table["hidden"] = ref.hidden_vector
    anneal = args.method == "anneal"
    return {
        "target": ref.name, "source": ref.source, "frames": int(ref.n_frames),
        "phase_frames": list(ref.phase_frames), "sampled_frames": int(len(objective.frames)),
        "model": objective.model.name, "extensions": list(objective.model.extensions),
        "method": args.method, "reach": args.reach,
        "schedule": args.schedule if anneal else None, "t0": args.t0 if anneal else None,
        "c": c, "calibrated": anneal and args.calibrate is not None,
        "iterations": args.iterations if anneal else None,
        "max_nfev": None if anneal else args.max_nfev,
        "local_search": args.local_search if anneal else None, "seed": args.seed,
        "neighbour": args.neighbour if anneal else None, "objective_before": f_before,
        "objective_after": result.fun,
        "local_search_iterations": result.n_local, "nit": result.nit, "nfev": result.nfev,
        "message": result.message,
        "converged": conv.converged, "iterations_to_converge": conv.iteration,
        "converged_value": conv.value,
        "paper_iterations_to_converge": paper_conv.iteration,
        "paper_converged_value": paper_conv.value,
        "rms_cm": {k: {g: float(v) for g, v in rms[k].items()} for k in rms},
        "attributes": {name: {col: float(table.loc[name, col]) for col in table} for name in names},
        "seconds": wall, "iterations_per_second": result.nit / wall,
        "bvh": args.save_bvh,
        "_rms": rms, "_table": table, "_conv": conv, "_paper_conv": paper_conv,
    }


def _print_fit_report(args, ref, objective, report) -> None:
    rms, table = report.pop("_rms"), report.pop("_table")
    conv, paper_conv = report.pop("_conv"), report.pop("_paper_conv")
    f_before, fun = report["objective_before"], report["objective_after"]
    with pd.option_context("display.float_format", "{:.4f}".format, "display.width", 120):
        print(f"target: {ref.name} ({ref.source}), {ref.n_frames} frames, phase frames "
              f"{tuple(ref.phase_frames)}, {len(objective.frames)} sampled frames")
        if args.method == "anneal":
            print(f"settings: method=anneal schedule={args.schedule} t0={args.t0:g} "
                  f"C={report['c']:.6g}{' (calibrated)' if args.calibrate is not None else ''} "
                  f"iterations={args.iterations} local_search={args.local_search} seed={args.seed} "
                  f"neighbour={args.neighbour} reach={args.reach}")
        else:
            print(f"settings: method=least-squares max_nfev={args.max_nfev} seed={args.seed} "
                  f"reach={args.reach}")
        print(f"model: {model_description(report['extensions'])}")
        print(f"objective (m^2): before {f_before:.6g}  after {fun:.6g}  "
              f"({100 * fun / f_before:.2f} % of before)")
        if args.method == "anneal":
            print(f"run: {report['nfev']} evaluations; {report['message']}")
            print(convergence_text(conv, paper_conv, report['nit']))
        else:
            print(f"run: {report['nfev']} evaluations in {report['message']}")
        print("\nRMS error per joint group (cm):")
        print(rms.to_string())
        print("\nattributes:")
        print(table.to_string())
        if report["bvh"]:
            print(f"\nwrote {report['bvh']}")
        print(f"\nspeed: {report['iterations_per_second']:,.0f} iterations/s "
              f"({report['seconds']:.3f} s)")


def convergence_text(conv, paper_conv, iterations: int) -> str:
    """One plain sentence on when a run settled (the paper's test: 200 iterations within 0.2 %).

    `conv` and `paper_conv` are the run's convergence with the window inside the run and with the
    window allowed past the end (:meth:`walkfit.fitting.FitResult.convergence`), `iterations` the
    run's length. A run that settles less than 200 iterations before its end has no full window
    and has not settled; the paper's Table 2 counts it all the same, and the sentence says where.

    Examples
    --------
    >>> from walkfit.fitting import convergence
    >>> curve = [3.0, 2.0] + [1.0] * 300
    >>> print(convergence_text(convergence(curve), convergence(curve, truncate=True), len(curve)))
    settled at iteration 2: the objective stayed within 0.2 % of 1 for the next 200 iterations
    >>> curve = [4.0 - 0.01 * i for i in range(200)] + [2.0] * 100
    >>> print(convergence_text(convergence(curve), convergence(curve, truncate=True), len(curve)))
    did not settle: no 200 iterations in a row stayed within 0.2 % (the paper's Table 2 would count
    iteration 200, value 2, where it stays within 0.2 % for the 100 iterations left)
    """
    if conv.converged:
        return (f"settled at iteration {conv.iteration}: the objective stayed within 0.2 % of "
                f"{conv.value:.6g} for the next 200 iterations")
    if paper_conv.converged:
        return (f"did not settle: no 200 iterations in a row stayed within 0.2 % (the paper's "
                f"Table 2 would count iteration {paper_conv.iteration}, value {paper_conv.value:.6g}, "
                f"where it stays within 0.2 % for the {iterations - paper_conv.iteration} "
                "iterations left)")
    return "did not settle: no 200 iterations in a row stayed within 0.2 %"


def model_description(extensions) -> str:
    """The model in words, for the report."""
    if not extensions:
        return "the paper's walk (13 attributes)"
    return f"the paper's walk with {len(extensions)} extension(s): {', '.join(extensions)}"


def parse_model(text: str):
    """``--model``'s argparse type: ``'paper'``, ``'all'`` or ``NAME[,NAME...]`` as a ModelSpec."""

    if text == "paper":
        return ModelSpec()
    names = "all" if text == "all" else [n.strip() for n in text.split(",") if n.strip()]
    try:
        return ModelSpec(names)
    except InputError as exc:
        raise argparse.ArgumentTypeError(f"{exc}; or 'paper' or 'all'") from None


def _fit(args) -> int:

    if args.save_bvh:
        check_destination(args.save_bvh, "--save-bvh")
    ref = load_target(args.target, noise=args.noise, sway=args.sway, quiet=args.quiet)
    objective = WalkObjective(ref, sampling_period=args.sampling_period, reach=args.reach,
                              model=args.model)
    x0 = objective.default_vector()
    f_before = objective(x0)
    objective.nfev = 0
    result, c, wall = _run_fit(args, objective, x0)
    unwritten = None
    if args.save_bvh:

        cycle = generate_cycle(objective.model.full_vector(result.x), ref.phase_frames,
                               ref.skeleton, frame_rate=ref.frame_rate)
        try:
            save_bvh(cycle, args.save_bvh)
        except OutputError as exc:   # found after the fit: print the result all the same
            unwritten = exc
    report = _fit_report(args, ref, objective, x0, f_before, result, c, wall)
    if unwritten is not None:
        report["bvh"] = None
    if args.json:
        json.dump({k: v for k, v in report.items() if not k.startswith("_")}, sys.stdout, indent=2)
        print()
    else:
        _print_fit_report(args, ref, objective, report)
    if unwritten is not None:
        print(f"walkfit: error: {unwritten}; the fit's result is printed above, the BVH is not "
              "written", file=sys.stderr)
        return 2
    return 0


def measure(seconds: float = 1.0, batch: int = 1024, seed: int = 0) -> dict:
    """Evaluations per second (single, batched) and SA iterations per second (one chain).

    Parameters
    ----------
    seconds : float
        Rough time spent on each measurement, in ``(0, MAX_BENCH_SECONDS]``.
    batch : int
        Batch size of the batched measurement, in ``[1, MAX_BENCH_BATCH]``.
    seed : int
        Seed of the synthetic target and of the moves.

    Returns
    -------
    dict
        ``single_evals_per_s``, ``batched_evals_per_s``, ``sa_iterations_per_s``, ``batch``,
        ``sampled_frames``.
    """

    seconds = check_scalar(seconds, "seconds", min_val=0, max_val=MAX_BENCH_SECONDS,
                           include_boundaries="right", unit="s")
    batch = check_integer(batch, "batch", min_val=1, max_val=MAX_BENCH_BATCH)
    ref = synthetic_reference(seed=seed)
    f = WalkObjective(ref)
    rng = np.random.default_rng(seed)
    x0 = f.default_vector()

    cands = x0 + rng.uniform(-1, 1, (batch, x0.size)) * NEIGHBOUR_STEPS

    def rate(fn, per_call):
        fn()
        n, t = 0, time.perf_counter()
        while True:
            fn()
            n += 1
            el = time.perf_counter() - t
            if el >= seconds:
                return n * per_call / el

    single = rate(lambda: f(cands[0]), 1)
    batched = rate(lambda: f(cands), batch)
    iters = max(50, int(2000 * min(1.0, seconds)))
    t = time.perf_counter()
    runs = 0
    while True:
        anneal(f, x0, iterations=iters, local_search=False, seed=seed + runs)
        runs += 1
        el = time.perf_counter() - t
        if el >= seconds:
            break
    return {"single_evals_per_s": single, "batched_evals_per_s": batched,
            "sa_iterations_per_s": runs * iters / el, "batch": batch,
            "sampled_frames": int(len(f.frames))}


def _bench(args) -> int:
    out = measure(seconds=args.seconds, batch=args.batch)
    if args.json:
        json.dump(out, sys.stdout, indent=2)
        print()
    else:
        print(f"objective evaluations/s, single vector : {out['single_evals_per_s']:>12,.0f}")
        print(f"objective evaluations/s, batch of {out['batch']:<5d}: "
              f"{out['batched_evals_per_s']:>12,.0f}")
        print(f"SA iterations/s, single chain          : {out['sa_iterations_per_s']:>12,.0f}")
        print(f"({out['sampled_frames']} sampled frames per evaluation, synthetic target)")
    return 0


_probability = number(float, above=0, below=1)
_non_negative = number(float, at_least=0)


def _positive(kind):
    return number(kind, above=0)


def register(subparsers) -> None:
    """Add the ``fit`` and ``bench`` subcommands."""
    _add_fit_parser(subparsers)
    _add_bench_parser(subparsers)


def _add_fit_parser(subparsers) -> None:
    """The ``fit`` subcommand: the target, the method, the model, the search, the outputs."""

    p = subparsers.add_parser(
        "fit", help="fit the procedural walk to a clip or a synthetic walk",
        description="Hill climbing then simulated annealing from the default attributes "
                    "(Liang & Li, Fig. 2-3), or (--method least-squares) a least-squares fit "
                    "of the residuals. TARGET: 'synthetic', 'synthetic:K', a CMU trial "
                    "(07_01 or cmu:07_01: from $WALKFIT_MOCAP_DIR or ../shared/mocap/cmu, the "
                    "download cache, else downloaded), a .bvh/.amc file, or a clip name in "
                    "$WALKFIT_MOCAP_DIR.")
    p.add_argument("target", metavar="CLIP_OR_SYNTHETIC")
    p.add_argument("--method", choices=("anneal", "least-squares"), default="anneal",
                   help="the paper's hill climbing and simulated annealing (default), or "
                        "walkfit's least-squares fit (scipy's trust region on the residuals)")
    p.add_argument("--max-nfev", type=number(int, at_least=2, at_most=MAX_NFEV),
                   default=DEFAULT_MAX_NFEV,
                   help=f"least squares: evaluations, Jacobians included, at most {MAX_NFEV} "
                        f"(default {DEFAULT_MAX_NFEV})")
    p.add_argument("--model", type=parse_model, default="paper", metavar="paper|all|NAME[,NAME...]",
                   help="the walk model: 'paper' (the paper's 13 attributes, default), 'all' (with "
                        "every extension) or the paper's walk with the named extensions: "
                        + ", ".join(e.name for e in EXTENSIONS))
    p.add_argument("--reach", choices=REACH_MODES, default=REACH_MODES[0],
                   help="how a clamped reach enters the objective: 'continuous' (default) or "
                        "'penalty' (the cliff)")
    _add_annealing_arguments(p)
    p.add_argument("--sampling-period", type=_positive(int), default=12,
                   help="sampling period s of eq. (1), frames (default 12)")
    p.add_argument("--noise", type=_non_negative, default=0.0,
                   help="synthetic targets: position noise, m (default 0)")
    p.add_argument("--sway", type=_non_negative, default=0.0,
                   help="synthetic targets: torso sway amplitude, deg (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.add_argument("--save-bvh", metavar="PATH", default=None,
                   help="write the fitted walk cycle as BVH (the destination is checked before "
                        "the fit; a failed write still prints the result)")
    p.add_argument("--quiet", action="store_true",
                   help="no progress bar (there is none either when stderr is not a terminal)")
    p.set_defaults(func=_fit)



def _add_annealing_arguments(p) -> None:
    """``fit``'s simulated annealing: schedule, T0, C (or its calibration), budget, local search,
    neighbour, seed."""
    from walkfit.fitting._annealing import (
        DEFAULT_C,
        DEFAULT_ITERATIONS,
        DEFAULT_SCHEDULE,
        DEFAULT_T0,
        MAX_ITERATIONS,
    )

    p.add_argument("--schedule", choices=SCHEDULES, default=DEFAULT_SCHEDULE,
                   help=f"cooling schedule (default {DEFAULT_SCHEDULE})")
    p.add_argument("--t0", type=_positive(float), default=DEFAULT_T0,
                   help=f"start temperature (default {DEFAULT_T0:g})")
    p.add_argument("--c", type=_positive(float), default=DEFAULT_C,
                   help=f"probability-suppress constant C (default {DEFAULT_C:g})")
    p.add_argument("--calibrate", type=_probability, nargs="?", const=0.5, default=None,
                   metavar="P", help="calibrate C so that a median uphill move at the start is "
                                     "accepted with probability P (default 0.5); overrides --c")
    p.add_argument("--iterations", type=number(int, above=0, at_most=MAX_ITERATIONS),
                   default=DEFAULT_ITERATIONS,
                   help=f"total iterations, local search included, at most {MAX_ITERATIONS} (the "
                        f"trace keeps every one; default {DEFAULT_ITERATIONS})")
    p.add_argument("--local-search", action=argparse.BooleanOptionalAction, default=True,
                   help="hill climbing before annealing (default on)")
    p.add_argument("--neighbour", choices=NEIGHBOURS, default=DEFAULT_NEIGHBOUR,
                   help="simulated annealing's random neighbour: 'mixed' (default: half the moves "
                        "change one attribute, half change all at once) or 'one-attribute' "
                        "(always one); --calibrate samples the same kind")
    p.add_argument("--seed", type=int, default=0, help="seed of the random moves (default 0)")


def _add_bench_parser(subparsers) -> None:
    """The ``bench`` subcommand."""
    b = subparsers.add_parser("bench", help="measure objective and annealing speed",
                              description="Objective evaluations per second (single, batched) "
                                          "and SA iterations per second, on a synthetic walk.")
    b.add_argument("--json", action="store_true", help="print one JSON document")
    b.add_argument("--seconds", type=number(float, above=0, at_most=MAX_BENCH_SECONDS),
                   default=1.0, help=f"time per measurement, s, at most {MAX_BENCH_SECONDS:g} "
                                     "(default 1)")
    b.add_argument("--batch", type=number(int, above=0, at_most=MAX_BENCH_BATCH), default=1024,
                   help=f"batch size of the batched measurement, at most {MAX_BENCH_BATCH} "
                        "(default 1024)")
    b.set_defaults(func=_bench)
