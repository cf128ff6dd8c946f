"""Directing a fitted walk, measured: the adapted walk and its baselines against a real recording.

For an ordered pair of one performer's recordings (source, target) and a walk model, the source
is fitted, its fit directed (:func:`walkfit.directing.adapt_walk`) to the target's measured
speed, and the result compared with the target recording (eq. 1-2, root relative, frame by frame
in real time) next to four baselines for the same request:

``adapted``
    the source's fit directed by the gait rule;
``(a) resampled recording``
    the source recording edited at the signal level: its cycle resampled in time to the
    request's timing, its forward travel scaled to the request's step
    (:func:`walkfit.directing.resampled_recording`);
``(b) default directed``
    the default attributes (every extension neutral) directed by the same rule, on the same
    timing (the default walk's own step taken as the source's);
``(c) carried unchanged``
    the source's fitted vector as it is, on the request's timing;
``(d) target refitted``
    the floor: the target fitted on its own timing, with the same search.

Two requests: ``'speed'``, the target's speed alone (the rule sets the step and the cadence; the
rule is then the one measured without the pair's performer: leave-one-performer-out), and
``'speed+step'``, the target's speed and step (so its cadence: the timing is the target's, up to
the rule's split of the step into phases). ``scripts/adaptation_table.py`` prints the table of
``docs/RESULTS.md``; ``walkfit adapt SOURCE --to TARGET`` one pair.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from walkfit._validation import check_instance, check_integer, check_option
from walkfit.directing._adaptation import (
    DEFAULT_RULE,
    Gait,
    WalkRequest,
    adapt_walk,
    adapted_objective,
    fit_gait_rule,
    positions_objective,
    resampled_recording,
    walk_gait,
)
from walkfit.fitting import WalkObjective, fit_least_squares
from walkfit.fitting._diagnosis import diagnose
from walkfit.mocap._reference import ReferenceWalk
from walkfit.walk._attributes import DEFAULT_PHASE_FRAMES
from walkfit.walk._extensions import KEPT_EXTENSIONS, PAPER_MODEL, ModelSpec

#: The same-performer recordings of the CMU folder: subject 07 (normal, slow, brisk) and subject
#: 08 (normal, slow, exaggerated stride).
SAME_PERFORMER_CLIPS: tuple = ("07_01", "07_05", "07_12", "08_01", "08_04", "08_07")
#: The clips of the aim (speed changes); 08_07 changes style, not speed.
SPEED_CLIPS: tuple = ("07_01", "07_05", "07_12", "08_01", "08_04")
#: Least-squares budget of a fit, by model name (the paper's model; an extended one).
FIT_EVALUATIONS: dict = {"paper": 1500, "extended": 3000}
#: The requests measured (module docstring).
REQUESTS: tuple = ("speed", "speed+step")
#: The candidates compared, in table order.
CANDIDATES: tuple = ("adapted", "(a) resampled recording", "(b) default directed",
                     "(c) carried unchanged", "(d) target refitted")


def fit_evaluations(model: ModelSpec) -> int:
    """:data:`FIT_EVALUATIONS` for a model."""
    return FIT_EVALUATIONS["paper" if model.is_paper else "extended"]


def fit_walk(reference: ReferenceWalk, model: ModelSpec = PAPER_MODEL, *, evaluations=None,
             seed: int = 0):
    """The least-squares fit of ``model`` to ``reference`` from the default vector.

    Returns
    -------
    FitResult
    """
    check_instance(reference, "reference", ReferenceWalk)
    evaluations = fit_evaluations(model) if evaluations is None else check_integer(
        evaluations, "evaluations", min_val=2)
    objective = WalkObjective(reference, model=model)
    return fit_least_squares(objective, objective.default_vector(), max_nfev=evaluations, seed=seed)


def request_for(target: Gait, kind: str) -> WalkRequest:
    """The request that asks for the target's walk: its speed (``'speed'``), and its step too
    (``'speed+step'``)."""
    kind = check_option(kind, "request", REQUESTS)
    if kind == "speed":
        return WalkRequest(target.speed)
    return WalkRequest(target.speed, step_length=target.step_length)


def _default_gait(source: ReferenceWalk, model: ModelSpec) -> Gait:
    """The gait of the default walk on the source's skeleton: its step at the default timing."""
    x = model.default_vector(source.skeleton)
    speed = float(x[0]) * source.frame_rate / DEFAULT_PHASE_FRAMES.step_frames
    gait = walk_gait(source)
    return Gait("default", gait.performer, speed, DEFAULT_PHASE_FRAMES, gait.frame_rate,
                gait.leg_length)


@dataclass(frozen=True, eq=False)
class PairComparison:
    """One pair, one model, one request: the adapted walk and the baselines against the target.

    Attributes
    ----------
    source, target : str
    model : ModelSpec
    request_kind : str
        ``'speed'`` or ``'speed+step'``.
    adapted : walkfit.directing.AdaptedWalk
    table : pandas.DataFrame
        Index :data:`CANDIDATES`; columns ``objective`` (m^2) and the RMS per joint group (cm,
        :data:`walkfit.fitting.GROUPS` and ``'all'``).
    floor_vector : ndarray
        The target's fitted search vector (d).
    """

    source: str
    target: str
    model: ModelSpec
    request_kind: str
    adapted: object
    table: pd.DataFrame
    floor_vector: np.ndarray = None

    @property
    def ratio_to_floor(self) -> float:
        """The adapted walk's objective over the floor's (d)."""
        return float(self.table.loc["adapted", "objective"] / self.table.loc[CANDIDATES[4], "objective"])

    def as_dict(self) -> dict:
        """JSON-ready: the pair, the request, the adapted walk's timing and the table."""
        ad = self.adapted
        return {
            "source": self.source, "target": self.target, "model": self.model.name,
            "request": {"kind": self.request_kind, "speed": ad.request.speed,
                        "step_length": ad.request.step_length, "cadence": ad.request.cadence},
            "adapted": {"step_length": ad.step_length, "cadence": ad.cadence,
                        "phase_frames": list(ad.phase_frames), "stride_ratio": ad.stride_ratio,
                        "repaired": ad.repaired,
                        "moved": {k: {c: float(v) for c, v in row.items()}
                                  for k, row in ad.moved.iterrows()}},
            "ratio_to_floor": self.ratio_to_floor,
            "candidates": {name: {c: float(v) for c, v in row.items()}
                           for name, row in self.table.iterrows()},
        }


def compare_pair(source: ReferenceWalk, target: ReferenceWalk, model: ModelSpec = PAPER_MODEL, *,
                 request: str | WalkRequest = "speed", rule=None, source_fit=None, target_fit=None,
                 seed: int = 0) -> PairComparison:
    """The adapted walk and the baselines (module docstring) for one pair, model and request.

    Parameters
    ----------
    source, target : ReferenceWalk
    model : ModelSpec
    request : {'speed', 'speed+step'} or WalkRequest
        Which request asks for the target's walk (:func:`request_for`), or one given.
    rule : GaitRule, optional
        Default :data:`walkfit.directing.DEFAULT_RULE` (measured on every speed clip, the
        pair's included); for a fair ``'speed'`` request pass the rule measured without the
        pair's performer (:func:`leave_one_out_rules`).
    source_fit, target_fit : FitResult, optional
        Fits of ``model`` to source and target (default :func:`fit_walk` with ``seed``).
    seed : int

    Returns
    -------
    PairComparison
    """
    check_instance(source, "source", ReferenceWalk)
    check_instance(target, "target", ReferenceWalk)
    rule = DEFAULT_RULE if rule is None else rule
    target_gait = walk_gait(target)
    if isinstance(request, WalkRequest):
        wanted, kind = request, "given"
    else:
        wanted, kind = request_for(target_gait, request), request
    source_fit = fit_walk(source, model, seed=seed) if source_fit is None else source_fit
    target_fit = fit_walk(target, model, seed=seed) if target_fit is None else target_fit
    adapted = adapt_walk(source_fit.x, wanted, source, model=model, rule=rule,
                         skeleton=target.skeleton)
    objective = adapted_objective(adapted, target)
    rows = {"adapted": _scored(objective, adapted.vector)}
    recording = resampled_recording(source, adapted.phase_frames, adapted.step_length)
    value, rms = positions_objective(target, recording, objective.frames, objective.weights)
    rows[CANDIDATES[1]] = {"objective": value, **rms.to_dict()}
    default = adapt_walk(model.default_vector(source.skeleton), wanted, _default_gait(source, model),
                         model=model, rule=rule, skeleton=target.skeleton)
    rows[CANDIDATES[2]] = _scored(adapted_objective(default, target), default.vector)
    rows[CANDIDATES[3]] = _scored(objective, source_fit.x)
    floor = WalkObjective(target, model=model)
    rows[CANDIDATES[4]] = _scored(floor, target_fit.x)
    table = pd.DataFrame.from_dict(rows, orient="index").loc[list(CANDIDATES)]
    table.index.name = "candidate"
    return PairComparison(source.name, target.name, model, kind, adapted, table, target_fit.x)


def _scored(objective: WalkObjective, x) -> dict:
    x = np.clip(x, objective.lower, objective.upper)
    return {"objective": float(objective(x)), **objective.rms_cm(x).to_dict()}


def leave_one_out_rules(references) -> dict:
    """The gait rule measured without each performer, by performer (walks of one performer's
    speed series: :data:`SPEED_CLIPS` among ``references``)."""
    gaits = [walk_gait(r) for r in references if r.name in SPEED_CLIPS]
    return {p: fit_gait_rule(gaits, exclude_performer=p) for p in sorted({g.performer for g in gaits})}


#: The models measured: the paper's and every kept extension.
MODELS: tuple = (PAPER_MODEL, ModelSpec(KEPT_EXTENSIONS))


def adaptation_table(references, models=MODELS, *, requests=REQUESTS,
                     seed: int = 0) -> tuple:
    """Every ordered same-performer pair among ``references``, for each model and request.

    Parameters
    ----------
    references : sequence of ReferenceWalk
        E.g. the :data:`SAME_PERFORMER_CLIPS`.
    models : sequence of ModelSpec
    requests : sequence of str
        Of :data:`REQUESTS`.
    seed : int
        Seed of the fits.

    Returns
    -------
    summary : pandas.DataFrame
        One row per (model, request, source, target): each candidate's objective, the adapted
        walk's ratio to the floor, whether it beats (a) and (c), its cadence and the target's.
    details : list of PairComparison
    """
    refs = {r.name: r for r in references}
    rules = leave_one_out_rules(references)
    details, rows = [], []
    for model in models:
        fits = {name: fit_walk(ref, model, seed=seed) for name, ref in refs.items()}
        for kind in requests:
            for s, source in refs.items():
                for t, target in refs.items():
                    performer = walk_gait(source).performer
                    if s == t or performer != walk_gait(target).performer:
                        continue
                    rule = rules.get(performer, DEFAULT_RULE) if kind == "speed" else DEFAULT_RULE
                    pair = compare_pair(source, target, model, request=kind, rule=rule,
                                        source_fit=fits[s], target_fit=fits[t])
                    details.append(pair)
                    objective = pair.table["objective"]
                    rows.append({
                        "model": model.name, "request": kind, "source": s, "target": t,
                        **{name: float(objective[name]) for name in CANDIDATES},
                        "adapted / floor": pair.ratio_to_floor,
                        "below (a)": bool(objective["adapted"] < objective[CANDIDATES[1]]),
                        "below (c)": bool(objective["adapted"] < objective[CANDIDATES[3]]),
                        "cadence": pair.adapted.cadence, "target cadence": walk_gait(target).cadence,
                    })
    return pd.DataFrame(rows), details


def rule_data(references) -> pd.DataFrame:
    """The gaits the rule is measured on: per clip, its speed and step in leg lengths and timing.

    Returns
    -------
    pandas.DataFrame
        Index: the clip; columns ``performer``, ``speed`` (m/s), ``leg_length`` (m),
        ``froude_speed``, ``step_length`` (m per step), ``relative_step`` (leg lengths),
        ``cadence`` (steps/min), ``double_support`` (share of a step).
    """
    rows = {}
    for ref in references:
        g = walk_gait(ref)
        rows[g.name] = {"performer": g.performer, "speed": g.speed, "leg_length": g.leg_length,
                        "froude_speed": g.froude_speed, "step_length": g.step_length,
                        "relative_step": g.relative_step, "cadence": g.cadence,
                        "double_support": g.double_support}
    table = pd.DataFrame.from_dict(rows, orient="index")
    table.index.name = "clip"
    return table


def rule_check(references) -> pd.DataFrame:
    """The gait rule checked leave-one-performer-out on every ordered same-performer pair.

    For each pair of :data:`SPEED_CLIPS` among ``references``, the rule measured without the
    pair's performer predicts the target's step and cadence from the source's gait and the
    target's speed; the table gives them next to the measured ones.

    Returns
    -------
    pandas.DataFrame
        Columns ``source``, ``target``, ``stride_exponent`` (of the rule used), ``step``,
        ``predicted step`` (m), ``step error %``, ``cadence``, ``predicted cadence``
        (steps/min), ``cadence error %``, ``double support``, ``predicted double support``,
        and ``carried cadence error %`` (the source's cadence kept).
    """
    gaits = [walk_gait(r) for r in references if r.name in SPEED_CLIPS]
    rules = {p: fit_gait_rule(gaits, exclude_performer=p) for p in {g.performer for g in gaits}}
    rows = []
    for s in gaits:
        for t in gaits:
            if s is t or s.performer != t.performer:
                continue
            rule = rules[s.performer]
            step = rule.step_length(s, t.speed, t.leg_length)
            cadence = 60.0 * t.speed / step
            rows.append({"source": s.name, "target": t.name,
                         "stride_exponent": rule.stride_exponent,
                         "step": t.step_length, "predicted step": step,
                         "step error %": 100 * (step / t.step_length - 1),
                         "cadence": t.cadence, "predicted cadence": cadence,
                         "cadence error %": 100 * (cadence / t.cadence - 1),
                         "double support": t.double_support,
                         "predicted double support": rule.double_support(s, t.speed, t.leg_length),
                         "carried cadence error %": 100 * (s.cadence / t.cadence - 1)})
    return pd.DataFrame(rows)


def style_diagnosis(pair: PairComparison, target: ReferenceWalk) -> pd.DataFrame:
    """What the adapted walk misses against the target, next to what the floor misses.

    :func:`walkfit.fitting.diagnose` of both: per joint group, the RMS split into a constant
    offset and a varying part (cm). Where the adapted walk's error is much above the floor's,
    the target's walk differs from the source's in a way the rule does not carry.

    Returns
    -------
    pandas.DataFrame
        Index: the groups and ``'all'``; columns ``adapted rms``, ``adapted constant``,
        ``adapted varying``, ``floor rms``, ``floor constant``, ``floor varying`` (cm).
    """
    from dataclasses import replace


    check_instance(pair, "pair", PairComparison)
    ad = pair.adapted
    adapted = diagnose(replace(target, phase_frames=ad.phase_frames), ad.full_vector).group_table()
    floor_x = pair.floor_vector
    floor = diagnose(target, pair.model.full_vector(floor_x)).group_table()
    columns = ["rms", "constant", "varying"]
    out = pd.concat([adapted[columns].add_prefix("adapted "), floor[columns].add_prefix("floor ")],
                    axis=1)
    return out


__all__ = ["CANDIDATES", "FIT_EVALUATIONS", "MODELS", "REQUESTS", "SAME_PERFORMER_CLIPS", "SPEED_CLIPS",
           "PairComparison", "adaptation_table", "compare_pair", "fit_evaluations", "fit_walk",
           "leave_one_out_rules", "request_for", "rule_check", "rule_data", "style_diagnosis"]
