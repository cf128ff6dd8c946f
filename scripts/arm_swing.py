"""How real walkers swing their arms: the data behind ``walkfit.walk.ARM_CENTRE_DEG``.

For every walking clip found (one file per trial: the ``.bvh`` when there is one, else the
``.amc``), the reference cycle (:func:`walkfit.mocap.load_reference`) gives each upper arm's
sagittal angle from the vertical (shoulder -> elbow, forward positive, as the generator measures
``A``) at every frame. Prints, per clip and arm, the angle's range, midpoint and mean, and the
elbow flexion (forearm angle minus upper-arm angle) at the arm's rearmost and foremost frames;
then the median over clips of the per-clip mean angle (both arms), which is what the generator's
``ARM_CENTRE_DEG`` is set to (rounded to a whole degree).

Usage::

    python scripts/arm_swing.py [--cmu-dir ../shared/mocap/cmu]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from walkfit.mocap import (
    SHARED_CLIP_FOLDER,
    WALKING_TRIALS,
    load_reference,
)


def sagittal_angle(v: np.ndarray) -> np.ndarray:
    """Angle (degrees) of vectors ``v`` (F, 3) from the downward vertical, forward (+z) positive."""
    return np.degrees(np.arctan2(v[:, 2], -v[:, 1]))


def arm_table(cmu_dir: Path) -> pd.DataFrame:
    rows = []
    for trial in WALKING_TRIALS:
        path = next((cmu_dir / f"{trial}{ext}" for ext in (".bvh", ".amc")
                     if (cmu_dir / f"{trial}{ext}").is_file()), None)
        if path is None:
            continue
        ref = load_reference(path)
        P, sk = ref.positions, ref.skeleton
        for side in ("l", "r"):
            sh, el, wr = (P[:, sk.index(f"{side}_{j}")] for j in ("shoulder", "elbow", "wrist"))
            upper = sagittal_angle(el - sh)
            flexion = sagittal_angle(wr - el) - upper
            rows.append({"clip": path.name, "arm": side, "min": upper.min(), "max": upper.max(),
                         "midpoint": 0.5 * (upper.min() + upper.max()), "mean": upper.mean(),
                         "elbow at rearmost": flexion[np.argmin(upper)],
                         "elbow at foremost": flexion[np.argmax(upper)]})
    return pd.DataFrame(rows)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cmu-dir", type=Path, default=SHARED_CLIP_FOLDER)
    args = parser.parse_args(argv)
    table = arm_table(args.cmu_dir)
    if table.empty:
        parser.error(f"no walking clip ({', '.join(WALKING_TRIALS)}) found in {args.cmu_dir}")
    with pd.option_context("display.float_format", "{:.1f}".format, "display.width", 160):
        print("upper-arm angle from the vertical (deg, forward +) and elbow flexion (deg)")
        print(table.to_string(index=False))
    per_clip = table.groupby("clip")["mean"].mean()
    print(f"\nmedian over {len(per_clip)} clips of the mean upper-arm angle: "
          f"{per_clip.median():.1f} deg (range {per_clip.min():.1f} to {per_clip.max():.1f})")
    print(f"clips whose mean upper-arm angle is behind the vertical: "
          f"{int((per_clip < 0).sum())} of {len(per_clip)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
