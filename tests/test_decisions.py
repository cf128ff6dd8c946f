"""The annealing-step table: each SA decision read back from a FitResult, with its arithmetic."""
from __future__ import annotations

import numpy as np
import pytest

from test_annealing import Counted, bumpy
from walkfit.errors import InputError, InputTypeError
from walkfit.fitting import ALL_ATTRIBUTES, anneal, draw_moves, hill_climb
from walkfit.fitting._decisions import DECISION_COLUMNS, decision_table

STEPS = np.array([0.2, 0.3, 0.1])


@pytest.fixture(scope="module")
def run():
    return anneal(Counted(bumpy), [1.5, -1.0, 0.5], t0=1.0, c=5.0, iterations=400, steps=STEPS,
                  seed=23)


def test_the_table_has_one_row_per_sa_iteration_numbered_as_in_the_run(run):
    table = decision_table(run)
    assert tuple(table.columns) == DECISION_COLUMNS
    assert run.n_local > 0 and len(table) == run.nit - run.n_local
    np.testing.assert_array_equal(table["iteration"], np.arange(run.n_local, run.nit))


def test_each_row_is_the_seeds_draw_and_its_arithmetic(run):
    table = decision_table(run)
    dims, moves, uniforms = draw_moves(np.random.default_rng(23), len(table), STEPS, "mixed")
    np.testing.assert_array_equal(table["dimension"], dims)
    np.testing.assert_array_equal(table["uniform"], uniforms)
    # the neighbour's value is the objective at the vector before the iteration plus its move
    before = np.vstack([run.x0, run.x_history[:-1]])[run.n_local:]
    np.testing.assert_allclose(table["f_neighbour"], bumpy(before + moves), rtol=1e-12)
    np.testing.assert_allclose(table["f_current"], bumpy(before), rtol=1e-12)
    np.testing.assert_allclose(table["delta"], table["f_neighbour"] - table["f_current"],
                               rtol=1e-9, atol=1e-15)
    one = dims != ALL_ATTRIBUTES
    assert one.any() and (~one).any()
    np.testing.assert_array_equal(table["step"][one], moves[one, dims[one]])
    np.testing.assert_array_equal(table["from"][one], before[one, dims[one]])
    np.testing.assert_allclose(table["to"][one] - table["from"][one], table["step"][one])
    assert table.loc[~one, ["from", "to", "step"]].isna().all().all()
    np.testing.assert_allclose(table["step_ranges"], np.linalg.norm(moves / STEPS, axis=1))


def test_the_probability_is_the_papers_rule_and_the_uniform_below_it_accepts(run):
    table = decision_table(run)
    de, temp = table["delta"].to_numpy(), table["temperature"].to_numpy()
    expected = np.where(de < 0, 1.0, np.where(temp > 0, np.exp(-5.0 * np.maximum(de, 0)
                                                                / np.where(temp > 0, temp, 1)), 0))
    np.testing.assert_allclose(table["probability"], expected, rtol=1e-12)
    assert (table["accepted"] == (table["uniform"] < table["probability"])).all()
    assert table["accepted"].any() and not table["accepted"].all()


def test_a_hill_climb_or_anything_else_has_no_decision_table():
    with pytest.raises(InputError, match="anneal"):
        decision_table(hill_climb(bumpy, [1.0, 1.0], steps=[0.1, 0.1]))
    with pytest.raises(InputTypeError, match="result"):
        decision_table("a trace")
