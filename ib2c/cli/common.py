"""What several subcommands share: loading a network and printing its diagnostics."""

from __future__ import annotations

import os
import stat
import sys
from pathlib import Path

from ib2c.designer.check import CheckResult, check_network
from ib2c.designer.check_cache import CheckCache
from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.report import as_json, human, visible

EXIT_OK, EXIT_ERRORS, EXIT_USAGE = 0, 1, 2


def add_network_argument(parser, *, many: bool = False) -> None:
    """The positional NET.yaml argument (several with `many`) and `--allow-outside`."""
    if many:
        parser.add_argument("networks", nargs="+", metavar="NET.yaml",
                            help="network files (robot, world and sweep files are validated too)")
    else:
        parser.add_argument("network", metavar="NET.yaml", help="the network file")
    parser.add_argument("--allow-outside", action="store_true",
                        help="let group files and map images lie outside the folder of the file "
                        "naming them")


def file_problem(path: str) -> str | None:
    """Why `path` is not a file a command can read, or None.

    >>> file_problem("/"), file_problem("/dev/null"), file_problem("x" * 5000)
    ('is a directory', 'is not a regular file', 'File name too long')
    """
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        return "no such file"
    except (OSError, ValueError) as error:  # too long, a link loop, no permission, NUL
        return getattr(error, "strerror", None) or "cannot be read"
    if stat.S_ISDIR(mode):
        return "is a directory"
    if not stat.S_ISREG(mode):
        return "is not a regular file"
    return None


def output_folder_problem(path: str) -> str | None:
    """Why a file cannot be written at `path` because of its folder, with the fix, or None.

    >>> output_folder_problem("/dev/null/g.svg")
    '`/dev/null` is a file, not a folder: write into a folder that exists'
    >>> output_folder_problem("/no/such/folder/g.svg")
    'the folder `/no/such/folder` does not exist: create it first (mkdir -p /no/such/folder)'
    """
    folder = Path(path).parent
    if folder.is_dir():
        return None
    blocking = file_in_the_way(folder)
    if blocking is not None:
        return f"`{blocking}` is a file, not a folder: write into a folder that exists"
    return f"the folder `{folder}` does not exist: create it first (mkdir -p {folder})"


def file_in_the_way(folder: str | Path) -> Path | None:
    """The nearest existing path at or above `folder` when it is not a folder, else None."""
    folder = Path(folder)
    for above in (folder, *folder.parents):
        if above.exists():
            return None if above.is_dir() else above
    return None


def refuse_file(path: str) -> bool:
    """Print why `path` cannot be read, if it cannot; tell whether it was refused."""
    problem = file_problem(path)
    if problem is not None:
        print(visible(f"ib2c: {path}: {problem}", 300), file=sys.stderr)
    return problem is not None


def load_checked(path: str, *, quiet_warnings: bool = True, robot: str | None = None,
                 allow_outside: bool = False, cached: bool = False
                 ) -> tuple[CheckResult | None, int]:
    """Check the network; print errors to stderr; return the result and an exit code.

    The result is None (with exit code 1 or 2) when the network has errors. `robot` is the
    robot file a command was given (`--robot`), whose values the network's `robot.PATH` read.
    `cached` skips the proofs of a network proved free of errors before (the user's check
    cache, `ib2c.designer.check_cache`); only with `quiet_warnings`, as the rules' warnings
    are not kept.
    """
    if refuse_file(path) or (robot is not None and refuse_file(robot)):
        return None, EXIT_USAGE
    cache = CheckCache() if cached and quiet_warnings else None
    result = check_network(path, robot=robot, allow_outside=allow_outside, cache=cache)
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
    if refuse_file(path):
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
