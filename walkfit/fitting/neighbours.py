"""Neighbours of an attribute vector, from Table 1's neighbour ranges.

Two definitions, one per search (the paper names them but does not define them):

* **Hill climbing** ("all neighbours obtained by adjusting attribute d"): the two vectors
  ``x - r_d e_d`` and ``x + r_d e_d``, where ``r_d`` is attribute d's neighbour range
  (``walkfit.attributes.NEIGHBOUR_STEPS``: 5 cm for lengths and points, 3 degrees for angles,
  0.05 for the ease exponent) and ``e_d`` the unit vector of dimension d.
* **Simulated annealing** ("a randomly selected neighbour"): pick one dimension ``d`` uniformly
  among the D = 14, and add a step drawn uniformly from ``[-r_d, +r_d]``. The candidate is *not*
  clipped to Table 1's box: a candidate outside it gets the objective's penalty and is (in
  practice) never accepted.

For a search, all random moves of a chain are drawn up front from the chain's generator (first
the D-way choices, then the uniform steps, then the acceptance uniforms), which makes a run a pure
function of its seed.
"""
from __future__ import annotations

import numpy as np


def default_steps() -> np.ndarray:
    """Table 1's neighbour ranges, ``walkfit.attributes.NEIGHBOUR_STEPS``, shape (14,)."""
    from walkfit.attributes import NEIGHBOUR_STEPS

    return np.asarray(NEIGHBOUR_STEPS, dtype=float).copy()


def resolve_steps(steps, dim: int) -> np.ndarray:
    """Neighbour ranges for a D-dimensional search, validated.

    Parameters
    ----------
    steps : array_like, shape (D,), or None
        Neighbour ranges, each finite and > 0; None: Table 1's (D must then be 14).
    dim : int
        D, the length of the search vector.

    Returns
    -------
    ndarray, shape (D,)
    """
    s = default_steps() if steps is None else np.array(steps, dtype=float)
    if s.shape != (dim,):
        raise ValueError(f"steps must have shape ({dim},) to match x0, got {s.shape}")
    if not np.all(np.isfinite(s) & (s > 0)):
        raise ValueError(f"steps must all be finite and > 0, got {s.tolist()}")
    return s


def draw_moves(rng: np.random.Generator, n: int, steps: np.ndarray):
    """Draw ``n`` random neighbour moves (the SA definition) and ``n`` acceptance uniforms.

    Parameters
    ----------
    rng : numpy.random.Generator
    n : int
        Number of moves.
    steps : ndarray, shape (D,)
        Neighbour ranges.

    Returns
    -------
    dims : ndarray of int, shape (n,)
        Dimension changed by each move, uniform over ``range(D)``.
    deltas : ndarray, shape (n,)
        Step added to that dimension, uniform in ``[-steps[d], +steps[d]]``.
    uniforms : ndarray, shape (n,)
        Uniforms in [0, 1) for the acceptance test.

    Examples
    --------
    >>> dims, deltas, u = draw_moves(np.random.default_rng(0), 4, np.array([1.0, 0.1]))
    >>> dims.shape, bool(np.all(np.abs(deltas) <= np.array([1.0, 0.1])[dims]))
    ((4,), True)
    """
    dims = rng.integers(0, steps.shape[0], size=n)
    deltas = rng.uniform(-1.0, 1.0, size=n) * steps[dims]
    uniforms = rng.random(n)
    return dims, deltas, uniforms


def axis_neighbours(x: np.ndarray, d: int, steps: np.ndarray) -> np.ndarray:
    """The hill-climbing neighbours of ``x`` along dimension ``d``.

    Parameters
    ----------
    x : ndarray, shape (D,)
    d : int
    steps : ndarray, shape (D,)

    Returns
    -------
    ndarray, shape (2, D)
        ``x - steps[d] e_d`` and ``x + steps[d] e_d``.

    Examples
    --------
    >>> axis_neighbours(np.zeros(2), 1, np.array([1.0, 0.5]))
    array([[ 0. , -0.5],
           [ 0. ,  0.5]])
    """
    out = np.stack([x, x])
    out[0, d] -= steps[d]
    out[1, d] += steps[d]
    return out
