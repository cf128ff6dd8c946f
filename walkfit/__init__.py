"""walkfit: fit a procedural walk to motion capture by hill climbing and simulated annealing.

A teaching and exploration reproduction of Liang & Li, "Enhancing Procedural Animation with
Motion Capture Data". The package is in layers, each a subpackage with its public names in its
``__all__`` (``docs/ARCHITECTURE.md`` lists them):

* :mod:`walkfit.walk`: the skeleton, the 13 walk attributes, the walk model and its generator;
* :mod:`walkfit.mocap`: motion capture files, clips, the reference walk a fit aims at;
* :mod:`walkfit.fitting`: the objective, hill climbing, simulated annealing, least squares;
* :mod:`walkfit.directing`: a fitted walk at a new speed and stride, walks of many steps;
* :mod:`walkfit.experiments`: Table 2, the figures' runs, other optimisers, the race;
* :mod:`walkfit.plotting`: every figure (plotly);
* :mod:`walkfit.cli`: the ``walkfit`` command.

The names most scripts need are here at the top, loaded when first used:

>>> import walkfit
>>> reference = walkfit.resolve_clip("synthetic")
>>> objective = walkfit.WalkObjective(reference)
>>> x0 = objective.default_vector()
>>> result = walkfit.hill_climb(objective, x0, max_iterations=2)
>>> bool(result.fun <= objective(x0))
True
"""
import importlib

__version__ = "0.1.0"

#: The top level's names and the subpackage each comes from.
_HOMES = {
    "WalkAttributes": "walk", "generate_cycle": "walk", "walk_cycle": "walk", "ModelSpec": "walk",
    "PAPER_MODEL": "walk",
    "Motion": "mocap", "ReferenceWalk": "mocap", "load_motion": "mocap", "save_motion": "mocap",
    "load_reference": "mocap", "resolve_clip": "mocap",
    "WalkObjective": "fitting", "hill_climb": "fitting", "anneal": "fitting",
    "anneal_schedules": "fitting", "fit_least_squares": "fitting", "temperature_schedule": "fitting",
    "convergence": "fitting", "FitResult": "fitting",
    "WalkRequest": "directing", "adapt_walk": "directing",
    "run_table2": "experiments",
    "WalkfitError": "errors",
}
__all__ = sorted(_HOMES)


def __getattr__(name):
    if name in _HOMES:
        value = getattr(importlib.import_module(f"walkfit.{_HOMES[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'walkfit' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
