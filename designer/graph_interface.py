"""The network's interface in the drawing: its inputs on top, its outputs at the bottom.

Book fig. 8.17 shows activity flowing "from the top interface to the bottom interface": here
the value inputs are one row of ports at the top (`INPUTS`), the outputs one at the bottom
(`OUTPUTS`), and with data edges the sensing modules sit under the inputs and the actuation
modules over the outputs. Without data edges every output is linked to the behaviours whose
values reach it, through the actuation modules in between.

>>> from ib2c.designer.check import check_network
>>> ir = check_network("tests/fixtures/turn_and_stop.yaml").ir
>>> output_sources(ir)
[('fuse_v', 'v'), ('fuse_rot', 'rot')]
"""

from __future__ import annotations

from collections.abc import Iterator

from ib2c.designer.activity_flow import input_refs
from ib2c.designer.ir import NetworkIR, Ref, SignalKind

INPUTS = "interface:inputs"
OUTPUTS = "interface:outputs"
# Kinds of value a data edge carries (activity and stimulation are edges of their own).
_DATA = (SignalKind.SENSOR, SignalKind.CONTROL, SignalKind.TARGET_RATING, SignalKind.ACTUATION)


def port(name: str) -> str:
    """A record field's port: the name with every character a record reserves replaced."""
    return "".join(c if c.isalnum() or c == "_" else "_" for c in name)


def endpoint(ref: Ref) -> tuple[str, str | None] | None:
    """The node an edge reading `ref` starts at, and its port (an input's field), or None."""
    if ref.node is not None:
        return ref.node, None
    if ref.kind is SignalKind.SENSOR:
        return INPUTS, f"{port(ref.port)}:s"
    return None


def record(title: str, ports: list[str], *, title_first: bool) -> str:
    """The label of an interface row: a title over (or under) one field per port."""
    fields = "|".join(f"<{port(p)}> {p}" for p in ports)
    return "{" + (f"{title}|{{{fields}}}" if title_first else f"{{{fields}}}|{title}") + "}"


def value_inputs(ir: NetworkIR) -> list[str]:
    """The value inputs (not activity inputs: they are nodes of the activity graph)."""
    return [i.name for i in ir.inputs if i.kind != "activity"]


def data_refs(ir: NetworkIR) -> Iterator[tuple[str, Ref]]:
    """(reader, ref) for every value read from an input or a module, and every module's input.

    Values passed between behaviours are edges of the activity graph already.
    """
    modules = {m.name for m in ir.modules}
    for node in ir.nodes:
        for ref in input_refs(node):
            if ref.kind in _DATA and (ref.node is None or ref.node in modules
                                      or node.name in modules):
                yield node.name, ref


def output_sources(ir: NetworkIR) -> list[tuple[str, str]]:
    """(behaviour, output) for every behaviour whose value reaches a network output.

    An actuation module in between is looked through to the behaviours it reads.
    """
    modules = {m.name: m for m in ir.modules}
    pairs: list[tuple[str, str]] = []

    def trace(ref: Ref, output: str, seen: frozenset[str]) -> None:
        if ref.node is None or ref.node in seen:
            return
        if ref.node in modules:
            for inner in input_refs(modules[ref.node]):
                trace(inner, output, seen | {ref.node})
        elif (ref.node, output) not in pairs:
            pairs.append((ref.node, output))

    for output in ir.outputs:
        trace(output.ref, output.name, frozenset())
    return pairs
