"""The plots of a run drawn in a child process while the parent writes the trace files.

Drawing the PNGs (`ib2c.runtime.plots`, importing matplotlib among it) takes about as long as
the simulation itself; nothing the trace files hold depends on it. `BackgroundPlots.start`
forks a child that inherits the run's result, so nothing is copied or pickled, draws the plots
and reports the files it wrote (or the error it met) through a pipe; `wait()` collects them.
Where `os.fork` is missing, or another thread runs (the live monitor's server: a child forked
from a threaded process may inherit a lock that thread holds and hang), the plots are drawn in
`wait()` instead.
"""

from __future__ import annotations

import json
import os
import sys
import threading
from pathlib import Path
from typing import Any


class BackgroundPlots:
    """Plots of one run, drawn beside the caller's other work.

    Args:
        result: the run (`ib2c.runtime.simulation.SimulationResult`).
        robot: its robot description.
        world: its world description.
        directory: where the PNGs go (created by the caller).
    """

    def __init__(self, result: Any, robot: Any, world: Any, directory: Path) -> None:
        self.arguments = (result, robot, world, directory)
        self.child: int | None = None
        self.reader = -1

    def start(self) -> BackgroundPlots:
        """Fork the child that draws the plots (nothing happens without fork or with threads)."""
        if not hasattr(os, "fork") or threading.active_count() > 1:
            return self
        # Anything buffered would be written by both processes.
        sys.stdout.flush()
        sys.stderr.flush()
        self.reader, writer = os.pipe()
        child = os.fork()
        if child == 0:  # the child: draw, report, and leave without the parent's exit hooks
            os.close(self.reader)
            status = 0
            try:
                report: dict = {"written": [str(p) for p in _draw(*self.arguments)]}
            except OSError as error:
                report = {"error": error.strerror or str(error)}
            except BaseException as error:  # noqa: BLE001 - reported to the parent
                report = {"failure": f"{type(error).__name__}: {error}"}
                status = 1
            with os.fdopen(writer, "w", encoding="utf-8") as stream:
                json.dump(report, stream)
            os._exit(status)
        os.close(writer)
        self.child = child
        return self

    def wait(self) -> list[Path]:
        """The PNGs written, once the child is done.

        Raises:
            OSError: the plots could not be written.
            RuntimeError: drawing failed otherwise.
        """
        if self.child is None:
            return _draw(*self.arguments)
        with os.fdopen(self.reader, encoding="utf-8") as stream:
            text = stream.read()
        os.waitpid(self.child, 0)
        self.child = None
        report = json.loads(text) if text else {"failure": "the plotting process died"}
        if "error" in report:
            raise OSError(0, report["error"])
        if "failure" in report:
            raise RuntimeError(f"plots: {report['failure']}")
        return [Path(p) for p in report["written"]]


    def wait_quietly(self) -> None:
        """Wait for the child, whatever it reports (the caller has met an error already)."""
        try:
            self.wait()
        except (OSError, RuntimeError):
            pass


def _draw(result: Any, robot: Any, world: Any, directory: Path) -> list[Path]:
    from ib2c.runtime.plots import write_plots

    return write_plots(result, robot, world, directory)
