"""A stored race with some methods' rows measured again: the events kept and ``--update``."""
from __future__ import annotations

import argparse
import json

import numpy as np
import pandas as pd
import pytest

from walkfit.cli import _experiments as cli_experiments
from walkfit.experiments import _race as race

TINY = {"seeds": 2, "max_budget": 300, "budgets": race.RACE_BUDGETS}   # as the CLI runs it


def main(argv):
    """The experiments subcommands on their own parser (what walkfit.cli.main does)."""
    parser = argparse.ArgumentParser(prog="walkfit")
    cli_experiments.register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


def test_kept_events_read_at_every_curve_point_as_the_full_record():
    rng = np.random.default_rng(3)
    evaluations = np.cumsum(rng.integers(1, 40, 400))
    best = 1.0 + np.cumsum(rng.uniform(0, 1e-5, 400))[::-1]     # improvements below the resolution
    events = [(int(n), 0.0, float(b)) for n, b in zip(evaluations, best)]
    points = race.curve_points(int(evaluations[-1]))
    kept = race._kept_events(events, read_at=points)
    assert len(kept) < len(events)
    full = pd.DataFrame(events, columns=["nfev", "wall", "best"])
    thinned = pd.DataFrame(kept, columns=["nfev", "wall", "best"])
    np.testing.assert_array_equal(race._best_after(thinned, "nfev", points),
                                  race._best_after(full, "nfev", points))
    coarse = pd.DataFrame(race._kept_events(events), columns=["nfev", "wall", "best"])
    assert np.any(race._best_after(coarse, "nfev", points) > race._best_after(full, "nfev", points))
    assert kept[0] == events[0] and kept[-1] == events[-1]


@pytest.fixture(scope="module")
def two_races():
    stored = race.run_race(["synthetic:4"], methods=["walkfit_least_squares", "nelder_mead"],
                           **TINY)
    stored.settings.update({"date": "earlier", "command": "walkfit race (stored)"})
    new = race.run_race(["synthetic:4"], methods=["walkfit_least_squares"], seed=0, **TINY)
    new.runs["fun"] -= 1.0          # marks the new rows: nothing else tells them apart
    new.settings.update({"date": "later", "git_commit": "abc"})
    return stored, new


def test_replace_methods_keeps_the_other_methods_rows_and_records_each_sitting(two_races):
    stored, new = two_races
    merged = race.replace_methods(stored, new)
    for frame, stored_frame, new_frame in ((merged.runs, stored.runs, new.runs),
                                           (merged.events, stored.events, new.events)):
        peers = frame[frame["method"] == "nelder_mead"].reset_index(drop=True)
        pd.testing.assert_frame_equal(
            peers, stored_frame[stored_frame["method"] == "nelder_mead"].reset_index(drop=True))
        ours = frame[frame["method"] == "walkfit_least_squares"].reset_index(drop=True)
        pd.testing.assert_frame_equal(ours, new_frame.reset_index(drop=True))
    sittings = race.method_sittings(merged.settings)
    assert sittings["nelder_mead"]["date"] == "earlier"
    assert sittings["walkfit_least_squares"] == {**race.method_sittings(new.settings)[
        "walkfit_least_squares"], "git_commit": "abc"}
    assert merged.settings["seeds"] == 2 and set(merged.settings["methods"]) == {
        "walkfit_least_squares", "nelder_mead"}


def test_replace_methods_refuses_rows_of_another_race(two_races):
    stored, new = two_races
    other = race.RaceResult(new.runs, new.events, {**new.settings, "seeds": 3})
    with pytest.raises(ValueError, match="seeds: stored 2, new 3"):
        race.replace_methods(stored, other)


def test_race_cli_update_runs_only_the_named_methods(two_races, tmp_path, capsys):
    stored, _ = two_races
    stored.write(tmp_path)
    best = tmp_path / "none.json"
    assert main(["race", "--update", "--clips", "synthetic:4", "--methods",
                 "walkfit_least_squares", "--seeds", "2", "--max-budget", "300", "--quiet",
                 "--out", str(tmp_path), "--best-known", str(best)]) == 0
    runs = pd.read_csv(tmp_path / "runs.csv")
    peer_rows = runs[runs["method"] == "nelder_mead"].reset_index(drop=True)
    pd.testing.assert_frame_equal(
        peer_rows, stored.runs[stored.runs["method"] == "nelder_mead"].reset_index(drop=True),
        check_dtype=False, check_exact=False, rtol=1e-12)
    settings = json.loads((tmp_path / "race.json").read_text())
    assert settings["sittings"]["nelder_mead"]["command"] == "walkfit race (stored)"
    assert settings["sittings"]["walkfit_least_squares"]["command"] != "walkfit race (stored)"
    assert settings["sittings"]["walkfit_least_squares"]["events_exact_at_curve_points"]
    assert "walkfit_least_squares" in capsys.readouterr().out


def test_race_cli_update_without_methods_is_an_error(two_races, tmp_path, capsys):
    two_races[0].write(tmp_path)
    assert main(["race", "--update", "--out", str(tmp_path), "--quiet"]) == 2
    assert "--update needs --methods" in capsys.readouterr().err
