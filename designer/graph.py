"""The activity graph drawn like book fig. 8.15, as Graphviz DOT (and SVG/PNG through `dot`).

Layered by degree of freedom (`ib2c.designer.graph_layers`): the behaviours of one DOF and
level share a row, inhibitions point up to the level they suppress, the DOF's fusion below
them, every DOF in a dotted frame of its own, the frames side by side with the fusions on
one row; an edge between two DOFs neither ranks nor orders them (constraint=false), so it
runs between the frames instead of pulling one DOF's rows into the other's. The network's
inputs are a row of ports on top, its outputs one at the bottom
(`ib2c.designer.graph_interface`). Behaviours are boxes, skill behaviours green boxes naming
their skill, fusion behaviours double-bordered hexagons counting their channels (whose arrows
meet in one point), activity inputs ovals; constantly stimulated behaviours carry a filled
triangle (as in the book's figures). Groups are clusters (or one node each with
`collapse_groups`). Edges: stimulation solid green with a normal arrow, inhibition dashed red
with a flat bar, activity transfer bold blue, outputs thin grey, and, when asked for, data
edges dotted grey with the sensing and actuation modules. Delayed edges say so. Every node's
tooltip (SVG) is where it is written, FILE:LINE. A legend explains the marks drawn.

>>> from ib2c.designer.check import check_network
>>> text = to_dot(check_network("tests/fixtures/turn_and_stop.yaml").ir)
>>> '"stop" -> "cruise"' in text and "arrowhead=tee" in text
True
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ib2c.designer.activity_flow import activity_graph
from ib2c.designer.diagnostics import SourcePosition
from ib2c.designer.graph_interface import (
    INPUTS,
    OUTPUTS,
    data_refs,
    endpoint,
    output_sources,
    port,
    record,
    value_inputs,
)
from ib2c.designer.graph_layers import layers
from ib2c.designer.graph_legend import legend
from ib2c.designer.ir import FusionBehaviour, NetworkIR, SkillBehaviour

EDGE_STYLES = {
    "stimulation": 'color="#2e7d32", penwidth=1.6, arrowhead=normal',
    "inhibition": 'color="#c62828", style=dashed, penwidth=1.6, arrowhead=tee',
    "transfer": 'color="#1565c0", penwidth=2.4, arrowhead=vee',
    "data": 'color="#9e9e9e", style=dotted, arrowhead=open',
    "output": 'color="#616161", penwidth=1.0, arrowhead=normal',
}
NODE_STYLES = {
    "behaviour": 'shape=box, style="rounded,filled", fillcolor="#fff8e1"',
    "skill": 'shape=box, style="rounded,filled,bold", fillcolor="#e8f5e9", color="#2e7d32"',
    "fusion": 'shape=hexagon, peripheries=2, style=filled, fillcolor="#e3f2fd"',
    "group": 'shape=box3d, style=filled, fillcolor="#f3e5f5"',
    "input": 'shape=oval, style=filled, fillcolor="#eceff1"',
    "interface": 'shape=record, style="rounded,filled", fillcolor="#eceff1"',
    "module": 'shape=component, style=filled, fillcolor="#f5f5f5"',
}
_MODES = {"maximum": "maximum", "weighted_average": "weighted average",
          "weighted_sum": "weighted sum"}


class GraphvizMissing(RuntimeError):
    """The `dot` program is not installed (Debian package `graphviz`)."""


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _label(*rows: str) -> str:
    """A quoted label of centred rows."""
    return "\\n".join(_quote(row)[1:-1] for row in rows).join('""')


def _node(name: str, label: str, tooltip: str, style: str, indent: str = "  ") -> str:
    """The DOT line of a node, `label` quoted already."""
    return f"{indent}{_quote(name)} [label={label}, tooltip={_quote(tooltip)}, {style}];"


def _where(pos: SourcePosition) -> str:
    return f"{pos.file}:{pos.line}"


def _at(node: str, port_name: str | None) -> str:
    return _quote(node) + (f":{port_name}" if port_name else "")


def to_dot(ir: NetworkIR, *, collapse_groups: bool = False, data_edges: bool = False) -> str:
    """The DOT text of the network's activity graph."""
    graph = activity_graph(ir)
    groups = {b.name for b in ir.behaviours if graph.nodes[b.name]["kind"] == "group"}
    nodes = {n.name: n for n in ir.nodes}
    inputs = {f"input:{i.name}": i for i in ir.inputs}

    def shown(name: str) -> str:
        """The node a behaviour is drawn as (its outermost group when collapsed)."""
        if not collapse_groups or name not in graph:
            return name
        group = graph.nodes[name]["group"]
        while group is not None and graph.nodes[group]["group"] is not None:
            group = graph.nodes[group]["group"]
        return group or name

    def frame(name: str) -> str | None:
        """The group cluster a drawn node sits in."""
        if collapse_groups or name not in graph:
            return None
        return name if name in groups else graph.nodes[name]["group"]

    lines = [f"digraph {_quote(ir.name)} {{",
             '  graph [rankdir=TB, fontname="Helvetica", fontsize=12, nodesep=0.35,'
             ' ranksep=0.45, newrank=true,'
             f' label={_quote(f"activity graph of {ir.name}")}, labelloc=t];',
             '  node [fontname="Helvetica", fontsize=11];',
             '  edge [fontname="Helvetica", fontsize=9];']
    kinds: set[str] = set()

    def node_line(name: str, indent: str) -> str:
        data = graph.nodes[name]
        kind = data["kind"]
        kinds.add(kind)
        label = name.split(".")[-1] if data["group"] and not collapse_groups else name
        node: Any = inputs[name] if kind == "input" else nodes[name]
        if kind == "input":
            label = name.split(":", 1)[1]
        constant = data.get("constant")
        if constant is not None and constant > 0:
            label = f"▲ {label}"  # the book's filled triangle: constantly stimulated
            kinds.add("mark:constant")
        rows = [label]
        if isinstance(node, SkillBehaviour):
            rows.append(f"skill: {node.skill}")
        if isinstance(node, FusionBehaviour):
            count = len(node.channels)
            rows += [_MODES.get(node.mode, node.mode),
                     f"{count} channel" + ("s" if count != 1 else "")]
        tooltip = _where(node.pos) + (f" — {node.doc}" if node.doc else "")
        return _node(name, _label(*rows), tooltip, NODE_STYLES[kind], indent)

    placed: dict[str, str] = {}
    rows: dict[str | None, list[tuple[str, str, int, list[str]]]] = {}
    for layer in layers(ir):
        members = [m for m in layer.members if shown(m) == m]
        by_frame: dict[str | None, list[str]] = {}
        for member in members:
            by_frame.setdefault(frame(member), []).append(member)
            placed[member] = layer.fusion
        for where, row in by_frame.items():
            rows.setdefault(where, []).append((layer.fusion, layer.degree, layer.level, row))

    def rank_lines(where: str | None, indent: str, only: str | None = None) -> None:
        previous: tuple[str, list[str]] | None = None
        for fusion, degree, level, row in rows.get(where, []):
            if only is not None and fusion != only:
                continue
            lines.append(f"{indent}/* degree of freedom {degree}, level {level} */")
            lines.append(f"{indent}{{ rank=same; {'; '.join(map(_quote, row))}; }}")
            # Keeps a DOF's levels in order: its inhibitions, pointing up, do not constrain.
            if previous is not None and previous[0] == fusion:
                lines.append(f"{indent}{_quote(previous[1][0])} -> {_quote(row[0])} "
                             "[style=invis];")
            previous = (fusion, row)

    inside: dict[str | None, list[str]] = {}
    for name in graph.nodes:
        inside.setdefault(graph.nodes[name]["group"], []).append(name)
    dof = _degrees(rows.get(None, []))
    counts, first = _edges(ir, graph, shown, data_edges)

    def cluster(group: str, indent: str) -> None:
        lines.append(f"{indent}subgraph {_quote('cluster_' + group)} {{")
        lines.append(f'{indent}  label={_quote(group)}; style="rounded,dashed"; color="#7b1fa2";')
        lines.append(node_line(group, indent + "  "))
        for member in inside.get(group, []):
            if member in groups:
                cluster(member, indent + "  ")
            else:
                lines.append(node_line(member, indent + "  "))
        rank_lines(group, indent + "  ")
        lines.append(f"{indent}}}")

    # Each DOF's top-level rows and its fusion in a frame of their own, side by side: dot then
    # keeps a DOF's behaviours together and the edges between DOFs run between the frames
    # instead of weaving through the other DOF's rows.
    # A fusion that is a channel of another (a DOF split into a positive and a negative path,
    # book fig. 8.17) has its frame inside that fusion's: every node is drawn in one frame.
    degrees = dict.fromkeys((f, d) for f, d, _, _ in rows.get(None, []))
    outer = {inner: owner for owner, names in dof.items() for inner in names
             if inner in dof and inner != owner}

    def dof_frame(fusion: str, degree: str, indent: str) -> None:
        title = f"degree of freedom {degree}" if fusion not in outer else fusion
        lines.append(f"{indent}subgraph {_quote('cluster_dof_' + fusion)} {{")
        lines.append(f"{indent}  label={_quote(title)}; labeljust=l;"
                     ' style="rounded,dotted"; color="#90a4ae"; fontsize=10;')
        for name in [*dof[fusion], fusion]:
            if outer.get(name) == fusion:
                dof_frame(name, degree, indent + "  ")
            elif name in graph and frame(name) is None and shown(name) == name:
                lines.append(node_line(name, indent + "  "))
        rank_lines(None, indent + "  ", fusion)
        lines.append(f"{indent}}}")

    for fusion, degree in degrees:
        if fusion not in outer:
            dof_frame(fusion, degree, "  ")
    # The outermost fusions on one row below every DOF's levels (book fig. 8.15), so the
    # frames stand side by side.
    bottom = [f for f in dof if f not in outer and f in graph and frame(f) is None
              and shown(f) == f]
    if len(bottom) > 1:
        lines.append(f"  {{ rank=same; {'; '.join(map(_quote, bottom))}; }}")
    framed = {name for names in dof.values() for name in names} | set(dof)
    for name in inside.get(None, []):
        if name in framed and frame(name) is None and shown(name) == name:
            continue
        if name in groups and not collapse_groups:
            cluster(name, "  ")
        else:
            lines.append(node_line(name, "  "))
    lines += _interface(ir, data_edges, kinds)
    for key, count in counts.items():
        (a, a_port), (b, b_port), kind = key
        kinds.add(f"edge:{kind}")
        data = first[key]
        attributes = [EDGE_STYLES[kind],
                      f"tooltip={_quote(_where(data['pos']) + ': ' + data['text'])}"]
        channel = kind == "transfer" and isinstance(nodes.get(b), FusionBehaviour)
        if channel:
            attributes.append("headport=n, samehead=channels, arrowsize=0.7")
        # An edge between two DOFs must not pull their frames together or set their order:
        # dot then keeps each DOF's rows in one block and routes such edges between blocks.
        # Between two placed channels neither an inhibition nor an activity read as an input
        # moves the rows either: each channel keeps the level of its DOF.
        both_placed = a in placed and b in placed
        if (not channel and _across(a, b, placed)) or (kind == "inhibition" and both_placed) \
                or (kind == "transfer" and both_placed and not channel):
            attributes.append("constraint=false")
        label = ("delay 1" if data["delay"] else "") + (f" ×{count}" if count > 1 else "")
        if label:
            attributes.append(f"label={_quote(label.strip())}")
        lines.append(f"  {_at(a, a_port)} -> {_at(b, b_port)} [{', '.join(attributes)}];")
    edge_kinds = [k for k in EDGE_STYLES if f"edge:{k}" in kinds]
    node_kinds = [k for k in NODE_STYLES if k in kinds]
    marks = {mark for mark, drawn in (("delayed", any(first[k]["delay"] for k in counts)),
                                      ("layered", bool(placed)),
                                      ("merged", any(n > 1 for n in counts.values())),
                                      ("constant", "mark:constant" in kinds)) if drawn}
    lines += legend(edge_kinds, node_kinds, marks)
    lines.append("}")
    return "\n".join(lines) + "\n"


def _degrees(top: list[tuple[str, str, int, list[str]]]) -> dict[str, list[str]]:
    """The top-level behaviours of every DOF (its rows outside groups), fusions in order."""
    members: dict[str, list[str]] = {}
    for fusion, _, _, row in top:
        members.setdefault(fusion, []).extend(row)
    return members


def _across(tail: str, head: str, placed: dict[str, str]) -> bool:
    """Whether an edge runs between two DOFs' frames (a fusion is in its own DOF's frame)."""
    here, there = placed.get(tail, tail), placed.get(head, head)
    return here != there and here in placed.values() and there in placed.values()


Endpoint = tuple[str, str | None]  # a node and its port (None: the node itself)
EdgeKey = tuple[Endpoint, Endpoint, str]


def _edges(ir: NetworkIR, graph: Any, shown: Callable[[str], str],
           data_edges: bool) -> tuple[dict[EdgeKey, int], dict[EdgeKey, dict]]:
    """Every edge drawn, how many edges of the network it stands for, and the first's data."""
    counts: dict[EdgeKey, int] = {}
    first: dict[EdgeKey, dict] = {}

    def add(key: EdgeKey, data: dict) -> None:
        if key[0][0] != key[1][0]:
            counts[key] = counts.get(key, 0) + 1
            first.setdefault(key, data)

    for u, v, data in graph.edges(data=True):
        if data["kind"] != "data" or data_edges:
            add(((shown(u), None), (shown(v), None), data["kind"]), data)
    if data_edges:
        for reader, ref in data_refs(ir):
            start = endpoint(ref)
            if start is not None:
                add(((shown(start[0]), start[1]), (shown(reader), None), "data"),
                    {"delay": ref.delay, "pos": ref.pos, "text": ref.text})
    sources = output_sources(ir)
    for output in ir.outputs:
        pairs = ([(output.ref.node, "data")] if data_edges and output.ref.node else
                 [(node, "output") for node, name in sources if name == output.name])
        for node, kind in pairs:
            add(((shown(node), None), (OUTPUTS, f"{port(output.name)}:n"), kind),
                {"delay": 0, "pos": output.pos, "text": output.name})
    return counts, first


def _interface(ir: NetworkIR, data_edges: bool, kinds: set[str]) -> list[str]:
    """The input and output rows, and with data edges the modules between them and the rest."""
    lines: list[str] = []
    names = value_inputs(ir)
    top = [f'"input:{i.name}"' for i in ir.inputs if i.kind == "activity"]
    if names:
        kinds.add("interface")
        label = _quote(record("network inputs", names, title_first=True))
        lines.append(_node(INPUTS, label, _where(ir.inputs[0].pos), NODE_STYLES["interface"]))
        top.insert(0, _quote(INPUTS))
    if top:
        lines.append(f"  {{ rank=source; {'; '.join(top)}; }}")
    if ir.outputs:
        kinds.add("interface")
        label = _quote(record("network outputs", [o.name for o in ir.outputs],
                              title_first=False))
        lines.append(_node(OUTPUTS, label, _where(ir.outputs[0].pos), NODE_STYLES["interface"]))
        lines.append(f"  {{ rank=sink; {_quote(OUTPUTS)}; legend; }}")
    if data_edges:
        for module in ir.modules:
            kinds.add("module")
            lines.append(_node(module.name, _label(module.name, module.skill),
                               _where(module.pos), NODE_STYLES["module"]))
    return lines


def render(dot_text: str, output: Path) -> None:
    """Write DOT, or run `dot` to write SVG or PNG, chosen by the file's suffix."""
    suffix = output.suffix.lower().lstrip(".")
    if suffix in ("dot", "gv"):
        output.write_text(dot_text, encoding="utf-8")
        return
    if suffix not in ("svg", "png", "pdf"):
        raise ValueError(f"unsupported graph format `.{suffix}` (use .svg, .png, .pdf or .dot)")
    program = shutil.which("dot")
    if program is None:
        raise GraphvizMissing("the `dot` program of Graphviz is needed for "
                              f".{suffix} output (Debian package `graphviz`); .dot works "
                              "without it")
    # dot writes to a pipe and the file is written here, so a file that cannot be written is an
    # OSError like any other, not Graphviz's own wording.
    drawn = subprocess.run([program, f"-T{suffix}"], input=dot_text.encode(), check=True,
                           capture_output=True, timeout=60)
    output.write_bytes(drawn.stdout)
