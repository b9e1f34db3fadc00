"""`python -m tests.fuzz`: run the fuzzer, or replay reproducers.

Exit code 0 when no input failed (open classes of `tests.fuzz.known` aside), 1 otherwise.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import time
from pathlib import Path

from tests.fuzz.case import failure_class
from tests.fuzz.corpus import case_at
from tests.fuzz.reproducer import ReproducerWriter, read_reproducer
from tests.fuzz.runner import Failure, Limits, Summary, run_cases
from tests.fuzz.summary import format_summary, new_failures


def _arguments(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="python -m tests.fuzz", description=__doc__)
    parser.add_argument("--inputs", type=int, default=100_000, help="inputs to run")
    parser.add_argument("--seed", type=int, help="seed of the inputs (default: the time)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="workers")
    parser.add_argument("--timeout", type=float, default=5.0, help="time per input [s]")
    parser.add_argument("--memory", type=int, default=3072, help="memory per worker [MiB]")
    parser.add_argument("--batch", type=int, default=40, help="inputs per forked worker")
    parser.add_argument("--out", type=Path, default=Path("out/fuzz"),
                        help="folder of the reproducers (default out/fuzz)")
    parser.add_argument("--replay", nargs="+", type=Path, metavar="FILE",
                        help="run these reproducers again instead of fuzzing")
    return parser.parse_args(argv)


class Progress:
    """Prints a progress line to stderr every few seconds."""

    def __init__(self, total: int, every: float = 10.0) -> None:
        self.total = total
        self.every = every
        self.last = time.monotonic()

    def __call__(self, summary: Summary) -> None:
        now = time.monotonic()
        if now - self.last >= self.every:
            self.last = now
            rate = summary.inputs / summary.seconds if summary.seconds else 0.0
            print(f"fuzz: {summary.inputs}/{self.total} inputs, {len(summary.failures)} "
                  f"failures, {rate:.0f} inputs/s", file=sys.stderr, flush=True)


def _replay(paths: list[Path], limits: Limits) -> int:
    cases = [read_reproducer(p) for p in paths]
    summary = run_cases(cases.__getitem__, list(range(len(cases))), limits)
    failed = {f.index: f for f in summary.failures}
    for index, path in enumerate(paths):
        failure = failed.get(index)
        if failure is None:
            print(f"{path}: passes now")
        else:
            outcome = failure.outcome
            print(f"{path}: {outcome.kind} ({outcome.detail or f'exit code {outcome.code}'})"
                  f"\n{outcome.output}")
    return 1 if failed else 0


def main(argv: list[str] | None = None) -> int:
    """Entry point."""
    args = _arguments(argv)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # workers stopped on the way out
    limits = Limits(timeout=args.timeout, memory=args.memory << 20, batch=args.batch,
                    jobs=max(1, args.jobs))
    if args.replay:
        return _replay(args.replay, limits)
    seed = args.seed if args.seed is not None else int(time.time())
    print(f"fuzz: seed {seed}, {args.inputs} inputs, {limits.jobs} workers", flush=True)
    writer = ReproducerWriter(args.out, seed)

    def report(failure: Failure) -> None:
        path = writer.add(failure)
        print(f"fuzz: input {failure.index} fails: {failure_class(failure.case, failure.outcome)}"
              + (f" ({path})" if path else ""), file=sys.stderr, flush=True)

    summary = run_cases(lambda i: case_at(seed, i), list(range(args.inputs)), limits,
                        Progress(args.inputs), report)
    print(format_summary(summary))
    if writer.written:
        print(f"  reproducers: {len(writer.written)} files in {args.out}/ (replay one with "
              f"python -m tests.fuzz --replay FILE)")
    return 1 if new_failures(summary.failures) else 0


if __name__ == "__main__":
    sys.exit(main())
