"""The paper's experiments: Table 2, Figures 8-11, the peers' comparison, and where they run.

* :mod:`walkfit.experiments.table2`: :func:`run_table2` (styles x local search x schedule x runs,
  batched chains, processes or Dask), :class:`Table2Result`, seed bookkeeping;
* :mod:`walkfit.experiments.peers`: :func:`compare_peers` (scipy's optimisers and CMA-ES on the
  same objective and evaluation budget), :func:`summarise_peers`;
* :mod:`walkfit.experiments.figures`: plotly figures of Fig. 8-11, a T0 x C heat map and Table 2
  box plots, with the runs that feed them;
* :mod:`walkfit.experiments.distributed`: :func:`run_tasks` (serial, joblib processes, Dask).
"""
from walkfit.experiments.distributed import run_tasks
from walkfit.experiments.peers import PEERS, available_peers, compare_peers, run_peer, summarise_peers
from walkfit.experiments.table2 import (
    PAPER_TABLE2_SCHEDULES,
    STYLE_OF_TRIAL,
    Table2Result,
    cell_seeds,
    derive_seed,
    resolve_references,
    run_table2,
)

__all__ = [
    "run_tasks",
    "PEERS",
    "available_peers",
    "compare_peers",
    "run_peer",
    "summarise_peers",
    "PAPER_TABLE2_SCHEDULES",
    "STYLE_OF_TRIAL",
    "Table2Result",
    "cell_seeds",
    "derive_seed",
    "resolve_references",
    "run_table2",
]
