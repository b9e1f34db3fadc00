"""What a forked child did, told its parent through a pipe: the paths written, or the error.

The children of `ib2c sim` (`ib2c.runtime.background_plots`, `background_writer`) write files
and report them as JSON once: `serve` in the child runs the work and leaves without the
parent's exit hooks, `collect` in the parent reads the report, reaps the child and raises the
error it met.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import NoReturn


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
