"""Write a seeded building to explore as a world file: rooms on a grid, doorways, furniture.

`ib2c world generate --seed N -o world.yaml` draws the building `N` names
(`ib2c.runtime.building_generator`): 2 × 2 or 3 × 2 rooms, every one reachable through doorways
by the explorer's body, tables on legs, shelves, pillars and turned cabinets in them, and a
free start. The same seed writes the same file.
"""

from __future__ import annotations

import sys

from ib2c.cli.common import EXIT_OK, EXIT_USAGE


def configure(parser) -> None:
    """Arguments of `ib2c world`."""
    parser.add_argument("action", choices=("generate",), help="what to do (generate a building)")
    parser.add_argument("--seed", type=int, default=0, help="which building (default 0)")
    parser.add_argument("-o", "--output", metavar="FILE", help="write to FILE, not stdout")


def run(args) -> int:
    """Print or write the building."""
    from ib2c.runtime.building_generator import building, world_text

    if args.seed < 0:
        print("ib2c: --seed must be a whole number >= 0", file=sys.stderr)
        return EXIT_USAGE
    text = f"# A building drawn by `ib2c world generate --seed {args.seed}`.\n" + world_text(
        building(args.seed))
    if not args.output:
        sys.stdout.write(text)
        return EXIT_OK
    try:
        with open(args.output, "w", encoding="utf-8") as stream:
            stream.write(text)
    except OSError as error:
        print(f"ib2c: {args.output}: {error.strerror or error}", file=sys.stderr)
        return EXIT_USAGE
    return EXIT_OK
