"""Table 2 of the paper: walking styles x local search x cooling schedule x N runs.

For every *cell* (a clip, local search yes/no, a schedule) :func:`run_table2` runs ``runs``
independent annealing fits of ``iterations`` iterations each as batched chains
(:func:`walkfit.fitting.anneal_chains`), finds each run's convergence point on its objective curve
(:func:`walkfit.fitting._convergence`: the first iteration from which the next ``window`` values
stay within the tolerance of it; by default the window may run past the end of the run, as the
paper's numbers imply, see :func:`convergence_point`) and reports, per cell, the mean and
standard deviation (ddof=1) of the iterations to converge and of the converged value.

Seeds: one master ``seed`` is turned into one seed per run by :func:`derive_seed`, a
:class:`numpy.random.SeedSequence` whose ``spawn_key`` is made from the cell (clip name,
local-search flag, schedule) and the run index, never from the order in which the work is done.
So a cell's runs are the same whichever other cells are in the grid, however the grid is split
across processes or a Dask cluster, and any run can be repeated from the ``seed`` recorded in
:attr:`Table2Result.runs` (see :meth:`Table2Result.rerun_cell`).

Clips are given as clip names of :mod:`walkfit.mocap._clips` (CMU trial ids such as ``'07_01'``, found
as ``07_01.bvh`` or ``07_01.amc`` in the clip folder, paths to files, folders standing for every
clip inside, ``'synthetic'`` / ``'synthetic:K'`` for a synthetic target made with seed ``K``) or as
ready :class:`~walkfit.mocap.ReferenceWalk` objects.
"""
from __future__ import annotations

import time
import zlib
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from walkfit._validation import (
    check_bool,
    check_callable,
    check_integer,
    check_option,
    check_positive,
    set_fields,
    with_options,
)
from walkfit.errors import InputError
from walkfit.experiments._distributed import run_tasks, validate_jobs
from walkfit.fitting import WalkObjective, calibrate_c, convergence
from walkfit.fitting._annealing import DEFAULT_C, DEFAULT_ITERATIONS, DEFAULT_T0, anneal_chains, local_search
from walkfit.fitting._calibration import DEFAULT_TARGET_ACCEPTANCE, check_target_acceptance
from walkfit.fitting._convergence import DEFAULT_WINDOW
from walkfit.fitting._neighbours import DEFAULT_NEIGHBOUR, check_neighbour
from walkfit.fitting._schedules import SCHEDULES
from walkfit.mocap._clips import resolve_clips
from walkfit.mocap._cmu import STYLE_OF_TRIAL
from walkfit.walk._attributes import bounds, default_attributes
from walkfit.walk._skeleton import limb_lengths

__all__ = [
    "PAPER_TABLE2_SCHEDULES",
    "STYLE_OF_TRIAL",
    "DEFAULT_RUNS",
    "derive_seed",
    "cell_seeds",
    "resolve_references",
    "make_objective",
    "start_vector",
    "attribute_box",
    "calibrated_c",
    "convergence_point",
    "shared_local_search_chains",
    "run_table2",
    "Table2Settings",
    "summarise_runs",
    "markdown_table",
    "Table2Result",
    "paper_table2",
    "beside_paper",
]

#: The cooling schedules of the paper's Table 2, in its order (the default grid). Any schedule of
#: :data:`walkfit.fitting.SCHEDULES` (walkfit's ``tanh`` too) may be run.
PAPER_TABLE2_SCHEDULES: tuple[str, ...] = ("cos", "power", "linear")
#: Runs per cell (the paper's 10).
DEFAULT_RUNS: int = 10
#: The paper's Table 2: style (1-4) -> (local search, schedule) -> (iterations mean, std, value
#: mean, std); its objective's units are not stated.
_PAPER_ROWS = """
1 yes cos 922.2 42.4 9.90 0.12
1 yes power 549.6 149.1 9.82 0.07
1 yes linear 957.1 23.4 9.95 0.09
1 no cos 863.0 56.7 9.84 0.06
1 no power 469.4 103.0 9.88 0.10
1 no linear 940.6 37.0 9.90 0.08
2 yes cos 909.7 56.4 15.13 0.07
2 yes power 496.3 136.9 15.10 0.03
2 yes linear 948.7 29.3 15.13 0.06
2 no cos 891.8 65.5 15.29 0.12
2 no power 500.0 134.2 15.23 0.04
2 no linear 943.8 33.8 15.31 0.11
3 yes cos 884.7 37.4 16.42 0.03
3 yes power 598.3 128.8 16.38 0.02
3 yes linear 955.6 23.2 16.49 0.09
3 no cos 875.9 48.8 16.73 0.10
3 no power 450.3 116.1 16.76 0.08
3 no linear 946.9 33.7 16.69 0.06
4 yes cos 914.2 34.4 18.32 0.05
4 yes power 590.5 65.7 18.29 0.03
4 yes linear 947.9 21.9 18.33 0.07
4 no cos 912.3 47.1 18.64 0.17
4 no power 840.3 117.2 18.62 0.09
4 no linear 955.4 37.0 18.59 0.13
"""


def paper_table2() -> pd.DataFrame:
    """The paper's Table 2 (Liang & Li, section 6), with walkfit's clip for each style.

    Returns
    -------
    pandas.DataFrame
        24 rows; columns ``style_no, clip, style, local_search, schedule, iters_mean, iters_std,
        value_mean, value_std``. The paper's four clips are unnamed; ``clip`` is walkfit's stand-in
        (:data:`STYLE_OF_TRIAL`, in order).

    Examples
    --------
    >>> t = paper_table2()
    >>> cell = (t['clip'] == '08_07') & t['local_search'] & (t['schedule'] == 'power')
    >>> len(t), t.loc[cell, 'iters_mean'].item()
    (24, 590.5)
    """
    clips = list(STYLE_OF_TRIAL)
    rows = []
    for line in _PAPER_ROWS.strip().splitlines():
        style_no, with_local_search, schedule, *figures = line.split()
        iters_mean, iters_std, value_mean, value_std = (float(v) for v in figures)
        clip = clips[int(style_no) - 1]
        rows.append({"style_no": int(style_no), "clip": clip, "style": STYLE_OF_TRIAL[clip],
                     "local_search": with_local_search == "yes", "schedule": schedule,
                     "iters_mean": iters_mean, "iters_std": iters_std, "value_mean": value_mean,
                     "value_std": value_std})
    return pd.DataFrame(rows)


def beside_paper(table: pd.DataFrame) -> pd.DataFrame:
    """Our per-cell table beside the paper's, for the cells both have (matched by clip, LS, schedule).

    Returns
    -------
    pandas.DataFrame
        Columns ``clip, style, local_search, schedule, paper_iters, paper_iters_std, our_iters,
        our_iters_std, paper_value, paper_value_std, our_value, our_value_std``.
    """
    paper = paper_table2().rename(columns={
        "iters_mean": "paper_iters", "iters_std": "paper_iters_std",
        "value_mean": "paper_value", "value_std": "paper_value_std"})
    ours = table.rename(columns={
        "iters_mean": "our_iters", "iters_std": "our_iters_std",
        "value_mean": "our_value", "value_std": "our_value_std"})
    keys = ["clip", "local_search", "schedule"]
    merged = ours[keys + ["our_iters", "our_iters_std", "our_value", "our_value_std"]].merge(
        paper[keys + ["style", "paper_iters", "paper_iters_std", "paper_value", "paper_value_std"]],
        on=keys, how="inner")
    return merged[["clip", "style", "local_search", "schedule", "paper_iters", "paper_iters_std",
                   "our_iters", "our_iters_std", "paper_value", "paper_value_std", "our_value",
                   "our_value_std"]]




def _key(part) -> int:
    """A stable 32-bit key for a spawn key: ints as they are, strings by CRC-32, bools as 0/1."""
    if isinstance(part, (bool, np.bool_)):
        return int(part)
    if isinstance(part, (int, np.integer)):
        return check_integer(part, "seed key part", min_val=0)
    return zlib.crc32(str(part).encode("utf-8"))


def derive_seed(master, *keys) -> int:
    """A 63-bit seed for one run, from the master seed and the run's identity.

    Parameters
    ----------
    master : int
        Master seed (>= 0).
    *keys : str, int or bool
        What identifies the run, e.g. ``('07_01', True, 'power', 3)``; strings enter by CRC-32.

    Returns
    -------
    int
        ``SeedSequence(master, spawn_key=keys).generate_state(1, uint64) >> 1``.

    Examples
    --------
    >>> derive_seed(0, '07_01', True, 'cos', 0) == derive_seed(0, '07_01', True, 'cos', 0)
    True
    >>> derive_seed(0, '07_01', True, 'cos', 0) != derive_seed(0, '07_01', True, 'cos', 1)
    True
    """
    master = check_integer(master, "seed", min_val=0)
    seq = np.random.SeedSequence(master, spawn_key=tuple(_key(k) for k in keys))
    return int(seq.generate_state(1, dtype=np.uint64)[0] >> np.uint64(1))


def cell_seeds(master, clip, local_search, schedule, runs) -> tuple[int, ...]:
    """The seeds of a Table 2 cell's runs (see :func:`derive_seed`).

    Examples
    --------
    >>> s = cell_seeds(0, '07_01', True, 'power', 3)
    >>> len(s), len(set(s)), s == cell_seeds(0, '07_01', True, 'power', 3)
    (3, 3, True)
    """
    return tuple(
        derive_seed(master, "table2", clip, bool(local_search), schedule, k) for k in range(runs)
    )


# --------------------------------------------------------------------------------------------
# Clips, objectives, start vectors


def resolve_references(clips=None, clip_dir=None) -> list:
    """Turn a clip list into reference walks: :func:`walkfit.mocap.resolve_clips`.

    Parameters
    ----------
    clips : sequence or None
        Clip names of :mod:`walkfit.mocap._clips` (``'synthetic'``, ``'synthetic:K'``, CMU trial ids,
        ``.bvh``/``.amc`` files, folders, which stand for every clip inside, or names in the clip
        folders) and ready :class:`~walkfit.mocap.ReferenceWalk` objects. Default: the four
        styles of :data:`STYLE_OF_TRIAL`.
    clip_dir : str or Path or None
        The folder names are looked up in (default :func:`walkfit.mocap.default_clip_folders`).

    Returns
    -------
    list of ReferenceWalk
        One per clip (a folder's clips sorted by name), in the given order.

    Raises
    ------
    walkfit.errors.InputError
        When a name names nothing or two clips have the same name.
    walkfit.errors.WalkfitError
        When a file cannot be read.
    """

    return resolve_clips(list(STYLE_OF_TRIAL) if clips is None else clips,
                         folders=None if clip_dir is None else [clip_dir])


def make_objective(reference, factory=None):
    """The objective of a clip: ``factory(reference)``, default :class:`walkfit.fitting.WalkObjective`."""
    if factory is None:

        factory = WalkObjective
    return factory(reference)


def start_vector(reference) -> np.ndarray:
    """The start of every fit on ``reference``: the default attributes for its skeleton, (14,)."""

    return np.asarray(default_attributes(reference.skeleton).to_vector(), dtype=float)


def attribute_box(reference) -> tuple[np.ndarray, np.ndarray]:
    """The attribute box (Table 1) for the reference's leg length: ``(lower (14,), upper (14,))``."""

    lower, upper = bounds(limb_lengths(reference.skeleton).leg_length)
    return np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)


def calibrated_c(reference, t0=None, target_acceptance=DEFAULT_TARGET_ACCEPTANCE,
                 objective_factory=None, neighbour=None) -> float:
    """C for a clip from :func:`walkfit.fitting.calibrate_c` at :func:`start_vector` (deterministic).

    ``t0`` None: :data:`walkfit.fitting.DEFAULT_T0`. ``neighbour`` is the SA neighbour
    definition whose moves are sampled (None: the default, ``'mixed'``); use the one the runs will
    use.
    """

    objective = make_objective(reference, objective_factory)
    return float(calibrate_c(objective, start_vector(reference),
                             t0=DEFAULT_T0 if t0 is None else float(t0),
                             target_acceptance=target_acceptance,
                             neighbour=DEFAULT_NEIGHBOUR if neighbour is None else neighbour))


# --------------------------------------------------------------------------------------------
# One task = some runs of one cell


def _check_positive_or_none(value, name):
    return None if value is None else check_positive(value, name)


@dataclass(frozen=True)
class Table2Settings:
    """The grid and the runs of :func:`run_table2`, validated when made.

    :func:`run_table2` takes ``settings=Table2Settings(...)`` and/or these fields as keyword
    options (``run_table2(clips, runs=3)``).

    Parameters
    ----------
    runs : int, default 10
        Runs per cell.
    iterations : int, default 1000
        Iterations of each run (local search included, as in the paper), >= 2.
    schedules : sequence of str, default ('cos', 'power', 'linear')
        Cooling schedules, from :data:`walkfit.fitting.SCHEDULES`; the default is the
        paper's Table 2 (:data:`PAPER_TABLE2_SCHEDULES`).
    local_search : sequence of bool, default (True, False)
        Hill climbing before annealing or not.
    t0 : float or None
        Start temperature; None leaves :func:`walkfit.fitting.anneal`'s default.
    c : float, 'auto' or None, default 'auto'
        Acceptance constant C; ``'auto'`` calibrates it per clip with
        :func:`walkfit.fitting.calibrate_c` at the start vector (deterministic) so that a median
        uphill move is accepted with ``target_acceptance`` at T0 (the paper tuned its C = 2000 by
        hand for its own objective's units, which walkfit's do not share); None: ``anneal``'s
        default (the paper's 2000).
    seed : int, default 0
        Master seed (see :func:`derive_seed`).
    window : int, default 200
        Convergence window (iterations), :data:`walkfit.fitting.DEFAULT_WINDOW`.
    tol, rtol : float or None
        Absolute or relative convergence tolerance (at most one); neither uses
        :func:`walkfit.fitting._convergence`'s default (relative 0.2 %).
    truncate_window : bool, default True
        The paper's reading of convergence, where the window may run past the last iteration
        (see :func:`convergence_point`); False requires a whole window inside the run, so no run
        of ``iterations`` can converge after ``iterations - window``.
    target_acceptance : float, default 0.5
        For ``c='auto'``.
    neighbour : {'mixed', 'one-attribute'}, optional
        Simulated annealing's random neighbour (:mod:`walkfit.fitting._neighbours`), used by every
        run and by the C calibration; None (default): :func:`walkfit.fitting.anneal`'s default,
        ``'mixed'``. The run seeds do not depend on it, so two tables that differ
        only in ``neighbour`` run the same seeds (a paired comparison).
    share_local_search : bool, default True
        Climb once per cell instead of once per run (:func:`shared_local_search_chains`); the
        runs are the same either way.

    Examples
    --------
    >>> Table2Settings(runs=3, schedules=["power"]).schedules
    ('power',)
    >>> Table2Settings(tol=0.1, rtol=0.1)
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: give at most one of tol and rtol, got tol=0.1, rtol=0.1
    """

    runs: int = DEFAULT_RUNS
    iterations: int = DEFAULT_ITERATIONS
    schedules: tuple = PAPER_TABLE2_SCHEDULES
    local_search: tuple = (True, False)
    t0: float | None = None
    c: float | str | None = "auto"
    seed: int = 0
    window: int = DEFAULT_WINDOW
    tol: float | None = None
    rtol: float | None = None
    truncate_window: bool = True
    target_acceptance: float = DEFAULT_TARGET_ACCEPTANCE
    neighbour: str | None = None
    share_local_search: bool = True

    def __post_init__(self):
        schedules, local_search, c = tuple(self.schedules), tuple(self.local_search), self.c
        if not schedules:
            raise InputError("schedules must name at least one schedule, got none")
        if not local_search:
            raise InputError("local_search must hold True and/or False, got none")
        if isinstance(c, str) and c != "auto":
            raise InputError(f"c must be a positive number, 'auto' or None, got {c!r}")
        if self.tol is not None and self.rtol is not None:
            raise InputError(f"give at most one of tol and rtol, got tol={self.tol!r}, "
                             f"rtol={self.rtol!r}")
        set_fields(
            self, seed=check_integer(self.seed, "seed", min_val=0),
            iterations=check_integer(self.iterations, "iterations", min_val=2),
            runs=check_integer(self.runs, "runs", min_val=1),
            schedules=tuple(check_option(name, "schedules", SCHEDULES) for name in schedules),
            local_search=tuple(check_bool(flag, "local_search") for flag in local_search),
            t0=_check_positive_or_none(self.t0, "t0"),
            c=c if isinstance(c, str) else _check_positive_or_none(c, "c"),
            neighbour=DEFAULT_NEIGHBOUR if self.neighbour is None else check_neighbour(self.neighbour),
            target_acceptance=check_target_acceptance(self.target_acceptance),
            window=check_integer(self.window, "window", min_val=1),
            tol=_check_positive_or_none(self.tol, "tol"),
            rtol=_check_positive_or_none(self.rtol, "rtol"),
            truncate_window=check_bool(self.truncate_window, "truncate_window"),
            share_local_search=check_bool(self.share_local_search, "share_local_search"))

    def record(self) -> dict:
        """The settings as :attr:`Table2Result.settings` records them (before the clips and their C)."""
        return {name: getattr(self, name) for name in _RECORDED_SETTINGS}

    @classmethod
    def from_record(cls, record: dict) -> Table2Settings:
        """The settings a :attr:`Table2Result.settings` record holds."""
        return cls(**{name: record[name] for name in _RECORDED_SETTINGS if name in record})


#: The fields of :class:`Table2Settings` in the order a result's settings record them.
_RECORDED_SETTINGS = ("seed", "iterations", "runs", "schedules", "local_search", "t0", "c",
                      "neighbour", "target_acceptance", "window", "tol", "rtol", "truncate_window",
                      "share_local_search")


@dataclass(frozen=True)
class _CellTask:
    """Some runs of one cell (a clip, local search or not, a schedule): one worker's task.

    ``runs`` are the run indices, ``seeds`` their seeds (one each), ``c`` the clip's C (None:
    :func:`walkfit.fitting.anneal`'s default).
    """

    reference: object
    local_search: bool
    schedule: str
    runs: tuple[int, ...]
    seeds: tuple[int, ...]
    c: float | None
    settings: Table2Settings
    objective_factory: object = None

    @property
    def style(self) -> str:
        """The clip's walking style (its trial id when it has none)."""
        return STYLE_OF_TRIAL.get(self.reference.name, self.reference.name)

    @property
    def options(self) -> dict:
        """The annealing options the grid sets (:func:`annealing_options`)."""
        return annealing_options(self.settings.t0, self.c, self.settings.neighbour)


def convergence_point(values, window=DEFAULT_WINDOW, tol=None, rtol=None, truncate=False):
    """Iterations to converge and converged value of one objective curve.

    Wraps :func:`walkfit.fitting._convergence` (``tol`` absolute or ``rtol`` relative; neither:
    its default) and returns ``(iteration, value)``, both NaN when the curve never settles.

    With ``truncate=True`` the window may run past the end of the curve: iteration ``i`` has
    converged when the values from ``i`` to ``min(i + window, n) - 1`` stay within the tolerance.
    This is the paper's reading (its Table 2 reports up to 957 of 1000 iterations with a
    200-iteration window). Every curve then converges, at the latest at its last iteration.

    Examples
    --------
    >>> convergence_point([5.0, 2.0, 1.0, 1.0, 1.0], window=3, tol=0.01)
    (2, 1.0)
    >>> convergence_point([5.0, 2.0, 1.0], window=3, tol=0.01)
    (nan, nan)
    >>> convergence_point([5.0, 2.0, 1.0], window=3, tol=0.01, truncate=True)
    (2, 1.0)
    """

    out = convergence(values, window=window, tol=tol, rtol=rtol, truncate=truncate)
    if not out.converged:
        return float("nan"), float("nan")
    return int(out.iteration), float(out.value)


def shared_local_search_chains(objective, x0, *, seeds, schedule, iterations, **options) -> list:
    """Chains that all start at ``x0`` with local search, the local search done once.

    :func:`walkfit.fitting.anneal_chains` with ``local_search=True`` climbs every chain from
    ``x0`` separately, and its hill climbing is deterministic, so chains that share ``x0`` climb
    identically. Here :func:`walkfit.fitting._annealing.local_search` climbs once and every chain
    anneals from where it ended (``anneal_chains(..., local_search_result=...)``), each with its
    own seed, over the iterations the climb left. Each chain's result equals
    ``anneal(..., local_search=True, seed=seeds[k])`` (tested), its iterations and evaluations
    those the climb and the annealing report, at a fraction of the cost when the local search is
    long (on the exaggerated-stride clip 08_07 the climb takes 368 of 1000 iterations).

    Parameters
    ----------
    objective, x0, seeds, schedule, iterations
        As :func:`walkfit.fitting.anneal_chains`.
    **options
        Its other options (``t0``, ``c``, ``neighbour``, the local search's caps, ...).

    Returns
    -------
    list of FitResult
        One per seed.
    """

    record = local_search(objective, x0, iterations=iterations, **options)
    return anneal_chains(objective, x0, seeds=list(seeds), schedule=schedule, iterations=iterations,
                         local_search=True, local_search_result=record, **options)


def _run_cell(task: _CellTask) -> list[dict]:
    start = time.perf_counter()
    objective = make_objective(task.reference, task.objective_factory)
    x0 = start_vector(task.reference)
    settings = task.settings
    if task.local_search and settings.share_local_search:
        results = shared_local_search_chains(objective, x0, seeds=list(task.seeds),
                                             schedule=task.schedule,
                                             iterations=settings.iterations, **task.options)
    else:
        results = anneal_chains(objective, x0, seeds=list(task.seeds), schedule=task.schedule,
                                iterations=settings.iterations, local_search=task.local_search,
                                **task.options)
    wall = time.perf_counter() - start
    return [{**_run_row(task, run, seed, result), "task_wall": wall}
            for run, seed, result in zip(task.runs, task.seeds, results)]


def _run_row(task: _CellTask, run: int, seed: int, result) -> dict:
    """One run's row of :attr:`Table2Result.runs` (its wall time aside)."""
    settings, options = task.settings, task.options
    curve = result.trace["current"].to_numpy(dtype=float)
    to_converge, value = convergence_point(curve, settings.window, settings.tol, settings.rtol,
                                           settings.truncate_window)
    inside, inside_value = convergence_point(curve, settings.window, settings.tol, settings.rtol,
                                             False)
    return {
        "clip": task.reference.name,
        "style": task.style,
        "local_search": task.local_search,
        "schedule": task.schedule,
        "run": run,
        "seed": seed,
        "t0": options.get("t0", DEFAULT_T0),
        "c": options.get("c", DEFAULT_C),
        "neighbour": options.get("neighbour", DEFAULT_NEIGHBOUR),
        "iterations_to_converge": to_converge,
        "converged_value": value,
        "iterations_window_inside": inside,
        "value_window_inside": inside_value,
        "final_value": float(curve[-1]),
        "best_value": float(result.fun),
        "nit": int(result.nit),
        "n_local": int(result.n_local),
        "nfev": int(result.nfev),
    }


# --------------------------------------------------------------------------------------------
# The runner


def summarise_runs(runs: pd.DataFrame) -> pd.DataFrame:
    """Per-cell statistics of a runs table (one row per run) in the order the cells appear.

    Returns a DataFrame with columns ``clip, style, local_search, schedule, runs, iters_mean,
    iters_std, value_mean, value_std, unconverged, best_mean, nfev_mean``; std with ddof=1;
    runs that never converged (NaN iterations) are left out of the means and counted in
    ``unconverged``. When the runs table has the column ``iterations_window_inside`` (the
    convergence point with the whole window inside the run, see :func:`convergence_point`), the
    table also has ``converged_window_inside``: how many of the cell's runs converge that way.

    Examples
    --------
    >>> runs = pd.DataFrame({'clip': ['a'] * 2, 'style': ['s'] * 2, 'local_search': [True] * 2,
    ...     'schedule': ['cos'] * 2, 'iterations_to_converge': [100.0, 300.0],
    ...     'converged_value': [1.0, 1.0], 'best_value': [0.9, 0.8], 'nfev': [10, 10]})
    >>> summarise_runs(runs)[['iters_mean', 'iters_std', 'value_std']].iloc[0].tolist()
    [200.0, 141.4213562373095, 0.0]
    """
    keys = ["clip", "style", "local_search", "schedule"]
    grouped = runs.groupby(keys, sort=False)
    table = grouped.agg(
        runs=("iterations_to_converge", "size"),
        iters_mean=("iterations_to_converge", "mean"),
        iters_std=("iterations_to_converge", "std"),
        value_mean=("converged_value", "mean"),
        value_std=("converged_value", "std"),
        unconverged=("iterations_to_converge", lambda s: int(s.isna().sum())),
        best_mean=("best_value", "mean"),
        nfev_mean=("nfev", "mean"),
    )
    if "iterations_window_inside" in runs:
        table["converged_window_inside"] = grouped["iterations_window_inside"].count()
    return table.reset_index()


def markdown_table(df: pd.DataFrame, floatfmt: str = ".4g") -> str:
    """A GitHub Markdown table of ``df`` (no extra dependency).

    Examples
    --------
    >>> print(markdown_table(pd.DataFrame({'a': [1.23456], 'b': ['x']})))
    | a | b |
    |---|---|
    | 1.235 | x |
    """
    def cell(v):
        if isinstance(v, (bool, np.bool_)):
            return "yes" if v else "no"
        if isinstance(v, (float, np.floating)):
            return "" if np.isnan(v) else format(float(v), floatfmt)
        return str(v)

    lines = ["| " + " | ".join(str(c) for c in df.columns) + " |",
             "|" + "|".join("---" for _ in df.columns) + "|"]
    for row in df.itertuples(index=False):
        lines.append("| " + " | ".join(cell(v) for v in row) + " |")
    return "\n".join(lines)


@dataclass(frozen=True, eq=False)
class Table2Result:
    """What :func:`run_table2` measured.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per cell (see :func:`summarise_runs`).
    runs : pandas.DataFrame
        One row per run: ``clip, style, local_search, schedule, run, seed, t0, c, neighbour,
        iterations_to_converge, converged_value, iterations_window_inside, value_window_inside,
        final_value, best_value, nit, n_local, nfev, task_wall``. ``iterations_window_inside``
        and ``value_window_inside`` are the convergence point with the whole window inside the
        run (``truncate=False`` of :func:`convergence_point`; NaN when the run never settles that
        way), whatever ``truncate_window`` chose for the first two.
    settings : dict
        ``seed, iterations, runs, schedules, local_search, t0, c, c_by_clip, neighbour,
        target_acceptance, window, tol, rtol, truncate_window, share_local_search, clips``.
    wall : float
        Wall time of the whole grid in seconds.
    references : list
        The reference walks (for :meth:`rerun_cell`).
    """

    table: pd.DataFrame
    runs: pd.DataFrame
    settings: dict
    wall: float
    references: list = field(default_factory=list, repr=False)

    def to_csv(self, path) -> None:
        """Write the per-cell table as CSV."""
        self.table.to_csv(path, index=False)

    def to_markdown(self, floatfmt: str = ".4g") -> str:
        """The per-cell table as Markdown."""
        return markdown_table(self.table, floatfmt)

    def write(self, folder, **record) -> dict:
        """Write ``table.csv``, ``runs.csv`` and ``table2.json`` into ``folder``; their paths.

        ``table2.json`` holds :attr:`settings`, the wall time, the git commit of the code that ran
        and whatever ``record`` adds (the CLI adds the command and the date); see
        :func:`walkfit.experiments.write_results`. :meth:`read` reads the folder back.
        """
        from walkfit.experiments._stored import write_results

        return write_results(folder, {"table.csv": self.table, "runs.csv": self.runs},
                             "table2.json", {"settings": self.settings,
                                             "wall_seconds": round(self.wall, 1), **record})

    @classmethod
    def read(cls, folder) -> Table2Result:
        """A result written by :meth:`write`; its settings hold the record's commit, command and date.

        The references are not stored, so :meth:`rerun_cell` needs a result :func:`run_table2`
        returned.

        Raises
        ------
        walkfit.errors.InputError
            When a file is missing or damaged, naming the file.
        """
        from walkfit.experiments._stored import read_results

        frames, record = read_results(folder, {"table.csv": _TABLE_COLUMNS, "runs.csv": _RUN_COLUMNS},
                                      "table2.json", "walkfit table2")
        if not isinstance(record.get("settings"), dict):
            raise InputError(f"{folder}: table2.json has no 'settings' object")
        settings = {**record["settings"], **{k: v for k, v in record.items() if k != "settings"}}
        return cls(frames["table.csv"], frames["runs.csv"], settings,
                   float(record.get("wall_seconds", float("nan"))))

    def rerun_cell(self, clip, local_search, schedule, objective_factory=None) -> pd.DataFrame:
        """Run one cell again from its recorded seeds; returns its run rows (wall column dropped)."""
        references = {r.name: r for r in self.references}
        ref = references[check_option(clip, "clip", sorted(references))]
        mask = ((self.runs["clip"] == clip) & (self.runs["local_search"] == bool(local_search))
                & (self.runs["schedule"] == schedule))
        cell = self.runs[mask]
        if cell.empty:
            raise InputError(f"no cell ({clip!r}, {local_search!r}, {schedule!r}) in this table")
        task = _CellTask(ref, bool(local_search), schedule, tuple(int(r) for r in cell["run"]),
                         tuple(int(x) for x in cell["seed"]), self.settings["c_by_clip"].get(clip),
                         Table2Settings.from_record(self.settings), objective_factory)
        return pd.DataFrame(_run_cell(task)).drop(columns="task_wall")


#: Columns a stored Table 2 must have (:meth:`Table2Result.read`).
_TABLE_COLUMNS = ("clip", "local_search", "schedule", "iters_mean", "iters_std", "value_mean",
                  "value_std")
_RUN_COLUMNS = ("clip", "local_search", "schedule", "run", "seed", "iterations_to_converge",
                "converged_value")


def annealing_options(t0, c, neighbour=None) -> dict:
    """``anneal``'s options that are set: ``t0`` and ``c`` as floats, the neighbour's name.

    Examples
    --------
    >>> annealing_options(400, None, "mixed")
    {'t0': 400.0, 'neighbour': 'mixed'}
    """
    options = {k: float(v) for k, v in (("t0", t0), ("c", c)) if v is not None}
    if neighbour is not None:
        options["neighbour"] = neighbour
    return options


def _grid_tasks(references, settings: Table2Settings, chains_per_task, objective_factory):
    """The tasks of the grid (cells, or parts of cells of ``chains_per_task`` runs) and C per clip."""
    runs = settings.runs
    step = chains_per_task or runs
    tasks, c_by_clip = [], {}
    for ref in references:
        c = settings.c
        if c == "auto":
            c = calibrated_c(ref, settings.t0, settings.target_acceptance, objective_factory,
                             settings.neighbour)
        c_by_clip[ref.name] = c
        for with_local_search in settings.local_search:
            for schedule in settings.schedules:
                seeds = cell_seeds(settings.seed, ref.name, with_local_search, schedule, runs)
                for first in range(0, runs, step):
                    index = tuple(range(first, min(first + step, runs)))
                    tasks.append(_CellTask(ref, with_local_search, schedule, index,
                                           seeds[first:first + len(index)], c, settings,
                                           objective_factory))
    return tasks, c_by_clip


def _check_execution(jobs, progress, chains_per_task) -> None:
    """:func:`run_table2`'s ``jobs``, ``progress`` and ``chains_per_task``, validated."""
    validate_jobs(jobs)
    check_callable(progress, "progress", allow_none=True)
    if chains_per_task is not None:
        check_integer(chains_per_task, "chains_per_task", min_val=1)


def run_table2(clips=None, *, settings: Table2Settings | None = None, jobs=1, scheduler=None,
               progress=None, chains_per_task=None, clip_dir=None, objective_factory=None,
               **options) -> Table2Result:
    """Run the Table 2 grid: clips x local search x schedules x runs.

    Parameters
    ----------
    clips : sequence or None
        See :func:`resolve_references` (default: the four CMU styles).
    settings : Table2Settings, optional
        The grid (runs, iterations, schedules, local search), the annealing (``t0``, ``c``,
        ``neighbour``), the master seed and convergence (default ``Table2Settings()``: the
        paper's grid with C calibrated per clip).
    jobs : int or None, default 1
        Worker processes (see :func:`walkfit.experiments.run_tasks`).
    scheduler : str or distributed.Client or None
        Run on this Dask cluster instead.
    progress : callable or None
        ``progress(done, total)`` after each task (a task is a cell, or part of one).
    chains_per_task : int or None
        Split each cell into tasks of at most this many batched chains (default: the whole cell
        in one task). The runs are the same either way, bit for bit, and so are serial, process
        and Dask runs: :class:`~walkfit.fitting.WalkObjective` gives a row the same bits in any
        batch (tested in ``tests/test_objective.py``), and every chain draws from its own seed.
    clip_dir : str or Path or None
        Folder for clip names.
    objective_factory : callable or None
        ``factory(reference) -> objective`` (default :class:`walkfit.fitting.WalkObjective`);
        must be picklable for ``jobs > 1`` or Dask.
    **options
        Fields of :class:`Table2Settings` that replace those of ``settings`` (``runs=3``,
        ``c=2000.0``, ...); any other name is an :class:`~walkfit.errors.InputTypeError`.

    Returns
    -------
    Table2Result
    """
    settings = with_options(settings, Table2Settings, options)
    _check_execution(jobs, progress, chains_per_task)
    references = resolve_references(clips, clip_dir)
    tasks, c_by_clip = _grid_tasks(references, settings, chains_per_task, objective_factory)
    start = time.perf_counter()
    chunks = run_tasks(_run_cell, tasks, jobs=jobs, scheduler=scheduler, progress=progress)
    wall = time.perf_counter() - start
    run_table = pd.DataFrame([row for chunk in chunks for row in chunk])
    record = {**settings.record(), "c_by_clip": c_by_clip, "clips": [r.name for r in references]}
    return Table2Result(summarise_runs(run_table), run_table, record, wall, references)
