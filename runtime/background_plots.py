"""The plots of a run drawn in a child process started before the run, beside the parent's work.

Drawing the PNGs (`ib2c.runtime.plots`, importing matplotlib among it) takes about as long as
the simulation itself; nothing the trace files hold depends on it. `BackgroundPlots.start`
forks the child before the run, so it imports the plotting modules while the parent checks
and simulates; `draw` sends it the run's result through a pipe (pickled; the scans, readings
and commands, which no plot reads, stay out) and the parent goes on with the trace files;
`wait()` collects the files it wrote (or the error it met) through a second pipe. `cancel()`
ends a child that has nothing to draw (the run failed). Where `os.fork` is missing, or another
thread runs at the start (a child forked from a threaded process may inherit a lock that
thread holds and hang), the plots are drawn in `wait()` instead.
"""

from __future__ import annotations

import dataclasses
import json
import os
import pickle
import signal
import sys
import threading
from pathlib import Path
from typing import Any


class BackgroundPlots:
    """The plots of one run, drawn beside the caller's other work."""

    def __init__(self) -> None:
        self.child: int | None = None
        self.to_child = -1
        self.from_child = -1
        self.arguments: tuple | None = None

    def start(self) -> BackgroundPlots:
        """Fork the child that will draw the plots (none without fork or with threads)."""
        if not hasattr(os, "fork") or threading.active_count() > 1:
            return self
        # Anything buffered would be written by both processes.
        sys.stdout.flush()
        sys.stderr.flush()
        requests, self.to_child = os.pipe()
        self.from_child, answers = os.pipe()
        child = os.fork()
        if child == 0:
            os.close(self.to_child)
            os.close(self.from_child)
            _serve(requests, answers)
        os.close(requests)
        os.close(answers)
        self.child = child
        return self

    def draw(self, result: Any, robot: Any, world: Any, directory: Path) -> BackgroundPlots:
        """Have the plots of `result` drawn into `directory` (created by the caller).

        Args:
            result: the run (`ib2c.runtime.simulation.SimulationResult`).
            robot: its robot description.
            world: its world description.
            directory: where the PNGs go.
        """
        self.arguments = (result, robot, world, directory)
        if self.child is not None:
            unread = dataclasses.replace(result, scans=[], reading_rows=[], commands=[])
            stream = os.fdopen(self.to_child, "wb")
            self.to_child = -1  # the stream closes it, also when pickling fails
            with stream:
                pickle.dump((unread, robot, world, directory), stream,
                            protocol=pickle.HIGHEST_PROTOCOL)
        return self

    def wait(self) -> list[Path]:
        """The PNGs written, once the child is done.

        Raises:
            OSError: the plots could not be written.
            RuntimeError: drawing failed otherwise.
        """
        assert self.arguments is not None, "draw() first"
        if self.child is None:
            return _draw(*self.arguments)
        with os.fdopen(self.from_child, encoding="utf-8") as stream:
            text = stream.read()
        self.from_child = -1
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

    def cancel(self) -> None:
        """End the child if it is still there, drawing or not (the caller has nothing for it)."""
        if self.child is None:
            return
        os.kill(self.child, signal.SIGTERM)
        os.waitpid(self.child, 0)
        self.child = None
        for descriptor in (self.to_child, self.from_child):
            if descriptor >= 0:
                os.close(descriptor)
        self.to_child = self.from_child = -1


def _serve(requests: int, answers: int) -> None:
    """The child: import the plotting modules, draw what comes through `requests`, report."""
    status = 0
    try:
        import ib2c.runtime.plots  # noqa: F401 - matplotlib's import, while the parent runs

        with os.fdopen(requests, "rb") as stream:
            arguments = pickle.load(stream)
        report: dict = {"written": [str(p) for p in _draw(*arguments)]}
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


def _draw(result: Any, robot: Any, world: Any, directory: Path) -> list[Path]:
    from ib2c.runtime.plots import write_plots

    return write_plots(result, robot, world, directory)
