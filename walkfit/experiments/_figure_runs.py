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

import numpy as np
import pandas as pd

from walkfit._validation import check_integer, check_positive
from walkfit.errors import InputError
from walkfit.experiments._table2 import annealing_options, derive_seed
from walkfit.fitting._annealing import DEFAULT_ITERATIONS, DEFAULT_SCHEDULE
from walkfit.fitting._convergence import DEFAULT_WINDOW

__all__ = ["iteration_count_runs", "c_runs", "local_search_runs", "t0_c_grid", "failing_pair",
           "fitted_walk_measures"]

# --------------------------------------------------------------------------------------------
# Runs


def iteration_count_runs(objective, x0, counts=(200, 500, 700, 1000), *, schedule=DEFAULT_SCHEDULE,
                         t0=None, c=None, local_search=False, seed=0) -> dict:
    """Fig. 8's runs: one annealing run per iteration count.

    Parameters
    ----------
    objective : callable
        ``(B, 14) -> (B,)`` objective (e.g. :class:`walkfit.fitting.WalkObjective`).
    x0 : array_like, shape (14,)
        Start vector.
    counts : sequence of int
        Iteration counts, each >= 2.
    schedule : str, default 'power'
    t0, c : float or None
        Start temperature and C (None: :func:`walkfit.fitting.anneal`'s defaults).
    local_search : bool, default False
    seed : int, default 0
        Master seed; a count's run seed is ``derive_seed(seed, 'fig8', count)``.

    Returns
    -------
    dict of str to FitResult
        ``'{n} iterations'`` -> result.
    """
    from walkfit.fitting import anneal

    out = {}
    for n in counts:
        n = check_integer(n, "counts", min_val=2)
        out[f"{n} iterations"] = anneal(objective, x0, schedule=schedule, iterations=n,
                                        local_search=local_search,
                                        seed=derive_seed(seed, "fig8", n), **annealing_options(t0, c))
    return out


def c_runs(objective, x0, cs, *, iterations=DEFAULT_ITERATIONS, schedule=DEFAULT_SCHEDULE, t0=None,
           local_search=False, neighbour=None, seed=0) -> dict:
    """Fig. 9's runs: one annealing run per value of C.

    Parameters
    ----------
    objective, x0, schedule, t0, local_search
        As :func:`iteration_count_runs`.
    cs : sequence of float
        Values of C, each > 0.
    iterations : int, default 1000
    neighbour : {'mixed', 'one-attribute'}, optional
        Simulated annealing's neighbour (default: ``anneal``'s, ``'mixed'``).
    seed : int, default 0
        Master seed.

    Returns
    -------
    dict of str to FitResult
        ``'C = {c:g}'`` -> result; run seed ``derive_seed(seed, 'fig9', str(c))``.
    """
    from walkfit.fitting import anneal

    out = {}
    for c in cs:
        c = check_positive(c, "cs")
        out[f"C = {c:g}"] = anneal(objective, x0, schedule=schedule, iterations=iterations,
                                   local_search=local_search, seed=derive_seed(seed, "fig9", f"{c:g}"),
                                   **annealing_options(t0, c, neighbour))
    return out


def local_search_runs(objective, x0, *, iterations=DEFAULT_ITERATIONS, schedule=DEFAULT_SCHEDULE,
                      t0=None, c=None, neighbour=None, seed=0) -> dict:
    """Fig. 10's runs: the same seed with and without local search.

    Parameters
    ----------
    objective, x0, schedule, t0, c
        As :func:`iteration_count_runs`.
    iterations : int, default 1000
        The budget of both runs (local search included, as in the paper's Fig. 10).
    neighbour : {'mixed', 'one-attribute'}, optional
        As :func:`c_runs`.
    seed : int, default 0
        Master seed; both runs use ``derive_seed(seed, 'fig10')``.

    Returns
    -------
    dict of str to FitResult
        ``'with local search'``, ``'without local search'``.
    """
    from walkfit.fitting import anneal

    run_seed = derive_seed(seed, "fig10")
    return {
        label: anneal(objective, x0, schedule=schedule, iterations=iterations,
                      local_search=with_local_search, seed=run_seed,
                      **annealing_options(t0, c, neighbour))
        for label, with_local_search in (("with local search", True),
                                         ("without local search", False))
    }


def t0_c_grid(objective, x0, t0s, cs, *, runs=3, iterations=DEFAULT_ITERATIONS,
              schedule=DEFAULT_SCHEDULE, local_search=False, window=DEFAULT_WINDOW, neighbour=None,
              seed=0, progress=None) -> pd.DataFrame:
    """Runs over a T0 x C grid, ``runs`` batched chains per pair; one row per run.

    Parameters
    ----------
    objective, x0
        As :func:`iteration_count_runs`.
    t0s, cs : sequence of float
        Start temperatures and C values, each > 0.
    runs : int, default 3
    iterations : int, default 1000
    schedule : str, default 'power'
    local_search : bool, default False
    window : int, default 200
        Convergence window for ``iterations_to_converge`` / ``converged_value``.
    neighbour : {'mixed', 'one-attribute'}, optional
        As :func:`c_runs`.
    seed : int, default 0
        Master seed; run seeds ``derive_seed(seed, 't0c', str(t0), str(c), k)``.
    progress : callable or None
        ``progress(done, total)`` after each pair.

    Returns
    -------
    pandas.DataFrame
        Columns ``t0, c, run, seed, start_value, final_value, best_value, max_value,
        iterations_to_converge, converged_value``.
    """
    from walkfit.experiments._table2 import convergence_point
    from walkfit.fitting import anneal_chains

    runs = check_integer(runs, "runs", min_val=1)
    for name, values in (("t0s", t0s), ("cs", cs)):
        if len(values) == 0:
            raise InputError(f"{name} must be a non-empty sequence of positive numbers, got none")
        for value in values:
            check_positive(value, name)
    rows = []
    total, done = len(t0s) * len(cs), 0
    for t0 in t0s:
        for c in cs:
            seeds = [derive_seed(seed, "t0c", f"{t0:g}", f"{c:g}", k) for k in range(runs)]
            results = anneal_chains(objective, x0, seeds=seeds, schedule=schedule,
                                    iterations=iterations, local_search=local_search,
                                    **annealing_options(t0, c, neighbour))
            for k, (run_seed, r) in enumerate(zip(seeds, results)):
                cur = r.trace["current"].to_numpy(dtype=float)
                to_converge, val = convergence_point(cur, window)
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
    from walkfit.walk._generator import generate_cycle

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
    from walkfit.walk._measures import measure_key_frames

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
