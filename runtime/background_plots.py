"""The plots of a run drawn in a child process started before the run, beside the parent's work.

Drawing the PNGs (`ib2c.runtime.plots`, importing matplotlib among it) takes about as long as
the simulation itself; nothing the trace files hold depends on it. `BackgroundPlots.start`
forks the child before the check, so it imports the plotting modules while the parent checks
and simulates; it takes the robot, the world and the folder from the run's feed
(`ib2c.runtime.run_feed`, `begin`) and then the cycles as they are recorded (the scans,
readings and commands, which no plot reads, left out), so at the end of the run it has the
whole result and draws at once, `behaviours.png` in a process it forks then (which draws the
lower half of its panels in one more, `ib2c.runtime.split_figure`); `wait()` collects the
files written (or the error met) through a pipe. `cancel()` ends a child that has nothing to
draw (the run failed; an aborted feed ends it too). Where `os.fork` is missing, or another
thread runs at the start (a child forked from a threaded process may inherit a lock that
thread holds and hang), the plots are drawn in `wait()` instead.
"""

from __future__ import annotations

import gc
import os
from pathlib import Path
from typing import Any

from ib2c.runtime.child_report import FeedChild, collect, serve
from ib2c.runtime.run_feed import whole_run

DRAWN_ROWS = ("pose", "trace", "inputs", "estimates")
"""The per-cycle lists of a result the plots read (and `compared`)."""


class BackgroundPlots(FeedChild):
    """The plots of one run, drawn beside the caller's other work.

    Args:
        feed: the run's feed (also its `on_cycle`), which the child follows.
    """

    def start(self) -> BackgroundPlots:
        """Fork the child that will draw the plots (none without fork or with threads)."""
        self.fork(_serve)
        return self

    def wait(self, result: Any) -> list[Path]:
        """The PNGs of `result` (the run the feed brought, ended) written, once they are.

        Raises:
            OSError: the plots could not be written.
            RuntimeError: drawing failed otherwise.
        """
        if self.child is None:
            settings = self.feed.settings
            return _draw(result, settings["robot"], settings["world"], settings["directory"])
        return self.collect("plots")


def _serve(feed: int, answers: int, parent: int) -> None:
    """The child: import the plotting modules, follow the feed, draw, report."""
    def draw() -> list[Path]:
        import ib2c.runtime.plots  # noqa: F401 - matplotlib's import, while the parent runs

        run = whole_run(feed, parent, DRAWN_ROWS)
        if run is None:
            return []
        settings, result = run
        return _draw_in_two(result, settings["robot"], settings["world"], settings["directory"])

    serve(draw, answers)


def _draw(result: Any, robot: Any, world: Any, directory: Path) -> list[Path]:
    from ib2c.runtime.plots import write_plots

    return write_plots(result, robot, world, directory)


def _draw_in_two(result: Any, robot: Any, world: Any, directory: Path) -> list[Path]:
    """`write_plots`, with `behaviours.png` drawn by a process forked beside the others.

    Forked once the run is in memory and matplotlib imported, the second process costs no
    import and no copy of the run, and the two figures are drawn on two cores at once; it
    draws the lower half of `behaviours.png`'s panels in a third one (`plot_behaviours_in_two`).

    Raises:
        OSError: a plot could not be written.
        RuntimeError: drawing failed otherwise.
    """
    from ib2c.runtime.plot_behaviours import plot_behaviours_in_two, signal_arrays
    from ib2c.runtime.plots import write_plots

    directory.mkdir(parents=True, exist_ok=True)
    behaviours = directory / "behaviours.png"
    # The arrays before the forks, and no collection to walk the run's objects after them:
    # what a forked process writes to, it copies page by page.
    arrays = signal_arrays(result)
    gc.freeze()
    reading, writing = os.pipe()
    child = os.fork()
    if child == 0:
        os.close(reading)

        def draw_behaviours() -> list[Path]:
            plot_behaviours_in_two(result, behaviours, arrays)
            return [behaviours]

        serve(draw_behaviours, writing)
    os.close(writing)
    try:
        written = write_plots(result, robot, world, directory, behaviours=False)
    finally:  # the second process is reaped whatever happened here
        drawn = collect(reading, child, "behaviours.png")
    return [written[0], *drawn, *written[1:]]
