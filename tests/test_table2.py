"""Table 2 runner: right cells, exact reruns, identical serial and process-parallel runs."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from walkfit.errors import InputError, InputTypeError
from walkfit.experiments import _table2 as table2
from walkfit.experiments import cell_seeds, run_table2
from walkfit.fitting import WalkObjective, anneal

ITER = 200
RUNS = 3
WINDOW = 50
SETTINGS = dict(runs=RUNS, iterations=ITER, schedules=("power", "linear"), local_search=(True,),
                window=WINDOW)


def drop_wall(df):
    return df.drop(columns=[c for c in df.columns if c.endswith("wall")])


def grid_clips():
    """Two synthetic targets (the real objective, known answers)."""
    return ["synthetic:1", "synthetic:2"]


def objective_factory():
    """The default objective (WalkObjective); tests pass it explicitly to exercise the option."""
    return WalkObjective


@pytest.fixture(scope="module")
def clips():
    return grid_clips()


@pytest.fixture(scope="module")
def serial(clips):
    return run_table2(clips, seed=7, objective_factory=objective_factory(), **SETTINGS)


def test_small_grid_has_the_right_cells(serial, clips):
    names = list(clips)
    t = serial.table
    assert len(t) == 2 * 2
    assert list(zip(t["clip"], t["local_search"], t["schedule"])) == [
        (n, True, s) for n in names for s in ("power", "linear")]
    assert (t["runs"] == RUNS).all()
    r = serial.runs
    assert len(r) == 2 * 2 * RUNS
    # seeds are the documented ones, keyed by cell
    for (clip, ls, sched), part in r.groupby(["clip", "local_search", "schedule"], sort=False):
        assert tuple(part["seed"]) == cell_seeds(7, clip, ls, sched, RUNS)
        assert list(part["run"]) == list(range(RUNS))
    # each run used the whole iteration budget, and its convergence point lies inside it
    assert (r["nit"] == ITER).all()
    # the paper's reading (window may run past the end): every run converges inside the run
    conv = r["iterations_to_converge"]
    assert conv.notna().all() and ((conv >= 0) & (conv <= ITER - 1)).all()
    assert r["converged_value"].notna().all()
    # per-cell statistics are those of the runs
    for row in t.itertuples():
        part = r[(r["clip"] == row.clip) & (r["schedule"] == row.schedule)]
        assert row.iters_mean == pytest.approx(part["iterations_to_converge"].mean(), nan_ok=True)
        assert row.value_std == pytest.approx(part["converged_value"].std(ddof=1), nan_ok=True)
        assert row.unconverged == int(part["iterations_to_converge"].isna().sum())
        assert row.best_mean == pytest.approx(part["best_value"].mean())


def test_rerun_gives_an_identical_table(serial, clips):
    again = run_table2(clips, seed=7, objective_factory=objective_factory(), **SETTINGS)
    pd.testing.assert_frame_equal(serial.table, again.table)
    pd.testing.assert_frame_equal(drop_wall(serial.runs), drop_wall(again.runs))


@pytest.mark.slow  # starting two worker processes takes a few seconds
def test_process_parallel_equals_serial(serial, clips):
    progress = []
    parallel = run_table2(clips, seed=7, objective_factory=objective_factory(), jobs=2,
                          progress=lambda d, n: progress.append((d, n)), **SETTINGS)
    pd.testing.assert_frame_equal(serial.table, parallel.table)
    pd.testing.assert_frame_equal(drop_wall(serial.runs), drop_wall(parallel.runs))
    # 4 cells, one task each, reported 0..4
    assert progress[0] == (0, 4) and progress[-1] == (4, 4) and len(progress) == 5


@pytest.mark.parametrize("chains_per_task", [1, 2])
def test_cells_split_into_smaller_batches_give_the_same_runs_bit_for_bit(serial, clips,
                                                                         chains_per_task):
    # WalkObjective gives a row the same bits in any batch, so a cell split into smaller batches
    # (one chain alone, too) gives exactly the same runs
    split = run_table2(clips, seed=7, objective_factory=objective_factory(),
                       chains_per_task=chains_per_task, **SETTINGS)
    pd.testing.assert_frame_equal(drop_wall(serial.runs), drop_wall(split.runs))


def test_a_run_reruns_exactly_from_its_recorded_seed(serial):
    row = serial.runs.iloc[4]
    ref = {r.name: r for r in serial.references}[row["clip"]]
    f = WalkObjective(ref)
    res = anneal(f, table2.start_vector(ref), schedule=row["schedule"], t0=row["t0"], c=row["c"],
                 iterations=ITER, local_search=bool(row["local_search"]), seed=int(row["seed"]))
    # one chain alone evaluates (1, 14) batches, the cell (3, 14): the rows' bits do not depend
    # on the batch
    assert res.fun == row["best_value"]
    assert res.trace["current"].iloc[-1] == row["final_value"]
    assert res.nfev == row["nfev"] and res.n_local == row["n_local"]


def test_rerun_cell_reproduces_the_cell(serial, clips):
    name = serial.runs["clip"].iloc[0]
    rows = serial.rerun_cell(name, True, "linear", objective_factory=objective_factory())
    expected = serial.runs[(serial.runs["clip"] == name) & (serial.runs["schedule"] == "linear")]
    pd.testing.assert_frame_equal(rows.reset_index(drop=True),
                                  drop_wall(expected).reset_index(drop=True))


def test_cells_do_not_depend_on_the_rest_of_the_grid(serial, clips):
    one = run_table2(clips[1:], seed=7, objective_factory=objective_factory(), runs=RUNS,
                     iterations=ITER, schedules=("linear",), local_search=(True,))
    expected = serial.table[(serial.table["clip"] == one.table["clip"].iloc[0])
                            & (serial.table["schedule"] == "linear")]
    pd.testing.assert_frame_equal(one.table.reset_index(drop=True),
                                  expected.reset_index(drop=True))


def test_csv_and_markdown_outputs(serial, tmp_path):
    path = tmp_path / "t2.csv"
    serial.to_csv(path)
    back = pd.read_csv(path)
    assert list(back.columns) == list(serial.table.columns)
    np.testing.assert_allclose(back["best_mean"], serial.table["best_mean"])
    md = serial.to_markdown().splitlines()
    assert len(md) == 2 + len(serial.table)
    assert md[0].startswith("| clip |")


def test_different_master_seeds_give_different_runs(serial, clips):
    other = run_table2(clips[:1], seed=8, objective_factory=objective_factory(), **SETTINGS)
    mine = serial.runs[serial.runs["clip"] == clips[0]]
    assert not np.array_equal(other.runs["seed"], mine["seed"])
    assert not np.array_equal(other.runs["best_value"], mine["best_value"])


@pytest.mark.parametrize("kwargs, match", [
    ({"runs": 0}, "runs"),
    ({"iterations": 1}, "iterations"),
    ({"schedules": ("fast",)}, "schedules"),
    ({"schedules": ()}, "schedules"),
    ({"t0": -1.0}, "t0"),
    ({"c": "often"}, "c must be"),
    ({"jobs": 0}, "jobs"),
    ({"tol": 0.1, "rtol": 0.1}, "at most one"),
    ({"seed": -2}, "seed"),
    ({"local_search": ()}, "local_search"),
    ({"neighbour": "diagonal"}, "neighbour"),
    ({"target_acceptance": 1.0}, "target_acceptance"),
    ({"window": 0}, "window"),
])
def test_bad_values_are_rejected_naming_the_parameter(clips, kwargs, match):
    with pytest.raises(InputError, match=match):
        run_table2(clips, objective_factory=objective_factory(), **kwargs)


@pytest.mark.parametrize("kwargs, match", [
    ({"local_search": ("yes",)}, "local_search"),
    ({"runs": 2.0}, "runs"),
    ({"progress": "bar"}, "progress"),
    ({"share_local_search": 1}, "share_local_search"),
])
def test_wrong_types_are_type_errors_naming_the_parameter(clips, kwargs, match):
    with pytest.raises(InputTypeError, match=match):
        run_table2(clips, objective_factory=objective_factory(), **kwargs)


def test_unknown_clip_names_the_folder(tmp_path):
    with pytest.raises(ValueError, match="no_such_clip"):
        table2.resolve_references(["no_such_clip"], clip_dir=tmp_path)


def test_derived_seeds_are_keyed_by_cell_not_order():
    a = cell_seeds(0, "07_01", True, "cos", 4)
    assert a[:2] == cell_seeds(0, "07_01", True, "cos", 2)
    assert a != cell_seeds(0, "07_01", False, "cos", 4)
    assert a != cell_seeds(0, "07_05", True, "cos", 4)
    assert a != cell_seeds(1, "07_01", True, "cos", 4)


def brute_force_convergence(v, window, rtol, truncate):
    for i in range(len(v)):
        seg = v[i:i + window]
        if not truncate and len(seg) < window:
            break
        if np.all(np.abs(seg - v[i]) <= rtol * abs(v[i])):
            return i, v[i]
    return None


@pytest.mark.parametrize("truncate", [True, False])
def test_convergence_point_matches_the_definition(truncate):
    rng = np.random.default_rng(5)
    for _ in range(30):
        n = int(rng.integers(5, 60))
        # a decaying noisy curve that flattens at a random point
        v = 1.0 + np.exp(-np.arange(n) / rng.uniform(1, 20)) + rng.normal(0, 1e-3, n)
        v[int(rng.integers(0, n)):] = v[-1]
        expected = brute_force_convergence(v, 10, 0.002, truncate)
        got = table2.convergence_point(v, window=10, rtol=0.002, truncate=truncate)
        if expected is None:
            assert np.isnan(got[0]) and np.isnan(got[1])
        else:
            assert got == (expected[0], expected[1])


def test_whole_window_mode_cannot_converge_after_iterations_minus_window(clips):
    res = run_table2(clips[:1], seed=7, objective_factory=objective_factory(),
                     truncate_window=False, **SETTINGS)
    conv = res.runs["iterations_to_converge"].dropna()
    assert (conv <= ITER - WINDOW).all()
    assert res.settings["truncate_window"] is False


def test_c_auto_is_calibrated_per_clip_and_recorded(serial, clips):
    from walkfit.fitting import DEFAULT_T0, calibrate_c

    for ref in serial.references:
        f = WalkObjective(ref)
        expected = calibrate_c(f, f.default_vector(), t0=DEFAULT_T0, target_acceptance=0.5)
        assert serial.settings["c_by_clip"][ref.name] == pytest.approx(expected)
        assert (serial.runs.loc[serial.runs["clip"] == ref.name, "c"] == expected).all()


def test_c_none_uses_anneals_default(clips):
    from walkfit.fitting import DEFAULT_C

    res = run_table2(clips[:1], c=None, runs=1, iterations=30, schedules=("cos",),
                     local_search=(False,), window=10)
    assert (res.runs["c"] == DEFAULT_C).all()


def test_beside_paper_matches_cells_by_clip_setting_and_schedule():
    paper = table2.paper_table2()
    assert len(paper) == 24 and list(paper["clip"].unique()) == list(table2.STYLE_OF_TRIAL)
    assert list(paper["style"].unique()) == list(table2.STYLE_OF_TRIAL.values())
    ours = paper.drop(columns=["style_no"]).copy()
    ours["iters_mean"] = ours["iters_mean"] + 1.0
    ours = ours[ours["schedule"] != "linear"].iloc[::-1]   # a subset, in another order
    side = table2.beside_paper(ours)
    assert len(side) == len(ours)
    np.testing.assert_allclose(side["our_iters"] - side["paper_iters"], 1.0)
    np.testing.assert_allclose(side["our_value"], side["paper_value"])


def test_real_cmu_clips_by_name(cmu_dir):
    res = run_table2(["07_01", "08_07"], clip_dir=cmu_dir, runs=2, iterations=120,
                     schedules=("power",), local_search=(True,), window=30, seed=1)
    assert list(res.table["clip"]) == ["07_01", "08_07"]
    assert list(res.table["style"]) == ["normal", "exaggerated stride"]
    # the fits improve on the start (the default attributes) for both clips
    for ref in res.references:
        f = WalkObjective(ref)
        start = f(f.default_vector())
        assert (res.runs.loc[res.runs["clip"] == ref.name, "best_value"] < start).all()


@pytest.mark.parametrize("name", ["synthetic:1", pytest.param("07_01", marks=pytest.mark.network),
                                  pytest.param("08_07", marks=pytest.mark.network)])
def test_shared_local_search_equals_anneal_with_local_search(name, request):
    if name != "synthetic:1":
        cmu_dir = request.getfixturevalue("cmu_dir")
        ref, = table2.resolve_references([name], clip_dir=cmu_dir)
    else:
        ref, = table2.resolve_references([name])
    f = WalkObjective(ref)
    x0 = f.default_vector()
    seeds = [11, 12, 13]
    shared = table2.shared_local_search_chains(f, x0, seeds=seeds, schedule="cos", iterations=150,
                                               t0=400.0, c=3000.0)
    for seed, got in zip(seeds, shared):
        ref_run = anneal(f, x0, schedule="cos", iterations=150, local_search=True, seed=seed,
                         t0=400.0, c=3000.0)
        assert got.nit == ref_run.nit and got.nfev == ref_run.nfev
        assert got.n_local == ref_run.n_local > 0
        assert got.trace.equals(ref_run.trace) and got.fun == ref_run.fun
        np.testing.assert_array_equal(got.x, ref_run.x)


def test_sharing_the_local_search_does_not_change_the_table(serial, clips):
    own = run_table2(clips, seed=7, objective_factory=objective_factory(),
                     share_local_search=False, **SETTINGS)
    a, b = drop_wall(serial.runs), drop_wall(own.runs)
    pd.testing.assert_frame_equal(a[["clip", "schedule", "run", "seed", "nit", "n_local", "nfev"]],
                                  b[["clip", "schedule", "run", "seed", "nit", "n_local", "nfev"]])
    for col in ("best_value", "final_value", "converged_value", "iterations_to_converge"):
        np.testing.assert_allclose(a[col], b[col], rtol=1e-12)


def test_neighbour_reaches_every_chain_and_the_calibration(clips, monkeypatch):
    import walkfit.fitting as fitting

    calls, calibrations = [], []
    real_chains, real_calibrate = table2.anneal_chains, fitting.calibrate_c

    def spy_chains(*args, **kwargs):
        calls.append((kwargs.get("neighbour"), len(kwargs["seeds"])))
        return real_chains(*args, **kwargs)

    def spy_calibrate(*args, **kwargs):
        calibrations.append(kwargs.get("neighbour"))
        return real_calibrate(*args, **kwargs)

    monkeypatch.setattr(table2, "anneal_chains", spy_chains)
    monkeypatch.setattr(table2, "calibrate_c", spy_calibrate)
    res = run_table2(clips, seed=7, neighbour="one-attribute", runs=RUNS, iterations=ITER,
                     schedules=("power",), local_search=(True, False), window=WINDOW)
    assert calibrations == ["one-attribute"] * len(clips)
    assert calls and {n for n, _ in calls} == {"one-attribute"}
    # one call per cell (with a shared local search or without one), every run a chain in it
    assert len(calls) == len(res.table) and sum(k for _, k in calls) == len(res.runs)
    assert (res.runs["neighbour"] == "one-attribute").all()
    assert res.settings["neighbour"] == "one-attribute"


def test_one_attribute_runs_rerun_from_their_seeds_and_differ_from_mixed(serial, clips):
    from walkfit.fitting import calibrate_c

    one = run_table2(clips[:1], seed=7, objective_factory=objective_factory(),
                     neighbour="one-attribute", **SETTINGS)
    assert (serial.runs["neighbour"] == "mixed").all() and serial.settings["neighbour"] == "mixed"
    ref = one.references[0]
    f = WalkObjective(ref)
    x0 = table2.start_vector(ref)
    c = calibrate_c(f, x0, t0=400.0, neighbour="one-attribute")
    assert one.settings["c_by_clip"][ref.name] == pytest.approx(c)
    row = one.runs.iloc[1]
    res = anneal(f, x0, schedule=row["schedule"], t0=row["t0"], c=row["c"], iterations=ITER,
                 local_search=True, seed=int(row["seed"]), neighbour="one-attribute")
    assert res.fun == pytest.approx(row["best_value"], rel=1e-9)
    mine = serial.runs[serial.runs["clip"] == clips[0]]
    assert tuple(one.runs["seed"]) == tuple(mine["seed"])   # same seeds: a paired comparison
    assert not np.allclose(one.runs["best_value"], mine["best_value"])
    rows = one.rerun_cell(ref.name, True, "power", objective_factory=objective_factory())
    expected = one.runs[one.runs["schedule"] == "power"]
    pd.testing.assert_frame_equal(rows.reset_index(drop=True),
                                  drop_wall(expected).reset_index(drop=True))


def test_style_of_clip_is_cmus_style_to_trial_mapping_turned_round():
    from walkfit.mocap import _cmu as cmu

    assert {trial: style for style, trial in cmu.DEFAULT_STYLES.items()} == table2.STYLE_OF_TRIAL
    assert table2.PAPER_TABLE2_SCHEDULES == ("cos", "power", "linear")
    assert table2.Table2Settings().schedules == table2.PAPER_TABLE2_SCHEDULES


def test_shared_local_search_climbs_once_for_the_cell():
    ref, = table2.resolve_references(["synthetic:1"])
    f = WalkObjective(ref)
    x0 = f.default_vector()
    shared = table2.shared_local_search_chains(f, x0, seeds=[1, 2, 3], schedule="power",
                                               iterations=120)
    h = shared[0].n_local
    # the objective saw one climb (2 per iteration), its start, and every chain's SA iterations
    assert f.nfev == 1 + 2 * h + sum(r.nit - r.n_local for r in shared)
    assert all(r.nfev == 1 + 2 * h + (120 - h) for r in shared)


def test_every_run_also_records_convergence_with_the_window_inside(serial):
    runs = serial.runs
    for row in runs.itertuples():   # the window inside the run is the stricter reading
        if np.isfinite(row.iterations_window_inside):
            assert row.iterations_window_inside <= ITER - WINDOW
            assert row.iterations_window_inside >= row.iterations_to_converge
    counted = runs.groupby(["clip", "local_search", "schedule"], sort=False)[
        "iterations_window_inside"].count().to_numpy()
    assert serial.table["converged_window_inside"].tolist() == counted.tolist()


def test_window_inside_columns_equal_a_grid_run_with_the_window_inside(serial, clips):
    inside = run_table2(clips, seed=7, truncate_window=False, **SETTINGS)
    pd.testing.assert_series_equal(serial.runs["iterations_window_inside"],
                                   inside.runs["iterations_to_converge"], check_names=False)
    pd.testing.assert_series_equal(serial.runs["value_window_inside"],
                                   inside.runs["converged_value"], check_names=False)


def test_a_stored_table2_reads_back_with_its_record(serial, tmp_path):
    paths = serial.write(tmp_path / "t2", command="walkfit table2 --test", date="2026-01-01T00:00:00Z")
    assert sorted(p.name for p in paths.values()) == ["runs.csv", "table.csv", "table2.json"]
    back = table2.Table2Result.read(tmp_path / "t2")
    pd.testing.assert_frame_equal(back.table, serial.table, check_dtype=False)
    pd.testing.assert_frame_equal(drop_wall(back.runs), drop_wall(serial.runs), check_dtype=False)
    assert back.settings["command"] == "walkfit table2 --test"
    assert back.settings["neighbour"] == serial.settings["neighbour"]
    assert back.settings["git_commit"] is None or len(back.settings["git_commit"]) >= 40


@pytest.mark.parametrize("damage, message", [
    (lambda folder: (folder / "runs.csv").unlink(), "runs.csv missing"),
    (lambda folder: (folder / "table.csv").write_text("a,b\n1,2\n"), "expected the columns"),
    (lambda folder: (folder / "table2.json").write_text("{not json"), "not valid JSON"),
    (lambda folder: (folder / "table2.json").write_text("[1, 2]"), "expected a JSON object"),
    (lambda folder: (folder / "table2.json").write_text("{}"), "no 'settings'"),
])
def test_a_damaged_stored_table2_names_the_file(serial, tmp_path, damage, message):
    serial.write(tmp_path / "t2")
    damage(tmp_path / "t2")
    with pytest.raises(InputError, match=message):
        table2.Table2Result.read(tmp_path / "t2")
