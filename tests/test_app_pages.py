"""Every page of the Streamlit app under ``streamlit.testing.v1.AppTest``.

Each page is opened through ``app.py`` (its ``st.navigation``), must run without an exception,
must show its main controls, and must change what it shows when a control changes. Figures are
read back from the page (plotly JSON, with plotly's binary arrays decoded) and compared with
what the walkfit functions give for the same settings.
"""
from __future__ import annotations

import base64
import json
import re
from pathlib import Path

import numpy as np
import pytest
from streamlit.testing.v1 import AppTest

from walkfit.fitting import temperature_schedule
from walkfit.mocap import _samples as samples
from walkfit.walk import VECTOR_NAMES, default_attributes

APP = Path(__file__).resolve().parents[1] / "app.py"
TIMEOUT = 120


def open_page(page: str | None = None, ref: str | None = "synthetic", **query) -> AppTest:
    """Run the app (Home) from a link with ``?ref=`` `ref` (the synthetic walk unless told; None:
    no ``ref``, the app's default walk), then switch to ``page`` (e.g. 'app_pages/fit.py') with
    link parameters."""
    at = AppTest.from_file(str(APP), default_timeout=TIMEOUT)
    if ref is not None:
        at.query_params["ref"] = ref
    at.run()
    assert not at.exception, [e.value for e in at.exception]
    if page is not None:
        at.query_params.update({k: str(v) for k, v in query.items()})
        at.switch_page(page).run()
        assert not at.exception, [e.value for e in at.exception]
    return at


def open_clip_page(page: str, clip: str, cmu_dir, monkeypatch) -> AppTest:
    """Run the app on a CMU clip of ``cmu_dir`` (``?ref=cmu:CLIP``), then switch to ``page``."""
    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(cmu_dir))
    at = AppTest.from_file(str(APP), default_timeout=TIMEOUT)
    at.query_params["ref"] = f"cmu:{clip}"
    at.run()
    at.switch_page(page).run()
    assert not at.exception, [e.value for e in at.exception]
    return at


def _decode(value):
    """Plotly's JSON with ``{'dtype', 'bdata'[, 'shape']}`` arrays turned into numpy arrays."""
    if isinstance(value, dict):
        if "bdata" in value and "dtype" in value:
            arr = np.frombuffer(base64.b64decode(value["bdata"]), dtype=np.dtype(value["dtype"]))
            if "shape" in value:
                shape = value["shape"]
                shape = [int(s) for s in shape.split(",")] if isinstance(shape, str) else shape
                arr = arr.reshape(shape)
            return arr
        return {k: _decode(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_decode(v) for v in value]
    return value


def chart_elements(at: AppTest) -> list:
    """The page's plotly charts: ``st.plotly_chart`` elements and ``ui.charts``' component."""
    return [*at.get("plotly_chart"), *(c for c in at.get("bidi_component")
                                       if c.proto.component_name == "walkfit_plotly_react")]


def figure(at: AppTest, key: str) -> dict:
    """The plotly figure (as a dict) of the chart with widget key ``key``."""
    charts = [c for c in chart_elements(at) if c.proto.id.endswith(f"-{key}")]
    assert charts, f"no plotly chart with key {key!r}; have {[c.proto.id for c in chart_elements(at)]}"
    proto = charts[0].proto
    spec = json.loads(proto.json)["figure"] if hasattr(proto, "component_name") else proto.spec
    return _decode(json.loads(spec))


def trace(fig: dict, name: str) -> dict:
    for tr in fig["data"]:
        if tr.get("name") == name:
            return tr
    raise AssertionError(f"no trace {name!r} in {[t.get('name') for t in fig['data']]}")


def text_of(at: AppTest) -> str:
    return "\n".join(m.value for m in at.markdown) + "\n" + "\n".join(c.value for c in at.caption)


# ---------------------------------------------------------------------------------------------
# Home


def test_home_shows_pipeline_picker_and_changes_reference():
    at = open_page()
    assert at.title[0].value.startswith("walkfit")
    assert at.get("graphviz_chart"), "the pipeline picture is missing"
    labels = [b.label for b in at.button]
    for trial in ("07_01", "07_05", "07_12", "08_07"):
        assert any(label.startswith(trial) for label in labels), f"no one-click button for {trial}"
    assert at.file_uploader, "no upload control"
    before = at.session_state["_wf_reference"]
    assert before.source == "synthetic"
    at.number_input(key="picker_synthetic_seed").set_value(5)
    at.button(key="picker_use_synthetic").click().run()
    assert not at.exception
    after = at.session_state["_wf_reference"]
    assert at.session_state["_wf_reference_choice"] == "synthetic:5"
    assert not np.allclose(after.hidden_vector, before.hidden_vector)
    assert at.query_params.get("ref") == "synthetic:5"


def test_reference_choice_from_the_link_and_bad_link_falls_back():
    at = AppTest.from_file(str(APP), default_timeout=TIMEOUT)
    at.query_params["ref"] = "synthetic:3"
    at.run()
    assert at.session_state["_wf_reference_choice"] == "synthetic:3"
    at = AppTest.from_file(str(APP), default_timeout=TIMEOUT)
    at.query_params["ref"] = "nonsense:1"
    at.run()
    assert not at.exception
    assert at.session_state["_wf_reference_choice"] == f"cmu:{samples.DEFAULT_CLIP}"
    assert any("could not be opened" in e.value for e in at.error)


def test_the_app_opens_on_the_shipped_cmu_walk_and_synthetic_is_one_click_away(monkeypatch, tmp_path):
    """No ``?ref=`` and no clip folder: the app opens on 07_01 from the package's sample clips."""
    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(tmp_path))     # an empty folder: only the package's clips
    at = open_page(ref=None)
    ref = at.session_state["_wf_reference"]
    assert at.session_state["_wf_reference_choice"] == f"cmu:{samples.DEFAULT_CLIP}"
    assert ref.name == samples.DEFAULT_CLIP and ref.source == f"cmu:{samples.DEFAULT_CLIP}"
    assert at.query_params.get("ref") == f"cmu:{samples.DEFAULT_CLIP}"
    at.switch_page("app_pages/attributes.py").run()
    picker = at.selectbox(key="attributes_reference")
    assert "synthetic target" in picker.options          # the choice shown in plain words
    picker.set_value("synthetic").run()
    assert not at.exception, [e.value for e in at.exception]
    assert at.session_state["_wf_reference"].source == "synthetic"


def test_without_the_shipped_clip_the_app_opens_on_the_synthetic_walk(monkeypatch, tmp_path):
    from walkfit.mocap import _clips as clips

    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(tmp_path))
    monkeypatch.setenv("WALKFIT_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(clips, "default_clip_folders", lambda: [tmp_path])   # no sample clips either
    at = open_page(ref=None)
    assert at.session_state["_wf_reference_choice"] == "synthetic"
    assert at.session_state["_wf_reference"].source == "synthetic"


def test_sessions_are_independent():
    one, two = open_page(), open_page()
    one.number_input(key="picker_synthetic_seed").set_value(9)
    one.button(key="picker_use_synthetic").click().run()
    two.run()
    assert one.session_state["_wf_reference_choice"] == "synthetic:9"
    assert two.session_state["_wf_reference_choice"] == "synthetic"


# ---------------------------------------------------------------------------------------------
# Walk attributes


def test_attributes_page_has_a_control_per_attribute_and_redraws():
    at = open_page("app_pages/attributes.py")
    keys = {s.key for s in at.slider}
    assert set(VECTOR_NAMES) | {"n1", "n2", "n3"} <= keys
    fig3d = figure(at, "attributes_3d")
    assert fig3d["frames"], "the 3-D chart is not an animation"
    assert "uirevision" in fig3d["layout"]
    assert all(f["layout"]["scene"]["xaxis"]["range"] for f in fig3d["frames"])  # the camera follows
    assert any(t.get("name") == "procedural walk trails" for t in fig3d["data"])
    side = figure(at, "attributes_side")
    default_s = default_attributes().step_length
    assert any(t.get("name") == f"step length {default_s:.2f} m" and t["showlegend"] for t in side["data"])

    at.slider(key="step_length").set_value(0.8).run()
    assert not at.exception
    side2 = figure(at, "attributes_side")
    # measured on the skeleton: the legs cannot reach 0.80 m with the default angles, and say so
    from walkfit.walk import generate_cycle, measure_key_frames

    ref = at.session_state["_wf_reference"]
    vector = np.array([at.slider(key=name).value for name in VECTOR_NAMES])
    cycle = generate_cycle(vector, ref.phase_frames, ref.skeleton)
    measured = measure_key_frames(cycle.positions, cycle.key_frames).step_length
    assert cycle.any_unreachable and round(measured, 2) < 0.8
    assert any(t.get("name") == f"step length {measured:.2f} m" and t["showlegend"] for t in side2["data"])
    assert any("clamps" in w.value for w in at.warning)
    moved = figure(at, "attributes_3d")
    assert not np.allclose(np.asarray(moved["frames"][5]["data"][0]["z"], dtype=float),
                           np.asarray(fig3d["frames"][5]["data"][0]["z"], dtype=float))

    at.slider(key="n1").set_value(30).run()
    assert len(figure(at, "attributes_3d")["frames"]) != len(moved["frames"])

    at.button(key="reset").click().run()
    assert at.slider(key="step_length").value == pytest.approx(default_s)
    assert at.slider(key="n1").value == at.session_state["_wf_reference"].phase_frames.n1


def test_attributes_page_reads_its_settings_from_the_link():
    at = open_page("app_pages/attributes.py", step_length="0.7", arm_angle="60")
    assert at.slider(key="step_length").value == pytest.approx(0.7)
    assert at.slider(key="arm_angle").value == pytest.approx(60.0)


def joints_of_frame(fig: dict, frame: int, trace: int) -> np.ndarray:
    """(J, 3) joint markers of one frame of a figure read back from the page (plot axes)."""
    data = fig["frames"][frame]["data"][trace]
    return np.array([data["x"], data["y"], data["z"]], dtype=float).T


def walk_link(vector) -> dict:
    """The link parameters of a walk, as the pages' "Open in" links write them."""
    return {name: repr(float(v)) for name, v in zip(VECTOR_NAMES, vector)}


def fitted_vector(seed=0):
    """A walk that is not the default one: the synthetic target's hidden attributes of `seed`."""
    from walkfit.mocap import synthetic_reference

    return synthetic_reference(seed=seed).hidden_vector


@pytest.mark.data
def test_attributes_page_draws_the_linked_walk_on_the_reference_skeleton(cmu_dir, monkeypatch):
    from walkfit.plotting._skeleton3d import to_plot_axes
    from walkfit.walk import default_skeleton, generate_cycle

    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(cmu_dir))
    vector = fitted_vector(1)
    at = AppTest.from_file(str(APP), default_timeout=TIMEOUT)
    at.query_params["ref"] = "cmu:07_01"                      # a shared link opens the session
    at.run()
    at.query_params.update(walk_link(vector))
    at.switch_page("app_pages/attributes.py").run()
    assert not at.exception, [e.value for e in at.exception]
    ref = at.session_state["_wf_reference"]
    assert ref.name == "07_01"
    assert [at.slider(key=name).value for name in VECTOR_NAMES] == pytest.approx(vector.tolist())
    cycle = generate_cycle(vector, ref.phase_frames, ref.skeleton, frame_rate=ref.frame_rate)
    drawn = joints_of_frame(figure(at, "attributes_3d"), 0, 1)
    assert np.allclose(drawn, to_plot_axes(cycle.positions[0]), atol=1e-4)
    on_default = generate_cycle(vector, ref.phase_frames, default_skeleton()).positions[0]
    assert not np.allclose(drawn, to_plot_axes(on_default), atol=1e-2)   # not the default skeleton
    link = next(p for p in at.get("page_link") if p.proto.page == "ankle-path")
    query = link.proto.query_string
    assert f"step_length={float(vector[0])!r}" in query and "ref=cmu%3A07_01" in query


def test_attributes_page_compares_the_walk_with_the_reference():
    at = open_page("app_pages/attributes.py")
    at.segmented_control(key="attributes_compare").set_value("overlay").run()
    assert not at.exception, [e.value for e in at.exception]
    ref = at.session_state["_wf_reference"]
    fig = figure(at, "attributes_3d")
    names = [t.get("name") for t in fig["data"]]
    assert "procedural walk" in names and f"reference {ref.name}" in names
    red, blue = joints_of_frame(fig, 0, 1), joints_of_frame(fig, 0, 3)
    assert np.allclose(red[0], blue[0], atol=1e-4)            # overlaid on one root path
    linked = open_page("app_pages/attributes.py", attributes_compare="side by side")
    assert linked.segmented_control(key="attributes_compare").value == "side by side"


# ---------------------------------------------------------------------------------------------
# Ankle path


def test_ankle_path_control_point_moves_its_polygon_point():
    at = open_page("app_pages/ankle_path.py")
    for comp in ("lift_z", "lift_y", "peak1_z", "peak1_y", "peak2_z", "peak2_y", "land_z", "land_y"):
        assert at.slider(key=comp) is not None
    poly = np.asarray(trace(figure(at, "ankle_path_chart"), "control polygon 1")["y"], dtype=float)
    lift_y = at.slider(key="lift_y").value
    at.slider(key="lift_y").set_value(round(lift_y + 0.1, 2)).run()
    assert not at.exception
    moved = np.asarray(trace(figure(at, "ankle_path_chart"), "control polygon 1")["y"], dtype=float)
    # P1 = lift + Lift CP: only it moves, by the change of lift_y
    assert moved[1] - poly[1] == pytest.approx(round(lift_y + 0.1, 2) - lift_y, abs=1e-4)
    np.testing.assert_allclose(moved[[0, 2, 3]], poly[[0, 2, 3]], atol=1e-9)
    names = [t["name"] for t in figure(at, "ankle_path_chart")["data"]]
    assert "ankle at each frame" in names
    assert [n.split(",")[0] for n in names if "recorded" in n] == ["left ankle", "right ankle"]


def test_ankle_path_draws_the_linked_walk_over_both_recorded_ankles():
    from walkfit.mocap import compare_swings

    vector = fitted_vector(2)
    at = open_page("app_pages/ankle_path.py", **walk_link(vector))
    assert not at.exception, [e.value for e in at.exception]
    ref = at.session_state["_wf_reference"]
    linked = np.array([at.slider(key=name).value if name != "arm_angle" else v
                       for name, v in zip(VECTOR_NAMES, vector)])
    assert np.allclose(linked, vector)
    swings = compare_swings(vector, ref)
    fig = figure(at, "ankle_path_chart")
    for k in (1, 2):
        poly = trace(fig, f"control polygon {k}")
        assert np.allclose(np.c_[poly["x"], poly["y"]], swings["left"].control_points[k - 1], atol=1e-9)
    for leg in ("left", "right"):
        recorded = next(t for t in fig["data"] if t["name"].startswith(f"{leg} ankle, recorded"))
        assert np.allclose(np.c_[recorded["x"], recorded["y"]], swings[leg].reference.points)
        assert f"{100 * swings[leg].rms:.1f} cm RMS" in recorded["name"]
    metrics = {m.label: m.value for m in at.metric}
    assert metrics["Left ankle: RMS distance"] == f"{100 * swings['left'].rms:.1f} cm"
    assert metrics["Right ankle: largest distance"] == f"{100 * swings['right'].max:.1f} cm"
    # the synthetic target is made from its hidden attributes: at them, the curves meet its ankles
    at = open_page("app_pages/ankle_path.py", **walk_link(ref.hidden_vector))
    assert {m.label: m.value for m in at.metric}["Left ankle: largest distance"] == "0.0 cm"


# ---------------------------------------------------------------------------------------------
# Mocap and key frames


def test_mocap_page_key_frames_give_phase_frames():
    at = open_page("app_pages/mocap.py")
    assert figure(at, "mocap_3d")["frames"]
    figure(at, "mocap_events")
    ref = at.session_state["_wf_reference"]
    kf = ref.key_frames
    assert str(tuple(ref.phase_frames)) in at.success[0].value
    new_k2 = kf["K2_left"] + 4
    at.number_input(key="kf_K2_left").set_value(new_k2).run()
    n1 = int(np.floor(((new_k2 - 0) + (kf["K2_right"] - kf["K1_right"])) / 2 + 0.5))
    assert f"n1 = {n1}," in at.success[0].value
    if n1 != ref.phase_frames.n1:
        at.button(key="kf_apply").click().run()
        assert at.session_state["_wf_reference"].phase_frames.n1 == n1
    at.number_input(key="kf_K3_left").set_value(new_k2 - 1).run()
    assert any("do not make a cycle" in e.value for e in at.error)


# ---------------------------------------------------------------------------------------------
# Cooling schedules


def test_schedules_page_links_to_the_four_schedules_on_the_fit_page():
    at = open_page("app_pages/schedules.py")
    links = [p.proto for p in at.get("page_link")]
    assert any(p.page == "fit" and "Compare the four schedules" in p.label for p in links), \
        [(p.page, p.label) for p in links]


def test_schedules_page_curves_follow_t0_and_n():
    at = open_page("app_pages/schedules.py", t0="250", n="200")
    fig = figure(at, "schedules_chart")
    assert [t["name"] for t in fig["data"]] == ["linear", "cos", "power", "tanh"]
    for tr in fig["data"]:
        np.testing.assert_allclose(np.asarray(tr["y"], dtype=float),
                                   temperature_schedule(tr["name"], 250.0, 200))
    at.slider(key="t0").set_value(600.0).run()
    assert np.asarray(figure(at, "schedules_chart")["data"][0]["y"], dtype=float)[0] == pytest.approx(600.0)
    acc = figure(at, "acceptance_chart")
    c, de = at.number_input(key="c").value, at.number_input(key="delta_e").value
    temps = temperature_schedule("linear", 600.0, 200)
    expected = np.where(temps > 0, np.exp(-c * de / np.where(temps > 0, temps, 1.0)), 0.0)
    np.testing.assert_allclose(np.asarray(acc["data"][0]["y"], dtype=float), expected)


def test_schedules_page_step_mode_shows_each_decision():
    at = open_page("app_pages/schedules.py", n="300")
    table = at.dataframe[0].value
    assert {"attribute", "ΔE", "T", "probability", "u", "accepted"} <= set(table.columns)
    decision = lambda: next(m.value for m in at.markdown if m.value.startswith("**Iteration"))  # noqa: E731
    first = decision()
    assert first.startswith("**Iteration 0**")
    at.slider(key="step").set_value(5).run()
    fifth = decision()
    assert fifth.startswith("**Iteration 5**") and fifth != first
    row = at.dataframe[0].value.iloc[-1]
    assert int(row["iteration"]) == 5
    assert bool(row["accepted"]) == bool(row["ΔE"] < 0 or (row["T"] > 0 and row["u"] < row["probability"]))
    word = "accepted" if row["accepted"] else "rejected"
    assert f"**{word}**" in fifth


def test_schedules_page_step_table_follows_the_mixed_neighbours_draws():
    from ui.annealing_steps import N_DECISIONS
    from ui.fit_views import ALL_LABEL
    from walkfit.fitting import ALL_ATTRIBUTES, WalkObjective, default_steps, draw_moves

    at = open_page("app_pages/schedules.py", n="300", step_seed="0")
    assert at.selectbox(key="step_neighbour").value == "mixed"
    run = at.session_state["_wf_annealing_steps"][1]
    assert run.neighbour == "mixed"
    table = run.table
    # the recorded draw decided each move: accepted exactly when u is below the probability
    assert (table["accepted"] == (table["u"] < table["probability"])).all()
    steps = default_steps()
    dims, moves, u = draw_moves(np.random.default_rng(0), 300, steps, "mixed")
    m = len(table)
    assert m == N_DECISIONS
    np.testing.assert_array_equal(run.moves, moves[:m])
    np.testing.assert_array_equal(table["u"], u[:m])
    every = np.flatnonzero(dims[:m] == ALL_ATTRIBUTES)
    assert every.size, "no all-attribute move among the first decisions"
    assert list(table["attribute"].iloc[every]) == [ALL_LABEL] * every.size
    assert table[["from", "to", "step"]].iloc[every].isna().all().all()
    np.testing.assert_allclose(table["step (ranges)"], np.linalg.norm(moves[:m] / steps, axis=1))
    one = np.flatnonzero(dims[:m] != ALL_ATTRIBUTES)
    assert [VECTOR_NAMES.index(a) for a in table["attribute"].iloc[one]] == list(dims[one])
    np.testing.assert_allclose(table["step"].iloc[one], moves[one, dims[one]])
    np.testing.assert_allclose(table["to"].iloc[one] - table["from"].iloc[one], moves[one, dims[one]])
    # the first move starts at the default attributes: its neighbour's f is the objective there
    ref = at.session_state["_wf_reference"]
    f = WalkObjective(ref)
    x0 = default_attributes(ref.skeleton).to_vector()
    assert table["f neighbour"].iloc[0] == pytest.approx(f(x0 + moves[0]), rel=1e-9)
    k = int(every[0])
    at.slider(key="step").set_value(k).run()
    assert not at.exception, [e.value for e in at.exception]
    sentence = next(m.value for m in at.markdown if m.value.startswith("**Iteration"))
    assert f"**{ALL_LABEL}** at once" in sentence and "nan" not in sentence
    assert f"{table['step (ranges)'].iloc[k]:.2f} neighbour ranges" in sentence
    explanation = next(m.value for m in at.markdown if "A randomly selected neighbour" in m.value)
    assert "One attribute" in explanation and "All attributes at once" in explanation


def test_schedules_page_one_attribute_neighbour_from_the_control_and_the_link():
    from walkfit.fitting import default_steps, draw_moves

    at = open_page("app_pages/schedules.py", n="300")
    at.selectbox(key="step_neighbour").set_value("one-attribute").run()
    assert not at.exception, [e.value for e in at.exception]
    run = at.session_state["_wf_annealing_steps"][1]
    assert run.neighbour == "one-attribute"
    dims, moves, u = draw_moves(np.random.default_rng(0), 300, default_steps(), "one-attribute")
    m = len(run.table)
    np.testing.assert_array_equal(run.table["u"], u[:m])   # the draws of the seed, read back
    assert list(run.table["attribute"]) == [VECTOR_NAMES[d] for d in dims[:m]]
    assert run.table["step"].notna().all()
    at.slider(key="step").set_value(3).run()
    sentence = next(m.value for m in at.markdown if m.value.startswith("**Iteration"))
    assert f"changes **{VECTOR_NAMES[dims[3]]}** from" in sentence
    linked = open_page("app_pages/schedules.py", n="300", step_neighbour="one-attribute")
    assert linked.selectbox(key="step_neighbour").value == "one-attribute"
    assert linked.session_state["_wf_annealing_steps"][1].neighbour == "one-attribute"


def test_first_decisions_rejects_an_unknown_neighbour():
    from ui import annealing_steps
    from walkfit.mocap import synthetic_reference

    with pytest.raises(ValueError, match="neighbour"):
        annealing_steps.first_decisions(synthetic_reference(seed=0), "power", 400.0, 100, 2000.0, 0,
                                        neighbour="diagonal")


# ---------------------------------------------------------------------------------------------
# Fit


def test_fit_page_completes_a_short_run_and_replays_it():
    at = open_page("app_pages/fit.py")
    assert at.selectbox(key="schedule").value == "power"
    assert at.number_input(key="fit_t0").value == 400.0
    # walkfit's settings: C calibrated for acceptance APP_TARGET (docs/FITTING.md)
    assert at.checkbox(key="local").value and at.checkbox(key="calibrate").value
    assert at.number_input(key="p_start").value == 0.05
    assert at.number_input(key="fit_c").value == 2000.0
    charts = chart_elements(at)
    assert [c.proto.id for c in charts] and len(charts) == 1, "results shown before any run"
    assert figure(at, "fit_runs_chart")["data"] == [], "a curve drawn before any run"
    at.number_input(key="iterations").set_value(60)
    at.number_input(key="seed").set_value(3)
    at.button(key="fit_run").click().run()
    assert not at.exception, [e.value for e in at.exception]
    result = at.session_state["_wf_fit_result"].result
    assert result.nit == 60 and result.fun <= result.fun0
    assert "60 iterations" in at.success[0].value
    obj = figure(at, "fit_objective_chart")
    np.testing.assert_allclose(np.asarray(trace(obj, "best")["y"], dtype=float), result.trace["best"])
    skel = figure(at, "fit_skeletons_chart")
    assert len(skel["frames"]) > 10
    assert at.segmented_control(key="fit_compare").value == "side by side"
    from walkfit.plotting._search import best_so_far, snapshot_iterations

    search = figure(at, "fit_search_chart")
    its = snapshot_iterations(result.nit)
    assert len(search["frames"]) == len(its)
    _, best = best_so_far(result, its)
    assert [f["data"][-1]["y"][0] for f in search["frames"]] == pytest.approx(best.tolist())
    links = {p.proto.page: p.proto.query_string for p in at.get("page_link") if p.proto.query_string}
    assert set(links) == {"attributes", "ankle-path"}
    for query in links.values():
        values = dict(pair.split("=") for pair in query.split("&"))
        assert [float(values[name]) for name in VECTOR_NAMES] == result.x.tolist()   # exact
    for key in ("fit_error_chart", "fit_attributes_chart"):
        figure(at, key)
    downloads = [d.proto.label for d in at.get("download_button")]
    assert any("BVH" in label for label in downloads) and any("JSON" in label for label in downloads)
    at.slider(key="replay_1").set_value(-1).run()
    assert not at.exception
    start = figure(at, "fit_attributes_chart")
    x0 = np.asarray(trace(start, "fitted")["x"], dtype=float)
    default = np.asarray(trace(start, "default")["x"], dtype=float)
    np.testing.assert_allclose(x0, default)  # iteration -1 is the start: the default attributes


def test_fit_page_keeps_the_sessions_runs_overlaid_and_removes_or_replays_any():
    at = open_page("app_pages/fit.py", iterations="40", seed="1", calibrate="false")
    at.button(key="fit_run").click().run()
    at.selectbox(key="schedule").set_value("linear")
    at.number_input(key="seed").set_value(2)
    at.button(key="fit_run").click().run()
    assert not at.exception, [e.value for e in at.exception]
    book = at.session_state["_wf_fit_runs"]
    first, second = book.runs
    assert (first.result.settings["schedule"], second.result.settings["schedule"]) == ("power", "linear")
    curves = {tr["name"]: np.asarray(tr["y"], dtype=float) for tr in figure(at, "fit_runs_chart")["data"]}
    assert list(curves) == [first.label, second.label]
    assert "linear" in second.label and "seed 2" in second.label and "C 2000" in second.label
    np.testing.assert_allclose(curves[second.label], second.result.trace["current"])
    assert at.session_state["_wf_fit_result"].number == second.number       # the latest is shown
    at.selectbox(key=f"fit_shown_{second.number}").set_value(first.number).run()   # replay the first
    assert at.session_state["_wf_fit_result"].number == first.number
    assert first.label in at.success[0].value
    np.testing.assert_allclose(np.asarray(trace(figure(at, "fit_objective_chart"), "best")["y"], dtype=float),
                               first.result.trace["best"])
    at.button(key="fit_remove").click().run()
    assert [r.number for r in at.session_state["_wf_fit_runs"].runs] == [second.number]
    assert [tr["name"] for tr in figure(at, "fit_runs_chart")["data"]] == [second.label]
    at.button(key="fit_clear").click().run()
    assert figure(at, "fit_runs_chart")["data"] == [] and at.session_state["_wf_fit_result"] is None


def test_fit_page_compares_the_four_schedules_from_one_start_and_seed():
    from walkfit.fitting import SCHEDULES, WalkObjective, anneal, calibrate_c

    at = open_page("app_pages/fit.py", iterations="300", seed="5")
    at.button(key="fit_compare_schedules").click().run()
    assert not at.exception, [e.value for e in at.exception]
    group = at.session_state["_wf_fit_runs"].runs
    assert [r.result.settings["schedule"] for r in group] == list(SCHEDULES)
    f = WalkObjective(at.session_state["_wf_reference"])
    c = calibrate_c(f, f.default_vector(), t0=400.0, target_acceptance=0.05)
    fig = figure(at, "fit_runs_chart")
    names = [tr["name"] for tr in fig["data"]]
    assert names[:4] == list(SCHEDULES) and names[4:8] == [f"{s} · T" for s in SCHEDULES]
    table = at.dataframe[0].value         # the only table on the page
    assert list(table["schedule"]) == list(SCHEDULES)
    assert all("_" not in column for column in table.columns)
    for tr, (schedule, row) in zip(fig["data"][:4], zip(SCHEDULES, table.itertuples(index=False))):
        alone = anneal(f, f.default_vector(), schedule=schedule, iterations=300, seed=5, c=c)
        np.testing.assert_array_equal(np.asarray(tr["y"], dtype=float), alone.trace["current"])
        assert row[3] == alone.fun
    marked = {tr["name"]: tr["x"][0] for tr in fig["data"][8:]}
    for schedule, k in zip(SCHEDULES, table["iterations to converge"]):
        if np.isfinite(k):
            assert marked[f"{schedule} · converged"] == k


def test_fit_page_paper_settings_are_one_click_away():
    at = open_page("app_pages/fit.py")
    at.button(key="paper_settings").click().run()
    assert not at.checkbox(key="calibrate").value
    assert at.number_input(key="fit_c").value == 2000.0 and at.number_input(key="fit_t0").value == 400.0
    at.button(key="app_settings").click().run()
    assert at.checkbox(key="calibrate").value and at.number_input(key="p_start").value == 0.05


def test_fit_page_method_selector_runs_the_least_squares_fit():
    from walkfit.fitting import WalkObjective, fit_least_squares

    at = open_page("app_pages/fit.py")
    assert at.segmented_control(key="fit_method").value.startswith("Simulated annealing")
    at.segmented_control(key="fit_method").set_value("Least squares")
    at.slider(key="max_nfev").set_value(200)
    at.number_input(key="seed").set_value(2)
    at.button(key="fit_run").click().run()
    assert not at.exception, [e.value for e in at.exception]
    result = at.session_state["_wf_fit_result"].result
    assert result.settings["method"] == "least_squares" and result.nfev <= 200
    objective = WalkObjective(at.session_state["_wf_reference"])
    expected = fit_least_squares(objective, objective.default_vector(), max_nfev=200, seed=2)
    assert result.fun == expected.fun and "least squares" in at.success[0].value
    at.slider(key="replay_1").set_value(1).run()
    assert not at.exception and any("trust region" in c.value for c in at.caption)


def test_fit_result_stays_for_an_equal_reference_walk_and_hides_for_another():
    from walkfit.mocap import synthetic_reference

    at = open_page("app_pages/fit.py", iterations="20", seed="1")
    at.button(key="fit_run").click().run()
    assert at.session_state["_wf_fit_result"].result.nit == 20
    at.session_state["_wf_reference"] = synthetic_reference(seed=0)   # read again: a new object
    at.run()
    assert at.success and "20 iterations" in at.success[0].value
    at.session_state["_wf_reference"] = synthetic_reference(seed=1)
    at.run()
    assert not at.success and any("Run the fit" in i.value for i in at.info)


def test_fit_page_downloads_hold_the_fitted_walk(tmp_path):
    from ui import fit_views
    from walkfit.mocap import load_bvh

    at = open_page("app_pages/fit.py", iterations="30", seed="2")
    at.button(key="fit_run").click().run()
    record = at.session_state["_wf_fit_result"]
    ref = at.session_state["_wf_reference"]
    motion = load_bvh(fit_views.fitted_bvh(record.result.x, ref), name="fitted.bvh")
    assert motion.n_frames == ref.phase_frames.cycle_frames
    assert motion.frame_rate == pytest.approx(ref.frame_rate, rel=1e-3)
    data = json.loads(json.dumps(fit_views.result_dict(record.result, ref, record)))
    assert data["nit"] == 30 and data["reference"]["name"] == ref.name
    np.testing.assert_allclose([data["x"][n] for n in VECTOR_NAMES], record.result.x)
    assert len(data["trace"]["current"]) == 30


def test_fit_page_calibrates_c():
    from walkfit.fitting import WalkObjective, calibrate_c

    at = open_page("app_pages/fit.py", iterations="20", calibrate="true", p_start="0.3", fit_t0="100")
    at.button(key="fit_run").click().run()
    assert not at.exception
    ref = at.session_state["_wf_reference"]
    objective = WalkObjective(ref)
    expected = calibrate_c(objective, objective.default_vector(), t0=100.0, target_acceptance=0.3)
    assert at.session_state["_wf_fit_result"].c == pytest.approx(expected)
    assert f"C = {expected:.4g}" in at.success[0].value


def test_fit_page_same_seed_same_result():
    results = []
    for _ in range(2):
        at = open_page("app_pages/fit.py", iterations="40", seed="11", local="false")
        at.button(key="fit_run").click().run()
        results.append(at.session_state["_wf_fit_result"].result)
    assert results[0].n_local == 0
    np.testing.assert_array_equal(results[0].x, results[1].x)


def test_fit_page_neighbour_reaches_the_run_and_names_all_attribute_moves():
    from ui import fit_views
    from walkfit.fitting import WalkObjective, anneal

    at = open_page("app_pages/fit.py", iterations="80", seed="4", calibrate="false")
    assert at.selectbox(key="neighbour").value == "mixed"
    at.button(key="fit_run").click().run()
    mixed = at.session_state["_wf_fit_result"].result
    assert mixed.settings["neighbour"] == "mixed" and "neighbour mixed" in at.success[0].value
    dims = mixed.trace["dimension"].to_numpy()
    every = np.flatnonzero(dims == -1)
    assert every.size and (mixed.trace["phase"].iloc[every] == "sa").all()
    record = at.session_state["_wf_fit_result"]
    data = fit_views.result_dict(mixed, at.session_state["_wf_reference"], record)
    assert data["settings"]["neighbour"] == "mixed"
    assert [a == "all" for a in data["trace"]["attribute"]] == list(dims == -1)
    assert data["trace"]["attribute"][int(np.flatnonzero(dims >= 0)[0])] in VECTOR_NAMES
    at.slider(key="replay_1").set_value(int(every[0])).run()
    assert not at.exception, [e.value for e in at.exception]
    assert any(f"Iteration {every[0]}: annealing tried a neighbour moving {fit_views.ALL_LABEL}" in c.value
               for c in at.caption)

    at.selectbox(key="neighbour").set_value("one-attribute")
    at.button(key="fit_run").click().run()
    assert not at.exception, [e.value for e in at.exception]
    one = at.session_state["_wf_fit_result"].result
    ref = at.session_state["_wf_reference"]
    f = WalkObjective(ref)
    expected = anneal(f, f.default_vector(), iterations=80, seed=4, neighbour="one-attribute")
    np.testing.assert_array_equal(one.x, expected.x)
    assert one.settings["neighbour"] == "one-attribute"
    assert (one.trace["dimension"] >= 0).all()
    assert not np.array_equal(one.x, mixed.x)


def test_fit_page_calibrates_c_with_the_chosen_neighbour():
    from walkfit.fitting import WalkObjective, calibrate_c

    at = open_page("app_pages/fit.py", iterations="20", calibrate="true", p_start="0.5",
                   neighbour="one-attribute")
    assert at.selectbox(key="neighbour").value == "one-attribute"
    at.button(key="fit_run").click().run()
    assert not at.exception
    f = WalkObjective(at.session_state["_wf_reference"])
    one = calibrate_c(f, f.default_vector(), t0=400.0, neighbour="one-attribute")
    assert at.session_state["_wf_fit_result"].c == pytest.approx(one)
    assert one != pytest.approx(calibrate_c(f, f.default_vector(), t0=400.0, neighbour="mixed"))


def test_attribute_names_name_all_attribute_moves_and_reject_others():
    from ui.fit_views import ALL_LABEL, attribute_names

    assert attribute_names([0, -1, 13]) == [VECTOR_NAMES[0], ALL_LABEL, VECTOR_NAMES[13]]
    assert attribute_names([-1], all_label="all") == ["all"]
    for bad in (14, -2):
        with pytest.raises(ValueError, match="dimensions"):
            attribute_names([bad])


def test_fit_page_model_selector_defaults_to_the_papers_model_and_fits_an_extended_one():
    from ui import fit_views
    from walkfit.fitting import WalkObjective, fit_least_squares
    from walkfit.mocap import load_bvh
    from walkfit.walk import ModelSpec

    at = open_page("app_pages/fit.py")
    assert at.multiselect(key="fit_model").value == []
    at.segmented_control(key="fit_method").set_value("Least squares")
    at.slider(key="max_nfev").set_value(300)
    at.multiselect(key="fit_model").set_value(["torso_lean", "arm_lag"])
    at.number_input(key="seed").set_value(2)
    at.button(key="fit_run").click().run()
    assert not at.exception, [e.value for e in at.exception]
    record = at.session_state["_wf_fit_result"]
    model = ModelSpec(["arm_lag", "torso_lean"])
    ref = at.session_state["_wf_reference"]
    objective = WalkObjective(ref, model=model)
    expected = fit_least_squares(objective, objective.default_vector(), max_nfev=300, seed=2)
    assert record.model == model and record.result.x.shape == (17,)
    assert record.result.fun == expected.fun
    assert "Arm swing lag" in at.success[0].value and "Torso lean" in at.success[0].value
    bars = figure(at, "fit_attributes_chart")
    shown = np.asarray(trace(bars, "fitted")["x"], dtype=float)        # each number's place in its range
    width = objective.upper - objective.lower
    np.testing.assert_allclose(shown, (record.result.x - objective.lower) / width)
    at.slider(key="replay_1").set_value(1).run()
    assert not at.exception and any("trust region" in c.value for c in at.caption)
    figure(at, "fit_skeletons_chart")
    data = json.loads(json.dumps(fit_views.result_dict(record.result, ref, record)))
    assert data["extensions"] == ["arm_lag", "torso_lean"] and list(data["x"]) == list(model.names)
    motion = load_bvh(fit_views.fitted_bvh(record.result.x, ref, model), name="fitted.bvh")
    assert motion.n_frames == ref.phase_frames.cycle_frames


def test_fit_page_paper_model_run_matches_the_papers_objective():
    from walkfit.fitting import WalkObjective, fit_least_squares

    at = open_page("app_pages/fit.py", fit_method="Least squares", max_nfev="200", seed="4")
    at.button(key="fit_run").click().run()
    record = at.session_state["_wf_fit_result"]
    objective = WalkObjective(at.session_state["_wf_reference"])
    assert record.model.is_paper and record.result.x.shape == (14,)
    assert record.result.fun == fit_least_squares(objective, objective.default_vector(), max_nfev=200,
                                                  seed=4).fun


# ---------------------------------------------------------------------------------------------
# What the model misses


def test_misses_page_says_an_exact_fit_misses_nothing():
    at = open_page("app_pages/misses.py")
    assert at.session_state["_wf_reference"].source == "synthetic"
    assert any("fits this walk exactly" in i.value for i in at.info)
    assert any("Nothing left to explain" in m.value for m in at.success)
    # no share, no ranking, no residual charts of rounding noise, no red arrow of 0.0 %
    assert not any("%" in c.label for c in at.checkbox), [c.label for c in at.checkbox]
    keys = {c.proto.id for c in chart_elements(at)}
    for key in ("misses_drops", "misses_parts", "misses_offsets", "misses_strip"):
        assert not any(key in k for k in keys), f"{key} is drawn for an exact fit"
    assert all(not m.proto.delta for m in at.metric), [m.proto.delta for m in at.metric]
    at.checkbox(key="ext_crossing_lead").check().run()      # ticking an extension keeps it so
    assert not at.exception, [e.value for e in at.exception]
    assert all(not m.proto.delta for m in at.metric), [m.proto.delta for m in at.metric]
    assert any("Nothing left to explain" in m.value for m in at.success)


@pytest.mark.data
def test_misses_page_diagnoses_the_papers_fit_and_an_extension_refits_lower(cmu_dir, monkeypatch):
    from walkfit.fitting import WalkObjective, diagnose, refit
    from walkfit.walk import EXTENSIONS, ModelSpec

    at = open_clip_page("app_pages/misses.py", "08_07", cmu_dir, monkeypatch)
    ref = at.session_state["_wf_reference"]
    assert ref.name == "08_07" and not at.info
    assert sorted(c.label.split(" (≈")[0] for c in at.checkbox) == sorted(e.label for e in EXTENSIONS)
    fits = at.session_state["_wf_misses_fits"]
    paper_x, paper_fun = fits[(ref.fingerprint, ())]
    assert paper_fun == WalkObjective(ref)(paper_x)
    parts = figure(at, "misses_parts")
    table = diagnose(ref, paper_x).group_table()
    np.testing.assert_allclose(np.asarray(trace(parts, "paper's model: constant")["y"], dtype=float),
                               table["constant"] ** 2)
    for key in ("misses_offsets", "misses_strip", "misses_skeletons", "misses_drops"):
        figure(at, key)

    at.checkbox(key="ext_torso_lean").check().run()
    assert not at.exception, [e.value for e in at.exception]
    model = ModelSpec(["torso_lean"])
    x, fun = at.session_state["_wf_misses_fits"][(ref.fingerprint, model.extensions)]
    assert fun < paper_fun and fun == WalkObjective(ref, model=model)(x)
    assert (model, fun) == refit(ref, paper_x, target=model)[::2]
    shown = [m.value for m in at.metric if m.label.startswith("Objective, with")]
    assert shown == [f"{fun:.4g} m²"]
    assert len(trace(figure(at, "misses_parts"), "with the extensions: varying")["y"]) == len(table)


# ---------------------------------------------------------------------------------------------
# Experiments


@pytest.mark.slow
def test_experiments_page_runs_a_small_table2_grid_and_peers():
    from ui import stored_results

    at = open_page("app_pages/experiments.py")
    assert at.multiselect(key="t2_clips").value == [next(o for o in at.multiselect(key="t2_clips").options
                                                         if o.startswith("current"))]
    assert at.selectbox(key="t2_neighbour").value == "mixed"
    at.multiselect(key="t2_schedules").set_value(["power"])
    at.slider(key="t2_runs").set_value(2)
    at.slider(key="t2_iterations").set_value(50)
    at.selectbox(key="t2_neighbour").set_value("one-attribute")
    next(b for b in at.button if b.label == "Run Table 2").click().run()
    assert not at.exception, [e.value for e in at.exception]
    result = at.session_state["_wf_table2"]
    assert result.settings["neighbour"] == "one-attribute"
    assert (result.runs["neighbour"] == "one-attribute").all()
    assert any("one-attribute neighbour" in c.value for c in at.caption)
    shown = [d.value for d in at.dataframe]
    assert all("_" not in str(column) for t in shown for column in t.columns), "snake_case headers"
    table = next(t for t in shown
                 if t.reset_index(drop=True).equals(stored_results.plain_table(result.table)))
    assert len(table) == 2 and set(table["local search"]) == {True, False}
    assert (table["runs"] == 2).all()
    boxes = figure(at, "table2_boxes")
    assert sorted(t["name"] for t in boxes["data"]) == ["LS no, power", "LS yes, power"]

    at.multiselect(key="race_methods").set_value(["walkfit_least_squares", "walkfit_sa_paper"])
    at.select_slider(key="race_budget").set_value(300)
    at.slider(key="race_seeds").set_value(1)
    next(b for b in at.button if b.label.startswith("Run a short race")).click().run()
    assert not at.exception, [e.value for e in at.exception]
    short = at.session_state["_wf_race"]
    assert set(short.runs["method"]) == {"walkfit_least_squares", "walkfit_sa_paper"}
    assert (short.runs["nfev"] <= short.runs["budget"]).all() and short.runs["budget"].max() == 300
    drawn = figure(at, "race_short_chart")
    assert {t["name"] for t in drawn["data"] if t.get("showlegend", True) is not False} >= {
        "walkfit_least_squares", "walkfit_sa_paper"}
    paper_sa = next(t for t in drawn["data"]
                    if t.get("name") == "walkfit_sa_paper" and "markers" in t["mode"])
    assert len(paper_sa["x"]) >= 4, "the paper's annealing drawn from too few budgets"
    targets = next(d.value for d in at.dataframe if "target" in d.value.columns)
    assert not targets.isin([np.inf]).any().any()
    assert all("inf" not in str(v).lower() for v in targets.to_numpy().ravel())
    assert any("2 methods × 1 seed " in c.value for c in at.caption)


def test_experiments_page_draws_the_stored_race():
    at = open_page("app_pages/experiments.py")
    stored = figure(at, "race_stored_chart")
    names = {t["name"] for t in stored["data"] if "name" in t}
    assert "walkfit_least_squares" in names and "walkfit_sa_paper" in names
    assert any("Stored: `walkfit race" in c.value for c in at.caption)


def test_experiments_page_shows_the_stored_results_without_pressing_anything():
    from ui import stored_results
    from walkfit.experiments import Table2Result, read_comparison, read_t0c_grid

    data = Path(__file__).resolve().parents[1] / "data"
    at = open_page("app_pages/experiments.py")
    assert not at.warning, [w.value for w in at.warning]
    table2 = Table2Result.read(data / "table2")
    shown = [d.value.reset_index(drop=True) for d in at.dataframe]
    assert all("_" not in str(column) for t in shown for column in t.columns), "snake_case headers"
    assert any(t.equals(stored_results.plain_table(table2.table)) for t in shown), \
        "the stored Table 2 is not on the page"
    peers_table, _, peers_record = read_comparison(data / "compare")
    assert any(t.equals(stored_results.plain_table(peers_table)) for t in shown), \
        "the stored comparison is not on the page"
    captions = "\n".join(c.value for c in at.caption)
    for record in (table2.settings, peers_record, read_t0c_grid(data / "t0c")[1]):
        assert record["git_commit"][:12] in captions and record["date"] in captions
    grid, _ = read_t0c_grid(data / "t0c")
    schedule = at.radio(key="stored_t0c_schedule").value
    part = grid[grid["schedule"] == schedule]
    expected = part.pivot_table(index="t0", columns="c", values="final_value", aggfunc="mean")
    heat = figure(at, "stored_t0c_heatmap")
    assert np.allclose(np.asarray(heat["data"][0]["customdata"], dtype=float), expected.to_numpy())
    assert figure(at, "stored_peers_chart")["data"]


def test_experiments_page_explains_a_damaged_stored_file_and_still_runs(tmp_path, monkeypatch):
    import shutil

    from ui import stored_results

    damaged = tmp_path / "table2"
    shutil.copytree(stored_results.DATA / "table2", damaged)
    (damaged / "table.csv").write_text("not,a\ntable 2\n", encoding="utf-8")
    monkeypatch.setattr(stored_results, "TABLE2", damaged)
    monkeypatch.setattr(stored_results, "T0C", tmp_path / "no_grid_here")
    at = open_page("app_pages/experiments.py")
    warnings = "\n".join(w.value for w in at.warning)
    assert "table.csv" in warnings and "expected the columns" in warnings
    assert "no_grid_here" in warnings and "t0c.json" in warnings
    assert figure(at, "stored_peers_chart")["data"], "one damaged folder hides the others"
    at.multiselect(key="t2_schedules").set_value(["power"])
    at.slider(key="t2_runs").set_value(2)
    at.slider(key="t2_iterations").set_value(50)
    next(b for b in at.button if b.label == "Run Table 2").click().run()
    assert not at.exception, [e.value for e in at.exception]
    assert len(at.session_state["_wf_table2"].runs) == 4
    assert "table.csv" in "\n".join(w.value for w in at.warning)


def test_experiments_page_runs_a_style_that_is_also_the_current_walk_once(cmu_dir, monkeypatch):
    at = open_clip_page("app_pages/experiments.py", "07_01", cmu_dir, monkeypatch)
    style = next(o for o in at.multiselect(key="t2_clips").options if o.startswith("07_01"))
    at.multiselect(key="t2_clips").set_value(["current reference walk", style])
    at.multiselect(key="t2_schedules").set_value(["power"])
    at.slider(key="t2_runs").set_value(2)
    at.slider(key="t2_iterations").set_value(50)
    next(b for b in at.button if b.label == "Run Table 2").click().run()
    assert not at.exception and not at.error, [e.value for e in at.error]
    assert set(at.session_state["_wf_table2"].runs["clip"]) == {"07_01"}


def test_experiments_page_grid_refuses_bad_numbers():
    at = open_page("app_pages/experiments.py")
    at.text_input(key="grid_t0").set_value("10, lots")
    next(b for b in at.button if b.label == "Run the grid").click().run()
    assert not at.exception
    assert any(re.search("comma-separated numbers", e.value) for e in at.error)


@pytest.mark.data
def test_mocap_page_overlays_recorded_and_retargeted_skeletons(cmu_dir, monkeypatch):
    at = open_clip_page("app_pages/mocap.py", "07_01", cmu_dir, monkeypatch)
    ref = at.session_state["_wf_reference"]
    names = [t.get("name") for t in figure(at, "mocap_3d")["data"]]
    assert any(n and n.startswith("recorded skeleton") for n in names)
    assert any(n and n.startswith("LOA1 joints at the recorded positions") for n in names)
    overlaid = figure(at, "mocap_3d")
    at.segmented_control(key="mocap_layout").set_value("side by side").run()
    apart = figure(at, "mocap_3d")
    # plot axes are (z, x, y) of walkfit: side by side, the LOA1 skeleton moves along the walk
    # (walkfit z = plot x), which the side camera shows beside the recorded one
    shift = (np.asarray(apart["data"][-1]["x"], dtype=float)
             - np.asarray(overlaid["data"][-1]["x"], dtype=float))
    assert np.nanmax(np.abs(shift)) > 0.6
    phases = f"n1 = {ref.phase_frames.n1}, n2 = {ref.phase_frames.n2}, n3 = {ref.phase_frames.n3}"
    assert phases in at.success[0].value


def test_experiments_page_heat_map_over_t0_and_c():
    at = open_page("app_pages/experiments.py")
    at.text_input(key="grid_t0").set_value("10, 100")
    at.text_input(key="grid_c").set_value("20, 2000")
    at.slider(key="grid_iterations").set_value(50)
    next(b for b in at.button if b.label == "Run the grid").click().run()
    assert not at.exception, [e.value for e in at.exception]
    heat = figure(at, "t0c_heatmap")
    z = np.asarray(heat["data"][0]["z"], dtype=float)
    assert z.shape == (2, 2)
    assert list(heat["data"][0]["x"]) == ["20", "2000"] and list(heat["data"][0]["y"]) == ["10", "100"]


@pytest.mark.data
def test_fit_page_chooses_its_clip(cmu_dir, monkeypatch):
    monkeypatch.setenv("WALKFIT_MOCAP_DIR", str(cmu_dir))
    at = open_page("app_pages/fit.py")
    assert at.selectbox(key="fit_reference").value == "synthetic"
    at.selectbox(key="fit_reference").set_value("cmu:07_12").run()
    assert not at.exception, [e.value for e in at.exception]
    assert at.session_state["_wf_reference"].name == "07_12"
    assert at.query_params.get("ref") == "cmu:07_12"
    at.number_input(key="iterations").set_value(20)
    at.button(key="fit_run").click().run()
    assert at.session_state["_wf_fit_result"].reference_name == "07_12"
    assert at.selectbox(key="fit_reference").value == "cmu:07_12"


def test_first_decisions_are_cached_by_the_references_value_not_its_identity():
    from ui import annealing_steps
    from walkfit.mocap import synthetic_reference

    a, same, other = synthetic_reference(seed=0), synthetic_reference(seed=0), synthetic_reference(seed=1)
    first = annealing_steps.first_decisions(a, "power", 400.0, 20, 2000.0, 0, "mixed")
    assert annealing_steps.first_decisions(same, "power", 400.0, 20, 2000.0, 0, "mixed") is first
    assert annealing_steps.first_decisions(other, "power", 400.0, 20, 2000.0, 0, "mixed") is not first


def test_measured_names_each_sitting_of_a_race_once_with_its_methods():
    from ui import stored_results

    first = {"command": "walkfit race --jobs 2 --out data/race", "git_commit": "a" * 40, "date": "d1"}
    second = {"command": "walkfit race --update --methods m3", "git_commit": "b" * 40, "date": "d2"}
    record = {"methods": ["m1", "m2", "m3"], "sittings": {"m1": first, "m2": dict(first), "m3": second}}
    text = stored_results.race_measured(record, lead="Stored:")
    assert text.count("walkfit race --jobs 2") == 1 and text.count("--update") == 1
    assert "(m1, m2)" in text and "(m3)" in text
    single = stored_results.race_measured({"methods": ["m1", "m2"], **first}, lead="Stored:")
    assert single == f"Stored: `{first['command']}` at commit `{'a' * 12}`, d1."
    assert stored_results.measured(first) == f"Measured by `{first['command']}` at commit `{'a' * 12}`, d1."


def test_schedules_decision_table_says_no_single_attribute_in_plain_words():
    """An all-attribute move has no from/to/step: the table shows a dash, not None; names are words."""
    at = open_page("app_pages/schedules.py", step="7")
    assert not at.exception, [e.value for e in at.exception]
    table = at.dataframe[0].value
    assert (table["attribute"].str.startswith("all")).any(), "no all-attribute move to check"
    for column in ("from", "to", "step"):
        cells = table[column].tolist()
        assert all(isinstance(c, str) and c not in ("None", "nan", "") for c in cells), cells
        assert all(c == "—" for c, a in zip(cells, table["attribute"]) if a.startswith("all"))
    assert not table["attribute"].str.contains("_").any(), table["attribute"].tolist()
