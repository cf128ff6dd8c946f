"""The paper's experiments and walkfit's: Table 2, the figures' runs, other optimisers, the race,
the directed walks' table, stored results, and where the runs go (this process, worker
processes, Dask).

* :func:`run_table2` (styles x local search x schedule x runs, batched chains; its options in
  :class:`Table2Settings`) and :class:`Table2Result`, the paper's table beside ours
  (:func:`paper_table2`, :func:`beside_paper`);
* the runs of Fig. 8-12 and the T0 x C map (:func:`iteration_count_runs`, :func:`c_runs`,
  :func:`local_search_runs`, :func:`t0_c_grid`, :func:`failing_pair`, :func:`fitted_walk_measures`,
  their annealing in :class:`FigureRunSettings`; their figures are in :mod:`walkfit.plotting`);
* :func:`compare_peers` (scipy's optimisers, CMA-ES and Nevergrad on the same objective and
  evaluation budget) and :func:`run_race` (anytime curves, time to 1 % and 0.1 % of the best known);
* :func:`adaptation_table` (a directed walk against the performer's own recording);
* :func:`write_results` / :func:`read_results` (results with their command, commit and date);
* :func:`run_tasks` (serial, joblib processes, Dask).
"""
from walkfit.experiments._adaptation import (
    CANDIDATES,
    MODELS,
    REQUESTS,
    SAME_PERFORMER_CLIPS,
    SPEED_CLIPS,
    PairComparison,
    adaptation_table,
    compare_pair,
    fit_walk,
    rule_check,
    rule_data,
    style_diagnosis,
)
from walkfit.experiments._distributed import run_tasks
from walkfit.experiments._figure_runs import (
    FigureRunSettings,
    c_runs,
    failing_pair,
    fitted_walk_measures,
    iteration_count_runs,
    local_search_runs,
    t0_c_grid,
)
from walkfit.experiments._peers import (
    PEERS,
    PeerResult,
    PeerSettings,
    RecordedObjective,
    available_peers,
    compare_peers,
    run_peer,
    summarise_peers,
)
from walkfit.experiments._race import (
    RACE_BUDGETS,
    TARGETS,
    RaceResult,
    RaceSettings,
    anytime_curves,
    best_known_values,
    method_sittings,
    race_tables,
    run_race,
    stored_best_known,
    time_curves,
    time_to_target,
    walkfit_against_peers,
    walking_clips,
    write_race_tables,
)
from walkfit.experiments._stored import (
    git_commit,
    read_comparison,
    read_results,
    read_t0c_grid,
    write_results,
)
from walkfit.experiments._table2 import (
    DEFAULT_RUNS,
    PAPER_TABLE2_SCHEDULES,
    Table2Result,
    Table2Settings,
    beside_paper,
    calibrated_c,
    cell_seeds,
    convergence_point,
    derive_seed,
    markdown_table,
    paper_table2,
    resolve_references,
    run_table2,
)

__all__ = [
    "best_known_values", "method_sittings", "stored_best_known", "time_curves",
    # Table 2
    "run_table2", "Table2Settings", "Table2Result", "DEFAULT_RUNS", "PAPER_TABLE2_SCHEDULES", "paper_table2",
    "beside_paper", "markdown_table", "calibrated_c", "convergence_point", "derive_seed",
    "cell_seeds", "resolve_references",
    # the figures' runs
    "FigureRunSettings", "iteration_count_runs", "c_runs", "local_search_runs", "t0_c_grid", "failing_pair",
    "fitted_walk_measures",
    # other optimisers and the race
    "PEERS", "PeerResult", "PeerSettings", "RecordedObjective", "available_peers", "compare_peers",
    "run_peer", "summarise_peers", "RACE_BUDGETS", "TARGETS", "RaceResult", "RaceSettings",
    "anytime_curves", "race_tables", "run_race", "time_to_target", "walkfit_against_peers",
    "walking_clips", "write_race_tables",
    # directed walks against recordings
    "CANDIDATES", "MODELS", "REQUESTS", "SAME_PERFORMER_CLIPS", "SPEED_CLIPS", "PairComparison",
    "adaptation_table", "compare_pair", "fit_walk", "rule_check", "rule_data", "style_diagnosis",
    # stored results, where runs go
    "write_results", "read_results", "read_t0c_grid", "read_comparison", "git_commit", "run_tasks",
]
