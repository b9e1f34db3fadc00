"""Explain one behaviour's place in the activity flow.

Stimulation and inhibition predecessors and successors (direct and transitive), where its
activity comes from (sources) and where it goes (sinks), as text or JSON.
"""

from __future__ import annotations

import json
import sys

from ib2c.cli.common import EXIT_OK, EXIT_USAGE, add_network_argument, load_checked
from ib2c.designer.explain import as_text, explain
from ib2c.designer.report import visible


def configure(parser) -> None:
    """Arguments of `ib2c explain`."""
    add_network_argument(parser)
    parser.add_argument("behaviour", metavar="BEHAVIOUR",
                        help="behaviour name (members of groups as GROUP.MEMBER)")
    parser.add_argument("--format", choices=("text", "json"), default="text",
                        help="output format")


def run(args) -> int:
    """Print the relations of the behaviour; return the exit code."""
    result, code = load_checked(args.network, allow_outside=args.allow_outside)
    if result is None:
        return code
    assert result.ir is not None
    names = [b.name for b in result.ir.behaviours]
    if args.behaviour not in names:
        import difflib

        close = difflib.get_close_matches(args.behaviour, names, n=1)
        hint = f"; did you mean `{close[0]}`?" if close else f"; behaviours: {', '.join(names)}"
        print(visible(f"ib2c: no behaviour `{visible(args.behaviour, 80)}` in {args.network}"
                      f"{hint}"), file=sys.stderr)
        return EXIT_USAGE
    report = explain(result.ir, args.behaviour)
    print(json.dumps(report, indent=2) if args.format == "json" else as_text(report))
    return EXIT_OK
