"""Gait key frames: legs crossing (K1), heel strike (K2), toe off (K3), and one cut gait cycle.

The method (``docs/KEY_FRAMES.md`` has it with the plots it was tuned on), on heading-normalised
LOA1 positions (walking along +Z), from foot heights and velocities:

* **walking speed** ``v``: the 75th percentile of the root's horizontal speed (robust to the
  standing parts of start-walk-stop clips);
* **swing**: a run of frames (at least :data:`MIN_SWING_S` long) in which the ankle's horizontal
  speed exceeds ``v``;
* **K1, legs cross** (leg ``s`` swinging): the frame nearest to where ``z(s ankle) - z(other
  ankle)`` crosses zero upwards, going from below ``-CROSS_BAND`` to above ``+CROSS_BAND``;
* **K2, heel strike** of a swing: the frame, after the swing's speed peak, at which the ankle
  leads the root by the most (``z(ankle) - z(root)`` at its maximum), i.e. where the landing
  foot's forward speed falls below the body's (Zeni et al. 2008's kinematic rule; at that frame
  the toe is at its highest, the foot dorsiflexed for heel contact);
* **K3, toe off** before a swing: with the mocap's toe tips (``toe_tips``), the last frame before
  the swing's speed peak at which the tip's forward speed is below ``TIP_SLOW * v`` (the tip is
  still on the ground); without them, the frame at which the LOA1 toe base lags the root by the
  most (Zeni's rule, a few frames later than the tip leaving).

Speeds are central differences of the positions, smoothed over :data:`SMOOTH_S` seconds.

A gait cycle runs from a K1 with the LEFT leg swinging to the next one. Inside it, the left step:
``K1_left`` -> ``K2_left`` (left heel strikes) -> ``K3_left`` (RIGHT toe leaves, ending the
double support) -> ``K1_right``; the right step mirrors it (``K3_right`` is the left toe off).
``n1, n2, n3`` are the means of the two steps' phase lengths (rounded, at least 2).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.ndimage import uniform_filter1d

from walkfit._validation import check_array, check_integer, check_positive
from walkfit.errors import GaitDetectionError, InputError, InputTypeError
from walkfit.walk._attributes import PhaseFrames
from walkfit.walk._frames import TimedFrames
from walkfit.walk._skeleton import LOA1_JOINTS

#: A swing must last at least this long (s).
MIN_SWING_S = 0.1
#: Toe off from toe tips: the tip's forward speed rises for good above this fraction of the walking speed.
TIP_SLOW = 0.25
#: Legs cross only when the ankles' z difference goes from below -CROSS_BAND to above +CROSS_BAND (m).
CROSS_BAND = 0.05
#: Speed smoothing window (s).
SMOOTH_S = 0.025
#: Key-frame names of a cycle in time order.
CYCLE_KEYS = ("K1_left", "K2_left", "K3_left", "K1_right", "K2_right", "K3_right")
_J = {name: k for k, name in enumerate(LOA1_JOINTS)}
_OTHER = {"left": "right", "right": "left"}


@dataclass(frozen=True)
class GaitEvents:
    """Gait events detected over a whole clip (frame indices of the clip).

    Attributes
    ----------
    crossings : dict of str to ndarray of int
        ``'left'``/``'right'``: K1 frames with that leg swinging (its ankle passing the other).
    heel_strikes : dict of str to ndarray of int
        K2 candidates: frames where that foot's heel strikes.
    toe_offs : dict of str to ndarray of int
        Frames where that foot's toe leaves the ground.
    walking_speed : float
        The speed ``v`` used for the thresholds (m/s).
    frame_rate : float
    n_frames : int
    """

    crossings: dict
    heel_strikes: dict
    toe_offs: dict
    walking_speed: float
    frame_rate: float
    n_frames: int


def _speeds(points: np.ndarray, frame_rate: float, window: int):
    vel = np.gradient(points, axis=0) * frame_rate
    if window > 1:
        vel = uniform_filter1d(vel, window, axis=0, mode="nearest")
    return np.linalg.norm(vel, axis=-1), np.hypot(vel[:, 0], vel[:, 2])


def _runs(mask: np.ndarray):
    """(start, stop) of each run of True in a boolean array."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)))


def _interior_max(x: np.ndarray, lo: int, hi: int):
    """argmax of x over [lo, hi), or None when it sits on the window's edge (no true extremum)."""
    lo, hi = max(lo, 0), min(hi, len(x))
    if hi - lo < 3:
        return None
    k = lo + int(np.argmax(x[lo:hi]))
    return k if lo < k < hi - 1 else None


def _interior_min(x: np.ndarray, lo: int, hi: int):
    """argmin of x over [lo, hi), or None when it sits on the window's edge."""
    return _interior_max(-x, lo, hi)


def _upward_crossings(d: np.ndarray, band: float) -> np.ndarray:
    """Frames nearest to where d crosses zero upwards, counted only when d goes from below
    ``-band`` to above ``+band`` (hysteresis: jitter around zero is one crossing, or none at a
    clip's ends)."""
    out = []
    state = 0  # -1 below -band, +1 above +band
    last_zero = None
    for k in range(len(d)):
        if k > 0 and (d[k - 1] < 0) != (d[k] < 0):
            last_zero = k - 1 if abs(d[k - 1]) <= abs(d[k]) else k
        if d[k] < -band:
            state = -1
        elif d[k] > band:
            if state == -1 and last_zero is not None:
                out.append(last_zero)
            state = 1
    return np.array(out, dtype=int)


def detect_gait_events(positions: np.ndarray, frame_rate: float, toe_tips=None) -> GaitEvents:
    """Detect K1 (legs cross), heel strikes and toe offs of both legs over a clip.

    Parameters
    ----------
    positions : ndarray, shape (F, 21, 3)
        Heading-normalised LOA1 positions (:func:`walkfit.mocap.loa1_positions` of a
        :func:`walkfit.mocap.normalise_heading` clip), walking along +Z.
    frame_rate : float
        Frames per second (> 0).
    toe_tips : ndarray of shape (F, 2, 3) or None
        The mocap's toe tips (left, right), same frame of reference, when the skeleton has them
        (:func:`walkfit.mocap.toe_tip_positions`): toe off is then read from the tip
        leaving the ground, which is sharper than the toe base (the ball of the foot).

    Returns
    -------
    GaitEvents

    Raises
    ------
    InputError
        For a bad shape or frame rate.
    GaitDetectionError
        When the clip does not walk (no forward motion).
    """
    pos = check_array(positions, "positions", shape=("F", len(LOA1_JOINTS), 3))
    tips = None if toe_tips is None else check_array(toe_tips, "toe_tips", shape=(pos.shape[0], 2, 3))
    frame_rate = check_positive(frame_rate, "frame_rate")
    n = pos.shape[0]
    if n < 3:
        raise GaitDetectionError(f"a clip of {n} frames holds no gait cycle")
    window = max(1, int(round(SMOOTH_S * frame_rate)) | 1)
    _, root_h = _speeds(pos[:, _J["HumanoidRoot"]], frame_rate, window)
    v = float(np.percentile(root_h, 75))
    if v < 0.05:
        raise GaitDetectionError(
            f"the root hardly moves (walking speed {v:.3f} m/s): not a walking clip")
    min_swing = max(2, int(round(MIN_SWING_S * frame_rate)))
    root_z = pos[:, _J["HumanoidRoot"], 2]
    crossings, strikes, toe_offs = {}, {}, {}
    for side, s in (("left", "l"), ("right", "r")):
        o = "r" if s == "l" else "l"
        d = pos[:, _J[f"{s}_ankle"], 2] - pos[:, _J[f"{o}_ankle"], 2]
        crossings[side] = _upward_crossings(d, CROSS_BAND)
        _, ankle_h = _speeds(pos[:, _J[f"{s}_ankle"]], frame_rate, window)
        ahead = pos[:, _J[f"{s}_ankle"], 2] - root_z   # ankle's lead over the root
        swings = [(a, b) for a, b in _runs(ankle_h > v) if b - a >= min_swing]
        hs = _heel_strikes(swings, ankle_h, ahead, n)
        if tips is not None:
            tip_vz = np.gradient(tips[:, 0 if s == "l" else 1, 2]) * frame_rate
            if window > 1:
                tip_vz = uniform_filter1d(tip_vz, window, mode="nearest")
            to = _toe_offs_from_tips(swings, ankle_h, hs, tip_vz, TIP_SLOW * v)
        else:
            to = _toe_offs_from_toe_base(swings, ankle_h, hs, pos[:, _J[f"{s}_toe"], 2] - root_z)
        strikes[side] = np.array(sorted(set(hs)), dtype=int)
        toe_offs[side] = np.array(sorted(set(to)), dtype=int)
    return GaitEvents(crossings, strikes, toe_offs, v, float(frame_rate), n)


def _heel_strikes(swings, ankle_speed, ahead, n_frames) -> list:
    """Heel strike of each swing: the ankle's largest lead over the root (``ahead``) after the
    swing's speed peak, where the ankle's forward speed falls below the root's."""
    strikes = []
    for k, (a, b) in enumerate(swings):
        peak = a + int(np.argmax(ankle_speed[a:b]))
        nxt = swings[k + 1][0] if k + 1 < len(swings) else n_frames
        end = min(nxt, b + (b - a))
        if end - peak >= 2 and _interior_max(ahead, peak, end) is not None:
            strikes.append(_interior_max(ahead, peak, end))
    return strikes


def _toe_off_windows(swings, ankle_speed, strikes):
    """For each swing, the frames where its toe off can be: from the last heel strike (or the
    previous swing's end) before it to its speed peak; windows under 2 frames are left out."""
    for k, (a, b) in enumerate(swings):
        peak = a + int(np.argmax(ankle_speed[a:b]))
        before = [h for h in strikes if h < a]
        lo = max(before[-1] if before else 0, swings[k - 1][1] if k else 0)
        if peak - lo >= 2:
            yield lo, peak


def _toe_offs_from_tips(swings, ankle_speed, strikes, tip_forward_speed, slow) -> list:
    """Toe off before each swing: the last frame before the swing's speed peak at which the toe
    tip is not yet moving forward (forward speed below ``slow``)."""
    toe_offs = []
    for lo, peak in _toe_off_windows(swings, ankle_speed, strikes):
        j = peak
        while j > lo and tip_forward_speed[j] >= slow:
            j -= 1
        if j > lo:
            toe_offs.append(int(j))
    return toe_offs


def _toe_offs_from_toe_base(swings, ankle_speed, strikes, toe_ahead) -> list:
    """Toe off before each swing: the toe base's farthest lag behind the root (``toe_ahead`` at
    its minimum), where its forward speed rises above the root's."""
    toe_offs = []
    for lo, peak in _toe_off_windows(swings, ankle_speed, strikes):
        m = _interior_min(toe_ahead, lo, peak)
        if m is not None:
            toe_offs.append(m)
    return toe_offs


@dataclass(frozen=True)
class GaitCycle(TimedFrames):
    """One gait cycle cut from a clip.

    Attributes
    ----------
    start, stop : int
        Clip frames: ``start`` is K1 with the left leg swinging, ``stop`` the next such K1
        (exclusive), so the cycle has ``stop - start`` frames.
    key_frames : dict of str to int
        :data:`CYCLE_KEYS` as clip frames.
    phase_frames : PhaseFrames
        Means of the two steps' phase lengths, rounded, each at least 2.
    steps : dict of str to tuple of int
        ``'left'``/``'right'``: that step's own ``(n1, n2, n3)``.
    frame_rate : float
    overridden : tuple of str
        Key frames set by hand rather than detected.
    """

    start: int
    stop: int
    key_frames: dict
    phase_frames: PhaseFrames
    steps: dict
    frame_rate: float
    overridden: tuple = field(default=())

    @property
    def n_frames(self) -> int:
        """Frames in the cycle (its ``duration`` is :class:`TimedFrames`')."""
        return self.stop - self.start

    def relative_key_frames(self) -> dict:
        """Key frames counted from the cycle's first frame (``K1_left`` = 0)."""
        return {k: v - self.start for k, v in self.key_frames.items()}

    @property
    def double_support_fraction(self) -> float:
        """Fraction of the cycle with both feet down (phase 2 of both steps)."""
        return (self.steps["left"][1] + self.steps["right"][1]) / self.n_frames

    @property
    def step_frames(self) -> dict:
        """Frames of each step (``K1_left -> K1_right`` and ``K1_right -> next K1_left``)."""
        return {side: sum(n) for side, n in self.steps.items()}


def _first_in(values, lo, hi):
    inside = values[(values > lo) & (values < hi)]
    return int(inside[0]) if len(inside) else None


def _checked_overrides(overrides, n_frames: int) -> dict:
    """Key frames set by hand: known names, integer frames inside ``[0, n_frames]``."""
    overrides = dict(overrides or {})
    known = set(CYCLE_KEYS) | {"end"}
    for key, value in overrides.items():
        if key not in known:
            raise InputError(f"overrides: unknown key frame {key!r}; allowed: {sorted(known)}")
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
            raise InputTypeError(f"overrides[{key!r}] must be an integer frame, got {value!r}")
        if not 0 <= value <= n_frames:
            raise InputError(
                f"overrides[{key!r}] = {value} is outside the clip's frames [0, {n_frames}]")
    return overrides


def cut_cycle(events: GaitEvents, overrides=None, cycle=None) -> GaitCycle:
    """Cut one full gait cycle (K1 left to the next K1 left) from detected events.

    Parameters
    ----------
    events : GaitEvents
    overrides : dict of str to int or None
        Key frames set by hand, as clip frames: any of :data:`CYCLE_KEYS` and ``'end'`` (the
        next K1 left). ``'K1_left'`` picks the cycle starting there; the others replace the
        detected frame. The result must stay in time order.
    cycle : int or None
        Which complete cycle to take (0 = the first). Default: the one nearest the clip's
        middle (start-up and stopping steps are at the ends).

    Returns
    -------
    GaitCycle

    Raises
    ------
    GaitDetectionError
        When the clip holds no complete cycle with all six key frames.
    InputError
        For unknown override names, frames outside the clip, a cycle that is not there, or
        overrides that put the key frames out of order.
    InputTypeError
        For a frame or a cycle that is not an integer.
    """
    overrides = _checked_overrides(overrides, events.n_frames)
    candidates = _candidate_cycles(events, overrides)
    if not candidates:
        raise GaitDetectionError(
            f"no complete gait cycle (K1 left, K2, K3, K1 right, K2, K3, next K1 left) found in "
            f"{events.n_frames} frames: left crossings {events.crossings['left'].tolist()}, "
            f"right crossings {events.crossings['right'].tolist()}")
    if cycle is None:
        middle = events.n_frames / 2
        pick = min(range(len(candidates)),
                   key=lambda i: abs((candidates[i][0]["K1_left"] + candidates[i][1]) / 2 - middle))
    else:
        pick = check_integer(cycle, "cycle", min_val=0, max_val=len(candidates) - 1)
    keys, end = candidates[pick]
    return _cycle_from_keys(keys, end, events.frame_rate, tuple(sorted(k for k in overrides)))


def cycle_from_key_frames(key_frames, n_frames: int, frame_rate: float) -> GaitCycle:
    """The cycle of a clip whose six key frames are all set by hand (as on the app's Mocap page).

    Parameters
    ----------
    key_frames : dict of str to int
        Every one of :data:`CYCLE_KEYS`, as frames of the cycle (``K1_left`` usually 0).
    n_frames : int
        Frames of the cycle: the next ``K1_left`` is frame ``n_frames``.
    frame_rate : float

    Returns
    -------
    GaitCycle
        With the phase frames of :func:`cut_cycle`'s rule (means of the two steps).

    Raises
    ------
    InputError
        For a missing or unknown key frame, a frame outside ``[0, n_frames]``, or key frames out
        of order.

    Examples
    --------
    >>> keys = {"K1_left": 0, "K2_left": 26, "K3_left": 39, "K1_right": 65, "K2_right": 91,
    ...         "K3_right": 104}
    >>> cycle_from_key_frames(keys, 130, 120.0).phase_frames
    PhaseFrames(n1=26, n2=13, n3=26)
    """
    n_frames = check_integer(n_frames, "n_frames", min_val=1)
    keys = _checked_overrides(key_frames, n_frames)
    missing = [k for k in CYCLE_KEYS if k not in keys]
    if missing or "end" in keys:
        raise InputError(f"key_frames must give exactly {CYCLE_KEYS}; missing {missing}"
                         if missing else "key_frames: the cycle's end is n_frames, not a key frame")
    return _cycle_from_keys(keys, n_frames, check_positive(frame_rate, "frame_rate"),
                            tuple(sorted(CYCLE_KEYS)))


def _candidate_cycles(events: GaitEvents, overrides: dict) -> list:
    """Every cycle with all six key frames: ``(keys, end)`` per left crossing (or the one set by
    hand), each key the first detected event in its window unless set by hand."""
    starts = events.crossings["left"]
    if "K1_left" in overrides:
        starts = np.array([overrides["K1_left"]])
    candidates = []
    for k1l in starts:
        later = events.crossings["left"][events.crossings["left"] > k1l]
        end = overrides.get("end", int(later[0]) if len(later) else None)
        if end is None or end <= k1l:
            continue
        keys = {"K1_left": int(k1l)}
        k1r = overrides.get("K1_right", _first_in(events.crossings["right"], k1l, end))
        if k1r is None:
            continue
        keys["K1_right"] = k1r
        keys["K2_left"] = overrides.get("K2_left", _first_in(events.heel_strikes["left"], k1l, k1r))
        keys["K3_left"] = overrides.get(
            "K3_left", _first_in(events.toe_offs["right"], keys["K2_left"] or k1l, k1r))
        keys["K2_right"] = overrides.get("K2_right", _first_in(events.heel_strikes["right"], k1r, end))
        keys["K3_right"] = overrides.get(
            "K3_right", _first_in(events.toe_offs["left"], keys["K2_right"] or k1r, end))
        if any(keys[c] is None for c in CYCLE_KEYS):
            continue
        candidates.append((keys, end))
    return candidates


def _cycle_from_keys(keys: dict, end: int, frame_rate: float, overridden: tuple) -> GaitCycle:
    """The :class:`GaitCycle` of six key frames and the next ``K1_left`` (``end``): each step's
    phase lengths, and their means, rounded, at least 2, as the phase frames."""
    order = [keys[c] for c in CYCLE_KEYS] + [end]
    if any(b < a for a, b in zip(order, order[1:])) or end <= keys["K1_left"]:
        raise InputError(
            "key frames out of order (K1_left <= K2_left <= K3_left <= K1_right <= K2_right <= "
            f"K3_right <= end required): {dict(zip(CYCLE_KEYS + ('end',), order))}")
    left = (keys["K2_left"] - keys["K1_left"], keys["K3_left"] - keys["K2_left"],
            keys["K1_right"] - keys["K3_left"])
    right = (keys["K2_right"] - keys["K1_right"], keys["K3_right"] - keys["K2_right"],
             end - keys["K3_right"])
    phase = PhaseFrames(*(max(2, int(np.floor((a + b) / 2 + 0.5))) for a, b in zip(left, right)))
    return GaitCycle(int(keys["K1_left"]), int(end), {k: int(keys[k]) for k in CYCLE_KEYS}, phase,
                     {"left": left, "right": right}, frame_rate, overridden)


def foot_curves(positions: np.ndarray, frame_rate: float) -> dict:
    """What the key frames are read from, frame by frame: each ankle's height, each toe's speed.

    Parameters
    ----------
    positions : ndarray, shape (F, 21, 3)
        LOA1 positions (e.g. a reference walk's cycle), +Y up, floor at y = 0.
    frame_rate : float

    Returns
    -------
    dict
        ``'time'`` (F,) seconds; ``'ankle_height'`` and ``'toe_speed'``, each ``{'left': (F,),
        'right': (F,)}``, in metres and m/s (central differences, not smoothed).

    Examples
    --------
    >>> from walkfit.walk._skeleton import default_skeleton
    >>> still = np.repeat(default_skeleton().rest_positions()[None], 3, axis=0)
    >>> curves = foot_curves(still, 120.0)
    >>> curves["time"].tolist(), curves["toe_speed"]["left"].tolist()
    ([0.0, 0.008333333333333333, 0.016666666666666666], [0.0, 0.0, 0.0])
    """
    pos = check_array(positions, "positions", shape=("F", len(LOA1_JOINTS), 3))
    frame_rate = check_positive(frame_rate, "frame_rate")
    dt = 1.0 / frame_rate
    sides = (("left", "l"), ("right", "r"))
    return {
        "time": np.arange(pos.shape[0]) * dt,
        "ankle_height": {side: pos[:, _J[f"{s}_ankle"], 1] for side, s in sides},
        "toe_speed": {side: np.linalg.norm(np.gradient(pos[:, _J[f"{s}_toe"]], dt, axis=0), axis=-1)
                      for side, s in sides},
    }


def measure_gait(positions: np.ndarray, cycle: GaitCycle) -> dict:
    """Step length, step height and walking speed of a cut cycle, as the walk model defines them.

    Parameters
    ----------
    positions : ndarray, shape (F, 21, 3)
        The clip's heading-normalised LOA1 positions (clip frames, as ``cycle`` counts them).
    cycle : GaitCycle

    Returns
    -------
    dict
        ``step_length`` (m): at each heel strike (K2), how far the landing ankle is ahead of the
        other in z, mean of the two steps; ``step_height`` (m): each ankle's highest point in its swing
        (toe off to heel strike) above its median height while it stands (its heel strike to
        the other's), mean of the two feet;
        ``walking_speed`` (m/s): the root's horizontal travel over the cycle divided by its
        duration; ``cycle_duration`` (s); ``double_support_fraction``.
    """
    pos = np.asarray(positions, dtype=float)
    k = cycle.key_frames
    lengths = [pos[k["K2_left"], _J["l_ankle"], 2] - pos[k["K2_left"], _J["r_ankle"], 2],
               pos[k["K2_right"], _J["r_ankle"], 2] - pos[k["K2_right"], _J["l_ankle"], 2]]
    n, span = pos.shape[0], cycle.n_frames
    heights = []
    # left: stands from K2_left to K2_right, swings from K3_right to the next K2_left;
    # right: stands from K2_right to the next K2_left, swings from K3_left to K2_right
    for ankle, stand, swing in (
            ("l_ankle", (k["K2_left"], k["K2_right"]), (k["K3_right"], k["K2_left"] + span)),
            ("r_ankle", (k["K2_right"], k["K2_left"] + span), (k["K3_left"], k["K2_right"]))):
        y = pos[:, _J[ankle], 1]
        a, b = stand[0], min(stand[1], n)
        c, d = swing[0], min(swing[1], n)
        standing = np.median(y[a:b]) if b > a else y[cycle.start:cycle.stop].min()
        peak = y[c:d].max() if d > c else y[cycle.start:cycle.stop].max()
        heights.append(peak - standing)
    travel = pos[cycle.stop - 1, _J["HumanoidRoot"]] - pos[cycle.start, _J["HumanoidRoot"]]
    speed = float(np.hypot(travel[0], travel[2]) / ((cycle.n_frames - 1) / cycle.frame_rate))
    return {
        "step_length": float(np.mean(lengths)),
        "step_height": float(np.mean(heights)),
        "walking_speed": speed,
        "cycle_duration": cycle.duration,
        "double_support_fraction": cycle.double_support_fraction,
    }
