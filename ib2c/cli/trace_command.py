"""Run the reference interpreter over an input trace (CSV, spec §5.1) and write the output trace.

Every network input needs a column; extra columns are ignored. The output has a `cycle` column,
one column per network output and ι, a, r and derived activities of every behaviour. Monitor
violations (spec §7) are summarised on stderr; `--violations FILE` writes them all.
"""

from __future__ import annotations

import csv
import io
import os
import stat
import sys
from contextlib import ExitStack

from ib2c.cli.arguments import tolerance
from ib2c.cli.common import (
    EXIT_ERRORS,
    EXIT_OK,
    EXIT_USAGE,
    add_network_argument,
    file_problem,
    load_checked,
    refuse_file,
)
from ib2c.designer.execution.interpreter import CycleError, Interpreter
from ib2c.designer.execution.monitors import Monitor
from ib2c.designer.report import visible
from ib2c.runtime.trace_compare import compare
from ib2c.runtime.trace_csv import TraceError, read_inputs


def configure(parser) -> None:
    """Arguments of `ib2c trace`."""
    add_network_argument(parser)
    parser.add_argument("--inputs", required=True, metavar="IN.csv",
                        help="input trace; `-` reads standard input")
    parser.add_argument("-o", "--output", default="-", metavar="OUT.csv",
                        help="output trace (default: standard output)")
    parser.add_argument("--violations", metavar="FILE", help="write every monitor violation")
    parser.add_argument("--expect", metavar="TRACE.csv",
                        help="compare the output with this trace (e.g. from generated code); "
                             "exit 1 when they differ")
    parser.add_argument("--tolerance", type=tolerance, default=0.0,
                        help="relative tolerance of --expect (default 0: bit-identical)")


def run(args) -> int:
    """Interpret the network over the input trace."""
    if args.expect and args.output == "-":
        # Refused before running, so no trace floods standard output first.
        print("ib2c: --expect needs -o FILE (-o /dev/null keeps no copy)", file=sys.stderr)
        return EXIT_USAGE
    if args.expect and refuse_file(args.expect):
        return EXIT_USAGE
    problem = None if args.inputs == "-" else file_problem(args.inputs)
    if problem is not None and not (problem == "is not a regular file"
                                    and stat.S_ISFIFO(os.stat(args.inputs).st_mode)):
        # A pipe (`<(...)`, a named pipe) is a stream of rows too; a device is not.
        print(visible(f"ib2c: {args.inputs}: {problem}", 300), file=sys.stderr)
        return EXIT_USAGE
    result, code = load_checked(args.network, allow_outside=args.allow_outside)
    if result is None:
        return code
    ir = result.ir
    assert ir is not None
    names = ir.input_columns()
    try:
        # Undecodable bytes stay in the text (as surrogates) so that the cell holding them is
        # reported like any other cell that is not a number.
        if args.inputs == "-":
            stdin = io.TextIOWrapper(sys.stdin.buffer, encoding="utf-8",
                                     errors="surrogateescape", newline="")
            rows = read_inputs(stdin, names, "<stdin>")
        else:
            with open(args.inputs, newline="", encoding="utf-8",
                      errors="surrogateescape") as stream:
                rows = read_inputs(stream, names, args.inputs)
    except OSError as exc:
        print(visible(f"ib2c: {args.inputs}: {exc.strerror}"), file=sys.stderr)
        return EXIT_USAGE
    except TraceError as exc:
        print(visible(f"ib2c: {exc}"), file=sys.stderr)
        return EXIT_ERRORS
    monitor = Monitor()
    interpreter = Interpreter(ir, monitor)
    # --expect compares what was computed, kept here, not what the output file reads back: a
    # device (/dev/null) or a pipe keeps nothing to read.
    kept = io.StringIO() if args.expect else None
    try:
        with ExitStack() as stack:
            out = sys.stdout if args.output == "-" else stack.enter_context(
                open(args.output, "w", encoding="utf-8", newline=""))
            write = out.write if kept is None else _tee(out.write, kept.write)
            write(",".join(ir.trace_columns()) + "\n")
            for cycle, row in enumerate(rows):
                try:
                    interpreter.step_values(row)
                except CycleError as exc:
                    print(visible(f"ib2c: {exc}; the trace up to the previous cycle is "
                                  "written"), file=sys.stderr)
                    return EXIT_ERRORS
                write(f"{cycle}," + ",".join(map(repr, interpreter.row())) + "\n")
    except OSError as exc:  # cannot open, a full disk, a closed pipe
        print(visible(f"ib2c: {args.output}: {exc.strerror or exc}"), file=sys.stderr)
        return EXIT_USAGE
    code = EXIT_OK
    if kept is not None:
        kept.seek(0)
        code = _compare(args, kept)
    if monitor.violations:
        print(visible(f"ib2c: monitors: {monitor.summary()}"
              + ("" if args.violations else " (--violations FILE lists each)")), file=sys.stderr)
        if args.violations:
            try:
                with open(args.violations, "w", encoding="utf-8") as stream:
                    stream.writelines(v.describe() + "\n" for v in monitor.violations)
            except OSError as exc:
                print(visible(f"ib2c: {args.violations}: {exc.strerror}"), file=sys.stderr)
                return EXIT_USAGE
    return code


def _tee(first, second):
    """One write function that writes to both."""
    def write(text: str) -> None:
        first(text)
        second(text)

    return write


def _compare(args, ours: io.StringIO) -> int:
    try:
        with open(args.expect, encoding="utf-8") as theirs:
            comparison = compare(ours, theirs, args.tolerance)
    except OSError as exc:
        print(visible(f"ib2c: {exc.filename}: {exc.strerror}"), file=sys.stderr)
        return EXIT_USAGE
    except (ValueError, IndexError, csv.Error):
        print(visible(f"ib2c: {args.expect}: not a trace"), file=sys.stderr)
        return EXIT_ERRORS
    print(visible(f"ib2c: {args.expect}: {comparison.describe()}"), file=sys.stderr)
    return EXIT_OK if comparison.equal else EXIT_ERRORS
