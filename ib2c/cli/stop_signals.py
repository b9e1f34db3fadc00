"""SIGINT, SIGTERM and SIGHUP turned into an orderly stop at a safe point of the control loop.

While a `StopSignals` is active, each of these signals only records its number; `check()`
(called by the serial backend several times per control cycle) raises `Stopped` once one has
arrived. The run then ends through its ordinary cleanup: stop command, e-stop frame, trace files
closed, so no file is cut in the middle of a row. Later signals during the cleanup are recorded
and ignored, so a second Ctrl-C cannot interrupt the stop command.
"""

from __future__ import annotations

import signal
from types import FrameType, TracebackType

SIGNALS = tuple(s for s in (signal.SIGINT, signal.SIGTERM, getattr(signal, "SIGHUP", None))
                if s is not None)


class Stopped(Exception):  # noqa: N818 - an orderly stop, not a fault
    """A stop signal arrived; `signal_number` says which."""

    def __init__(self, signal_number: int) -> None:
        super().__init__(f"stopped by {signal.Signals(signal_number).name}")
        self.signal_number = signal_number


class StopSignals:
    """Context manager that records stop signals instead of dying on them."""

    def __init__(self) -> None:
        self.received: int | None = None
        self.raised = False
        self.previous: dict[int, object] = {}

    def _record(self, number: int, frame: FrameType | None) -> None:
        if self.received is None:
            self.received = number

    def check(self) -> None:
        """Raise `Stopped` the first time after a signal arrived.

        Raises:
            Stopped: once, after a signal.
        """
        if self.received is not None and not self.raised:
            self.raised = True
            raise Stopped(self.received)

    def __enter__(self) -> StopSignals:
        for number in SIGNALS:
            self.previous[number] = signal.signal(number, self._record)
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 traceback: TracebackType | None) -> None:
        for number, handler in self.previous.items():
            signal.signal(number, handler)  # type: ignore[arg-type]
