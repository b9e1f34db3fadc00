"""Print the JSON Schema of network, robot, world or sweep files, so editors validate them.

Each has an `$id`; `schemas/` holds the published copies. A first line
`# yaml-language-server: $schema=PATH/network.schema.json` lets VS Code's YAML extension use
one (docs/language.md).
"""

from __future__ import annotations

import json
import sys

from ib2c.cli.common import EXIT_OK, EXIT_USAGE
from ib2c.schemas import SCHEMA_IDS, schema


def configure(parser) -> None:
    """Arguments of `ib2c schema`."""
    parser.add_argument("--kind", choices=tuple(SCHEMA_IDS), default="network",
                        help="which files the schema describes (default network)")
    parser.add_argument("-o", "--output", metavar="FILE", help="write to FILE")


def run(args) -> int:
    """Print or write the schema."""
    text = json.dumps(schema(args.kind), indent=2, sort_keys=True)
    if not args.output:
        print(text)
        return EXIT_OK
    try:
        with open(args.output, "w", encoding="utf-8") as stream:
            stream.write(text + "\n")
    except OSError as error:
        print(f"ib2c: {args.output}: {error.strerror or error}", file=sys.stderr)
        return EXIT_USAGE
    return EXIT_OK
