"""The cycles of a run handed to child processes while they are recorded.

Writing the trace files and drawing the plots need nothing but the recorded cycles, and the
children that do them (`ib2c.runtime.background_writer`, `ib2c.runtime.background_plots`) are
forked before the run. `RunFeed`, passed as the run's `on_cycle`, appends every `batch` new
cycles to an unlinked temporary file as a frame (a length, then a pickle); each child reads
the file at its own offset (`frames`) while the loop goes on, so the parent never waits for a
child that lags behind, and at the end of the run nothing large is left to send. The children
are forked before the check, while the parent is small: a child forked later makes the parent's
loop pay a copy-on-write fault for every page it touches again (about 15 000 for the flagship,
0.1–0.3 s of system time measured). So they wait in the feed for what they need besides the
cycles: `begin` sends it (the output folder, the run's description, robot and world). The first
frame of cycles holds the run's names (a result without cycles), the last one (`end`) the run's
final state besides its cycles (collisions, goals, maps, plans); `abort` tells the children the
run failed, and a child whose parent died takes that for an abort.
"""

from __future__ import annotations

import dataclasses
import os
import pickle
import struct
import tempfile
import time
from collections.abc import Iterator
from typing import Any

BATCH = 50
"""Cycles per frame: one second of a 50 Hz network, a frame every few ms of the loop."""

ROWS = ("pose", "trace", "inputs", "commands", "reading_rows", "estimates")
"""The per-cycle lists of a `SimulationResult`, one entry a cycle (`compared` holds more)."""

_LENGTH = struct.Struct("<Q")
_POLL = 0.002  # how long a child sleeps when no whole frame has come [s]


class RunFeed:
    """The frames of one run, for the children forked after it was made.

    Args:
        batch: cycles per frame.
    """

    def __init__(self, batch: int = BATCH) -> None:
        self.batch = batch
        self.file: Any = tempfile.TemporaryFile(buffering=0)  # noqa: SIM115 - close()
        self.readers = 0  # children that follow the feed: without any, nothing is sent
        self.result: Any = None
        self.sent = 0
        self.scans_sent = 0
        self.opened = False
        self.ended = False
        self.settings: dict = {}

    def fileno(self) -> int:
        """The descriptor a child reads the frames from."""
        return self.file.fileno()

    def begin(self, **settings: Any) -> None:
        """What the children need besides the cycles, sent before the first one (once).

        Args:
            settings: by name; `ib2c sim` gives `directory`, `description`, `robot` and
                `world`, also kept in `settings` for the caller's own use.
        """
        self.settings = settings
        if self.readers:
            self._frame(("begin", settings))

    def __call__(self, result: Any) -> None:
        """The run's `on_cycle`: a frame of every `batch` new cycles."""
        self.result = result
        if self.readers and len(result.pose) - self.sent >= self.batch:
            self._send("rows", result)

    def end(self, result: Any) -> None:
        """The last frame: the cycles not sent yet and the run's final state (once)."""
        if self.readers and not self.ended:
            self._send("end", result)
            self.ended = True

    def abort(self) -> None:
        """After a fault of the run: the cycles recorded, then the news (once)."""
        if self.readers and not self.ended:
            if self.result is not None:
                self._send("rows", self.result)
            self._frame(("abort", None))
            self.ended = True

    def close(self) -> None:
        """Drop the file (the children keep their own descriptor)."""
        self.file.close()

    def _send(self, kind: str, result: Any) -> None:
        first, last = self.sent, len(result.pose)
        body: dict = {"rows": {name: getattr(result, name)[first:last] for name in ROWS},
                      "compared": {name: rows[first:last]
                                   for name, rows in result.compared.items()},
                      "scans": result.scans[self.scans_sent:]}
        if not self.opened or kind == "end":  # the run's names, or its final state
            final: dict = {} if kind == "end" else {"maps": {}, "plans": {}}
            body["shell"] = dataclasses.replace(
                result, **{name: [] for name in ROWS}, scans=[],
                compared={name: [] for name in result.compared}, **final)
            self.opened = True
        self.sent, self.scans_sent = last, len(result.scans)
        self._frame((kind, body))

    def _frame(self, message: tuple) -> None:
        payload = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
        os.write(self.fileno(), _LENGTH.pack(len(payload)) + payload)


def frames(feed: int, parent: int) -> Iterator[tuple[str, dict | None]]:
    """The frames of the feed at descriptor `feed` as they come, up to `end` or `abort`.

    Args:
        feed: the child's descriptor of the feed's file.
        parent: the process that feeds it: once it is gone with no last frame, `abort`.
    """
    offset = 0
    while True:
        head = os.pread(feed, _LENGTH.size, offset)
        if len(head) == _LENGTH.size:
            (length,) = _LENGTH.unpack(head)
            payload = os.pread(feed, length, offset + _LENGTH.size)
            if len(payload) == length:
                offset += _LENGTH.size + length
                kind, body = pickle.loads(payload)
                yield kind, body
                if kind in ("end", "abort"):
                    return
                continue
        if os.getppid() != parent:
            yield "abort", None
            return
        time.sleep(_POLL)


def take(result: Any, body: dict, names: tuple[str, ...] = ROWS, replace: bool = False,
         scans: bool = True) -> None:
    """Put a frame's cycles into `result`'s lists `names` and `compared`.

    They go after the cycles there or, with `replace`, instead of them; the frame's scans go
    after the others (`scans`).
    """
    start = (lambda rows: 0) if replace else len
    for name in names:
        rows = getattr(result, name)
        rows[start(rows):] = body["rows"][name]
    for name, new in body["compared"].items():
        rows = result.compared[name]
        rows[start(rows):] = new
    if scans:
        result.scans += body["scans"]


def whole_run(feed: int, parent: int, names: tuple[str, ...] = ROWS) -> tuple[dict, Any] | None:
    """The `begin` settings and the run the feed brings; None if it was aborted.

    The run holds the lists `names` and `compared`, no scans.
    """
    settings: dict = {}
    result = None
    for kind, body in frames(feed, parent):
        if body is None:
            return None
        if kind == "begin":
            settings = body
            continue
        if result is None:
            result = body["shell"]
        take(result, body, names, scans=False)
        if kind == "end":
            return settings, dataclasses.replace(
                body["shell"], compared=result.compared,
                **{name: getattr(result, name) for name in names})
    return None
