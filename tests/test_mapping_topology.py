"""Topological, neural-gas and hybrid maps (book §5.4–5.5)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ib2c.library.mapping.hybrid import (
    HierarchicalMap,
    abstract_grid,
    line_feature,
    voronoi_cells,
)
from ib2c.library.mapping.neural_gas import GrowingNeuralGas, alice_scene
from ib2c.library.mapping.topological import (
    TopologicalMap,
    decomposition_tree,
    visibility_graph,
)


# --- topological maps (A16) -------------------------------------------------------------------
def test_routes_stops_and_detours():
    m = TopologicalMap()
    for name, xy in (("A", (0, 0)), ("B", (3, 0)), ("C", (3, 4)), ("D", (0, 4))):
        m.add_place(name, xy)
    for a, b in (("A", "B"), ("B", "C"), ("C", "D"), ("D", "A"), ("A", "C")):
        m.connect(a, b)
    assert m.graph.edges["A", "C"]["length"] == 5.0
    assert m.route("A", "C") == ["A", "C"] and m.stops("B", "D") == 2
    m.connect("A", "D", 4.5)  # the detour via B (3 + 4) is now shorter than via D (4.5 + 3)
    assert m.route("A", "C", closed=[("A", "C")]) == ["A", "B", "C"]
    assert m.route("A", "E") == [] and m.stops("A", "E") == -1


def test_visibility_graph_of_two_boxes():
    # Two unit boxes side by side with a gap: corners see each other across the gap, but not
    # through a box; no diagonal of a box is an edge.
    left = [(0, 0), (1, 0), (1, 1), (0, 1)]
    right = [(2, 0), (3, 0), (3, 1), (2, 1)]
    g = visibility_graph([left, right])
    assert g.has_edge((0, 1), (1, 0)) and g.has_edge((0, 2), (1, 3))
    assert not g.has_edge((0, 0), (0, 2))           # diagonal through the box
    assert g.has_edge((0, 0), (1, 0))               # (0,0)→(2,0) grazes along an edge: free
    assert not g.has_edge((0, 0), (1, 3))           # (0,0)→(2,1) cuts through the left box
    assert not g.has_edge((0, 3), (1, 1))           # (0,1)→(3,0) crosses x = 1 at y = 2/3
    assert g.edges[(0, 1), (1, 0)]["length"] == pytest.approx(1.0)


def test_three_rooms_on_one_corridor_give_a_star():
    # Each room is a cycle of regions through the corridor region c (its doors).
    edges = []
    for room in ("a", "b", "e"):
        edges += [(f"{room}1", f"{room}2"), (f"{room}2", "c"), ("c", f"{room}1")]
    tree = decomposition_tree(edges)
    rooms = [n for n in tree.nodes if n[0] == "room"]
    assert len(rooms) == 3 and tree.number_of_nodes() == 4
    assert tree.degree[("passage", "c")] == 3
    assert all(tree.degree[r] == 1 for r in rooms)


def test_decomposition_tree_of_a_chain_and_an_isolated_region():
    tree = decomposition_tree([("r1", "c1"), ("c1", "c2"), ("c2", "r2")])
    passages = sorted(n[1] for n in tree.nodes if n[0] == "passage")
    assert passages == ["c1", "c2"] and tree.number_of_edges() == 4
    import networkx as nx
    assert nx.is_tree(tree)
    g = nx.Graph([(1, 2)])
    g.add_node(3)
    assert ("room", frozenset([3])) in decomposition_tree(g)


# --- growing neural gas (A17) -----------------------------------------------------------------
def test_neural_gas_steps_by_hand():
    net = GrowingNeuralGas(1, critical_distance=0.2, max_visits=2, shift_rate=1.0)
    assert net.present([0.5]) == 0                   # step 1: first node, z = 0
    assert net.present([0.6]) == 0                   # z = 1: K = 0.5 + (0.1)/1 = 0.6
    assert net.nodes[0, 0] == pytest.approx(0.6)
    assert net.present([0.7]) == 0                   # z = 2: K = 0.6 + 0.1/2 = 0.65
    assert net.nodes[0, 0] == pytest.approx(0.65)
    assert net.present([0.6]) == 1                   # z = Z: split, both z = Z/2 = 1
    assert net.visits.tolist() == [1, 1] and net.nodes[1, 0] == pytest.approx(0.6)
    assert net.present([0.95]) == 2                  # farther than D from both
    assert net.visits.tolist() == [1, 1, 0]


def test_neural_gas_visit_sum_relation():
    # Σz = G − (first node + far insertions + splits): the book's G = Σz does not hold as is.
    rng = np.random.default_rng(21)
    net = GrowingNeuralGas(3, 0.25, 6, 0.3, capacity=2)
    inserted = 0
    for _ in range(500):
        before = net.count
        net.present(rng.uniform(size=3))
        inserted += net.count - before
    assert int(net.visits.sum()) == 500 - inserted
    assert net.count == inserted and net.count > 2  # storage grew


def test_erratum_preselection_exact_with_boxes_q_minus_1_to_q_plus_1():
    D = 0.25
    nodes = [[0.49], [0.8]]
    scene = [0.3]  # box 1; node 0.49 in box 1, distance 0.19 ≤ D
    printed_boxes = {0, 1}  # book: lists of box q hold boxes q−1 … q
    node_box = math.floor(0.49 / D)
    assert node_box in printed_boxes
    scene = [0.24]  # box 0; node 0.49 lies in box 1 = q + 1, distance 0.25 ≤ D
    q = math.floor(scene[0] / D)
    assert math.floor(0.49 / D) == q + 1 and abs(0.49 - scene[0]) <= D
    assert math.floor(0.49 / D) not in {q - 1, q}  # the printed lists miss it
    net = GrowingNeuralGas(1, D, 4, 0.5, preselect=True)
    for node in nodes:
        net.present(node)
    assert net.best_match(scene) == (0, pytest.approx(0.25))


def test_preselection_gives_the_same_net_as_full_search():
    rng = np.random.default_rng(4)
    scenes = rng.uniform(size=(400, 4))
    nets = [GrowingNeuralGas(4, 0.3, 4, 0.5, preselect=flag) for flag in (False, True)]
    for s in scenes:
        assert nets[0].present(s) == nets[1].present(s)
    assert np.array_equal(nets[0].nodes, nets[1].nodes)


def test_alice_edges_and_positions():
    net = GrowingNeuralGas(1, 0.1, 100, 0.1, edge_limit=-1)
    for value, position in ((0.1, (0, 0)), (0.5, (1, 0)), (0.1, (0, 0)), (0.9, (2, 0))):
        net.present([value], position)
    # 0→1 driven twice (+2), back 1→0 counts as the same edge; 0→2 driven once;
    # leaving node 0 towards 2 decrements the other edge of 0 (0–1) once
    assert net.edges == {(0, 1): 1, (0, 2): 1}
    assert net.positions[2].tolist() == [2.0, 0.0]
    for _ in range(3):  # 0 ↔ 2 back and forth: 0–1 loses one per departure from 0
        net.present([0.1])
        net.present([0.9])
    assert (0, 1) not in net.edges


def test_alice_scene_vector():
    photo = np.arange(24.0)
    touch = np.zeros(24)
    touch[23] = 1.0
    s = alice_scene(photo, touch, 23.0)
    assert s.shape == (48,) and s[23] == 1.0
    assert s[24 + 23] == 0.5 and s[24 + 22] == 0.25 and s[24 + 0] == 0.25  # cyclic


def test_bad_neural_gas_parameters():
    with pytest.raises(ValueError):
        GrowingNeuralGas(2, 0.1, 3, 0.5)
    with pytest.raises(ValueError):
        GrowingNeuralGas(2, 0.1, 4, 0.5).present([0.1])


# --- hybrid maps (A18) ------------------------------------------------------------------------
def two_rooms(wall_thickness: int = 1) -> np.ndarray:
    grid = np.zeros((11, 21 + wall_thickness - 1), dtype=bool)
    grid[[0, -1], :] = True
    grid[:, [0, -1]] = True
    grid[:, 10:10 + wall_thickness] = True
    grid[5, 10:10 + wall_thickness] = False  # the door
    return grid


def test_two_rooms_and_a_door():
    a = abstract_grid(two_rooms())
    assert len(a.critical_points) == 1
    row, column = a.critical_points[0]
    assert abs(row - 5) <= 1 and abs(column - 10) <= 1
    assert a.graph.number_of_nodes() == 2 and a.graph.number_of_edges() == 1
    left, right = a.regions[5, 3], a.regions[5, 15]
    assert left != right and left > 0 and right > 0


def test_thick_wall_door_is_one_critical_point():
    a = abstract_grid(two_rooms(wall_thickness=3))
    assert len(a.critical_points) == 1 and a.graph.number_of_edges() == 1
    assert a.critical_points[0][0] == 5 and 10 <= a.critical_points[0][1] <= 12


def test_one_room_has_no_critical_point():
    grid = np.zeros((9, 9), dtype=bool)
    grid[[0, -1], :] = grid[:, [0, -1]] = True
    a = abstract_grid(grid)
    assert a.critical_points == [] and a.graph.number_of_nodes() == 1
    voronoi, distance, _ = voronoi_cells(grid)
    assert voronoi[4, 4] and distance[4, 4] == 4.0   # the centre is on the diagram
    with pytest.raises(ValueError):
        voronoi_cells(np.zeros((3, 3), dtype=bool))


def test_hierarchical_map_features():
    m = HierarchicalMap()
    m.add_place("office", [((1, -1), (1, 1)), ((-1, 2), (1, 2))])
    m.add_place("hall", [])
    m.link("office", "hall", [(0.5, 3.0), (1.5, 3.0)])
    features = m.features("office")
    assert features == pytest.approx(np.array([[0.0, 2.0], [math.pi / 2, 2.0]]))
    assert m.features("hall").shape == (0, 2)
    assert m.graph.edges["office", "hall"]["corners"].shape == (2, 2)
    assert line_feature((0, -2), (-3, -2)) == pytest.approx((-math.pi / 2, 3.0))
