"""Time of every library skill per call inside the generated Python controllers of 05–09.

Run `python -m bench.bench_skill_cycles [--seconds 20] [--examples 06 09]` from the project
root. Each example runs in the simulator (`ib2c sim … --controller python --no-plots`, the
world of its README) for `--seconds` of simulated time; every registered skill class's
`step` (modules) or `transfer` (behaviour skills) is wrapped to add up its process CPU time,
so the figures are what each skill costs inside the controller's cycle on the examples' own
sizes (181 laser beams, 170 × 130 cells, 100 particles …). Printed per skill: calls, the mean
and the largest time of a call, and the mean against the cycle the skill runs in (the
network's dt times its `every`) and against dt itself, the budget of the one cycle that runs
it. Beside it: whether the skill's module imports numpy at its top level.
"""

from __future__ import annotations

import argparse
import re
import sys
import tempfile
import time
from collections import defaultdict
from functools import wraps
from pathlib import Path

from ib2c.library import registry
from ib2c.library.skill import Module

ROOT = Path(__file__).resolve().parent.parent
WORLDS = {"09_fastslam": "two_rooms_pillars.yaml"}


def _instrument(totals: dict[str, list[float]]) -> None:
    """Wrap every registered skill class's per-cycle method to add up its CPU time."""
    for name in registry.names():
        cls = registry.lookup(name)
        method = "step" if issubclass(cls, Module) else "transfer"
        original = getattr(cls, method)

        def timed(self, *args, _original=original, _name=name):
            start = time.process_time()
            _original(self, *args)
            spent = time.process_time() - start
            entry = totals[_name]
            entry[0] += 1
            entry[1] += spent
            entry[2] = max(entry[2], spent)

        setattr(cls, method, wraps(original)(timed))


def _imports_numpy(name: str) -> bool:
    """Whether the module of skill `name` imports numpy at its top level."""
    module = sys.modules[registry.lookup(name).__module__]
    source = Path(module.__file__).read_text(encoding="utf-8")
    return re.search(r"^(import numpy|from numpy)", source, re.MULTILINE) is not None


def main(argv: list[str] | None = None) -> int:
    """Run the examples and print one row per skill."""
    from ib2c.cli.main import main as cli
    from ib2c.designer.resolve import build

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--examples", nargs="*", default=["05", "06", "07", "08", "09"])
    args = parser.parse_args(argv)
    totals: dict[str, list[float]] = defaultdict(lambda: [0, 0.0, 0.0])
    _instrument(totals)
    print(f"{'example':22s} {'skill':32s} {'calls':>6s} {'mean ms':>8s} {'max ms':>7s} "
          f"{'of its cycle':>12s} {'of dt':>6s}  numpy")
    for network in sorted((ROOT / "examples").glob("[0-9]*/network.yaml")):
        example = network.parent.name
        if not example.startswith(tuple(args.examples)):
            continue
        ir = build(network).ir
        assert ir is not None, network
        every = {node.skill: node.every for node in ir.modules}
        totals.clear()
        world = ROOT / "examples" / "worlds" / WORLDS.get(example, "two_rooms.yaml")
        with tempfile.TemporaryDirectory() as out:
            cli(["sim", str(network), "--world", str(world), "--seconds", str(args.seconds),
                 "--controller", "python", "--no-plots", "-o", out, "-q"])
        for name, (calls, spent, longest) in sorted(totals.items(), key=lambda i: -i[1][1]):
            mean = spent / calls
            period = ir.dt * every.get(name, 1)
            print(f"{example:22s} {name:32s} {calls:6d} {mean * 1e3:8.3f} {longest * 1e3:7.2f} "
                  f"{mean / period:12.2%} {mean / ir.dt:6.1%}  "
                  f"{'yes' if _imports_numpy(name) else 'no'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
