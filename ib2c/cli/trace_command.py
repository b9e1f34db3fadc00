"""Run the reference interpreter over an input trace (CSV, spec §5.1) and write the output trace.

Every network input needs a column; extra columns are ignored. The output has a `cycle` column,
one column per network output and ι, a, r and derived activities of every behaviour. Monitor
violations (spec §7) are summarised on stderr; `--violations FILE` writes them all.
"""

from __future__ import annotations

import sys
from contextlib import ExitStack

from ib2c.cli.common import EXIT_ERRORS, EXIT_OK, EXIT_USAGE, add_network_argument, load_checked
from ib2c.runtime.interpreter import CycleError, Interpreter
from ib2c.runtime.monitors import Monitor
from ib2c.runtime.trace_csv import TraceError, read_inputs


def configure(parser) -> None:
    """Arguments of `ib2c trace`."""
    add_network_argument(parser)
    parser.add_argument("--inputs", required=True, metavar="IN.csv",
                        help="input trace; `-` reads standard input")
    parser.add_argument("-o", "--output", default="-", metavar="OUT.csv",
                        help="output trace (default: standard output)")
    parser.add_argument("--violations", metavar="FILE", help="write every monitor violation")


def run(args) -> int:
    """Interpret the network over the input trace."""
    result, code = load_checked(args.network)
    if result is None:
        return code
    ir = result.ir
    assert ir is not None
    names = tuple(i.name for i in ir.inputs)
    try:
        if args.inputs == "-":
            rows = read_inputs(sys.stdin, names, "<stdin>")
        else:
            with open(args.inputs, newline="", encoding="utf-8") as stream:
                rows = read_inputs(stream, names, args.inputs)
    except OSError as exc:
        print(f"ib2c: {args.inputs}: {exc.strerror}", file=sys.stderr)
        return EXIT_USAGE
    except (TraceError, UnicodeDecodeError) as exc:
        print(f"ib2c: {exc}", file=sys.stderr)
        return EXIT_ERRORS
    monitor = Monitor()
    interpreter = Interpreter(ir, monitor)
    with ExitStack() as stack:
        try:
            out = sys.stdout if args.output == "-" else stack.enter_context(
                open(args.output, "w", encoding="utf-8", newline=""))
        except OSError as exc:
            print(f"ib2c: {args.output}: {exc.strerror}", file=sys.stderr)
            return EXIT_USAGE
        out.write(",".join(ir.trace_columns()) + "\n")
        for cycle, row in enumerate(rows):
            try:
                interpreter.step_values(row)
            except CycleError as exc:
                print(f"ib2c: {exc}; the trace up to the previous cycle is written",
                      file=sys.stderr)
                return EXIT_ERRORS
            out.write(f"{cycle}," + ",".join(map(repr, interpreter.row())) + "\n")
    if monitor.violations:
        print(f"ib2c: monitors: {monitor.summary()}", file=sys.stderr)
        if args.violations:
            with open(args.violations, "w", encoding="utf-8") as stream:
                stream.writelines(v.describe() + "\n" for v in monitor.violations)
    return EXIT_OK
