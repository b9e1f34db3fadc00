"""The activity graph drawn like book fig. 8.15, as Graphviz DOT (and SVG/PNG through `dot`).

Behaviours are boxes, fusion behaviours double-bordered hexagons, activity inputs ovals;
constantly stimulated behaviours carry a filled triangle (as in the book's figures). Groups
are clusters (or one node each with `collapse_groups`). Edges: stimulation solid green with
a normal arrow, inhibition dashed red with a flat bar, activity transfer bold blue, and, when
asked for, data edges dotted grey. Delayed edges say so. A legend explains the styles.

>>> from ib2c.designer.check import check_network
>>> text = to_dot(check_network("tests/fixtures/turn_and_stop.yaml").ir)
>>> '"stop" -> "cruise"' in text and "arrowhead=tee" in text
True
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from ib2c.designer.activity_flow import activity_graph
from ib2c.designer.ir import NetworkIR

EDGE_STYLES = {
    "stimulation": 'color="#2e7d32", penwidth=1.6, arrowhead=normal',
    "inhibition": 'color="#c62828", style=dashed, penwidth=1.6, arrowhead=tee',
    "transfer": 'color="#1565c0", penwidth=2.4, arrowhead=vee',
    "data": 'color="#9e9e9e", style=dotted, arrowhead=open',
}
NODE_STYLES = {
    "behaviour": 'shape=box, style="rounded,filled", fillcolor="#fff8e1"',
    "skill": 'shape=box, style="rounded,filled", fillcolor="#e8f5e9"',
    "fusion": 'shape=hexagon, peripheries=2, style=filled, fillcolor="#e3f2fd"',
    "group": 'shape=box3d, style=filled, fillcolor="#f3e5f5"',
    "input": 'shape=oval, style=filled, fillcolor="#eceff1"',
}


class GraphvizMissing(RuntimeError):
    """The `dot` program is not installed (Debian package `graphviz`)."""


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def to_dot(ir: NetworkIR, *, collapse_groups: bool = False, data_edges: bool = False) -> str:
    """The DOT text of the network's activity graph."""
    graph = activity_graph(ir)
    groups = {b.name for b in ir.behaviours if graph.nodes[b.name]["kind"] == "group"}

    def shown(name: str) -> str:
        """The node a behaviour is drawn as (its outermost group when collapsed)."""
        if not collapse_groups:
            return name
        group = graph.nodes[name]["group"]
        while group is not None and graph.nodes[group]["group"] is not None:
            group = graph.nodes[group]["group"]
        return group or name

    lines = [f"digraph {_quote(ir.name)} {{",
             '  graph [rankdir=TB, fontname="Helvetica", fontsize=12, nodesep=0.5, ranksep=0.6,'
             f' label={_quote(f"activity graph of {ir.name}")}, labelloc=t];',
             '  node [fontname="Helvetica", fontsize=11];',
             '  edge [fontname="Helvetica", fontsize=9];']

    def node_line(name: str, indent: str) -> str:
        data = graph.nodes[name]
        label = name.split(".")[-1] if data["group"] and not collapse_groups else name
        if data["kind"] == "input":
            label = name.split(":", 1)[1]
        constant = data.get("constant")
        if constant is not None and constant > 0:
            label = f"▲ {label}"  # the book's filled triangle: constantly stimulated
        return f"{indent}{_quote(name)} [label={_quote(label)}, {NODE_STYLES[data['kind']]}];"

    members: dict[str | None, list[str]] = {}
    for name in graph.nodes:
        members.setdefault(graph.nodes[name]["group"], []).append(name)

    def cluster(group: str, indent: str) -> None:
        lines.append(f"{indent}subgraph {_quote('cluster_' + group)} {{")
        lines.append(f'{indent}  label={_quote(group)}; style="rounded,dashed"; color="#7b1fa2";')
        lines.append(node_line(group, indent + "  "))
        for member in members.get(group, []):
            if member in groups:
                cluster(member, indent + "  ")
            else:
                lines.append(node_line(member, indent + "  "))
        lines.append(f"{indent}}}")

    for name in members.get(None, []):
        if name in groups and not collapse_groups:
            cluster(name, "  ")
        else:
            lines.append(node_line(name, "  "))
    drawn: set[tuple] = set()
    for u, v, data in graph.edges(data=True):
        kind = data["kind"]
        if kind == "data" and not data_edges:
            continue
        a, b = shown(u), shown(v)
        if a == b or (a, b, kind) in drawn:
            continue
        drawn.add((a, b, kind))
        label = ', label="delay 1"' if data["delay"] else ""
        lines.append(f"  {_quote(a)} -> {_quote(b)} [{EDGE_STYLES[kind]}{label}];")
    lines += _legend(data_edges)
    lines.append("}")
    return "\n".join(lines) + "\n"


def _legend(data_edges: bool) -> list[str]:
    kinds = ["stimulation", "inhibition", "transfer"] + (["data"] if data_edges else [])
    names = {"stimulation": "stimulation", "inhibition": "inhibition",
             "transfer": "activity transfer", "data": "data (no activity)"}
    lines = ["  subgraph cluster_legend {",
             '    label="legend"; style=rounded; color="#bdbdbd"; fontsize=10;',
             '    node [shape=plaintext, fontsize=9, width=0.1, height=0.1];']
    for k, kind in enumerate(kinds):
        lines.append(f'    legend_{k}_from [label={_quote(names[kind])}];')
        lines.append(f'    legend_{k}_to [label=""];')
        lines.append(f"    {{ rank=same; legend_{k}_from; legend_{k}_to; }}")
        lines.append(f"    legend_{k}_from -> legend_{k}_to [{EDGE_STYLES[kind]}, minlen=2];")
        if k:
            lines.append(f"    legend_{k - 1}_from -> legend_{k}_from [style=invis];")
    lines.append('    legend_shapes [label="▲ constantly stimulated\\l'
                 'hexagon: fusion behaviour\\lbox3d and dashed frame: group\\l"];')
    lines.append(f"    legend_{len(kinds) - 1}_from -> legend_shapes [style=invis];")
    lines.append("  }")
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
