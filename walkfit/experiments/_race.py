"""The race: every method's best-so-far objective against evaluations and wall time, per clip.

Every method of :data:`walkfit.experiments.PEERS` (walkfit's least-squares fit and
annealing, and the tuned peers) runs on every walking clip from the default attributes with
``seeds`` seeds, on the same objective and box, with evaluations counted by the objective
(:func:`walkfit.experiments.run_peer`). A run keeps the improvements of its best reachable
value with the evaluations and the wall time at which they happened (its *events*: those that
lower it by :data:`EVENT_RESOLUTION` or more, and the last one at or before every evaluation count
the curves are read at). From them:

* **anytime curves** (:func:`anytime_curves`): the median and quartiles over seeds of the best
  value after ``E`` evaluations, for ``E`` from 100 to the largest budget. A method whose search
  does not depend on its budget (:data:`walkfit.experiments._peers.BUDGET_AWARE` does) runs once
  with the largest budget and is read at every ``E``; the others run once per budget of
  :data:`RACE_BUDGETS` and are read at those budgets only (their final value);
* **time to target** (:func:`time_to_target`): the evaluations and the wall time after which a run
  first comes within 1 % and 0.1 % of the clip's best known objective (for a budget-aware method:
  in the run with the smallest budget that gets there), median over seeds.

The clip's best known objective is the lowest of the stored one (``data/best_known.json``) and
every run's. :func:`run_race` returns a :class:`RaceResult`; ``walkfit race`` writes its tables
(CSV) and figures (HTML) and a ``race.json`` with the command, commit and settings.
:func:`replace_methods` (``walkfit race --update``) puts a new sitting's rows of some methods in
place of theirs in a stored race; ``race.json`` then records each method's sitting
(:func:`method_sittings`): wall times of different sittings are not measured side by side.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from walkfit._validation import check_integer, check_option, set_fields, with_options
from walkfit.errors import InputError
from walkfit.experiments._peers import BUDGET_AWARE, available_peers, run_peer
from walkfit.experiments._stored import git_commit
from walkfit.mocap._clips import default_clip_folders
from walkfit.mocap._cmu import list_local_clips

__all__ = ["RACE_BUDGETS", "TARGETS", "RaceResult", "RaceSettings", "walking_clips", "run_race",
           "replace_methods", "method_sittings", "anytime_curves", "time_curves", "time_to_target",
           "best_known_values"]

#: The budgets a budget-aware method runs with, and the evaluations the curves are read at.
RACE_BUDGETS: tuple[int, ...] = (100, 300, 1000, 3000, 10000, 30000)
#: NGOpt's largest budget: its own overhead (1-4 ms per evaluation, 10-1000 times the objective's)
#: would make a 30,000-evaluation run take about two minutes.
NGOPT_MAX_BUDGET: int = 10000
#: Relative distances from the best known objective of the time-to-target table.
TARGETS: tuple[float, ...] = (0.01, 0.001)
#: A run keeps an improvement only when it lowers the best value kept by at least this fraction
#: (and always its first and last one, and its last one at or before each evaluation count the
#: curves are read at): the stored events stay small, the targets exact enough, the curves exact.
EVENT_RESOLUTION: float = 1e-4
#: Trials of the shared clip folder that are not walks of the paper's kind (stylised walks).
STYLISED_TRIAL_PREFIXES: tuple[str, ...] = ("131_",)
#: Evaluations the anytime curves are read at (besides the race budgets).
CURVE_POINTS: int = 41
#: The settings every method's rows of one stored race share (:func:`replace_methods`).
SHARED_SETTINGS: tuple[str, ...] = ("clips", "seeds", "max_budget", "budgets", "seed",
                                    "ngopt_max_budget", "event_resolution")
#: The settings of the sitting that measured a method's rows (the code, the date, the command).
SITTING_SETTINGS: tuple[str, ...] = ("git_commit", "date", "command", "jobs", "wall_seconds",
                                     "events_exact_at_curve_points")


def walking_clips(clip_dir=None) -> list[str]:
    """The walking clips of a clip folder: every BVH and AMC trial except the stylised 131_* ones.

    Parameters
    ----------
    clip_dir : str or Path, optional
        Default: the first of :func:`walkfit.mocap.default_clip_folders`.

    Returns
    -------
    list of str
        Clip names, sorted (one per trial: the BVH where a trial has both).
    """

    folder = clip_dir
    if folder is None:
        folders = default_clip_folders()
        if not folders:
            raise InputError("no clip folder: set $WALKFIT_MOCAP_DIR or pass clip_dir")
        folder = folders[0]
    names = sorted({clip.name for clip in list_local_clips(folder)})
    return [n for n in names if not n.startswith(STYLISED_TRIAL_PREFIXES)]


@dataclass(frozen=True)
class _RaceTask:
    reference: object
    method: str
    seed_index: int
    seed: int
    budget: int


def _kept_events(events, read_at=()) -> list:
    """The improvements worth storing (see :data:`EVENT_RESOLUTION`).

    ``events`` are ``(evaluations, wall, best)`` in order; besides the first, the last and every
    one that lowers the best kept by the resolution, the last event at or before each evaluation
    count of ``read_at`` is kept, so that the best-so-far read there is the run's own.

    >>> _kept_events([(1, 0.0, 2.0), (5, 0.0, 1.99999), (9, 0.0, 1.99998)], read_at=[6])
    [(1, 0.0, 2.0), (5, 0.0, 1.99999), (9, 0.0, 1.99998)]
    >>> _kept_events([(1, 0.0, 2.0), (5, 0.0, 1.99999), (9, 0.0, 1.99998)])
    [(1, 0.0, 2.0), (9, 0.0, 1.99998)]
    """
    evaluations = np.array([event[0] for event in events])
    last_before = set(np.searchsorted(evaluations, np.asarray(read_at), side="right") - 1)
    kept = []
    for index, event in enumerate(events):
        if (not kept or event[2] <= kept[-1][2] * (1.0 - EVENT_RESOLUTION)
                or index in last_before or index == len(events) - 1):
            kept.append(event)
    return kept


def _run_race_task(task: _RaceTask) -> dict:
    from walkfit.experiments._table2 import make_objective, start_vector

    objective = make_objective(task.reference)
    r = run_peer(task.method, objective, start_vector(task.reference), budget=task.budget,
                 seed=task.seed)
    key = {"clip": task.reference.name, "method": task.method, "seed": task.seed_index,
           "budget": task.budget}
    run = {**key, "fun": r.fun, "reachable": r.reachable, "nfev": r.nfev, "wall": r.wall,
           "run_seed": r.seed, "message": r.message}
    read_at = [] if task.method in BUDGET_AWARE else curve_points(task.budget)
    events = [{**key, "nfev": n, "wall": w, "best": b}
              for n, w, b in _kept_events(r.events, read_at)]
    return {"run": run, "events": events}


@dataclass(frozen=True, eq=False)
class RaceResult:
    """What :func:`run_race` measured.

    Attributes
    ----------
    runs : pandas.DataFrame
        One row per run: ``clip, method, seed, budget, fun, reachable, nfev, wall, run_seed,
        message`` (``seed`` is the seed's index 0..seeds-1).
    events : pandas.DataFrame
        Every kept improvement: ``clip, method, seed, budget, nfev, wall, best``.
    settings : dict
        Seeds, budgets, methods, master seed, the git commit.
    """

    runs: pd.DataFrame
    events: pd.DataFrame
    settings: dict = field(default_factory=dict)

    def write(self, folder) -> dict:
        """Write ``runs.csv``, ``events.csv`` and ``race.json`` into ``folder``; their paths."""
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        paths = {"runs": folder / "runs.csv", "events": folder / "events.csv",
                 "settings": folder / "race.json"}
        self.runs.to_csv(paths["runs"], index=False)
        self.events.to_csv(paths["events"], index=False)
        paths["settings"].write_text(json.dumps(self.settings, indent=2) + "\n", encoding="utf-8")
        return paths

    @classmethod
    def read(cls, folder) -> RaceResult:
        """The race written by :meth:`write` into ``folder``."""
        folder = Path(folder)
        missing = [name for name in ("runs.csv", "events.csv", "race.json")
                   if not (folder / name).is_file()]
        if missing:
            raise InputError(f"{folder}: no race data ({', '.join(missing)} missing); "
                             "run 'walkfit race --out FOLDER' first")
        return cls(pd.read_csv(folder / "runs.csv"), pd.read_csv(folder / "events.csv"),
                   json.loads((folder / "race.json").read_text(encoding="utf-8")))


def _budgets_of(method: str, max_budget: int, budgets) -> list[int]:
    if method not in BUDGET_AWARE:
        return [max_budget]
    cap = min(max_budget, NGOPT_MAX_BUDGET) if method == "ngopt" else max_budget
    return [b for b in budgets if b <= cap]


@dataclass(frozen=True)
class RaceSettings:
    """The runs of :func:`run_race`, validated when made.

    Parameters
    ----------
    methods : sequence of str, optional
        Names of :data:`walkfit.experiments.PEERS` installed here (default: every available one).
    seeds : int, default 5
        Seeds per method and clip, >= 1.
    max_budget : int, default 30000
        Evaluations of an anytime run; budget-aware methods run with every budget of
        ``budgets`` up to it (NGOpt up to :data:`NGOPT_MAX_BUDGET`).
    budgets : sequence of int
        See above (kept sorted, without repeats).
    seed : int, default 0
        Master seed; run seeds are derived from it by clip, method and seed index.

    Examples
    --------
    >>> RaceSettings(seeds=2, budgets=[300, 100, 300]).budgets
    (100, 300)
    """

    methods: tuple | None = None
    seeds: int = 5
    max_budget: int = RACE_BUDGETS[-1]
    budgets: tuple = RACE_BUDGETS
    seed: int = 0

    def __post_init__(self):
        methods = None if self.methods is None else tuple(
            check_option(name, "methods", available_peers()) for name in self.methods)
        set_fields(
            self, methods=methods, seeds=check_integer(self.seeds, "seeds", min_val=1),
            max_budget=check_integer(self.max_budget, "max_budget", min_val=4),
            budgets=tuple(sorted({check_integer(b, "budgets", min_val=4) for b in self.budgets})),
            seed=check_integer(self.seed, "seed", min_val=0))


def _race_tasks(references, names, settings: RaceSettings) -> list[_RaceTask]:
    """Every run of the race: clip x method x seed x budget (one budget for most methods)."""
    from walkfit.experiments._table2 import derive_seed

    return [_RaceTask(ref, name, k, derive_seed(settings.seed, "race", ref.name, name, k), budget)
            for ref in references for name in names for k in range(settings.seeds)
            for budget in _budgets_of(name, settings.max_budget, settings.budgets)]


def run_race(clips=None, *, settings: RaceSettings | None = None, jobs=1, progress=None,
             clip_dir=None, **options) -> RaceResult:
    """Run every method on every clip with ``seeds`` seeds; the runs and their improvements.

    Parameters
    ----------
    clips : sequence of str or ReferenceWalk, optional
        Default: :func:`walking_clips` of ``clip_dir``.
    settings : RaceSettings, optional
        The methods, the seeds, the budgets and the master seed (default ``RaceSettings()``).
    jobs, progress
        As for :func:`walkfit.experiments.run_tasks`.
    clip_dir : str or Path, optional
        Folder for clip names.
    **options
        Fields of :class:`RaceSettings` that replace those of ``settings`` (``seeds=3``, ...);
        any other name is an :class:`~walkfit.errors.InputTypeError`.

    Returns
    -------
    RaceResult
    """
    from walkfit.experiments._distributed import run_tasks, validate_jobs
    from walkfit.experiments._table2 import resolve_references

    settings = with_options(settings, RaceSettings, options)
    validate_jobs(jobs)
    names = available_peers() if settings.methods is None else settings.methods
    references = resolve_references(walking_clips(clip_dir) if clips is None else clips, clip_dir)
    commit = git_commit()          # the code that runs, before anything else changes it
    tasks = _race_tasks(references, names, settings)
    # the longest tasks first, so that the processes finish together
    order = sorted(range(len(tasks)), key=lambda i: -tasks[i].budget)
    done = run_tasks(_run_race_task, [tasks[i] for i in order], jobs=jobs, progress=progress)
    results = [None] * len(tasks)
    for i, result in zip(order, done):
        results[i] = result
    runs = pd.DataFrame([r["run"] for r in results])
    events = pd.DataFrame([e for r in results for e in r["events"]])
    record = {"clips": [ref.name for ref in references], "methods": list(names),
              "seeds": settings.seeds, "max_budget": settings.max_budget,
              "budgets": list(settings.budgets), "seed": settings.seed,
              "ngopt_max_budget": NGOPT_MAX_BUDGET, "event_resolution": EVENT_RESOLUTION,
              "git_commit": commit, "jobs": jobs, "events_exact_at_curve_points": True}
    return RaceResult(runs, events, record)


def method_sittings(settings: dict) -> dict:
    """Each method's sitting (:data:`SITTING_SETTINGS`) in a race's settings.

    A race run in one sitting has them at the top level; one whose methods were measured apart
    (:func:`replace_methods`) has them per method under ``'sittings'``.
    """
    own = {key: settings[key] for key in SITTING_SETTINGS if key in settings}
    by_method = settings.get("sittings", {})
    return {method: dict(by_method.get(method, own)) for method in settings["methods"]}


def replace_methods(stored: RaceResult, new: RaceResult) -> RaceResult:
    """``stored`` with the rows of ``new``'s methods in place of its own rows of those methods.

    Parameters
    ----------
    stored, new : RaceResult
        Races with the same :data:`SHARED_SETTINGS` (clips, seeds, budgets, master seed...).

    Returns
    -------
    RaceResult
        The other methods' rows of ``stored`` and every row of ``new``; the settings record each
        method's sitting under ``'sittings'`` (:func:`method_sittings`).

    Raises
    ------
    InputError
        When a shared setting differs (the rows would not be comparable).
    """
    differing = [key for key in SHARED_SETTINGS if stored.settings.get(key) != new.settings.get(key)]
    if differing:
        details = "; ".join(f"{key}: stored {stored.settings.get(key)!r}, new "
                            f"{new.settings.get(key)!r}" for key in differing)
        raise InputError(f"cannot put the new rows into the stored race: {details}")
    replaced = set(new.settings["methods"])
    kept = [m for m in stored.settings["methods"] if m not in replaced]
    sittings = {**method_sittings(stored.settings), **method_sittings(new.settings)}
    settings = {key: stored.settings[key] for key in SHARED_SETTINGS if key in stored.settings}
    settings["methods"] = kept + list(new.settings["methods"])
    settings["sittings"] = {method: sittings[method] for method in settings["methods"]}

    def merged(stored_rows: pd.DataFrame, new_rows: pd.DataFrame) -> pd.DataFrame:
        return pd.concat([stored_rows[stored_rows["method"].isin(kept)], new_rows],
                         ignore_index=True)

    return RaceResult(merged(stored.runs, new.runs), merged(stored.events, new.events), settings)


def best_known_values(result: RaceResult, stored=None) -> dict:
    """Each clip's best known objective: the lowest of ``stored`` (clip -> value) and every run's.

    Examples
    --------
    >>> runs = pd.DataFrame({"clip": ["a", "a"], "fun": [2.0, 1.5], "reachable": [True, True]})
    >>> best_known_values(RaceResult(runs, pd.DataFrame()), {"a": 1.7})
    {'a': 1.5}
    """
    runs = result.runs[result.runs["reachable"]]
    best = runs.groupby("clip")["fun"].min().to_dict()
    for clip, value in (stored or {}).items():
        if clip in best:
            best[clip] = min(best[clip], float(value))
    return {clip: float(v) for clip, v in best.items()}


def _best_after(events: pd.DataFrame, column: str, points) -> np.ndarray:
    """The best value after ``points`` of ``column`` (nfev or wall) of one run's events (NaN before)."""
    values = events["best"].to_numpy()
    at = np.searchsorted(events[column].to_numpy(), points, side="right") - 1
    return np.where(at >= 0, values[np.maximum(at, 0)], np.nan)


def _quartiles(frame: pd.DataFrame, keys) -> pd.DataFrame:
    grouped = frame.groupby(keys, sort=False)["value"]
    return pd.DataFrame({"median": grouped.median(), "q25": grouped.quantile(0.25),
                         "q75": grouped.quantile(0.75), "runs": grouped.size()}).reset_index()


def curve_points(max_budget: int) -> np.ndarray:
    """Evaluations the anytime curves are read at: 100 .. max_budget, log-spaced, with the budgets."""
    grid = np.unique(np.round(np.geomspace(100, max_budget, CURVE_POINTS)).astype(int))
    return np.union1d(grid, [b for b in RACE_BUDGETS if b <= max_budget])


def anytime_curves(result: RaceResult, best_known: dict | None = None) -> pd.DataFrame:
    """Best value against evaluations, median and quartiles over seeds, per clip and method.

    Returns
    -------
    pandas.DataFrame
        ``clip, method, evaluations, median, q25, q75, runs`` and, with ``best_known``, the same
        as relative excesses over the best known (``median_excess`` ...: ``value / best - 1``).
    """
    rows = []
    max_budget = int(result.runs["budget"].max())
    points = curve_points(max_budget)
    for (clip, method, seed, budget), events in result.events.groupby(
            ["clip", "method", "seed", "budget"], sort=False):
        events = events.sort_values("nfev")
        if method in BUDGET_AWARE:
            rows.append((clip, method, seed, budget, float(events["best"].iloc[-1])))
        else:
            for e, v in zip(points, _best_after(events, "nfev", points)):
                if e <= budget:
                    rows.append((clip, method, seed, int(e), float(v)))
    frame = pd.DataFrame(rows, columns=["clip", "method", "seed", "evaluations", "value"])
    out = _quartiles(frame, ["clip", "method", "evaluations"])
    return _with_excess(out, best_known)


def _with_excess(out: pd.DataFrame, best_known):
    if best_known:
        best = out["clip"].map(best_known)
        for column in ("median", "q25", "q75"):
            out[f"{column}_excess"] = out[column] / best - 1.0
    return out


def time_curves(result: RaceResult, best_known: dict | None = None, points: int = 40) -> pd.DataFrame:
    """Best value against wall time (s), median and quartiles over seeds, per clip and method.

    Anytime methods are read on a log-spaced time grid; a budget-aware method gives one point per
    budget (its runs' median wall time and value).
    """
    rows = []
    walls = result.events["wall"]
    grid = np.geomspace(max(walls[walls > 0].min(), 1e-4), walls.max(), points)
    for (clip, method, seed, budget), events in result.events.groupby(
            ["clip", "method", "seed", "budget"], sort=False):
        events = events.sort_values("wall")
        if method in BUDGET_AWARE:
            run = result.runs[(result.runs["clip"] == clip) & (result.runs["method"] == method)
                              & (result.runs["seed"] == seed) & (result.runs["budget"] == budget)]
            rows.append((clip, method, seed, budget, float(run["wall"].iloc[0]),
                         float(events["best"].iloc[-1])))
        else:
            for t, v in zip(grid, _best_after(events, "wall", grid)):
                rows.append((clip, method, seed, budget, float(t), float(v)))
    frame = pd.DataFrame(rows, columns=["clip", "method", "seed", "budget", "wall", "value"])
    aware = frame["method"].isin(BUDGET_AWARE)
    frame.loc[aware, "wall"] = frame[aware].groupby(["clip", "method", "budget"])["wall"].transform("median")
    out = _quartiles(frame, ["clip", "method", "wall"])
    return _with_excess(out, best_known)


def _first_hit(events: pd.DataFrame, level: float):
    hit = events[events["best"] <= level]
    if hit.empty:
        return np.inf, np.inf
    first = hit.sort_values("nfev").iloc[0]
    return float(first["nfev"]), float(first["wall"])


def time_to_target(result: RaceResult, best_known: dict, targets=TARGETS) -> pd.DataFrame:
    """Evaluations and wall time until a run is within each target of the best known.

    Returns
    -------
    pandas.DataFrame
        ``clip, method, target, evaluations, wall, reached, runs``: medians over seeds (inf when
        fewer than half the seeds get there), how many seeds get there.
    """
    rows = []
    for (clip, method, seed), events in result.events.groupby(["clip", "method", "seed"], sort=False):
        for target in targets:
            level = best_known[clip] * (1.0 + target)
            hits = [_first_hit(run, level) for _, run in
                    sorted(events.groupby("budget"), key=lambda item: item[0])]
            reached = [h for h in hits if np.isfinite(h[0])]
            nfev, wall = reached[0] if reached else (np.inf, np.inf)
            rows.append((clip, method, seed, target, nfev, wall))
    frame = pd.DataFrame(rows, columns=["clip", "method", "seed", "target", "evaluations", "wall"])
    grouped = frame.groupby(["clip", "method", "target"], sort=False)
    return pd.DataFrame({
        "evaluations": grouped["evaluations"].median(), "wall": grouped["wall"].median(),
        "reached": grouped["evaluations"].apply(lambda s: int(np.isfinite(s).sum())),
        "runs": grouped.size()}).reset_index()


def budget_table(curves: pd.DataFrame, budgets=RACE_BUDGETS) -> pd.DataFrame:
    """The median excess over the best known at each race budget: clips x methods, per budget.

    Returns
    -------
    pandas.DataFrame
        Index ``(clip, method)``, one column per budget (relative excess, NaN where not run).
    """
    part = curves[curves["evaluations"].isin(budgets)]
    return part.pivot_table(index=["clip", "method"], columns="evaluations",
                            values="median_excess", sort=False)


def speed_ratios(targets: pd.DataFrame, target: float = TARGETS[0]) -> pd.DataFrame:
    """Per clip: walkfit's fastest method to the target against the fastest peer, by median wall.

    Returns
    -------
    pandas.DataFrame
        ``clip, walkfit_method, walkfit_wall, walkfit_evaluations, peer, peer_wall,
        peer_evaluations, wall_ratio, evaluation_ratio`` (the peer's over walkfit's).
    """
    from walkfit.experiments._peers import WALKFIT_METHODS

    rows = []
    part = targets[targets["target"] == target]
    for clip, group in part.groupby("clip", sort=False):
        ours = group[group["method"].isin(WALKFIT_METHODS)].sort_values("wall")
        theirs = group[~group["method"].isin(WALKFIT_METHODS)].sort_values("wall")
        if ours.empty or theirs.empty:     # a race without peers (or without walkfit's methods)
            continue
        ours, theirs = ours.iloc[0], theirs.iloc[0]
        rows.append({"clip": clip, "walkfit_method": ours["method"], "walkfit_wall": ours["wall"],
                     "walkfit_evaluations": ours["evaluations"], "peer": theirs["method"],
                     "peer_wall": theirs["wall"], "peer_evaluations": theirs["evaluations"],
                     "wall_ratio": theirs["wall"] / ours["wall"],
                     "evaluation_ratio": theirs["evaluations"] / ours["evaluations"]})
    return pd.DataFrame(rows, columns=["clip", "walkfit_method", "walkfit_wall",
                                       "walkfit_evaluations", "peer", "peer_wall",
                                       "peer_evaluations", "wall_ratio", "evaluation_ratio"])


def stored_best_known(path) -> dict:
    """clip -> best objective from a ``data/best_known.json`` (empty when there is no file)."""
    path = Path(path)
    if not path.is_file():
        return {}
    data = json.loads(path.read_text(encoding="utf-8"))
    return {clip: float(entry["best_objective"]) for clip, entry in data.get("clips", {}).items()}


def race_tables(result: RaceResult, best_known: dict) -> dict:
    """The race's derived tables: ``curves`` (:func:`anytime_curves`), ``time_curves`` and
    ``targets`` (:func:`time_to_target`), each a DataFrame."""
    return {"curves": anytime_curves(result, best_known),
            "time_curves": time_curves(result, best_known),
            "targets": time_to_target(result, best_known)}


def write_race_tables(result: RaceResult, folder, best_known: dict, tables: dict | None = None) -> dict:
    """The race's derived tables (CSV) in ``folder``; their paths by name.

    ``tables``: :func:`race_tables` of the same race and best known, when the caller has them.
    The figures of the same tables are :func:`walkfit.plotting.write_race_figures`'s.
    """
    folder = Path(folder)
    tables = race_tables(result, best_known) if tables is None else tables
    paths = {name: folder / f"{name}.csv" for name in ("curves", "time_curves", "targets",
                                                        "best_known")}
    for name in ("curves", "time_curves", "targets"):
        tables[name].to_csv(paths[name], index=False)
    pd.Series(best_known, name="best_known").rename_axis("clip").to_csv(paths["best_known"])
    return paths


def walkfit_against_peers(curves: pd.DataFrame, budgets=RACE_BUDGETS[1:]) -> pd.DataFrame:
    """At each budget, walkfit's best method (lowest median) against the best tuned peer.

    Returns
    -------
    pandas.DataFrame
        ``clip, budget, walkfit_method, walkfit_median, peer, peer_median, at_or_below`` (medians
        of the best value over seeds; ``at_or_below``: walkfit's is not higher than the peer's).
    """
    from walkfit.experiments._peers import WALKFIT_METHODS

    rows = []
    part = curves[curves["evaluations"].isin(budgets)]
    for (clip, budget), group in part.groupby(["clip", "evaluations"], sort=False):
        ours = group[group["method"].isin(WALKFIT_METHODS)].sort_values("median")
        theirs = group[~group["method"].isin(WALKFIT_METHODS)].sort_values("median")
        if ours.empty or theirs.empty:
            continue
        ours, theirs = ours.iloc[0], theirs.iloc[0]
        rows.append({"clip": clip, "budget": int(budget), "walkfit_method": ours["method"],
                     "walkfit_median": ours["median"], "peer": theirs["method"],
                     "peer_median": theirs["median"],
                     "at_or_below": bool(ours["median"] <= theirs["median"])})
    return pd.DataFrame(rows, columns=["clip", "budget", "walkfit_method", "walkfit_median",
                                       "peer", "peer_median", "at_or_below"])
