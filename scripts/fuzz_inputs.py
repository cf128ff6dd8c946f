"""Mutated real clips through walkfit's whole reading pipeline: counts of outcomes by mutation.

A seeded corpus of mutations of the shipped sample BVH clips (07_01, 07_05, 07_12, 08_07) and of
ASF/AMC pairs of the CMU folder (07_05, 08_01, 35_01, 02_01): truncations, spiked values, wrong
units, byte-order marks, mixed line endings, other subjects' skeletons, a root sent away, wrong
frame times, deleted lines. Each case goes through :func:`walkfit.mocap.load_reference` (reader,
plausibility checks, gait detection) and ends in one outcome:

* ``walk``: a reference walk (``walk, warned`` when a :class:`~walkfit.errors.WalkfitWarning`
  came with it);
* ``refused: <error>``: a :class:`~walkfit.errors.WalkfitError`, by its class;
* ``crash: <exception>``: anything else (a bug);
* ``hang``: no outcome within :data:`CASE_SECONDS`.

``python3 scripts/fuzz_inputs.py [--cmu-dir DIR] [--seed 0] [--rounds 4]`` prints the counts by mutation and
outcome (docs/INPUTS.md quotes them); ``tests/test_mocap_fuzz.py`` runs the same corpus and
asserts that no case crashes or hangs and that lossless mutations (BOM, line endings) read as the
clip itself.
"""
from __future__ import annotations

import argparse
import signal
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from walkfit.mocap import SHARED_CLIP_FOLDER

#: The sample BVH clips walkfit ships, and ASF/AMC pairs of the CMU folder.
BVH_CLIPS = ("07_01", "07_05", "07_12", "08_07")
AMC_CLIPS = ("07_05", "08_01", "35_01", "02_01", "08_07")   # 08_07.amc: the offline tests' conversion
#: Values a spike puts in place of one number of the motion.
SPIKES = ("1e30", "1e8", "-1e5", "1e300", "720")
#: Factors on a BVH's OFFSETs, and ``:units length`` values of an ASF (CMU's is 0.45).
BVH_UNIT_FACTORS = (0.01, 0.1, 10.0, 100.0)
ASF_LENGTHS = ("0.0045", "0.045", "1", "4.5")
#: Factors on a BVH's Frame Time.
FRAME_TIME_FACTORS = (0.01, 0.1, 10.0)
#: Longest a case may take before it counts as a hang.
CASE_SECONDS = 30
BOM = "\ufeff"
#: Mutations whose file holds the same motion as the clip (the outcome must be that walk).
LOSSLESS = ("bom", "line endings")


@dataclass
class Case:
    """One mutated clip: its mutation, the clip, the motion text and the ASF text (AMC only)."""

    mutation: str
    clip: str
    text: str
    asf_text: str | None = None
    asf_name: str | None = None

    @property
    def name(self) -> str:
        return f"{self.clip}.{'amc' if self.asf_text is not None else 'bvh'}"


def _motion_start(lines, kind) -> int:
    if kind == "bvh":
        return next(i for i, s in enumerate(lines) if s.strip() == "MOTION") + 3
    return next(i for i, s in enumerate(lines) if s.strip() == "1")


def _spike(lines, start, rng, kind):
    lines = list(lines)
    k = int(rng.integers(start, len(lines)))
    while kind == "amc" and len(lines[k].split()) < 2:
        k = int(rng.integers(start, len(lines)))
    parts = lines[k].split()
    first = 0 if kind == "bvh" else 1
    parts[int(rng.integers(first, len(parts)))] = str(rng.choice(SPIKES))
    lines[k] = " ".join(parts)
    return lines


def _endings(lines, rng):
    ends = rng.choice(["\n", "\r\n", "\r"], len(lines))
    return "".join(line + end for line, end in zip(lines, ends))


def _mutations(text, kind, rng, asf_text=None):
    """(mutation, motion text, asf text) for one clip: every kind once."""
    lines = text.splitlines()
    start = _motion_start(lines, kind)
    joined = "\n".join
    cut = int(len(text) * rng.uniform(0.05, 0.95))
    yield "truncation", text[:cut], asf_text
    yield "spike", joined(_spike(lines, start, rng, kind)) + "\n", asf_text
    yield "bom", BOM + text, None if asf_text is None else BOM + asf_text
    yield "line endings", _endings(lines, rng), None if asf_text is None else _endings(
        asf_text.splitlines(), rng)
    keep = [k for k in range(len(lines)) if not (start <= k < start + int(rng.integers(1, 40)))]
    yield "deleted lines", joined(lines[k] for k in keep) + "\n", asf_text
    if kind == "bvh":
        factor = float(rng.choice(BVH_UNIT_FACTORS))
        scaled = [_scale_offset(line, factor) for line in lines]
        yield "units", joined(scaled) + "\n", None
        frame_time = next(i for i in range(start - 3, start) if lines[i].startswith("Frame Time"))
        timed = list(lines)
        value = float(lines[frame_time].split(":")[1]) * float(rng.choice(FRAME_TIME_FACTORS))
        timed[frame_time] = f"Frame Time: {value:.8g}"
        yield "frame time", joined(timed) + "\n", None
        height = str(rng.choice(["1e300", "5e3"]))
        raised = [line if k < start else _set_column(line, 1, height)
                  for k, line in enumerate(lines)]
        yield "root height", joined(raised) + "\n", None
    else:
        length = str(rng.choice(ASF_LENGTHS))
        yield "units", text, asf_text.replace("length 0.45", f"length {length}", 1)
        height = str(rng.choice(["1e300", "5e3"]))
        raised = [_set_column(line, 2, height) if line.startswith("root ") and k >= start else line
                  for k, line in enumerate(lines)]
        yield "root height", joined(raised) + "\n", asf_text


def _scale_offset(line, factor):
    parts = line.split()
    if len(parts) == 4 and parts[0] == "OFFSET":
        return "OFFSET " + " ".join(f"{float(p) * factor:.6g}" for p in parts[1:])
    return line


def _set_column(line, column, value):
    parts = line.split()
    if len(parts) > column:
        parts[column] = value
    return " ".join(parts)


def corpus(cmu_dir, seed: int = 0, rounds: int = 1) -> list[Case]:
    """The seeded corpus: ``rounds`` times every mutation of every clip and every AMC with
    another subject's ASF (each round draws new cuts, spikes, units and skeletons)."""
    rng = np.random.default_rng(seed)
    return [case for _ in range(rounds) for case in _round(Path(cmu_dir), rng)]


def _round(cmu_dir: Path, rng) -> list[Case]:
    """One round over the clips of :data:`BVH_CLIPS` and :data:`AMC_CLIPS` that `cmu_dir` holds
    (an AMC with its subject's ASF)."""
    cases = []
    for clip in [c for c in BVH_CLIPS if (cmu_dir / f"{c}.bvh").is_file()]:
        text = (cmu_dir / f"{clip}.bvh").read_text()
        cases += [Case(m, clip, t) for m, t, _ in _mutations(text, "bvh", rng)]
    amc_clips = [c for c in AMC_CLIPS
                 if (cmu_dir / f"{c}.amc").is_file() and (cmu_dir / f"{c.split('_')[0]}.asf").is_file()]
    subjects = [clip.split("_")[0] for clip in amc_clips]
    for clip, subject in zip(amc_clips, subjects):
        text = (cmu_dir / f"{clip}.amc").read_text()
        asf = (cmu_dir / f"{subject}.asf").read_text()
        cases += [Case(m, clip, t, a, f"{subject}.asf")
                  for m, t, a in _mutations(text, "amc", rng, asf)]
        others = [s for s in subjects if s != subject]
        if not others:
            continue
        other = str(rng.choice(others))
        cases.append(Case("other subject's skeleton", clip, text,
                          (cmu_dir / f"{other}.asf").read_text(), f"{other}.asf"))
    return cases


class _Timeout(Exception):
    pass


def _alarm(signum, frame):
    raise _Timeout


def run_case(case: Case):
    """(outcome, seconds, reference walk or None) of one case; see the module docstring."""
    from walkfit.errors import WalkfitError, WalkfitWarning
    from walkfit.mocap import load_motion, read_asf, reference_from_motion

    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(CASE_SECONDS)
    start = time.perf_counter()
    ref = None
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", WalkfitWarning)
            asf = None if case.asf_text is None else read_asf(case.asf_text.encode(),
                                                              name=case.asf_name)
            motion = load_motion(case.text.encode(), asf=asf, name=case.name)
            ref = reference_from_motion(motion, case.clip)
        warned = any(issubclass(w.category, WalkfitWarning) for w in caught)
        outcome = "walk, warned" if warned else "walk"
    except _Timeout:
        outcome = "hang"
    except WalkfitError as exc:
        outcome = f"refused: {type(exc).__name__}"
    except Exception as exc:  # noqa: BLE001 - a crash is what the corpus looks for
        outcome = f"crash: {type(exc).__name__}: {exc}"[:120]
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    return outcome, time.perf_counter() - start, ref


def main(argv=None) -> int:
    import pandas as pd

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default_dir = SHARED_CLIP_FOLDER
    parser.add_argument("--cmu-dir", type=Path, default=default_dir)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rounds", type=int, default=4, help="rounds of mutations (default 4)")
    args = parser.parse_args(argv)
    rows = []
    for case in corpus(args.cmu_dir, args.seed, args.rounds):
        outcome, seconds, _ = run_case(case)
        rows.append({"mutation": case.mutation, "outcome": outcome, "seconds": seconds})
    frame = pd.DataFrame(rows)
    table = pd.crosstab(frame.mutation, frame.outcome, margins=True, margins_name="total")
    print(f"{len(frame)} cases (seed {args.seed}, {args.rounds} rounds); "
          f"slowest {frame.seconds.max():.2f} s, "
          f"all {frame.seconds.sum():.1f} s")
    print(table.to_string())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
