"""Fitting a procedural walk to a reference: the objective, the searches, cooling, convergence.

* :class:`WalkObjective`: eq. (1)-(2), weighted joint distances relative to the root;
* the paper's searches: :func:`hill_climb` (Fig. 2) and :func:`anneal` (Fig. 3), with
  :func:`anneal_chains` (independent chains in lockstep) and :func:`anneal_schedules` (one run
  per cooling schedule, same start and seed), the cooling schedules of eq. (3)-(5)
  (:func:`temperature_schedule`), the probability-suppress constant C (:func:`calibrate_c`) and
  convergence (:func:`convergence`);
* walkfit's least-squares fit of the same residuals (:func:`fit_least_squares`), from several
  starts (:func:`fit_least_squares_multistart`);
* every search returns a :class:`FitResult`; :func:`decision_table` reads an annealing run's
  decisions back from it;
* what the model misses (:func:`diagnose`, :func:`rank_extensions`, :func:`refit`).

See ``docs/FITTING.md``.
"""
from walkfit.fitting._annealing import (
    DEFAULT_C,
    DEFAULT_ITERATIONS,
    DEFAULT_SCHEDULE,
    DEFAULT_T0,
    AnnealSettings,
    acceptance_probability,
    anneal,
    anneal_chains,
    anneal_schedules,
)
from walkfit.fitting._calibration import calibrate_c
from walkfit.fitting._convergence import DEFAULT_WINDOW, Convergence, convergence
from walkfit.fitting._decisions import decision_table
from walkfit.fitting._diagnosis import (
    AXES,
    REFIT_EVALUATIONS,
    Diagnosis,
    diagnose,
    first_order_drops,
    rank_extensions,
    refit,
    target_gap,
)
from walkfit.fitting._hill_climbing import hill_climb
from walkfit.fitting._least_squares import DEFAULT_MAX_NFEV, LeastSquaresSettings, fit_least_squares
from walkfit.fitting._multistart import DEFAULT_START_SPREAD, MultiStartResult, fit_least_squares_multistart
from walkfit.fitting._neighbours import (
    ALL_ATTRIBUTES,
    DEFAULT_NEIGHBOUR,
    NEIGHBOURS,
    all_attribute_scale,
    axis_neighbours,
    check_neighbour,
    default_steps,
    draw_moves,
    largest_component,
)
from walkfit.fitting._objective import (
    DEFAULT_WEIGHTS,
    GROUP_JOINTS,
    GROUPS,
    PENALTY,
    REACH_MODES,
    REACH_WEIGHT,
    WalkObjective,
)
from walkfit.fitting._result import FitResult, IterationInfo
from walkfit.fitting._schedules import SCHEDULES, temperature_schedule

__all__ = [
    # the objective
    "WalkObjective", "DEFAULT_WEIGHTS", "GROUPS", "GROUP_JOINTS", "PENALTY", "REACH_MODES",
    "REACH_WEIGHT",
    # the paper's searches and their parts
    "hill_climb", "anneal", "anneal_chains", "anneal_schedules", "AnnealSettings",
    "acceptance_probability", "DEFAULT_C", "DEFAULT_ITERATIONS", "DEFAULT_SCHEDULE", "DEFAULT_T0",
    "SCHEDULES", "temperature_schedule", "calibrate_c", "Convergence", "convergence",
    "DEFAULT_WINDOW", "ALL_ATTRIBUTES", "DEFAULT_NEIGHBOUR", "NEIGHBOURS", "all_attribute_scale",
    "axis_neighbours", "check_neighbour", "default_steps", "draw_moves", "largest_component",
    # least squares
    "fit_least_squares", "LeastSquaresSettings", "DEFAULT_MAX_NFEV", "fit_least_squares_multistart",
    "MultiStartResult", "DEFAULT_START_SPREAD",
    # results
    "FitResult", "IterationInfo", "decision_table",
    # what the model misses
    "AXES", "REFIT_EVALUATIONS", "Diagnosis", "diagnose", "first_order_drops", "rank_extensions",
    "refit", "target_gap",
]
