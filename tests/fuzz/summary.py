"""The text summary of a fuzz run: inputs, kinds, exit codes, failure classes, rate."""

from __future__ import annotations

from collections import Counter

from tests.fuzz.case import FAILURE_KINDS, failure_class
from tests.fuzz.known import is_open
from tests.fuzz.runner import Failure, Summary


def classes(failures: list[Failure]) -> Counter[str]:
    """Failures per failure class."""
    return Counter(failure_class(f.case, f.outcome) for f in failures)


def new_failures(failures: list[Failure]) -> list[Failure]:
    """The failures whose class is not one of the open classes of `tests.fuzz.known`."""
    return [f for f in failures if not is_open(failure_class(f.case, f.outcome))]


def format_summary(summary: Summary) -> str:
    """Several lines describing a run."""
    rate = summary.inputs / summary.seconds if summary.seconds else 0.0
    kinds = Counter(f.outcome.kind for f in summary.failures)
    lines = [f"fuzz: {summary.inputs} inputs in {summary.seconds:.1f} s ({rate:.0f} inputs/s), "
             f"{len(summary.failures)} failures"
             + (" (" + ", ".join(f"{kinds[k]} {k}" for k in FAILURE_KINDS if kinds[k]) + ")"
                if kinds else "")]
    lines.append("  inputs per generator (mean time): " + ", ".join(
        f"{name} {count} ({1000 * summary.generator_seconds.get(name, 0) / count:.0f} ms)"
        for name, count in sorted(summary.per_generator.items())))
    lines.append("  slowest inputs: " + ", ".join(
        f"#{index} {seconds:.1f} s" for seconds, index in summary.slowest))
    lines.append("  exit codes: " + ", ".join(
        f"{code}: {count}" for code, count in sorted(summary.exit_codes.items())))
    for signature, count in classes(summary.failures).most_common():
        mark = " (open, listed in tests/fuzz/known.py)" if is_open(signature) else ""
        lines.append(f"  {count:6d} x {signature}{mark}")
    return "\n".join(lines)
