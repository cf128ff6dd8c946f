"""``python -m walkfit fit`` and ``bench``."""
from __future__ import annotations

import argparse
import json

import numpy as np
import pytest

from walkfit.cli import _fit as fit_cli
from walkfit.cli import main
from walkfit.fitting import GROUPS, WalkObjective, anneal
from walkfit.mocap import synthetic_reference
from walkfit.walk import VECTOR_NAMES


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_fit_synthetic_json_matches_the_library(capsys):
    code, out, _ = run(capsys, "fit", "synthetic:2", "--iterations", "120", "--seed", "4",
                       "--schedule", "cos", "--json")
    assert code == 0
    rep = json.loads(out)
    ref = synthetic_reference(seed=2)
    f = WalkObjective(ref)
    x0 = f.default_vector()
    r = anneal(f, x0, schedule="cos", iterations=120, seed=4)
    assert rep["objective_before"] == f(x0)
    assert rep["objective_after"] == r.fun
    assert rep["nit"] == 120 and rep["local_search_iterations"] == r.n_local
    assert [rep["attributes"][n]["fitted"] for n in VECTOR_NAMES] == r.x.tolist()
    assert [rep["attributes"][n]["hidden"] for n in VECTOR_NAMES] == ref.hidden_vector.tolist()
    assert set(rep["rms_cm"]["after"]) == set(GROUPS) | {"all"}
    assert rep["rms_cm"]["after"]["ankles"] == pytest.approx(f.rms_cm(r.x)["ankles"])
    assert rep["iterations_per_second"] > 0
    assert rep["converged"] == (rep["iterations_to_converge"] is not None)


def test_fit_neighbour_one_attribute_reproduces_anneal(capsys):
    code, out, _ = run(capsys, "fit", "synthetic:1", "--iterations", "100", "--seed", "6",
                       "--neighbour", "one-attribute", "--json")
    assert code == 0
    rep = json.loads(out)
    assert rep["neighbour"] == "one-attribute"
    f = WalkObjective(synthetic_reference(seed=1))
    x0 = f.default_vector()
    one = anneal(f, x0, iterations=100, seed=6, neighbour="one-attribute")
    mixed = anneal(f, x0, iterations=100, seed=6)
    assert [rep["attributes"][n]["fitted"] for n in VECTOR_NAMES] == one.x.tolist()
    assert rep["objective_after"] == one.fun
    assert one.x.tolist() != mixed.x.tolist()
    code, out, _ = run(capsys, "fit", "synthetic:1", "--iterations", "100", "--seed", "6", "--json")
    rep = json.loads(out)
    assert rep["neighbour"] == "mixed"
    assert [rep["attributes"][n]["fitted"] for n in VECTOR_NAMES] == mixed.x.tolist()


def test_fit_calibrates_c_with_the_chosen_neighbour(capsys):
    from walkfit.fitting import calibrate_c

    f = WalkObjective(synthetic_reference(seed=0))
    for neighbour in ("one-attribute", "mixed"):
        code, out, _ = run(capsys, "fit", "synthetic", "--iterations", "20", "--calibrate",
                           "--neighbour", neighbour, "--json")
        assert code == 0
        expected = calibrate_c(f, f.default_vector(), t0=400.0, neighbour=neighbour)
        assert json.loads(out)["c"] == expected


def test_fit_text_report(capsys):
    code, out, _ = run(capsys, "fit", "synthetic", "--iterations", "60", "--no-local-search")
    assert code == 0
    for text in ("objective (m^2): before", "RMS error per joint group (cm)", "step_length",
                 "peak2_y", "iterations/s", "local_search=False", "(0 local search, 60 simulated annealing)",
                 "neighbour=mixed"):
        assert text in out


def test_fit_calibrate_changes_c(capsys):
    code, out, _ = run(capsys, "fit", "synthetic", "--iterations", "30", "--calibrate", "0.2",
                       "--json")
    rep = json.loads(out)
    assert code == 0 and rep["calibrated"] and rep["c"] != 2000.0 and rep["c"] > 0


def test_fit_bad_target_and_options(capsys):
    code, _, err = run(capsys, "fit", "no_such_clip_99", "--iterations", "10")
    assert code == 2 and "no_such_clip_99" in err
    code, _, err = run(capsys, "fit", "synthetic:x")
    assert code == 2 and "integer" in err
    for argv in (["fit", "synthetic", "--schedule", "exp"], ["fit", "synthetic", "--t0", "-1"],
                 ["fit", "synthetic", "--calibrate", "1.5"], ["fit", "synthetic", "--iterations", "0"],
                 ["fit", "synthetic", "--neighbour", "diagonal"]):
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 2


def test_register_on_own_parser():
    parser = argparse.ArgumentParser()
    fit_cli.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["fit", "07_01", "--local-search", "--t0", "100"])
    assert args.func is not None and args.t0 == 100.0 and args.local_search
    assert parser.parse_args(["bench"]).func is not None


def test_bench_json(capsys):
    code, out, _ = run(capsys, "bench", "--json", "--seconds", "0.05", "--batch", "64")
    assert code == 0
    rep = json.loads(out)
    for key in ("single_evals_per_s", "batched_evals_per_s", "sa_iterations_per_s"):
        assert np.isfinite(rep[key]) and rep[key] > 0
    assert rep["batch"] == 64


def test_fit_real_clip(capsys, cmu_dir, monkeypatch):
    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(cmu_dir))
    code, out, _ = run(capsys, "fit", "07_01", "--iterations", "40", "--json")
    assert code == 0
    rep = json.loads(out)
    assert rep["target"] == "07_01" and rep["objective_after"] <= rep["objective_before"]


def test_save_bvh(capsys, tmp_path):
    from walkfit import mocap

    path = tmp_path / "fit.bvh"
    code, out, _ = run(capsys, "fit", "synthetic", "--iterations", "20", "--save-bvh", str(path))
    assert code == 0 and path.is_file() and str(path) in out
    motion = mocap.load_bvh(path)
    assert motion.root_positions.shape[0] == synthetic_reference(seed=0).n_frames


def test_fit_least_squares_matches_the_library(capsys):
    from walkfit.fitting import fit_least_squares

    code, out, _ = run(capsys, "fit", "synthetic:3", "--method", "least-squares", "--max-nfev",
                       "200", "--seed", "2", "--sway", "3", "--json")
    assert code == 0
    rep = json.loads(out)
    ref = synthetic_reference(seed=3, sway=3.0)
    f = WalkObjective(ref)
    r = fit_least_squares(f, f.default_vector(), max_nfev=200, seed=2)
    assert rep["method"] == "least-squares" and rep["objective_after"] == r.fun
    assert rep["nfev"] == r.nfev <= 200 and rep["schedule"] is None
    assert [rep["attributes"][n]["fitted"] for n in VECTOR_NAMES] == r.x.tolist()


def test_fit_reach_penalty_is_the_cliff_objective(capsys):
    code, out, _ = run(capsys, "fit", "synthetic:1", "--iterations", "80", "--reach", "penalty",
                       "--json")
    assert code == 0
    rep = json.loads(out)
    f = WalkObjective(synthetic_reference(seed=1), reach="penalty")
    r = anneal(f, f.default_vector(), iterations=80, seed=0)
    assert rep["reach"] == "penalty" and rep["objective_after"] == r.fun


def test_fit_progress_is_reported_every_two_hundredth_of_the_run():
    calls = []
    callback = fit_cli._progress_callback(lambda done, total: calls.append((done, total)), 1000, 5)
    for k in range(1000):
        assert callback(argparse.Namespace(iteration=k)) is False
    assert len(calls) == 200 and calls[0] == (1, 1000) and calls[-1] == (996, 1000)


def test_fit_quiet_and_non_terminal_runs_draw_no_bar(capsys):
    code, _, err = run(capsys, "fit", "synthetic", "--iterations", "50", "--quiet")
    assert code == 0 and "it/s" not in err and "fit:" not in err
    code, _, err = run(capsys, "fit", "synthetic", "--iterations", "50")   # stderr is captured
    assert code == 0 and "fit:" not in err


def test_fit_extended_model_matches_the_library_and_reports_every_component(capsys):
    from walkfit.fitting import fit_least_squares
    from walkfit.walk import ModelSpec

    code, out, _ = run(capsys, "fit", "synthetic:3", "--method", "least-squares", "--max-nfev", "300",
                       "--model", "torso_lean,arm_lag", "--json")
    assert code == 0
    rep = json.loads(out)
    model = ModelSpec(["arm_lag", "torso_lean"])
    assert rep["model"] == "arm_lag,torso_lean" and rep["extensions"] == list(model.extensions)
    assert list(rep["attributes"]) == list(model.names)
    f = WalkObjective(synthetic_reference(seed=3), model=model)
    r = fit_least_squares(f, f.default_vector(), max_nfev=300, seed=0)
    assert [rep["attributes"][n]["fitted"] for n in model.names] == r.x.tolist()
    assert rep["objective_after"] == r.fun


def test_fit_model_names_are_checked(capsys):
    with pytest.raises(SystemExit):
        main(["fit", "synthetic", "--model", "arm_lag,wings"])
    err = capsys.readouterr().err
    assert "--model" in err and "'wings'" in err and "arm_lag" in err


@pytest.mark.slow
def test_fit_07_01_with_every_extension_ends_below_the_paper_model(capsys):
    """The shipped 07_01 clip: the extended model's least-squares fit is lower than the paper's."""
    runs = {}
    for model in ("paper", "all"):
        code, out, _ = run(capsys, "fit", "07_01", "--method", "least-squares", "--model", model, "--json")
        assert code == 0
        runs[model] = json.loads(out)
    assert runs["all"]["objective_after"] < runs["paper"]["objective_after"]
    assert runs["all"]["objective_before"] == pytest.approx(runs["paper"]["objective_before"])
    assert len(runs["all"]["attributes"]) > len(runs["paper"]["attributes"]) == len(VECTOR_NAMES)


def test_fit_summary_says_one_thing_about_convergence(capsys):
    code, out, _ = run(capsys, "fit", "synthetic", "--iterations", "400")
    lines = [line for line in out.splitlines() if "settle" in line or "converge" in line]
    assert code == 0 and len(lines) == 1
    rep = json.loads(run(capsys, "fit", "synthetic", "--iterations", "400", "--json")[1])
    assert lines[0].startswith("settled" if rep["converged"] else "did not settle")
    assert str(rep["paper_iterations_to_converge"]) in lines[0]


def test_least_squares_summary_counts_evaluations_once(capsys):
    code, out, _ = run(capsys, "fit", "synthetic", "--method", "least-squares")
    rep = json.loads(run(capsys, "fit", "synthetic", "--method", "least-squares", "--json")[1])
    run_line = next(line for line in out.splitlines() if line.startswith("run:"))
    assert code == 0 and run_line.count("evaluations") == 1 and f"{rep['nfev']} evaluations" in run_line
    assert "start(s)" not in run_line and "start" in run_line


def test_a_closed_pipe_ends_the_command_without_a_traceback(tmp_path):
    import subprocess
    import sys

    for _ in range(5):
        command = f"'{sys.executable}' -m walkfit fit synthetic --iterations 300 --json | head -1"
        done = subprocess.run(command, shell=True, capture_output=True, text=True, cwd=tmp_path, timeout=120)
        assert done.stdout.strip() == "{"
        assert "Traceback" not in done.stderr and "Error" not in done.stderr, done.stderr
