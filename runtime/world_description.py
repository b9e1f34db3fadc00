r"""World description files: walls, boxes, cylinders, doors, an occupancy image, start and goals.

A world file is YAML validated like a network file. Coordinates are metres in the world frame
(x east, y north), angles radians::

    ib2c: 1                                  # optional format version
    world: room
    walls:     [{from: [0, 0], to: [6, 0], thickness: 0.1}]
    boxes:     [{center: [2, 2], size: [0.6, 0.4], angle: 0.3}]
    cylinders: [{center: [4, 3], radius: 0.25}]
    doors:     [{from: [3, 0], to: [3, 1], open: true}]   # a closed door is an obstacle
    map: {image: room.png, resolution: 0.05, origin: [0, 0], threshold: 0.5}
    start: [1.0, 1.0, 0.0]                   # x [m], y [m], heading [rad]
    goals: [[5, 4], [1, 4]]                  # visited in order
    goal_tolerance: 0.3                      # [m]

In a map image every pixel darker than `threshold` (0 black … 1 white) is occupied; pixel rows
are merged into rectangles, the image's bottom-left corner sits at `origin` and one pixel is
`resolution` metres wide.

>>> from ib2c.designer.yaml_source import parse_text
>>> world = validate(parse_text("world: w\nwalls: [{from: [0, 0], to: [4, 0]}]\n"
...                             "start: [1, 1, 0]\n", "w.yaml"))
>>> geometry = world.geometry()
>>> len(geometry.polygons), world.start
(1, (1.0, 1.0, 0.0))
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, PositiveFloat

from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.language import Identifier, Strict
from ib2c.designer.loader import locate, validate_model
from ib2c.designer.yaml_source import YamlDocument, YMap, read_file
from ib2c.runtime.world_geometry import WorldGeometry, box_polygon, segment_polygon

Point = tuple[float, float]


class WallSpec(Strict):
    """A straight wall from `from` to `to` [m] of `thickness` [m]."""

    start: Point = Field(alias="from")
    end: Point = Field(alias="to")
    thickness: PositiveFloat = 0.1


class BoxSpec(Strict):
    """A rectangular obstacle: centre [m], size (x, y extent) [m], rotation [rad]."""

    center: Point
    size: tuple[PositiveFloat, PositiveFloat]
    angle: float = 0.0


class CylinderSpec(Strict):
    """A round obstacle: centre and radius [m]."""

    center: Point
    radius: PositiveFloat


class DoorSpec(WallSpec):
    """A door in a doorway; open doors are drawn but never block."""

    open: bool = True
    thickness: PositiveFloat = 0.05


class MapSpec(Strict):
    """An occupancy image: dark pixels are obstacles."""

    image: str
    resolution: PositiveFloat = 0.05
    origin: Point = (0.0, 0.0)
    threshold: Annotated[float, Field(gt=0.0, le=1.0)] = 0.5


class WorldSpec(Strict):
    """A world description file.

    Attributes:
        base: directory the file was read from (map images are relative to it).
    """

    ib2c: Literal[1] = 1
    world: Identifier
    doc: str = ""
    walls: list[WallSpec] = []
    boxes: list[BoxSpec] = []
    cylinders: list[CylinderSpec] = []
    doors: list[DoorSpec] = []
    map: MapSpec | None = None
    start: tuple[float, float, float] = (0.0, 0.0, 0.0)
    goals: list[Point] = []
    goal_tolerance: PositiveFloat = 0.3
    base: str = Field(default=".", exclude=True)

    def geometry(self) -> WorldGeometry:
        """Every obstacle as polygons and circles."""
        polygons = [segment_polygon(w.start, w.end, w.thickness) for w in self.walls]
        polygons += [box_polygon(b.center, b.size, b.angle) for b in self.boxes]
        polygons += [segment_polygon(d.start, d.end, d.thickness)
                     for d in self.doors if not d.open]
        if self.map is not None:
            polygons += occupancy_boxes(load_occupancy(Path(self.base) / self.map.image,
                                                       self.map.threshold),
                                        self.map.resolution, self.map.origin)
        circles = [(c.center[0], c.center[1], c.radius) for c in self.cylinders]
        return WorldGeometry(polygons, circles)


def load_occupancy(path: Path, threshold: float) -> np.ndarray:
    """Occupied cells of an image: True where the grey level is below `threshold` (0–1)."""
    from PIL import Image

    with Image.open(path) as image:
        grey = np.asarray(image.convert("L"), dtype=float) / 255.0
    return grey < threshold


def occupancy_boxes(occupied: np.ndarray, resolution: float, origin: Point) -> list[np.ndarray]:
    """Rectangles covering the occupied cells; runs in a row merge, equal runs stack.

    Args:
        occupied: boolean image, row 0 at the top.
        resolution: cell width [m].
        origin: world position of the image's bottom-left corner [m].

    Returns:
        Corner arrays of the rectangles [m].

    >>> grid = np.array([[1, 1, 0], [1, 1, 0], [0, 0, 1]], dtype=bool)
    >>> [b.tolist() for b in occupancy_boxes(grid, 1.0, (0.0, 0.0))]
    [[[0.0, 1.0], [2.0, 1.0], [2.0, 3.0], [0.0, 3.0]], [[2.0, 0.0], [3.0, 0.0], [3.0, 1.0], \
[2.0, 1.0]]]
    """
    rows = occupied.shape[0]
    open_runs: dict[tuple[int, int], int] = {}  # (first column, end column) → first row
    finished: list[tuple[int, int, int, int]] = []
    for row in range(rows + 1):
        runs: set[tuple[int, int]] = set()
        if row < rows:
            line = np.concatenate([[False], occupied[row], [False]]).astype(np.int8)
            edges = np.flatnonzero(np.diff(line))
            runs = {(int(a), int(b)) for a, b in zip(edges[0::2], edges[1::2], strict=True)}
        for run in sorted(set(open_runs) - runs):
            finished.append((*run, open_runs.pop(run), row))
        for run in sorted(runs - set(open_runs)):
            open_runs[run] = row
    boxes = []
    for first_col, end_col, first_row, end_row in sorted(finished, key=lambda b: (b[2], b[0])):
        x0 = origin[0] + first_col * resolution
        x1 = origin[0] + end_col * resolution
        y0 = origin[1] + (rows - end_row) * resolution
        y1 = origin[1] + (rows - first_row) * resolution
        boxes.append(np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]))
    return boxes


def validate(document: YamlDocument, base: str = ".") -> WorldSpec:
    """Validate a parsed world document; `base` is the directory of map images.

    Raises:
        DiagnosticError: with every problem, positioned.
    """
    root = document.root
    if not isinstance(root, YMap):
        raise DiagnosticError([root.position.diagnostic(
            "E103", "a world file is a mapping of keys (`world:`, `walls:`, …)")])
    spec = validate_model(document, WorldSpec).model_copy(update={"base": base})
    for index, wall in enumerate(spec.walls + spec.doors):
        if wall.start == wall.end:
            where = ("walls", index) if index < len(spec.walls) else \
                ("doors", index - len(spec.walls))
            raise DiagnosticError([locate(root, where).diagnostic(
                "E106", "a wall or door needs two distinct end points")])
    if spec.map is not None:
        image = Path(base) / spec.map.image
        try:
            load_occupancy(image, spec.map.threshold)
        except (OSError, ValueError) as error:
            raise DiagnosticError([locate(root, ("map", "image")).diagnostic(
                "E106", f"cannot read map image `{image}`: {error}")]) from None
    return spec


def load_world(path: Path | str) -> WorldSpec:
    """Read and validate the world file at `path`.

    Raises:
        DiagnosticError: on an unreadable file or any validation problem.
    """
    path = Path(path)
    return validate(read_file(path, str(path)), str(path.parent))


__all__ = ["WorldSpec", "load_world", "occupancy_boxes", "validate"]
