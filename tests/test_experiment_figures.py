"""Experiment figures: the runs behind Fig. 8-11 and the heat map, and the figures drawn from them."""
from __future__ import annotations

import numpy as np
import pandas as pd
import plotly.graph_objects as go
import pytest

from walkfit import experiments, plotting
from walkfit.errors import InputError
from walkfit.fitting import WalkObjective
from walkfit.mocap import synthetic_reference


@pytest.fixture(scope="module")
def setup():
    f = WalkObjective(synthetic_reference(seed=3))
    return f, f.default_vector()


def test_fig8_runs_and_figure(setup):
    f, x0 = setup
    runs = experiments.iteration_count_runs(f, x0, counts=(50, 120), t0=0.05, c=1.0, seed=1)
    assert list(runs) == ["50 iterations", "120 iterations"]
    assert [r.nit for r in runs.values()] == [50, 120]
    fig = plotting.fig8_iterations(runs)
    assert isinstance(fig, go.Figure)
    assert [t.name for t in fig.data] == list(runs)
    for trace, r in zip(fig.data, runs.values()):
        np.testing.assert_array_equal(trace.y, r.trace["current"].to_numpy())
    again = experiments.iteration_count_runs(f, x0, counts=(50, 120), t0=0.05, c=1.0, seed=1)
    assert all(a.fun == b.fun for a, b in zip(runs.values(), again.values()))


def test_fig9_more_c_means_fewer_uphill_moves(setup):
    f, x0 = setup
    runs = experiments.c_runs(f, x0, cs=(0.01, 1000.0), iterations=300, t0=1.0, seed=2)
    uphill = {k: int((r.trace["accepted"] & (r.trace["delta"] > 0)).sum()) for k, r in runs.items()}
    assert uphill["C = 0.01"] > uphill["C = 1000"]
    fig = plotting.fig9_c(runs)
    assert [t.name for t in fig.data] == ["C = 0.01", "C = 1000"]


def test_fig10_shades_the_local_search(setup):
    f, x0 = setup
    runs = experiments.local_search_runs(f, x0, iterations=200, t0=0.05, c=1.0, seed=3)
    with_ls = runs["with local search"]
    assert with_ls.n_local > 0 and runs["without local search"].n_local == 0
    fig = plotting.fig10_local_search(runs)
    assert len(fig.layout.shapes) == 1
    assert fig.layout.shapes[0].x1 == with_ls.n_local


def test_t0_c_grid_heatmap_and_failing_pair(setup):
    f, x0 = setup
    t0s, cs = (0.01, 10.0), (0.1, 100.0)
    grid = experiments.t0_c_grid(f, x0, t0s, cs, runs=2, iterations=150, window=30, seed=4)
    assert len(grid) == 2 * 2 * 2
    assert set(zip(grid["t0"], grid["c"])) == {(t, c) for t in t0s for c in cs}
    fig = plotting.heatmap_t0_c(grid, "final_value", log_colour=False)
    z = np.asarray(fig.data[0].z, dtype=float)
    expected = grid.groupby(["t0", "c"])["final_value"].mean().unstack().to_numpy()
    np.testing.assert_allclose(z, expected)
    # hot start, weak C: the walk wanders off; the failing pair is the worst final/start ratio
    ratio = (grid["final_value"] / grid["start_value"]).groupby([grid["t0"], grid["c"]]).mean()
    assert experiments.failing_pair(grid) == ratio.idxmax()
    assert experiments.failing_pair(grid) == (10.0, 0.1)
    bad = plotting.fig11_failure(pd.DataFrame({"current": [1.0, 3.0, 5.0], "temperature": [2, 1, 0]}),
                                good=[1.0, 0.5, 0.4])
    assert [t.name for t in bad.data] == ["failing T0/C", "good T0/C", "failing T0/C: temperature"]


def test_table2_boxes_one_trace_per_setting():
    runs = pd.DataFrame({
        "clip": ["a"] * 4 + ["b"] * 4,
        "local_search": [True, True, False, False] * 2,
        "schedule": ["power", "cos"] * 4,
        "iterations_to_converge": np.arange(8.0),
    })
    fig = plotting.table2_boxes(runs)
    assert [t.name for t in fig.data] == ["LS yes, cos", "LS yes, power", "LS no, cos", "LS no, power"]
    total = sum(len(t.y) for t in fig.data)
    assert total == len(runs)


@pytest.mark.parametrize("bad", [{}, {"x": []}])
def test_figures_reject_bad_values(bad):
    with pytest.raises(ValueError):
        plotting.fig8_iterations(bad)


def test_figures_reject_a_curve_that_is_not_a_mapping_as_a_type_error():
    with pytest.raises(TypeError, match="mapping"):
        plotting.fig8_iterations([1.0, 2.0])


def test_heatmap_needs_its_columns():
    with pytest.raises(ValueError, match="'c'"):
        plotting.heatmap_t0_c(pd.DataFrame({"t0": [1.0], "final_value": [1.0]}))


def test_fig12_numbers_of_the_hidden_vector_match_the_synthetic_walk():
    f = WalkObjective(synthetic_reference(seed=4))
    hidden, default = f.reference.hidden_vector, f.default_vector()
    table = experiments.fitted_walk_measures(f, {"hidden": hidden, "default": default}).set_index("quantity")
    assert table.loc["objective", "hidden"] == pytest.approx(0.0, abs=1e-12)
    assert table.loc["RMS error: all", "hidden"] < 1e-5 < table.loc["RMS error: all", "default"]
    assert table.loc["objective", "default"] == pytest.approx(float(f(default[None, :])[0]))
    for quantity in ("step length", "forward angle", "backward angle", "arm swing"):
        assert table.loc[quantity, "hidden"] == pytest.approx(table.loc[quantity, "mocap"], abs=1e-6)
    assert np.isnan(table.loc["RMS error: ankles", "mocap"])


def test_fig12_draws_the_mocap_walk_then_the_fitted_walk_at_the_key_frames():
    from walkfit.plotting._skeleton3d import bone_pairs, segment_coordinates
    from walkfit.walk import generate_cycle

    ref = synthetic_reference(seed=4)
    x = WalkObjective(ref).default_vector()
    fig = plotting.fig12_fitted_walk(ref, x)
    names = [trace.name for trace in fig.data]
    mocap = [i for i, n in enumerate(names) if n.startswith(f"mocap {ref.name} frame")]
    fitted = [i for i, n in enumerate(names) if n.startswith("fitted walk frame")]
    assert len(mocap) == len(fitted) == 3 and max(mocap) < min(fitted)
    assert names.count("ground") == 1
    cycle = generate_cycle(x, ref.phase_frames, ref.skeleton, frame_rate=ref.frame_rate)
    bones = bone_pairs(ref.skeleton.parents)
    for index, (trace, key) in enumerate(zip(fitted, ("K1_left", "K2_left", "K3_left"))):
        frame = 0 if key == "K1_left" else cycle.key_frames[key]
        zs, ys = segment_coordinates(cycle.positions[frame][:, [2, 1]], bones)
        np.testing.assert_allclose(np.array(fig.data[trace].x, dtype=float), np.array(zs, dtype=float))
        np.testing.assert_allclose(np.array(fig.data[trace].y, dtype=float), np.array(ys, dtype=float))
        mocap_frame = ref.key_frames.get(key, 0)
        zs, _ = segment_coordinates(ref.positions[mocap_frame][:, [2, 1]], bones)
        np.testing.assert_allclose(np.array(fig.data[mocap[index]].x, dtype=float),
                                   np.array(zs, dtype=float))


def test_fig12_names_a_key_frame_the_walk_does_not_have():
    ref = synthetic_reference(seed=4)
    with pytest.raises(InputError, match="K9_left"):
        plotting.fig12_fitted_walk(ref, WalkObjective(ref).default_vector(), key_frames=("K9_left",))
