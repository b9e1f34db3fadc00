"""Run many simulations of a network over worlds, seeds and param values, on Dask.

`ib2c sweep SWEEP.yaml [-o DIR] [--workers N | --scheduler tcp://HOST:8786] [--keep-traces
failures|all|none] [--resume] [--dashboard PORT]`

The sweep file (`ib2c.runtime.sweep_description`, `ib2c schema --kind sweep`) names the
network, the worlds, the seeds, the params' grids and the stop conditions; every run is
planned up front (`ib2c.runtime.sweep_plan`) and run as a Dask task on a local cluster of
process workers or on the workers of a scheduler (`ib2c.runtime.sweep_cluster`). DIR (default
`out/sweeps/SWEEP/`) gets `runs.csv`, one row of metrics per run in run order
(`ib2c.runtime.sweep_run`), the same bytes on any number of workers, `timing.csv` (wall and CPU
time per run), `runs.parquet` with pyarrow, `report.html` (`ib2c.runtime.sweep_report`) and the
traces asked for in `traces/run-NNNNN/`. Ctrl-C stops the sweep keeping every row finished;
`--resume` runs only the runs the table lacks.
Exit codes: 0 done, 1 errors in the files or runs that failed, 2 usage or I/O problems,
130 interrupted.
"""

from __future__ import annotations

import sys
from pathlib import Path

from ib2c.cli.arguments import count
from ib2c.cli.common import (
    EXIT_ERRORS,
    EXIT_OK,
    EXIT_USAGE,
    load_checked,
    print_error,
    refuse_file,
)
from ib2c.cli.console import quiet, report
from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.report import visible

EXIT_INTERRUPTED = 130


def configure(parser) -> None:
    """Arguments of `ib2c sweep`."""
    parser.add_argument("sweep", metavar="SWEEP.yaml", help="the sweep file")
    parser.add_argument("-o", "--output", metavar="DIR",
                        help="output directory (default: out/sweeps/SWEEP/)")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=count, metavar="N",
                       help="process workers of the local cluster (default: one per core)")
    where.add_argument("--scheduler", metavar="tcp://HOST:8786",
                       help="run on the workers of this Dask scheduler instead (they read "
                       "and write the same paths)")
    parser.add_argument("--keep-traces", choices=("failures", "all", "none"),
                        default="failures", help="keep the trace files of the runs that did "
                        "not succeed, of all runs or of none (default failures)")
    parser.add_argument("--resume", action="store_true",
                        help="keep the rows of DIR's table and run only the runs it lacks")
    parser.add_argument("--dashboard", type=count, metavar="PORT",
                        help="serve the local cluster's Dask dashboard on 127.0.0.1:PORT")


def _load(args):
    """The sweep, its document and the checked network; None and an exit code on errors."""
    from ib2c.runtime.sweep_description import load_sweep, missing_files
    from ib2c.runtime.sweep_plan import param_diagnostics
    from ib2c.runtime.world_description import load_world

    if refuse_file(args.sweep):
        return None, EXIT_USAGE
    try:
        spec, document = load_sweep(args.sweep)
    except DiagnosticError as error:
        print_error(error)
        return None, EXIT_ERRORS
    missing = missing_files(spec, document.root)
    if missing:
        print_error(DiagnosticError(missing))
        return None, EXIT_USAGE
    robot = spec.path(spec.robot) if spec.robot else None
    result, code = load_checked(spec.path(spec.network), robot=robot)
    if result is None:
        return None, code
    assert result.ir is not None
    problems = param_diagnostics(spec, document, result.ir)
    if problems:
        print_error(DiagnosticError(problems))
        return None, EXIT_ERRORS
    if robot is None and result.ir.robot is None:
        print(visible(f"ib2c: {args.sweep}: the sweep needs a robot: name one in `robot:` or "
                      "in the network's `robot:`"), file=sys.stderr)
        return None, EXIT_ERRORS
    for world in spec.worlds:
        if refuse_file(spec.path(world)):
            return None, EXIT_USAGE
        try:
            load_world(spec.path(world))
        except DiagnosticError as error:
            print_error(error)
            return None, EXIT_ERRORS
    return (spec, robot, result.ir), EXIT_OK


def run(args) -> int:
    """Plan the sweep, run what the table lacks, write the table and the report."""
    from ib2c.runtime.sweep_cluster import close_cluster, open_cluster, run_tasks
    from ib2c.runtime.sweep_plan import plan, plan_digest
    from ib2c.runtime.sweep_report import Table, write_report
    from ib2c.runtime.sweep_run import columns
    from ib2c.runtime.sweep_table import ResumeRefused, SweepTable

    loaded, code = _load(args)
    if loaded is None:
        return code
    spec, robot, ir = loaded
    tasks = plan(spec, spec.path(spec.network), robot)
    digest = plan_digest(tasks)
    folder = Path(args.output) if args.output else Path("out") / "sweeps" / spec.sweep
    try:
        table = SweepTable(folder, columns(tuple(spec.params)), digest, resume=args.resume)
    except ResumeRefused as error:
        print(visible(f"ib2c: --resume: {error}"), file=sys.stderr)
        return EXIT_USAGE
    except OSError as error:
        print(visible(f"ib2c: {folder}: {error.strerror or error}"), file=sys.stderr)
        return EXIT_USAGE
    remaining = [task for task in tasks if task.index not in table.done]
    failures: list[str] = []
    interrupted = False
    client = None
    bar = _bar(len(tasks), len(tasks) - len(remaining), spec.sweep)

    def finished(task, outcome, worker: str) -> None:
        table.append(outcome.row, (str(task.index), repr(outcome.wall), repr(outcome.cpu),
                                   worker))
        bar.update(1)

    def failed(task, error: BaseException) -> None:
        failures.append(f"run {task.index} ({task.replay_command()}): "
                        f"{type(error).__name__}: {error}")
        bar.set_postfix_str(f"failed {len(failures)}")

    try:
        if remaining:
            client = open_cluster(args.workers, args.scheduler, args.dashboard)
            run_tasks(client, remaining, digest, str(folder.resolve() / "traces"), args.keep_traces,
                      finished, failed)
    except KeyboardInterrupt:
        interrupted = True
    except OSError as error:  # the scheduler's address
        print(visible(f"ib2c: --scheduler {args.scheduler}: {error}"), file=sys.stderr)
        return EXIT_USAGE
    finally:
        bar.close()
        table.finish()
        if client is not None:
            close_cluster(client)
    for line in failures[:5]:
        print(visible(f"ib2c: {line}", 600), file=sys.stderr)
    rows = Table(table.columns, [table.rows[k] for k in sorted(table.rows)])
    write_report(folder / "report.html", spec.sweep, rows,
                 {task.index: task.replay_command() for task in tasks}, len(failures))
    succeeded = int(rows.number("success").sum()) if rows.rows else 0
    report(f"{spec.sweep}: {len(rows.rows)}/{len(tasks)} runs in {folder / 'runs.csv'} "
           f"({len(rows.rows) - (len(tasks) - len(remaining))} new), {succeeded} succeeded"
           + (f", {len(failures)} failed without a row" if failures else "")
           + f"; report {folder / 'report.html'}")
    if interrupted:
        print(f"ib2c: interrupted: {len(rows.rows)} of {len(tasks)} runs in the table; "
              "--resume runs the rest", file=sys.stderr)
        return EXIT_INTERRUPTED
    return EXIT_ERRORS if failures else EXIT_OK


def _bar(total: int, done: int, label: str):
    """The sweep's progress bar: runs done of all, failures, ETA (tqdm's)."""
    from tqdm import tqdm

    bar = tqdm(total=total, initial=done, desc=label, unit=" runs", file=sys.stderr,
               dynamic_ncols=True, disable=quiet() or not sys.stderr.isatty(), mininterval=0.2)
    bar.set_postfix_str("failed 0")
    return bar
