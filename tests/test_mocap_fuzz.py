"""Mutated real files: reading either succeeds or raises MocapFormatError, never anything else.

Each example deletes, duplicates or swaps lines and corrupts tokens of a short real clip (the
hierarchy and the first frames of 07_12.bvh; 08.asf with the first frames of its AMC). A
deadline per example catches hangs.
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from test_mocap_clips import available
from walkfit.errors import MocapFormatError
from walkfit.mocap import load_asf_amc, load_bvh, read_asf

GARBAGE = ["nan", "inf", "-inf", "1e999", "x", "", "{", "}", "JOINT", "End", "Site", "OFFSET",
           "CHANNELS", "3", "-1", "99999999999999999999", "0x1F", "1,5", "\x00", "\u00e9\u2603",
           "Frames:", "MOTION", "root", "begin", "end", ":bonedata", "dof", "rx", "axis"]

mutation = st.one_of(
    st.tuples(st.just("delete"), st.integers(0, 10 ** 6)),
    st.tuples(st.just("duplicate"), st.integers(0, 10 ** 6)),
    st.tuples(st.just("swap"), st.integers(0, 10 ** 6), st.integers(0, 10 ** 6)),
    st.tuples(st.just("token"), st.integers(0, 10 ** 6), st.integers(0, 50), st.sampled_from(GARBAGE)),
    st.tuples(st.just("truncate"), st.integers(0, 10 ** 6)),
)


def mutate(lines, ops):
    lines = list(lines)
    for op in ops:
        if not lines:
            break
        k = op[1] % len(lines)
        if op[0] == "delete":
            del lines[k]
        elif op[0] == "duplicate":
            lines.insert(k, lines[k])
        elif op[0] == "swap":
            j = op[2] % len(lines)
            lines[k], lines[j] = lines[j], lines[k]
        elif op[0] == "token":
            parts = lines[k].split()
            if parts:
                parts[op[2] % len(parts)] = op[3]
            else:
                parts = [op[3]]
            lines[k] = " ".join(parts)
        else:  # truncate the file in the middle of line k
            lines = lines[:k] + [lines[k][: len(lines[k]) // 2]]
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def short_bvh(cmu_dir):
    lines = (cmu_dir / "07_12.bvh").read_text().splitlines()
    motion = next(i for i, s in enumerate(lines) if s.strip() == "MOTION")
    head = lines[: motion + 3]
    head[motion + 1] = "Frames: 6"
    return head + lines[motion + 3: motion + 9]


@pytest.fixture(scope="module")
def short_amc(cmu_dir):
    asf = (cmu_dir / "08.asf").read_text().splitlines()
    amc = (cmu_dir / available("08_01.amc", "08_07.amc")).read_text().splitlines()
    return asf, amc[: amc.index("5")]


def check_motion(motion):
    pos = motion.positions()
    assert np.all(np.isfinite(pos)) and motion.n_frames >= 1


FUZZ = settings(max_examples=40, deadline=2000, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


@FUZZ
@given(ops=st.lists(mutation, min_size=1, max_size=3))
@example(ops=[("truncate", 1)])  # "ROOT" cut before its name: once an IndexError
def test_mutated_bvh(short_bvh, ops):
    text = mutate(short_bvh, ops)
    try:
        motion = load_bvh(text, name="07_12.bvh")
    except MocapFormatError as exc:
        assert exc.path == "<upload 07_12.bvh>"
        return
    check_motion(motion)


@FUZZ
@given(ops=st.lists(mutation, min_size=1, max_size=3), target=st.sampled_from(["asf", "amc"]))
def test_mutated_asf_amc(short_amc, ops, target):
    asf, amc = short_amc
    if target == "asf":
        asf = mutate(asf, ops).splitlines()
    else:
        amc = mutate(amc, ops).splitlines()
    try:
        motion = load_asf_amc(read_asf("\n".join(asf) + "\n"), "\n".join(amc) + "\n")
    except MocapFormatError:
        return
    check_motion(motion)


# -- whole clips, mutated, through the whole reading pipeline ----------------------------------

def _fuzz_script():
    import importlib.util
    import sys
    from pathlib import Path

    if "fuzz_inputs" not in sys.modules:
        path = Path(__file__).resolve().parents[1] / "scripts" / "fuzz_inputs.py"
        spec = importlib.util.spec_from_file_location("fuzz_inputs", path)
        module = importlib.util.module_from_spec(spec)
        sys.modules["fuzz_inputs"] = module    # its dataclass looks its module up
        spec.loader.exec_module(module)
    return sys.modules["fuzz_inputs"]


@pytest.fixture(scope="module")
def fuzz_outcomes(cmu_dir):
    """Every case of one round of scripts/fuzz_inputs.py's seeded corpus, with its outcome."""
    from walkfit.mocap import load_reference

    fuzz = _fuzz_script()
    originals = {}
    outcomes = []
    for case in fuzz.corpus(cmu_dir, seed=0, rounds=1):
        outcome, _, ref = fuzz.run_case(case)
        if case.name not in originals:
            originals[case.name] = load_reference(cmu_dir / case.name)
        outcomes.append((case, outcome, ref, originals[case.name]))
    return outcomes


def test_every_mutated_clip_is_a_clear_refusal_or_a_plausible_walk(fuzz_outcomes):
    from walkfit.mocap import HUMAN_RANGES

    kinds = {case.mutation for case, *_ in fuzz_outcomes}
    assert kinds >= {"truncation", "spike", "units", "bom", "line endings",
                     "other subject's skeleton"}
    for case, outcome, ref, _ in fuzz_outcomes:
        assert outcome.startswith(("walk", "refused: ")), (case.mutation, case.name, outcome)
        if ref is not None:   # a walk: finite, a human body
            assert np.all(np.isfinite(ref.positions))
            stature = float(np.median(ref.positions[:, ref.skeleton.index("head_top"), 1]))
            r = HUMAN_RANGES["stature"]
            assert r.low <= stature + 0.2 and stature <= r.high, (case.mutation, case.name)


def test_lossless_mutations_read_as_the_clip_itself(fuzz_outcomes):
    lossless = [(case, outcome, ref, original) for case, outcome, ref, original in fuzz_outcomes
                if case.mutation in ("bom", "line endings")]
    clips = {(case.clip, case.asf_text is None) for case, *_ in fuzz_outcomes}
    assert len(clips) >= 6 and len(lossless) == 2 * len(clips)      # a BOM and mixed endings each
    for case, outcome, ref, original in lossless:
        assert outcome == "walk", (case.mutation, case.name, outcome)
        np.testing.assert_array_equal(ref.positions, original.positions)


def test_an_amc_with_another_subjects_skeleton_warns_or_is_refused(fuzz_outcomes):
    swapped = [outcome for case, outcome, *_ in fuzz_outcomes
               if case.mutation == "other subject's skeleton"]
    assert swapped and all(o in ("walk, warned", "refused: ImplausibleClipError",
                                 "refused: MocapFormatError") for o in swapped)
    assert "walk, warned" in swapped
