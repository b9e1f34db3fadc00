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
`resolution` metres wide. The image is a regular file in the world file's folder tree (unless
the caller allows others), of at most MAX_MAP_PIXELS pixels; a world has at most MAX_OBSTACLES
obstacles, map rectangles included, and every number is finite and bounded
(`ib2c.designer.quantities`).

>>> from ib2c.designer.yaml_source import parse_text
>>> world = validate(parse_text("world: w\nwalls: [{from: [0, 0], to: [4, 0]}]\n"
...                             "start: [1, 1, 0]\n", "w.yaml"))
>>> geometry = world.geometry()
>>> len(geometry.polygons), world.start
(1, (1.0, 1.0, 0.0))
"""

from __future__ import annotations

import stat
import warnings
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.model_base import Identifier, Strict
from ib2c.designer.model_validation import locate, validate_mapping
from ib2c.designer.quantities import Angle, Coordinate, Length
from ib2c.designer.yaml_source import YamlDocument, YMap, read_file
from ib2c.runtime.world_geometry import WorldGeometry, box_polygon, segment_polygon

Point = tuple[Coordinate, Coordinate]
MAX_MAP_PIXELS = 4096 * 4096
MAX_OBSTACLES = 10_000  # every ray is cast against every obstacle edge
POINT = 0.0  # the radius [m] a start or goal is tested with: inside or on an obstacle's edge


class WallSpec(Strict):
    """A straight wall from `from` to `to` [m] of `thickness` [m]."""

    start: Point = Field(alias="from")
    end: Point = Field(alias="to")
    thickness: Length = 0.1


class BoxSpec(Strict):
    """A rectangular obstacle: centre [m], size (x, y extent) [m], rotation [rad]."""

    center: Point
    size: tuple[Length, Length]
    angle: Angle = 0.0


class CylinderSpec(Strict):
    """A round obstacle: centre and radius [m]."""

    center: Point
    radius: Length


class DoorSpec(WallSpec):
    """A door in a doorway; open doors are drawn but never block."""

    open: bool = True
    thickness: Length = 0.05


class MapSpec(Strict):
    """An occupancy image: dark pixels are obstacles."""

    image: str
    resolution: Length = 0.05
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
    start: tuple[Coordinate, Coordinate, Angle] = (0.0, 0.0, 0.0)
    goals: list[Point] = []
    goal_tolerance: Length = 0.3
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
    """Occupied cells of an image: True where the grey level is below `threshold` (0–1).

    Raises:
        ValueError: the file is not a regular file, not an image or has more than
            MAX_MAP_PIXELS pixels.
    """
    from PIL import Image

    try:
        mode = path.stat().st_mode
    except OSError as error:
        raise ValueError(error.strerror or str(error)) from None
    if not stat.S_ISREG(mode):
        raise ValueError("not a regular file")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            with Image.open(path) as image:
                width, height = image.size
                if width * height > MAX_MAP_PIXELS:
                    raise ValueError(f"{width} x {height} pixels, more than {MAX_MAP_PIXELS}")
                grey = np.asarray(image.convert("L"), dtype=float) / 255.0
    except ValueError:
        raise
    except Exception as error:  # noqa: BLE001 - an image decoder fails in many ways
        raise ValueError(f"not a readable image ({type(error).__name__}: {error})") from None
    return grey < threshold


def occupied_runs(occupied: np.ndarray) -> int:
    """Runs of occupied cells in the rows of an image: at least its number of rectangles."""
    padded = np.pad(occupied.astype(np.int8), ((0, 0), (1, 0)))
    return int((np.diff(padded, axis=1) == 1).sum())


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


def validate(document: YamlDocument, base: str = ".", *, allow_outside: bool = False
             ) -> WorldSpec:
    """Validate a parsed world document; `base` is the directory of map images.

    A map image must lie in the tree of `base` unless `allow_outside`.

    Raises:
        DiagnosticError: with every problem, positioned.
    """
    spec = validate_mapping(document, WorldSpec, "`world:`, `walls:`, …").model_copy(
        update={"base": base})
    root = document.root
    for index, wall in enumerate(spec.walls + spec.doors):
        if wall.start == wall.end:
            where = ("walls", index) if index < len(spec.walls) else \
                ("doors", index - len(spec.walls))
            raise DiagnosticError([locate(root, where).diagnostic(
                "E106", "a wall or door needs two distinct end points")])
    obstacles = len(spec.walls) + len(spec.boxes) + len(spec.cylinders) + len(spec.doors)
    if spec.map is not None:
        obstacles += _map_rectangles(root, spec.map, Path(base), allow_outside)
    if obstacles > MAX_OBSTACLES:
        raise DiagnosticError([root.position.diagnostic(
            "E106", f"the world has {obstacles} obstacles (map rectangles included); at most "
            f"{MAX_OBSTACLES} are allowed", hint="merge walls, or use a coarser map resolution")])
    buried = _buried_points(spec, root)
    if buried:
        raise DiagnosticError(buried)
    return spec


def _buried_points(spec: WorldSpec, root: YMap) -> list:
    """The start and goals that lie inside an obstacle, whatever robot drives there."""
    given = isinstance(root, YMap) and "start" in root.entries
    points: list[tuple[tuple[str, ...] | tuple[str, int], str, tuple]] = [
        (("start",), "the start" if given else "the default start", spec.start[:2])]
    points += [(("goals", k), f"goal {k + 1}", goal) for k, goal in enumerate(spec.goals)]
    whole = spec.model_copy(update={"map": None}).geometry()
    problems = []
    for where, what, (x, y) in points:
        if not whole.overlaps_circle((x, y), POINT):
            continue
        culprit = next(loc for loc, shape in _obstacles(spec)
                       if WorldGeometry(*shape).overlaps_circle((x, y), POINT))
        at = locate(root, culprit)
        kind = {"walls": "wall", "boxes": "box", "cylinders": "cylinder", "doors": "door"}[
            culprit[0]]
        fix = f"move {what}, or the {kind}" if what != "the default start" \
            else f"give a free `start: [X, Y, THETA]`, or move the {kind}"
        problems.append(locate(root, where).diagnostic(
            "E106", f"{what} ({x:g}, {y:g}) lies inside {kind} {culprit[1] + 1}, where no "
                    "robot can be", hint=fix,
            related=((at.file, at.line, at.column, f"the {kind} it lies in"),)))
    return problems


def _obstacles(spec: WorldSpec) -> list[tuple[tuple[str, int], tuple[list, list]]]:
    """Every obstacle but the map's as (location in the file, (polygons, circles))."""
    found: list[tuple[tuple[str, int], tuple[list, list]]] = []
    found += [(("walls", k), ([segment_polygon(w.start, w.end, w.thickness)], []))
              for k, w in enumerate(spec.walls)]
    found += [(("boxes", k), ([box_polygon(b.center, b.size, b.angle)], []))
              for k, b in enumerate(spec.boxes)]
    found += [(("cylinders", k), ([], [(c.center[0], c.center[1], c.radius)]))
              for k, c in enumerate(spec.cylinders)]
    found += [(("doors", k), ([segment_polygon(d.start, d.end, d.thickness)], []))
              for k, d in enumerate(spec.doors) if not d.open]
    return found


def _map_rectangles(root: YMap, spec: MapSpec, base: Path, allow_outside: bool) -> int:
    """Check the map image (confined, regular, small, decodable); bound its rectangles.

    Returns:
        An upper bound of the number of rectangles the map adds.

    Raises:
        DiagnosticError: at `map.image`, saying what is wrong with it.
    """
    image = base / spec.image
    problem = None
    if not allow_outside and not _inside(image, base):
        problem = "lies outside the world file's folder"
    else:
        try:
            return occupied_runs(load_occupancy(image, spec.threshold))
        except ValueError as error:
            problem = str(error)
    raise DiagnosticError([locate(root, ("map", "image")).diagnostic(
        "E106", f"cannot use map image `{spec.image}`: {problem}")])


def _inside(path: Path, folder: Path) -> bool:
    """Whether `path`, with every link resolved, lies in the tree of `folder`."""
    try:
        return path.resolve().is_relative_to(folder.resolve())
    except (OSError, RuntimeError, ValueError):
        return False


def load_world(path: Path | str, *, allow_outside: bool = False) -> WorldSpec:
    """Read and validate the world file at `path`.

    Args:
        path: the world file.
        allow_outside: accept a map image outside the world file's folder tree.

    Raises:
        DiagnosticError: on an unreadable file or any validation problem.
    """
    path = Path(path)
    return validate(read_file(path, str(path)), str(path.parent), allow_outside=allow_outside)


__all__ = ["MAX_MAP_PIXELS", "MAX_OBSTACLES", "WorldSpec", "load_world", "occupancy_boxes",
           "validate"]
