"""The progress bar of a simulated run: tqdm on stderr, silent when stderr is not a terminal.

The run calls the bar with (cycles done, cycles in all) after every cycle; `finish` fills it
when a stop condition (every goal reached) ended the run before its last cycle, so a finished
run never shows a bar stuck short of 100 %.

>>> import io
>>> stream = io.StringIO()
>>> bar = ProgressBar("net", stream=stream, enabled=True)
>>> bar(1, 4); bar(2, 4); bar.finish()
>>> "100%" in stream.getvalue(), "4/4" in stream.getvalue()
(True, True)
"""

from __future__ import annotations

import sys
from typing import Any


class ProgressBar:
    """A tqdm bar drawn from (done, total) calls.

    Args:
        label: text before the bar.
        stream: where to draw (default stderr).
        enabled: force on or off; None decides by `stream.isatty()`.
    """

    def __init__(self, label: str, stream=None, enabled: bool | None = None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.label = label
        self.bar: Any = None  # a tqdm, made on the first call

    def __call__(self, done: int, total: int) -> None:
        """Advance the bar to `done` of `total` cycles."""
        if not self.enabled or total <= 0:
            return
        if self.bar is None:
            from tqdm import tqdm  # only a run that draws a bar pays for the import

            self.bar = tqdm(total=total, desc=self.label, unit=" cycles", file=self.stream,
                            dynamic_ncols=True, leave=True, mininterval=0.1)
        self.bar.update(done - self.bar.n)

    def finish(self) -> None:
        """Fill the bar (a run ended early by its stop condition is done) and close it."""
        if self.bar is None:
            return
        self.bar.update(self.bar.total - self.bar.n)
        self.bar.close()
        self.bar = None
