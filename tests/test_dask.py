"""The Table 2 grid on a Dask LocalCluster gives the same table as the local run."""
from __future__ import annotations

import pandas as pd
import pytest

distributed = pytest.importorskip("distributed", reason="dask.distributed is an optional extra")

from test_table2 import SETTINGS, drop_wall, grid_clips, objective_factory  # noqa: E402
from walkfit.experiments import run_table2, run_tasks  # noqa: E402


def square(x):
    return x * x


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                                  host="127.0.0.1", dashboard_address=None) as c:
        yield c


def test_run_tasks_on_dask_keeps_task_order(cluster):
    done = []
    out = run_tasks(square, list(range(7)), scheduler=cluster.scheduler_address,
                    progress=lambda d, n: done.append(d))
    assert out == [x * x for x in range(7)]
    assert done == list(range(8))


def test_dask_table_equals_local_table(cluster):
    clips = grid_clips()
    local = run_table2(clips, seed=3, objective_factory=objective_factory(), **SETTINGS)
    with distributed.Client(cluster, set_as_default=False) as client:
        remote = run_table2(clips, seed=3, objective_factory=objective_factory(),
                            scheduler=client, **SETTINGS)
    by_address = run_table2(clips, seed=3, objective_factory=objective_factory(),
                            scheduler=cluster.scheduler_address, **SETTINGS)
    for other in (remote, by_address):
        pd.testing.assert_frame_equal(local.table, other.table)
        pd.testing.assert_frame_equal(drop_wall(local.runs), drop_wall(other.runs))


def test_bad_scheduler_is_rejected():
    with pytest.raises(TypeError, match="scheduler"):   # a number is the wrong type
        run_tasks(square, [1], scheduler=42)
    with pytest.raises(ValueError, match="scheduler"):
        run_tasks(square, [1], scheduler="  ")
