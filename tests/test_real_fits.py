"""Fits of the real CMU test clips with the default settings, against data/best_known.json.

Each clip is fitted with the default settings (hill climbing + SA, power schedule, T0 = 400,
C = 2000, 1000 iterations, from the default attributes) by three seeds run as batched chains; the
median run is compared with the best objective of the long multi-start search stored in
``data/best_known.json`` (``scripts/best_known.py``).

Where the current walk model cannot meet a criterion at all (the long search's best misses it
too: a floor of the model, see docs/FITTING.md), the case is marked ``xfail(strict=True)`` with the
numbers, so it turns into a failure as soon as the model gets good enough to meet it.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from walkfit.fitting import WalkObjective, anneal_chains

BEST_KNOWN = Path(__file__).resolve().parents[1] / "data" / "best_known.json"
SEEDS = (0, 1, 2)


def _floor(reason):
    return pytest.mark.xfail(strict=True, reason=reason)


@pytest.fixture(scope="module")
def best_known():
    return json.loads(BEST_KNOWN.read_text())


_cache: dict = {}


@pytest.fixture()
def fitted(cmu_dir, best_known):
    """(objective, runs, best-known entry) for a clip, computed once per clip."""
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
    assert set(best_known["clips"]) == {"07_01", "07_05", "07_12", "08_07"}
    for key in ("command", "date", "settings"):
        assert best_known[key]
    s = best_known["settings"]
    assert s["starts"] >= 20 and s["iterations"] >= 10_000


@pytest.mark.slow
@pytest.mark.data
@pytest.mark.parametrize("clip", ["07_01", "07_05", "07_12", "08_07"])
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


@pytest.mark.slow
@pytest.mark.data
@pytest.mark.parametrize("clip", [
    pytest.param("07_01", marks=_floor("model floor: best known 0.73 > half of 1.17 (default)")),
    pytest.param("07_05", marks=_floor("model floor: best known 1.12 > half of 1.76 (default)")),
    pytest.param("07_12", marks=_floor("model floor: best known 0.82 > half of 1.52 (default)")),
    "08_07",
])
def test_default_fit_halves_the_default_objective(fitted, clip):
    f, runs, entry = fitted(clip)
    med = _median_run(runs)
    assert med.fun <= 0.5 * med.fun0, (med.fun, med.fun0)


@pytest.mark.slow
@pytest.mark.data
@pytest.mark.parametrize("clip", [
    "07_01",
    "07_05",
    pytest.param("07_12", marks=_floor("model floor: best known ankle RMS 8.07 cm > 8 cm")),
    pytest.param("08_07", marks=_floor("model floor: best known ankle RMS 9.18 cm > 8 cm")),
])
def test_default_fit_ankle_rms_within_8_cm(fitted, clip):
    f, runs, entry = fitted(clip)
    assert f.rms_cm(_median_run(runs).x)["ankles"] <= 8.0
