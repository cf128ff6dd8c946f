"""Directing a fitted walk: ask it for a new speed and stride (the gait rule measured on the CMU
walks), and walk it for many steps along a line, checked for sliding, the ground and the swing.

* :func:`adapt_walk` (a :class:`WalkRequest` to an :class:`AdaptedWalk`), the gait rule
  (:func:`walk_gait`, :func:`fit_gait_rule`, :data:`DEFAULT_RULE`);
* :func:`walk_many_steps` and :func:`directed_walk` (a :class:`ManyStepWalk`), :func:`check_walk`.
"""
from walkfit.directing._adaptation import (
    DEFAULT_RULE,
    SPEED_RANGE,
    STEP_RANGE,
    AdaptedWalk,
    Gait,
    GaitRule,
    WalkRequest,
    adapt_walk,
    adapted_objective,
    fit_gait_rule,
    resampled_recording,
    walk_gait,
)
from walkfit.directing._many_steps import (
    ManyStepWalk,
    WalkChecks,
    check_walk,
    clean_swing,
    cleaning_checks,
    directed_walk,
    directed_walk_checks,
    nearest_recording,
    performer_recordings,
    repeated_cycle,
    walk_many_steps,
)

__all__ = [
    "DEFAULT_RULE", "SPEED_RANGE", "STEP_RANGE", "AdaptedWalk", "Gait", "GaitRule", "WalkRequest",
    "adapt_walk", "adapted_objective", "fit_gait_rule", "resampled_recording", "walk_gait",
    "ManyStepWalk", "WalkChecks", "check_walk", "clean_swing", "cleaning_checks", "directed_walk",
    "directed_walk_checks", "nearest_recording", "performer_recordings", "repeated_cycle",
    "walk_many_steps",
]
