"""Driving through a door by replaying taught actions (book §7.2.8, Fig. 7.55).

The vehicle is guided through a door from various start positions while a growing neural gas
(`mapping.neural_gas`, Algorithm 5.5) learns its situations — sensor readings and pose,
scaled into [0, 1] — and every node keeps the mean action (v, ω) taught there; edges join
situations that follow each other. On replay the most similar nodes give the action. The book
names no interpolation; chosen here: inverse-distance weighting over the k = 2 nearest nodes,
which reproduces the taught action exactly at a node.

>>> door = DoorPassage(2, critical_distance=0.2)
>>> door.teach([0.1, 0.1], (0.5, 0.0)), door.teach([0.9, 0.1], (0.3, 1.0))
(0, 1)
>>> door.action([0.1, 0.1]), door.action([0.5, 0.1])
((0.5, 0.0), (0.4, 0.5))
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ib2c.library.mapping.neural_gas import GrowingNeuralGas


class DoorPassage:
    """Taught (v, ω) per situation node, replayed by inverse-distance weighting.

    Args:
        dimension: components of a situation vector.
        critical_distance: D of the neural gas [1].
        max_visits: Z of the neural gas (even).
        shift_rate: ε of the neural gas [1].
        neighbours: k, nodes that share the replayed action.
    """

    def __init__(self, dimension: int, critical_distance: float, max_visits: int = 8,
                 shift_rate: float = 0.5, neighbours: int = 2) -> None:
        self.net = GrowingNeuralGas(dimension, critical_distance, max_visits, shift_rate)
        self.neighbours = int(neighbours)
        self._sums: list[list[float]] = []  # per node: Σv, Σω, count

    def reset(self) -> None:
        """Replay keeps no state between cycles."""

    def teach(self, situation: ArrayLike, action: tuple[float, float]) -> int:
        """Present one guided situation and the action taken in it.

        Args:
            situation: the situation vector in [0, 1].
            action: (v [m/s], ω [rad/s]).

        Returns:
            the node that now represents the situation.
        """
        node = self.net.present(situation)
        while len(self._sums) <= node:
            self._sums.append([0.0, 0.0, 0.0])
        total = self._sums[node]
        total[0] += action[0]
        total[1] += action[1]
        total[2] += 1.0
        return node

    def node_action(self, node: int) -> tuple[float, float]:
        """The mean action taught at a node.

        Args:
            node: the node index.

        Returns:
            (v [m/s], ω [rad/s]).
        """
        speed, rate, count = self._sums[node]
        return speed / count, rate / count

    def action(self, situation: ArrayLike) -> tuple[float, float]:
        """The replayed action for a situation.

        Args:
            situation: the situation vector in [0, 1].

        Returns:
            (v [m/s], ω [rad/s]); (0, 0) before any teaching.
        """
        nodes = self.net.nodes
        if len(nodes) == 0:
            return 0.0, 0.0
        distances = np.sqrt(np.sum((nodes - np.asarray(situation, dtype=float)) ** 2, axis=1))
        nearest = np.argsort(distances, kind="stable")[: self.neighbours]
        if distances[nearest[0]] == 0.0:
            return self.node_action(int(nearest[0]))
        weights = [1.0 / float(distances[i]) for i in nearest]
        actions = [self.node_action(int(i)) for i in nearest]
        total = math.fsum(weights)
        return (math.fsum(w * a[0] for w, a in zip(weights, actions, strict=True)) / total,
                math.fsum(w * a[1] for w, a in zip(weights, actions, strict=True)) / total)
