"""The ablation table: every walking clip fitted by the paper's model, by the paper's model plus
each extension alone, by the paper's model plus all of them, and plus the kept ones.

For each clip (``walkfit.mocap.WALKING_TRIALS``, read from ``../shared/mocap/cmu``) and model,
the best objective (eq. 1-2, ``walkfit.fitting.WalkObjective`` with ``model=``, the continuous
reach) by the strongest method, confirmed by another:

1. the least-squares fit (``walkfit.fitting.fit_least_squares_multistart``, restarts included)
   from ``--starts`` starts of ``--evaluations`` evaluations each: the paper model's best vector
   for the clip with every extension neutral (so no extended model ends above the paper's), the
   default attributes, for the models with several extensions the components each found alone,
   then random vectors (``random_hidden_vector`` for the 14, each component uniform within 4
   neighbour steps of its neutral value);
2. the confirmation: ``--confirm`` annealing chains (``anneal_chains``, the paper's settings and the
   model's neighbour steps) of ``--anneal-iterations`` iterations from the default vector; the
   ``annealing above`` column is how far the best of them ended above the least-squares best
   (negative: below it; its vector is then the best, polished by least squares).

Prints one row per (clip, model): the best objective, its drop below the paper model's, the RMS
error per joint group (cm, root relative, over the sampled frames); writes the best vectors to
``--json`` (default ``data/extended_fits.json``, with each clip's ``ReferenceWalk.fingerprint``;
the app's "What the model misses" page starts from them; fits stored by an earlier run for the
same clip are kept, and seed the starts of the models run now).

``--report`` runs nothing: it prints the stored fits of ``--json`` as the Markdown tables of
``docs/RESULTS.md`` (the ablation, with each row's command, and the targets of issue 13); with
``--diagnose`` also what is left of the kept model's fit of each of ``--clips``: per joint group,
the RMS over every frame of the cycle split into its constant and varying parts, the signed mean
error of each joint (``walkfit.fitting.diagnose``), and what each candidate rule not in the
model would still lower the objective by to first order (``walkfit.fitting.first_order_drops``).

Usage::

    python scripts/ablation.py [--clips 07_01 ...] [--models paper arm_lag ... all kept]
        [--starts 8] [--evaluations 10000] [--confirm 2] [--anneal-iterations 20000]
        [--seed 2026] [--markdown] [--json PATH]
    python scripts/ablation.py --report [--diagnose] [--clips 08_07 ...] [--json PATH]
"""
from __future__ import annotations

import argparse
import datetime as dt
import json
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from walkfit.experiments import (
    git_commit,
    markdown_table,
)
from walkfit.fitting import (
    AXES,
    WalkObjective,
    anneal_chains,
    diagnose,
    first_order_drops,
    fit_least_squares,
    fit_least_squares_multistart,
)
from walkfit.mocap import WALKING_TRIALS, resolve_clip
from walkfit.walk import EXTENSIONS, KEPT_EXTENSIONS, ModelSpec

REPO = Path(__file__).resolve().parents[1]

#: The models of the table, by name: the paper's, each extension alone, all, the kept ones.
EXTENSION_NAMES = tuple(e.name for e in EXTENSIONS)
#: Every extension but one ("all_but_<name>"): what that one adds to the others.
LEAVE_ONE_OUT = tuple(f"all_but_{name}" for name in EXTENSION_NAMES)
MODELS = ("paper",) + EXTENSION_NAMES + ("all", "kept") + LEAVE_ONE_OUT


def model_of(name: str) -> ModelSpec:
    """The model of a row's name (:data:`MODELS`)."""
    if name == "paper":
        return ModelSpec()
    if name.startswith("all_but_"):
        return ModelSpec([e for e in EXTENSION_NAMES if e != name[len("all_but_"):]])
    return ModelSpec("all") if name == "all" else ModelSpec(KEPT_EXTENSIONS if name == "kept" else [name])


def given_starts(f: WalkObjective, known: dict) -> np.ndarray:
    """The starts of a model's fits before the random ones (the docstring's step 1): (S, dim)."""
    model = f.model
    starts = []
    if "paper" in known:
        first = f.default_vector()
        first[:14] = known["paper"]["x"]
        starts.append(first)
        if len(model.extensions) > 1:
            combined = first.copy()
            for name in model.extensions:
                if name in known:
                    for component in model_of(name).names[14:]:
                        combined[model.names.index(component)] = known[name]["components"][component]
            starts.append(combined)
        if len(model.extensions) > 1 and "all" in known:   # the full model's fit, the rest neutral
            reduced = f.default_vector()
            reduced[:14] = known["all"]["x"]
            for component, value in known["all"]["components"].items():
                if component in model.names:
                    reduced[model.names.index(component)] = value
            starts.append(reduced)
    starts.append(f.default_vector())
    return np.array(starts)


def search(f: WalkObjective, given: np.ndarray, args, index: int):
    """The least-squares best of the given starts and random ones (``--starts`` in all, seeded by
    ``--seed`` and the model's index), and the annealing confirmation (docstring's step 2)."""
    best = fit_least_squares_multistart(f, given, starts=max(args.starts, len(given)),
                                        seed=[args.seed, index], max_nfev=args.evaluations)
    x, fun = best.x, float(best.fun)
    seed = args.seed * 1000 + 100 * index      # the confirmation's chains and polish
    above = float("nan")
    if args.confirm:
        chains = anneal_chains(f, f.default_vector(), seeds=[seed + 500 + k for k in range(args.confirm)],
                               iterations=args.anneal_iterations)
        annealed = min(chains, key=lambda r: r.fun)
        above = (annealed.fun - fun) / fun
        if annealed.fun < fun:
            polished = fit_least_squares(f, annealed.x, max_nfev=args.evaluations, seed=seed + 900)
            x, fun = (polished.x, float(polished.fun)) if polished.fun < annealed.fun else (annealed.x,
                                                                                            annealed.fun)
    assert f.reach_excess(x) == 0.0
    return x, fun, above


def stored_known(clip_entry: dict) -> dict:
    """The fits an earlier run stored for a clip, as clip_rows keeps them (starts and the drop)."""
    known = {}
    for name, entry in clip_entry.items():
        if name in MODELS:
            vector = entry["vector"]
            names = list(vector)
            known[name] = {"x": np.array([vector[n] for n in names[:14]]), "fun": entry["objective"],
                           "components": {n: vector[n] for n in names[14:]}}
    return known


def clip_rows(clip: str, models, args, stored_clip: dict) -> tuple[list, dict]:
    """The table's rows of one clip and what to store of it; ``stored_clip`` an earlier run's."""
    reference = resolve_clip(clip)
    stored = dict(stored_clip) if stored_clip.get("fingerprint") == reference.fingerprint else {}
    stored["fingerprint"] = reference.fingerprint
    known = stored_known(stored)
    order = [m for m in MODELS if m in models or (m == "paper" and "paper" not in known)]
    rows = []
    for name in order:
        model = model_of(name)
        f = WalkObjective(reference, model=model)
        index = MODELS.index(name)
        t = time.perf_counter()
        x, fun, above = search(f, given_starts(f, known), args, index)
        known[name] = {"x": x[:14], "fun": fun, "components": dict(zip(model.names[14:], x[14:]))}
        rms = f.rms_cm(x)
        stored[name] = {"extensions": list(model.extensions), "objective": fun,
                        "vector": dict(zip(model.names, map(float, x))),
                        "rms_cm": {g: float(v) for g, v in rms.items()}, "annealing_above": above,
                        "git_commit": args.commit}
        paper_fun = known["paper"]["fun"]
        rows.append({"clip": clip, "model": name, "objective (m²)": fun,
                     "drop below paper": f"{100 * (1 - fun / paper_fun):.1f} %",
                     **{f"{g} (cm)": float(rms[g]) for g in rms.index},
                     "annealing above": f"{100 * above:+.2f} %", "seconds": time.perf_counter() - t})
        print(pd.DataFrame(rows[-1:]).to_string(index=False, header=len(rows) == 1), flush=True)
    return rows, stored


#: Issue 13's targets: the drop of the kept model below the paper's on every clip, the wrists'
#: and ankles' RMS on the normal walks, the all-joint RMS on the exaggerated stride.
TARGET_DROP = 0.40
TARGET_LIMB_CM, LIMB_CLIPS = 4.0, ("07_01", "07_05", "07_12")
TARGET_ALL_CM, STRIDE_CLIP = 6.0, "08_07"


def every_frame_rms(clip: str, entry: dict) -> pd.Series:
    """The RMS per group (cm) of a stored fit over every frame of the cycle (the diagnosis's)."""
    model = ModelSpec(entry["extensions"])
    x = np.array([entry["vector"][n] for n in model.names])
    return diagnose(resolve_clip(clip), model.full_vector(x)).group_table()["rms"]


def report(stored: dict) -> str:
    """The stored fits as Markdown: the ablation with each row's command, then the targets (RMS on
    the objective's sampled frames, and over every frame of the cycle)."""
    rows, targets, left_out = [], [], {}
    for clip, entries in stored["clips"].items():
        paper = entries["paper"]["objective"]
        for name in [m for m in LEAVE_ONE_OUT if m in entries and "all" in entries]:
            rise = entries[name]["objective"] / entries["all"]["objective"] - 1
            left_out.setdefault(name[len("all_but_"):], {})[clip] = f"{100 * rise:+.1f} %"
        for name in [m for m in MODELS if m in entries and m not in LEAVE_ONE_OUT]:
            entry = entries[name]
            run = "paper" if name == "paper" else f"paper {name}" if name in EXTENSION_NAMES else (
                " ".join(("paper", *EXTENSION_NAMES, "all")) + ("" if name == "all" else " kept"))
            rows.append({"clip": clip, "model": name, "objective (m²)": f"{entry['objective']:.4f}",
                         "drop below paper": f"{100 * (1 - entry['objective'] / paper):.1f} %",
                         **{f"{g} (cm)": f"{v:.1f}" for g, v in entry["rms_cm"].items()},
                         "annealing above": f"{100 * entry['annealing_above']:+.2f} %",
                         "run (--clips CLIP --models ...)": f"`{run}`"})
        kept = entries.get("kept")
        if kept is None and set(KEPT_EXTENSIONS) == set(EXTENSION_NAMES):
            kept = entries.get("all")                  # every extension kept: the same model
        if kept is not None:
            rms = kept["rms_cm"]
            drop = 1 - kept["objective"] / paper
            checks = [f"drop {100 * drop:.1f} % ({'met' if drop >= TARGET_DROP else 'missed'})"]
            if clip in LIMB_CLIPS or clip == STRIDE_CLIP:
                every = every_frame_rms(clip, kept)
            if clip in LIMB_CLIPS:
                limbs = max(rms["wrists"], rms["ankles"])
                checks.append(f"wrists {rms['wrists']:.2f} cm, ankles {rms['ankles']:.2f} cm "
                              f"({'met' if limbs <= TARGET_LIMB_CM else 'missed'}; every frame "
                              f"{every['wrists']:.2f}, {every['ankles']:.2f})")
            if clip == STRIDE_CLIP:
                checks.append(f"all joints {rms['all']:.2f} cm "
                              f"({'met' if rms['all'] <= TARGET_ALL_CM else 'missed'}; every frame "
                              f"{every['all']:.2f})")
            targets.append({"clip": clip, "kept extensions": ", ".join(kept["extensions"]),
                            "targets": "; ".join(checks)})
    table = pd.DataFrame(rows)
    drops = table.pivot(index="clip", columns="model", values="drop below paper")
    drops = drops[[m for m in MODELS if m in drops.columns and m != "paper"]]
    drops.insert(0, "paper (m²)", table[table["model"] == "paper"].set_index("clip")["objective (m²)"])
    out = "Drop of the best objective below the paper model's:\n\n" + markdown_table(drops.reset_index())
    out += "\n\n" + markdown_table(table)
    if left_out:   # how much higher the best objective ends without each extension, of all
        out += "\n\n" + markdown_table(pd.DataFrame(left_out).T.rename_axis("left out").reset_index())
    if targets:
        out += "\n\n" + markdown_table(pd.DataFrame(targets))
    return out


def left_over(stored: dict, clips) -> str:
    """What the kept model's fits of ``clips`` still miss (see the docstring), as Markdown."""
    parts, means, drops = [], [], []
    for clip in clips:
        entry = stored["clips"][clip].get("kept") or stored["clips"][clip]["all"]
        model = ModelSpec(entry["extensions"])
        reference = resolve_clip(clip)
        x = np.array([entry["vector"][n] for n in model.names])
        diagnosis = diagnose(reference, model.full_vector(x))
        table = diagnosis.group_table()
        for joint, row in diagnosis.joint_table().iterrows():
            means.append({"clip": clip, "joint": joint,
                          **{f"mean {axis} (cm)": row[f"mean {axis}"] for axis in AXES}})
        for group, row in table.iterrows():
            parts.append({"clip": clip, "group": group, "rms (cm)": row["rms"],
                          "constant (cm)": row["constant"], "varying (cm)": row["varying"],
                          **{f"constant {axis} (cm)": row[f"constant {axis}"] for axis in AXES}})
        if len(model.extensions) < len(EXTENSIONS):
            for name, drop in first_order_drops(reference, x, model).items():
                drops.append({"clip": clip, "candidate": name, "first-order drop (m²)": drop,
                              "share of the objective": f"{100 * drop / entry['objective']:.1f} %"})
    out = markdown_table(pd.DataFrame(parts), floatfmt=".1f")
    out += "\n\nSigned mean error per joint (generated minus recorded):\n\n"
    out += markdown_table(pd.DataFrame(means), floatfmt=".1f")
    if drops:
        out += "\n\n" + markdown_table(pd.DataFrame(drops), floatfmt=".4f")
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clips", nargs="+", default=list(WALKING_TRIALS))
    parser.add_argument("--models", nargs="+", default=list(MODELS), choices=MODELS)
    parser.add_argument("--starts", type=int, default=8, help="least-squares starts per model")
    parser.add_argument("--evaluations", type=int, default=10000, help="evaluations per start")
    parser.add_argument("--confirm", type=int, default=2, help="confirming annealing chains (0: none)")
    parser.add_argument("--anneal-iterations", type=int, default=20000)
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--markdown", action="store_true", help="print the table as Markdown at the end")
    parser.add_argument("--json", type=Path, default=REPO / "data" / "extended_fits.json",
                        help="where to write the best vectors (merged into what is there)")
    parser.add_argument("--report", action="store_true",
                        help="print the stored fits as Markdown; run nothing")
    parser.add_argument("--diagnose", action="store_true",
                        help="with --report: what the kept model's fits of --clips still miss")
    args = parser.parse_args(argv)
    if args.report:
        stored = json.loads(args.json.read_text())
        print(report(stored))
        if args.diagnose:
            print("\n" + left_over(stored, args.clips))
        return 0
    if args.starts < 1 or args.evaluations < 100 or args.confirm < 0 or args.anneal_iterations < 2:
        parser.error("--starts >= 1, --evaluations >= 100, --confirm >= 0 and --anneal-iterations >= 2")
    args.commit = git_commit() or "unknown"   # the code that runs: read once, at the start
    stored = json.loads(args.json.read_text()) if args.json.is_file() else {}
    clips = stored.setdefault("clips", {})
    commands = stored.setdefault("commands", [])
    rows = []
    for clip in args.clips:
        clip_table, clips[clip] = clip_rows(clip, args.models, args, clips.get(clip, {}))
        rows += clip_table
        arguments = argv if argv is not None else sys.argv[1:]
        command = "python scripts/ablation.py " + " ".join(arguments)
        if command not in commands:
            commands.append(command)
        stored.update({"date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
                       "kept": list(KEPT_EXTENSIONS)})
        args.json.write_text(json.dumps(stored, indent=1) + "\n")   # after every clip
    if args.markdown:
        print(markdown_table(pd.DataFrame(rows).drop(columns="seconds"), floatfmt=".3g"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
