"""The "Direct the walk" page under ``streamlit.testing.v1.AppTest``: it directs the fitted walk
to the sliders' speed and stride, walks it for the cycles asked, beside the performer's recording
at the nearest speed, and takes its fitted walk from each of its sources."""
from __future__ import annotations

import re

import numpy as np
import pytest

from test_app_pages import figure, open_clip_page, open_page
from walkfit.directing import WalkRequest, adapt_walk, adapted_objective, directed_walk, walk_gait
from walkfit.errors import WalkfitError
from walkfit.fitting import WalkObjective, fit_least_squares
from walkfit.mocap import load_bvh, load_reference
from walkfit.plotting._skeleton3d import sample_frames

PAGE = "app_pages/direct.py"


def _metrics(at) -> dict:
    return {m.label: m.value for m in at.metric}


def _expected_walk(cmu_dir, clip, speed, cycles, step_length=None, exact_speed=False):
    """The walk the page should show: the fit it runs here (least squares, 500 evaluations), directed."""
    from ui.direct import HERE_EVALUATIONS

    ref = load_reference(cmu_dir / f"{clip}.bvh")
    objective = WalkObjective(ref)
    x = fit_least_squares(objective, objective.default_vector(), max_nfev=HERE_EVALUATIONS, seed=0).x
    adapted = adapt_walk(x, WalkRequest(speed, step_length=step_length), ref, repair_evaluations=0,
                         exact_speed=exact_speed)
    return adapted, directed_walk(adapted, cycles)


def _step_caption(walk, adapted) -> str:
    return f"{walk.attributes.step_length:.2f} m a step, {adapted.cadence:.0f} steps a minute."


def _red_forward(fig, frame) -> np.ndarray:
    """The directed walker's joints' forward coordinate (plot x) at an animation frame."""
    return np.asarray(fig["frames"][frame]["data"][1]["x"], dtype=float)


@pytest.mark.data
def test_direct_page_walks_the_fit_at_the_speed_asked_beside_the_nearest_recording(cmu_dir, monkeypatch):
    at = open_clip_page(PAGE, "07_01", cmu_dir, monkeypatch)
    assert at.title[0].value == "Direct the walk"
    speed = at.slider(key="direct_speed")
    ref = load_reference(cmu_dir / "07_01.bvh")
    assert speed.value == pytest.approx(round(walk_gait(ref).speed * 20) / 20)
    speed.set_value(1.8).run()
    assert not at.exception, [e.value for e in at.exception]
    adapted, walk = _expected_walk(cmu_dir, "07_01", 1.8, 4)
    fig = figure(at, "direct_chart")
    idx, _ = sample_frames(walk.n_frames, walk.frame_rate, 30.0)
    assert len(fig["frames"]) == len(idx)
    for k in (0, len(idx) // 2, len(idx) - 1):
        np.testing.assert_allclose(_red_forward(fig, k), walk.positions[idx[k], :, 2], atol=1e-4)
    names = [t.get("name") for t in fig["data"]]
    # 07_12 walks at 1.96 m/s, the performer's recording nearest 1.8 (07_01: 1.36, 07_05: 1.0)
    assert f"directed walk, {walk.speed:.2f} m/s" in names and "recording 07_12, 1.96 m/s" in names
    target = load_reference(cmu_dir / "07_12.bvh")
    shown = adapted.vector.copy()
    shown[:14] = walk.attributes.to_vector()
    rms = adapted_objective(adapted, target).rms_cm(shown)["all"]
    assert _metrics(at)["Error against 07_12 (1.96 m/s)"] == f"{rms:.1f} cm"
    assert _step_caption(walk, adapted) in [c.value for c in at.caption]
    assert _metrics(at)["Speed walked"] == f"{walk.speed:.2f} m/s"


@pytest.mark.data
def test_direct_page_stride_and_cycles_sliders(cmu_dir, monkeypatch):
    at = open_clip_page(PAGE, "07_05", cmu_dir, monkeypatch)
    assert at.slider(key="direct_step").disabled
    at.toggle(key="direct_own_stride").set_value(True).run()
    at.slider(key="direct_step").set_value(0.9).run()
    at.slider(key="direct_cycles").set_value(2).run()
    assert not at.exception, [e.value for e in at.exception]
    speed = at.slider(key="direct_speed").value
    adapted, walk = _expected_walk(cmu_dir, "07_05", speed, 2, step_length=0.9)
    assert adapted.step_length == 0.9 and walk.cycles == 2
    assert _step_caption(walk, adapted) in [c.value for c in at.caption]
    fig = figure(at, "direct_chart")
    idx, _ = sample_frames(walk.n_frames, walk.frame_rate, 30.0)
    assert len(fig["frames"]) == len(idx)
    np.testing.assert_allclose(_red_forward(fig, len(idx) - 1), walk.positions[idx[-1], :, 2], atol=1e-4)
    labels = [d.proto.label for d in at.get("download_button")]
    assert labels == ["Download the walk (BVH, 2 cycles)"]
    from ui.direct import bvh_text

    assert load_bvh(bvh_text(walk), name="walk.bvh").n_frames == walk.n_frames


def test_direct_page_without_a_recording_of_the_performer():
    at = open_page(PAGE)                      # the synthetic walk: no recording to compare with
    assert not at.exception, [e.value for e in at.exception]
    assert any("no other recording" in c.value for c in at.caption)
    fig = figure(at, "direct_chart")
    walker = re.compile(r"directed walk, \d+\.\d\d m/s")
    assert sum(bool(walker.fullmatch(str(t.get("name")))) for t in fig["data"]) == 1
    assert "recording" not in " ".join(str(t.get("name")) for t in fig["data"])


@pytest.mark.data
def test_direct_page_sources_the_fit_page_run_and_the_stored_fit(cmu_dir, monkeypatch):
    at = open_clip_page(PAGE, "07_05", cmu_dir, monkeypatch)
    at.selectbox(key="direct_source").set_value("the Fit page's last run").run()
    assert any("no such fit" in i.value for i in at.info)
    at.switch_page("app_pages/fit.py").run()
    at.segmented_control(key="fit_method").set_value("Least squares")
    at.slider(key="max_nfev").set_value(100)
    at.button[0].click().run()
    record = at.session_state["_wf_fit_result"]
    at.switch_page(PAGE).run()
    assert not at.exception, [e.value for e in at.exception]
    assert any("the Fit page's run" in c.value and f"{record.result.fun:.4g}" in c.value for c in at.caption)
    at.selectbox(key="direct_source").set_value("the stored best fit").run()
    from ui.misses import stored_fit
    from walkfit.walk import PAPER_MODEL

    stored = stored_fit(at.session_state["_wf_reference"], PAPER_MODEL)
    assert stored is not None
    assert any(f"stored best fit (objective {stored[1]:.4g})" in c.value for c in at.caption)



@pytest.mark.data
def test_direct_page_exact_speed_and_a_request_the_model_cannot_walk(cmu_dir, monkeypatch):
    at = open_clip_page(PAGE, "07_01", cmu_dir, monkeypatch)
    at.toggle(key="direct_exact").set_value(True).run()
    at.slider(key="direct_speed").set_value(1.6).run()
    assert not at.exception, [e.value for e in at.exception]
    _, walk = _expected_walk(cmu_dir, "07_01", 1.6, 4, exact_speed=True)
    assert _metrics(at)["Speed walked"] == f"{walk.speed:.2f} m/s"
    assert abs(walk.speed - 1.6) < abs(_expected_walk(cmu_dir, "07_01", 1.6, 4)[1].speed - 1.6)
    # a long stride at the top speed asks the model for more than Table 1 allows: a clear message
    with pytest.raises(WalkfitError) as refused:
        _expected_walk(cmu_dir, "07_01", 3.0, 4, step_length=2.0, exact_speed=True)
    at.toggle(key="direct_own_stride").set_value(True).run()
    at.slider(key="direct_step").set_value(2.0).run()
    at.slider(key="direct_speed").set_value(3.0).run()
    assert not at.exception, [e.value for e in at.exception]
    assert [w.value for w in at.warning] == [f"This walk cannot be directed there: {refused.value}"]
