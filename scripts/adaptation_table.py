"""Directing the fitted walk, measured: the tables of docs/RESULTS.md, "Directing the walk".

For the same-performer CMU clips (07_01, 07_05, 07_12; 08_01, 08_04, 08_07):

1. the gait rule's data and fit (:func:`walkfit.experiments.rule_data`,
   :func:`walkfit.directing.fit_gait_rule` on every speed clip and without each performer);
2. the rule checked leave-one-performer-out (:func:`walkfit.experiments.rule_check`);
3. on every ordered same-performer pair, for both models (the paper's, and every extension) and
   both requests (the target's speed; its speed and step), the objective (eq. 1-2, m^2) of the
   adapted walk and the baselines (a)-(d) against the target recording
   (:func:`walkfit.experiments.adaptation_table`);
4. the RMS per joint group (cm) of each, for the request of speed and step;
5. for the pairs with 08_07, what the adapted walk misses next to the floor
   (:func:`walkfit.experiments.style_diagnosis`).

Fits: least squares from the default attributes, 1500 evaluations (paper's model) or 3000
(extended), seed 0. About two minutes on one core.

Usage::

    python scripts/adaptation_table.py [--cmu-dir ../shared/mocap/cmu] [--seed 0]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from walkfit.directing import DEFAULT_RULE, fit_gait_rule, walk_gait
from walkfit.experiments import (
    CANDIDATES,
    MODELS,
    REQUESTS,
    SAME_PERFORMER_CLIPS,
    SPEED_CLIPS,
    adaptation_table,
    markdown_table,
    rule_check,
    rule_data,
    style_diagnosis,
)
from walkfit.fitting import GROUPS
from walkfit.mocap import default_clip_folders, resolve_clip

SHORT = {"adapted": "adapted", CANDIDATES[1]: "(a)", CANDIDATES[2]: "(b)", CANDIDATES[3]: "(c)",
         CANDIDATES[4]: "(d) floor"}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    folders = default_clip_folders()
    parser.add_argument("--cmu-dir", type=Path, default=folders[0] if folders else None,
                        help="the folder of the CMU clips (default: the first clip folder)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the fits (default 0)")
    args = parser.parse_args(argv)
    if args.cmu_dir is None:
        parser.error("no clip folder: pass --cmu-dir or set $WALKFIT_MOCAP_DIR")
    refs = [resolve_clip(name, folders=[args.cmu_dir]) for name in SAME_PERFORMER_CLIPS]

    print("## The gait rule's data\n")
    data = rule_data(refs).reset_index()
    print(markdown_table(data, floatfmt=".3f"))
    gaits = [walk_gait(r) for r in refs if r.name in SPEED_CLIPS]
    rules = {"every speed clip": fit_gait_rule(gaits)}
    for performer in sorted({g.performer for g in gaits}):
        rules[f"without {performer}"] = fit_gait_rule(gaits, exclude_performer=performer)
    fits = pd.DataFrame([{"measured on": label, "clips": " ".join(rule.clips),
                          "stride exponent": rule.stride_exponent,
                          "double-support slope": rule.double_support_slope}
                         for label, rule in rules.items()])
    print("\n## The gait rule's fit\n")
    print(markdown_table(fits, floatfmt=".4f"))
    print(f"\nwalkfit.adaptation.DEFAULT_RULE: stride exponent {DEFAULT_RULE.stride_exponent}, "
          f"double-support slope {DEFAULT_RULE.double_support_slope}")

    print("\n## The rule checked leave-one-performer-out\n")
    check = rule_check(refs)
    print(markdown_table(check[["source", "target", "stride_exponent", "step", "predicted step",
                                "step error %", "cadence", "predicted cadence", "cadence error %",
                                "carried cadence error %"]], floatfmt=".3g"))

    summary, details = adaptation_table(refs, MODELS, requests=REQUESTS, seed=args.seed)
    print("\n## Objective against the target recording (m^2)\n")
    for model in MODELS:
        for kind in REQUESTS:
            part = summary[(summary["model"] == model.name) & (summary["request"] == kind)]
            shown = part[["source", "target", *CANDIDATES, "adapted / floor", "below (a)",
                          "below (c)"]].rename(columns=SHORT)
            print(f"\n### model: {model.name}; request: {kind}\n")
            print(markdown_table(shown, floatfmt=".3f"))

    print("\n## RMS per joint group (cm), request: speed+step\n")
    for model in MODELS:
        rows = []
        for pair in details:
            if pair.model != model or pair.request_kind != "speed+step":
                continue
            for name, row in pair.table.iterrows():
                rows.append({"pair": f"{pair.source} → {pair.target}", "candidate": SHORT[name],
                             **{g: row[g] for g in (*GROUPS, "all")}})
        print(f"\n### model: {model.name}\n")
        print(markdown_table(pd.DataFrame(rows), floatfmt=".1f"))

    print("\n## Pairs with 08_07: what the adaptation cannot carry (extended model, speed+step)\n")
    by_name = {r.name: r for r in refs}
    for pair in details:
        if "08_07" in (pair.source, pair.target) and pair.request_kind == "speed+step" \
                and not pair.model.is_paper:
            table = style_diagnosis(pair, by_name[pair.target]).reset_index(names="group")
            print(f"\n### {pair.source} → {pair.target} (cm)\n")
            print(markdown_table(table, floatfmt=".1f"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
