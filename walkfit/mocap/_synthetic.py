"""Synthetic targets: a walk generated from a hidden attribute vector, so the answer is known.

:func:`synthetic_reference` gives the app and the tests a reference that needs no download. It can
add what real data has and the model cannot fit exactly:

* ``noise``: independent Gaussian noise (standard deviation in metres) on every coordinate of
  every joint in every frame;
* ``sway``: a torso sway the procedural model cannot make. The upper body (``vl5`` and everything
  below it in the hierarchy: spine, head, arms) rolls about the forward (z) axis through the root
  by ``sway * sin(2 pi k / F)`` degrees at frame ``k`` of the ``F``-frame cycle: one lean to each
  side per cycle.
"""
from __future__ import annotations

import numpy as np

from walkfit._validation import as_rng, check_instance, check_integer, check_scalar
from walkfit.errors import InputError
from walkfit.mocap._asf_amc import CMU_FRAME_RATE
from walkfit.mocap._reference import ReferenceWalk
from walkfit.walk._attributes import (
    DEFAULT_PHASE_FRAMES,
    NEIGHBOUR_STEPS,
    PhaseFrames,
    bounds,
    default_attributes,
    validate_vector,
)
from walkfit.walk._generator import generate_positions
from walkfit.walk._skeleton import Skeleton, default_skeleton, limb_lengths

#: Default half-width of the random hidden vectors, in neighbour ranges around the defaults.
DEFAULT_SPREAD: float = 3.0
#: Frame rate of synthetic references: CMU's.
FRAME_RATE: float = CMU_FRAME_RATE
#: Largest amplitude of the synthetic torso sway, degrees.
MAX_SWAY_DEG: float = 45.0


def random_hidden_vector(skeleton, phase_frames, *, spread=DEFAULT_SPREAD, seed=None,
                         max_tries: int = 200) -> np.ndarray:
    """A random reachable attribute vector near the defaults.

    Each component is the default (:func:`walkfit.walk.default_attributes` for the
    skeleton) plus ``u * spread * r_d``, ``u`` uniform in [-1, 1] and ``r_d`` Table 1's neighbour
    range, clipped to Table 1's box; vectors the generator flags unreachable are redrawn.

    Parameters
    ----------
    skeleton : Skeleton
    phase_frames : PhaseFrames
    spread : float, default 3
        Half-width in neighbour ranges, >= 0.
    seed : int, Generator or None
    max_tries : int, default 200
        Draws before giving up (InputError).

    Returns
    -------
    ndarray, shape (14,)
    """
    spread = check_scalar(spread, "spread", min_val=0)
    max_tries = check_integer(max_tries, "max_tries", min_val=1)
    rng = as_rng(seed)
    base = default_attributes(skeleton).to_vector()
    lo, hi = bounds(limb_lengths(skeleton).leg_length)
    for _ in range(max_tries):
        x = np.clip(base + rng.uniform(-1.0, 1.0, base.shape) * spread * NEIGHBOUR_STEPS, lo, hi)
        _, unreachable = generate_positions(x[None], phase_frames, skeleton,
                                            joints=np.array([0]))
        if not bool(np.asarray(unreachable)[0]):
            return x
    raise InputError(f"no reachable vector found in {max_tries} draws with spread={spread}")


def _upper_body(skeleton: Skeleton) -> np.ndarray:
    """Indices of vl5 and its descendants."""
    top = skeleton.index("vl5")
    inside = np.zeros(skeleton.n_joints, dtype=bool)
    inside[top] = True
    for j in range(top + 1, skeleton.n_joints):
        p = skeleton.parents[j]
        if p >= 0 and inside[p]:
            inside[j] = True
    return np.flatnonzero(inside)


def synthetic_reference(hidden=None, phase_frames: PhaseFrames = DEFAULT_PHASE_FRAMES,
                        skeleton: Skeleton | None = None, noise: float = 0.0, sway: float = 0.0,
                        seed=None, spread: float = DEFAULT_SPREAD,
                        name: str = "synthetic") -> ReferenceWalk:
    """A reference cycle generated from a hidden attribute vector (known answer).

    Parameters
    ----------
    hidden : array_like, shape (14,), optional
        The hidden vector, inside Table 1's box. Default: :func:`random_hidden_vector` drawn
        with ``seed`` (random but reachable, within ``spread`` neighbour ranges of the defaults).
    phase_frames : PhaseFrames, default ``PhaseFrames(26, 13, 26)``
    skeleton : Skeleton, optional
        Default :func:`walkfit.walk.default_skeleton`.
    noise : float, default 0
        Standard deviation of Gaussian position noise, metres, >= 0.
    sway : float, default 0
        Amplitude of the upper-body roll, degrees, in [0, 45].
    seed : int, Generator or None
        One generator, used first for the hidden vector (when drawn), then for the noise.
    spread : float, default 3
        See :func:`random_hidden_vector`.
    name : str, default 'synthetic'

    Returns
    -------
    ReferenceWalk
        ``positions`` (F, 21, 3) with ``F = phase_frames.cycle_frames``, ``source='synthetic'``,
        ``hidden_vector`` the answer, ``frame_rate`` 120.

    Examples
    --------
    >>> ref = synthetic_reference(seed=1)
    >>> ref.positions.shape, ref.hidden_vector.shape
    ((130, 21, 3), (14,))
    >>> bool(np.all(synthetic_reference(seed=1).positions == ref.positions))
    True
    """
    check_instance(phase_frames, "phase_frames", PhaseFrames)
    skeleton = default_skeleton() if skeleton is None else check_instance(
        skeleton, "skeleton", Skeleton, "a Skeleton or None")
    noise = check_scalar(noise, "noise", min_val=0, unit="m")
    sway = check_scalar(sway, "sway", min_val=0, max_val=MAX_SWAY_DEG, unit="deg")
    rng = as_rng(seed)
    leg = limb_lengths(skeleton).leg_length
    if hidden is None:
        hidden = random_hidden_vector(skeleton, phase_frames, spread=spread, seed=rng)
    else:
        hidden = validate_vector(hidden, leg)
    pos, _ = generate_positions(np.asarray(hidden, dtype=float)[None], phase_frames, skeleton)
    pos = np.array(pos[0], dtype=float)  # (F, 21, 3)
    n = pos.shape[0]
    if sway > 0:
        theta = np.radians(sway) * np.sin(2 * np.pi * np.arange(n) / n)  # (F,)
        cos, sin = np.cos(theta)[:, None], np.sin(theta)[:, None]
        up = _upper_body(skeleton)
        root = pos[:, :1, :]
        rel = pos[:, up] - root
        x = cos * rel[..., 0] - sin * rel[..., 1]
        y = sin * rel[..., 0] + cos * rel[..., 1]
        pos[:, up, 0] = root[..., 0] + x
        pos[:, up, 1] = root[..., 1] + y
    if noise > 0:
        pos = pos + rng.normal(0.0, float(noise), pos.shape)
    return ReferenceWalk(
        name=name, positions=pos, skeleton=skeleton, phase_frames=phase_frames,
        frame_rate=FRAME_RATE, source="synthetic", key_frames=dict(phase_frames.key_frames),
        hidden_vector=np.array(hidden, dtype=float),
    )
