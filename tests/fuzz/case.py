"""One fuzz input, the outcome of running it, and how an outcome is judged."""

from __future__ import annotations

import re
from dataclasses import dataclass

TRACEBACK_MARK = "Traceback (most recent call last)"
ALLOWED_EXIT_CODES = (0, 1, 2)

# Failure kinds, in the order the summary lists them.
FAILURE_KINDS = ("crash", "hang", "memory", "traceback", "exit-code")


@dataclass(frozen=True)
class Case:
    """A fuzz input: the files it consists of and the target that reads them.

    Attributes:
        target: name of a target in `tests.fuzz.targets.TARGETS`.
        generator: the generator that made it (`mutate.bytes`, `structured.network`, …).
        files: file name (relative to the workspace) → content; the target's main file first.
        flags: extra command-line arguments for the target.
    """

    target: str
    generator: str
    files: dict[str, bytes]
    flags: tuple[str, ...] = ()


@dataclass
class Outcome:
    """What running a case gave.

    Attributes:
        kind: None when the case passed, else one of FAILURE_KINDS.
        code: the exit code (or the negative signal number of a crash).
        output: the last lines of stdout and stderr.
        detail: how the failure was found (signal name, seconds waited, …).
        alone: False when the failure showed only after earlier inputs of the same worker.
    """

    kind: str | None
    code: int
    output: str = ""
    detail: str = ""
    alone: bool = True


def judge(code: int, output: str) -> str | None:
    """The failure kind of a run that returned `code` and printed `output`, or None."""
    if TRACEBACK_MARK in output:
        return "memory" if "MemoryError" in output.splitlines()[-1:] else "traceback"
    if code not in ALLOWED_EXIT_CODES:
        return "exit-code"
    return None


_FRAME = re.compile(r'File "(?P<file>[^"]+)", line \d+,? in (?P<function>\S+)')
PROJECT_FOLDERS = ("designer", "runtime", "codegen", "library", "ib2c")


def last_frame(output: str) -> tuple[str, str]:
    """(file relative to the package root, function) of the innermost frame in the project.

    Reads tracebacks (innermost frame last) and faulthandler dumps (innermost first); the
    frame is the innermost one in the project's folders, else the innermost of all.
    """
    dump = output.rfind("most recent call first")
    if dump >= 0:
        frames = _FRAME.findall(output[dump:].split("\n\n", 1)[0])
    else:
        frames = _FRAME.findall(output)[::-1]
    frames = [(package_relative(file), function) for file, function in frames]
    ours = [f for f in frames if f[0].split("/", 1)[0] in PROJECT_FOLDERS]
    return next(iter(ours or frames), ("", ""))


def package_relative(file: str) -> str:
    """`/…/designer/resolve.py` → `designer/resolve.py`; other files keep their base name."""
    parts = file.replace("\\", "/").split("/")
    for top in (*PROJECT_FOLDERS, "tests"):
        if top in parts:
            index = len(parts) - 1 - parts[::-1].index(top)
            return "/".join(parts[index:])
    return parts[-1]


def exception_name(output: str) -> str:
    """The exception class named by a traceback's last line (`OverflowError`), or ''."""
    for line in reversed(output.splitlines()):
        match = re.match(r"([A-Za-z_][\w.]*(?:Error|Exception|Exit|Interrupt|Warning)\b)", line)
        if match:
            return match.group(1).rsplit(".", 1)[-1]
    return ""


def failure_class(case: Case, outcome: Outcome) -> str:
    """A failure's class: kind, exception and innermost frame, or kind, target and signal.

    >>> failure_class(Case("check", "noise.bytes", {}), Outcome("crash", -11, "", "SIGSEGV"))
    'crash:SIGSEGV::'
    """
    file, function = last_frame(outcome.output)
    if outcome.kind in ("traceback", "memory"):
        return f"{outcome.kind}:{exception_name(outcome.output)}:{file}:{function}"
    cause = outcome.detail if outcome.kind == "crash" else case.target
    return f"{outcome.kind}:{cause}:{file}:{function}"
