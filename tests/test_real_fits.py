"""Fits of the real CMU test clips with the default settings, against data/best_known.json.

Each clip is fitted with the default settings (hill climbing + SA, power schedule, T0 = 400,
C = 2000, 1000 iterations, the 'mixed' SA neighbour, from the default attributes) by fifteen seeds
run as batched chains; the median run is compared with the best objective of the long multi-start
search stored in ``data/best_known.json`` (``scripts/best_known.py``). Fifteen, not five: with
walkfit's earlier one-attribute neighbour, seeds 0-4 happened to give 07_01 a median 4.3 % above
the best known while fifteen seeds gave 9.1 % (``python scripts/real_fits.py --neighbour
one-attribute``); a handful of seeds can hide a spread like that.

Where the current walk model cannot meet a criterion (the long search's best, read from
``data/best_known.json``, misses it too, or for "half the default" comes within the 5 % that the
default fit may lie above it: a floor of the model, see docs/FITTING.md), the case is
marked ``xfail(strict=True)`` with the numbers, so a default fit that meets it anyway (the stored
search is then stale or the model improved) turns into a failure.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from conftest import converted_files
from walkfit.fitting import WalkObjective, anneal_chains
from walkfit.mocap import _samples as samples

BEST_KNOWN = Path(__file__).resolve().parents[1] / "data" / "best_known.json"
SEEDS = tuple(range(15))
CLIPS = ("07_01", "07_05", "07_12", "08_07")
_STORED = json.loads(BEST_KNOWN.read_text()) if BEST_KNOWN.is_file() else None


def _floor(reason):
    return pytest.mark.xfail(strict=True, reason=reason)


@pytest.fixture(scope="module")
def best_known():
    return json.loads(BEST_KNOWN.read_text())


@pytest.fixture(scope="module")
def fitted(cmu_dir, best_known):
    """(objective, runs, best-known entry) for a clip, computed once per clip and module."""
    _cache = {}

    def get(clip):
        if clip not in _cache:
            from walkfit.mocap import load_reference

            entry = best_known["clips"][clip]
            f = WalkObjective(load_reference(cmu_dir / entry["file"]))
            x0 = f.default_vector()
            runs = anneal_chains(f, x0, seeds=SEEDS, iterations=1000)
            _cache[clip] = (f, runs, entry)
        return _cache[clip]
    return get


def _median_run(runs):
    order = np.argsort([r.fun for r in runs])
    return runs[order[len(runs) // 2]]


def test_best_known_file_is_complete(best_known):
    assert set(CLIPS) <= set(best_known["clips"])
    assert not any(clip.startswith("131_") for clip in best_known["clips"])
    for key in ("command", "date", "settings", "git_commit"):
        assert best_known[key]
    s = best_known["settings"]
    assert s["starts"] >= 10 and s["evaluations_per_start"] >= 30_000
    for clip, entry in best_known["clips"].items():
        assert entry["best_objective"] == min(entry["start_objectives"])
        # Better than the default start on every clip; how much better depends on the clip (02_01's
        # default is already close), so halving is asked of the Table 2 clips' fits below.
        assert entry["best_objective"] < entry["default_objective"], clip


@pytest.mark.data
def test_best_known_covers_every_walking_clip(cmu_dir, best_known):
    from walkfit.experiments import walking_clips

    # every walking trial of a folder of real clips; offline, the shipped ones
    shipped = {f.name[:-4] for f in samples.SHIPPED_CLIPS}
    assert set(walking_clips(cmu_dir)) == (shipped if converted_files() else set(best_known["clips"]))


@pytest.mark.data
@pytest.mark.parametrize("clip", CLIPS)
def test_best_known_vector_is_reachable_and_has_the_stored_objective(cmu_dir, best_known, clip):
    from walkfit.mocap import load_reference
    from walkfit.walk import VECTOR_NAMES

    entry = best_known["clips"][clip]
    f = WalkObjective(load_reference(cmu_dir / entry["file"]))
    x = np.array([entry["best_vector"][name] for name in VECTOR_NAMES])
    assert f.reach_excess(x) == 0.0
    assert f(x) == pytest.approx(entry["best_objective"], rel=1e-12)


@pytest.mark.slow
@pytest.mark.data
@pytest.mark.parametrize("clip", CLIPS)
def test_default_fit_within_five_percent_of_best_known(fitted, clip):
    f, runs, entry = fitted(clip)
    # the stored search was made with the present model and clip pipeline
    assert f(f.default_vector()) == pytest.approx(entry["default_objective"], rel=1e-6), \
        "data/best_known.json is stale: re-run scripts/best_known.py"
    best = entry["best_objective"]
    assert min(r.fun for r in runs) >= best * (1 - 0.02), "a short fit beat the long search"
    med = _median_run(runs)
    assert med.nit == 1000 and med.n_local > 0
    assert med.fun <= 1.05 * best, (med.fun, best)


def _params(criterion):
    """The clips, marked xfail(strict) where the long search itself misses ``criterion``."""
    out = []
    for clip in CLIPS:
        entry = _STORED["clips"].get(clip) if _STORED else None
        reason = None
        if entry is not None and criterion == "half":
            # The default fit may end up to 5 % above the best known (the issue's own bound), so
            # the model cannot promise half the default when 1.05 x best is above it.
            if 1.05 * entry["best_objective"] > 0.5 * entry["default_objective"]:
                reason = (f"model floor: 1.05 x best known {entry['best_objective']:.3f} > half "
                          f"the default {entry['default_objective']:.3f}")
        if entry is not None and criterion == "ankle":
            if entry["best_rms_cm"]["ankles"] > 8.0:
                reason = (f"model floor: best known ankle RMS {entry['best_rms_cm']['ankles']:.2f}"
                          " cm > 8 cm")
        out.append(pytest.param(clip, marks=_floor(reason)) if reason else clip)
    return out


@pytest.mark.slow
@pytest.mark.data
@pytest.mark.parametrize("clip", _params("half"))
def test_default_fit_halves_the_default_objective(fitted, clip):
    f, runs, entry = fitted(clip)
    med = _median_run(runs)
    assert med.fun <= 0.5 * med.fun0, (med.fun, med.fun0)


@pytest.mark.slow
@pytest.mark.data
@pytest.mark.parametrize("clip", _params("ankle"))
def test_default_fit_ankle_rms_within_8_cm(fitted, clip):
    f, runs, entry = fitted(clip)
    assert f.rms_cm(_median_run(runs).x)["ankles"] <= 8.0
