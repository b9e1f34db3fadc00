"""Quadtree of a 2ⁿ × 2ⁿ tile map, and its 3-D form, the octree (Algorithm 5.4, §5.2.1).

A uniform block (all tiles of one value: free or obstacle) is a leaf; any other block is a
gray internal node split into equal quarters (eighths in 3-D), recursively; a single tile is
always a leaf. Children are ordered by the array axes: in 2-D with row 0 at the top that is
NW, NE, SW, SE.

>>> grid = np.zeros((4, 4), dtype=int); grid[3, 3] = 1
>>> tree = Quadtree(grid)
>>> tree.node_count, len(tree.leaves)
(9, 7)
>>> tree.value_at((3, 3)), tree.value_at((0, 1))
(1, 0)
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True)
class Leaf:
    """A uniform block of the map.

    Attributes:
        corner: index of the block's first tile along every axis (row, column[, layer]).
        size: edge length of the block in tiles.
        value: the common value of its tiles.
    """

    corner: tuple[int, ...]
    size: int
    value: int


class Quadtree:
    """Region tree of a square (cubic) map whose edge is a power of two.

    Attributes:
        leaves: the uniform blocks in depth-first child order.
        node_count: internal (gray) nodes plus leaves.
        internal_count: the gray nodes.
    """

    def __init__(self, grid: ArrayLike) -> None:
        """Build the tree.

        Args:
            grid: 2ⁿ × 2ⁿ (or 2ⁿ × 2ⁿ × 2ⁿ) integer map, e.g. 0 free and 1 obstacle.

        Raises:
            ValueError: if the map is not square/cubic with a power-of-two edge.
        """
        cells = np.asarray(grid)
        edge = cells.shape[0] if cells.ndim else 0
        if (cells.ndim not in (2, 3) or any(n != edge for n in cells.shape)
                or edge < 1 or edge & (edge - 1)):
            raise ValueError(f"a quadtree needs a 2ⁿ×2ⁿ (or 2ⁿ×2ⁿ×2ⁿ) map, got {cells.shape}")
        self.edge = edge
        self.dimension = cells.ndim
        self.leaves: list[Leaf] = []
        self.internal_count = 0
        self._root = self._build(cells.astype(np.int64), (0,) * cells.ndim)

    def _build(self, block: np.ndarray, corner: tuple[int, ...]) -> object:
        size = block.shape[0]
        first = int(block.flat[0])
        if size == 1 or bool(np.all(block == first)):
            leaf = Leaf(corner, size, first)
            self.leaves.append(leaf)
            return leaf
        self.internal_count += 1
        half = size // 2
        children = []
        for offsets in itertools.product((0, half), repeat=self.dimension):
            part = block[tuple(slice(o, o + half) for o in offsets)]
            children.append(self._build(part, tuple(c + o for c, o in zip(corner, offsets,
                                                                           strict=True))))
        return children

    @property
    def node_count(self) -> int:
        """Number of nodes, gray and leaf."""
        return self.internal_count + len(self.leaves)

    def value_at(self, index: tuple[int, ...]) -> int:
        """The value of one tile, found by descending the tree.

        Args:
            index: (row, column[, layer]) of the tile.

        Returns:
            the tile's value.

        >>> Quadtree(np.eye(2, dtype=int)).value_at((1, 0))
        0
        """
        node, size, corner = self._root, self.edge, (0,) * self.dimension
        if any(not 0 <= i < self.edge for i in index):
            raise IndexError(f"tile {index} outside a map of edge {self.edge}")
        while not isinstance(node, Leaf):
            size //= 2
            offsets = tuple(size if i >= c + size else 0 for i, c in zip(index, corner,
                                                                         strict=True))
            child = sum(int(o > 0) << (self.dimension - 1 - axis)
                        for axis, o in enumerate(offsets))
            corner = tuple(c + o for c, o in zip(corner, offsets, strict=True))
            node = node[child]  # type: ignore[index]
        return node.value

    def to_grid(self) -> np.ndarray:
        """Reassemble the full map from the leaves.

        >>> g = np.array([[0, 1], [1, 1]]); bool((Quadtree(g).to_grid() == g).all())
        True
        """
        grid = np.zeros((self.edge,) * self.dimension, dtype=np.int64)
        for leaf in self.leaves:
            grid[tuple(slice(c, c + leaf.size) for c in leaf.corner)] = leaf.value
        return grid
