"""``python -m walkfit table2`` and ``compare`` on synthetic targets (the real objective)."""
from __future__ import annotations

import argparse
import json
import re

import numpy as np
import pandas as pd
import pytest

from walkfit.cli import _experiments as cli_experiments
from walkfit.experiments import cell_seeds, run_table2

CLIPS = ["synthetic:1", "synthetic:2"]
SMALL = ["--runs", "3", "--iterations", "200", "--schedules", "power", "linear",
         "--local-search", "yes", "--window", "50", "--quiet"]


def main(argv):
    """Our subcommands on our own parser (what walkfit.cli.main does once registered)."""
    parser = argparse.ArgumentParser(prog="walkfit")
    sub = parser.add_subparsers(dest="command", required=True)
    cli_experiments.register(sub)
    args = parser.parse_args(argv)
    return args.func(args)


@pytest.fixture(scope="module")
def table2_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("table2")
    argv = ["table2", "--clips", *CLIPS, *SMALL, "--seed", "5",
            "--csv", str(out / "t.csv"), "--markdown", str(out / "t.md"),
            "--runs-csv", str(out / "runs.csv")]
    assert main(argv) == 0
    return out


def test_table2_cli_writes_the_right_cells(table2_run, capsys):
    table = pd.read_csv(table2_run / "t.csv")
    assert list(zip(table["clip"], table["local_search"], table["schedule"])) == [
        (c, True, s) for c in CLIPS for s in ("power", "linear")]
    assert (table["runs"] == 3).all()
    runs = pd.read_csv(table2_run / "runs.csv")
    assert len(runs) == 12
    first = runs[(runs["clip"] == CLIPS[0]) & (runs["schedule"] == "power")]
    assert tuple(first["seed"]) == cell_seeds(5, CLIPS[0], True, "power", 3)
    md = (table2_run / "t.md").read_text().splitlines()
    assert md[0].startswith("| clip |") and len(md) == 2 + 4


def test_table2_cli_equals_the_api_and_reruns_identically(table2_run, tmp_path):
    api = run_table2(CLIPS, runs=3, iterations=200, schedules=("power", "linear"),
                     local_search=(True,), window=50, seed=5)
    cli = pd.read_csv(table2_run / "t.csv")
    for col in ("iters_mean", "value_mean", "best_mean", "nfev_mean"):
        np.testing.assert_allclose(cli[col], api.table[col], rtol=1e-12)
    again = tmp_path / "again.csv"
    assert main(["table2", "--clips", *CLIPS, *SMALL, "--seed", "5", "--csv", str(again)]) == 0
    pd.testing.assert_frame_equal(pd.read_csv(again), cli)


def test_table2_cli_neighbour_reaches_the_runs(tmp_path, capsys):
    runs_csv = tmp_path / "runs.csv"
    small = ["--runs", "2", "--iterations", "60", "--schedules", "power", "--local-search", "no",
             "--window", "20", "--quiet", "--seed", "3"]
    assert main(["table2", "--clips", CLIPS[0], *small, "--neighbour", "one-attribute",
                 "--runs-csv", str(runs_csv)]) == 0
    assert "neighbour one-attribute" in capsys.readouterr().out
    cli = pd.read_csv(runs_csv)
    api = run_table2(CLIPS[:1], runs=2, iterations=60, schedules=("power",), local_search=(False,),
                     window=20, seed=3, neighbour="one-attribute")
    assert (cli["neighbour"] == "one-attribute").all()
    np.testing.assert_allclose(cli["best_value"], api.runs["best_value"], rtol=1e-12)
    np.testing.assert_allclose(cli["c"], api.runs["c"], rtol=1e-12)
    mixed = run_table2(CLIPS[:1], runs=2, iterations=60, schedules=("power",),
                       local_search=(False,), window=20, seed=3)
    assert not np.allclose(cli["best_value"], mixed.runs["best_value"])


def test_table2_cli_rejects_an_unknown_neighbour(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["table2", "--neighbour", "diagonal"])
    assert exc.value.code == 2 and "--neighbour" in capsys.readouterr().err


def test_compare_cli_same_budget_for_every_peer(tmp_path, capsys):
    runs_csv = tmp_path / "runs.csv"
    assert main(["compare", "--clips", "synthetic:1", "--budget", "120", "--seeds", "2",
                 "--optimisers", "walkfit_sa_mixed", "nelder_mead", "walkfit_least_squares",
                 "--quiet", "--runs-csv", str(runs_csv), "--csv", str(tmp_path / "t.csv")]) == 0
    runs = pd.read_csv(runs_csv)
    assert set(runs["optimiser"]) == {"walkfit_sa_mixed", "nelder_mead", "walkfit_least_squares"}
    assert (runs["budget"] == 120).all() and (runs["nfev"] <= 120).all()
    table = pd.read_csv(tmp_path / "t.csv")
    assert len(table) == 3 and (table["runs"] == 2).all()
    assert "| clip | optimiser |" in capsys.readouterr().out


def test_bad_clip_is_a_clean_error(capsys):
    assert main(["table2", "--clips", "no_such_clip", "--quiet"]) == 2
    assert "no_such_clip" in capsys.readouterr().err


def test_bad_option_values_are_rejected():
    with pytest.raises(SystemExit):
        main(["table2", "--runs", "0"])
    with pytest.raises(SystemExit):
        main(["table2", "--c", "lots"])
    with pytest.raises(SystemExit):
        main(["table2", "--schedules", "fast"])


def test_registered_in_the_dispatcher():
    from walkfit.cli import COMMAND_MODULES, build_parser

    assert "experiments" in COMMAND_MODULES
    args = build_parser().parse_args(["compare", "--budget", "10"])
    assert args.func is cli_experiments.run_compare_command and args.budget == 10


def test_race_cli_writes_the_data_the_tables_and_the_figures(tmp_path, capsys):
    out = tmp_path / "race"
    best = tmp_path / "none.json"
    assert main(["race", "--clips", "synthetic:2", "--methods", "walkfit_least_squares",
                 "walkfit_sa_paper", "--seeds", "2", "--max-budget", "300", "--quiet",
                 "--out", str(out), "--best-known", str(best)]) == 0
    text = capsys.readouterr().out
    assert "time to 1 % and 0.1 %" in text and "walkfit_least_squares" in text
    for name in ("runs.csv", "events.csv", "race.json", "curves.csv", "targets.csv",
                 "race_evaluations.html", "race_time.html"):
        assert (out / name).is_file(), name
    runs = pd.read_csv(out / "runs.csv")
    assert set(runs["budget"]) == {100, 300} and (runs["nfev"] <= runs["budget"]).all()
    settings = json.loads((out / "race.json").read_text())
    assert settings["command"].startswith("walkfit race") and settings["seeds"] == 2
    curves = pd.read_csv(out / "curves.csv")
    (out / "curves.csv").unlink()
    assert main(["race", "--tables-only", "--out", str(out), "--best-known", str(best)]) == 0
    pd.testing.assert_frame_equal(pd.read_csv(out / "curves.csv"), curves)
    assert pd.read_csv(out / "runs.csv").equals(runs)        # nothing ran again


def test_race_cli_rejects_an_unknown_method():
    with pytest.raises(SystemExit):
        main(["race", "--methods", "bfgs"])


def test_table2_out_stores_the_tables_with_the_command_commit_and_date(tmp_path):
    from walkfit.experiments import Table2Result

    out = tmp_path / "stored"
    assert main(["table2", "--clips", CLIPS[0], *SMALL, "--window-inside", "--out", str(out)]) == 0
    stored = Table2Result.read(out)
    assert stored.settings["truncate_window"] is False
    assert stored.settings["command"].startswith("walkfit table2")
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", stored.settings["date"])
    assert stored.settings["reach"] == "continuous"
    # with the window inside, both readings agree and no run converges after iterations - window
    runs = stored.runs
    assert runs["iterations_to_converge"].equals(runs["iterations_window_inside"])
    assert (runs["iterations_to_converge"].dropna() <= 200 - 50).all()


def test_t0c_grid_prints_and_stores_its_runs(tmp_path, capsys):
    from walkfit.experiments import read_t0c_grid, t0_c_grid
    from walkfit.experiments._table2 import make_objective, resolve_references

    out = tmp_path / "t0c"
    argv = ["t0c", "--clip", "synthetic:1", "--t0", "10", "100", "--c", "20", "2000", "--runs", "2",
            "--iterations", "60", "--schedules", "power", "linear", "--quiet", "--out", str(out)]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "| schedule | t0 | C = 20 | C = 2000 |" in printed
    grid, record = read_t0c_grid(out)
    assert len(grid) == 2 * 2 * 2 * 2 and set(grid["schedule"]) == {"power", "linear"}
    assert record["settings"]["runs"] == 2 and record["command"].startswith("walkfit t0c")
    objective = make_objective(resolve_references(["synthetic:1"])[0])
    again = t0_c_grid(objective, objective.default_vector(), [10, 100], [20, 2000], runs=2,
                      iterations=60, schedule="linear")
    np.testing.assert_array_equal(grid[grid["schedule"] == "linear"]["final_value"], again["final_value"])
    table = cli_experiments.t0c_pivot(grid)
    assert table.shape == (4, 4)


def test_t0c_refuses_a_bad_temperature(capsys):
    with pytest.raises(SystemExit):
        main(["t0c", "--clip", "synthetic:1", "--t0", "-5"])
    assert "--t0" in capsys.readouterr().err


def test_compare_out_stores_the_comparison(tmp_path):
    from walkfit.experiments import read_comparison

    out = tmp_path / "peers"
    assert main(["compare", "--clips", CLIPS[0], "--budget", "40", "--seeds", "1", "--optimisers",
                 "nelder_mead", "walkfit_sa_paper", "--quiet", "--out", str(out)]) == 0
    table, runs, record = read_comparison(out)
    assert set(table["optimiser"]) == {"nelder_mead", "walkfit_sa_paper"}
    assert (runs["nfev"] <= 40).all() and record["settings"]["budget"] == 40
