"""The SA neighbour definitions of walkfit.fitting._neighbours, and anneal's use of them."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.fitting import anneal, anneal_chains, calibrate_c
from walkfit.fitting._neighbours import ALL_ATTRIBUTE_SHARE, ALL_ATTRIBUTES, NEIGHBOURS, draw_moves
from walkfit.walk import NEIGHBOUR_STEPS

STEPS = np.asarray(NEIGHBOUR_STEPS, dtype=float)
N = 20_000


@pytest.fixture(scope="module")
def mixed():
    return draw_moves(np.random.default_rng(5), N, STEPS, "mixed")


def test_every_move_stays_within_the_neighbour_ranges(mixed):
    for neighbour in NEIGHBOURS:
        dims, moves, u = draw_moves(np.random.default_rng(1), 2000, STEPS, neighbour)
        assert moves.shape == (2000, STEPS.size) and dims.shape == u.shape == (2000,)
        assert np.all(np.abs(moves) <= STEPS)
        assert np.all((u >= 0) & (u < 1))


def test_one_attribute_moves_are_the_old_draws():
    # the definition walkfit had before 'mixed': dims, then uniform steps, then the uniforms
    rng = np.random.default_rng(11)
    dims0 = rng.integers(0, STEPS.size, size=500)
    deltas0 = rng.uniform(-1.0, 1.0, size=500) * STEPS[dims0]
    u0 = rng.random(500)
    dims, moves, u = draw_moves(np.random.default_rng(11), 500, STEPS, "one-attribute")
    np.testing.assert_array_equal(dims, dims0)
    np.testing.assert_array_equal(u, u0)
    expected = np.zeros_like(moves)
    expected[np.arange(500), dims0] = deltas0
    np.testing.assert_array_equal(moves, expected)


def test_mixed_share_and_shape_of_the_moves(mixed):
    dims, moves, _ = mixed
    every = dims == ALL_ATTRIBUTES
    share = every.mean()
    sd = np.sqrt(ALL_ATTRIBUTE_SHARE * (1 - ALL_ATTRIBUTE_SHARE) / N)
    assert abs(share - ALL_ATTRIBUTE_SHARE) < 4 * sd
    # one-attribute moves change only their dimension, uniformly over the dimensions
    one = ~every
    assert np.all(np.count_nonzero(moves[one], axis=1) <= 1)
    assert np.all(moves[one][np.arange(one.sum()), dims[one]] != 0)
    counts = np.bincount(dims[one], minlength=STEPS.size)
    expected = one.sum() / STEPS.size
    assert np.all(np.abs(counts - expected) < 5 * np.sqrt(expected))
    # all-attribute moves: every component moves; expected squared length 1 in neighbour ranges
    scaled = moves[every] / STEPS
    assert np.all(scaled != 0)
    sq = np.sum(scaled ** 2, axis=1)
    assert abs(sq.mean() - 1.0) < 4 * sq.std() / np.sqrt(sq.size)
    assert np.abs(scaled).max() <= np.sqrt(3.0 / STEPS.size)


def test_unknown_neighbour_is_rejected_with_its_name():
    f = lambda X: np.sum(X ** 2, axis=1)  # noqa: E731
    with pytest.raises(ValueError, match=r"neighbour = 'gauss' is not one of \('mixed', 'one-attribute'\)"):
        anneal(f, [1.0, 1.0], neighbour="gauss", iterations=10)
    with pytest.raises(ValueError, match="neighbour = None is not one of"):
        draw_moves(np.random.default_rng(0), 3, STEPS, neighbour=None)
    with pytest.raises(ValueError, match="neighbour = 'one' is not one of"):
        calibrate_c(f, [1.0, 1.0], t0=1.0, steps=[0.1, 0.1], neighbour="one")


def test_anneal_follows_the_drawn_moves_and_records_all_attribute_moves():
    f = lambda X: np.sum((X - 0.3) ** 2, axis=1)  # noqa: E731
    steps = np.array([0.1, 0.2, 0.05, 0.3])
    r = anneal(f, np.zeros(4), t0=1.0, c=10.0, iterations=300, steps=steps, seed=3,
               local_search=False)
    dims, moves, _ = draw_moves(np.random.default_rng(3), 300, steps, "mixed")
    np.testing.assert_array_equal(r.trace["dimension"].to_numpy(), dims)
    # each accepted iteration moved the current vector by exactly the drawn move
    prev = np.vstack([np.zeros(4), r.x_history[:-1]])
    acc = r.trace["accepted"].to_numpy()
    np.testing.assert_allclose(r.x_history[acc] - prev[acc], moves[acc], atol=1e-15)
    np.testing.assert_array_equal(r.x_history[~acc], prev[~acc])
    assert (dims == ALL_ATTRIBUTES).any() and (dims >= 0).any()
    assert r.settings["neighbour"] == "mixed"


def test_mixed_follows_a_diagonal_valley_better_than_one_attribute_moves():
    # a narrow valley along (1, 1, 1, 1): one-attribute moves must zig-zag along it
    def valley(X):
        along = X.sum(axis=1) / 2.0
        across = X - along[:, None] / 2.0
        return (along - 2.0) ** 2 + 50.0 * np.sum(across ** 2, axis=1)

    kw = dict(t0=1.0, c=50.0, iterations=600, steps=np.full(4, 0.2), local_search=False)
    ends = {nb: np.median([r.fun for r in anneal_chains(valley, np.zeros(4), seeds=range(9),
                                                        neighbour=nb, **kw)])
            for nb in NEIGHBOURS}
    assert ends["mixed"] < 0.5 * ends["one-attribute"], ends   # measured: 0.06 against 0.82
