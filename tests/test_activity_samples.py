"""The checks' sampling runs: running only what the unseen behaviours read changes nothing."""

from __future__ import annotations

from pathlib import Path

import pytest

from ib2c.designer.activity_samples import Observer
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.ir import GroupNode
from ib2c.designer.resolve import build
from ib2c.designer.schedule import node_reads, node_refs, read_closure
from tests.network_generator import write_network


@pytest.mark.parametrize(("seed", "groups"), [(1, False), (2, False), (3, True)])
def test_sampling_only_the_unseen_behaviours_closure_sees_what_whole_runs_see(
        tmp_path: Path, monkeypatch, seed: int, groups: bool) -> None:
    ir = build(write_network(tmp_path, 300, seed, groups=groups)).ir
    assert ir is not None
    restricted = Observer(ir)
    restricted.sample()
    assert restricted._interpreter is not None
    # The restriction took place: later runs left nodes out.
    assert len(restricted._interpreter.steps) < len(ir.order)
    monkeypatch.setattr(Interpreter, "run_only", lambda self, names: None)
    whole = Observer(ir)
    whole.sample()
    assert whole._interpreter is not None and len(whole._interpreter.steps) == len(ir.order)
    assert (restricted.active, restricted.activated) == (whole.active, whole.activated)


def test_the_read_closure_follows_delayed_references_and_group_members(tmp_path: Path) -> None:
    ir = build(write_network(tmp_path, 300, 3, groups=True)).ir
    assert ir is not None
    nodes = {node.name: node for node in ir.nodes}
    reads = node_reads(ir.nodes)
    delayed = next(node for node in ir.nodes if any(r.delay and r.node for r in node_refs(node)))
    source = next(r.node for r in node_refs(delayed) if r.delay and r.node)
    assert source in read_closure(reads, [delayed.name])
    group = next(node for node in ir.nodes if isinstance(node, GroupNode))
    assert group.characteristic in read_closure(reads, [group.name])
    closure = read_closure(reads, [group.name])
    for name in closure:  # closed: whatever a member reads is in it
        assert {r.node for r in node_refs(nodes[name]) if r.node} <= closure
