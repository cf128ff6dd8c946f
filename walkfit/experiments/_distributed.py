"""Where experiment tasks run: in this process, in worker processes, or on a Dask cluster.

Every experiment in :mod:`walkfit.experiments` is cut into independent tasks (for Table 2 one
task is one cell: a clip, a local-search flag and a schedule, all of its runs as batched chains).
:func:`run_tasks` runs a top-level function over such tasks and returns the results **in task
order**, whichever way the work was split, so serial, process-parallel and Dask runs give the same
list for the same tasks. Each task carries its own seeds, so nothing depends on which worker ran it
or when.

Three back ends:

* ``jobs=1`` (default): a plain loop in this process;
* ``jobs=N > 1``: ``N`` worker processes through :mod:`joblib` (the loky back end, which reuses its
  workers between calls);
* ``scheduler=ADDRESS`` (or a ``distributed.Client``): a Dask cluster through ``dask.distributed``,
  an optional dependency imported only when a scheduler is given.
"""
from __future__ import annotations

import numbers
import os
from collections.abc import Callable, Sequence

from walkfit._validation import check_callable, check_integer
from walkfit.errors import InputError, InputTypeError

__all__ = ["run_tasks", "validate_jobs"]


def validate_jobs(jobs) -> int:
    """Check the number of worker processes.

    Parameters
    ----------
    jobs : int or None
        Number of processes, at least 1; ``None`` or ``-1`` means one per CPU core.

    Returns
    -------
    int
        The number of processes to use.

    Examples
    --------
    >>> validate_jobs(2)
    2
    >>> validate_jobs(None) == (os.cpu_count() or 1)
    True
    """
    if jobs is None or (isinstance(jobs, numbers.Integral) and not isinstance(jobs, bool)
                        and jobs == -1):
        return os.cpu_count() or 1
    if isinstance(jobs, numbers.Integral) and not isinstance(jobs, bool) and jobs < 1:
        raise InputError(f"jobs = {jobs!r} must be an integer >= 1 (or -1/None for all cores)")
    return check_integer(jobs, "jobs", min_val=1)


def _indexed_call(func, index, task):
    """Run ``func(task)`` and return ``(index, result)`` (top level, so it pickles)."""
    return index, func(task)


def run_tasks(func: Callable, tasks: Sequence, *, jobs=1, scheduler=None, progress=None) -> list:
    """Run ``func`` on every task and return the results in task order.

    Parameters
    ----------
    func : callable
        A top-level (picklable) function of one task.
    tasks : sequence
        The tasks, each picklable when ``jobs > 1`` or a scheduler is given.
    jobs : int or None, default 1
        Worker processes for the local back end (ignored when ``scheduler`` is given).
    scheduler : str or distributed.Client or None
        Address of a Dask scheduler (``'tcp://127.0.0.1:8786'``) or a connected client; the tasks
        then run on that cluster.
    progress : callable or None
        Called as ``progress(done, total)`` in this process each time a task finishes (and once
        with ``done=0`` before the first one).

    Returns
    -------
    list
        ``[func(t) for t in tasks]``, in the order of ``tasks``.

    Examples
    --------
    >>> run_tasks(abs, [-1, 2, -3])
    [1, 2, 3]
    """
    tasks = list(tasks)
    jobs = validate_jobs(jobs)
    check_callable(progress, "progress", allow_none=True)
    total = len(tasks)
    if progress is not None:
        progress(0, total)
    if total == 0:
        return []
    if scheduler is not None:
        return _run_dask(func, tasks, scheduler, progress)
    results = [None] * total
    if jobs == 1 or total == 1:
        for i, task in enumerate(tasks):
            results[i] = func(task)
            if progress is not None:
                progress(i + 1, total)
        return results
    from joblib import Parallel, delayed

    parallel = Parallel(n_jobs=min(jobs, total), backend="loky", return_as="generator_unordered")
    done = 0
    for index, result in parallel(delayed(_indexed_call)(func, i, t) for i, t in enumerate(tasks)):
        results[index] = result
        done += 1
        if progress is not None:
            progress(done, total)
    return results


def _run_dask(func, tasks, scheduler, progress):
    """The Dask back end of :func:`run_tasks`."""
    try:
        from distributed import Client, as_completed
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise ImportError(
            "scheduler= needs the optional dependency dask.distributed "
            "(pip install 'dask[distributed]')"
        ) from exc
    if isinstance(scheduler, str):
        if not scheduler.strip():
            raise InputError(f"scheduler must be a Dask scheduler address, got {scheduler!r}")
        client = Client(scheduler, set_as_default=False)
        owned = True
    elif isinstance(scheduler, Client):
        client = scheduler
        owned = False
    else:
        raise InputTypeError(
            "scheduler must be a Dask scheduler address (str) or a distributed.Client, "
            f"got {type(scheduler).__name__}"
        )
    try:
        futures = [
            client.submit(_indexed_call, func, i, t, pure=False) for i, t in enumerate(tasks)
        ]
        results = [None] * len(tasks)
        done = 0
        for future in as_completed(futures, loop=client.loop):
            index, result = future.result()
            results[index] = result
            done += 1
            if progress is not None:
                progress(done, len(tasks))
        return results
    finally:
        if owned:
            client.close()
