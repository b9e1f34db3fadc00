"""Print the JSON Schema of network files, so editors can validate and autocomplete them."""

from __future__ import annotations

import json

from ib2c.designer.language import json_schema


def configure(parser) -> None:
    """Arguments of `ib2c schema`."""
    parser.add_argument("-o", "--output", metavar="FILE", help="write to FILE")


def run(args) -> int:
    """Print or write the schema."""
    text = json.dumps(json_schema(), indent=2, sort_keys=True)
    if args.output:
        with open(args.output, "w", encoding="utf-8") as stream:
            stream.write(text + "\n")
    else:
        print(text)
    return 0
