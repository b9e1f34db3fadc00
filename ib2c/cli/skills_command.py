"""List the library's skills and their signatures: ports with units, params, properties.

`ib2c skills` lists every skill by kind (sensing, behaviour, actuation); `ib2c skills NAME`
shows one signature; `--format json` prints them as strict JSON (an unbounded range or an
infinite default is `null`).
"""

from __future__ import annotations

import json
import sys

from ib2c.designer.report import visible
from ib2c.library import registry


def configure(parser) -> None:
    """Arguments of `ib2c skills`."""
    parser.add_argument("name", nargs="?", help="one skill, e.g. behaviour.turn_to_bearing")
    parser.add_argument("--format", choices=("text", "json"), default="text",
                        help="output format (default text)")


def run(args) -> int:
    """Print the registry or one skill."""
    names = registry.names()
    if args.name:
        if args.name not in names:
            import difflib

            close = difflib.get_close_matches(args.name, names, n=3)
            hint = f"; did you mean {', '.join(close)}?" if close else ""
            print(visible(f"ib2c: unknown skill `{visible(args.name, 80)}`{hint}"), file=sys.stderr)
            return 2
        names = [args.name]
    signatures = [s for s in (registry.signature(n) for n in names) if s is not None]
    if args.format == "json":
        data = [s.to_json() for s in signatures]
        print(json.dumps(data[0] if args.name else data, indent=2, allow_nan=False))
        return 0
    if not args.name:
        _list_by_kind(signatures)
        return 0
    for s in signatures:
        print(f"{s.name} ({s.kind.value})\n  {s.doc}")
        for title, ports in (("inputs", s.inputs), ("outputs", s.outputs)):
            if ports:
                print(f"  {title}:")
                for p in ports:
                    rng = f" in [{p.range[0]:g}, {p.range[1]:g}]" if p.range else ""
                    shape = f"[{p.shape[0]}]" if p.shape else ""
                    optional = f" (optional, default {p.default:g})" \
                        if p.default is not None else ""
                    print(f"    {p.name}{shape} [{p.unit}]{rng}{optional}  {p.doc}")
        if s.params:
            print("  params:")
            for p in s.params:
                rng = f" in [{p.range[0]:g}, {p.range[1]:g}]" if p.range else ""
                shape = f"[{p.shape[0]}]" if p.shape else ""
                each = " each" if p.shape else ""
                print(f"    {p.name}{shape} = {p.default:g}{each} [{p.unit}]{rng}  {p.doc}")
        if s.sizes:
            print("  sizes (fixed when the network is built):")
            for z in s.sizes:
                derived = f" = {z.formula}" if z.product else ""
                print(f"    {z.name}{derived} in [{z.range[0]}, {z.range[1]}]  {z.doc}")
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


def _list_by_kind(signatures) -> None:
    """One line per skill under a heading per kind, sensing first."""
    from ib2c.library.signature import SkillKind

    for kind in (SkillKind.SENSING, SkillKind.BEHAVIOUR, SkillKind.ACTUATION):
        of_kind = [s for s in signatures if s.kind is kind]
        if not of_kind:
            continue
        print(f"{kind.value} ({len(of_kind)}):")
        for s in of_kind:
            summary = s.doc.split(": ")[0].split(" (book")[0] if s.doc else ""
            if len(summary) > 70:
                summary = summary[:69].rstrip() + "…"
            print(f"  {s.name:<36} {summary}")
