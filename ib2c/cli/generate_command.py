"""Generate a Python or C++ controller from a checked network (spec §6).

Python: one module `DIR/NETWORK.py` with a `Controller` class; run as a script it turns an
input trace on stdin into an output trace on stdout (`--vectorise`: same-shaped statements
of a schedule level as numpy array operations). C++: a header, a source, a `main`, a
`CMakeLists.txt` and the runtime and skill headers they use, so `cmake -S DIR -B DIR/build &&
cmake --build DIR/build` builds the library and an executable named after the network;
with `--serial` also `NETWORK_serial PORT`, the controller on a robot's firmware over the
serial link (`docs/generated-code.md`).
"""

from __future__ import annotations

import sys

from ib2c.cli.common import (
    EXIT_ERRORS,
    EXIT_OK,
    EXIT_USAGE,
    add_network_argument,
    file_in_the_way,
    load_checked,
)
from ib2c.cli.console import report
from ib2c.codegen.writer import LANGUAGES, CodegenError, render, write
from ib2c.designer.report import visible


def configure(parser) -> None:
    """Arguments of `ib2c generate`."""
    add_network_argument(parser)
    parser.add_argument("--lang", required=True, choices=LANGUAGES, help="target language")
    parser.add_argument("-o", "--output", required=True, metavar="DIR",
                        help="output folder (created if needed)")
    parser.add_argument("--monitors", action="store_true",
                        help="compile in the run-time monitors of spec §7")
    parser.add_argument("--serial", action="store_true",
                        help="C++: also build NETWORK_serial, the controller on a robot's "
                        "firmware over the serial link")
    parser.add_argument("--vectorise", action="store_true",
                        help="Python: run the same-shaped statements of each schedule level as "
                        "one numpy operation over all of them (for networks of hundreds of "
                        "behaviours; bit-identical results, not combinable with --monitors; "
                        "docs/generated-code.md says when it pays)")
    parser.add_argument("--standalone", action="store_true",
                        help="Python: copy the few math functions the module calls into it, so "
                        "it runs on plain CPython without ib2c (networks without library "
                        "skills)")


def run(args) -> int:
    """Check the network, then write its controller."""
    result, code = load_checked(args.network, allow_outside=args.allow_outside)
    if result is None:
        return code
    assert result.ir is not None
    try:
        files = render(result.ir, args.lang, monitors=args.monitors, serial=args.serial,
                       vectorise=args.vectorise, standalone=args.standalone)
    except CodegenError as exc:
        print(visible(f"ib2c: {args.network}: {exc}"), file=sys.stderr)
        return EXIT_ERRORS
    blocking = file_in_the_way(args.output)
    if blocking is not None:
        print(visible(f"ib2c: -o {args.output}: `{blocking}` is a file, not a folder: write "
                      "into a folder, or a new one (created)"), file=sys.stderr)
        return EXIT_USAGE
    try:
        paths = write(files, args.output)
    except OSError as exc:
        print(visible(f"ib2c: {args.output}: {exc.strerror or exc}"), file=sys.stderr)
        return EXIT_USAGE
    for path in paths:
        report(str(path))
    return EXIT_OK
