"""The runs behind the paper's experiment figures (Fig. 8-12) and the T0 x C map.

Each runner (``*_runs``, :func:`t0_c_grid`) runs the fits a figure needs on one objective and
returns them (a dict label -> :class:`walkfit.fitting.FitResult`, or a DataFrame); the figures
that draw them are in :mod:`walkfit.plotting` (``fig8_iterations`` ... ``table2_boxes``), so the
app and the notebooks can draw results they already have. Seeds come from one ``seed`` through
:func:`walkfit.experiments.derive_seed`, keyed by the setting.

| paper | runs | figure (walkfit.plotting) |
|---|---|---|
| Fig. 8, effect of the iteration count | :func:`iteration_count_runs` | ``fig8_iterations`` |
| Fig. 9, effect of C | :func:`c_runs` | ``fig9_c`` |
| Fig. 10, with and without local search | :func:`local_search_runs` | ``fig10_local_search`` |
| Fig. 11, a failing T0/C pair | :func:`t0_c_grid`, :func:`failing_pair` | ``fig11_failure`` |
| Fig. 12, the fitted walk and the mocap one | :func:`fitted_walk_measures` | ``fig12_fitted_walk`` |
| T0 x C heat map | :func:`t0_c_grid` | ``heatmap_t0_c`` |
| Table 2 spread | :func:`walkfit.experiments.run_table2` | ``table2_boxes`` |
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from walkfit._validation import (
    check_bool,
    check_integer,
    check_option,
    check_positive,
    set_fields,
    with_options,
)
from walkfit.errors import InputError, InputTypeError
from walkfit.experiments._table2 import annealing_options, derive_seed
from walkfit.fitting import anneal, anneal_chains
from walkfit.fitting._annealing import DEFAULT_ITERATIONS, DEFAULT_SCHEDULE
from walkfit.fitting._convergence import DEFAULT_WINDOW
from walkfit.fitting._neighbours import DEFAULT_NEIGHBOUR, check_neighbour
from walkfit.fitting._schedules import SCHEDULES
from walkfit.walk._generator import generate_cycle
from walkfit.walk._measures import measure_key_frames

__all__ = ["FigureRunSettings", "iteration_count_runs", "c_runs", "local_search_runs", "t0_c_grid",
           "failing_pair", "fitted_walk_measures"]

# --------------------------------------------------------------------------------------------
# Settings


@dataclass(frozen=True)
class FigureRunSettings:
    """The annealing of the figures' runs, validated when made; each runner varies one field.

    Every runner takes ``settings=FigureRunSettings(...)`` and/or these fields as keyword options
    (``c_runs(f, x0, cs, t0=1.0)``), except the one it varies (:func:`iteration_count_runs`
    varies ``iterations``, :func:`c_runs` ``c``, :func:`local_search_runs` ``local_search``,
    :func:`t0_c_grid` ``t0`` and ``c``).

    Parameters
    ----------
    iterations : int, default 1000
        Iterations of each run (local search included).
    schedule : str, default 'power'
    t0, c : float or None
        Start temperature and C (None: :func:`walkfit.fitting.anneal`'s defaults).
    local_search : bool, default False
    neighbour : {'mixed', 'one-attribute'}, optional
        Simulated annealing's neighbour (default: ``anneal``'s, ``'mixed'``).
    runs : int, default 3
        :func:`t0_c_grid`'s batched chains per pair.
    window : int, default 200
        :func:`t0_c_grid`'s convergence window for ``iterations_to_converge`` /
        ``converged_value``.

    Examples
    --------
    >>> FigureRunSettings(t0=40).annealing_options()
    {'t0': 40.0, 'neighbour': 'mixed'}
    """

    iterations: int = DEFAULT_ITERATIONS
    schedule: str = DEFAULT_SCHEDULE
    t0: float | None = None
    c: float | None = None
    local_search: bool = False
    neighbour: str | None = None
    runs: int = 3
    window: int = DEFAULT_WINDOW

    def __post_init__(self):
        set_fields(
            self, iterations=check_integer(self.iterations, "iterations", min_val=1),
            schedule=check_option(self.schedule, "schedule", SCHEDULES),
            t0=None if self.t0 is None else check_positive(self.t0, "t0"),
            c=None if self.c is None else check_positive(self.c, "c"),
            local_search=check_bool(self.local_search, "local_search"),
            neighbour=DEFAULT_NEIGHBOUR if self.neighbour is None else check_neighbour(self.neighbour),
            runs=check_integer(self.runs, "runs", min_val=1),
            window=check_integer(self.window, "window", min_val=1))

    def annealing_options(self, **varied) -> dict:
        """:func:`walkfit.fitting.anneal`'s options of a run: ``t0`` and ``c`` where set, the
        schedule, neighbour and local search, and ``varied`` (the runner's own value)."""
        options = {**annealing_options(self.t0, self.c, self.neighbour), **varied}
        return {key: float(value) if key in ("t0", "c") else value
                for key, value in options.items()}


def _settings_of(runner: str, varied: tuple, settings, options) -> FigureRunSettings:
    """A runner's settings; ``varied`` are the fields it sets itself, which it does not take."""
    given = [name for name in varied if name in options]
    if given:
        raise InputTypeError(f"{runner} varies {' and '.join(varied)} itself; it takes no "
                             f"{', '.join(f'{name}=' for name in given)}")
    return with_options(settings, FigureRunSettings, options)


def _anneal_run(objective, x0, settings: FigureRunSettings, seed, **varied):
    """One annealing run of a figure: ``settings`` with the runner's ``varied`` values."""

    fields = {"schedule": settings.schedule, "iterations": settings.iterations,
              "local_search": settings.local_search}
    return anneal(objective, x0, seed=seed, **{**fields, **settings.annealing_options(**varied)})


# --------------------------------------------------------------------------------------------
# Runs


def iteration_count_runs(objective, x0, counts=(200, 500, 700, 1000), *, seed=0,
                         settings: FigureRunSettings | None = None, **options) -> dict:
    """Fig. 8's runs: one annealing run per iteration count.

    Parameters
    ----------
    objective : callable
        ``(B, 14) -> (B,)`` objective (e.g. :class:`walkfit.fitting.WalkObjective`).
    x0 : array_like, shape (14,)
        Start vector.
    counts : sequence of int
        Iteration counts, each >= 2.
    seed : int, default 0
        Master seed; a count's run seed is ``derive_seed(seed, 'fig8', count)``.
    settings : FigureRunSettings, optional
        The schedule, ``t0``, ``c``, local search and neighbour (default
        ``FigureRunSettings()``; its ``iterations`` are ``counts``'s).
    **options
        Fields of :class:`FigureRunSettings` but ``iterations``, replacing those of ``settings``.

    Returns
    -------
    dict of str to FitResult
        ``'{n} iterations'`` -> result.
    """
    settings = _settings_of("iteration_count_runs", ("iterations",), settings, options)
    out = {}
    for n in counts:
        n = check_integer(n, "counts", min_val=2)
        out[f"{n} iterations"] = _anneal_run(objective, x0, settings, derive_seed(seed, "fig8", n),
                                             iterations=n)
    return out


def c_runs(objective, x0, cs, *, seed=0, settings: FigureRunSettings | None = None,
           **options) -> dict:
    """Fig. 9's runs: one annealing run per value of C.

    Parameters
    ----------
    objective, x0
        As :func:`iteration_count_runs`.
    cs : sequence of float
        Values of C, each > 0.
    seed : int, default 0
        Master seed.
    settings : FigureRunSettings, optional
        The budget, schedule, ``t0``, local search and neighbour (its ``c`` is each of ``cs``).
    **options
        Fields of :class:`FigureRunSettings` but ``c``, replacing those of ``settings``.

    Returns
    -------
    dict of str to FitResult
        ``'C = {c:g}'`` -> result; run seed ``derive_seed(seed, 'fig9', str(c))``.
    """
    settings = _settings_of("c_runs", ("c",), settings, options)
    out = {}
    for c in cs:
        c = check_positive(c, "cs")
        out[f"C = {c:g}"] = _anneal_run(objective, x0, settings,
                                        derive_seed(seed, "fig9", f"{c:g}"), c=c)
    return out


def local_search_runs(objective, x0, *, seed=0, settings: FigureRunSettings | None = None,
                      **options) -> dict:
    """Fig. 10's runs: the same seed with and without local search.

    Parameters
    ----------
    objective, x0
        As :func:`iteration_count_runs`.
    seed : int, default 0
        Master seed; both runs use ``derive_seed(seed, 'fig10')``.
    settings : FigureRunSettings, optional
        The budget of both runs (local search included, as in the paper's Fig. 10), schedule,
        ``t0``, ``c`` and neighbour.
    **options
        Fields of :class:`FigureRunSettings` but ``local_search``, replacing those of ``settings``.

    Returns
    -------
    dict of str to FitResult
        ``'with local search'``, ``'without local search'``.
    """
    settings = _settings_of("local_search_runs", ("local_search",), settings, options)
    run_seed = derive_seed(seed, "fig10")
    return {label: _anneal_run(objective, x0, settings, run_seed, local_search=with_local_search)
            for label, with_local_search in (("with local search", True),
                                             ("without local search", False))}


def t0_c_grid(objective, x0, t0s, cs, *, seed=0, progress=None,
              settings: FigureRunSettings | None = None, **options) -> pd.DataFrame:
    """Runs over a T0 x C grid, ``runs`` batched chains per pair; one row per run.

    Parameters
    ----------
    objective, x0
        As :func:`iteration_count_runs`.
    t0s, cs : sequence of float
        Start temperatures and C values, each > 0.
    seed : int, default 0
        Master seed; run seeds ``derive_seed(seed, 't0c', str(t0), str(c), k)``.
    progress : callable or None
        ``progress(done, total)`` after each pair.
    settings : FigureRunSettings, optional
        The runs per pair, the budget, schedule, local search, neighbour and convergence window.
    **options
        Fields of :class:`FigureRunSettings` but ``t0`` and ``c``, replacing those of
        ``settings``.

    Returns
    -------
    pandas.DataFrame
        Columns ``t0, c, run, seed, start_value, final_value, best_value, max_value,
        iterations_to_converge, converged_value``.
    """
    from walkfit.experiments._table2 import convergence_point

    settings = _settings_of("t0_c_grid", ("t0", "c"), settings, options)
    for name, values in (("t0s", t0s), ("cs", cs)):
        if len(values) == 0:
            raise InputError(f"{name} must be a non-empty sequence of positive numbers, got none")
        for value in values:
            check_positive(value, name)
    rows = []
    total, done = len(t0s) * len(cs), 0
    for t0 in t0s:
        for c in cs:
            seeds = [derive_seed(seed, "t0c", f"{t0:g}", f"{c:g}", k) for k in range(settings.runs)]
            results = anneal_chains(objective, x0, seeds=seeds, schedule=settings.schedule,
                                    iterations=settings.iterations,
                                    local_search=settings.local_search,
                                    **settings.annealing_options(t0=t0, c=c))
            for k, (run_seed, r) in enumerate(zip(seeds, results)):
                cur = r.trace["current"].to_numpy(dtype=float)
                to_converge, val = convergence_point(cur, settings.window)
                rows.append({"t0": float(t0), "c": float(c), "run": k, "seed": run_seed,
                             "start_value": float(r.fun0), "final_value": float(cur[-1]),
                             "best_value": float(r.fun), "max_value": float(cur.max()),
                             "iterations_to_converge": to_converge, "converged_value": val})
            done += 1
            if progress is not None:
                progress(done, total)
    return pd.DataFrame(rows)


def failing_pair(grid: pd.DataFrame) -> tuple[float, float]:
    """The T0/C pair whose runs end worst relative to where they started (Fig. 11's example).

    The score is the mean over runs of ``final_value / start_value``: above 1 means the search
    climbed and did not come back down.

    Examples
    --------
    >>> g = pd.DataFrame({'t0': [1., 1., 9.], 'c': [2., 3., 2.], 'start_value': [1., 1., 1.],
    ...                   'final_value': [0.5, 3.0, 0.9]})
    >>> failing_pair(g)
    (1.0, 3.0)
    """
    score = (grid["final_value"] / grid["start_value"]).groupby([grid["t0"], grid["c"]]).mean()
    t0, c = score.idxmax()
    return float(t0), float(c)


# --------------------------------------------------------------------------------------------
# Fig. 12: the fitted walk beside the mocap one


def _cycle_of(reference, x):
    """The procedural gait cycle of ``x`` on the reference's skeleton and phase frames."""

    return generate_cycle(np.asarray(x, dtype=float), reference.phase_frames, reference.skeleton,
                          frame_rate=reference.frame_rate)


def fitted_walk_measures(objective, vectors) -> pd.DataFrame:
    """Fig. 12 in numbers: how close the walks of some vectors come to the mocap walk.

    Parameters
    ----------
    objective : walkfit.fitting.WalkObjective
        The fit's objective; its ``reference`` is the mocap walk.
    vectors : mapping of str to array_like, shape (14,)
        Label -> attribute vector (e.g. ``{'default': x0, 'fitted': result.x}``).

    Returns
    -------
    pandas.DataFrame
        One row per quantity: the objective (m²), the RMS position error per joint group and
        over all joints (cm, :meth:`walkfit.fitting.WalkObjective.rms_cm`), then the step length
        (m), the forward angle (rear leg at K2), the backward angle (front leg at K3) and the arm
        swing (degrees) measured on each walk (:func:`walkfit.walk.measure_key_frames`).
        Columns ``quantity, unit, mocap`` (NaN for the objective and the errors) and one per
        label.

    Examples
    --------
    >>> from walkfit.fitting import WalkObjective
    >>> from walkfit.mocap._synthetic import synthetic_reference
    >>> f = WalkObjective(synthetic_reference(seed=1))
    >>> t = fitted_walk_measures(f, {'hidden': f.reference.hidden_vector})
    >>> bool(t.loc[t['quantity'] == 'RMS error: all', 'hidden'].item() < 1e-6)
    True
    """

    reference = objective.reference
    vectors = {label: np.asarray(x, dtype=float) for label, x in vectors.items()}
    rms = {label: objective.rms_cm(x) for label, x in vectors.items()}
    rows = [{"quantity": "objective", "unit": "m²", "mocap": float("nan"),
             **{label: float(objective(x[None, :])[0]) for label, x in vectors.items()}}]
    rows += [{"quantity": f"RMS error: {group}", "unit": "cm", "mocap": float("nan"),
              **{label: float(rms[label][group]) for label in vectors}}
             for group in next(iter(rms.values())).index]
    walks = {"mocap": measure_key_frames(reference.positions, reference.key_frames)}
    for label, x in vectors.items():
        cycle = _cycle_of(reference, x)
        walks[label] = measure_key_frames(cycle.positions, cycle.key_frames)
    for quantity, unit in (("step_length", "m"), ("forward_angle", "deg"),
                           ("backward_angle", "deg"), ("arm_swing", "deg")):
        rows.append({"quantity": quantity.replace("_", " "), "unit": unit,
                     **{label: float(getattr(m, quantity)) for label, m in walks.items()}})
    return pd.DataFrame(rows, columns=["quantity", "unit", "mocap", *vectors])
