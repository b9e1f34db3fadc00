"""Run fuzz inputs in forked workers with a time and a memory limit, and judge each.

A worker is forked with a batch of input indices. It lowers its address-space limit
(`RLIMIT_AS`), points stdout and stderr at a file, and for each index writes the input's
files into its workspace, runs `ib2c` in-process and reports the outcome over a pipe. The
parent watches every worker: no report within the time limit is a hang (the worker is
killed), a worker that dies mid-input is a crash. Either is re-run alone in a fresh worker to
tell a failure of the input from one of the inputs before it. A worker also ends after an
input that failed, so every later input starts from a clean process.
"""

from __future__ import annotations

import faulthandler
import gc
import io
import json
import os
import resource
import select
import shutil
import signal
import sys
import tempfile
import time
import traceback
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from tests.fuzz import corpus
from tests.fuzz.case import Case, Outcome, judge
from tests.fuzz.targets import (
    GENERATED,
    TARGETS,
    clean_case,
    prepare_workspace,
    warm_up,
    write_case,
)

TAIL_LINES = 60
WALL_FACTOR = 6  # a starved worker may take this many times the time limit in wall time


@dataclass(frozen=True)
class Limits:
    """How inputs are run.

    Attributes:
        timeout: CPU time one input may take [s]; in wall time it may take WALL_FACTOR
            times as long, so a busy machine does not turn slow inputs into hangs, while an
            input blocked without using the CPU still ends.
        memory: address-space limit of a worker [bytes].
        batch: inputs per forked worker.
        jobs: workers at once.
    """

    timeout: float = 5.0
    memory: int = 3 << 30
    batch: int = 40
    jobs: int = 2


@dataclass
class Failure:
    """A failing input: its index, the input and what happened."""

    index: int
    case: Case
    outcome: Outcome


@dataclass
class Summary:
    """What a run did.

    Attributes:
        inputs: inputs run.
        seconds: wall-clock time of the run [s].
        per_generator: inputs per generator.
        exit_codes: inputs per exit code.
        failures: every failing input.
        generator_seconds: time the inputs of each generator took [s].
        slowest: (time [s], index) of the slowest inputs.
    """

    inputs: int = 0
    seconds: float = 0.0
    per_generator: dict[str, int] = field(default_factory=dict)
    exit_codes: dict[int, int] = field(default_factory=dict)
    failures: list[Failure] = field(default_factory=list)
    generator_seconds: dict[str, float] = field(default_factory=dict)
    slowest: list[tuple[float, int]] = field(default_factory=list)


def invoke(case: Case) -> int:
    """Run one input's `ib2c` command line in this process; return its exit code.

    After a successful `generate`, every Python file written must compile: a hostile name or
    text that broke out of its literal raises here, which the judge sees as a traceback.
    """
    from ib2c.cli.main import main

    code = main(TARGETS[case.target].argv(case.flags))
    if case.target == "generate" and code == 0:
        for path in sorted(Path(GENERATED).rglob("*.py")):
            compile(path.read_text(encoding="utf-8"), str(path), "exec")
    return code


def run_one(case: Case) -> int:
    """Run `invoke(case)`; return its exit code, 1 for an escaping exception.

    The exception is printed as Python prints it, so the judge sees the traceback.
    """
    try:
        return invoke(case)
    except SystemExit as stop:
        if stop.code is None or isinstance(stop.code, int):
            return int(stop.code or 0)
        print(stop.code, file=sys.stderr)
        return 1
    except BaseException:  # noqa: BLE001 - every escape is a finding
        traceback.print_exc()
        return 1


def tail(path: Path, lines: int = TAIL_LINES) -> str:
    """The last lines of a file (at most 64 KiB of it), decoded leniently."""
    try:
        with open(path, "rb") as stream:
            stream.seek(max(0, os.path.getsize(path) - 65536))
            data = stream.read()
    except OSError:
        return ""
    return "\n".join(data.decode("utf-8", "backslashreplace").splitlines()[-lines:])


def _redirect_output(path: Path) -> int:
    """Point fds 0, 1, 2 and sys.std* at /dev/null and `path`; return the output's fd."""
    descriptor = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_APPEND, 0o600)
    null = os.open(os.devnull, os.O_RDONLY)
    os.dup2(null, 0)
    os.dup2(descriptor, 1)
    os.dup2(descriptor, 2)
    sys.stdin = open(os.devnull, encoding="utf-8")  # noqa: SIM115 - lives as long as the worker
    sys.stdout = io.TextIOWrapper(io.FileIO(1, "w", closefd=False), encoding="utf-8",
                                  errors="backslashreplace")
    sys.stderr = io.TextIOWrapper(io.FileIO(2, "w", closefd=False), encoding="utf-8",
                                  errors="backslashreplace")
    return descriptor


def _die_with_parent() -> None:
    """Have the kernel kill this worker when the parent dies (Linux), so none outlives a run."""
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _worker(indices: list[int], make_case: Callable[[int], Case], channel: int, slot: Path,
            limits: Limits) -> None:
    """Body of a forked worker; never returns."""
    try:
        _die_with_parent()
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        resource.setrlimit(resource.RLIMIT_AS, (limits.memory, limits.memory))
        case_dir = slot / "case"
        output = slot / "output.txt"
        os.chdir(case_dir)
        descriptor = _redirect_output(output)
        faulthandler.enable(file=sys.stderr)  # a crash leaves its Python stack in the output
        faulthandler.register(signal.SIGUSR1, file=sys.stderr)  # so does a hang
        for index in indices:
            os.write(channel, f"S {index}\n".encode())
            os.ftruncate(descriptor, 0)
            case = make_case(index)
            written = write_case(case_dir, case.files)
            began = time.perf_counter()
            code = run_one(case)
            elapsed = time.perf_counter() - began
            sys.stdout.flush()
            sys.stderr.flush()
            text = tail(output)
            kind = judge(code, text)
            clean_case(case_dir, written)
            report = {"i": index, "g": case.generator, "t": elapsed, "code": code, "kind": kind,
                      "output": text if kind else ""}
            os.write(channel, b"D " + json.dumps(report).encode() + b"\n")
            if kind:
                break
    except BaseException:  # noqa: BLE001 - the parent sees the death of the worker
        traceback.print_exc()
        os._exit(70)
    os._exit(0)


@dataclass
class _Running:
    """A worker the parent watches."""

    pid: int
    channel: int
    slot: Path
    batch: list[int]
    confirming: Outcome | None
    deadline: float
    current: int | None = None
    started: float = 0.0
    cpu_at_start: float = 0.0
    done: set[int] = field(default_factory=set)
    buffer: bytes = b""


def cpu_seconds(pid: int) -> float:
    """User and system time a process has used [s], 0 when unknown."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as stream:
            fields = stream.read().rsplit(b")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return 0.0


def _signal_name(number: int) -> str:
    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


class Pool:
    """Forks workers over batches of inputs and collects their outcomes."""

    def __init__(self, make_case: Callable[[int], Case], limits: Limits,
                 progress: Callable[[Summary], None] | None = None,
                 on_failure: Callable[[Failure], None] | None = None) -> None:
        self.make_case = make_case
        self.limits = limits
        self.progress = progress
        self.on_failure = on_failure
        self.queue: deque[tuple[list[int], Outcome | None]] = deque()
        self.running: dict[int, _Running] = {}
        self.summary = Summary()
        self.root = Path(tempfile.mkdtemp(prefix="ib2c-fuzz-"))
        self.free_slots = [prepare_workspace(self.root / f"slot{k}").parent
                           for k in range(limits.jobs)]
        warm_up(self.free_slots[0] / "case")
        corpus.warm_up()
        gc.collect()
        gc.freeze()  # forked workers then leave the parent's objects' pages shared

    def run(self, indices: list[int]) -> Summary:
        """Run the inputs with these indices; return the summary."""
        start = time.monotonic()
        for first in range(0, len(indices), self.limits.batch):
            self.queue.append((indices[first:first + self.limits.batch], None))
        try:
            while self.queue or self.running:
                while self.queue and self.free_slots:
                    self._spawn(*self.queue.popleft())
                self._wait()
                self.summary.seconds = time.monotonic() - start
        finally:
            for worker in list(self.running.values()):
                self._stop(worker)
            shutil.rmtree(self.root, ignore_errors=True)
            gc.unfreeze()
        self.summary.seconds = time.monotonic() - start
        self.summary.failures.sort(key=lambda f: f.index)
        return self.summary

    def _spawn(self, batch: list[int], confirming: Outcome | None) -> None:
        read_end, write_end = os.pipe()
        slot = self.free_slots.pop()
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            os.close(read_end)
            _worker(batch, self.make_case, write_end, slot, self.limits)
        os.close(write_end)
        now = time.monotonic()
        self.running[read_end] = _Running(pid, read_end, slot, batch, confirming,
                                          now + self.limits.timeout, started=now)

    def _wait(self) -> None:
        now = time.monotonic()
        timeout = max(0.0, min(w.deadline for w in self.running.values()) - now)
        ready, _, _ = select.select(list(self.running), [], [], timeout)
        for channel in ready:
            worker = self.running[channel]
            data = os.read(channel, 1 << 16)
            if not data:
                self._ended(worker, None)
                continue
            worker.buffer += data
            *lines, worker.buffer = worker.buffer.split(b"\n")
            for line in lines:
                self._message(worker, line)
        now = time.monotonic()
        for worker in list(self.running.values()):
            if worker.deadline < now and not self._starved(worker, now):
                os.kill(worker.pid, signal.SIGUSR1)  # its stack into the output, then
                time.sleep(0.2)
                os.kill(worker.pid, signal.SIGKILL)
                self._ended(worker, f"no result within {self.limits.timeout:g} s of CPU time "
                            f"({now - worker.started:.1f} s)")

    def _starved(self, worker: _Running, now: float) -> bool:
        """Whether a worker past its deadline used less CPU than allowed; then extend it."""
        used = cpu_seconds(worker.pid) - worker.cpu_at_start
        if used < self.limits.timeout and \
                now - worker.started < WALL_FACTOR * self.limits.timeout:
            worker.deadline = now + max(0.1, self.limits.timeout - used)
            return True
        return False

    def _message(self, worker: _Running, line: bytes) -> None:
        worker.started = time.monotonic()
        worker.deadline = worker.started + self.limits.timeout
        worker.cpu_at_start = cpu_seconds(worker.pid)
        if line.startswith(b"S "):
            worker.current = int(line[2:])
            return
        report = json.loads(line[2:])
        index = report["i"]
        worker.current = None
        worker.done.add(index)
        outcome = Outcome(report["kind"], report["code"], report["output"])
        self._record(index, outcome, worker.confirming, report["g"], report["t"])

    def _record(self, index: int, outcome: Outcome, confirming: Outcome | None,
                generator: str | None = None, seconds: float | None = None) -> None:
        """Count an input's outcome; a confirming run that passed keeps the first failure."""
        if confirming is not None and outcome.kind is None:
            if confirming.kind == "hang":
                # Alone and in time: the first run was starved by a busy machine, not stuck.
                confirming = None
            else:
                confirming.alone = False
                outcome = confirming
        summary = self.summary
        summary.inputs += 1
        generator = generator or self.make_case(index).generator
        summary.per_generator[generator] = summary.per_generator.get(generator, 0) + 1
        seconds = self.limits.timeout if seconds is None else seconds
        summary.generator_seconds[generator] = \
            summary.generator_seconds.get(generator, 0.0) + seconds
        summary.slowest = sorted([*summary.slowest, (seconds, index)], reverse=True)[:5]
        summary.exit_codes[outcome.code] = summary.exit_codes.get(outcome.code, 0) + 1
        if outcome.kind is not None:
            failure = Failure(index, self.make_case(index), outcome)
            self.summary.failures.append(failure)
            if self.on_failure is not None:
                self.on_failure(failure)
        if self.progress is not None:
            self.progress(self.summary)

    def _ended(self, worker: _Running, hang: str | None) -> None:
        """Reap a worker that closed its pipe or ran out of time; requeue what it left."""
        _, status = os.waitpid(worker.pid, 0)
        os.close(worker.channel)
        del self.running[worker.channel]
        self.free_slots.append(worker.slot)
        undone = [i for i in worker.batch if i not in worker.done]
        culprit = worker.current if worker.current is not None else \
            (undone[0] if undone and (hang or status) else None)
        if culprit is not None:
            output = tail(worker.slot / "output.txt")
            if hang:
                outcome = Outcome("hang", -signal.SIGKILL, output, hang)
            elif os.WIFSIGNALED(status):
                number = os.WTERMSIG(status)
                outcome = Outcome("crash", -number, output, _signal_name(number))
            else:
                code = os.WEXITSTATUS(status)
                outcome = Outcome(judge(code, output) or "exit-code", code, output,
                                  f"worker exit {code}")
            if worker.confirming is not None:
                worker.done.add(culprit)
                self._record(culprit, outcome, None)
            else:
                self.queue.appendleft(([culprit], outcome))
                worker.done.add(culprit)
            self._clean_slot(worker.slot)
        rest = [i for i in worker.batch if i not in worker.done]
        if rest:
            self.queue.appendleft((rest, None))

    def _clean_slot(self, slot: Path) -> None:
        """Rebuild a slot's workspace after a worker died in the middle of an input."""
        shutil.rmtree(slot, ignore_errors=True)
        prepare_workspace(slot)

    def _stop(self, worker: _Running) -> None:
        try:
            os.kill(worker.pid, signal.SIGKILL)
            os.waitpid(worker.pid, 0)
        except (ProcessLookupError, ChildProcessError):
            pass


def run_cases(make_case: Callable[[int], Case], indices: list[int], limits: Limits,
              progress: Callable[[Summary], None] | None = None,
              on_failure: Callable[[Failure], None] | None = None) -> Summary:
    """Run the inputs `make_case(i)` for every i in `indices`; return the summary.

    `progress` is called after every input, `on_failure` with every failure as it is found.
    """
    return Pool(make_case, limits, progress, on_failure).run(indices)
