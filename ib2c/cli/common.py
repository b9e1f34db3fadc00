"""What several subcommands share: loading a network and printing its diagnostics."""

from __future__ import annotations

import sys
from pathlib import Path

from ib2c.designer.check import CheckResult, check_network
from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.report import as_json, human, visible

EXIT_OK, EXIT_ERRORS, EXIT_USAGE = 0, 1, 2


def add_network_argument(parser, *, many: bool = False) -> None:
    """The positional NET.yaml argument (several with `many`) and `--allow-outside`."""
    if many:
        parser.add_argument("networks", nargs="+", metavar="NET.yaml", help="network files")
    else:
        parser.add_argument("network", metavar="NET.yaml", help="the network file")
    parser.add_argument("--allow-outside", action="store_true",
                        help="let group files lie outside the network's folder")


def load_checked(path: str, *, quiet_warnings: bool = True, robot: str | None = None,
                 allow_outside: bool = False) -> tuple[CheckResult | None, int]:
    """Check the network; print errors to stderr; return the result and an exit code.

    The result is None (with exit code 1 or 2) when the network has errors. `robot` is the
    robot file a command was given (`--robot`), whose values the network's `robot.PATH` read.
    """
    if not Path(path).is_file():
        problem = "is a directory" if Path(path).is_dir() else "no such file"
        print(visible(f"ib2c: {path}: {problem}"), file=sys.stderr)
        return None, EXIT_USAGE
    if robot is not None and not Path(robot).is_file():
        print(visible(f"ib2c: {robot}: no such file"), file=sys.stderr)
        return None, EXIT_USAGE
    result = check_network(path, robot=robot, allow_outside=allow_outside)
    shown = result.diagnostics if not quiet_warnings else result.errors
    if result.errors or result.ir is None:
        print(human(shown, result.sources, color=sys.stderr.isatty()), file=sys.stderr)
        return None, EXIT_ERRORS
    return result, EXIT_OK


def robot_file(args, ir, command: str) -> tuple[str | None, int]:
    """The robot file from `--robot` or the network's `robot:`; prints why when there is none."""
    path = args.robot or ir.robot
    if path is None:
        print(visible(f"ib2c: {command} needs a robot: pass --robot ROBOT.yaml or name one in the "
              "network's `robot:`"), file=sys.stderr)
        return None, EXIT_USAGE
    if not Path(path).is_file():
        print(visible(f"ib2c: {path}: no such file"), file=sys.stderr)
        return None, EXIT_USAGE
    return path, EXIT_OK


def print_error(error: DiagnosticError) -> None:
    """Print the diagnostics of a description file that failed to load (robot, world)."""
    sources: dict[str, list[str]] = {}
    for d in error.diagnostics:
        try:
            sources[d.file] = Path(d.file).read_text(encoding="utf-8").splitlines()
        except (OSError, UnicodeDecodeError):
            pass
    print(human(error.diagnostics, sources, color=sys.stderr.isatty()), file=sys.stderr)


def print_diagnostics(result: CheckResult, fmt: str) -> None:
    """Print in the chosen format to stdout."""
    if fmt == "json":
        print(as_json(result.diagnostics))
    else:
        print(human(result.diagnostics, result.sources, color=sys.stdout.isatty()))
