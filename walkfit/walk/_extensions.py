"""Extensions of the paper's walk: optional attributes for what its model cannot do.

The paper's walk (:mod:`walkfit.walk._walk_model`, 14 numbers) has an upright, rigid torso, arms that
reach their extremes exactly at the heel strikes, a hip that is over the stance ankle exactly
when the legs cross, a root that never moves sideways, and a left side that is the mirror image
of the right. Fitting real walks shows what each of these costs (:mod:`walkfit.fitting._diagnosis`,
``docs/RESULTS.md``, "What the model misses"). Each extension here adds one rule that lifts one
of these limits:

=====================  =============================================================================
extension              rule (``docs/WALK_GENERATOR.md``, "Extensions")
=====================  =============================================================================
``arm_lag``            the arms reach their rearmost and foremost a share of a step after the
                       heel strikes
``crossing_lead``      at K1 the stance leg is already past the vertical: the hip passes over
                       the stance ankle before the swing foot does
``torso_lean``         the torso leans forward and sideways by a constant angle about the root
``arm_asymmetry``      the left arm swings through a wider or narrower range, about another
                       centre, than the right
``pelvis_sway``        the root sways sideways over the stance foot, once a cycle; the feet stay
                       on their tracks (the legs tilt)
``elbow_flexion``      more or less elbow flexion at the arm's rearmost and per degree of swing
                       than the paper's rule
``torso_sway``         the torso pitches twice a cycle and rolls once a cycle about the root
=====================  =============================================================================

Each extension has one or more **components**, named numbers with a unit, a range, a neighbour
step and a **neutral value**: with every component at its neutral value the walk is exactly the
paper's, bit for bit (``tests/test_extensions.py``). An extended attribute vector is the paper's
14 numbers followed by the :data:`COMPONENT_NAMES` values (:class:`Extensions`); a
:class:`ModelSpec` says which extensions a fit searches (the others stay neutral) and gives the
search vector's names, bounds, neighbour steps and defaults from one place.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from walkfit.errors import InputError, InputTypeError
from walkfit.walk._attributes import NEIGHBOUR_STEPS, VECTOR_NAMES, bounds, default_attributes
from walkfit.walk._walk_model import NEUTRAL, Extensions

# ---------------------------------------------------------------------------------------------
# The components and the extensions
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Component:
    """One number of an extension.

    Attributes
    ----------
    name : str
        The field of :class:`Extensions` (and its name in an extended vector).
    label : str
        A short label for tables and sliders.
    unit : str
        ``'deg'``, ``'m'``, ``'step'`` (a share of a step's frames) or ``''``.
    neutral : float
        The value at which the rule leaves the paper's walk unchanged.
    lower, upper : float
        The searched range.
    step : float
        The neighbour step of hill climbing and annealing (as Table 1's for the 14).
    description : str
    """

    name: str
    label: str
    unit: str
    neutral: float
    lower: float
    upper: float
    step: float
    description: str


@dataclass(frozen=True)
class Extension:
    """An optional rule of the walk and its components.

    Attributes
    ----------
    name : str
    label : str
    description : str
        What the rule does.
    components : tuple of Component
    """

    name: str
    label: str
    description: str
    components: tuple

    @property
    def component_names(self) -> tuple:
        """The names of its components, in order."""
        return tuple(c.name for c in self.components)


#: The extensions, in the order of their components in an extended vector.
EXTENSIONS: tuple = (
    Extension("arm_lag", "Arm swing lag",
              "The arms reach their rearmost and foremost angles this share of a step after the "
              "heel strikes (the paper's arms reach them at the heel strikes).",
              (Component("arm_lag", "Arm lag", "step", 0.0, -0.5, 0.5, 0.02,
                         "Delay of the arm swing behind the legs, as a share of a step's frames "
                         "(N = n1 + n2 + n3); positive: the arms lag."),)),
    Extension("crossing_lead", "Hip lead at the crossing",
              "At K1 (the legs cross) the stance leg is already this angle past the vertical: "
              "the hip passes over the stance ankle before the swing ankle passes it (the paper's "
              "hip is over the stance ankle at K1).",
              (Component("crossing_lead", "Crossing lead", "deg", 0.0, -15.0, 15.0, 1.0,
                         "The stance leg's angle from the vertical at K1, hip ahead positive."),)),
    Extension("torso_lean", "Torso lean",
              "The torso (root to neck base, with the head and the shoulders) leans by a constant "
              "angle about the root; the arms hang from the leaning shoulders.",
              (Component("torso_lean_forward", "Lean forward", "deg", 0.0, -30.0, 30.0, 1.0,
                         "The torso's constant forward lean (backward negative)."),
               Component("torso_lean_left", "Lean left", "deg", 0.0, -15.0, 15.0, 1.0,
                         "The torso's constant lean to the walker's left (right negative)."))),
    Extension("arm_asymmetry", "Arm asymmetry",
              "The left arm swings through a wider (or narrower) range than the right, about "
              "another centre; the paper's arms are mirror images.",
              (Component("arm_swing_difference", "Swing difference", "deg", 0.0, -90.0, 90.0, 3.0,
                         "The left arm's swing range minus the right's; each is the arm waving "
                         "angle plus or minus half of it."),
               Component("arm_centre_difference", "Centre difference", "deg", 0.0, -30.0, 30.0, 1.0,
                         "The left arm's swing centre minus the right's (forward positive); each "
                         "is ARM_CENTRE_DEG plus or minus half of it."))),
    Extension("pelvis_sway", "Pelvis sway",
              "The root sways sideways over the stance foot once a cycle, "
              "x(f) = a cos(2 pi f / F) + b sin(2 pi f / F) at cycle frame f of F; the feet stay "
              "on their tracks, each leg tilting about the forward axis through its hip.",
              (Component("pelvis_sway_cos", "Sway at K1", "m", 0.0, -0.1, 0.1, 0.005,
                         "a: the root's sideways offset at the left step's K1 (to the left "
                         "positive; over the right foot, which stands then, negative)."),
               Component("pelvis_sway_sin", "Sway a quarter cycle on", "m", 0.0, -0.1, 0.1, 0.005,
                         "b: the root's sideways offset a quarter cycle after K1."))),
    Extension("elbow_flexion", "Elbow flexion",
              "More or less elbow flexion at the arm's rearmost and rise per degree the arm is "
              "ahead of it than the paper's 15 degrees and 0.5 (ELBOW_REST_DEG, ELBOW_GAIN).",
              (Component("elbow_rest_offset", "Elbow at the rearmost, added", "deg", 0.0, -45.0, 75.0,
                         3.0, "Elbow flexion with the upper arm at its rearmost, added to the "
                         "paper's ELBOW_REST_DEG (15 degrees)."),
               Component("elbow_gain_offset", "Elbow gain, added", "", 0.0, -1.5, 1.5, 0.05,
                         "Flexion per degree the upper arm is ahead of its rearmost, added to the "
                         "paper's ELBOW_GAIN (0.5)."))),
    Extension("torso_sway", "Torso sway",
              "The torso pitches twice a cycle and rolls once a cycle about the root: "
              "pitch(f) = a cos(4 pi f / F) + b sin(4 pi f / F), "
              "roll(f) = c cos(2 pi f / F) + d sin(2 pi f / F).",
              (Component("torso_pitch_cos", "Pitch at K1", "deg", 0.0, -15.0, 15.0, 1.0,
                         "a: the pitch wave's value (forward positive) at each K1."),
               Component("torso_pitch_sin", "Pitch an eighth cycle on", "deg", 0.0, -15.0, 15.0, 1.0,
                         "b: the pitch wave's value an eighth of a cycle after each K1."),
               Component("torso_roll_cos", "Roll at K1", "deg", 0.0, -15.0, 15.0, 1.0,
                         "c: the roll wave's value (to the left positive) at the left step's K1."),
               Component("torso_roll_sin", "Roll a quarter cycle on", "deg", 0.0, -15.0, 15.0, 1.0,
                         "d: the roll wave's value a quarter cycle after the left step's K1."))),
)
#: Extensions by name.
EXTENSION_BY_NAME: dict = {e.name: e for e in EXTENSIONS}
#: Every component, in the order of an extended vector.
COMPONENTS: tuple = tuple(c for e in EXTENSIONS for c in e.components)
#: Component names, in the order of an extended vector (after the paper's 14).
COMPONENT_NAMES: tuple = tuple(c.name for c in COMPONENTS)
#: The names of a full extended vector: the paper's 14, then every component.
EXTENDED_NAMES: tuple = VECTOR_NAMES + COMPONENT_NAMES
#: Length of a full extended vector.
EXTENDED_SIZE: int = len(EXTENDED_NAMES)
#: Every component at its neutral value, in order (read-only).
NEUTRAL_VALUES: np.ndarray = np.array([c.neutral for c in COMPONENTS])
NEUTRAL_VALUES.flags.writeable = False

assert tuple(f.name for f in fields(Extensions)) == COMPONENT_NAMES, "Extensions' fields follow COMPONENTS"
assert Extensions().to_vector().tolist() == NEUTRAL_VALUES.tolist(), "Extensions' defaults must be neutral"


def split_vector(vector):
    """A paper (14,) or full extended (14 + E,) vector as ``(paper 14-vector, Extensions)``.

    Examples
    --------
    >>> v = default_attributes().to_vector()
    >>> split_vector(v)[1].is_neutral, split_vector(np.concatenate([v, NEUTRAL_VALUES]))[1].is_neutral
    (True, True)
    """
    values = np.asarray(vector, dtype=float)
    if values.shape == (len(VECTOR_NAMES),):
        return values, NEUTRAL
    if values.shape == (EXTENDED_SIZE,):
        return values[:len(VECTOR_NAMES)], Extensions.from_vector(values[len(VECTOR_NAMES):])
    raise InputError(f"an attribute vector must have shape ({len(VECTOR_NAMES)},) (the paper's walk) "
                     f"or ({EXTENDED_SIZE},) (with every extension), got shape {values.shape}")


# ---------------------------------------------------------------------------------------------
# Which extensions a fit searches
# ---------------------------------------------------------------------------------------------

class ModelSpec:
    """A walk model to fit: the paper's 14 attributes plus some extensions.

    The search vector is the paper's 14 numbers followed by the components of the chosen
    extensions (in :data:`EXTENSIONS` order, whatever order they are given in); every other
    component stays at its neutral value.

    Parameters
    ----------
    extensions : iterable of str, or 'all'
        Names of :data:`EXTENSIONS` (default none: the paper's model).

    Attributes
    ----------
    extensions : tuple of str
    names : tuple of str
        The search vector's names.
    dim : int
        Its length, 14 + the chosen components.
    steps : ndarray, shape (dim,)
        Neighbour steps (Table 1's, then the components').

    Examples
    --------
    >>> m = ModelSpec(["torso_lean", "arm_lag"])
    >>> m.extensions, m.dim, m.names[14:]
    (('arm_lag', 'torso_lean'), 17, ('arm_lag', 'torso_lean_forward', 'torso_lean_left'))
    >>> m.full_vectors(np.zeros((1, 17))).shape
    (1, 28)
    >>> ModelSpec().is_paper, ModelSpec("all").dim
    (True, 28)
    """

    def __init__(self, extensions=()):
        if isinstance(extensions, str):
            extensions = [e.name for e in EXTENSIONS] if extensions == "all" else [extensions]
        try:
            chosen = set(extensions)
        except TypeError:
            raise InputTypeError(f"extensions must be names of extensions or 'all', "
                                 f"got {extensions!r}") from None
        unknown = sorted(str(n) for n in chosen if n not in EXTENSION_BY_NAME)
        if unknown:
            raise InputError(f"extensions: unknown extension(s) {unknown}; known: "
                             f"{[e.name for e in EXTENSIONS]}")
        self.extensions = tuple(e.name for e in EXTENSIONS if e.name in chosen)
        components = [c for e in EXTENSIONS if e.name in chosen for c in e.components]
        self.components = tuple(components)
        self.names = VECTOR_NAMES + tuple(c.name for c in components)
        self.dim = len(self.names)
        self._columns = np.array([COMPONENT_NAMES.index(c.name) for c in components], dtype=np.intp)
        self.steps = np.concatenate([NEIGHBOUR_STEPS, [c.step for c in components]])
        self.steps.flags.writeable = False

    @property
    def is_paper(self) -> bool:
        """Whether this is the paper's model (no extension)."""
        return not self.extensions

    @property
    def name(self) -> str:
        """``'paper'``, ``'all'`` or the extensions' names joined by commas (what ``--model`` takes)."""
        if self.is_paper:
            return "paper"
        if len(self.extensions) == len(EXTENSIONS):
            return "all"
        return ",".join(self.extensions)

    def bounds(self, leg_length) -> tuple:
        """Lower and upper bounds of the search vector, each (dim,): Table 1's, then the components'."""
        lower, upper = bounds(leg_length)
        return (np.concatenate([lower, [c.lower for c in self.components]]),
                np.concatenate([upper, [c.upper for c in self.components]]))

    def default_vector(self, skeleton=None) -> np.ndarray:
        """The paper's default attributes for the skeleton, then every chosen component neutral."""
        return np.concatenate([default_attributes(skeleton).to_vector(),
                               [c.neutral for c in self.components]])

    def full_vectors(self, X) -> np.ndarray:
        """Search vectors (B, dim) as full extended vectors (B, 14 + E), the rest neutral.

        The paper's model gives its 14 columns unchanged (the generator's paper path).
        """
        X = np.asarray(X, dtype=float)
        if X.ndim != 2 or X.shape[1] != self.dim:
            raise InputError(f"search vectors of {self!r} must have shape (B, {self.dim}), got {X.shape}")
        if self.is_paper:
            return X
        out = np.empty((X.shape[0], EXTENDED_SIZE))
        out[:, :len(VECTOR_NAMES)] = X[:, :len(VECTOR_NAMES)]
        out[:, len(VECTOR_NAMES):] = NEUTRAL_VALUES
        out[:, len(VECTOR_NAMES) + self._columns] = X[:, len(VECTOR_NAMES):]
        return out

    def full_vector(self, x) -> np.ndarray:
        """One search vector (dim,) as a full vector: (14,) for the paper's model, else (14 + E,)."""
        return self.full_vectors(np.asarray(x, dtype=float)[None, :])[0]

    def search_vector(self, full) -> np.ndarray:
        """The search vector (dim,) of a full vector (14,) or (14 + E,): the chosen columns."""
        paper, extensions = split_vector(full)
        return np.concatenate([paper, extensions.to_vector()[self._columns]])

    def __eq__(self, other):
        return isinstance(other, ModelSpec) and other.extensions == self.extensions

    def __hash__(self):
        return hash(self.extensions)

    def __repr__(self) -> str:
        return f"ModelSpec({list(self.extensions)!r})"


#: The paper's model: the 14 attributes of Table 1.
PAPER_MODEL = ModelSpec()


#: The extensions that pay: all seven. Left out of the full model, each raises the best objective
#: by 10 % or more on at least two of the eight walking clips (the ablation, ``scripts/ablation.py``;
#: ``docs/RESULTS.md``, "What the model misses: the ablation", which also names the candidate rules
#: that did not pay).
KEPT_EXTENSIONS: tuple = tuple(e.name for e in EXTENSIONS)
