"""Growing neural gas net for topological maps from raw scenes (Algorithm 5.5, after [Fri96]).

Nodes Kᵢ ∈ [0, 1]ⁿ with visit counters zᵢ. For each scene vector S the best-matching unit
(bmu) i is the node of least Euclidean distance (5.53). If ‖Kᵢ, S‖ > D, S becomes a new
node with z = 0; else if zᵢ < Z, zᵢ += 1 and Kᵢ += ε (S − Kᵢ)/zᵢ; else (the region is
under-represented) zᵢ = Z/2 and S becomes a new node with z = Z/2. The book gives no values
for D, Z and ε.

The book's fast pre-selection keeps, per dimension and box q of width D, the nodes in boxes
q − 1 … q; a node in box q + 1 can still lie within D and is missed. Here a node is a
candidate when its box differs from S's by at most one in every dimension, which never misses
a node within D, so the bmu is exact with or without pre-selection.

ALICE's modifications: successive bmus are joined by edges with visit counters (the edge just
driven +1, the other edges of the previous bmu −1, deleted below a limit), and every node
stores the robot position at which it was last the bmu.

>>> net = GrowingNeuralGas(2, critical_distance=0.3, max_visits=4, shift_rate=0.5)
>>> [net.present(s) for s in ([0.1, 0.1], [0.15, 0.1], [0.9, 0.9], [0.12, 0.1])]
[0, 0, 1, 0]
>>> net.nodes.round(4).tolist(), net.visits.tolist()
([[0.1238, 0.1], [0.9, 0.9]], [2, 0])
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray


class GrowingNeuralGas:
    """Algorithm 5.5 with optional pre-selection and ALICE's edge counters.

    Attributes:
        nodes: (m, n) node vectors Kᵢ (a view of the first m rows of the storage).
        visits: (m,) visit counters zᵢ.
        positions: (m, 2) robot position stored with each node (NaN if none given) [m].
        edges: {(i, j): counter} of links between successive bmus, i < j.
    """

    def __init__(self, dimension: int, critical_distance: float, max_visits: int,
                 shift_rate: float, edge_limit: int = -3, preselect: bool = False,
                 capacity: int = 64) -> None:
        """Create an empty net.

        Args:
            dimension: n, components of a scene vector.
            critical_distance: D, the distance beyond which a scene becomes a new node [1].
            max_visits: Z, visits before a node splits; even, so that Z/2 is whole.
            shift_rate: ε, how far the bmu moves towards the scene [1].
            edge_limit: an edge whose counter falls below this is deleted.
            preselect: use the box pre-selection of candidate bmus.
            capacity: initial node storage (grows by doubling).
        """
        if dimension < 1 or not critical_distance > 0.0:
            raise ValueError("need a positive dimension and critical distance")
        if max_visits < 2 or max_visits % 2:
            raise ValueError(f"the visit limit Z must be even and at least 2, got {max_visits}")
        if not 0.0 < shift_rate <= 1.0:
            raise ValueError(f"shift rate must be in (0, 1], got {shift_rate}")
        self.dimension = dimension
        self.critical_distance = critical_distance
        self.max_visits = max_visits
        self.shift_rate = shift_rate
        self.edge_limit = edge_limit
        self.preselect = preselect
        self._nodes = np.zeros((capacity, dimension))
        self._visits = np.zeros(capacity, dtype=np.int64)
        self._positions = np.full((capacity, 2), np.nan)
        self.count = 0
        self.presented = 0
        self.edges: dict[tuple[int, int], int] = {}
        self._previous: int | None = None

    @property
    def nodes(self) -> NDArray[np.float64]:
        """(m, n) node vectors."""
        return self._nodes[:self.count]

    @property
    def visits(self) -> NDArray[np.int64]:
        """(m,) visit counters."""
        return self._visits[:self.count]

    @property
    def positions(self) -> NDArray[np.float64]:
        """(m, 2) stored robot positions [m]."""
        return self._positions[:self.count]

    def _insert(self, scene: NDArray[np.float64], visits: int) -> int:
        if self.count == len(self._nodes):
            self._nodes = np.concatenate([self._nodes, np.zeros_like(self._nodes)])
            self._visits = np.concatenate([self._visits, np.zeros_like(self._visits)])
            self._positions = np.concatenate([self._positions,
                                              np.full_like(self._positions, np.nan)])
        self._nodes[self.count] = scene
        self._visits[self.count] = visits
        self.count += 1
        return self.count - 1

    def best_match(self, scene: ArrayLike) -> tuple[int, float]:
        """The bmu and its distance; (−1, inf) when no node is a candidate.

        Args:
            scene: S, a scene vector.

        Returns:
            (node index, ‖Kᵢ, S‖).

        >>> net = GrowingNeuralGas(1, 0.25, 2, 1.0, preselect=True)
        >>> net.present([0.1]); net.best_match([0.3])[0], net.best_match([0.9])[0]
        0
        (0, -1)
        """
        s = np.asarray(scene, dtype=float)
        nodes = self.nodes
        candidates = np.arange(self.count)
        if self.preselect and self.count:
            boxes = np.floor(nodes / self.critical_distance)
            box = np.floor(s / self.critical_distance)
            candidates = np.flatnonzero(np.all(np.abs(boxes - box) <= 1.0, axis=1))
        if len(candidates) == 0:
            return -1, float("inf")
        distance = np.sqrt(np.sum((nodes[candidates] - s) ** 2, axis=1))
        best = int(np.argmin(distance))
        return int(candidates[best]), float(distance[best])

    def present(self, scene: ArrayLike, position: Sequence[float] | None = None) -> int:
        """Feed one scene vector; return the node that now represents it.

        Args:
            scene: S ∈ [0, 1]ⁿ.
            position: the robot's (x, y) when the scene was taken [m], stored with the node.

        Returns:
            the index of the bmu or of the node inserted.
        """
        s = np.asarray(scene, dtype=float)
        if s.shape != (self.dimension,):
            raise ValueError(f"scene must have {self.dimension} components, got {s.shape}")
        self.presented += 1
        bmu, distance = self.best_match(s)
        if bmu < 0 or distance > self.critical_distance:
            node = self._insert(s, 0)
        elif self._visits[bmu] < self.max_visits:
            self._visits[bmu] += 1
            self._nodes[bmu] += self.shift_rate * (s - self._nodes[bmu]) / self._visits[bmu]
            node = bmu
        else:
            self._visits[bmu] = self.max_visits // 2
            node = self._insert(s, self.max_visits // 2)
        if position is not None:
            self._positions[node] = position
        self._link(node)
        return node

    def _link(self, node: int) -> None:
        previous, self._previous = self._previous, node
        if previous is None or previous == node:
            return
        driven = (min(previous, node), max(previous, node))
        for edge in [e for e in self.edges if previous in e and e != driven]:
            self.edges[edge] -= 1
            if self.edges[edge] < self.edge_limit:
                del self.edges[edge]
        self.edges[driven] = self.edges.get(driven, 0) + 1


def alice_scene(photo: ArrayLike, touch: ArrayLike, max_intensity: float) -> NDArray[np.float64]:
    """ALICE's 48-component scene: Ĩᵢ = Iᵢ/I_max and T̃ᵢ = (2Tᵢ + Tᵢ₋₁ + Tᵢ₊₁)/4 (cyclic).

    Args:
        photo: the 24 photo-sensor intensities.
        touch: the 24 whisker readings in [0, 1].
        max_intensity: I_max.

    Returns:
        the scene vector (photo values first).

    >>> t = np.zeros(24); t[0] = 1.0
    >>> s = alice_scene(np.full(24, 5.0), t, 10.0)
    >>> s[:2].tolist(), s[24:26].tolist(), float(s[-1])
    ([0.5, 0.5], [0.5, 0.25], 0.25)
    """
    intensity = np.asarray(photo, dtype=float) / max_intensity
    whiskers = np.asarray(touch, dtype=float)
    smoothed = (2.0 * whiskers + np.roll(whiskers, 1) + np.roll(whiskers, -1)) / 4.0
    return np.concatenate([intensity, smoothed])
