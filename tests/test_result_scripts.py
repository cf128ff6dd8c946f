"""The scripts behind docs/RESULTS.md's findings: scripts/table2_findings.py, scripts/paper_figures.py,
scripts/best_known.py and scripts/fit_targets.py (they call the library's multi-start fit and IK gap)."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from walkfit.experiments import run_table2

REPO = Path(__file__).resolve().parents[1]


def script(name):
    spec = importlib.util.spec_from_file_location(name, REPO / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def stored_grid(tmp_path_factory):
    result = run_table2(["synthetic:1"], runs=3, iterations=120, window=30, seed=3)
    folder = tmp_path_factory.mktemp("grid") / "table2"
    result.write(folder, command="walkfit table2 (test)")
    return result, folder


def test_findings_give_each_schedules_iterations_and_powers_lead_from_the_runs(stored_grid):
    result, _ = stored_grid
    findings = script("table2_findings")
    table = findings.cells(result.runs)
    speed = findings.speed_table(table)
    runs = result.runs
    assert len(speed) == 2
    for row in speed.to_dict("records"):
        part = runs[runs["local_search"] == row["L?"]]
        means = part.groupby("schedule")["iterations_to_converge"].mean()
        assert row["power's lead"] == pytest.approx(min(means["cos"], means["linear"]) - means["power"])
        inside = part.groupby("schedule")["iterations_window_inside"].count()
        assert row["power: converge inside"] == f"{inside['power']}/3"
    values = findings.value_table(table).iloc[0]
    finals = runs.groupby(["local_search", "schedule"])["final_value"].mean()
    assert values["six means"] == f"{finals.min():.3f}-{finals.max():.3f}"


def test_findings_pair_a_grid_with_itself_run_by_run(stored_grid, capsys):
    _, folder = stored_grid
    assert script("table2_findings").main(["--paired", str(folder), str(folder)]) == 0
    out = capsys.readouterr().out
    assert "B lower in 0 of 18 paired runs; equal in 18" in out and "+0.0 %" in out


def test_paper_figures_fig12_prints_the_measures_of_each_vector(capsys):
    assert script("paper_figures").main(["fig12", "--clips", "synthetic:1"]) == 0
    out = capsys.readouterr().out
    assert "| quantity | unit | mocap | default | fit, walkfit | fit, paper |" in out
    assert "| step length | m |" in out


def test_best_known_records_the_multistart_fit_of_each_clip(cmu_dir, tmp_path, capsys):
    import json

    from walkfit.fitting import WalkObjective, fit_least_squares_multistart
    from walkfit.mocap import load_clip, locate_clip

    out = tmp_path / "best.json"
    assert script("best_known").main(["--clips", "07_01", "--starts", "2", "--evaluations", "60",
                                      "--seed", "4", "--cmu-dir", str(cmu_dir), "--out", str(out)]) == 0
    entry = json.loads(out.read_text())["clips"]["07_01"]
    f = WalkObjective(load_clip(locate_clip("07_01", folders=[cmu_dir])))
    fit = fit_least_squares_multistart(f, f.default_vector(), starts=2, seed=4, max_nfev=60)
    assert entry["start_objectives"] == [r.fun for r in fit.runs]
    assert entry["start_seeds"] == list(fit.seeds) and entry["best_start"] == fit.best_start
    assert entry["best_objective"] == fit.fun == min(entry["start_objectives"])
    assert f"best {fit.fun:.6g}" in capsys.readouterr().out


def test_fit_targets_reports_the_librarys_ik_gap_and_fit(cmu_dir, monkeypatch):
    from walkfit.fitting import GROUPS, WalkObjective, fit_least_squares_multistart, target_gap
    from walkfit.mocap import resolve_clip

    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(cmu_dir))
    row = script("fit_targets").compare("07_01", starts=2, evaluations=40, seed=0)
    recorded = resolve_clip("07_01")
    gaps = target_gap(recorded)
    for group in GROUPS:
        assert row[f"{group}: max IK distance (mm)"] == gaps[group]
    f = WalkObjective(recorded)
    fit = fit_least_squares_multistart(f, f.default_vector(), starts=2, seed=0, max_nfev=40)
    assert row["best vs recorded (m²)"] == fit.fun
