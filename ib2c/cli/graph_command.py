"""Draw the activity graph (book fig. 8.15) as SVG, PNG, PDF or DOT.

Layered by degree of freedom and level, the network's inputs on top and its outputs at the
bottom; stimulation, inhibition and activity-transfer edges are styled apart and explained in a
legend; groups are clusters (`--collapse-groups` draws each as one node); `--data` adds the
sensing and actuation modules and every value passed. In SVG each node's tooltip is its
FILE:LINE.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from ib2c.cli.common import (
    EXIT_OK,
    EXIT_USAGE,
    add_network_argument,
    load_checked,
    output_folder_problem,
)
from ib2c.designer.graph import GraphvizMissing, render, to_dot
from ib2c.designer.report import visible


def configure(parser) -> None:
    """Arguments of `ib2c graph`."""
    add_network_argument(parser)
    parser.add_argument("-o", "--output", metavar="FILE", required=True,
                        help="output file: .svg, .png, .pdf or .dot")
    parser.add_argument("--collapse-groups", action="store_true",
                        help="draw each group as one node")
    parser.add_argument("--data", action="store_true", help="also draw the modules and data edges")


def run(args) -> int:
    """Write the graph; return the exit code."""
    result, code = load_checked(args.network, allow_outside=args.allow_outside)
    if result is None:
        return code
    assert result.ir is not None
    problem = output_folder_problem(args.output)
    if problem is not None:
        print(visible(f"ib2c: -o {args.output}: {problem}"), file=sys.stderr)
        return EXIT_USAGE
    text = to_dot(result.ir, collapse_groups=args.collapse_groups, data_edges=args.data)
    try:
        render(text, Path(args.output))
    except subprocess.CalledProcessError as exc:
        detail = exc.stderr.decode(errors="replace").strip().splitlines() if exc.stderr else []
        print(visible(f"ib2c: graphviz could not write {args.output}"
              + (f": {detail[-1]}" if detail else "")), file=sys.stderr)
        return EXIT_USAGE
    except OSError as exc:
        print(visible(f"ib2c: -o {args.output}: {exc.strerror or exc}"), file=sys.stderr)
        return EXIT_USAGE
    except (ValueError, GraphvizMissing, subprocess.SubprocessError) as exc:
        print(visible(f"ib2c: {exc}"), file=sys.stderr)
        return EXIT_USAGE
    return EXIT_OK
