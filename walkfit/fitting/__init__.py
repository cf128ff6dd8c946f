"""Fitting a procedural walk to a reference: objective, searches, schedules, convergence.

Public API (see ``docs/FITTING.md``): :class:`WalkObjective`, :func:`synthetic_reference`,
:func:`temperature_schedule`, :func:`hill_climb`, :func:`anneal`, :func:`anneal_chains`,
:func:`anneal_schedules` (one run per cooling schedule, same start and seed, batched),
:func:`fit_least_squares` (the least-squares fit of the residuals), :func:`calibrate_c`,
:func:`convergence`,
:class:`FitResult`, :class:`IterationInfo`, :class:`Convergence`, :func:`decision_table` (an
annealing run's decisions read back from its result).
"""
from walkfit.fitting.annealing import anneal, anneal_chains, anneal_schedules
from walkfit.fitting.calibration import calibrate_c
from walkfit.fitting.convergence import Convergence, convergence
from walkfit.fitting.decisions import decision_table
from walkfit.fitting.hill_climbing import hill_climb
from walkfit.fitting.least_squares import fit_least_squares
from walkfit.fitting.objective import (
    DEFAULT_WEIGHTS,
    GROUPS,
    PENALTY,
    REACH_MODES,
    REACH_WEIGHT,
    WalkObjective,
)
from walkfit.fitting.result import FitResult, IterationInfo
from walkfit.fitting.schedules import SCHEDULES, temperature_schedule
from walkfit.fitting.synthetic import random_hidden_vector, synthetic_reference

__all__ = [
    "DEFAULT_WEIGHTS", "GROUPS", "PENALTY", "REACH_MODES", "REACH_WEIGHT", "SCHEDULES",
    "Convergence", "FitResult", "IterationInfo", "WalkObjective", "anneal", "anneal_chains",
    "anneal_schedules",
    "calibrate_c", "convergence", "decision_table", "fit_least_squares", "hill_climb",
    "random_hidden_vector", "synthetic_reference", "temperature_schedule",
]
