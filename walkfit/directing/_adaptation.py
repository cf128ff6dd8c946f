"""Directing a fitted walk: the performer's style carried to a new speed and stride.

A fit (:mod:`walkfit.fitting`) gives the attribute vector of one recorded walk at one speed. This
module turns it into the vector of the same performer walking at another speed, by a **gait rule**
measured from the CMU walking clips (:class:`GaitRule`, :func:`fit_gait_rule`):

* speeds are compared in leg lengths, as Froude numbers: ``v_hat = v / sqrt(g L)``, L the leg
  length (thigh + shank);
* the **step** (the distance the walker travels per step, ``speed / step rate``) in leg lengths
  follows a power law of ``v_hat`` with one exponent shared by everyone and one factor per
  performer: ``step / L = a_performer * v_hat ** stride_exponent``. The adaptation keeps the
  source's factor (its performer's own stride) and moves along the law, so the new step is the
  source's times ``(v_hat' / v_hat) ** stride_exponent``; the step rate (cadence) is then the
  speed divided by the step;
* the share of a step spent in double support (phase 2, ``n2 / (n1 + n2 + n3)``) falls with speed,
  linearly in ``v_hat`` with a shared slope; phases 1 and 3 keep the source's ratio.

What moves in the vector, and why (``docs/RESULTS.md``, "Directing the walk"):

* ``step_length`` scales with the step, by ``k = step' / step`` (in leg lengths);
* the leg angles ``forward_angle`` and ``backward_angle`` change so that the other leg keeps the
  reach it had at K2 and K3 (:func:`_kept_reach_angle`): a longer step puts the hip further ahead
  of the rear foot. Copying a longer step alone leaves the legs at their old angles with the feet
  further apart, and the front leg cannot reach (the walk's reach rule,
  ``docs/WALK_GENERATOR.md``, "Unreachable attributes"). The extension ``crossing_lead`` (the hip's
  lead at K1) keeps its share of the step: its sine scales by ``k``;
* where the walk so made still needs a leg clamped at some frame (a fitted vector often lies at
  the edge of reach between the frames its fit sampled), it is replaced by the nearest walk that
  reaches everywhere (:func:`_reachable`, a short least-squares fit to its own poses);
* the control points' forward (z) offsets scale by ``k``: the swing ankle's curve stretches with
  the step; their heights stay;
* the phase frames (n1, n2, n3) come from the new cadence and double-support share.

Everything else is the performer's style and stays: step height, arm waving angle, ease exponent,
the control points' heights, and every other extension (arm lag, torso lean and sway, pelvis sway,
arm asymmetry, elbow flexion). When the walk is put on another skeleton, lengths scale with the
leg length.

The baselines a directed walk is measured against (``scripts/adaptation_table.py``) use
:func:`resampled_recording` (the source recording edited at the signal level) and
:func:`positions_objective` (eq. 1-2 between two recordings).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from walkfit._validation import check_array, check_bool, check_instance, check_integer, check_scalar
from walkfit.errors import InputError
from walkfit.fitting import fit_least_squares
from walkfit.fitting._objective import DEFAULT_WEIGHTS, GROUP_JOINTS, GROUPS, WalkObjective
from walkfit.mocap._reference import ReferenceWalk
from walkfit.walk._attributes import PhaseFrames
from walkfit.walk._extensions import PAPER_MODEL, ModelSpec
from walkfit.walk._generator import generate_positions
from walkfit.walk._skeleton import Skeleton, limb_lengths
from walkfit.walk._walk_model import stance_reach

#: Standard gravity (m/s^2), for Froude-normalised speeds.
GRAVITY = 9.81
#: The walking speeds a request may ask for (m/s): slower than a stroll is standing, faster than
#: this is running (walk-run transition near v_hat = 0.7, about 2 m/s for a 0.85 m leg).
SPEED_RANGE = (0.3, 3.0)
#: Steps a request may ask for (m per step).
STEP_RANGE = (0.2, 2.0)
#: Cadences a request may ask for (steps per minute).
CADENCE_RANGE = (40.0, 200.0)
#: The double-support share of a step is kept inside this interval.
DOUBLE_SUPPORT_RANGE = (0.05, 0.45)
#: The largest leg angle the rule asks for (deg).
MAX_LEG_ANGLE = 60.0
#: Components whose value is a forward (z) length: they scale with the step.
FORWARD_LENGTHS = ("step_length", "land_z", "lift_z", "peak1_z", "peak2_z")
#: Components that are leg angles in the sagittal plane: their sines scale with the step.
LEG_ANGLES = ("forward_angle", "backward_angle", "crossing_lead")
#: Components that are lengths (m) but not forward ones: they scale with the leg length only.
OTHER_LENGTHS = ("step_height", "land_y", "lift_y", "peak1_y", "peak2_y", "pelvis_sway_cos",
                 "pelvis_sway_sin")


# ---------------------------------------------------------------------------------------------
# The request
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class WalkRequest:
    """What the directed walk should do: a speed, and optionally its step or its cadence.

    Parameters
    ----------
    speed : float
        Walking speed, m/s, in :data:`SPEED_RANGE`.
    step_length : float, optional
        Distance travelled per step (m), in :data:`STEP_RANGE` (default: from the gait rule).
    cadence : float, optional
        Steps per minute, in :data:`CADENCE_RANGE` (default: from the gait rule). Give at most
        one of ``step_length`` and ``cadence``: with the speed either fixes the other.

    Examples
    --------
    >>> round(WalkRequest(1.4, step_length=0.7).cadence_from_step, 6)
    120.0
    >>> WalkRequest(5.0)
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: speed = 5.0 is outside [0.3, 3] m/s
    """

    speed: float
    step_length: float | None = None
    cadence: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "speed", check_scalar(self.speed, "speed", min_val=SPEED_RANGE[0],
                                                       max_val=SPEED_RANGE[1], unit="m/s"))
        if self.step_length is not None and self.cadence is not None:
            raise InputError(f"give step_length or cadence, not both (got step_length = "
                             f"{self.step_length!r} m and cadence = {self.cadence!r} steps/min): "
                             f"with the speed, either fixes the other")
        if self.step_length is not None:
            object.__setattr__(self, "step_length", check_scalar(
                self.step_length, "step_length", min_val=STEP_RANGE[0], max_val=STEP_RANGE[1],
                unit="m per step"))
        if self.cadence is not None:
            object.__setattr__(self, "cadence", check_scalar(
                self.cadence, "cadence", min_val=CADENCE_RANGE[0], max_val=CADENCE_RANGE[1],
                unit="steps/min"))

    @property
    def cadence_from_step(self) -> float | None:
        """Steps per minute implied by ``speed`` and ``step_length`` (None without a step length)."""
        return None if self.step_length is None else 60.0 * self.speed / self.step_length


# ---------------------------------------------------------------------------------------------
# A walk's gait, measured
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Gait:
    """The gait of one walk: its speed, step, timing and leg length.

    Attributes
    ----------
    name : str
        The walk's name (``'07_01'``).
    performer : str
        The performer: a CMU trial's subject (``'07'`` for ``'07_01'``), else the name.
    speed : float
        m/s: the root's horizontal travel over the cycle divided by its duration
        (as :func:`walkfit.mocap.measure_gait` measures it).
    phase_frames : PhaseFrames
    frame_rate : float
    leg_length : float
        L = thigh + shank, m.
    """

    name: str
    performer: str
    speed: float
    phase_frames: PhaseFrames
    frame_rate: float
    leg_length: float

    @property
    def step_seconds(self) -> float:
        """Duration of one step (s)."""
        return self.phase_frames.step_frames / self.frame_rate

    @property
    def step_length(self) -> float:
        """Distance travelled per step (m): speed times the step's duration."""
        return self.speed * self.step_seconds

    @property
    def cadence(self) -> float:
        """Steps per minute."""
        return 60.0 / self.step_seconds

    @property
    def froude_speed(self) -> float:
        """``v / sqrt(g L)``: the speed in leg lengths (dimensionless)."""
        return self.speed / math.sqrt(GRAVITY * self.leg_length)

    @property
    def relative_step(self) -> float:
        """The step in leg lengths."""
        return self.step_length / self.leg_length

    @property
    def double_support(self) -> float:
        """The share of a step in double support, ``n2 / (n1 + n2 + n3)``."""
        return self.phase_frames.n2 / self.phase_frames.step_frames


def performer_of(name: str) -> str:
    """The performer of a walk: the subject of a CMU trial name, else the name itself.

    Examples
    --------
    >>> performer_of("07_12"), performer_of("cmu:08_01"), performer_of("mine")
    ('07', '08', 'mine')
    """
    match = re.fullmatch(r"(?:cmu:)?(\d+)_\d+", str(name))
    return match.group(1) if match else str(name)


def walk_gait(reference: ReferenceWalk) -> Gait:
    """The gait of a reference walk (:class:`Gait`), measured on its cycle.

    Raises
    ------
    InputError
        When the cycle's root does not travel forward (no speed to measure).

    Examples
    --------
    >>> from walkfit.mocap import synthetic_reference
    >>> g = walk_gait(synthetic_reference(seed=0))
    >>> bool(abs(g.step_length / synthetic_reference(seed=0).hidden_vector[0] - 1) < 0.01)
    True
    """
    check_instance(reference, "reference", ReferenceWalk)
    root = reference.positions[:, reference.skeleton.index("HumanoidRoot")]
    travel = root[-1] - root[0]
    seconds = (reference.n_frames - 1) / reference.frame_rate
    speed = float(math.hypot(travel[0], travel[2]) / seconds) if seconds > 0 else 0.0
    if not speed > 0:
        raise InputError(f"reference {reference.name!r}: its root does not travel over the cycle; "
                         f"no walking speed to measure")
    return Gait(reference.name, performer_of(reference.name), speed, reference.phase_frames,
                float(reference.frame_rate), limb_lengths(reference.skeleton).leg_length)


# ---------------------------------------------------------------------------------------------
# The gait rule
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class GaitRule:
    """How the step and the timing change with speed (see the module docstring).

    Attributes
    ----------
    stride_exponent : float
        ``step / L = a_performer * v_hat ** stride_exponent``.
    double_support_slope : float
        Change of the double-support share per unit of ``v_hat``.
    clips : tuple of str
        The walks it was measured on.
    """

    stride_exponent: float
    double_support_slope: float
    clips: tuple = ()

    def step_length(self, source: Gait, speed: float, leg_length: float) -> float:
        """The step (m) of the source's performer at ``speed`` with leg length ``leg_length``."""
        froude = speed / math.sqrt(GRAVITY * leg_length)
        return leg_length * source.relative_step * (froude / source.froude_speed) ** self.stride_exponent

    def double_support(self, source: Gait, speed: float, leg_length: float) -> float:
        """The double-support share of a step at ``speed`` (clipped to :data:`DOUBLE_SUPPORT_RANGE`)."""
        froude = speed / math.sqrt(GRAVITY * leg_length)
        share = source.double_support + self.double_support_slope * (froude - source.froude_speed)
        return float(np.clip(share, *DOUBLE_SUPPORT_RANGE))


def fit_gait_rule(gaits, exclude_performer: str | None = None) -> GaitRule:
    """The gait rule measured on walks: least squares with one intercept per performer.

    ``log(step / L) = log a_p + stride_exponent * log v_hat`` and
    ``double_support = b_p + double_support_slope * v_hat``, each fitted with a free intercept per
    performer, so that only the differences between one performer's own walks set the shared
    slope (performers differ in style: a long-striding walker is not a fast one).

    Parameters
    ----------
    gaits : sequence of Gait
        At least one performer with two walks at different speeds.
    exclude_performer : str, optional
        Leave this performer's walks out (the leave-one-performer-out check).

    Returns
    -------
    GaitRule

    Examples
    --------
    >>> pf = PhaseFrames(22, 17, 26)
    >>> walks = [Gait(f"{p}_{i}", p, v, pf, 120.0, 0.8)
    ...          for p in ("01", "02") for i, v in ((1, 1.0), (2, 1.5))]
    >>> round(fit_gait_rule(walks).stride_exponent, 6)      # same timing: the step grows as v
    1.0
    """
    chosen = [g for g in gaits if exclude_performer is None or g.performer != exclude_performer]
    for g in chosen:
        check_instance(g, "gaits[...]", Gait)
    performers = sorted({g.performer for g in chosen})
    usable = [p for p in performers
              if len({round(g.froude_speed, 9) for g in chosen if g.performer == p}) > 1]
    if not usable:
        raise InputError(f"fit_gait_rule: no performer with two walks at different speeds among "
                         f"{[g.name for g in chosen]}")
    rows = [g for g in chosen if g.performer in usable]
    design = np.zeros((len(rows), len(usable) + 1))
    for i, g in enumerate(rows):
        design[i, usable.index(g.performer)] = 1.0
    design[:, -1] = [math.log(g.froude_speed) for g in rows]
    stride = np.linalg.lstsq(design, [math.log(g.relative_step) for g in rows], rcond=None)[0][-1]
    design[:, -1] = [g.froude_speed for g in rows]
    support = np.linalg.lstsq(design, [g.double_support for g in rows], rcond=None)[0][-1]
    return GaitRule(float(stride), float(support), tuple(g.name for g in rows))


# ---------------------------------------------------------------------------------------------
# The adaptation
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class AdaptedWalk:
    """A fitted walk directed to a request: the vector and timing to generate it with.

    Attributes
    ----------
    vector : ndarray, shape (model.dim,)
        The adapted search vector of ``model``.
    model : ModelSpec
    phase_frames : PhaseFrames
        The timing of the requested cadence.
    skeleton : Skeleton
        The skeleton it walks on.
    frame_rate : float
    request : WalkRequest
    source : Gait
        The gait of the walk it was fitted on.
    step_length : float
        Travel per step (m) of the adapted walk: the request's or the rule's.
    stride_ratio : float
        k: the step in leg lengths over the source's.
    repaired : bool
        Whether the rule's walk needed a clamp somewhere and was replaced by the nearest
        reachable walk (:func:`_reachable`).
    moved : pandas.DataFrame
        Index: the components that changed; columns ``before`` (the fitted vector's), ``rule``
        (moved by the rule) and ``after`` (the adapted vector's: the rule's, or the reach
        repair's where ``repaired``).
    """

    vector: np.ndarray
    model: ModelSpec
    phase_frames: PhaseFrames
    skeleton: Skeleton
    frame_rate: float
    request: WalkRequest
    source: Gait
    step_length: float
    stride_ratio: float
    repaired: bool
    moved: pd.DataFrame = field(repr=False)

    @property
    def full_vector(self) -> np.ndarray:
        """The vector the generator takes: (14,) for the paper's model, (14 + E,) otherwise."""
        return self.model.full_vector(self.vector)

    @property
    def cadence(self) -> float:
        """Steps per minute of the generated walk (from its whole frames)."""
        return 60.0 * self.frame_rate / self.phase_frames.step_frames

    @property
    def speed(self) -> float:
        """The generated walk's speed (m/s): its step length attribute per step duration (the
        request's speed times the source fit's ratio of that attribute to its travel per step,
        unless ``adapt_walk(..., exact_speed=True)``)."""
        return float(self.full_vector[0]) * self.frame_rate / self.phase_frames.step_frames

    def positions(self, frames=None) -> np.ndarray:
        """World joint positions of the adapted cycle, shape (F, 21, 3)."""
        positions, _ = generate_positions(self.full_vector, self.phase_frames, self.skeleton,
                                          frames=frames)
        return positions


def _phase_frames(step_frames: float, double_support: float, source: PhaseFrames) -> PhaseFrames:
    total = max(int(round(step_frames)), 6)
    n2 = min(max(int(round(double_support * total)), 2), total - 4)
    single = total - n2
    n1 = min(max(int(round(single * source.n1 / (source.n1 + source.n3))), 2), single - 2)
    return PhaseFrames(n1, n2, single - n1)


def _kept_reach_angle(angle: float, step: float, new_step: float, reach: float) -> float:
    """The leg angle (deg) at ``new_step`` that keeps the other leg's reach it had at ``step``.

    At K2 the hip is ``reach`` from the rear ankle at ``angle`` from the vertical, and the front
    ankle is ``step`` ahead of the rear one, both at ankle height; their distance ``D`` obeys
    ``D^2 = step^2 - 2 step reach sin(angle) + reach^2`` (the same holds at K3 with the legs'
    roles exchanged). Keeping ``D`` at the new step gives
    ``sin(angle') = (step'^2 + reach^2 - D^2) / (2 step' reach)``.
    """
    sine = math.sin(math.radians(angle))
    distance_sq = step * step - 2 * step * reach * sine + reach * reach
    new_sine = (new_step * new_step + reach * reach - distance_sq) / (2 * new_step * reach)
    limit = math.sin(math.radians(MAX_LEG_ANGLE))
    return math.degrees(math.asin(float(np.clip(new_sine, -limit, limit))))


def _scaled(values: np.ndarray, names, k: float, size: float, reach: float) -> np.ndarray:
    """The components the rule moves, moved: step ratio ``k``, leg-length ratio ``size``."""
    out = values.copy()
    step = values[0] * size
    for i, name in enumerate(names):
        if name in FORWARD_LENGTHS:
            out[i] = values[i] * k * size
        elif name in OTHER_LENGTHS:
            out[i] = values[i] * size
        elif name in ("forward_angle", "backward_angle"):
            out[i] = _kept_reach_angle(values[i], step, step * k, reach)
        elif name == "crossing_lead":
            sine = math.sin(math.radians(values[i])) * k
            out[i] = math.degrees(math.asin(float(np.clip(sine, -1.0, 1.0))))
    return out


#: Evaluations of the reach repair (:func:`_reachable`): a least-squares fit, about 0.1 s.
REPAIR_EVALUATIONS = 300
#: The reach repair compares every this many frames of the cycle.
REPAIR_SAMPLING_PERIOD = 3


def _reachable(vector, model, phase_frames, skeleton, frame_rate, evaluations):
    """The nearest walk to ``vector``'s that the legs reach at every frame: (vector, repaired).

    A fitted vector often lies at the edge of reach, clamped between the frames its fit sampled
    (the objective samples every 12th frame); new timing puts other frames on the samples. When
    the walk needs a clamp anywhere, this fits the model (:func:`walkfit.fitting.fit_least_squares`,
    continuous reach) to the walk's own unclamped-target poses every
    :data:`REPAIR_SAMPLING_PERIOD` frames, from the vector: the reachable walk closest in joint
    positions.
    """

    full = model.full_vector(vector)
    positions, bad = generate_positions(full, phase_frames, skeleton)
    if not bool(bad) or evaluations == 0:
        return vector, False
    own = ReferenceWalk("directed walk", positions, skeleton, phase_frames, frame_rate, "synthetic")
    objective = WalkObjective(own, sampling_period=REPAIR_SAMPLING_PERIOD, model=model)
    lower, upper = objective.lower, objective.upper
    start = np.clip(vector, lower, upper)
    return fit_least_squares(objective, start, max_nfev=evaluations, seed=0).x, True



def adapt_walk(vector, request: WalkRequest, source, *, model: ModelSpec | None = None,
               rule: GaitRule | None = None, skeleton: Skeleton | None = None,
               repair_evaluations: int = REPAIR_EVALUATIONS, exact_speed: bool = False) -> AdaptedWalk:
    """The fitted walk ``vector`` of ``source`` directed to ``request`` by the gait rule.

    Parameters
    ----------
    vector : array_like, shape (model.dim,)
        A fitted search vector of ``model`` (the paper's 14 attributes, or with extensions).
    request : WalkRequest
    source : ReferenceWalk or Gait
        The walk the vector was fitted on (its gait is measured: :func:`walk_gait`).
    model : ModelSpec, optional
        The vector's model (default the paper's).
    rule : GaitRule, optional
        Default :data:`DEFAULT_RULE`, measured on the CMU walking clips.
    skeleton : Skeleton, optional
        The skeleton the walk is put on (default the source's; lengths scale with its leg length).
    repair_evaluations : int, default REPAIR_EVALUATIONS
        Budget of the reach repair (0: none; the walk may then need clamps).
    exact_speed : bool, default False
        The generated walk's root advances ``step_length`` (the attribute) per step, and a fit
        sets that attribute to the ankles' distance at heel strike, which in a recording is
        shorter than the distance travelled per step (the rear heel has already risen): the
        fitted 07_01 has 0.667 m against 0.738 m travelled, so by default the directed walk keeps
        that ratio and walks about 10 % slower than asked (:attr:`AdaptedWalk.speed`). True sets
        the step length attribute to the requested travel per step (the forward lengths and leg
        angles follow it), so the walk of many steps moves at the requested speed, at the cost of
        the fit's proportions.

    Returns
    -------
    AdaptedWalk

    Examples
    --------
    >>> from walkfit.mocap import synthetic_reference
    >>> ref = synthetic_reference(seed=0)
    >>> gait = walk_gait(ref)
    >>> faster = adapt_walk(ref.hidden_vector, WalkRequest(gait.speed * 1.3), ref)
    >>> faster.stride_ratio > 1, faster.cadence > gait.cadence
    (True, True)
    >>> list(faster.moved.index[:3])
    ['step_length', 'forward_angle', 'backward_angle']
    """
    model = PAPER_MODEL if model is None else check_instance(model, "model", ModelSpec)
    check_instance(request, "request", WalkRequest)
    rule = DEFAULT_RULE if rule is None else check_instance(rule, "rule", GaitRule)
    gait = source if isinstance(source, Gait) else walk_gait(source)
    if skeleton is None:
        if not isinstance(source, ReferenceWalk):
            raise InputError("adapt_walk: give skeleton= when source is a Gait")
        skeleton = source.skeleton
    check_instance(skeleton, "skeleton", Skeleton)
    x = check_array(vector, "vector", shape=(model.dim,))
    repair_evaluations = check_integer(repair_evaluations, "repair_evaluations", min_val=0)
    limbs = limb_lengths(skeleton)
    leg, reach = limbs.leg_length, stance_reach(limbs)
    step = _requested_step(request, rule, gait, leg)
    k = (step / leg) / gait.relative_step
    if check_bool(exact_speed, "exact_speed"):
        k = step / (float(x[0]) * leg / gait.leg_length)
    step_frames = gait.frame_rate * step / request.speed
    phase_frames = _phase_frames(step_frames, rule.double_support(gait, request.speed, leg),
                                 gait.phase_frames)
    by_rule = _scaled(x, model.names, k, leg / gait.leg_length, reach)
    _check_inside_box(by_rule, model, leg, request, step)
    adapted, repaired = _reachable(by_rule, model, phase_frames, skeleton, gait.frame_rate,
                                   repair_evaluations)
    return AdaptedWalk(adapted, model, phase_frames, skeleton, gait.frame_rate, request, gait,
                       float(step), float(k), repaired, _moved(x, by_rule, adapted, model.names))


def _requested_step(request: WalkRequest, rule: GaitRule, gait: Gait, leg: float) -> float:
    """The travel per step the request asks for: given, from the cadence, or by the rule."""
    if request.step_length is not None:
        return request.step_length
    if request.cadence is not None:
        return 60.0 * request.speed / request.cadence
    return rule.step_length(gait, request.speed, leg)


def _check_inside_box(by_rule: np.ndarray, model: ModelSpec, leg: float, request: WalkRequest,
                      step: float) -> None:
    """An :class:`~walkfit.errors.InputError` when the rule's vector leaves the attribute box."""
    lower, upper = model.bounds(leg)
    outside = np.flatnonzero((by_rule < lower) | (by_rule > upper))
    if outside.size:
        i = int(outside[0])
        raise InputError(
            f"adapt_walk: the request ({request.speed:g} m/s, {step:.3g} m per step) asks for "
            f"{model.names[i]} = {by_rule[i]:.4g}, outside its range [{lower[i]:.4g}, {upper[i]:.4g}] "
            f"for a leg length of {leg:.3g} m; ask for a shorter step or a lower speed")


def _moved(x: np.ndarray, by_rule: np.ndarray, adapted: np.ndarray, names) -> pd.DataFrame:
    """The components the rule or the repair changed: before, by the rule, after."""
    changed = [i for i in range(len(x))
               if not (math.isclose(adapted[i], x[i], rel_tol=1e-12, abs_tol=1e-12)
                       and math.isclose(by_rule[i], x[i], rel_tol=1e-12, abs_tol=1e-12))]
    return pd.DataFrame({"before": x[changed], "rule": by_rule[changed], "after": adapted[changed]},
                        index=pd.Index([names[i] for i in changed], name="component"))


# ---------------------------------------------------------------------------------------------
# Measuring a directed walk against a recording
# ---------------------------------------------------------------------------------------------

def adapted_objective(adapted: AdaptedWalk, target: ReferenceWalk, weights=None) -> WalkObjective:
    """The objective (eq. 1-2) of the adapted walk's model against ``target``, on its timing.

    The target recording is compared frame by frame, in real time, with a walk generated with the
    adapted phase frames on the target's skeleton (pass ``skeleton=target.skeleton`` to
    :func:`adapt_walk`), over the frames both cycles have.
    """
    check_instance(adapted, "adapted", AdaptedWalk)
    check_instance(target, "target", ReferenceWalk)
    return WalkObjective(replace(target, phase_frames=adapted.phase_frames), weights=weights,
                         model=adapted.model)


def resampled_recording(reference: ReferenceWalk, phase_frames, step_length: float) -> np.ndarray:
    """The reference's cycle edited at the signal level: stretched in time, its travel scaled.

    The signal-level foil of the paper: the recorded cycle (F frames) is resampled, linearly in
    time, to ``phase_frames.cycle_frames`` frames (the joints relative to the root as a periodic
    signal), and the root's forward travel is scaled so that it advances ``step_length`` per step.

    Parameters
    ----------
    reference : ReferenceWalk
    phase_frames : PhaseFrames
        The timing asked for.
    step_length : float
        Travel per step (m).

    Returns
    -------
    ndarray, shape (phase_frames.cycle_frames, 21, 3)

    Examples
    --------
    >>> from walkfit.mocap import synthetic_reference
    >>> ref = synthetic_reference(seed=0)
    >>> same = resampled_recording(ref, ref.phase_frames, walk_gait(ref).step_length)
    >>> bool(np.allclose(same, ref.positions))
    True
    """
    check_instance(reference, "reference", ReferenceWalk)
    phase_frames = PhaseFrames(*phase_frames)
    step_length = check_scalar(step_length, "step_length", min_val=STEP_RANGE[0],
                               max_val=STEP_RANGE[1], unit="m per step")
    gait = walk_gait(reference)
    pos = reference.positions
    root = reference.skeleton.index("HumanoidRoot")
    F, G = reference.n_frames, phase_frames.cycle_frames
    relative = pos - pos[:, root:root + 1]
    periodic = np.concatenate([relative, relative[:1]])                  # (F + 1, J, 3)
    # recorded frame i is at cycle time i / F; the new frame j at j / G
    where = np.arange(G) * F / G
    low = np.floor(where).astype(int)
    t = (where - low)[:, None, None]
    out = (1 - t) * periodic[low] + t * periodic[low + 1]
    root_track = pos[:, root]
    start = root_track[0]
    per_frame = np.array([np.interp(where, np.arange(F), root_track[:, c]) for c in range(3)]).T
    # the last recorded frame is (F - 1) / F of a cycle: extrapolate the final stretch linearly
    beyond = where > F - 1
    if beyond.any():
        slope = root_track[-1] - root_track[-2]
        per_frame[beyond] = root_track[-1] + (where[beyond] - (F - 1))[:, None] * slope
    travel = per_frame - start
    # resampled, the root covers a recorded frame's travel every G / F frames: per step of
    # G / 2 frames, F / 2 recorded frames' travel
    travel[:, 2] *= step_length / (gait.speed / reference.frame_rate * F / 2)
    return out + (start + travel)[:, None, :]


def positions_objective(target: ReferenceWalk, positions, frames, weights=None) -> tuple:
    """Eq. (1)-(2) between a recorded cycle and other positions, with per-group RMS (cm).

    Parameters
    ----------
    target : ReferenceWalk
    positions : array_like, shape (G, 21, 3)
        World positions on the target's joints (e.g. :func:`resampled_recording`).
    frames : sequence of int
        The frames compared (e.g. :attr:`WalkObjective.frames`), each below both lengths.
    weights : dict, optional
        By group (default :data:`walkfit.fitting.DEFAULT_WEIGHTS`).

    Returns
    -------
    objective : float
        m^2, every coordinate compared, root relative.
    rms_cm : pandas.Series
        As :meth:`WalkObjective.rms_cm`.
    """
    check_instance(target, "target", ReferenceWalk)
    pos = check_array(positions, "positions", shape=("frames", target.skeleton.n_joints, 3))
    frames = np.asarray(frames, dtype=np.intp)
    if frames.size == 0 or frames.max() >= min(len(pos), target.n_frames) or frames.min() < 0:
        raise InputError(f"frames must lie in [0, {min(len(pos), target.n_frames)}), got "
                         f"{frames.tolist()}")
    w = dict(DEFAULT_WEIGHTS, **(weights or {}))
    root = target.skeleton.index("HumanoidRoot")
    total, rms = 0.0, {}
    squares = []
    for group in GROUPS:
        idx = target.skeleton.indices(GROUP_JOINTS[group])
        a = pos[frames][:, idx] - pos[frames][:, root:root + 1]
        b = target.positions[frames][:, idx] - target.positions[frames][:, root:root + 1]
        sq = np.sum((a - b) ** 2, axis=-1)                                   # (K, joints)
        total += w[group] * float(sq.sum())
        rms[group] = 100.0 * math.sqrt(float(sq.mean()))
        squares.append(sq)
    rms["all"] = 100.0 * math.sqrt(float(np.concatenate(squares, axis=1).mean()))
    return total, pd.Series(rms, name="rms_cm")


#: The gait rule measured on the CMU walking clips (the BVH/AMC walks of ``../shared/mocap/cmu``
#: but the stylised 131_* and the exaggerated-stride 08_07, which changes style, not speed):
#: ``fit_gait_rule([walk_gait(r) for r in ...])``, ``python scripts/adaptation_table.py --rule``;
#: ``tests/test_adaptation.py`` measures it again.
DEFAULT_RULE = GaitRule(stride_exponent=0.2423, double_support_slope=-0.3015,
                        clips=("07_01", "07_05", "07_12", "08_01", "08_04"))

__all__ = ["GRAVITY", "DEFAULT_RULE", "AdaptedWalk", "Gait", "GaitRule", "WalkRequest",
           "adapt_walk", "adapted_objective", "fit_gait_rule", "performer_of",
           "positions_objective", "resampled_recording", "walk_gait"]
