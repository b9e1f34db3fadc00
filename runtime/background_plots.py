"""The plots of a run drawn in a child process started before the run, beside the parent's work.

Drawing the PNGs (`ib2c.runtime.plots`, importing matplotlib among it) takes about as long as
the simulation itself; nothing the trace files hold depends on it. `BackgroundPlots.start`
forks the child before the run, so it imports the plotting modules while the parent checks
and simulates; `follow` sends it the robot, the world and the folder, and the child then reads
the cycles from the run's feed (`ib2c.runtime.run_feed`; the scans, readings and commands,
which no plot reads, left out) while they are recorded, so at the end of the run it has the
whole result and draws at once; `wait()` collects the files it wrote (or the error it met)
through a second pipe. `cancel()` ends a child that has nothing to draw (the run failed; an
aborted feed ends it too). Where `os.fork` is missing, or another thread runs at the start (a
child forked from a threaded process may inherit a lock that thread holds and hang), the plots
are drawn in `wait()` instead.
"""

from __future__ import annotations

import os
import pickle
import signal
import sys
import threading
from pathlib import Path
from typing import Any

from ib2c.runtime.child_report import collect, serve
from ib2c.runtime.run_feed import RunFeed, whole_run

DRAWN_ROWS = ("pose", "trace", "inputs", "estimates")
"""The per-cycle lists of a result the plots read (and `compared`)."""


class BackgroundPlots:
    """The plots of one run, drawn beside the caller's other work.

    Args:
        feed: the run's feed (also its `on_cycle`), which the child follows.
    """

    def __init__(self, feed: RunFeed) -> None:
        self.feed = feed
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
        parent = os.getpid()
        child = os.fork()
        if child == 0:
            os.close(self.to_child)
            os.close(self.from_child)
            _serve(requests, answers, self.feed.fileno(), parent)
        os.close(requests)
        os.close(answers)
        self.child = child
        self.feed.readers += 1
        return self

    def follow(self, robot: Any, world: Any, directory: Path) -> BackgroundPlots:
        """Have the plots of the run the feed brings drawn into `directory`.

        The caller makes the folder before it ends the feed.

        Args:
            robot: the run's robot description.
            world: its world description.
            directory: where the PNGs go.
        """
        self.arguments = (robot, world, directory)
        if self.child is not None:
            stream = os.fdopen(self.to_child, "wb")
            self.to_child = -1  # the stream closes it, also when pickling fails
            with stream:
                pickle.dump(self.arguments, stream, protocol=pickle.HIGHEST_PROTOCOL)
        return self

    def wait(self, result: Any) -> list[Path]:
        """The PNGs of `result` (the run the feed brought, ended) written, once they are.

        Raises:
            OSError: the plots could not be written.
            RuntimeError: drawing failed otherwise.
        """
        assert self.arguments is not None, "follow() first"
        if self.child is None:
            return _draw(result, *self.arguments)
        child, self.child = self.child, None
        answers, self.from_child = self.from_child, -1
        return collect(answers, child, "plots")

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


def _serve(requests: int, answers: int, feed: int, parent: int) -> None:
    """The child: import the plotting modules, follow the feed, draw, report."""
    def draw() -> list[Path]:
        import ib2c.runtime.plots  # noqa: F401 - matplotlib's import, while the parent runs

        with os.fdopen(requests, "rb") as stream:
            arguments = pickle.load(stream)
        result = whole_run(feed, parent, DRAWN_ROWS)
        return _draw_in_two(result, *arguments) if result is not None else []

    serve(draw, answers)


def _draw(result: Any, robot: Any, world: Any, directory: Path) -> list[Path]:
    from ib2c.runtime.plots import write_plots

    return write_plots(result, robot, world, directory)


def _draw_in_two(result: Any, robot: Any, world: Any, directory: Path) -> list[Path]:
    """`write_plots`, with `behaviours.png` drawn by a process forked beside the others.

    Forked once the run is in memory and matplotlib imported, the second process costs no
    import and no copy of the run, and the two figures are drawn on two cores at once.

    Raises:
        OSError: a plot could not be written.
        RuntimeError: drawing failed otherwise.
    """
    from ib2c.runtime.plots import plot_behaviours, write_plots

    directory.mkdir(parents=True, exist_ok=True)
    behaviours = directory / "behaviours.png"
    reading, writing = os.pipe()
    child = os.fork()
    if child == 0:
        os.close(reading)

        def draw_behaviours() -> list[Path]:
            plot_behaviours(result, behaviours)
            return [behaviours]

        serve(draw_behaviours, writing)
    os.close(writing)
    try:
        written = write_plots(result, robot, world, directory, behaviours=False)
    finally:  # the second process is reaped whatever happened here
        drawn = collect(reading, child, "behaviours.png")
    return [written[0], *drawn, *written[1:]]
