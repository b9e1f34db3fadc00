"""The schedule without networkx: the same generations as networkx's, loops found as before."""

from __future__ import annotations

import random
import subprocess
import sys

import networkx as nx
import pytest

from ib2c.designer.schedule import Graph, _layers, algebraic_loops, generations


class _Node:
    """What the schedule reads of a node: its name."""

    def __init__(self, name: str) -> None:
        self.name = name


def _random_graph(seed: int, acyclic: bool) -> tuple[list[_Node], Graph]:
    rng = random.Random(seed)
    nodes = [_Node(f"n{k}") for k in range(rng.randint(1, 25))]
    graph: Graph = {}
    for _ in range(rng.randint(0, 3 * len(nodes))):
        a, b = rng.randrange(len(nodes)), rng.randrange(len(nodes))
        if acyclic and a >= b:
            continue
        graph[(nodes[a].name, nodes[b].name)] = []
    return nodes, graph


def _networkx(nodes, graph) -> nx.DiGraph:
    found = nx.DiGraph()
    found.add_nodes_from(n.name for n in nodes)
    found.add_edges_from(graph)
    return found


@pytest.mark.parametrize("seed", range(40))
def test_the_generations_are_networkx_topological_generations(seed):
    nodes, graph = _random_graph(seed, acyclic=True)
    order = {n.name: k for k, n in enumerate(nodes)}
    expected = tuple(tuple(sorted(g, key=order.__getitem__))
                     for g in nx.topological_generations(_networkx(nodes, graph)))
    assert generations(nodes, graph) == expected


@pytest.mark.parametrize("seed", range(40))
def test_every_node_is_scheduled_exactly_when_there_is_no_cycle(seed):
    nodes, graph = _random_graph(seed, acyclic=False)
    scheduled = sum(map(len, _layers(nodes, graph)))
    assert (scheduled == len(nodes)) == nx.is_directed_acyclic_graph(_networkx(nodes, graph))


def test_a_loop_free_graph_has_no_loops_to_report():
    nodes, graph = _random_graph(3, acyclic=True)
    assert algebraic_loops(nodes, graph) == []


def test_building_a_network_without_loops_imports_no_networkx():
    probe = ("import sys\nfrom ib2c.designer.resolve import build\n"
             "assert build('examples/05_flagship_explorer/network.yaml').ir is not None\n"
             "print('networkx' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "False"
