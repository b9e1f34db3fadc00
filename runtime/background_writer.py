"""The trace files of a run written by a child process fed while the run goes on.

Writing `trace.mcap` and the CSV files (`ib2c.runtime.mcap_trace`) takes about as long as the
run itself, and it needs nothing but the recorded cycles: `BackgroundWriter.start` forks a
child before the first cycle, the writer, passed as the run's `on_cycle`, sends it every
`batch` new cycles, and the child writes them on the other core while the loop runs
(`RunFiles`, the same bytes as `write_run` of the whole run). `finish(result)` sends the rest,
the maps and the plans and waits for the paths written.

The cycles go through an unlinked temporary file, appended by the parent and read by the child
at its own offset, as frames of a length and a pickle: the parent never waits for a child that
lags behind. A fault of the run (an error, Ctrl-C) loses nothing recorded: `abort()` has the
child finish the files with the cycles sent so far (and so does a child whose parent died), a
readable trace of the run up to its last cycle; the child ignores SIGINT, which the terminal
sends to the whole process group, and hears of the stop from the parent. Where `os.fork` is
missing, or another thread runs (a child forked from a threaded process may inherit a lock
that thread holds and hang), the parent writes the files itself in `finish()`.
"""

from __future__ import annotations

import dataclasses
import json
import os
import pickle
import signal
import struct
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

BATCH = 50
"""Cycles per frame: one second of a 50 Hz network, a frame every few ms of the loop."""

_LENGTH = struct.Struct("<Q")
_POLL = 0.002  # seconds the child sleeps when no whole frame has come [s]

_ROWS = ("pose", "trace", "inputs", "commands", "reading_rows", "estimates")
"""The per-cycle lists of a `SimulationResult`, one entry a cycle."""


class BackgroundWriter:
    """The trace files of one run, written beside the run.

    Args:
        directory: where the files go (created).
        description: the run's clock, provenance, robot and world
            (`ib2c.runtime.run_description.RunDescription`).
        batch: cycles per frame sent to the child.
    """

    def __init__(self, directory: Path, description: Any, batch: int = BATCH) -> None:
        self.directory = directory
        self.description = description
        self.batch = batch
        self.child: int | None = None
        self.feed: Any = None
        self.from_child = -1
        self.result: Any = None
        self.sent = 0
        self.scans_sent = 0
        self.opened = False

    def start(self) -> BackgroundWriter:
        """Fork the child that writes the files (none without fork or with threads)."""
        if not hasattr(os, "fork") or threading.active_count() > 1:
            return self
        self.feed = tempfile.TemporaryFile(buffering=0)  # noqa: SIM115 - closed in _collect
        # Anything buffered would be written by both processes.
        sys.stdout.flush()
        sys.stderr.flush()
        self.from_child, answers = os.pipe()
        parent = os.getpid()
        child = os.fork()
        if child == 0:
            os.close(self.from_child)
            _serve(self.feed.fileno(), answers, parent, self.directory, self.description)
        os.close(answers)
        self.child = child
        return self

    def __call__(self, result: Any) -> None:
        """The run's `on_cycle`: send the child every `batch` new cycles."""
        self.result = result
        if self.child is not None and len(result.pose) - self.sent >= self.batch:
            self._send("rows", result)

    def finish(self, result: Any) -> list[Path]:
        """Have the files of the whole run written; the paths.

        Raises:
            OSError: the files could not be written.
            RuntimeError: writing failed otherwise.
        """
        if self.child is None:
            from ib2c.runtime.mcap_trace import write_run

            return write_run(result, self.directory, self.description)
        self._send("end", result)
        return self._collect()

    def abort(self) -> None:
        """After a fault of the run: finish the files with the cycles recorded, quietly."""
        if self.child is None:
            if self.result is not None:
                from ib2c.runtime.mcap_trace import write_run

                try:
                    write_run(self.result, self.directory, self.description)
                except OSError:
                    pass
            return
        try:
            if self.result is not None:
                self._send("rows", self.result)
            self._frame(("abort", None))
            self._collect()
        except (OSError, RuntimeError):
            pass

    def _send(self, kind: str, result: Any) -> None:
        """The cycles not sent yet (with the run's names on the first frame), as `kind`."""
        first, last = self.sent, len(result.pose)
        body: dict = {"rows": {name: getattr(result, name)[first:last] for name in _ROWS},
                      "compared": {name: rows[first:last]
                                   for name, rows in result.compared.items()},
                      "scans": result.scans[self.scans_sent:]}
        if not self.opened:  # the child's result: the run's names, no cycles
            body["shell"] = dataclasses.replace(
                result, **{name: [] for name in _ROWS}, scans=[], maps={}, plans={},
                compared={name: [] for name in result.compared})
            self.opened = True
        if kind == "end":
            body["maps"], body["plans"] = result.maps, result.plans
        self.sent, self.scans_sent = last, len(result.scans)
        self._frame((kind, body))

    def _frame(self, message: tuple) -> None:
        payload = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
        os.write(self.feed.fileno(), _LENGTH.pack(len(payload)) + payload)

    def _collect(self) -> list[Path]:
        """The paths the child wrote (or the error it met), once it is done."""
        assert self.child is not None
        with os.fdopen(self.from_child, encoding="utf-8") as stream:
            text = stream.read()
        self.from_child = -1
        os.waitpid(self.child, 0)
        self.child = None
        self.feed.close()
        report = json.loads(text) if text else {"failure": "the writing process died"}
        if "error" in report:
            raise OSError(0, report["error"])
        if "failure" in report:
            raise RuntimeError(f"trace files: {report['failure']}")
        return [Path(p) for p in report["written"]]


def _serve(feed: int, answers: int, parent: int, directory: Path, description: Any) -> None:
    """The child: write the cycles coming through `feed` into `directory`, report, leave."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    status = 0
    try:
        report: dict = {"written": [str(p) for p in _write(feed, parent, directory,
                                                              description)]}
    except OSError as error:
        report = {"error": error.strerror or str(error)}
    except BaseException as error:  # noqa: BLE001 - reported to the parent
        report = {"failure": f"{type(error).__name__}: {error}"}
        status = 1
    try:
        with os.fdopen(answers, "w", encoding="utf-8") as stream:
            json.dump(report, stream)
    finally:  # leave without the parent's exit hooks
        os._exit(status)


def _write(feed: int, parent: int, directory: Path, description: Any) -> list[Path]:
    """Write the frames of `feed` as they come until the last one; the paths written."""
    from ib2c.runtime.mcap_trace import RunFiles

    files: RunFiles | None = None
    result: Any = None
    offset = 0
    first = 0  # the cycle the result's lists start with
    try:
        while True:
            frame, offset = _next_frame(feed, offset, parent)
            kind, body = frame
            if body is not None:
                if result is None:
                    result = body["shell"]
                    files = RunFiles(directory, description)
                first = files.cycles
                for name in _ROWS:
                    # Only the cycles not written yet are kept: a long run is not held twice.
                    getattr(result, name)[:] = body["rows"][name]
                for name, rows in body["compared"].items():
                    result.compared[name][:] = rows
                result.scans += body["scans"]
                files.write(result, first)
            if kind == "end":
                result.maps, result.plans = body["maps"], body["plans"]
            if kind in ("end", "abort"):
                return files.finish(result, first) if files is not None else []
    finally:
        if files is not None:
            files.close()


def _next_frame(feed: int, offset: int, parent: int) -> tuple[tuple, int]:
    """The frame at `offset` of `feed` once it has come whole, and the next offset.

    A parent that died without its last frame stands for one that aborted.
    """
    while True:
        head = os.pread(feed, _LENGTH.size, offset)
        if len(head) == _LENGTH.size:
            (length,) = _LENGTH.unpack(head)
            payload = os.pread(feed, length, offset + _LENGTH.size)
            if len(payload) == length:
                return pickle.loads(payload), offset + _LENGTH.size + length
        if os.getppid() != parent:
            return ("abort", None), offset
        time.sleep(_POLL)
