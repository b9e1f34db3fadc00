"""`ib2c sweep` on real Dask clusters: a local one, and a `dask scheduler` with two `dask worker`s.

The same sweep gives the same table bytes on one local worker, on the default local cluster,
on the scheduler's two workers and again after a resume; a worker killed mid-run loses no row
and doubles none; Ctrl-C keeps the rows finished. The network runs with dt = 0.05 s, so a run
of a few simulated seconds takes a fraction of a second of CPU.
"""

from __future__ import annotations

import csv
import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("distributed")

from ib2c.cli.main import main  # noqa: E402

FOLDER = Path("tests/fixtures/sweep").resolve()
WORLDS = Path("tests/worlds").resolve()


def write_sweep(folder: Path, *, seconds: float = 2.0, seeds: str = "0..1",
                goals: bool = True) -> Path:
    """A sweep of 2 worlds × 2 cruise speeds × the seeds, random starts."""
    path = folder / "sweep.yaml"
    path.write_text(f"ib2c: 1\nsweep: t\nnetwork: {FOLDER / 'turn_and_stop_ranged.yaml'}\n"
                    f"worlds: [{WORLDS / 'box.yaml'}, {WORLDS / 'corner.yaml'}]\n"
                    f"seconds: {seconds}\nstop: {{goals: {str(goals).lower()}}}\n"
                    f"seeds: {seeds}\nparams: {{v_cruise: [0.3, 0.5]}}\nstart: random\n")
    return path


def rows(folder: Path) -> list[list[str]]:
    with open(folder / "runs.csv", encoding="utf-8") as stream:
        return list(csv.reader(stream))[1:]


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@pytest.fixture(scope="module")
def scheduler():
    """A `dask scheduler` and two `dask worker` processes on 127.0.0.1; its address."""
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    dask = [sys.executable, "-m", "dask"]
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    processes = [subprocess.Popen([*dask, "scheduler", "--host", "127.0.0.1", "--port",
                                   str(port), "--no-dashboard"], **quiet)]
    processes += [subprocess.Popen([*dask, "worker", address, "--nthreads", "1",
                                    "--host", "127.0.0.1", "--no-dashboard"], cwd="/", **quiet)
                  for _ in range(2)]
    from distributed import Client

    try:
        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
        yield address
    finally:
        for process in reversed(processes):
            process.terminate()
        for process in processes:
            process.wait(timeout=30)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The table of the sweep on one local worker."""
    folder = tmp_path_factory.mktemp("one")
    assert main(["sweep", str(write_sweep(folder)), "-o", str(folder / "out"),
                 "--workers", "1", "--keep-traces", "all"]) == 0
    return folder / "out"


def test_the_local_cluster_default_gives_the_same_bytes(reference, tmp_path):
    assert main(["sweep", str(write_sweep(tmp_path)), "-o", str(tmp_path / "out")]) == 0
    table = (reference / "runs.csv").read_bytes()
    assert (tmp_path / "out" / "runs.csv").read_bytes() == table
    found = rows(reference)
    assert [int(row[0]) for row in found] == list(range(8))
    # wall time stays out of the table: it is in timing.csv, one row per run
    timing = list(csv.reader(open(tmp_path / "out" / "timing.csv", encoding="utf-8")))
    assert timing[0][:2] == ["run", "wall_seconds"] and len(timing) == 9
    report = (tmp_path / "out" / "report.html").read_text()
    assert report.count("data:image/png;base64,") >= 2 and "ib2c sim " in report


def test_a_row_is_what_ib2c_sim_measures_when_replaying_it(reference, capsys):
    columns = list(csv.reader(open(reference / "runs.csv", encoding="utf-8")))[0]
    row = dict(zip(columns, rows(reference)[5], strict=True))
    traces = reference / "traces" / "run-00005"
    assert (traces / "trace.mcap").is_file()
    from ib2c.runtime.sweep_description import load_sweep
    from ib2c.runtime.sweep_plan import plan

    spec, _ = load_sweep(reference.parent / "sweep.yaml")
    task = plan(spec, spec.path(spec.network), None)[5]
    words = task.replay_command().split()[1:]
    capsys.readouterr()
    assert main([*words, "--no-plots", "-o", str(reference / "replay")]) == 0
    summary = capsys.readouterr().out
    travelled = float(re.search(r"([\d.]+) m travelled", summary)[1])
    assert abs(travelled - float(row["distance"])) < 0.006
    assert re.search(rf"\b{row['collisions']} collisions?\b", summary)
    assert f"{row['goals_reached']}/{row['goals']} goals reached" in summary
    assert (reference / "replay" / "trace.csv").read_bytes() == (traces / "trace.csv").read_bytes()


def test_the_scheduler_and_two_workers_give_the_same_bytes(reference, scheduler, tmp_path):
    assert main(["sweep", str(write_sweep(tmp_path)), "-o", str(tmp_path / "out"),
                 "--scheduler", scheduler]) == 0
    assert (tmp_path / "out" / "runs.csv").read_bytes() == \
        (reference / "runs.csv").read_bytes()
    workers = {row[3] for row in csv.reader(open(tmp_path / "out" / "timing.csv"))} - {"worker"}
    assert len(workers) == 2  # both took runs


def test_resume_runs_only_what_the_table_lacks(reference, scheduler, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    sweep = write_sweep(tmp_path)
    for name in ("sweep.json",):
        (out / name).write_bytes((reference / name).read_bytes())
    lines = (reference / "runs.csv").read_text().splitlines(keepends=True)
    # three rows out of order, and a row a crash cut short
    (out / "runs.csv").write_text(lines[0] + lines[6] + lines[2] + lines[4] + lines[7][:9])
    assert main(["sweep", str(sweep), "-o", str(out), "--scheduler", scheduler,
                 "--resume"]) == 0
    assert (out / "runs.csv").read_bytes() == (reference / "runs.csv").read_bytes()
    ran = [row[0] for row in csv.reader(open(out / "timing.csv"))][1:]
    assert sorted(ran, key=int) == [str(k) for k in (0, 2, 4, 6, 7)]  # not 1, 3, 5 again
    # another sweep in the same folder is not resumed
    (tmp_path / "sweep.yaml").write_text(sweep.read_text().replace("0..1", "0..2"))
    assert main(["sweep", str(sweep), "-o", str(out), "--scheduler", scheduler,
                 "--resume"]) == 2


def start_sweep(sweep: Path, out: Path, scheduler: str) -> subprocess.Popen:
    """`ib2c sweep` as a process on the scheduler's workers."""
    return subprocess.Popen([sys.executable, "-m", "ib2c", "sweep", str(sweep), "-o", str(out),
                             "--scheduler", scheduler],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_a_worker_killed_mid_run_loses_no_row_and_doubles_none(scheduler, tmp_path):
    from distributed import Client

    sweep = write_sweep(tmp_path, seconds=15.0, seeds="0..0", goals=False)
    out = tmp_path / "out"
    process = start_sweep(sweep, out, scheduler)
    killed = None
    with Client(scheduler, timeout="30s") as client:
        deadline = time.monotonic() + 60
        while killed is None and time.monotonic() < deadline:
            busy = [worker for worker, keys in client.processing().items()
                    if any(str(key).startswith("ib2c-run-") for key in keys)]
            if busy:
                killed = client.run(os.getpid)[busy[0]]
                os.kill(killed, signal.SIGKILL)
            else:
                time.sleep(0.05)
        assert killed is not None
        stdout, stderr = process.communicate(timeout=120)
        assert process.returncode == 0, stderr
        client.wait_for_workers(2, timeout=60)  # the nanny starts a new one
    found = rows(out)
    assert [int(row[0]) for row in found] == list(range(4))
    assert all(row[8] == "time" and row[10] == "15.0" for row in found)


def _sigint_by_default() -> None:
    # as in a terminal: a test run started in the background of a shell has SIGINT ignored,
    # which the sweep would inherit and keep (as every program does)
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_keeps_the_finished_rows(scheduler, tmp_path):
    # 20 runs: under load the test may see its two rows late, and 6 more runs (the last
    # version) could all end before the Ctrl-C came
    sweep = write_sweep(tmp_path, seconds=20.0, seeds="0..4", goals=False)
    out = tmp_path / "out"
    # on its local cluster, in a process group of its own as in a terminal
    process = subprocess.Popen([sys.executable, "-m", "ib2c", "sweep", str(sweep), "-o",
                                str(out), "--workers", "2"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, start_new_session=True,
                               preexec_fn=_sigint_by_default)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (
            (out / "runs.csv").is_file() and len((out / "runs.csv").read_text().splitlines())
            >= 3):
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGINT)  # Ctrl-C reaches the workers too
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr
    assert "interrupted" in stderr and "--resume" in stderr
    assert "Traceback" not in stderr  # the workers leave the stop to the sweep's process
    kept = rows(out)
    assert 2 <= len(kept) < 20
    indices = [int(row[0]) for row in kept]
    assert indices == sorted(set(indices))  # in run order, none twice
    assert main(["sweep", str(sweep), "-o", str(out), "--scheduler", scheduler,
                 "--resume"]) == 0
    assert [int(row[0]) for row in rows(out)] == list(range(20))
    assert all(row in rows(out) for row in kept)
