"""``python -m walkfit adapt``: direct a fitted walk to a new speed and stride.

``adapt SOURCE --speed V`` fits the walk model to the clip ``SOURCE`` (least squares, as
:func:`walkfit.experiments.fit_walk`) and directs the fit to the request
(:func:`walkfit.directing.adapt_walk`): a speed in m/s, and optionally a step length (m travelled
per step) or a cadence (steps per minute). It prints the request, the adapted walk's step,
cadence and phase frames, and the components the rule moved.

With ``--to TARGET`` (another recording, usually the same performer's) it also compares the
adapted walk and the baselines with the target recording
(:func:`walkfit.experiments.compare_pair`): the objective (eq. 1-2, m^2) and the RMS
per joint group (cm). Without ``--speed`` the requests
are those of ``docs/RESULTS.md`` ("Directing the walk"): the target's speed alone, with the gait
rule measured without the source's performer, and the target's speed and step; the numbers are
the table's.

``--save-bvh PATH`` writes the adapted walk, ``--cycles N`` gait cycles of it walking forward
(:func:`walkfit.directing.directed_walk`).
"""
from __future__ import annotations

import json
import sys

import pandas as pd

from walkfit.cli._arguments import number
from walkfit.directing._adaptation import (
    CADENCE_RANGE,
    DEFAULT_RULE,
    SPEED_RANGE,
    STEP_RANGE,
    WalkRequest,
    adapt_walk,
    performer_of,
    walk_gait,
)
from walkfit.directing._many_steps import directed_walk
from walkfit.errors import InputError, WalkfitError
from walkfit.experiments._adaptation import REQUESTS, SPEED_CLIPS, compare_pair, fit_walk, leave_one_out_rules
from walkfit.mocap import save_bvh
from walkfit.mocap._clips import resolve_clip


def _request(args, target_gait):

    speed = args.speed if args.speed is not None else target_gait.speed
    return WalkRequest(speed, step_length=args.step_length, cadence=args.cadence)


def _leave_out_rule(source, target):
    """The rule measured without the source's performer, when it is one of the speed clips'
    (the table's rule for the request of speed alone) and those clips are at hand in the clip
    folders (nothing is downloaded for it); else the default rule, saying why."""

    performer = performer_of(source.name)
    if performer not in {performer_of(c) for c in SPEED_CLIPS}:
        return DEFAULT_RULE, "the default rule (the source's performer is not in the rule's data)"
    known = {source.name: source, target.name: target}
    refs, missing = [], []
    for clip in SPEED_CLIPS:
        try:
            refs.append(known[clip] if clip in known else resolve_clip(clip))
        except WalkfitError:
            missing.append(clip)
    if missing:
        return DEFAULT_RULE, (f"the default rule, measured on every speed clip ({', '.join(missing)} "
                              f"not at hand, so performer {performer} cannot be left out)")
    return leave_one_out_rules(refs)[performer], f"the rule measured without performer {performer}"


def _adapted_dict(adapted) -> dict:
    return {
        "request": {"speed": adapted.request.speed, "step_length": adapted.request.step_length,
                    "cadence": adapted.request.cadence},
        "model": adapted.model.name, "step_length": adapted.step_length,
        "cadence": adapted.cadence, "speed": adapted.speed,
        "phase_frames": list(adapted.phase_frames), "stride_ratio": adapted.stride_ratio,
        "repaired": adapted.repaired,
        "moved": {k: {c: float(v) for c, v in row.items()} for k, row in adapted.moved.iterrows()},
        "vector": dict(zip(adapted.model.names, map(float, adapted.vector))),
    }


def _print_adapted(source, adapted) -> None:
    g = adapted.source
    print(f"source: {source.name} ({source.source}): {g.speed:.3f} m/s, step {g.step_length:.3f} m, "
          f"{g.cadence:.1f} steps/min, phase frames {tuple(g.phase_frames)}")
    req = adapted.request
    extra = (f", step {req.step_length:.3f} m" if req.step_length is not None else
             f", cadence {req.cadence:.1f} steps/min" if req.cadence is not None else "")
    print(f"request: {req.speed:.3f} m/s{extra}; model {adapted.model.name}")
    print(f"adapted: step {adapted.step_length:.3f} m ({adapted.stride_ratio:.3f} x the source's in "
          f"leg lengths), {adapted.cadence:.1f} steps/min, phase frames "
          f"{tuple(adapted.phase_frames)}{'; reach repaired' if adapted.repaired else ''}")
    with pd.option_context("display.float_format", "{:.4f}".format, "display.width", 120):
        print("\nmoved by the rule:")
        print(adapted.moved.to_string())


def _print_pair(pair, rule_text) -> None:
    print(f"\nagainst {pair.target}, request: {pair.request_kind}"
          f"{' (' + rule_text + ')' if rule_text else ''}; adapted phase frames "
          f"{tuple(pair.adapted.phase_frames)}, {pair.adapted.cadence:.1f} steps/min")
    with pd.option_context("display.float_format", "{:.3f}".format, "display.width", 140):
        print(pair.table.to_string())
    print(f"adapted / floor: {pair.ratio_to_floor:.2f}")


def _adapt(args) -> int:
    from walkfit.cli._fit import load_target

    if args.speed is None and args.to is None:
        raise InputError("adapt: give --speed V (m/s), or --to TARGET to take the target's speed")
    if args.speed is None and (args.step_length is not None or args.cadence is not None):
        raise InputError("adapt: --step-length and --cadence need --speed")
    model = args.model
    source = load_target(args.source)
    target = load_target(args.to) if args.to is not None else None
    source_fit = fit_walk(source, model, evaluations=args.evaluations, seed=args.seed)
    report = {"source": source.name, "model": model.name, "source_objective": source_fit.fun}
    pairs = []
    if target is not None:
        target_fit = fit_walk(target, model, evaluations=args.evaluations, seed=args.seed)
        if args.speed is None:
            rule, rule_text = _leave_out_rule(source, target)
            pairs.append((compare_pair(source, target, model, request=REQUESTS[0], rule=rule,
                                       source_fit=source_fit, target_fit=target_fit), rule_text))
            pairs.append((compare_pair(source, target, model, request=REQUESTS[1],
                                       source_fit=source_fit, target_fit=target_fit), ""))
        else:
            request = _request(args, walk_gait(target))
            pairs.append((compare_pair(source, target, model, request=request,
                                       source_fit=source_fit, target_fit=target_fit), ""))
        adapted = pairs[-1][0].adapted
    else:
        adapted = adapt_walk(source_fit.x, _request(args, None), source, model=model, rule=DEFAULT_RULE)
    report["adapted"] = _adapted_dict(adapted)
    if pairs:
        report["target"] = target.name
        report["comparisons"] = [dict(pair.as_dict(), rule=rule_text) for pair, rule_text in pairs]
    if args.save_bvh:

        save_bvh(directed_walk(adapted, cycles=args.cycles), args.save_bvh)
        report["bvh"] = {"path": str(args.save_bvh), "cycles": args.cycles}
    if args.json:
        json.dump(report, sys.stdout, indent=2)
        print()
        return 0
    _print_adapted(source, adapted)
    for pair, rule_text in pairs:
        _print_pair(pair, rule_text)
    if args.save_bvh:
        print(f"\nwrote {args.save_bvh} ({args.cycles} cycles)")
    return 0


def register(subparsers) -> None:
    """Add the ``adapt`` subcommand."""
    from walkfit.cli._fit import parse_model

    p = subparsers.add_parser(
        "adapt", help="direct a fitted walk to a new speed and stride",
        description="Fit the walk to SOURCE (least squares) and direct the fit to a speed, and "
                    "optionally a step length or a cadence, by the gait rule measured on the CMU "
                    "walks. With --to TARGET, compare the adapted walk and the baselines with "
                    "the TARGET recording. SOURCE and TARGET are clip names as for 'walkfit fit'.")
    p.add_argument("source", metavar="SOURCE")
    p.add_argument("--speed", type=number(float, above=0), default=None,
                   help=f"walking speed, m/s, in [{SPEED_RANGE[0]:g}, {SPEED_RANGE[1]:g}] "
                        "(default with --to: the target's)")
    stride = p.add_mutually_exclusive_group()
    stride.add_argument("--step-length", type=number(float, above=0), default=None,
                        help=f"m travelled per step, in [{STEP_RANGE[0]:g}, {STEP_RANGE[1]:g}] "
                             "(default: the gait rule's)")
    stride.add_argument("--cadence", type=number(float, above=0), default=None,
                        help=f"steps per minute, in [{CADENCE_RANGE[0]:g}, {CADENCE_RANGE[1]:g}] "
                             "(default: the gait rule's)")
    p.add_argument("--model", type=parse_model, default="paper", metavar="paper|all|NAME[,NAME...]",
                   help="'paper' (default), 'all' (every extension) or extension names joined by "
                        "commas")
    p.add_argument("--to", metavar="TARGET", default=None,
                   help="a recording to compare with (and whose speed is the default request)")
    p.add_argument("--evaluations", type=number(int, at_least=2), default=None,
                   help="least-squares evaluations of each fit (default 1500 for the paper's "
                        "model, 3000 with extensions)")
    p.add_argument("--seed", type=int, default=0, help="seed of the fits (default 0)")
    p.add_argument("--cycles", type=number(int, at_least=1), default=4,
                   help="gait cycles written by --save-bvh (default 4)")
    p.add_argument("--save-bvh", metavar="PATH", default=None,
                   help="write the adapted walk as BVH (--cycles cycles, walking forward)")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.set_defaults(func=_adapt)
