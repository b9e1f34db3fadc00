"""What the live monitor's page is told once: the network, its graph, the world and the robot.

The graph is the drawing of `ib2c graph` (Graphviz SVG: every node a `<g class="node">` whose
`<title>` is its qualified name, every edge a `<g class="edge">` titled `SOURCE->TARGET`), so
the page finds each behaviour's box and each edge by name. Behaviours come in the order of the
frames' `meta` lists (`ib2c.runtime.monitor_session`), each with where it is written
(file:line), its params and derived activities; params with their value, declared range
(None: fixed) and unit. The world is its obstacles as polygons and circles and its goals.

>>> from ib2c.runtime.world_description import WorldSpec
>>> world = world_description(WorldSpec(world="w", cylinders=[{"center": [1, 2],
...                                                           "radius": 0.5}]))
>>> world["circles"], world["goals"]
([[1.0, 2.0, 0.5]], [])
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

from ib2c.designer.graph import GraphvizMissing, render, to_dot
from ib2c.designer.ir import NetworkIR
from ib2c.runtime.world_description import WorldSpec


def graph_svg(ir: NetworkIR) -> str:
    """The activity graph as SVG text, or an empty string without Graphviz's `dot`."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "graph.svg"
        try:
            render(to_dot(ir), path)
        except (GraphvizMissing, OSError):
            return ""
        text = path.read_text(encoding="utf-8")
    return text[text.index("<svg"):]  # no XML prologue inside the page


def _finite(value: float) -> float | None:
    """A number JSON can hold: None for an infinite or NaN one (a param may be `inf`)."""
    return float(value) if math.isfinite(value) else None


def world_description(world: WorldSpec | None) -> dict:
    """The world's obstacles (polygons, circles [m]), goals [m] and goal tolerance [m]."""
    if world is None:
        return {"polygons": [], "circles": [], "goals": [], "tolerance": 0.0}
    geometry = world.geometry()
    return {"polygons": [p.tolist() for p in geometry.polygons],
            "circles": geometry.circles.tolist(),
            "goals": [[float(x), float(y)] for x, y in world.goals],
            "tolerance": float(world.goal_tolerance)}


def network_description(ir: NetworkIR, world: dict | None = None, reach: float = 0.2,
                        mode: str = "live") -> dict:
    """The `/network` document of the monitor's server.

    Args:
        ir: the network.
        world: the world drawn under the robot (`world_description`; None: none).
        reach: how far the robot's body reaches from its origin, drawn as a circle [m].
        mode: `live` (controls shown) or `replay` (a recorded trace: only the timeline).
    """
    params = [{"key": p.key, "value": _finite(p.value),
               "range": [_finite(v) for v in p.range] if p.range else None,
               "unit": p.unit, "where": f"{p.pos.file}:{p.pos.line}"} for p in ir.params]
    behaviours = [{"name": b.name, "where": f"{b.pos.file}:{b.pos.line}",
                   "doc": b.doc, "derived": list(b.derived_names),
                   "params": [p.key for p in ir.params if p.key.startswith(f"{b.name}.")]}
                  for b in ir.behaviours]
    return {"network": ir.name, "dt": ir.dt, "mode": mode, "svg": graph_svg(ir),
            "behaviours": behaviours, "params": params,
            "outputs": list(ir.output_columns()),
            "world": world if world is not None else world_description(None),
            "robot": {"radius": reach}}
