"""The walk attributes of Table 1 and the 14-number search vector.

Thirteen attributes drive the procedural walk (Liang & Li, Table 1): six real numbers, four 2-D
control points and three phase-frame counts. The fit searches the first ten, flattened into a
14-vector in this order (:data:`VECTOR_NAMES`)::

    step_length, step_height, arm_angle, forward_angle, backward_angle, ease_exponent,
    land_z, land_y, lift_z, lift_y, peak1_z, peak1_y, peak2_z, peak2_y

Lengths are in metres, angles in degrees. Ranges are given in terms of the leg length
``L = thigh + shank`` (:func:`bounds`). The phase-frame counts (:class:`PhaseFrames`) are set from the
reference clip's key frames and are not searched. What each attribute means in the generated walk
is fixed in ``docs/WALK_GENERATOR.md``.
"""
from __future__ import annotations

import numbers
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from walkfit._validation import check_integer, check_scalar
from walkfit.errors import InputError, InputTypeError

#: The 14 components of the search vector, in order.
VECTOR_NAMES: tuple[str, ...] = (
    "step_length", "step_height", "arm_angle", "forward_angle", "backward_angle", "ease_exponent",
    "land_z", "land_y", "lift_z", "lift_y", "peak1_z", "peak1_y", "peak2_z", "peak2_y",
)

#: Index of each vector component by name.
VECTOR_INDEX: dict = {name: i for i, name in enumerate(VECTOR_NAMES)}

# Range of each component as (lower, upper) and whether it scales with L (True) or is absolute.
_RANGES = (
    (0.0, 2.0, True), (0.0, 2.0, True), (0.0, 180.0, False), (0.0, 90.0, False), (0.0, 90.0, False),
    (1.0, 10.0, False),
) + ((-2.0, 2.0, True),) * 8


def _range_text(i: int) -> str:
    lo, hi, scaled = _RANGES[i]
    if scaled:
        return f"[{lo:g}L, {hi:g}L]".replace("0L", "0").replace("[-0,", "[0,")
    return f"[{lo:g}, {hi:g}]"


@dataclass(frozen=True)
class Attribute:
    """One walk attribute of Table 1, for tables, labels and help texts.

    Attributes
    ----------
    name : str
        Python name (a :class:`WalkAttributes` field, or a :class:`PhaseFrames` field).
    label : str
        The paper's name, e.g. ``'Step Length'``.
    unit : str
        ``'m'``, ``'deg'``, ``''`` (dimensionless) or ``'frames'``.
    kind : str
        ``'real'``, ``'point'`` (a (z, y) pair, two vector components) or ``'integer'`` (phase frames,
        not part of the search vector).
    description : str
        What the attribute means in the generated walk.
    components : tuple of str
        The :data:`VECTOR_NAMES` it occupies (empty for phase frames).
    range_text : str
        The allowed range, in terms of L where it scales with the leg length.
    neighbour_text : str
        The neighbour range used by hill climbing and annealing.
    """

    name: str
    label: str
    unit: str
    kind: str
    description: str
    components: tuple = ()
    range_text: str = ""
    neighbour_text: str = ""


#: The 13 attributes of Table 1 (each control point is one entry; the phase frames are last).
ATTRIBUTES: tuple[Attribute, ...] = (
    Attribute("step_length", "Step Length", "m", "real",
              "At heel strike (K2) the landing ankle is this far ahead (z) of the other ankle; "
              "the root advances this much per step.", ("step_length",), "[0, 2L]", "±5 cm"),
    Attribute("step_height", "Step Height", "m", "real",
              "Height of the swing ankle's peak (at K1, where the legs cross) above its standing "
              "height.", ("step_height",), "[0, 2L]", "±5 cm"),
    Attribute("arm_angle", "Arm Waving Angle", "deg", "real",
              "Total sagittal swing range of each upper arm, opposite to the leg on its side.",
              ("arm_angle",), "[0, 180]", "±3 deg"),
    Attribute("forward_angle", "Forward Angle", "deg", "real",
              "At heel strike (K2), the angle of the rear leg (hip to ankle) with the vertical.",
              ("forward_angle",), "[0, 90]", "±3 deg"),
    Attribute("backward_angle", "Backward Angle", "deg", "real",
              "At toe-off (K3), the angle of the front leg (hip to ankle) with the vertical.",
              ("backward_angle",), "[0, 90]", "±3 deg"),
    Attribute("ease_exponent", "Ease Exponent", "", "real",
              "Ease in/out of the swing ankle and the arms: progress u = t^e / (t^e + (1-t)^e); "
              "1 is uniform, larger is more abrupt.", ("ease_exponent",), "[1, 10]", "±0.05"),
    Attribute("land_cp", "Land Control Point", "m", "point",
              "(z, y) offset from the landing point of the third control point of the second "
              "ankle curve (peak to landing).", ("land_z", "land_y"), "(-2L, -2L)..(2L, 2L)", "±5 cm"),
    Attribute("lift_cp", "Lift Control Point", "m", "point",
              "(z, y) offset from the lift-off point of the second control point of the first "
              "ankle curve (lift-off to peak).", ("lift_z", "lift_y"), "(-2L, -2L)..(2L, 2L)", "±5 cm"),
    Attribute("peak1_cp", "Peak 1 Control Point", "m", "point",
              "(z, y) offset from the peak of the third control point of the first ankle curve.",
              ("peak1_z", "peak1_y"), "(-2L, -2L)..(2L, 2L)", "±5 cm"),
    Attribute("peak2_cp", "Peak 2 Control Point", "m", "point",
              "(z, y) offset from the peak of the second control point of the second ankle curve.",
              ("peak2_z", "peak2_y"), "(-2L, -2L)..(2L, 2L)", "±5 cm"),
    Attribute("n1", "Phase 1 Frames", "frames", "integer",
              "Frames from K1 (legs cross) to K2 (front heel strikes); set from the clip, not searched.",
              (), "[2, inf)", "none"),
    Attribute("n2", "Phase 2 Frames", "frames", "integer",
              "Frames from K2 to K3 (rear toe leaves, double support); set from the clip, not searched.",
              (), "[2, inf)", "none"),
    Attribute("n3", "Phase 3 Frames", "frames", "integer",
              "Frames from K3 to the next K1; set from the clip, not searched.",
              (), "[2, inf)", "none"),
)

#: Neighbour step of each vector component (Table 1): ±5 cm, ±3 deg, ±0.05, ±5 cm. Read-only.
NEIGHBOUR_STEPS: np.ndarray = np.array([0.05, 0.05, 3.0, 3.0, 3.0, 0.05] + [0.05] * 8)
NEIGHBOUR_STEPS.flags.writeable = False


def _check_leg_length(leg_length) -> float:
    return check_scalar(leg_length, "leg_length", min_val=0.0, max_val=5.0,
                        include_boundaries="right", unit="m")


def bounds(leg_length) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds of the 14-vector (Table 1) for leg length L.

    Parameters
    ----------
    leg_length : float
        L = thigh + shank, metres, in (0, 5].

    Returns
    -------
    lower, upper : ndarray, shape (14,)

    Examples
    --------
    >>> lo, hi = bounds(0.9)
    >>> float(hi[0]), float(lo[6]), float(hi[2]), float(lo[5])
    (1.8, -1.8, 180.0, 1.0)
    """
    L = _check_leg_length(leg_length)
    lower = np.array([lo * L if scaled else lo for lo, _, scaled in _RANGES])
    upper = np.array([hi * L if scaled else hi for _, hi, scaled in _RANGES])
    return lower, upper


def _as_float(name: str, value) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        i = VECTOR_INDEX.get(name)
        allowed = _range_text(i) if i is not None else "a real number"
        raise InputTypeError(f"{name} must be a real number in {allowed}, got {value!r}")
    value = float(value)
    if not np.isfinite(value):
        i = VECTOR_INDEX.get(name)
        allowed = _range_text(i) if i is not None else "a finite real number"
        raise InputError(f"{name} = {value!r} is not finite; allowed range {allowed}")
    return value


def _as_point(name: str, value) -> tuple[float, float]:
    try:
        z, y = value
    except TypeError:
        raise InputTypeError(f"{name} must be a (z, y) pair of metres in (-2L, -2L)..(2L, 2L), "
                             f"got {value!r}") from None
    except ValueError:
        raise InputError(f"{name} must be a (z, y) pair of metres in (-2L, -2L)..(2L, 2L), "
                         f"got {value!r}") from None
    return _as_float(f"{name[:-3]}_z", z), _as_float(f"{name[:-3]}_y", y)


@dataclass(frozen=True)
class WalkAttributes:
    """The ten searched walk attributes (Table 1 without the phase frames), with names.

    Values are checked to be finite real numbers on construction (InputTypeError or InputError
    naming the attribute); the ranges depend on the leg length and are checked by :meth:`validate` or
    :func:`validate_vector`.

    Attributes
    ----------
    step_length, step_height : float
        Metres.
    arm_angle, forward_angle, backward_angle : float
        Degrees.
    ease_exponent : float
        Dimensionless, >= 1.
    land_cp, lift_cp, peak1_cp, peak2_cp : tuple of float
        (z, y) control-point offsets in metres.

    Examples
    --------
    >>> a = default_attributes()
    >>> b = WalkAttributes.from_vector(a.to_vector())
    >>> a == b
    True
    >>> a.to_vector().shape
    (14,)
    """

    step_length: float
    step_height: float
    arm_angle: float
    forward_angle: float
    backward_angle: float
    ease_exponent: float
    land_cp: tuple
    lift_cp: tuple
    peak1_cp: tuple
    peak2_cp: tuple

    def __post_init__(self):
        for name in VECTOR_NAMES[:6]:
            object.__setattr__(self, name, _as_float(name, getattr(self, name)))
        for name in ("land_cp", "lift_cp", "peak1_cp", "peak2_cp"):
            object.__setattr__(self, name, _as_point(name, getattr(self, name)))

    def to_vector(self) -> np.ndarray:
        """The 14-vector in :data:`VECTOR_NAMES` order, shape (14,)."""
        return np.array([self.step_length, self.step_height, self.arm_angle, self.forward_angle,
                         self.backward_angle, self.ease_exponent, *self.land_cp, *self.lift_cp,
                         *self.peak1_cp, *self.peak2_cp], dtype=float)

    @classmethod
    def from_vector(cls, v) -> WalkAttributes:
        """Attributes from a 14-vector in :data:`VECTOR_NAMES` order (finiteness checked)."""
        vals = _vector_values(v)
        return cls(*vals[:6], tuple(vals[6:8]), tuple(vals[8:10]), tuple(vals[10:12]),
                   tuple(vals[12:14]))

    def as_dict(self) -> dict:
        """The 14 components by :data:`VECTOR_NAMES` name."""
        return dict(zip(VECTOR_NAMES, self.to_vector().tolist()))

    def validate(self, leg_length) -> WalkAttributes:
        """Check every attribute against its Table 1 range for leg length L; returns self."""
        validate_vector(self.to_vector(), leg_length)
        return self


def _vector_values(v) -> list:
    """The 14 components of `v` as Python floats; InputError / InputTypeError naming a bad one."""
    if isinstance(v, WalkAttributes):
        return v.to_vector().tolist()
    arr = np.asarray(v, dtype=object) if not isinstance(v, np.ndarray) else v
    if arr.shape != (14,):
        raise InputError(f"an attribute vector must have shape (14,) ({', '.join(VECTOR_NAMES)}), "
                         f"got shape {np.shape(arr)}")
    out = []
    for name, value in zip(VECTOR_NAMES, arr.tolist()):
        out.append(_as_float(name, value))
    return out


def validate_vector(v, leg_length) -> np.ndarray:
    """Check a 14-vector: shape, real finite values, and Table 1's ranges for leg length L.

    Parameters
    ----------
    v : array_like, shape (14,)
        Components in :data:`VECTOR_NAMES` order.
    leg_length : float
        L = thigh + shank, metres.

    Returns
    -------
    ndarray, shape (14,)
        A float copy of `v`.

    Raises
    ------
    InputError
        Naming the first bad attribute, its value and its allowed range (a ValueError).
    InputTypeError
        A component that is not a real number (a TypeError).

    Examples
    --------
    >>> v = default_attributes().to_vector()
    >>> validate_vector(v, 0.86).shape
    (14,)
    >>> v[3] = 95.0
    >>> validate_vector(v, 0.86)
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: forward_angle = 95.0 is outside its range [0, 90] (deg)
    """
    L = _check_leg_length(leg_length)
    vals = np.array(_vector_values(v))
    lower, upper = bounds(L)
    for i, name in enumerate(VECTOR_NAMES):
        if not lower[i] <= vals[i] <= upper[i]:
            unit = "deg" if 2 <= i <= 4 else ("" if i == 5 else "m")
            rng = _range_text(i)
            if _RANGES[i][2]:
                rng = f"{rng} = [{lower[i]:.4g}, {upper[i]:.4g}] for L = {L:.4g} m"
            suffix = f" ({unit})" if unit else ""
            raise InputError(f"{name} = {float(vals[i])!r} is outside its range {rng}{suffix}")
    return vals


def default_attributes(skeleton=None) -> WalkAttributes:
    """A natural, reachable walk for a skeleton (default: :func:`walkfit.walk.default_skeleton`).

    Lengths scale with the skeleton's leg length L: step length 0.66 L, step height 0.10 L, control
    points of a few per cent of L; angles: arm swing 30 deg, forward angle 20 deg, backward angle
    12 deg; ease exponent 1.5.

    Parameters
    ----------
    skeleton : Skeleton, optional
        An LOA1 skeleton.

    Returns
    -------
    WalkAttributes

    Examples
    --------
    >>> a = default_attributes()
    >>> round(a.step_length, 4), a.forward_angle
    (0.5676, 20.0)
    """
    from walkfit.walk._skeleton import LimbLengths, limb_lengths

    limbs = LimbLengths.default() if skeleton is None else limb_lengths(skeleton)
    L = limbs.leg_length
    return WalkAttributes(
        step_length=0.66 * L, step_height=0.10 * L, arm_angle=30.0, forward_angle=20.0,
        backward_angle=12.0, ease_exponent=1.5,
        land_cp=(-0.06 * L, 0.04 * L), lift_cp=(0.04 * L, 0.03 * L),
        peak1_cp=(-0.12 * L, 0.0), peak2_cp=(0.12 * L, 0.0),
    )


class _PhaseFramesBase(NamedTuple):
    n1: int
    n2: int
    n3: int


class PhaseFrames(_PhaseFramesBase):
    """Frame counts of the three phases of a step (Fig. 1); not searched.

    Phase 1: K1 (legs cross) to K2 (front heel strikes); phase 2: K2 to K3 (rear toe leaves,
    double support); phase 3: K3 to the next K1. A gait cycle is two steps.

    Parameters
    ----------
    n1, n2, n3 : int
        Each an integer >= 2.

    Examples
    --------
    >>> pf = PhaseFrames(26, 13, 26)
    >>> pf.step_frames, pf.cycle_frames
    (65, 130)
    >>> pf.key_frames["K1_right"], pf.key_frames["K3_right"]
    (65, 104)
    >>> PhaseFrames(1, 13, 26)
    Traceback (most recent call last):
    ...
    walkfit.errors.InputError: PhaseFrames: n1 = 1 is outside [2, inf)
    """

    __slots__ = ()

    def __new__(cls, n1, n2, n3):
        vals = []
        for name, value in zip(("n1", "n2", "n3"), (n1, n2, n3)):
            if (isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_, numbers.Integral))
                    and float(value).is_integer()):
                value = int(value)           # 20.0 is 20 frames
            vals.append(check_integer(value, f"PhaseFrames: {name}", min_val=2))
        return super().__new__(cls, *vals)

    @property
    def step_frames(self) -> int:
        """Frames in one step: n1 + n2 + n3."""
        return self.n1 + self.n2 + self.n3

    @property
    def cycle_frames(self) -> int:
        """Frames in one gait cycle: 2 (n1 + n2 + n3)."""
        return 2 * self.step_frames

    @property
    def key_frames(self) -> dict:
        """Key-frame indices inside the cycle: ``'K1_left'`` = 0, ``'K2_left'`` = n1, ..."""
        n = self.step_frames
        out = {}
        for side, base in (("left", 0), ("right", n)):
            out[f"K1_{side}"] = base
            out[f"K2_{side}"] = base + self.n1
            out[f"K3_{side}"] = base + self.n1 + self.n2
        return out


#: Phase frames of a typical normal walk at 120 fps (a cycle of 130 frames, about 1.08 s).
DEFAULT_PHASE_FRAMES = PhaseFrames(26, 13, 26)
