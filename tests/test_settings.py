"""Settings objects: a public function's options are the fields of one frozen dataclass, given as
``settings=`` or as keywords, validated when the object is made; an unknown option names itself."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from walkfit.errors import InputError, InputTypeError
from walkfit.experiments import (
    FigureRunSettings,
    PeerSettings,
    RaceSettings,
    Table2Settings,
    c_runs,
    compare_peers,
    run_race,
    run_table2,
    t0_c_grid,
)
from walkfit.fitting import (
    AnnealSettings,
    LeastSquaresSettings,
    WalkObjective,
    anneal,
    anneal_chains,
    anneal_schedules,
    fit_least_squares,
)
from walkfit.mocap import synthetic_reference
from walkfit.plotting import (
    AnimationSettings,
    SideViewSettings,
    compare_walks,
    side_view,
    skeleton_animation,
    walk_steps_animation,
)


def sphere(X):
    return np.sum(np.atleast_2d(X) ** 2, axis=1)


@pytest.fixture(scope="module")
def objective():
    return WalkObjective(synthetic_reference(seed=1))


def _walk():
    t = np.linspace(0, 1, 31)[:, None]
    return np.stack([np.hstack([0 * t, 0.9 + 0 * t, t]), np.hstack([0 * t, 0 * t, t])], axis=1)


#: (the call with one extra keyword, the settings class whose fields are the valid options)
CALLS = {
    "anneal": (lambda **k: anneal(sphere, [1.0], steps=[0.1], **k), AnnealSettings),
    "anneal_chains": (lambda **k: anneal_chains(sphere, [1.0], seeds=[0], steps=[0.1], **k),
                      AnnealSettings),
    "anneal_schedules": (lambda **k: anneal_schedules(sphere, [1.0], steps=[0.1], **k),
                         AnnealSettings),
    "fit_least_squares": (lambda **k: fit_least_squares(None, [1.0], **k), LeastSquaresSettings),
    "run_table2": (lambda **k: run_table2(["no_such_clip"], **k), Table2Settings),
    "compare_peers": (lambda **k: compare_peers(["no_such_clip"], **k), PeerSettings),
    "run_race": (lambda **k: run_race(["no_such_clip"], **k), RaceSettings),
    "c_runs": (lambda **k: c_runs(sphere, [1.0], [1.0], **k), FigureRunSettings),
    "t0_c_grid": (lambda **k: t0_c_grid(sphere, [1.0], [1.0], [1.0], **k), FigureRunSettings),
    "skeleton_animation": (lambda **k: skeleton_animation(_walk(), [-1, 0], frame_rate=30, **k),
                           AnimationSettings),
    "compare_walks": (lambda **k: compare_walks(_walk(), _walk(), [-1, 0], frame_rate=30, **k),
                      AnimationSettings),
    "walk_steps_animation": (lambda **k: walk_steps_animation([_walk()], [-1, 0], frame_rate=30,
                                                              **k), AnimationSettings),
    "side_view": (lambda **k: side_view(_walk(), [-1, 0], **k), SideViewSettings),
}


@pytest.mark.parametrize("name", sorted(CALLS))
def test_an_unknown_option_is_a_type_error_naming_it_and_the_valid_ones(name):
    call, settings_class = CALLS[name]
    with pytest.raises(InputTypeError, match="unknown option 'no_such_option'") as caught:
        call(no_such_option=1)
    message = str(caught.value)
    assert settings_class.__name__ in message
    assert all(field.name in message for field in dataclasses.fields(settings_class))


@pytest.mark.parametrize("name", sorted(CALLS))
def test_settings_of_another_class_are_a_type_error(name):
    call, settings_class = CALLS[name]
    with pytest.raises(InputTypeError, match=f"settings must be a {settings_class.__name__}"):
        call(settings={"t0": 1.0})


def test_settings_and_the_same_keyword_options_give_the_same_run():
    options = {"t0": 1.0, "c": 10.0, "iterations": 150, "steps": [0.1], "schedule": "cos"}
    by_keywords = anneal(sphere, [1.0], seed=4, **options)
    by_settings = anneal(sphere, [1.0], seed=4, settings=AnnealSettings(**options))
    assert np.array_equal(by_keywords.trace["current"], by_settings.trace["current"])
    assert by_keywords.settings == by_settings.settings
    assert by_keywords.settings["schedule"] == "cos" and by_keywords.settings["t0"] == 1.0


def test_keyword_options_replace_the_fields_of_the_settings():
    settings = AnnealSettings(t0=1.0, c=10.0, iterations=150, steps=[0.1])
    run = anneal(sphere, [1.0], seed=0, settings=settings, iterations=80)
    assert run.nit == 80 and run.settings["t0"] == 1.0
    assert settings.iterations == 150             # frozen: the caller's settings stay as they were
    with pytest.raises(dataclasses.FrozenInstanceError):
        settings.t0 = 2.0


@pytest.mark.parametrize("make, match", [
    (lambda: AnnealSettings(t0=-1.0), "t0"),
    (lambda: AnnealSettings(iterations=10, local_search_max_iterations=10),
     "local_search_max_iterations"),
    (lambda: AnnealSettings(neighbour="diagonal"), "neighbour"),
    (lambda: LeastSquaresSettings(reach_weights=()), "reach_weights"),
    (lambda: LeastSquaresSettings(max_nfev=1), "max_nfev"),
    (lambda: Table2Settings(runs=0), "runs"),
    (lambda: Table2Settings(c="often"), "c must be"),
    (lambda: PeerSettings(optimisers=["bfgs"]), "optimisers"),
    (lambda: RaceSettings(max_budget=2), "max_budget"),
    (lambda: FigureRunSettings(window=0), "window"),
    (lambda: AnimationSettings(target_fps=0), "target_fps"),
])
def test_settings_are_validated_when_made_naming_the_parameter(make, match):
    with pytest.raises(InputError, match=match):
        make()


def test_validated_settings_hold_the_values_in_the_form_used():
    settings = Table2Settings(schedules=["power"], local_search=[True], c=2000)
    assert settings.schedules == ("power",) and settings.local_search == (True,)
    assert isinstance(settings.c, float) and settings.neighbour == "mixed"
    assert AnnealSettings(steps=np.array([0.1, 0.2])).steps == (0.1, 0.2)
    assert RaceSettings(budgets=[300, 100, 300]).budgets == (100, 300)


def test_a_runner_that_varies_a_field_does_not_take_it():
    with pytest.raises(InputTypeError, match="c_runs varies c"):
        c_runs(sphere, [1.0], [1.0], c=3.0)
    with pytest.raises(InputTypeError, match="t0_c_grid varies t0 and c"):
        t0_c_grid(sphere, [1.0], [1.0], [1.0], t0=3.0)
    with pytest.raises(InputTypeError, match="schedules"):
        anneal_schedules(sphere, [1.0], schedule="cos", steps=[0.1])


def test_walk_steps_animation_refuses_the_fields_it_cannot_draw():
    with pytest.raises(InputError, match="camera"):
        walk_steps_animation([_walk()], [-1, 0], frame_rate=30, camera="fixed")


def test_compare_walks_keeps_its_own_names_unless_asked(objective):
    ref = objective.reference
    walks = (ref.positions, ref.positions, ref.skeleton.parents)
    fig = compare_walks(*walks, frame_rate=ref.frame_rate)
    assert {"procedural walk", "motion capture"} <= {t.name for t in fig.data}
    assert fig.layout.uirevision == "compare-walks"
    named = compare_walks(*walks, frame_rate=ref.frame_rate, names=("a", "b"), title="x")
    assert {"a", "b"} <= {t.name for t in named.data} and named.layout.title.text == "x"


def test_the_table2_settings_record_reads_back_as_the_same_settings():
    settings = Table2Settings(runs=3, iterations=120, schedules=("power",), tol=0.01, seed=5)
    assert Table2Settings.from_record({**settings.record(), "clips": ["a"]}) == settings
