"""Quadtree and octree (book Algorithm 5.4, §5.2.1)."""

from __future__ import annotations

import numpy as np
import pytest

from ib2c.library.mapping.quadtree import Quadtree

CATALOGUE = np.array([[int(c) for c in row] for row in (
    "00000000", "00000000", "00110000", "00110000",
    "00001000", "00000000", "00000000", "00000001")])


def test_catalogue_tree():
    tree = Quadtree(CATALOGUE)
    assert tree.node_count == 21 and tree.internal_count == 5 and len(tree.leaves) == 16
    assert sum(leaf.value for leaf in tree.leaves) == 3
    assert sorted((leaf.size for leaf in tree.leaves), reverse=True) == [4, 4] + [2] * 6 + [1] * 8
    assert [(*leaf.corner, leaf.size, leaf.value) for leaf in tree.leaves] == [
        (0, 0, 2, 0), (0, 2, 2, 0), (2, 0, 2, 0), (2, 2, 2, 1), (0, 4, 4, 0), (4, 0, 4, 0),
        (4, 4, 1, 1), (4, 5, 1, 0), (5, 4, 1, 0), (5, 5, 1, 0), (4, 6, 2, 0), (6, 4, 2, 0),
        (6, 6, 1, 0), (6, 7, 1, 0), (7, 6, 1, 0), (7, 7, 1, 1)]


def test_uniform_and_single_tile_maps_are_one_leaf():
    assert Quadtree(np.ones((16, 16), dtype=int)).node_count == 1
    assert Quadtree(np.array([[1]])).node_count == 1


def test_reassembly_and_lookup_round_trip():
    rng = np.random.default_rng(4)
    grid = (rng.uniform(size=(32, 32)) < 0.05).astype(int)
    grid[:16, :16] = 0
    tree = Quadtree(grid)
    assert (tree.to_grid() == grid).all()
    for row, col in rng.integers(0, 32, size=(50, 2)):
        assert tree.value_at((int(row), int(col))) == grid[row, col]
    assert sum(leaf.size ** 2 for leaf in tree.leaves) == 32 * 32
    # every node is a leaf or has four children: leaves = 3·internal + 1
    assert len(tree.leaves) == 3 * tree.internal_count + 1


def test_octree_of_a_voxel_map():
    voxels = np.zeros((4, 4, 4), dtype=int)
    voxels[0, 0, 0] = 1
    tree = Quadtree(voxels)
    # root splits into 8, the first octant into 8 unit voxels: 2 internal, 15 leaves
    assert tree.internal_count == 2 and len(tree.leaves) == 15
    assert tree.value_at((0, 0, 0)) == 1 and tree.value_at((3, 3, 3)) == 0
    assert len(tree.leaves) == 7 * tree.internal_count + 1


def test_bad_maps_are_rejected():
    for bad in (np.zeros((3, 3)), np.zeros((4, 8)), np.zeros(4), np.zeros((0, 0))):
        with pytest.raises(ValueError):
            Quadtree(bad)
    with pytest.raises(IndexError):
        Quadtree(CATALOGUE).value_at((8, 0))
