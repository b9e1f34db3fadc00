"""Validate and analyse networks: schema, references, structure, principles, design warnings.

A robot, world or sweep file is validated as its command would read it
(`ib2c/cli/check_descriptions.py`).

Exit code 0 when there is no error (warnings may be printed), 1 when there are errors, 2 for a
usage or I/O problem (a file that cannot be read).
"""

from __future__ import annotations

import json
import sys

from ib2c.cli.check_descriptions import check_description, description_kind
from ib2c.cli.common import EXIT_ERRORS, EXIT_OK, EXIT_USAGE, add_network_argument, refuse_file
from ib2c.designer.check import check_network
from ib2c.designer.report import human

FORMATS = ("text", "json", "sarif")


def configure(parser) -> None:
    """Arguments of `ib2c check`."""
    add_network_argument(parser, many=True)
    parser.add_argument("--format", choices=FORMATS, default="text", help="output format")
    parser.add_argument("--no-warnings", action="store_true", help="print errors only")
    parser.add_argument("--proofs", action="store_true",
                        help="list every principle result per behaviour, proved ones as notes")


def run(args) -> int:
    """Check each file; print diagnostics; return the exit code."""
    code = EXIT_OK
    everything = []
    results = []
    for path in args.networks:
        if refuse_file(path):
            code = max(code, EXIT_USAGE)
            continue
        result = check_network(path, proofs=args.proofs, allow_outside=args.allow_outside)
        kind = description_kind(result, path)
        if kind:
            result = check_description(path, kind, args.allow_outside)
        diagnostics = [d for d in result.diagnostics if d.is_error or not args.no_warnings]
        everything.extend(diagnostics)
        results.append((path, result, diagnostics))
        if result.errors:
            code = max(code, EXIT_ERRORS)
    if args.format == "json":
        # The files checked are named too, so a clean run says what it found clean.
        print(json.dumps({"diagnostics": [d.to_json() for d in everything],
                          "files": [_file_summary(path, diagnostics)
                                    for path, _, diagnostics in results]}, indent=2))
    elif args.format == "sarif":
        from ib2c.designer.sarif import sarif

        print(json.dumps(sarif(everything), indent=2))
    else:
        for path, result, diagnostics in results:
            text = human(diagnostics, result.sources, color=sys.stdout.isatty())
            print(text if diagnostics else f"{path}: {text}")
    return code


def _file_summary(path: str, diagnostics) -> dict:
    """`{"file", "errors", "warnings"}` of one checked file, for `--format json`."""
    errors = sum(1 for d in diagnostics if d.is_error)
    return {"file": path, "errors": errors,
            "warnings": sum(1 for d in diagnostics if d.severity.value == "warning")}
