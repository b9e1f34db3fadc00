"""What a command tells its user, through `logging`: -q hides the reports, -v adds details.

Reports (`info`) go to standard output, details (`debug`) and warnings to standard error;
errors are printed by the commands themselves and always shown. The handler writes to the
streams current at each message, so a caller that swaps `sys.stdout` captures the reports.

>>> configure(0); report("3 collisions")
3 collisions
>>> configure(-1); report("hidden")
>>> configure(0)
"""

from __future__ import annotations

import logging
import sys

LOGGER = logging.getLogger("ib2c")


class _Console(logging.Handler):
    def emit(self, record: logging.LogRecord) -> None:
        stream = sys.stdout if record.levelno == logging.INFO else sys.stderr
        prefix = "" if record.levelno == logging.INFO else "ib2c: "
        print(prefix + record.getMessage(), file=stream)


_HANDLER = _Console()


def configure(verbosity: int) -> None:
    """-q (`verbosity` < 0) only warnings, 0 reports, -v (> 0) also details."""
    LOGGER.setLevel(logging.WARNING if verbosity < 0 else
                    logging.INFO if verbosity == 0 else logging.DEBUG)
    if _HANDLER not in LOGGER.handlers:
        LOGGER.addHandler(_HANDLER)
    LOGGER.propagate = False


def quiet() -> bool:
    """True under -q: no reports and no progress bar."""
    return not LOGGER.isEnabledFor(logging.INFO)


def report(message: str) -> None:
    """A result the user asked for (a summary, the files written): standard output."""
    LOGGER.info(message)


def warn(message: str) -> None:
    """Something the user should look at before trusting the result: standard error."""
    LOGGER.warning(f"warning: {message}")


def detail(message: str) -> None:
    """What only -v shows (timings, choices made): standard error."""
    LOGGER.debug(message)
