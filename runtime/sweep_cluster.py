"""The sweep's runs on Dask: a local cluster of process workers by default, or a scheduler.

`open_cluster(workers, scheduler, dashboard)` gives a `distributed.Client`: with no scheduler
a `LocalCluster` of `workers` process workers (default: one per core), one thread each (a run
holds the GIL the whole time, so threads would only take turns), its scheduler and dashboard
on 127.0.0.1 only (the dashboard off unless asked for); with `tcp://HOST:8786` the client of
that scheduler and the workers started there (`dask scheduler`, `dask worker`; they must read
the network, robot and world files, and write the traces, at the same paths).

`run_tasks` submits every run as its own task: the task carries the `RunTask`, plain data,
never a simulator; its key is unique to the plan and the run (`pure=False` besides), so a rerun
or a second sweep never finds another's result under it. A worker that dies mid-run (killed,
out of memory) takes its tasks with it and the scheduler gives them to another worker, up to
`distributed.scheduler.allowed-failures` times (3), after which the run counts as failed and has
no row; `--resume` tries it again. Each result is handed to `on_outcome` once, as it arrives.
"""

from __future__ import annotations

import logging
import os
import signal
import threading
from collections.abc import Callable, Iterable

from ib2c.runtime.sweep_plan import RunTask
from ib2c.runtime.sweep_run import RunOutcome, simulate


def open_cluster(workers: int | None, scheduler: str | None, dashboard: int | None):
    """A connected `distributed.Client` (its `cluster` is the local one, or None).

    Args:
        workers: process workers of the local cluster (default: the machine's cores).
        scheduler: the address of a running scheduler instead, `tcp://HOST:PORT`.
        dashboard: serve the local cluster's dashboard on 127.0.0.1 at this port.
    """
    from distributed import Client, LocalCluster

    if scheduler is not None:
        return Client(scheduler, timeout="20s")
    # Without the dashboard the scheduler still serves its health routes: on a free port of
    # 127.0.0.1, not on 8787, which another cluster of the machine may hold.
    cluster = LocalCluster(
        n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
        host="127.0.0.1", scheduler_port=0, silence_logs=logging.ERROR,
        dashboard_address=f"127.0.0.1:{dashboard}" if dashboard is not None else None,
        scheduler_kwargs=None if dashboard is not None else {
            "dashboard": False, "dashboard_address": "127.0.0.1:0"},
        preload=[__name__])
    return Client(cluster)


def dask_setup(worker) -> None:
    """In every local worker process: leave Ctrl-C to the sweep's own process.

    The terminal sends SIGINT to the whole process group, the local workers included; the
    sweep's process cancels the runs and closes the cluster, so a worker need not die of it
    (with a traceback on the terminal) before its nanny closes it.
    """
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def close_cluster(client) -> None:
    """Close the client and, for a local cluster, its workers and scheduler."""
    cluster = client.cluster
    client.close()
    if cluster is not None:
        cluster.close()


def run_tasks(client, tasks: Iterable[RunTask], digest: str, traces: str, keep: str,
              on_outcome: Callable[[RunTask, RunOutcome, str], None],
              on_failure: Callable[[RunTask, BaseException], None]) -> None:
    """Run every task on the cluster; report each outcome (with its worker) or failure once.

    A KeyboardInterrupt cancels the tasks not yet done and propagates.
    """
    from distributed import as_completed

    pending = {}
    for task in tasks:
        future = client.submit(simulate, task, traces, keep, key=f"ib2c-run-{digest[:16]}-"
                               f"{task.index}", pure=False)
        pending[future.key] = (future, task)
    try:
        for future in as_completed([future for future, _ in pending.values()]):
            _, task = pending.pop(future.key)
            if future.status == "error":
                on_failure(task, future.exception())
            else:
                where = client.who_has(future).get(future.key, ())
                on_outcome(task, future.result(), where[0] if where else "")
            future.release()
    except BaseException:
        client.cancel([future for future, _ in pending.values()], force=True)
        raise
