"""Neighbours of an attribute vector, from Table 1's neighbour ranges.

Two definitions, one per search (the paper names them but does not define them):

* **Hill climbing** ("all neighbours obtained by adjusting attribute d"): the two vectors
  ``x - r_d e_d`` and ``x + r_d e_d``, where ``r_d`` is attribute d's neighbour range
  (``walkfit.walk.NEIGHBOUR_STEPS``: 5 cm for lengths and points, 3 degrees for angles,
  0.05 for the ease exponent) and ``e_d`` the unit vector of dimension d.
* **Simulated annealing** ("a randomly selected neighbour"), two definitions
  (:data:`NEIGHBOURS`):

  - ``'one-attribute'``: pick one dimension ``d`` uniformly among the D = 14, and add a step
    drawn uniformly from ``[-r_d, +r_d]``.
  - ``'mixed'`` (the default): with probability :data:`ALL_ATTRIBUTE_SHARE` = 1/2 the
    one-attribute move above; otherwise every attribute moves at once, attribute d by a step
    uniform in ``[-a r_d, +a r_d]`` with ``a = sqrt(3 / D)`` (0.46 for D = 14; 1 when D < 3), a
    move in a random direction whose expected squared length, counted in neighbour ranges, is 1
    (for D >= 3). Either way no attribute moves by more than its neighbour range.

  The all-attribute moves let a chain follow the walk model's diagonal valleys (step length,
  forward and backward angles and the swing control points trade off against one another), which
  one-attribute moves can only zig-zag along. On the four CMU test clips, 1000-iteration fits with
  the paper's T0 and C end closer to the best known with ``'mixed'`` (59 of 60 runs within 5 %,
  against 41 of 60 with ``'one-attribute'``): docs/FITTING.md has the measurement
  (``python scripts/real_fits.py [--neighbour one-attribute]``).

  The candidate is *not* clipped to Table 1's box: a candidate outside it gets the objective's
  penalty and is (in practice) never accepted.

For a search, all random moves of a chain are drawn up front from the chain's generator by
:func:`draw_moves` (first the D-way choices, then the one-attribute steps, then, for ``'mixed'``,
the all-attribute draws and the all-attribute steps, then the acceptance uniforms), which makes a
run a pure function of its seed (``'one-attribute'`` draws the choices, the steps and the
uniforms, in that order).
"""
from __future__ import annotations

import numpy as np

from walkfit._validation import check_array, check_option
from walkfit.errors import InputError
from walkfit.walk._attributes import NEIGHBOUR_STEPS

#: Neighbour definitions of simulated annealing (see the module docstring).
NEIGHBOURS: tuple[str, ...] = ("mixed", "one-attribute")
#: The default neighbour definition.
DEFAULT_NEIGHBOUR: str = "mixed"
#: Probability that a ``'mixed'`` neighbour moves every attribute at once.
ALL_ATTRIBUTE_SHARE: float = 0.5
#: ``dims`` value of a move that changes every attribute.
ALL_ATTRIBUTES: int = -1


def default_steps() -> np.ndarray:
    """Table 1's neighbour ranges, ``walkfit.walk.NEIGHBOUR_STEPS``, shape (14,)."""

    return np.asarray(NEIGHBOUR_STEPS, dtype=float).copy()


def resolve_steps(steps, dim: int, objective=None) -> np.ndarray:
    """Neighbour ranges for a D-dimensional search, validated.

    Parameters
    ----------
    steps : array_like, shape (D,), or None
        Neighbour ranges, each finite and > 0; None: the objective's ``steps`` (a
        :class:`~walkfit.fitting.WalkObjective`'s: Table 1's, then its model's
        components'), or for an objective without them Table 1's (D must then be 14).
    dim : int
        D, the length of the search vector.
    objective : callable, optional
        The searched objective.

    Returns
    -------
    ndarray, shape (D,)
    """
    if steps is None:
        steps = getattr(objective, "steps", None)
    if steps is None and dim != len(default_steps()):
        raise InputError(f"steps: give the {dim} neighbour ranges of a {dim}-number search "
                         f"(the default, Table 1's, has {len(default_steps())})")
    s = default_steps() if steps is None else check_array(steps, "steps", shape=(dim,))
    if not np.all(s > 0):
        raise InputError(f"steps must all be > 0, got {s.tolist()}")
    return s


def all_attribute_scale(dim: int) -> float:
    """Largest step of a ``'mixed'`` all-attribute move, as a share of each neighbour range.

    ``min(1, sqrt(3 / dim))``: then the move's expected squared length, counted in neighbour
    ranges, is 1 (for ``dim >= 3``) and no attribute moves by more than its range.

    Examples
    --------
    >>> round(all_attribute_scale(14), 3), all_attribute_scale(2)
    (0.463, 1.0)
    """
    return min(1.0, float(np.sqrt(3.0 / dim)))


def check_neighbour(neighbour) -> str:
    """``neighbour`` if it is one of :data:`NEIGHBOURS`, else an InputError naming it."""
    return check_option(neighbour, "neighbour", NEIGHBOURS)


def draw_moves(rng: np.random.Generator, n: int, steps: np.ndarray,
               neighbour: str = DEFAULT_NEIGHBOUR):
    """Draw ``n`` random neighbour moves (the SA definitions) and ``n`` acceptance uniforms.

    Parameters
    ----------
    rng : numpy.random.Generator
    n : int
        Number of moves.
    steps : ndarray, shape (D,)
        Neighbour ranges.
    neighbour : {'mixed', 'one-attribute'}, default 'mixed'
        The neighbour definition (module docstring).

    Returns
    -------
    dims : ndarray of int, shape (n,)
        Dimension changed by each move, or :data:`ALL_ATTRIBUTES` (-1) for a move of every
        attribute.
    moves : ndarray, shape (n, D)
        The move added to the current vector; ``|moves[i, d]| <= steps[d]``.
    uniforms : ndarray, shape (n,)
        Uniforms in [0, 1) for the acceptance test.

    Examples
    --------
    >>> steps = np.array([1.0, 0.1])
    >>> dims, moves, u = draw_moves(np.random.default_rng(0), 6, steps)
    >>> moves.shape, bool(np.all(np.abs(moves) <= steps))
    ((6, 2), True)
    >>> one = dims >= 0   # one-attribute moves change only their dimension
    >>> bool(np.all(np.count_nonzero(moves[one], axis=1) == 1))
    True
    """
    neighbour = check_neighbour(neighbour)
    dim = steps.shape[0]
    dims = rng.integers(0, dim, size=n)
    deltas = rng.uniform(-1.0, 1.0, size=n) * steps[dims]
    moves = np.zeros((n, dim))
    moves[np.arange(n), dims] = deltas
    if neighbour == "mixed":
        every = rng.random(n) < ALL_ATTRIBUTE_SHARE
        spread = rng.uniform(-1.0, 1.0, size=(n, dim)) * (steps * all_attribute_scale(dim))
        moves[every] = spread[every]
        dims[every] = ALL_ATTRIBUTES
    uniforms = rng.random(n)
    return dims, moves, uniforms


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


def largest_component(move: np.ndarray, steps: np.ndarray) -> int:
    """The attribute a move changes most, counted in neighbour ranges (``argmax |move_d| / r_d``).

    Parameters
    ----------
    move : ndarray, shape (D,)
    steps : ndarray, shape (D,)
        Neighbour ranges.

    Returns
    -------
    int

    Examples
    --------
    >>> largest_component(np.array([0.03, -2.5]), np.array([0.05, 3.0]))
    1
    """
    return int(np.argmax(np.abs(move) / steps))
