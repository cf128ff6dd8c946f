"""Figures of the search (walkfit.plotting._fitting): data drawn is the data given, bad input refused."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from walkfit.plotting import _fitting as pf


def test_schedules_figure_draws_each_curve_as_given():
    rng = np.random.default_rng(1)
    curves = {"linear": np.linspace(400, 0, 50), "noise": rng.uniform(0, 10, 50)}
    fig = pf.schedules_figure(curves)
    assert [t.name for t in fig.data] == ["linear", "noise"]
    for trace, values in zip(fig.data, curves.values()):
        np.testing.assert_allclose(trace.y, values)
        np.testing.assert_array_equal(trace.x, np.arange(values.size))
    assert fig.layout.uirevision == "schedules"


@pytest.mark.parametrize("bad", [{}, {"a": []}, {"a": [[1.0, 2.0]]}, [1.0, 2.0]])
def test_schedules_figure_refuses_bad_input(bad):
    with pytest.raises(ValueError, match="temperatures"):
        pf.schedules_figure(bad)


@settings(max_examples=50, deadline=None)
@given(de=st.floats(-5, 5), c=st.floats(0, 1e4), t=st.floats(0, 1e3))
def test_acceptance_probability_matches_the_metropolis_rule(de, c, t):
    p = float(pf.acceptance_probability(de, c, t))
    if de < 0:
        expected = 1.0
    elif t <= 0:
        expected = 0.0
    else:
        expected = math.exp(-c * de / t)  # de == 0 gives 1: an equal neighbour is taken while warm
    assert p == pytest.approx(expected, rel=1e-12, abs=1e-300)
    assert 0.0 <= p <= 1.0


def test_acceptance_probability_falls_with_c_and_rises_with_temperature():
    temps = np.linspace(1.0, 100.0, 30)
    low_c = pf.acceptance_probability(0.5, 10.0, temps)
    high_c = pf.acceptance_probability(0.5, 100.0, temps)
    assert np.all(high_c < low_c)
    assert np.all(np.diff(low_c) > 0)


@pytest.mark.parametrize("c", [-1.0, float("nan"), float("inf")])
def test_acceptance_probability_refuses_bad_c(c):
    with pytest.raises(ValueError, match=r"^c = "):
        pf.acceptance_probability(1.0, c, 1.0)


def test_acceptance_figure_plots_the_probability_of_each_schedule():
    temps = {"a": np.linspace(10, 0, 11), "b": np.full(11, 5.0)}
    fig = pf.acceptance_figure(temps, delta_e=2.0, c=3.0)
    for trace, values in zip(fig.data, temps.values()):
        expected = [math.exp(-3.0 * 2.0 / t) if t > 0 else 0.0 for t in values]
        np.testing.assert_allclose(trace.y, expected)
    assert "C = 3" in fig.layout.title.text


def test_objective_figure_best_is_running_minimum_and_marks_iteration():
    rng = np.random.default_rng(3)
    cur = rng.uniform(0, 1, 40)
    fig = pf.objective_figure(cur, temperature=np.linspace(1, 0, 40), iteration=7, local_search_end=10)
    names = [t.name for t in fig.data]
    assert names == ["current", "best", "temperature"]
    best = np.asarray(fig.data[1].y)
    assert np.all(np.diff(best) <= 0)
    np.testing.assert_allclose(best, [cur[: i + 1].min() for i in range(cur.size)])
    assert fig.data[2].yaxis == "y2"
    xs = [shape.x0 for shape in fig.layout.shapes]
    assert 7 in xs  # the replay marker


@pytest.mark.parametrize("kwargs, match", [
    (dict(best=[1.0, 2.0]), "best"),
    (dict(temperature=[1.0]), "temperature"),
    (dict(iteration=3), "iteration"),
    (dict(local_search_end=9), "local_search_end"),
])
def test_objective_figure_refuses_inconsistent_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pf.objective_figure([3.0, 2.0, 1.0], **kwargs)


def test_joint_group_error_figure_bars_and_missing_group():
    errors = {"head": 0.2, "elbows": 0.5, "wrists": 1.5}
    fig = pf.joint_group_error_figure(errors, compare={"head": 1, "elbows": 1, "wrists": 1})
    assert list(fig.data[0].x) == list(errors)
    np.testing.assert_allclose(fig.data[0].y, list(errors.values()))
    with pytest.raises(ValueError, match="missing joint groups"):
        pf.joint_group_error_figure(errors, compare={"head": 1})


def test_attribute_comparison_places_values_in_their_ranges():
    lower = np.array([0.0, -1.0, 10.0])
    upper = np.array([2.0, 1.0, 20.0])
    fitted = np.array([0.5, 0.0, 20.0])
    default = lower.copy()
    hidden = upper.copy()
    fig = pf.attribute_comparison_figure(["a", "b", "c"], fitted, default, lower, upper, hidden=hidden,
                                         units=["m", "m", "deg"])
    by_name = {t.name: np.asarray(t.x) for t in fig.data}
    np.testing.assert_allclose(by_name["fitted"], (fitted - lower) / (upper - lower))
    np.testing.assert_allclose(by_name["default"], 0.0)
    np.testing.assert_allclose(by_name["hidden"], 1.0)
    assert "c = 20 deg" in fig.data[1].text


def test_attribute_comparison_refuses_bad_shapes_and_ranges():
    with pytest.raises(ValueError, match="fitted must have shape"):
        pf.attribute_comparison_figure(["a", "b"], [1.0], [0.0, 0.0], [0.0, 0.0], [1.0, 1.0])
    with pytest.raises(ValueError, match="upper must exceed lower"):
        pf.attribute_comparison_figure(["a"], [1.0], [0.0], [1.0], [1.0])


def test_peers_figure_one_box_per_clip_with_its_runs():
    import pandas as pd

    rng = np.random.default_rng(5)
    runs = pd.DataFrame({"clip": ["x"] * 4 + ["y"] * 2,
                         "optimiser": ["powell", "powell", "nelder_mead", "walkfit_sa", "powell", "cma_es"],
                         "fun": rng.uniform(0.1, 2.0, 6)})
    fig = pf.peers_figure(runs)
    assert [t.name for t in fig.data] == ["x", "y"]
    np.testing.assert_allclose(fig.data[0].y, runs["fun"][:4])
    assert list(fig.data[1].x) == ["powell", "cma_es"]
    with pytest.raises(ValueError, match="column 'fun'"):
        pf.peers_figure(runs.drop(columns="fun"))


def _least_squares_run(cmu_dir):
    from walkfit.fitting import WalkObjective, fit_least_squares
    from walkfit.mocap import load_reference

    objective = WalkObjective(load_reference(cmu_dir / "07_01.bvh"))
    return fit_least_squares(objective, objective.default_vector(), max_nfev=300, seed=0)


def test_objective_figure_of_a_least_squares_fit_fits_its_curve_and_has_no_temperature(cmu_dir):
    result = _least_squares_run(cmu_dir)
    trace = result.trace
    current, best = trace["current"].to_numpy(), trace["best"].to_numpy()
    fig = pf.objective_figure(current, best, trace["temperature"].to_numpy(), local_search_end=result.n_local)
    low, high = fig.layout.yaxis.range
    assert low <= best.min() and high >= best.max()             # the whole best-so-far curve shows
    span = best.max() - best.min()
    assert current.max() > best.max() + span        # the fit's trial steps go far uphill...
    assert high <= best.max() + (pf.HEADROOM + 0.1) * span   # ...and do not stretch the axis
    # a trial step far uphill (the fit's own, or one made here) runs off the top
    spiked = current.copy()
    spiked[len(spiked) // 2] = 100 * best.max()
    spiked_range = pf.objective_figure(spiked, best).layout.yaxis.range
    assert spiked_range[1] < 2 * best.max()
    assert "temperature" not in [t.name for t in fig.data]
    assert "yaxis2" not in fig.layout.to_plotly_json()            # no temperature axis


def test_objective_figure_keeps_a_temperature_axis_for_annealing():
    fig = pf.objective_figure([3.0, 2.0, 2.5, 1.0], temperature=[np.nan, 2.0, 1.0, 0.0])
    assert fig.layout.yaxis2.title.text == "temperature T"
    assert [t.name for t in fig.data] == ["current", "best", "temperature"]


def test_robust_range_holds_the_kept_curves_and_most_of_the_wandering_one():
    rng = np.random.default_rng(4)
    wandering = rng.uniform(0.45, 1.0, 500)
    wandering[[10, 200]] = [86.0, 40.0]
    low, high = pf.robust_range([np.minimum.accumulate(wandering)], [wandering])
    assert low < wandering.min() and high < 1.1
    assert np.mean((wandering >= low) & (wandering <= high)) >= pf.ROBUST_SHARE
    assert pf.robust_range([[np.nan]]) == [0.0, 1.0]


def test_runs_figure_labels_each_run_and_marks_convergence():
    curves = {"#1 power": np.linspace(3, 1, 50), "#2 linear": np.linspace(3, 1.5, 80)}
    temps = {"#1 power": np.linspace(400, 0, 50),
             "#2 linear": np.r_[np.full(10, np.nan), np.linspace(400, 0, 70)]}
    fig = pf.runs_figure(curves, temperatures=temps, marks={"#1 power": 30, "#2 linear": None},
                         local_search_end=10)
    names = [t.name for t in fig.data]
    assert names == ["#1 power", "#2 linear", "#1 power · T", "#2 linear · T", "#1 power · converged"]
    for trace, values in zip(fig.data, [*curves.values(), *temps.values()]):
        np.testing.assert_allclose(trace.y, values)
    assert fig.data[0].line.color == fig.data[2].line.color == fig.data[4].marker.color
    assert fig.data[4].x == (30,) and fig.data[4].y == (curves["#1 power"][30],)
    assert fig.layout.yaxis2.title.text == "temperature T"
    low, high = fig.layout.yaxis.range          # fitted to the iterations after the climb
    assert high < 3.0 and low < 1.0
    empty = pf.runs_figure({})
    assert empty.data == () and empty.layout.annotations[0].text == "no run yet"
    with pytest.raises(ValueError, match="marks"):
        pf.runs_figure(curves, marks={"#3": 1})
    with pytest.raises(ValueError, match="marks"):
        pf.runs_figure(curves, marks={"#1 power": 50})


def _race_curves(clips):
    import pandas as pd

    rows = []
    for c, clip in enumerate(clips):
        for method in ("walkfit_least_squares", "nelder_mead"):
            for e in (100, 300, 1000):
                excess = (10.0 ** -(c + 1)) * 300 / e
                rows.append((clip, method, e, excess, excess / 2, excess * 2))
    return pd.DataFrame(rows, columns=["clip", "method", "evaluations", "median_excess", "q25_excess",
                                       "q75_excess"])


def test_race_figure_every_panel_log_with_power_ticks_and_the_legend_clear_of_the_axes():
    fig = pf.race_figure(_race_curves(["02_01", "07_01", "07_05"]))
    yaxes = [fig.layout[name] for name in fig.layout if name.startswith("yaxis")]
    xaxes = [fig.layout[name] for name in fig.layout if name.startswith("xaxis")]
    assert len(yaxes) == 4 and all(axis.type == "log" for axis in yaxes + xaxes)
    assert all(axis.exponentformat == "power" for axis in yaxes + xaxes)   # never "100µ"
    # the legend sits above the panels, so it cannot cover the x axes' "evaluations" titles below
    assert fig.layout.legend.yanchor == "bottom" and fig.layout.legend.y >= 1.0
    assert [t.name for t in fig.data if t.showlegend is not False] == ["walkfit_least_squares", "nelder_mead"]
