"""A walk of many steps: N gait cycles along a straight line, and the checks that it can be walked.

:func:`walk_many_steps` repeats one generated cycle (:func:`walkfit.walk.generate_cycle`)
``cycles`` times, each one two step lengths further along +Z, so that the root walks forward in
a straight line at the walk's speed, ``2 S / cycle duration``. The result is a
:class:`ManyStepWalk`, a :class:`~walkfit.walk.WalkCycle` with every frame of every cycle
(``save_bvh`` exports it as it exports one cycle).

:func:`check_walk` measures what makes a walk of many steps walkable:

* **the stance foot does not slide**: the horizontal speed of the planted foot over its stance
  frames (the ankle while the foot is flat, from its heel strike K2 to the other foot's; the toe
  base while it rolls, up to its lift-off K3), in cm/s;
* **no foot goes below the ground**: the lowest ankle, midtarsal or toe base over every frame;
* **the swing ankle's path has no cusp and no loop**: per swing (lift-off to landing, in the
  sagittal plane), its turn at the peak (the corner where the two curves meet), its largest turn
  from one frame to the next, the largest step backwards and the number of places where the
  path crosses itself.

**Clean swings.** The paper's swing is two cubic Bézier curves whose four control points are free
attributes (Table 1). Fitted values use that freedom in three ways a walk cannot: Peak CP 1 and
Peak CP 2 point in different directions, so the curves meet at a corner at the peak (a cusp
mid-stride, where the ease stops the ankle); a control point below the ankle's standing height
drags the flat foot under the ground before it lands (the least-squares fit of 07_12, the
annealing fit of 08_07); a control point behind the one before makes the ankle go backwards (a
loop). These are properties of the paper's model, so the model stays as it is (every fit and
table is the paper's); :func:`clean_swing` moves the four control points, and nothing else, to
the nearest values that rule the three out by the convex-hull property of Bézier curves (a curve
lies inside its control polygon; its derivative is the quadratic Bézier of the differences of its
points):

1. the peak's two control points on one line through the peak, on opposite sides (one tangent:
   the bisector of the two), each keeping its length where the rules below allow;
2. every control point of the landing curve (the flat foot) at or above the ankle's standing
   height, every control point of the lift-off curve at or above the lift-off point (the rolled
   foot's toe is on the ground there and only rises as the foot flattens);
3. each curve's z moving forward throughout (its derivative, a quadratic Bézier, never
   negative: :func:`_forward_room`), so the ankle never moves back.

:func:`walk_many_steps` uses the cleaned walk unless ``clean=False``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from walkfit._validation import check_array, check_bool, check_instance, check_integer
from walkfit.mocap._cmu import WALKING_TRIALS
from walkfit.walk._attributes import WalkAttributes
from walkfit.walk._generator import WalkCycle, _cycle_input, generate_cycle
from walkfit.walk._skeleton import LOA1_JOINTS, LimbLengths, default_skeleton, limb_lengths
from walkfit.walk._walk_model import lift_off

__all__ = ["ManyStepWalk", "WalkChecks", "check_walk", "clean_swing", "cleaning_checks", "directed_walk",
           "directed_walk_checks", "nearest_recording", "performer_recordings", "repeated_cycle",
           "walk_many_steps"]

#: The joints of a foot that must stay above the ground (per side: ankle, midtarsal, toe base).
FOOT_JOINTS = tuple(LOA1_JOINTS.index(f"{side}_{joint}") for side in "lr"
                    for joint in ("ankle", "midtarsal", "toe"))


@dataclass(frozen=True, eq=False)
class ManyStepWalk(WalkCycle):
    """A walk of ``cycles`` gait cycles along +Z: a :class:`~walkfit.walk.WalkCycle` of all
    their frames.

    Attributes
    ----------
    positions : ndarray, shape (cycles * F, 21, 3)
        Every frame of every cycle, ``F = 2 (n1 + n2 + n3)`` frames a cycle.
    local_rotations, root_positions, unreachable, frame_rate, skeleton, phase_frames, attributes, extensions
        As for :class:`~walkfit.walk.WalkCycle`, over all the frames; `attributes` are the
        walk's (cleaned by :func:`clean_swing` unless asked not to).
    key_frames : dict of str to int
        The first cycle's key frames; cycle ``c``'s are ``c * F`` later.
    cycles : int
    """

    cycles: int = 1

    @property
    def cycle_frames(self) -> int:
        """Frames in one cycle, F."""
        return self.n_frames // self.cycles

    @property
    def speed(self) -> float:
        """The walk's speed, m/s: two step lengths a cycle."""
        return 2.0 * self.attributes.step_length * self.frame_rate / self.cycle_frames


def _shared_tangent(peak1, peak2) -> np.ndarray:
    """Rule 1's direction through the peak: the bisector of ``-peak1`` and ``peak2``, not backwards."""
    into, out = -np.asarray(peak1), np.asarray(peak2)
    direction = sum(v / np.linalg.norm(v) for v in (into, out) if np.linalg.norm(v) > 0)
    if np.ndim(direction) == 0 or np.linalg.norm(direction) == 0:
        direction = np.array([1.0, 0.0])
    direction = np.array([max(direction[0], 0.0), direction[1]])     # rule 3: not backwards
    return direction / np.linalg.norm(direction) if np.linalg.norm(direction) > 0 else np.array([1.0, 0.0])


def _longest(length, direction, room) -> float:
    """The longest offset ``l * direction`` from an anchor (``l`` at most `length`) whose
    components stay within `room` = ((z low, z high), (y low, y high)) (None: no limit)."""
    for component, (low, high) in zip(direction, room):
        if component > 0 and high is not None:
            length = min(length, max(high, 0.0) / component)
        if component < 0 and low is not None:
            length = min(length, max(-low, 0.0) / -component)
    return length


def _forward_room(span: float, end: float) -> float:
    """Rule 3, exactly: how far the peak's control point may lie from the peak along z.

    A cubic Bézier's z moves forward throughout iff its derivative, the quadratic Bézier of the
    differences ``(b0, b1, b2)`` of its control points' z, is never negative: ``b0, b2 >= 0`` and
    ``b1 >= -sqrt(b0 b2)``. With the curve's forward span ``b0 + b1 + b2 = span`` and the
    far end's difference ``end`` given, the peak's difference ``t`` may be at most
    ``((sqrt(end) + sqrt(4 span - 3 end)) / 2)^2``.

    Examples
    --------
    >>> _forward_room(1.0, 0.0), _forward_room(1.0, 1.0)
    (1.0, 1.0)
    """
    end = min(max(end, 0.0), max(span, 0.0))
    return ((math.sqrt(end) + math.sqrt(max(4.0 * span - 3.0 * end, 0.0))) / 2.0) ** 2


def clean_swing(attributes, limbs: LimbLengths | None = None) -> WalkAttributes:
    """The walk with its swing curves cleaned: no corner at the peak, none below the ground, no
    step backwards (the module docstring's three rules).

    Only the four control points change; a walk whose curves obey the rules is returned as it is.

    Parameters
    ----------
    attributes : WalkAttributes or array_like of shape (14,)
    limbs : LimbLengths, optional
        The skeleton's (default :meth:`LimbLengths.default`).

    Returns
    -------
    WalkAttributes

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes
    >>> a = default_attributes()
    >>> clean_swing(a) == a          # the default walk's curves are clean
    True
    >>> dipping = replace(a, peak2_cp=(0.1, -0.3))   # curve 2 dives below the ground
    >>> clean = clean_swing(dipping)
    >>> bool(np.isclose(clean.peak2_cp[1] / clean.peak2_cp[0], -clean.peak1_cp[1] / -clean.peak1_cp[0]))
    True
    >>> bool(a.step_height + clean.peak2_cp[1] >= 0)   # its control point is above the ground
    True
    """
    attrs = attributes if isinstance(attributes, WalkAttributes) else WalkAttributes.from_vector(attributes)
    limbs = LimbLengths.default() if limbs is None else check_instance(limbs, "limbs", LimbLengths)
    step, height = attrs.step_length, attrs.step_height
    lift_z, lift_y = lift_off(attrs, limbs).ankle               # left-step coordinates, z from 0
    peak_y = limbs.ankle_height + height                          # the peak is at z = S (curve 1)
    # rules 2 and 3 for the end control points: the lift CP forward and up, within the peak
    lift_cp = (min(max(attrs.lift_cp[0], 0.0), max(step - lift_z, 0.0)), max(attrs.lift_cp[1], 0.0))
    land_cp = (min(max(attrs.land_cp[0], -step), 0.0), max(attrs.land_cp[1], 0.0))
    # rule 1: one tangent at the peak; rules 2 and 3 bound each control point's length along it
    direction = _shared_tangent(attrs.peak1_cp, attrs.peak2_cp)
    into = _longest(float(np.linalg.norm(attrs.peak1_cp)), -direction,      # peak + Peak CP 1
                    ((-_forward_room(step - lift_z, lift_cp[0]), None), (lift_y - peak_y, None)))
    out = _longest(float(np.linalg.norm(attrs.peak2_cp)), direction,        # peak + Peak CP 2
                   ((None, _forward_room(step, -land_cp[0])), (-height, None)))
    cleaned = replace(attrs, lift_cp=lift_cp, land_cp=land_cp,
                      peak1_cp=tuple((-into * direction).tolist()),
                      peak2_cp=tuple((out * direction).tolist()))
    return attrs if _same_curves(cleaned, attrs) else cleaned


def _same_curves(a: WalkAttributes, b: WalkAttributes) -> bool:
    return bool(np.allclose(a.to_vector(), b.to_vector(), rtol=0.0, atol=1e-12))


def walk_many_steps(attributes, phase_frames, skeleton=None, frame_rate=120.0, cycles=4,
                    extensions=None, clean: bool = True) -> ManyStepWalk:
    """A walk of ``cycles`` gait cycles in a straight line along +Z, the root moving forward.

    Cycle ``c`` is the generated cycle moved ``2 c S`` forward (``S`` the step length): a cycle
    ends where the next begins, so the planted foot stays put across the join.

    Parameters
    ----------
    attributes, phase_frames, skeleton, frame_rate, extensions
        As for :func:`walkfit.walk.generate_cycle` (a full extended vector is accepted).
    cycles : int
        Gait cycles (two steps each), >= 1.
    clean : bool, default True
        Walk the attributes with their swing cleaned (:func:`clean_swing`); False walks them as
        given.

    Returns
    -------
    ManyStepWalk

    Examples
    --------
    >>> from walkfit.walk._attributes import default_attributes, PhaseFrames
    >>> walk = walk_many_steps(default_attributes(), PhaseFrames(26, 13, 26), cycles=3)
    >>> walk.positions.shape, walk.cycles, round(walk.speed, 3)
    ((390, 21, 3), 3, 1.048)
    >>> checks = check_walk(walk)
    >>> checks.stance_slide_cm_s < 1e-6, checks.lowest_foot_cm > -1e-6, checks.loops
    (True, True, 0)
    """
    cycles = check_integer(cycles, "cycles", min_val=1, max_val=1000)
    clean = check_bool(clean, "clean")
    attrs, extended, _ = _cycle_input(attributes, extensions)
    if skeleton is None:
        skeleton = default_skeleton()
    if clean:
        attrs = clean_swing(attrs, limb_lengths(skeleton))
    cycle = generate_cycle(attrs, phase_frames, skeleton, frame_rate, extensions=extended)
    shift = np.zeros((cycles, 1, 1, 3))
    shift[:, 0, 0, 2] = 2.0 * attrs.step_length * np.arange(cycles)
    positions = (cycle.positions[None] + shift).reshape(-1, *cycle.positions.shape[1:])
    return ManyStepWalk(
        positions=positions,
        local_rotations=np.tile(cycle.local_rotations, (cycles, 1, 1, 1)),
        root_positions=positions[:, 0, :].copy(), key_frames=dict(cycle.key_frames),
        unreachable=np.tile(cycle.unreachable, cycles), frame_rate=cycle.frame_rate,
        skeleton=cycle.skeleton, phase_frames=cycle.phase_frames, attributes=attrs,
        extensions=cycle.extensions, cycles=cycles)


@dataclass(frozen=True)
class WalkChecks:
    """What :func:`check_walk` measured on a walk.

    Attributes
    ----------
    stance_slide_cm_s : float
        The planted foot's largest horizontal speed over its stance frames, cm/s.
    lowest_foot_cm : float
        The lowest height of an ankle, midtarsal or toe base over every frame, cm (negative:
        below the ground).
    lowest_foot_joint : str
        The joint that goes lowest.
    peak_turn_deg : float
        The swing ankle path's largest turn at the peak (K1, where the two curves meet), from the
        frame before to the frame after, degrees: the corner between the curves (the ease slows
        the ankle there, so a smooth path turns by a fraction of a degree).
    max_turn_deg : float
        The swing ankle path's largest turn from one frame to the next anywhere, degrees.
    backward_cm : float
        The swing ankle's largest step backwards from one frame to the next, cm (0: never).
    loops : int
        Places where a swing ankle's path crosses itself.
    root_backward_cm : float
        The root's largest step backwards, cm (0: it always moves forward or stays).
    swings : int
        The complete swings (lift-off to landing) measured.
    """

    stance_slide_cm_s: float
    lowest_foot_cm: float
    lowest_foot_joint: str
    peak_turn_deg: float
    max_turn_deg: float
    backward_cm: float
    loops: int
    root_backward_cm: float
    swings: int

    def as_dict(self) -> dict:
        """The measurements by name."""
        return {name: getattr(self, name) for name in self.__dataclass_fields__}


def _stance_and_swings(walk: ManyStepWalk):
    """Per foot side: (stance runs with their contact joint, swing runs), frame ranges inclusive.

    A foot lands at its K2, stands flat until the other foot's K2, rolls about its toe until the
    other's K3 (its lift-off), and swings until its next K2.
    """
    k, F = walk.key_frames, walk.cycle_frames
    total = walk.n_frames
    out = {}
    for side, other in (("left", "right"), ("right", "left")):
        land, other_land, lift = k[f"K2_{side}"], k[f"K2_{other}"], k[f"K3_{other}"]
        other_land += F if other_land < land else 0
        lift += F if lift < land else 0
        flat, roll, swing = [], [], []
        for start in range(-F, total, F):
            runs = ((flat, start + land, start + other_land), (roll, start + other_land, start + lift),
                    (swing, start + lift, start + land + F))
            for runs_of, a, b in runs:
                a, b = max(a, 0), min(b, total - 1)
                if b > a:
                    runs_of.append((a, b))
        ankle, toe = (LOA1_JOINTS.index(f"{side[0]}_{j}") for j in ("ankle", "toe"))
        complete = [(a, b) for a, b in swing if b - a == (land + F) - lift]
        peak = k[f"K1_{side}"] - lift + (F if k[f"K1_{side}"] < lift else 0)   # into each swing
        out[side] = ([(a, b, ankle) for a, b in flat] + [(a, b, toe) for a, b in roll], complete, ankle,
                     peak)
    return out


def _turns_deg(points) -> np.ndarray:
    """The turn between consecutive moves of a 2-D path, degrees (standing frames skipped)."""
    moves = np.diff(points, axis=0)
    moves = moves[np.linalg.norm(moves, axis=1) > 1e-9]
    heading = np.arctan2(moves[:, 1], moves[:, 0])
    return np.degrees(np.abs((np.diff(heading) + math.pi) % (2 * math.pi) - math.pi))


def _crossings(points) -> int:
    """How many pairs of non-adjacent segments of a 2-D polyline cross (properly)."""
    a, b = points[:-1], points[1:]

    def side(p, q, r):       # the sign of the turn p -> q -> r, for every pair of segments
        return np.sign((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1])
                       - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))

    i, j = np.triu_indices(len(a), k=2)
    proper = ((side(a[i], b[i], a[j]) * side(a[i], b[i], b[j]) < 0)
              & (side(a[j], b[j], a[i]) * side(a[j], b[j], b[i]) < 0))
    return int(proper.sum())


def check_walk(walk: ManyStepWalk) -> WalkChecks:
    """Measure whether a walk of many steps can be walked: sliding, ground, the swing's path.

    See the module docstring for each measurement.

    Parameters
    ----------
    walk : ManyStepWalk

    Returns
    -------
    WalkChecks
    """
    walk = check_instance(walk, "walk", ManyStepWalk)
    pos = walk.positions
    slide, turn, peak_turn, backward, loops, swings = 0.0, 0.0, 0.0, 0.0, 0, 0
    for stance, complete, ankle, peak in _stance_and_swings(walk).values():
        for a, b, joint in stance:
            ground = pos[a:b + 1, joint][:, [0, 2]]
            slide = max(slide, float(np.linalg.norm(np.diff(ground, axis=0), axis=1).max()))
        for a, b in complete:
            path = pos[a:b + 1, ankle][:, [2, 1]]                  # (z, y)
            turns = _turns_deg(path)
            turn = max(turn, float(turns.max()) if turns.size else 0.0)
            peak_turn = max(peak_turn, float(_turns_deg(path[peak - 1:peak + 2]).max(initial=0.0)))
            backward = max(backward, float(-np.diff(path[:, 0]).min()))
            loops += _crossings(path)
            swings += 1
    feet = pos[:, FOOT_JOINTS, 1]
    lowest = np.unravel_index(np.argmin(feet), feet.shape)
    root_back = float(-np.diff(walk.root_positions[:, 2]).min()) if walk.n_frames > 1 else 0.0
    return WalkChecks(stance_slide_cm_s=100.0 * slide * walk.frame_rate,
                      lowest_foot_cm=100.0 * float(feet[lowest]),
                      lowest_foot_joint=LOA1_JOINTS[FOOT_JOINTS[lowest[1]]],
                      peak_turn_deg=peak_turn, max_turn_deg=turn,
                      backward_cm=100.0 * max(backward, 0.0), loops=loops,
                      root_backward_cm=100.0 * max(root_back, 0.0), swings=swings)


def directed_walk(adapted, cycles=4, clean: bool = True) -> ManyStepWalk:
    """The walk of many steps of a directed walk (:func:`walkfit.directing.adapt_walk`).

    Parameters
    ----------
    adapted : walkfit.directing.AdaptedWalk
    cycles : int
    clean : bool, default True
        As for :func:`walk_many_steps`.

    Returns
    -------
    ManyStepWalk
    """
    from walkfit.directing._adaptation import AdaptedWalk

    adapted = check_instance(adapted, "adapted", AdaptedWalk)
    return walk_many_steps(adapted.full_vector, adapted.phase_frames, adapted.skeleton,
                           adapted.frame_rate, cycles=cycles, clean=clean)


def cleaning_checks(vector, model, phase_frames, skeleton, frame_rate, cycles=4, objective=None) -> dict:
    """:func:`check_walk` of a walk of many steps as it is and with its swing cleaned, and the
    objective of each.

    Parameters
    ----------
    vector : array_like, shape (model.dim,)
        A search vector of `model` (the paper's 14 attributes first).
    model : walkfit.walk.ModelSpec
    phase_frames, skeleton, frame_rate
        As for :func:`walk_many_steps`.
    cycles : int
    objective : walkfit.fitting.WalkObjective, optional
        Of `model`: evaluated at both vectors when given.

    Returns
    -------
    dict
        ``'as fitted'`` and ``'cleaned'``: each :meth:`WalkChecks.as_dict`, plus ``'objective'``
        when `objective` is given.
    """
    vector = np.array(vector, dtype=float)
    out = {}
    for label, clean in (("as fitted", False), ("cleaned", True)):
        walk = walk_many_steps(model.full_vector(vector), phase_frames, skeleton, frame_rate,
                               cycles=cycles, clean=clean)
        row = check_walk(walk).as_dict()
        if objective is not None:
            walked = vector.copy()
            walked[:14] = walk.attributes.to_vector()
            row["objective"] = float(objective(walked))
        out[label] = row
    return out


def directed_walk_checks(adapted, target=None, cycles=4) -> dict:
    """:func:`cleaning_checks` of a directed walk, against a target recording when given.

    Parameters
    ----------
    adapted : walkfit.directing.AdaptedWalk
        Adapted on the target's skeleton when `target` is given
        (:func:`walkfit.directing.adapted_objective`).
    target : ReferenceWalk, optional
        A recording to measure the objective (eq. 1-2) against.
    cycles : int

    Returns
    -------
    dict
        As for :func:`cleaning_checks`.
    """
    from walkfit.directing._adaptation import adapted_objective

    objective = None if target is None else adapted_objective(adapted, target)
    return cleaning_checks(adapted.vector, adapted.model, adapted.phase_frames, adapted.skeleton,
                           adapted.frame_rate, cycles, objective)


def performer_recordings(name: str) -> tuple:
    """The CMU walking trials (:data:`walkfit.mocap.WALKING_TRIALS`) of the performer of the
    trial `name`, in order (`name` among them when it is one).

    Examples
    --------
    >>> performer_recordings("07_05")
    ('07_01', '07_05', '07_12')
    >>> performer_recordings("my_walk")
    ()
    """
    from walkfit.directing._adaptation import performer_of

    performer = performer_of(name)
    return tuple(trial for trial in WALKING_TRIALS if performer_of(trial) == performer)


def repeated_cycle(positions, cycles) -> np.ndarray:
    """A recorded gait cycle walked ``cycles`` times: each repeat moved on by the cycle's travel.

    The travel of a cycle of F frames is the root's displacement from its first frame to its last
    times ``F / (F - 1)`` (the next cycle starts one frame after the last), across the ground.

    Parameters
    ----------
    positions : array_like, shape (F, J, 3)
        One gait cycle, root first (a :class:`~walkfit.mocap.ReferenceWalk`'s positions).
    cycles : int

    Returns
    -------
    ndarray, shape (cycles * F, J, 3)

    Examples
    --------
    >>> cycle = np.zeros((4, 1, 3))
    >>> cycle[:, 0, 2] = [0.0, 0.1, 0.2, 0.3]
    >>> repeated_cycle(cycle, 2)[:, 0, 2].round(3).tolist()
    [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]
    """
    pos = check_array(positions, "positions", shape=("F", "J", 3))
    cycles = check_integer(cycles, "cycles", min_val=1, max_val=1000)
    frames = len(pos)
    travel = (pos[-1, 0] - pos[0, 0]) * frames / max(frames - 1, 1)
    travel[1] = 0.0
    return (pos[None] + np.arange(cycles)[:, None, None, None] * travel).reshape(-1, *pos.shape[1:])


def nearest_recording(speed: float, references):
    """The reference walk whose speed (:func:`walkfit.directing.walk_gait`) is nearest `speed`.

    Parameters
    ----------
    speed : float
        m/s.
    references : iterable of ReferenceWalk

    Returns
    -------
    ReferenceWalk or None
        None when `references` is empty.
    """
    from walkfit.directing._adaptation import walk_gait

    return min(references, key=lambda ref: abs(walk_gait(ref).speed - speed), default=None)
