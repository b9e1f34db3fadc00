"""What a forked child did, told its parent through a pipe: the paths written, or the error.

The children of `ib2c sim` (`ib2c.runtime.background_plots`, `background_writer`) write files
and report them as JSON once: `serve` in the child runs the work and leaves without the
parent's exit hooks, `collect` in the parent reads the report, reaps the child and raises the
error it met. `FeedChild` is the parent's side of such a child that follows a run's feed
(`ib2c.runtime.run_feed`): forking it, collecting it, ending it.
"""

from __future__ import annotations

import json
import os
import signal
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, NoReturn

from ib2c.designer.forking import fork_allowed


def serve(work: Callable[[], list[Path]], answers: int) -> NoReturn:
    """The child: run `work`, report the paths it wrote (or its error) into `answers`, leave."""
    status = 0
    try:
        report: dict = {"written": [str(p) for p in work()]}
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


def collect(answers: int, child: int, what: str) -> list[Path]:
    """The paths the child `child` reported through `answers`, once it is done and reaped.

    Args:
        answers: the pipe's reading end (closed here).
        child: the child's process id.
        what: what the child makes, for the message of a failure (`plots`).

    Raises:
        OSError: the child could not write a file.
        RuntimeError: it failed otherwise, or died.
    """
    with os.fdopen(answers, encoding="utf-8") as stream:
        text = stream.read()
    os.waitpid(child, 0)
    report = json.loads(text) if text else {"failure": "the process died"}
    if "error" in report:
        raise OSError(0, report["error"])
    if "failure" in report:
        raise RuntimeError(f"{what}: {report['failure']}")
    return [Path(p) for p in report["written"]]


class FeedChild:
    """A forked child that follows a run's feed and reports the files it writes.

    Args:
        feed: the run's feed (`ib2c.runtime.run_feed.RunFeed`).
    """

    def __init__(self, feed: Any) -> None:
        self.feed = feed
        self.child: int | None = None
        self.from_child = -1

    def fork(self, work: Callable[[int, int, int], None]) -> None:
        """Fork the child running `work(feed, answers, parent)`.

        None is forked without `os.fork` or while another thread runs
        (`ib2c.designer.forking.fork_allowed`).
        """
        if not fork_allowed():
            return
        # Anything buffered would be written by both processes.
        sys.stdout.flush()
        sys.stderr.flush()
        self.from_child, answers = os.pipe()
        parent = os.getpid()
        child = os.fork()
        if child == 0:
            os.close(self.from_child)
            work(self.feed.fileno(), answers, parent)
        os.close(answers)
        self.child = child
        self.feed.readers += 1

    def collect(self, what: str) -> list[Path]:
        """The paths the child wrote (`collect`), once it is done; `what` names its files."""
        assert self.child is not None
        child, self.child = self.child, None
        answers, self.from_child = self.from_child, -1
        return collect(answers, child, what)

    def cancel(self) -> None:
        """End the child if it is still there (the caller has nothing for it)."""
        if self.child is None:
            return
        os.kill(self.child, signal.SIGTERM)
        os.waitpid(self.child, 0)
        self.child = None
        os.close(self.from_child)
        self.from_child = -1
