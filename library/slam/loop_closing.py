"""Loop closing on a dense topological map of scans (book §6.2.3, Fig. 6.13).

The registered scans are not merged into one global map, which would lose what is needed to
carry an error back; they stay nodes of a graph, each successive pair joined by an edge that
holds their relative pose from scan matching (§6.2.2). When the robot comes back:

1. a circle is drawn round the newest node (the book suggests the square of the pose
   displacement as the radius; here it is a parameter, e.g. a multiple of the position
   standard deviation);
2. every older node inside it, except the last few predecessors that it was just matched
   with, is a loop candidate;
3. each candidate's scan is matched with the new one by ICP; the best match, if its MSE is
   below a threshold, closes the loop.

The book does not say how the loop error is then spread over the chain. Here it is spread
linearly: the k-th node after the candidate, of n in the loop, moves by k/n of the error in
(x, y, ψ). Pose-graph optimisation would weigh the edges by their uncertainty instead.

>>> graph = ScanGraph()
>>> for x, y in ((0, 0), (1, 0), (1, 1), (0, 1), (0.1, 0.1)):
...     _ = graph.add_node(np.zeros((0, 2)), pose=(x, y, 0.0))
>>> [(index, round(distance, 4)) for index, distance in graph.loop_candidates(0.5, 2)]
[(0, 0.1414)]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ib2c.library.mathfn import wrap_angle
from ib2c.library.slam.icp import icp, rotation_angle
from ib2c.library.slam.poses import Pose, compose, relative_pose


@dataclass
class ScanNode:
    """One node of the map: a scan in its own frame and its estimated pose.

    Attributes:
        points: (n, 2) scan points in the node's frame [m].
        pose: (x [m], y [m], ψ [rad]) of the node in the world.
    """

    points: NDArray[np.float64]
    pose: Pose


@dataclass(frozen=True)
class LoopClosure:
    """A loop found by `ScanGraph.match_loop`.

    Attributes:
        candidate: the older node matched.
        node: the new node.
        relative: the new node's pose in the candidate's frame, from ICP [m, m, rad].
        mse: the match's mean squared error [m²].
    """

    candidate: int
    node: int
    relative: Pose
    mse: float


@dataclass
class ScanGraph:
    """The dense topological map: scan nodes and relative-pose edges.

    Attributes:
        nodes: the scans in the order they were taken.
        edges: (i, j, pose of j in the frame of i) [m, m, rad], successive pairs and loops.
    """

    nodes: list[ScanNode] = field(default_factory=list)
    edges: list[tuple[int, int, Pose]] = field(default_factory=list)

    def add_node(self, points: NDArray[np.float64], relative: Sequence[float] | None = None,
                 pose: Sequence[float] | None = None) -> int:
        """Append a scan, joined to the previous node by its relative pose.

        Args:
            points: (n, 2) scan points in the new node's frame [m].
            relative: its pose in the previous node's frame (from scan matching).
            pose: its world pose instead, when no relative pose is known (the first node).

        Returns:
            the new node's index.
        """
        if self.nodes and relative is None and pose is not None:
            relative = relative_pose(self.nodes[-1].pose, pose)
        if not self.nodes or relative is None:
            world = (0.0, 0.0, 0.0) if pose is None else (float(pose[0]), float(pose[1]),
                                                          float(pose[2]))
        else:
            world = compose(self.nodes[-1].pose, relative)
        self.nodes.append(ScanNode(np.asarray(points, dtype=float), world))
        index = len(self.nodes) - 1
        if index > 0:
            self.edges.append((index - 1, index, relative_pose(self.nodes[-2].pose, world)))
        return index

    def positions(self) -> NDArray[np.float64]:
        """(n, 2) node positions [m]."""
        return np.array([node.pose[:2] for node in self.nodes], dtype=float).reshape(-1, 2)

    def loop_candidates(self, radius: float, exclude_last: int, node: int = -1
                        ) -> list[tuple[int, float]]:
        """Older nodes within `radius` of `node`, its last predecessors excluded.

        Args:
            radius: the search circle [m].
            exclude_last: how many direct predecessors are never candidates.
            node: the new node (default the newest).

        Returns:
            (index, distance [m]) nearest first.
        """
        index = node % len(self.nodes)
        older = self.positions()[:max(0, index - exclude_last)]
        distance = np.hypot(*(older - self.positions()[index]).T)
        inside = np.flatnonzero(distance <= radius)
        order = inside[np.argsort(distance[inside], kind="stable")]
        return [(int(k), float(distance[k])) for k in order]

    def match_loop(self, radius: float, exclude_last: int, max_mse: float, *,
                   max_distance: float = math.inf, max_iterations: int = 50,
                   node: int = -1) -> LoopClosure | None:
        """Match the candidates' scans with the new node's by ICP; the best below max_mse.

        ICP starts from the poses' relative guess and aligns the new scan (data) on the
        candidate's (model).

        Args:
            radius: the search circle [m].
            exclude_last: direct predecessors excluded.
            max_mse: a match closes the loop only if its MSE is at most this [m²].
            max_distance: ICP pairs farther apart are dropped [m].
            max_iterations: ICP's iteration cap.
            node: the new node (default the newest).

        Returns:
            the closure, or None when no candidate matches well enough.
        """
        index = node % len(self.nodes)
        new = self.nodes[index]
        best: LoopClosure | None = None
        for candidate, _ in self.loop_candidates(radius, exclude_last, index):
            guess = relative_pose(self.nodes[candidate].pose, new.pose)
            c, s = math.cos(guess[2]), math.sin(guess[2])
            result = icp(self.nodes[candidate].points, new.points, max_distance=max_distance,
                         max_iterations=max_iterations,
                         initial=(np.array([[c, -s], [s, c]]), np.array(guess[:2])))
            if not result.mse <= max_mse or (best is not None and result.mse >= best.mse):
                continue
            relative = (float(result.translation[0]), float(result.translation[1]),
                        rotation_angle(result.rotation))
            best = LoopClosure(candidate, index, relative, result.mse)
        return best

    def close_loop(self, closure: LoopClosure) -> None:
        """Add the loop edge and spread the loop error linearly over the chain.

        Args:
            closure: from `match_loop`.
        """
        first, last = closure.candidate, closure.node
        target = compose(self.nodes[first].pose, closure.relative)
        now = self.nodes[last].pose
        error = (target[0] - now[0], target[1] - now[1], wrap_angle(target[2] - now[2]))
        spread_linearly(self.nodes, first, last, error)
        self.edges.append((first, last, closure.relative))


def spread_linearly(nodes: list[ScanNode], first: int, last: int,
                    error: Sequence[float]) -> None:
    """Move node k of first < k ≤ last by (k − first)/(last − first) of `error`.

    Args:
        nodes: the chain.
        first: the node that stays.
        last: the node that moves by the whole error.
        error: (Δx [m], Δy [m], Δψ [rad]).

    >>> chain = [ScanNode(np.zeros((0, 2)), (float(k), 0.0, 0.0)) for k in range(3)]
    >>> spread_linearly(chain, 0, 2, (0.0, -0.4, 0.0)); [node.pose[1] for node in chain]
    [0.0, -0.2, -0.4]
    """
    span = last - first
    for k in range(first + 1, last + 1):
        share = (k - first) / span
        x, y, heading = nodes[k].pose
        nodes[k].pose = (x + share * error[0], y + share * error[1], heading + share * error[2])
