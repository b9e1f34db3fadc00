"""The `ib2c` command: one subcommand per module of this package.

Exit codes: 0 success (a clean network), 1 errors found, 2 usage or I/O problem.
"""

from __future__ import annotations

import argparse
import atexit
import difflib
import importlib
import importlib.util
import os
import re
import sys
import threading
from collections.abc import Sequence
from typing import NoReturn

from ib2c import __version__
from ib2c.cli.console import configure
from ib2c.cli.help_text import description

# Modules of the extras (pyproject.toml): a command that needs one names the extra to install.
EXTRAS = {"pymunk": "sim", "pybullet": "sim", "matplotlib": "sim", "mcap": "sim", "PIL": "sim",
          "aiohttp": "sim", "tqdm": "sim", "serial": "hardware", "cobs": "hardware",
          "dask": "sweep", "distributed": "sweep"}
NEEDS_BOTH = frozenset({"run"})  # a robot run records its trace like a simulated one

COMMANDS: tuple[tuple[str, str], ...] = (
    ("check", "validate and analyse a network"),
    ("graph", "draw the activity graph"),
    ("explain", "stimulation, inhibition and activity flow of one behaviour"),
    ("trace", "run the reference interpreter over an input trace"),
    ("generate", "generate a Python or C++ controller"),
    ("sim", "run a network in simulation"),
    ("sweep", "many simulation runs over seeds, worlds and params, on Dask"),
    ("run", "run a network on a robot over a serial link"),
    ("replay", "show a recorded MCAP trace on the monitor page"),
    ("emulate", "run the reference firmware as a simulated robot on a pty"),
    ("skills", "list the library's skills and their signatures"),
    ("fmt", "rewrite network files as plain YAML (quoted expressions)"),
    ("schema", "print the JSON Schema of network, robot, world or sweep files"),
    ("world", "write a seeded building (rooms, doorways, furniture) as a world file"),
)


class _Parser(argparse.ArgumentParser):
    """argparse with a suggestion for a mistyped choice (`--backend pybulet`, `ib2c chek`)."""

    def _check_value(self, action, value):  # argparse's hook for every value with choices
        choices = action.choices
        if choices is not None and value not in choices:
            names = [str(choice) for choice in choices]
            close = difflib.get_close_matches(str(value), names, n=1)
            if close:
                raise argparse.ArgumentError(
                    action, f"invalid choice: {value!r}; did you mean {close[0]!r}? (choose "
                    f"from {', '.join(map(repr, names))})")
        super()._check_value(action, value)

    def error(self, message: str):  # noqa: D102 - argparse's hook for every usage error
        if message.startswith("unrecognized arguments: "):
            flags = [f for f in map(_flag_for, message.split(": ", 1)[1].split()) if f]
            message += "".join(f"; {flag}" for flag in flags)
        super().error(message)


_KIND_LINE = re.compile(r"^(network|robot|world|sweep):\s*[A-Za-z_][A-Za-z0-9_]*\s*$",
                        re.MULTILINE)
_FLAGS = {"world": "a world file: give it as `--world {}`",
          "robot": "a robot file: give it as `--robot {}`",
          "sweep": "a sweep file: run it with `ib2c sweep {}`",
          "network": "a network file: a command takes one network"}


def _flag_for(word: str) -> str | None:
    """For a description file given without its flag: which flag it goes to."""
    if not word.endswith((".yaml", ".yml")):
        return None
    try:
        with open(word, encoding="utf-8", errors="replace") as stream:
            head = stream.read(64 * 1024)
    except OSError:
        return None
    kind = _KIND_LINE.search(head)
    return f"`{word}` is {_FLAGS[kind.group(1)].format(word)}" if kind else None


def parser(argv: Sequence[str] | None = None) -> tuple[argparse.ArgumentParser, dict]:
    """The argument parser, with the arguments of the subcommand `argv` names.

    Only that subcommand's module is imported (the others are listed by name and help text),
    so `ib2c --help` does not pay for the designer, the code generators and the simulators.
    Without `argv` every subcommand is configured.
    """
    top = _Parser(prog="ib2c", description="Design tool for iB2C behaviour "
                                  "networks.")
    top.add_argument("--version", action="version", version=f"ib2c {__version__}")
    _add_verbosity(top, 0)
    sub = top.add_subparsers(dest="command", metavar="COMMAND")
    chosen = _chosen(argv)
    handlers = {}
    for name, help_text in COMMANDS:
        module_name = f"ib2c.cli.{name}_command"
        if importlib.util.find_spec(module_name) is None:
            continue
        if chosen is not None and name != chosen:
            sub.add_parser(name, help=help_text)
            continue
        module = importlib.import_module(module_name)
        command = sub.add_parser(name, help=help_text, description=description(module.__doc__),
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
        module.configure(command)
        _add_verbosity(command, argparse.SUPPRESS)
        handlers[name] = module.run
    return top, handlers


def _add_verbosity(parser: argparse.ArgumentParser, default) -> None:
    """-v and -q, before or after the subcommand (SUPPRESS there keeps the top level's count)."""
    parser.add_argument("-v", "--verbose", action="count", default=default,
                        help="also print details (timings, the choices a command made)")
    parser.add_argument("-q", "--quiet", action="count", default=default,
                        help="print errors and warnings only (no summary, no progress bar)")


def _chosen(argv: Sequence[str] | None) -> str | None:
    """The subcommand `argv` names ("" for none), or None to configure them all."""
    if argv is None:
        return None
    # Top-level options take no values, so the first other word is the subcommand.
    words = [word for word in argv if not word.startswith("-")]
    return words[0] if words else ""


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script."""
    # Ctrl-C while the command's modules are still being imported (a second or more for
    # `check`) is an interruption like any other, not a traceback through importlib.
    try:
        return _main(list(sys.argv[1:] if argv is None else argv))
    except KeyboardInterrupt:
        print("ib2c: interrupted", file=sys.stderr)
        return 130


def _main(words: list[str]) -> int:
    try:
        top, handlers = parser(words)
    except ModuleNotFoundError as error:
        return _missing_extra(error, _chosen(words) or "ib2c")
    args = top.parse_args(words)
    if args.command is None:
        top.print_help()
        return 2
    configure(args.verbose - args.quiet)
    try:
        return int(handlers[args.command](args))
    except ModuleNotFoundError as error:
        return _missing_extra(error, args.command)
    except BrokenPipeError:
        return 0
    except Exception as error:  # noqa: BLE001 - a bug of ours is a report, not a traceback
        return _internal_error(error, args.command, args.verbose > 0)


def script() -> NoReturn:
    """The `ib2c` console script and `python -m ib2c`: `main`, then end the process at once.

    Freeing a large command's objects one by one at the interpreter's end took long: 0.74 s
    after `ib2c check` of 2000 behaviours (the IR, the z3 terms), 0.17–0.26 s after `ib2c sim`
    of the flagship (its run in memory). Once the command is done the exit handlers run
    (temporary folders, a sweep's cluster) and the output is flushed, and the process ends
    without that teardown; while a thread that is not a daemon runs, the interpreter exits as
    usual, which waits for it.
    """
    code = main()
    if any(not t.daemon for t in threading.enumerate() if t is not threading.main_thread()):
        sys.exit(code)
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe or stream: nothing more to say
            pass
    os._exit(code)


INTERNAL_ERROR = 70
"""The exit code of a fault in ib2c itself (`EX_SOFTWARE` of sysexits.h): not 1 (errors in
the input) nor 2 (usage), so scripts and the fuzz harness tell it from both."""


def _internal_error(error: Exception, command: str, verbose: bool) -> int:
    """Report an exception nothing else handled: one line, the traceback with -v."""
    if verbose:
        import traceback

        traceback.print_exception(error, file=sys.stderr)
    what = "out of memory" if isinstance(error, MemoryError) else \
        f"internal error: {type(error).__name__}: {error}"
    print(f"ib2c {command}: {what}" + ("" if verbose else " (-v prints the traceback)")
          + "; please report it with the command and its input files", file=sys.stderr)
    return INTERNAL_ERROR


def _missing_extra(error: ModuleNotFoundError, command: str) -> int:
    """Name the extra that installs a missing module; re-raise for any other module."""
    root = (error.name or "").split(".")[0]
    extra = EXTRAS.get(root)
    if extra is None:
        raise error
    extra = "sim,hardware" if command in NEEDS_BOTH else extra
    plural = "s" if "," in extra else ""
    print(f"ib2c: `ib2c {command}` needs the {extra} extra{plural} (module {root} is not "
          f"installed): pip install 'ib2c[{extra}]'", file=sys.stderr)
    return 2


if __name__ == "__main__":
    script()
