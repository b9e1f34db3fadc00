"""The trace files of a run written by a child process that follows the run as it goes on.

Writing `trace.mcap` and the CSV files (`ib2c.runtime.mcap_trace`) takes about as long as the
run itself and needs nothing but the recorded cycles: `BackgroundWriter.start` forks a child
before the check (it imports the MCAP writer meanwhile), which takes the output folder and the
run's description from the run's feed (`ib2c.runtime.run_feed`, `begin`), then the cycles as
they are recorded, and writes them on the other core while the loop runs (`RunFiles`: the same
bytes as `write_run` of the whole run, and only the latest frame's cycles in memory).
`finish(result)` ends the feed and waits for the paths written.

A fault of the run (an error, Ctrl-C) loses nothing recorded: `abort()` has the child finish
the files with the cycles sent so far (so does a child whose parent died), a readable trace of
the run up to its last cycle; the child ignores SIGINT, which the terminal sends to the whole
process group, and hears of the stop from the parent. A run that fails before its first cycle
writes nothing. Where `os.fork` is missing, or another thread runs (a child forked from a
threaded process may inherit a lock that thread holds and hang), the parent writes the files
itself.
"""

from __future__ import annotations

import signal
from pathlib import Path
from typing import Any

from ib2c.runtime.child_report import FeedChild, serve
from ib2c.runtime.run_feed import RunFeed, frames, take


class BackgroundWriter(FeedChild):
    """The trace files of one run, written beside the run.

    Args:
        feed: the run's feed (also its `on_cycle`); its `begin` gives the `directory` the
            files go into (created) and the run's `description`
            (`ib2c.runtime.run_description.RunDescription`).
    """

    def __init__(self, feed: RunFeed) -> None:
        super().__init__(feed)
        self.done = False  # finished or aborted

    def start(self) -> BackgroundWriter:
        """Fork the child that writes the files (none without fork or with threads)."""
        self.fork(_serve)
        return self

    def finish(self, result: Any) -> list[Path]:
        """Have the files of the whole run written; the paths.

        Raises:
            OSError: the files could not be written.
            RuntimeError: writing failed otherwise.
        """
        self.done = True
        if self.child is None:
            return self._write_here(result)
        self.feed.end(result)
        return self.collect("trace files")

    def abort(self) -> None:
        """After a fault of the run: finish the files with the cycles recorded, quietly."""
        try:
            if self.child is not None:
                self.feed.abort()
                self.collect("trace files")
            elif not self.done and self.feed.result is not None:
                self._write_here(self.feed.result)
        except (OSError, RuntimeError):
            pass
        self.done = True

    def _write_here(self, result: Any) -> list[Path]:
        from ib2c.runtime.mcap_trace import write_run

        settings = self.feed.settings
        return write_run(result, settings["directory"], settings["description"])


def _serve(feed: int, answers: int, parent: int) -> None:
    """The child: write the cycles coming through `feed`, report, leave."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    serve(lambda: write_following(feed, parent), answers)


def write_following(feed: int, parent: int) -> list[Path]:
    """Write the run of the feed at descriptor `feed` as its cycles come; the paths written.

    Args:
        feed: the descriptor of the run's feed (its `begin` names the folder and the run's
            description).
        parent: the process that feeds it.
    """
    from ib2c.runtime.mcap_trace import RunFiles

    settings: dict = {}
    files: RunFiles | None = None
    result: Any = None
    first = 0  # the cycle the result's lists start with
    try:
        for kind, body in frames(feed, parent):
            if body is None:
                break
            if kind == "begin":
                settings = body
                continue
            if result is None:
                result = body["shell"]
                files = RunFiles(settings["directory"], settings["description"])
            assert files is not None
            first = files.cycles
            # Only the cycles not written yet are kept: a long run is not held twice.
            take(result, body, replace=True)
            files.write(result, first)
            if kind == "end":
                result.maps, result.plans = body["shell"].maps, body["shell"].plans
        return files.finish(result, first) if files is not None else []
    finally:
        if files is not None:
            files.close()
