"""Time a sweep on one and on two Dask workers: the flagship from 40 random starts.

`python -m bench.bench_sweep` (from the project root) plans `examples/sweeps/flagship.yaml`
(the flagship explorer, 2 worlds × 20 seeds, random free starts, at most 60 s simulated each,
stopping once every goal is reached) and runs it on a fresh `LocalCluster` of 1 and of 2
process workers, the worker counts taking turns over `--rounds` rounds (default 1). For each it
prints the cluster's start-up, the sweep's wall time from the first task submitted to the last
row written (the cluster already up), the CPU time the runs took in the workers and the load
average of the machine meanwhile, and at the end the ratio of the wall times (1 worker / 2
workers, best round each) beside the ratio of the CPU rates (worker CPU seconds per wall second),
which says how much of the second core the shared machine gave, and the runs in flight (the
runs' own wall times summed over the sweep's: how many ran at once). Every table is compared with
the first: the bytes are the same on any number of workers. Options: `--sweep FILE`,
`--seconds S` and `--seeds N` (shrink the sweep), `--workers 1 2`, `--rounds N`.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from ib2c.cli.sweep_command import _load
from ib2c.runtime.sweep_cluster import close_cluster, open_cluster, run_tasks
from ib2c.runtime.sweep_plan import plan, plan_digest
from ib2c.runtime.sweep_run import columns
from ib2c.runtime.sweep_table import SweepTable

ROOT = Path(__file__).resolve().parent.parent
SWEEP = ROOT / "examples" / "sweeps" / "flagship.yaml"


def measure(tasks, keys, workers: int, folder: Path) -> dict:
    """Run every task on a new local cluster of `workers`; the timings and the table's bytes."""
    digest = plan_digest(tasks)
    table = SweepTable(folder, columns(keys), digest, resume=False)
    began = time.perf_counter()
    client = open_cluster(workers, None, None)
    started = time.perf_counter()
    load_before = os.getloadavg()[0]
    cpu, walls = [], []

    def finished(task, outcome, worker):
        table.append(outcome.row, (str(task.index), repr(outcome.wall), repr(outcome.cpu),
                                   worker))
        cpu.append(outcome.cpu)
        walls.append(outcome.wall)

    def failed(task, error):
        raise RuntimeError(f"run {task.index} failed: {error}")

    try:
        run_tasks(client, tasks, digest, str(folder / "traces"), "none", finished, failed)
        wall = time.perf_counter() - started
    finally:
        close_cluster(client)
        table.finish()
    return {"workers": workers, "startup": started - began, "wall": wall, "cpu": sum(cpu),
            "in_flight": sum(walls) / wall,
            "load": (load_before + os.getloadavg()[0]) / 2,
            "table": (folder / "runs.csv").read_bytes()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sweep", default=str(SWEEP))
    parser.add_argument("--seconds", type=float, help="simulated time per run [s]")
    parser.add_argument("--seeds", type=int, help="the first N seeds of the sweep only")
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--rounds", type=int, default=1)
    args = parser.parse_args()
    loaded, code = _load(argparse.Namespace(sweep=args.sweep))
    if loaded is None:
        raise SystemExit(code)
    spec, robot, _ = loaded
    update = {}
    if args.seconds is not None:
        update["seconds"] = args.seconds
    if args.seeds is not None:
        update["seeds"] = spec.seeds[:args.seeds]
    spec = spec.model_copy(update=update)
    tasks = plan(spec, spec.path(spec.network), robot)
    keys = tuple(spec.params)
    print(f"{spec.sweep}: {len(tasks)} runs of at most {spec.seconds:g} s simulated, "
          f"{spec.controller} on {spec.backend}, {os.cpu_count()} cores")
    results = []
    with tempfile.TemporaryDirectory() as scratch:
        for round_number in range(args.rounds):
            for workers in args.workers:
                folder = Path(scratch) / f"{round_number}-{workers}"
                results.append(measure(tasks, keys, workers, folder))
    reference = results[0]["table"]
    print("| workers | round | cluster start-up [s] | sweep wall [s] | worker CPU [s] | "
          "CPU / wall | runs in flight | load average | table as 1st |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|:---|")
    for k, result in enumerate(results):
        print(f"| {result['workers']} | {k // len(args.workers) + 1} | {result['startup']:.2f} "
              f"| {result['wall']:.2f} | {result['cpu']:.2f} | "
              f"{result['cpu'] / result['wall']:.2f} | {result['in_flight']:.2f} | "
              f"{result['load']:.1f} | "
              f"{'same' if result['table'] == reference else 'DIFFERENT'} |")
    best = {workers: min((r for r in results if r["workers"] == workers),
                         key=lambda r: r["wall"]) for workers in args.workers}
    if 1 in best and 2 in best:
        one, two = best[1], best[2]
        print(f"speed-up 2 workers / 1: {one['wall'] / two['wall']:.2f}x by wall time; CPU "
              f"rate {two['cpu'] / two['wall']:.2f} vs {one['cpu'] / one['wall']:.2f} cores "
              f"({two['cpu'] / two['wall'] / (one['cpu'] / one['wall']):.2f}x)")
    if any(r["table"] != reference for r in results):
        raise SystemExit("the tables differ between worker counts")


if __name__ == "__main__":
    main()
