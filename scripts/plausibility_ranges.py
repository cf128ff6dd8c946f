"""What walkfit's plausibility checks measure on every CMU walk of ``../shared/mocap/cmu``.

For each BVH and AMC clip: frame rate, the largest joint distance from the root, stature (head
top above the floor), leg length (hip to ankle), duty factor, flight fraction, walking speed,
step length and step height, measured as :mod:`walkfit.mocap._plausibility` measures them, and the
extremes over the clips; the "CMU" figures of ``HUMAN_RANGES`` are these.

``python3 scripts/plausibility_ranges.py [--cmu-dir DIR]``
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from walkfit.mocap import (
    SHARED_CLIP_FOLDER,
    cut_cycle,
    detect_gait_events,
    foot_contact,
    loa1_positions,
    load_motion,
    normalise_heading,
    plausibility_measures,
    toe_tip_positions,
)
from walkfit.walk import LOA1_JOINTS

J = {name: k for k, name in enumerate(LOA1_JOINTS)}


def measures(path: Path) -> dict:
    motion = load_motion(path)
    pos = motion.positions()
    d = pos - motion.root_positions[:, None]
    walked = normalise_heading(motion)
    every = walked.positions()
    t = loa1_positions(walked, every)
    events = detect_gait_events(t, walked.frame_rate, toe_tip_positions(walked, every))
    cycle = cut_cycle(events)
    contact = foot_contact(t)
    legs = np.mean([np.linalg.norm(t[:, J[f"{s}_hip"]] - t[:, J[f"{s}_knee"]], axis=-1)
                    + np.linalg.norm(t[:, J[f"{s}_knee"]] - t[:, J[f"{s}_ankle"]], axis=-1)
                    for s in "lr"])
    gait = plausibility_measures(t, events.walking_speed, cycle.start, cycle.stop)
    return {"clip": path.name, "frame rate": motion.frame_rate,
            "joint distance from the root": float(np.linalg.norm(d, axis=-1).max()),
            "stature": float(np.median(t[:, J["head_top"], 1])), "leg length": float(legs),
            "duty factor": float(contact.mean()),
            "flight fraction": float(np.mean(~contact.any(axis=1))),
            **dict(zip(("walking speed", "step length", "step height"), gait))}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cmu-dir", type=Path,
                        default=SHARED_CLIP_FOLDER)
    args = parser.parse_args(argv)
    clips = sorted(p for p in args.cmu_dir.iterdir() if p.suffix in (".bvh", ".amc"))
    table = pd.DataFrame([measures(p) for p in clips]).set_index("clip")
    with pd.option_context("display.width", 200, "display.float_format", "{:.3f}".format):
        print(table.to_string())
        print(pd.DataFrame({"min": table.min(), "max": table.max()}).T.to_string())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
