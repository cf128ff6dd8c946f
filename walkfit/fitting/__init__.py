"""Fitting a procedural walk to a reference: objective, searches, schedules, convergence.

Public API (see ``docs/FITTING.md``): :func:`temperature_schedule`, :func:`hill_climb`,
:func:`anneal`, :func:`anneal_chains`, :func:`calibrate_c`, :func:`convergence`,
:class:`FitResult`, :class:`IterationInfo`, :class:`Convergence`.
"""
from walkfit.fitting.annealing import anneal, anneal_chains
from walkfit.fitting.calibration import calibrate_c
from walkfit.fitting.convergence import Convergence, convergence
from walkfit.fitting.hill_climbing import hill_climb
from walkfit.fitting.result import FitResult, IterationInfo
from walkfit.fitting.schedules import SCHEDULES, temperature_schedule

__all__ = [
    "SCHEDULES", "Convergence", "FitResult", "IterationInfo", "anneal", "anneal_chains",
    "calibrate_c", "convergence", "hill_climb", "temperature_schedule",
]
