"""``python -m walkfit adapt``: the command line of the directed walk."""
from __future__ import annotations

import json

import numpy as np
import pytest

from walkfit.cli import main
from walkfit.directing import DEFAULT_RULE, WalkRequest, adapt_walk, walk_gait
from walkfit.experiments._adaptation import CANDIDATES, compare_pair, fit_walk, leave_one_out_rules
from walkfit.mocap import load_motion, resolve_clip
from walkfit.walk import ModelSpec


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture()
def clip_folder(cmu_dir, monkeypatch):
    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(cmu_dir))
    return cmu_dir


def test_adapt_without_speed_or_target_is_refused_naming_both(capsys):
    code, _, err = run(capsys, "adapt", "synthetic:1")
    assert code == 2 and "--speed" in err and "--to" in err


def test_adapt_refuses_a_speed_out_of_range_naming_it(capsys):
    code, _, err = run(capsys, "adapt", "synthetic:1", "--speed", "7")
    assert code == 2 and "speed = 7.0" in err


def test_adapt_refuses_step_length_and_cadence_together(capsys):
    with pytest.raises(SystemExit):
        main(["adapt", "synthetic:1", "--speed", "1.2", "--step-length", "0.7", "--cadence", "100"])
    assert "not allowed with" in capsys.readouterr().err


def test_adapt_refuses_an_unknown_model_naming_it(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["adapt", "synthetic:1", "--speed", "1.2", "--model", "wings"])
    assert exit_info.value.code == 2 and "wings" in capsys.readouterr().err


def test_adapt_json_is_the_library_adaptation(capsys):
    code, out, _ = run(capsys, "adapt", "synthetic:1", "--speed", "1.5", "--cadence", "118",
                       "--model", "arm_lag", "--evaluations", "60", "--json")
    assert code == 0
    rep = json.loads(out)
    from walkfit.mocap import synthetic_reference

    ref = synthetic_reference(seed=1)
    model = ModelSpec(["arm_lag"])
    fit = fit_walk(ref, model, evaluations=60, seed=0)
    ad = adapt_walk(fit.x, WalkRequest(1.5, cadence=118), ref, model=model, rule=DEFAULT_RULE)
    assert rep["source_objective"] == fit.fun
    assert rep["adapted"]["phase_frames"] == list(ad.phase_frames)
    assert [rep["adapted"]["vector"][n] for n in model.names] == ad.vector.tolist()
    assert rep["adapted"]["cadence"] == pytest.approx(ad.cadence)
    assert "comparisons" not in rep


def test_adapt_writes_the_requested_cycles_as_bvh(capsys, tmp_path):
    path = tmp_path / "walk.bvh"
    code, out, _ = run(capsys, "adapt", "synthetic:1", "--speed", "1.3", "--evaluations", "40",
                       "--cycles", "3", "--save-bvh", str(path))
    assert code == 0 and f"wrote {path}" in out
    motion = load_motion(path)
    rep_frames = [int(s) for s in out.split("phase frames (")[-1].split(")")[0].split(",")]
    assert motion.n_frames == 3 * 2 * sum(rep_frames)
    root = motion.root_positions
    assert root[-1, 2] > root[0, 2]                     # it walks forward


@pytest.mark.slow
def test_adapt_to_a_target_gives_the_table_numbers(capsys, clip_folder):
    """The speed request takes the rule measured without the source's performer when every speed
    clip is at hand (../shared), else the default rule, and says which."""
    from walkfit.directing import DEFAULT_RULE
    from walkfit.experiments import SPEED_CLIPS

    code, out, _ = run(capsys, "adapt", "07_12", "--to", "07_01", "--model", "all", "--json")
    assert code == 0
    rep = json.loads(out)
    source, target = (resolve_clip(n, folders=[clip_folder]) for n in ("07_12", "07_01"))
    model = ModelSpec("all")
    kinds = [c["request"]["kind"] for c in rep["comparisons"]]
    assert kinds == ["speed", "speed+step"]
    held = {p.stem for p in clip_folder.iterdir()}
    if set(SPEED_CLIPS) <= held:
        rule = leave_one_out_rules([resolve_clip(n, folders=[clip_folder]) for n in SPEED_CLIPS])["07"]
    else:
        rule = DEFAULT_RULE
    assert ("without performer 07" in json.dumps(rep)) == (rule is not DEFAULT_RULE)
    pair = compare_pair(source, target, model, request="speed", rule=rule)
    for name in CANDIDATES:
        assert rep["comparisons"][0]["candidates"][name]["objective"] == pytest.approx(
            pair.table.loc[name, "objective"], rel=1e-12)
    step = rep["comparisons"][1]
    assert step["request"]["step_length"] == pytest.approx(walk_gait(target).step_length)
    assert np.isclose(step["ratio_to_floor"],
                      step["candidates"]["adapted"]["objective"]
                      / step["candidates"][CANDIDATES[4]]["objective"])


def test_adapt_to_a_target_prints_the_baselines(capsys, clip_folder):
    code, out, _ = run(capsys, "adapt", "07_12", "--to", "07_01", "--speed", "1.4",
                       "--evaluations", "200")
    assert code == 0
    for name in CANDIDATES:
        assert name in out
    assert "request: 1.400 m/s" in out and "adapted / floor" in out
