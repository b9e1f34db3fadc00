"""The `ib2c` command: one subcommand per module of this package.

Exit codes: 0 success (a clean network), 1 errors found, 2 usage or I/O problem.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from ib2c import __version__

COMMANDS: tuple[tuple[str, str], ...] = (
    ("check", "validate and analyse a network"),
    ("graph", "draw the activity graph"),
    ("explain", "stimulation, inhibition and activity flow of one behaviour"),
    ("trace", "run the reference interpreter over an input trace"),
    ("generate", "generate a Python or C++ controller"),
    ("sim", "run a network in simulation"),
    ("run", "run a network on a robot over a serial link"),
    ("emulate", "run the reference firmware as a simulated robot on a pty"),
    ("skills", "list the library's skills and their signatures"),
    ("schema", "print the JSON Schema of network files"),
)


def parser() -> tuple[argparse.ArgumentParser, dict]:
    """The argument parser with every available subcommand."""
    top = argparse.ArgumentParser(prog="ib2c", description="Design tool for iB2C behaviour "
                                  "networks.")
    top.add_argument("--version", action="version", version=f"ib2c {__version__}")
    sub = top.add_subparsers(dest="command", metavar="COMMAND")
    handlers = {}
    for name, help_text in COMMANDS:
        try:
            module = importlib.import_module(f"ib2c.cli.{name}_command")
        except ModuleNotFoundError as exc:
            if exc.name != f"ib2c.cli.{name}_command":
                raise
            continue
        command = sub.add_parser(name, help=help_text, description=module.__doc__)
        module.configure(command)
        handlers[name] = module.run
    return top, handlers


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script."""
    top, handlers = parser()
    args = top.parse_args(argv)
    if args.command is None:
        top.print_help()
        return 2
    try:
        return int(handlers[args.command](args))
    except KeyboardInterrupt:
        print("ib2c: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
