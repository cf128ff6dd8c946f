"""Inputs that lie: byte-order marks, junk files, implausible clips, budgets, destinations."""
from __future__ import annotations

import re
import warnings

import numpy as np
import pytest

from conftest import clip_files
from test_mocap_clips import available
from test_result_scripts import script
from walkfit.errors import ImplausibleClipError, MocapFormatError, SkeletonMismatchWarning, WalkfitError
from walkfit.mocap import (
    HUMAN_RANGES,
    foot_contact,
    load_asf_amc,
    load_bvh,
    load_motion,
    load_reference,
    plausibility_measures,
    read_asf,
)
from walkfit.mocap._loading import clip_gait
from walkfit.mocap._motion import SNIFF_BYTES

BOM = "\ufeff".encode()


#: An AMC of subject 08 (CRLF, as CMU's): 08_01, or offline the conversion of 08_07.bvh.
AMC_08 = available("08_01.amc", "08_07.amc")


def _head_amc(cmu_dir, frames=4):
    amc = (cmu_dir / AMC_08).read_text().splitlines()
    return "\n".join(amc[: amc.index(str(frames + 1))]) + "\n"


@pytest.mark.parametrize("as_path", [False, True])
def test_a_byte_order_mark_is_read_in_a_bvh_file(cmu_dir, tmp_path, as_path):
    data = (cmu_dir / "07_12.bvh").read_bytes()
    source = tmp_path / "bom.bvh" if as_path else BOM + data
    if as_path:
        source.write_bytes(BOM + data)
    with_bom, plain = load_bvh(source, name="bom.bvh"), load_bvh(data, name="plain.bvh")
    assert with_bom.skeleton.names == plain.skeleton.names
    assert np.array_equal(with_bom.positions(), plain.positions())


def test_a_byte_order_mark_is_read_in_an_asf_file(cmu_dir):
    data = (cmu_dir / "08.asf").read_bytes()
    with_bom, plain = read_asf(BOM + data, name="bom.asf"), read_asf(data, name="plain.asf")
    assert with_bom.bones == plain.bones and np.array_equal(with_bom.vectors, plain.vectors)


@pytest.mark.parametrize("as_path", [False, True])
def test_a_byte_order_mark_is_read_in_an_amc_file(cmu_dir, tmp_path, as_path):
    asf = read_asf(cmu_dir / "08.asf")
    text = _head_amc(cmu_dir)
    source = tmp_path / AMC_08 if as_path else BOM + text.encode()
    if as_path:
        source.write_bytes(BOM + text.encode())
    with_bom, plain = load_asf_amc(asf, source, name="bom.amc"), load_asf_amc(asf, text.encode())
    assert with_bom.n_frames == plain.n_frames == 4
    assert np.array_equal(with_bom.positions(), plain.positions())


def _junk(size, seed=0):
    import string

    alphabet = np.frombuffer(string.printable.encode(), dtype=np.uint8)
    return np.random.default_rng(seed).choice(alphabet, size).tobytes()


@pytest.mark.parametrize("reader,words", [
    (load_bvh, "expected 'HIERARCHY'"),
    (read_asf, "not an ASF file"),
    (lambda source: load_asf_amc(read_asf(_TINY_ASF), source), "not an AMC file"),
])
def test_junk_is_refused_after_reading_a_bounded_prefix(tmp_path, monkeypatch, reader, words):
    path = tmp_path / "junk"
    path.write_bytes(b"xyz " + _junk(200_000))
    read = []
    real_open = open

    class Counting:
        def __init__(self, handle):
            self.handle = handle

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.handle.close()

        def read(self, n=-1):
            data = self.handle.read(n)
            read.append(len(data))
            return data

        def seek(self, k):
            self.handle.seek(k)

    def counting_open(file, mode="r", *args, **kwargs):
        handle = real_open(file, mode, *args, **kwargs)
        return Counting(handle) if str(file) == str(path) else handle

    monkeypatch.setattr("builtins.open", counting_open)
    with pytest.raises(MocapFormatError, match=words) as err:
        reader(path)
    assert str(path) in str(err.value)
    assert sum(read) <= SNIFF_BYTES


_TINY_ASF = """:units
  length 1
  angle deg
:root
  order TX TY TZ RX RY RZ
  axis XYZ
  position 0 0 0
  orientation 0 0 0
:bonedata
  begin
    name shin
    direction 0 -1 0
    length 10
    axis 0 0 0 XYZ
    dof rx
  end
:hierarchy
  begin
    root shin
  end
"""


# -- plausibility of a walk ------------------------------------------------------------------

def _bvh_lines(cmu_dir, name="07_01.bvh"):
    return (cmu_dir / name).read_text().splitlines()


def _write(tmp_path, name, lines):
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return path


#: One motion channel of a BVH file's lines replaced (scripts/input_cases.py's cases do the same).
_set_channel = script("input_cases").set_channel


#: Every walk of the tests' CMU folder (conftest.clip_files).
CMU_WALKS = [name for name in clip_files() if name.endswith((".bvh", ".amc"))]


@pytest.mark.parametrize("name", CMU_WALKS)
def test_every_cmu_walk_is_plausible_and_its_measures_lie_inside_the_ranges(cmu_dir, name):
    motion = load_motion(cmu_dir / name)
    walked, targets, events, cycle = clip_gait(motion)
    assert foot_contact(targets).mean() > HUMAN_RANGES["duty factor"].low
    measures = plausibility_measures(targets, events.walking_speed, cycle.start, cycle.stop)
    for quantity, value in zip(("walking speed", "step length", "step height"), measures):
        r = HUMAN_RANGES[quantity]
        assert r.low < value < r.high, (quantity, value)


@pytest.mark.parametrize("column,words", [
    (10, r"line \d+: frame 101 has a rotation of 1e\+08 degrees"),   # a joint's rotation
    (1, "largest root coordinate"),         # the root's height channel
])
def test_a_spiked_channel_is_refused_naming_what_it_spiked(cmu_dir, tmp_path, column, words):
    lines = _set_channel(_bvh_lines(cmu_dir), 100, column, "1e8")
    path = _write(tmp_path, "spiked.bvh", lines)
    with pytest.raises(WalkfitError, match=words) as err:
        load_reference(path)
    assert "spiked.bvh" in str(err.value)
    if column == 10:   # the line named is the spiked one
        assert f"line {lines.index('MOTION') + 3 + 100 + 1}:" in str(err.value)


def test_a_huge_offset_and_a_root_sent_away_are_refused(cmu_dir, tmp_path):
    lines = _bvh_lines(cmu_dir)
    k = next(i for i, s in enumerate(lines) if "OFFSET" in s and i > 5)
    lines[k] = "OFFSET 0 1e308 0"
    with pytest.raises(ImplausibleClipError, match="joint distance from the root"):
        load_reference(_write(tmp_path, "offset.bvh", lines))
    lines = _bvh_lines(cmu_dir)
    for frame in range(int(lines[lines.index("MOTION") + 1].split()[1])):
        lines = _set_channel(lines, frame, 1, "1e300")
    with pytest.raises(ImplausibleClipError, match="root.bvh: largest root coordinate"):
        load_reference(_write(tmp_path, "root.bvh", lines))


@pytest.mark.parametrize("length,stature", [("0.0045", "stature 1[0-9][0-9] m"),
                                            ("1", r"stature 0\.6[0-9]* m")])
def test_asf_units_are_checked_against_the_body_size(cmu_dir, tmp_path, length, stature):
    asf = (cmu_dir / "07.asf").read_text()
    assert "length 0.45" in asf
    path = tmp_path / "07.asf"
    path.write_text(asf.replace("length 0.45", f"length {length}", 1))
    with pytest.raises(ImplausibleClipError, match=stature) as err:
        load_reference(cmu_dir / "07_05.amc", asf=path)
    message = str(err.value)
    assert f"':units length {length}'" in message and "07.asf" in message
    assert re.search(r"'length 0\.4[0-9]+'", message)  # the unit the numbers fit


def _lift_in_double_support(motion, lift=0.15):
    """The motion with its whole body raised ``lift`` m whenever both feet touch the ground:
    the double support of a walk becomes a flight phase, as in a run."""
    from walkfit.mocap import Motion

    targets = clip_gait_targets(motion)
    both = foot_contact(targets).all(axis=1)
    root = motion.root_positions.copy()
    root[both, 1] += lift
    return Motion(motion.skeleton, root, motion.local_rotations, motion.frame_rate, motion.source)


def clip_gait_targets(motion):
    from walkfit.mocap import loa1_positions, normalise_heading

    walked = normalise_heading(motion)
    return loa1_positions(walked, walked.positions())


@pytest.mark.parametrize("toe_end_site", [True, False])
def test_a_run_is_refused_by_its_flight_phase_with_or_without_the_toe_end_site(
        cmu_dir, tmp_path, toe_end_site):
    # CMU's runs (09_01) are not in ../shared: a walk whose double support is lifted off the
    # ground stands in for one (flight phases, duty factor below a walk's)
    lines = _bvh_lines(cmu_dir)
    if not toe_end_site:
        toe = lines.index("\t\t\t\t\tJOINT LeftToeBase")
        end = next(i for i in range(toe, toe + 8) if lines[i].strip() == "End Site")
        del lines[end:end + 4]
    walk = load_motion(_write(tmp_path, "07_01.bvh", lines))
    assert ("LeftToeBase_End" in walk.skeleton.names) == toe_end_site
    clip_gait(walk)   # the walk itself passes
    run = _lift_in_double_support(walk)
    with pytest.raises(ImplausibleClipError, match=r"flight fraction 0\.[0-9]+ .*a run, not a walk"):
        clip_gait(run)


def test_a_walk_played_too_fast_is_refused_by_its_speed(cmu_dir):
    from walkfit.mocap import Motion

    walk = load_motion(cmu_dir / "07_01.bvh")
    fast = Motion(walk.skeleton, walk.root_positions, walk.local_rotations,
                  walk.frame_rate * 2.5, walk.source)
    with pytest.raises(ImplausibleClipError, match=r"07_01.bvh: walking speed 3\.[0-9]+ m/s"):
        clip_gait(fast)


def test_a_frame_rate_outside_capture_rates_is_refused(cmu_dir):
    from walkfit.mocap import Motion

    walk = load_motion(cmu_dir / "07_01.bvh")
    slow = Motion(walk.skeleton, walk.root_positions, walk.local_rotations, 5.0, walk.source)
    with pytest.raises(ImplausibleClipError, match="frame rate 5 fps"):
        clip_gait(slow)


def test_an_amc_read_with_another_subjects_asf_warns_and_its_own_does_not(cmu_dir):
    with pytest.warns(SkeletonMismatchWarning, match=f"{AMC_08} is a trial of subject 8 .* 07.asf"):
        load_motion(cmu_dir / AMC_08, asf=cmu_dir / "07.asf")
    with warnings.catch_warnings():
        warnings.simplefilter("error", SkeletonMismatchWarning)
        load_motion(cmu_dir / "07_05.amc", asf=cmu_dir / "07.asf")
        load_motion(cmu_dir / AMC_08)


def test_the_cli_shows_the_mismatch_as_one_warning_line(cmu_dir, capsys):
    from walkfit.cli import main

    assert main(["inspect", str(cmu_dir / AMC_08), "--asf", str(cmu_dir / "07.asf")]) == 0
    err = capsys.readouterr().err
    assert f"walkfit: warning: {AMC_08} is a trial of subject 8" in err
    assert "warnings.warn" not in err


@pytest.mark.data
def test_the_app_shows_the_mismatch_as_a_warning(cmu_dir):
    from test_app_pages import open_page
    from test_app_reference import upload

    at = open_page()
    upload(at, ("07.asf", (cmu_dir / "07.asf").read_bytes()),
           (AMC_08, (cmu_dir / AMC_08).read_bytes()))
    assert not at.error, [e.value for e in at.error]
    assert any("subject 8" in w.value and "07.asf" in w.value for w in at.warning)
    upload(at, ("07.asf", (cmu_dir / "07.asf").read_bytes()),
           ("07_05.amc", (cmu_dir / "07_05.amc").read_bytes()))
    assert not at.warning


# -- budgets ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def synthetic_objective():
    from walkfit.fitting import WalkObjective
    from walkfit.mocap import synthetic_reference

    return WalkObjective(synthetic_reference(seed=0))


def _cli(args, capsys):
    from walkfit.cli import main

    try:
        code = main(args)
    except SystemExit as exc:      # argparse's refusal
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("args,words", [
    (["fit", "synthetic", "--iterations", "100000000"], "--iterations: expected an integer in (0, 1e+06]"),
    (["fit", "synthetic", "--method", "least-squares", "--max-nfev", "100000000"], "--max-nfev"),
    (["bench", "--batch", "1000000000"], "--batch: expected an integer in (0, 65536]"),
    (["bench", "--seconds", "1e9"], "--seconds: expected a number in (0, 600]"),
])
def test_budgets_past_their_bound_are_refused_at_once(args, words, capsys):
    code, out, err = _cli(args, capsys)
    assert code == 2 and words in err and not out


def test_library_budgets_are_bounded(synthetic_objective):
    from walkfit.cli._fit import MAX_BENCH_BATCH, MAX_BENCH_SECONDS, measure
    from walkfit.fitting import anneal, fit_least_squares
    from walkfit.fitting._annealing import MAX_ITERATIONS
    from walkfit.fitting._least_squares import MAX_NFEV

    x0 = synthetic_objective.default_vector()
    with pytest.raises(ValueError, match=r"iterations = 1000001 is outside \[1, 1e\+06\]"):
        anneal(synthetic_objective, x0, iterations=MAX_ITERATIONS + 1)
    with pytest.raises(ValueError, match="max_nfev = 1000001 is outside"):
        fit_least_squares(synthetic_objective, x0, max_nfev=MAX_NFEV + 1)
    with pytest.raises(ValueError, match="batch"):
        measure(batch=MAX_BENCH_BATCH + 1)
    with pytest.raises(ValueError, match="seconds"):
        measure(seconds=MAX_BENCH_SECONDS * 2)


def test_a_least_squares_budget_below_one_step_is_refused(synthetic_objective, capsys):
    from walkfit.fitting import fit_least_squares

    x0 = synthetic_objective.default_vector()
    steps = x0.size + 2
    with pytest.raises(ValueError, match=f"max_nfev = {steps - 1} is too small for one step"):
        fit_least_squares(synthetic_objective, x0, max_nfev=steps - 1)
    assert fit_least_squares(synthetic_objective, x0, max_nfev=steps).nit >= 1
    code, out, err = _cli(["fit", "synthetic", "--method", "least-squares", "--max-nfev", "2"],
                          capsys)
    assert code == 2 and "max_nfev = 2 is too small for one step" in err and not out


@pytest.mark.parametrize("settings", [{"t0": 1e308}, {"c": 1e-300}])
def test_annealing_that_accepts_every_move_warns(synthetic_objective, settings):
    from walkfit.errors import SearchWarning
    from walkfit.fitting import anneal

    with pytest.warns(SearchWarning, match="accepted almost every move") as caught:
        result = anneal(synthetic_objective, synthetic_objective.default_vector(),
                        iterations=600, seed=0, **settings)
    uphill = result.trace[(result.trace.phase == "sa") & (result.trace.delta > 0)]
    assert uphill.accepted.mean() > 0.95    # what the warning says, from the trace
    assert "uphill moves" in str(caught[0].message)


@pytest.mark.parametrize("schedule", ["linear", "cos", "power", "tanh"])
def test_the_papers_settings_do_not_warn(synthetic_objective, schedule):
    from walkfit.errors import SearchWarning
    from walkfit.fitting import anneal

    with warnings.catch_warnings():
        warnings.simplefilter("error", SearchWarning)
        anneal(synthetic_objective, synthetic_objective.default_vector(), iterations=600, seed=0,
               schedule=schedule)


def test_a_linear_schedule_at_the_float_maximum_stays_finite():
    from walkfit.fitting import temperature_schedule

    t = temperature_schedule("linear", 1e308, 1000)
    assert np.all(np.isfinite(t)) and t[0] == 1e308 and t[-1] == 0 and np.all(np.diff(t) <= 0)


def test_a_sampling_period_leaving_fewer_than_three_frames_warns(synthetic_objective):
    from walkfit.errors import SearchWarning
    from walkfit.fitting import WalkObjective

    ref = synthetic_objective.reference
    n = ref.phase_frames.cycle_frames
    largest = (n - 1) // 2
    with pytest.warns(SearchWarning, match=f"samples 1 frame.*at most {largest}"):
        WalkObjective(ref, sampling_period=10000)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SearchWarning)
        assert len(WalkObjective(ref, sampling_period=largest).frames) == 3
    with pytest.warns(SearchWarning):
        assert len(WalkObjective(ref, sampling_period=largest + 1).frames) == 2


# -- no result lost --------------------------------------------------------------------------

def test_save_bvh_in_a_missing_folder_is_refused_before_the_fit(tmp_path, capsys):
    target = tmp_path / "missing" / "x.bvh"
    code, out, err = _cli(["fit", "synthetic", "--iterations", "50", "--save-bvh", str(target)],
                          capsys)
    assert code == 2 and "does not exist" in err and str(target) in err
    assert not out          # nothing was fitted
    assert list(tmp_path.iterdir()) == []


def test_save_bvh_on_a_folder_is_refused_and_leaves_nothing(tmp_path, capsys):
    folder = tmp_path / "out"
    folder.mkdir()
    code, out, err = _cli(["fit", "synthetic", "--iterations", "50", "--save-bvh", str(folder)],
                          capsys)
    assert code == 2 and "it is a folder" in err and not out
    assert [p.name for p in tmp_path.iterdir()] == ["out"] and not list(folder.iterdir())


def test_a_destination_lost_during_the_fit_still_prints_the_result(tmp_path, capsys, monkeypatch):
    import walkfit.cli._fit as fit_cli

    folder = tmp_path / "out"
    folder.mkdir()
    target = folder / "x.bvh"
    checked = []
    real_check = fit_cli.check_destination

    def check_then_lose(path, what):
        checked.append(real_check(path, what))
        folder.rmdir()          # the folder goes away while the fit runs
        return checked[-1]

    monkeypatch.setattr(fit_cli, "check_destination", check_then_lose)
    code, out, err = _cli(["fit", "synthetic", "--iterations", "50", "--save-bvh", str(target)],
                          capsys)
    assert checked == [target]
    assert code == 2 and "objective (m^2): before" in out and "attributes:" in out
    assert "wrote" not in out
    assert f"cannot write {target}" in err and "result is printed above" in err
    assert list(tmp_path.iterdir()) == []


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    import os

    from walkfit.errors import OutputError
    from walkfit.mocap._destinations import write_atomic

    path = tmp_path / "walk.bvh"
    path.write_text("old\n")

    def refuse(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(OutputError, match="walk.bvh: No space left on device"):
        write_atomic(path, "new\n")
    assert [p.name for p in tmp_path.iterdir()] == ["walk.bvh"] and path.read_text() == "old\n"


@pytest.mark.parametrize("command", [["table2", "--clips", "synthetic", "--runs", "2", "--iterations", "50"],
                                     ["compare", "--clips", "synthetic", "--budget", "300"]])
def test_experiment_outputs_are_checked_before_the_runs(tmp_path, capsys, command):
    target = tmp_path / "missing" / "table.csv"
    code, out, err = _cli(command + ["--csv", str(target)], capsys)
    assert code == 2 and "--csv: cannot write" in err and "does not exist" in err
    assert not out and list(tmp_path.iterdir()) == []


def test_a_real_hierarchy_followed_by_junk_is_refused_within_three_times_its_size(cmu_dir, tmp_path):
    import tracemalloc

    head = (cmu_dir / "07_01.bvh").read_text().split("MOTION")[0].encode()
    header = head + b"MOTION\nFrames: 100000\nFrame Time: 0.0083333\n"
    path = tmp_path / "header_then_junk.bvh"
    path.write_bytes(header + b"x" + _junk(5_000_000))
    load_bvh(cmu_dir / "07_12.bvh")       # imports and first calls outside the measurement
    tracemalloc.start()
    try:
        with pytest.raises(MocapFormatError, match="value 'x.*' is not a number") as err:
            load_bvh(path)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert err.value.line == header.count(b"\n") + 1      # the first frame's line
    assert peak < 3 * path.stat().st_size
