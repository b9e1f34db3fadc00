"""Elastic bands: a planned path adapted online to moving obstacles (book §7.2.1, eqs. 7.2–7.9).

A band of bubbles bᵢ (centre c_bi, radius r_bi, masking distance D_mi) covers the free space
along a path; obstacles are the centres pⱼ of occupied grid cells. Per cycle (Algorithm 7.6)
the first bubble follows the robot, the last stays at the goal, the first is dropped when it
nearly coincides with the second, and every inner bubble moves by
Δc = α_tot(f_int,i,i−1 + f_int,i,i+1 + f_ext,i) (7.7) with α_tot = min(1, r_b/r_lim),
f_int,ij = α_int(c_j − c_i)/‖c_i − c_j‖ (7.8) and
f_ext,i = α_ext(r_lim − r_b)/r_b·(c_i − p*) (7.9), r_b being the distance to the critical
(nearest unmasked) obstacle p* (7.5–7.6).

Units: the book's gains (Fig. 7.21) belong to millimetres — α_int = 10 moves a bubble by
10 mm. In metres α_int is therefore 0.010 m, and α_ext = 10 stays dimensionless; even so
|f_ext| = α_ext(r_lim − r_b) reaches metres per step (8 m for r_b = 0.8 m), so each step is
clamped to |Δc| ≤ `step_limit`·r_b (½ by default; None keeps the pure formula). The arc
position of the first bubble is L = 0.

>>> arc_positions(np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 5.0]])).tolist()
[0.0, 5.0, 6.0]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray


@dataclass(frozen=True)
class BandParameters:
    """Parameters of the elastic band (book, Fig. 7.21, in SI units).

    Attributes:
        shortest: L_min, arc length up to which nothing is masked [m].
        longest: L_max, arc length from which D_m,max is masked [m].
        masking: D_m,max, the largest masking distance [m].
        radius_limit: r_lim, obstacles farther than this do not push [m].
        internal_gain: α_int, the step of the cohesion force [m].
        external_gain: α_ext, the weight of the repulsion [1].
        epsilon: ε, below it forces vanish (no division by zero) [m].
        step_limit: |Δc| ≤ step_limit·r_b per cycle; None for the unclamped formula.
    """

    shortest: float = 2.0
    longest: float = 8.0
    masking: float = 0.0
    radius_limit: float = 1.6
    internal_gain: float = 0.010
    external_gain: float = 10.0
    epsilon: float = 0.05
    step_limit: float | None = 0.5


BOOK_PARAMETERS = BandParameters()
"""The MARVIN values of Fig. 7.21 (robot radius 0.4 m), converted to metres."""


def arc_positions(centres: ArrayLike) -> NDArray[np.float64]:
    """Lᵢ = Σ_{j≤i} ‖c_{j−1} − c_j‖, the path length up to each bubble (7.2) [m].

    Args:
        centres: (n, 2) bubble centres [m].

    Returns:
        (n,) arc positions, 0 for the first bubble [m].

    >>> arc_positions(np.zeros((1, 2))).tolist()
    [0.0]
    """
    centres = np.asarray(centres, dtype=float)
    steps = np.linalg.norm(np.diff(centres, axis=0), axis=1)
    return np.concatenate([[0.0], np.cumsum(steps)])


def masking_distances(positions: ArrayLike, parameters: BandParameters) -> NDArray[np.float64]:
    """D_mi = D_m,max·clip((Lᵢ − L_min)/(L_max − L_min), 0, 1) (7.3) [m].

    Args:
        positions: (n,) arc positions Lᵢ [m].
        parameters: the band's parameters.

    Returns:
        (n,) masking distances [m].

    >>> masking_distances([1.0, 5.0, 9.0], BandParameters(masking=0.6)).tolist()
    [0.0, 0.3, 0.6]
    """
    span = parameters.longest - parameters.shortest
    fraction = (np.asarray(positions, dtype=float) - parameters.shortest) / span
    return parameters.masking * np.clip(fraction, 0.0, 1.0)


def critical_obstacle(centre: ArrayLike, obstacles: NDArray[np.float64],
                      masking: float) -> tuple[int, float]:
    """The nearest obstacle farther than the masking distance (7.4–7.6).

    Args:
        centre: c_bi [m].
        obstacles: (m, 2) obstacle points pⱼ [m].
        masking: D_mi; nearer obstacles are ignored [m].

    Returns:
        (index of p*, r_bi = ‖c_bi − p*‖ [m]); (−1, inf) without an obstacle.

    >>> critical_obstacle((0.0, 0.0), np.array([[0.5, 0.0], [2.0, 0.0]]), 1.0)
    (1, 2.0)
    """
    if len(obstacles) == 0:
        return -1, math.inf
    x, y = np.asarray(centre, dtype=float)
    distances = np.hypot(obstacles[:, 0] - x, obstacles[:, 1] - y)
    distances[distances <= masking] = np.inf
    index = int(np.argmin(distances))
    radius = float(distances[index])
    return (index, radius) if math.isfinite(radius) else (-1, math.inf)


def internal_force(centre: ArrayLike, neighbour: ArrayLike,
                   parameters: BandParameters) -> NDArray[np.float64]:
    """f_int,ij = α_int(c_j − c_i)/‖c_i − c_j‖, zero within ε (7.8) [m].

    Args:
        centre: c_bi [m].
        neighbour: c_bj [m].
        parameters: the band's parameters.

    Returns:
        the force, a step [m].

    >>> internal_force((0.0, 0.0), (0.0, 2.0), BandParameters(internal_gain=0.1)).tolist()
    [0.0, 0.1]
    """
    offset = np.asarray(neighbour, dtype=float) - np.asarray(centre, dtype=float)
    length = float(np.hypot(offset[0], offset[1]))
    if length <= parameters.epsilon:
        return np.zeros(2)
    return parameters.internal_gain * offset / length


def external_force(centre: ArrayLike, obstacle: ArrayLike, radius: float,
                   parameters: BandParameters) -> NDArray[np.float64]:
    """f_ext,i = α_ext(r_lim − r_b)/r_b·(c_bi − p*), zero for r_b ≤ ε or r_b ≥ r_lim (7.9) [m].

    Args:
        centre: c_bi [m].
        obstacle: p* [m].
        radius: r_bi = ‖c_bi − p*‖ [m].
        parameters: the band's parameters.

    Returns:
        the force, a step [m].

    >>> external_force((1.0, 0.0), (0.0, 0.0), 1.0, BandParameters(external_gain=1.0)).tolist()
    [0.6000000000000001, 0.0]
    """
    if radius <= parameters.epsilon or radius >= parameters.radius_limit:
        return np.zeros(2)
    offset = np.asarray(centre, dtype=float) - np.asarray(obstacle, dtype=float)
    return parameters.external_gain * (parameters.radius_limit - radius) / radius * offset


def bubble_step(previous: ArrayLike, centre: ArrayLike, following: ArrayLike,
                obstacle: ArrayLike | None, radius: float,
                parameters: BandParameters) -> NDArray[np.float64]:
    """Δc_bi of (7.7), clamped to step_limit·r_b when a limit is set [m].

    Args:
        previous: c_b,i−1 [m].
        centre: c_bi [m].
        following: c_b,i+1 [m].
        obstacle: p*, None without one [m].
        radius: r_bi, inf without an obstacle [m].
        parameters: the band's parameters.

    Returns:
        the step Δc [m].

    >>> bubble_step((0, 0), (1, 0), (2, 0), None, math.inf, BOOK_PARAMETERS).tolist()
    [0.0, 0.0]
    """
    total = (internal_force(centre, previous, parameters)
             + internal_force(centre, following, parameters))
    if obstacle is not None:
        total = total + external_force(centre, obstacle, radius, parameters)
    agility = 1.0 if radius > parameters.radius_limit else radius / parameters.radius_limit
    step = agility * total
    if parameters.step_limit is not None and math.isfinite(radius):
        length = float(np.hypot(step[0], step[1]))
        limit = parameters.step_limit * radius
        if length > limit:
            step *= limit / length
    return step


def bubbles_along(path: ArrayLike, spacing: float) -> NDArray[np.float64]:
    """The fewest centres along a polyline, at most `spacing` apart, ends included.

    Args:
        path: (k, 2) path points, e.g. the centres of the visited grid cells [m].
        spacing: largest distance between neighbours, from the robot's size [m].

    Returns:
        (n, 2) bubble centres [m].

    >>> bubbles_along([(0, 0), (1.0, 0)], 0.4).tolist()
    [[0.0, 0.0], [0.3333333333333333, 0.0], [0.6666666666666666, 0.0], [1.0, 0.0]]
    """
    path = np.asarray(path, dtype=float)
    positions = arc_positions(path)
    count = max(1, math.ceil(positions[-1] / spacing - 1e-9))
    wanted = np.linspace(0.0, positions[-1], count + 1)
    return np.column_stack([np.interp(wanted, positions, path[:, 0]),
                            np.interp(wanted, positions, path[:, 1])])


class ElasticBand:
    """Algorithm 7.6 with a fixed bubble capacity (a future skill).

    Args:
        parameters: the band's parameters.
        robot_radius: bubbles smaller than this are too narrow to pass [m].
        replan_time: how long a too narrow bubble is tolerated before replanning [s].
        capacity: the largest number of bubbles.

    >>> band = ElasticBand(BOOK_PARAMETERS, 0.4, 2.0)
    >>> band.reset([(0.0, 0.0), (2.0, 0.0)], 0.5)
    >>> band.count, round(band.step((0.0, 0.0), np.array([[1.0, 3.0]]), 0.1), 6)
    (5, 3.0)
    """

    def __init__(self, parameters: BandParameters, robot_radius: float, replan_time: float,
                 capacity: int = 256) -> None:
        self.parameters = parameters
        self.robot_radius = float(robot_radius)
        self.replan_time = float(replan_time)
        self.centres = np.zeros((capacity, 2))
        self.radii = np.full(capacity, math.inf)
        self.count = 0
        self.spacing = 0.0
        self.narrow_for = 0.0

    def reset(self, path: ArrayLike, spacing: float) -> None:
        """Build the minimal band along a path: c_b1 = robot, c_bn = goal.

        Args:
            path: (k, 2) path points from the robot to the goal [m].
            spacing: bubble spacing from the robot's size [m].
        """
        centres = bubbles_along(path, spacing)
        if len(centres) > len(self.centres):
            raise ValueError(f"the path needs {len(centres)} bubbles, the capacity is "
                             f"{len(self.centres)}")
        self.count = len(centres)
        self.centres[: self.count] = centres
        self.radii.fill(math.inf)
        self.spacing = float(spacing)
        self.narrow_for = 0.0

    @property
    def needs_replanning(self) -> bool:
        """Whether the band has been too narrow for `replan_time`.

        Too narrow: a bubble smaller than the robot, or two neighbours farther apart than
        their radii's sum less the robot radius. Not at once, because obstacles such as
        people may move away.
        """
        return self.narrow_for >= self.replan_time

    def step(self, robot: ArrayLike, obstacles: NDArray[np.float64], dt: float) -> float:
        """One online update of Algorithm 7.6.

        Args:
            robot: the robot's position, the new c_b1 [m].
            obstacles: (m, 2) centres of the occupied cells, dynamic ones included [m].
            dt: cycle period [s].

        Returns:
            the smallest bubble radius [m] (inf without obstacles).
        """
        parameters = self.parameters
        self.centres[0] = robot
        if self.count > 2 and (np.hypot(*(self.centres[1] - self.centres[0]))
                               < 0.5 * self.spacing):
            # the robot-fixed bubble merges into its neighbour
            self.centres[1: self.count - 1] = self.centres[2: self.count]
            self.count -= 1
            self.centres[0] = robot
        positions = arc_positions(self.centres[: self.count])
        masks = masking_distances(positions, parameters)
        for i in range(self.count):
            index, radius = critical_obstacle(self.centres[i], obstacles, masks[i])
            self.radii[i] = radius
            if i == 0 or i == self.count - 1:
                continue
            obstacle = obstacles[index] if index >= 0 else None
            self.centres[i] += bubble_step(self.centres[i - 1], self.centres[i],
                                           self.centres[i + 1], obstacle, radius, parameters)
        smallest = float(self.radii[: self.count].min())
        gaps = np.hypot(*(self.centres[1: self.count] - self.centres[: self.count - 1]).T)
        # neighbours that overlap by less than the robot leave no corridor between them
        reach = self.radii[1: self.count] + self.radii[: self.count - 1] - self.robot_radius
        broken = bool(np.any(gaps > reach))
        narrow = smallest < self.robot_radius or broken
        self.narrow_for = self.narrow_for + dt if narrow else 0.0
        return smallest
