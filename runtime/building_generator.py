"""Seeded buildings to explore: rooms on a grid, doorways between them, furniture (`ib2c world`).

A building is `columns` × `rows` rooms, each column and row of its own width, inside an outer
wall; walls 0.1 m thick separate neighbouring rooms. The doorways (0.85–1.1 m wide, no door
leaf) join the rooms along a random spanning tree of the grid — so every room can be reached —
and, with DOOR_CHANCE, between further neighbours. Every room gets up to FURNITURE_TRIES
pieces from four kinds: a table (only its four legs, 3–4 cm thick, stand in a plane world), a
shelf against a wall, a pillar and a cabinet turned in the room. A piece keeps PASSAGE from
every other piece and from the walls it does not stand against, and DOORWAY_KEEP from every
doorway's middle, so a gap the robot (grown by EXPLORER_GROWTH, as the explorer's planner
grows the obstacles) cannot pass seldom forms; `unreached_rooms` and `unreached_floor` check
it on a 5 cm lattice of exact clearances anyway — every room entered and every spot of open
floor (OPEN_FLOOR from everything) reached from the start — and a building failing either is
drawn again. The start is a room's point with START_CLEARANCE to everything, its heading
random.

The same seed gives the same building; the whole of it lies within `extent` (the explorer's
map, 9.75 m × 7.25 m from −0.25 m, holds the default 9.4 m × 6.9 m).

>>> world = building(3)
>>> world == building(3) != building(4)
True
>>> unreached_rooms(validate_world(world), EXPLORER_GROWTH)
[]
>>> unreached_floor(validate_world(world), EXPLORER_GROWTH)
0
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np

WALL = 0.1               # wall thickness [m]
DOOR_WIDTH = (0.85, 1.1)  # doorway width [m]
DOOR_CHANCE = 0.3         # a doorway between neighbours beyond the spanning tree
ROOM_SIZE = (2.2, 3.6)    # width or depth of a room before the building is fitted [m]
FURNITURE_TRIES = 4       # placements tried per room
PASSAGE = 0.7             # free gap kept between furniture, and to walls not leant on [m]
DOORWAY_KEEP = 0.9        # furniture keeps this from a doorway's middle [m]
START_CLEARANCE = 0.5     # the start's distance to every obstacle [m]
ATTEMPTS = 50             # buildings drawn before giving up
EXPLORER_GROWTH = 0.30    # the explorer's `plan` and `explore` grow the obstacles by it [m]
OPEN_FLOOR = 0.45         # a spot this far from everything is floor the robot must reach [m]


@dataclass(frozen=True)
class Room:
    """A room's inner rectangle: lower-left and upper-right corners [m]."""

    low_x: float
    low_y: float
    high_x: float
    high_y: float


def _edges(lengths: list[float]) -> list[float]:
    return [0.0, *np.cumsum(lengths).tolist()]


def _sizes(rng: np.random.Generator, count: int, total: float) -> list[float]:
    """`count` room widths drawn from ROOM_SIZE, scaled down to fit `total` [m]."""
    sizes = rng.uniform(*ROOM_SIZE, size=count)
    return (sizes * min(1.0, total / sizes.sum())).tolist()


def _spanning_doors(rng: np.random.Generator, columns: int,
                    rows: int) -> set[tuple[tuple[int, int], tuple[int, int]]]:
    """Neighbour pairs joined by a doorway: a random spanning tree, then DOOR_CHANCE more."""
    cells = [(c, r) for c in range(columns) for r in range(rows)]
    pairs = [((c, r), (c + 1, r)) for c, r in cells if c + 1 < columns]
    pairs += [((c, r), (c, r + 1)) for c, r in cells if r + 1 < rows]
    order = rng.permutation(len(pairs))
    group = {cell: cell for cell in cells}

    def root(cell):
        while group[cell] != cell:
            cell = group[cell]
        return cell

    doors = set()
    for index in order:  # Kruskal with random weights: a uniform-ish spanning tree
        a, b = pairs[index]
        if root(a) != root(b):
            group[root(a)] = root(b)
            doors.add(pairs[index])
        elif rng.random() < DOOR_CHANCE:
            doors.add(pairs[index])
    return doors


def _wall_with_doorway(start: tuple[float, float], end: tuple[float, float],
                       doorway: tuple[float, float] | None) -> list[dict]:
    """The wall from start to end, split around a doorway (its two ends as fractions)."""
    if doorway is None:
        return [{"from": list(start), "to": list(end)}]
    (x0, y0), (x1, y1) = start, end
    a, b = doorway
    return [{"from": [x0, y0], "to": [x0 + a * (x1 - x0), y0 + a * (y1 - y0)]},
            {"from": [x0 + b * (x1 - x0), y0 + b * (y1 - y0)], "to": [x1, y1]}]


def _furniture(rng: np.random.Generator, room: Room, keep: list[tuple[float, float]],
               placed: list[tuple[float, float, float, float]]) -> tuple[list, list]:
    """Boxes and cylinders of one room's furniture (see the module doc)."""
    boxes, cylinders = [], []
    for _ in range(FURNITURE_TRIES):
        kind = rng.choice(("table", "shelf", "pillar", "cabinet"))
        if kind == "table":
            width, depth = rng.uniform(0.8, 1.4), rng.uniform(0.6, 0.9)
        elif kind == "shelf":
            width, depth = rng.uniform(0.8, 1.6), rng.uniform(0.3, 0.45)
        elif kind == "pillar":
            width = depth = 2.0 * rng.uniform(0.12, 0.25)
        else:
            width = depth = rng.uniform(0.5, 0.8)
        side = int(rng.integers(4)) if kind == "shelf" else -1
        if side in (1, 3):  # against the east or west wall: along y
            width, depth = depth, width
        low_x = room.low_x + (0.0 if side == 3 else PASSAGE)
        high_x = room.high_x - (0.0 if side == 1 else PASSAGE)
        low_y = room.low_y + (0.0 if side == 2 else PASSAGE)
        high_y = room.high_y - (0.0 if side == 0 else PASSAGE)
        if high_x - low_x < width or high_y - low_y < depth:
            continue
        x = {3: low_x + width / 2, 1: high_x - width / 2}.get(
            side, rng.uniform(low_x + width / 2, high_x - width / 2))
        y = {2: low_y + depth / 2, 0: high_y - depth / 2}.get(
            side, rng.uniform(low_y + depth / 2, high_y - depth / 2))
        # a turned cabinet reaches out to its diagonal
        reach = math.hypot(width, depth) / 2 if kind == "cabinet" else None
        half_x, half_y = (reach, reach) if reach else (width / 2, depth / 2)
        outline = (x - half_x, y - half_y, x + half_x, y + half_y)
        if any(outline[0] - PASSAGE < other[2] and other[0] < outline[2] + PASSAGE
               and outline[1] - PASSAGE < other[3] and other[1] < outline[3] + PASSAGE
               for other in placed):
            continue
        if any(math.hypot(min(max(dx, outline[0]), outline[2]) - dx,
                          min(max(dy, outline[1]), outline[3]) - dy) < DOORWAY_KEEP
               for dx, dy in keep):
            continue
        placed.append(outline)
        if kind == "table":
            leg = rng.uniform(0.015, 0.02)
            cylinders += [{"center": [x + sx * (width / 2 - leg), y + sy * (depth / 2 - leg)],
                           "radius": leg} for sx in (-1, 1) for sy in (-1, 1)]
        elif kind == "pillar":
            cylinders.append({"center": [x, y], "radius": width / 2})
        else:
            angle = rng.uniform(-0.8, 0.8) if kind == "cabinet" else 0.0
            if reach:  # the turned box fits in the square of its diagonal
                boxes.append({"center": [x, y], "size": [width, depth], "angle": angle})
            else:
                boxes.append({"center": [x, y], "size": [width, depth]})
    return boxes, cylinders


def _draw(rng: np.random.Generator, extent: tuple[float, float]) -> dict:
    """One building, not yet checked."""
    columns = int(rng.integers(2, 4))
    rows = 2
    xs = _edges(_sizes(rng, columns, extent[0]))
    ys = _edges(_sizes(rng, rows, extent[1]))
    width, height = xs[-1], ys[-1]
    corners = [(0.0, 0.0), (width, 0.0), (width, height), (0.0, height), (0.0, 0.0)]
    walls = [{"from": list(a), "to": list(b)} for a, b in zip(corners, corners[1:], strict=False)]
    doors, keep = [], []
    joined = _spanning_doors(rng, columns, rows)
    for column in range(columns):
        for row in range(rows):
            for (dc, dr) in ((1, 0), (0, 1)):
                if column + dc >= columns or row + dr >= rows:
                    continue
                if dc:  # the wall between this room and the one east of it
                    start, end = (xs[column + 1], ys[row]), (xs[column + 1], ys[row + 1])
                else:
                    start, end = (xs[column], ys[row + 1]), (xs[column + 1], ys[row + 1])
                doorway = None
                if ((column, row), (column + dc, row + dr)) in joined:
                    length = math.dist(start, end)
                    span = min(rng.uniform(*DOOR_WIDTH), length - 0.8) / length
                    first = rng.uniform(0.4 / length, 1.0 - 0.4 / length - span)
                    doorway = (first, first + span)
                    middle = (first + span / 2)
                    keep.append((start[0] + middle * (end[0] - start[0]),
                                 start[1] + middle * (end[1] - start[1])))
                    doors.append({"from": [start[0] + first * (end[0] - start[0]),
                                           start[1] + first * (end[1] - start[1])],
                                  "to": [start[0] + (first + span) * (end[0] - start[0]),
                                         start[1] + (first + span) * (end[1] - start[1])],
                                  "open": True})
                walls += _wall_with_doorway(start, end, doorway)
    boxes: list[dict] = []
    cylinders: list[dict] = []
    placed: list[tuple[float, float, float, float]] = []
    rooms = [Room(xs[c] + WALL / 2, ys[r] + WALL / 2, xs[c + 1] - WALL / 2, ys[r + 1] - WALL / 2)
             for c in range(columns) for r in range(rows)]
    for room in rooms:
        more_boxes, more_cylinders = _furniture(rng, room, keep, placed)
        boxes += more_boxes
        cylinders += more_cylinders
    return {"walls": walls, "doors": doors, "boxes": boxes, "cylinders": cylinders,
            "rooms": [[room.low_x, room.low_y, room.high_x, room.high_y] for room in rooms]}


def _rounded(value):
    if isinstance(value, float):
        return round(value, 3)
    if isinstance(value, list):
        return [_rounded(item) for item in value]
    if isinstance(value, dict):
        return {key: _rounded(item) for key, item in value.items()}
    return value


def building(seed: int, extent: tuple[float, float] = (9.4, 6.9)) -> dict:
    """The world file's mapping of the building `seed` names (see the module doc).

    Args:
        seed: any whole number ≥ 0.
        extent: the largest (width, depth) of the building [m].

    Returns:
        A world mapping (`world`, `doc`, `walls`, `doors`, `boxes`, `cylinders`, `start`),
        every number rounded to the millimetre.

    Raises:
        ValueError: no building of ATTEMPTS draws passed the checks (not seen so far).
    """
    rng = np.random.default_rng(np.random.SeedSequence(entropy=seed, spawn_key=(0xB1D,)))
    for _ in range(ATTEMPTS):
        drawn = _rounded(_draw(rng, extent))
        rooms = drawn.pop("rooms")
        world = {"ib2c": 1, "world": f"building_{seed}",
                 "doc": f"{len(rooms)} rooms on a grid, doorways between them, furniture "
                        f"(`ib2c world generate --seed {seed}`); no goals.", **drawn}
        spec = validate_world({**world, "start": [0.0, 0.0, 0.0]})
        start = _start(rng, spec, rooms)
        if start is None:
            continue
        world["start"] = start
        spec = validate_world(world)
        if not unreached_rooms(spec, EXPLORER_GROWTH) and not unreached_floor(spec,
                                                                              EXPLORER_GROWTH):
            return world
    raise ValueError(f"no building for seed {seed} in {ATTEMPTS} draws")


def _start(rng: np.random.Generator, spec, rooms: list[list[float]]) -> list[float] | None:
    """A point of a random room START_CLEARANCE from everything, and a random heading."""
    geometry = spec.geometry()
    low_x, low_y, high_x, high_y = rooms[int(rng.integers(len(rooms)))]
    points = np.column_stack((rng.uniform(low_x, high_x, 64), rng.uniform(low_y, high_y, 64)))
    clear = np.flatnonzero(geometry.clearances(points) >= START_CLEARANCE)
    if not len(clear):
        return None
    x, y = points[clear[0]]
    return [round(float(x), 3), round(float(y), 3), round(float(rng.uniform(-math.pi, math.pi)),
                                                          3)]


def validate_world(world: dict):
    """The world mapping as a checked `WorldSpec`."""
    from ib2c.runtime.world_description import WorldSpec

    return WorldSpec.model_validate(world)


def unreached_rooms(spec, radius: float,
                    resolution: float = 0.05) -> list[tuple[float, float, float, float]]:
    """The rooms of a generated building a disc of `radius` [m] cannot reach from the start.

    The rooms are the rectangles between the walls' grid lines; a room is reached when the
    flood from the start's cell (of `resolution` [m]) through the cells whose centre lies more
    than `radius` from every obstacle enters it.

    Returns:
        (low x, low y, high x, high y) [m] of every room not reached, all of them when the
        start itself is blocked.
    """
    flood = _Flood(spec, radius, resolution)
    unreached = []
    for room in _room_rectangles(spec):
        inside = (flood.cells_x > room[0]) & (flood.cells_x < room[2]) & (
            flood.cells_y > room[1]) & (flood.cells_y < room[3])
        if not flood.start_label or not (flood.labels[inside] == flood.start_label).any():
            unreached.append(room)
    return unreached


def unreached_floor(spec, radius: float, open_floor: float = OPEN_FLOOR,
                    resolution: float = 0.05) -> int:
    """Cells of open floor a disc of `radius` [m] cannot reach from the start.

    Open floor is a cell inside the outer wall whose centre lies `open_floor` [m] or more from
    every obstacle; a turned cabinet can leave such a pocket behind it whose way out is
    narrower than the disc.

    Returns:
        how many such cells the flood of `unreached_rooms` does not enter (every one when the
        start is blocked).
    """
    flood = _Flood(spec, radius, resolution)
    open_cells = (flood.clearance >= open_floor) & flood.inside
    if not flood.start_label:
        return int(open_cells.sum())
    return int((open_cells & (flood.labels != flood.start_label)).sum())


class _Flood:
    """A building's cell centres flooded from the start through those a disc of a radius fits.

    The clearances are the exact distances of the centres to the obstacles, not a raster's:
    a raster grown by the radius passes some gaps a little narrower than the disc.
    """

    def __init__(self, spec, radius: float, resolution: float):
        from scipy import ndimage

        geometry = spec.geometry()
        low_x, low_y, high_x, high_y = geometry.bounds()
        columns = int(math.ceil((high_x - low_x) / resolution))
        rows = int(math.ceil((high_y - low_y) / resolution))
        self.cells_x, self.cells_y = np.meshgrid(low_x + (np.arange(columns) + 0.5) * resolution,
                                                 low_y + (np.arange(rows) + 0.5) * resolution)
        self.clearance = geometry.clearances(
            np.column_stack((self.cells_x.ravel(), self.cells_y.ravel()))).reshape(rows, columns)
        self.inside = np.zeros((rows, columns), dtype=bool)
        self.inside[1:-1, 1:-1] = True   # the outer wall's own band holds no floor
        self.labels, _ = ndimage.label((self.clearance > radius) & self.inside)
        column = int((spec.start[0] - low_x) / resolution)
        row = int((spec.start[1] - low_y) / resolution)
        self.start_label = int(self.labels[row, column])


def _room_rectangles(spec) -> list[tuple[float, float, float, float]]:
    """The rooms of a generated building, from its walls' grid lines."""
    xs = sorted({round(w.start[0], 3) for w in spec.walls if w.start[0] == w.end[0]}
                | {round(w.end[0], 3) for w in spec.walls if w.start[0] == w.end[0]})
    ys = sorted({round(w.start[1], 3) for w in spec.walls if w.start[1] == w.end[1]}
                | {round(w.end[1], 3) for w in spec.walls if w.start[1] == w.end[1]})
    return [(x0, y0, x1, y1) for x0, x1 in zip(xs, xs[1:], strict=False)
            for y0, y1 in zip(ys, ys[1:], strict=False)]


def world_text(world: dict) -> str:
    """The building as a world file: one flow mapping a line, the keys in `building`'s order.

    >>> print(world_text({"world": "w", "walls": [{"from": [0, 0], "to": [1, 0]}],
    ...                   "start": [0.5, 0.5, 0.0]}), end="")
    world: "w"
    walls:
      - {from: [0, 0], to: [1, 0]}
    start: [0.5, 0.5, 0.0]
    """
    lines = []
    for key, value in world.items():
        if isinstance(value, list) and value and isinstance(value[0], dict):
            lines.append(f"{key}:")
            lines += ["  - {" + ", ".join(f"{name}: {json.dumps(item)}"
                                          for name, item in entry.items()) + "}"
                      for entry in value]
        else:
            lines.append(f"{key}: {json.dumps(value)}")
    return "\n".join(lines) + "\n"
