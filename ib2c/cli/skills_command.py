"""List the library's skills and their signatures: ports with units, params, properties."""

from __future__ import annotations

import json
import sys

from ib2c.library import registry


def configure(parser) -> None:
    """Arguments of `ib2c skills`."""
    parser.add_argument("name", nargs="?", help="one skill, e.g. behaviour.turn_to_bearing")
    parser.add_argument("--format", choices=("text", "json"), default="text")


def run(args) -> int:
    """Print the registry or one skill."""
    names = registry.names()
    if args.name:
        if args.name not in names:
            import difflib

            close = difflib.get_close_matches(args.name, names, n=3)
            hint = f"; did you mean {', '.join(close)}?" if close else ""
            print(f"ib2c: unknown skill `{args.name}`{hint}", file=sys.stderr)
            return 2
        names = [args.name]
    signatures = [registry.signature(n) for n in names]
    if args.format == "json":
        data = [s.to_json() for s in signatures if s]
        print(json.dumps(data[0] if args.name else data, indent=2))
        return 0
    for s in signatures:
        assert s is not None
        if not args.name:
            print(f"{s.name:<40} {s.kind.value:<10} {s.doc.splitlines()[0] if s.doc else ''}")
            continue
        print(f"{s.name} ({s.kind.value})\n  {s.doc}")
        for title, ports in (("inputs", s.inputs), ("outputs", s.outputs)):
            if ports:
                print(f"  {title}:")
                for p in ports:
                    rng = f" in [{p.range[0]:g}, {p.range[1]:g}]" if p.range else ""
                    print(f"    {p.name} [{p.unit}]{rng}  {p.doc}")
        if s.params:
            print("  params:")
            for p in s.params:
                rng = f" in [{p.range[0]:g}, {p.range[1]:g}]" if p.range else ""
                print(f"    {p.name} = {p.default:g} [{p.unit}]{rng}  {p.doc}")
        if s.derived:
            print(f"  derived: {', '.join(s.derived)}")
        if s.activity:
            print(f"  activity: {s.activity}")
        if s.rating:
            print(f"  rating: {s.rating}")
        for port, formula in zip(s.outputs, s.transfer, strict=False):
            print(f"  {port.name} = {formula}")
        if s.properties:
            print(f"  proved: {', '.join(sorted(s.properties))}")
    return 0
