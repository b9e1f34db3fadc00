"""Foxglove's well-known message types, as JSON schemas and as message builders.

Foxglove draws a channel in its 3-D panel when the channel's schema is named after one of its
types (`foxglove.PoseInFrame`, `foxglove.FrameTransform`, …) and the messages have that type's
fields. The schemas below are those of Foxglove's published JSON schemas, reduced to the
fields ib2c writes, every field required and no other allowed, so that validating a message
against its schema catches a misspelt or missing field. Poses are planar: a position (x, y, 0)
and a rotation about z, as a unit quaternion.

>>> pose(1.0, 2.0, math.pi)["orientation"]["z"]
1.0
>>> timestamp(1_500_000_001)
{'sec': 1, 'nsec': 500000001}
"""

from __future__ import annotations

import math
from typing import Any

SIM_EPOCH_NS = 946_684_800 * 10**9
"""Log time of simulated time 0: 2000-01-01T00:00:00Z [ns]. A fixed epoch keeps a simulated
run's file a pure function of its inputs while giving Foxglove a date it can show."""


def _object(properties: dict[str, Any], title: str | None = None) -> dict[str, Any]:
    """A JSON schema of an object with exactly these fields, all required."""
    schema: dict[str, Any] = {"type": "object", "properties": properties,
                              "required": list(properties), "additionalProperties": False}
    if title is not None:
        schema = {"title": title, **schema}
    return schema


NUMBER = {"type": "number"}
NUMBERS = {"type": "array", "items": NUMBER}
STRING = {"type": "string"}
INTEGER = {"type": "integer"}
BOOLEAN = {"type": "boolean"}
TIME = _object({"sec": {"type": "integer", "minimum": 0},
                "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}})
VECTOR3 = _object({"x": NUMBER, "y": NUMBER, "z": NUMBER})
QUATERNION = _object({"x": NUMBER, "y": NUMBER, "z": NUMBER, "w": NUMBER})
POSE = _object({"position": VECTOR3, "orientation": QUATERNION})
COLOR = _object({"r": NUMBER, "g": NUMBER, "b": NUMBER, "a": NUMBER})

POSE_IN_FRAME = _object({"timestamp": TIME, "frame_id": STRING, "pose": POSE},
                        "foxglove.PoseInFrame")
FRAME_TRANSFORM = _object({"timestamp": TIME, "parent_frame_id": STRING,
                           "child_frame_id": STRING, "translation": VECTOR3,
                           "rotation": QUATERNION}, "foxglove.FrameTransform")
FRAME_TRANSFORMS = _object({"transforms": {"type": "array", "items": FRAME_TRANSFORM}},
                           "foxglove.FrameTransforms")
LASER_SCAN = _object({"timestamp": TIME, "frame_id": STRING, "pose": POSE,
                      "start_angle": NUMBER, "end_angle": NUMBER,
                      "ranges": NUMBERS, "intensities": NUMBERS}, "foxglove.LaserScan")
GRID = _object({
    "timestamp": TIME, "frame_id": STRING, "pose": POSE, "column_count": INTEGER,
    "cell_size": _object({"x": NUMBER, "y": NUMBER}), "row_stride": INTEGER,
    "cell_stride": INTEGER,
    "fields": {"type": "array", "items": _object({"name": STRING, "offset": INTEGER,
                                                  "type": INTEGER})},
    "data": {"type": "string", "contentEncoding": "base64"},
}, "foxglove.Grid")

_CUBE = _object({"pose": POSE, "size": VECTOR3, "color": COLOR})
_CYLINDER = _object({"pose": POSE, "size": VECTOR3, "bottom_scale": NUMBER,
                     "top_scale": NUMBER, "color": COLOR})
_TEXT = _object({"pose": POSE, "billboard": BOOLEAN, "font_size": NUMBER,
                 "scale_invariant": BOOLEAN, "color": COLOR, "text": STRING})
_LINE = _object({"type": INTEGER, "pose": POSE, "thickness": NUMBER, "scale_invariant": BOOLEAN,
                 "points": {"type": "array", "items": VECTOR3}, "color": COLOR,
                 "colors": {"type": "array", "items": COLOR},
                 "indices": {"type": "array", "items": INTEGER}})
_EMPTY = {"type": "array", "maxItems": 0}
SCENE_ENTITY = _object({
    "timestamp": TIME, "frame_id": STRING, "id": STRING, "lifetime": TIME,
    "frame_locked": BOOLEAN, "metadata": {"type": "array", "items": _object(
        {"key": STRING, "value": STRING})},
    "arrows": _EMPTY, "cubes": {"type": "array", "items": _CUBE},
    "spheres": {"type": "array", "items": _CUBE},
    "cylinders": {"type": "array", "items": _CYLINDER},
    "lines": {"type": "array", "items": _LINE}, "triangles": _EMPTY,
    "texts": {"type": "array", "items": _TEXT}, "models": _EMPTY})
SCENE_UPDATE = _object({"deletions": _EMPTY,
                        "entities": {"type": "array", "items": SCENE_ENTITY}},
                       "foxglove.SceneUpdate")

SCHEMAS = {s["title"]: s for s in (POSE_IN_FRAME, FRAME_TRANSFORM, FRAME_TRANSFORMS,
                                   LASER_SCAN, GRID, SCENE_UPDATE)}
"""Every schema of this module by its Foxglove name."""

LINE_STRIP = 0
"""`foxglove.LineType.LINE_STRIP`."""


def timestamp(nanoseconds: int) -> dict[str, int]:
    """A `foxglove` time of a log time [ns]."""
    return time_of(*seconds(nanoseconds))


def seconds(nanoseconds: int) -> tuple[int, int]:
    """The whole seconds of a log time [ns] and the nanoseconds beyond them."""
    return nanoseconds // 10**9, nanoseconds % 10**9


def time_of(sec: object, nsec: object) -> dict:
    """A `foxglove` time of its parts (integers, or a template's marks)."""
    return {"sec": sec, "nsec": nsec}


def half_turn(heading: float) -> tuple[float, float]:
    """The z and w parts of the unit quaternion of a rotation by `heading` about z [rad]."""
    return math.sin(0.5 * heading), math.cos(0.5 * heading)


def rotation(heading: float) -> dict[str, float]:
    """The unit quaternion of a rotation by `heading` about z [rad]."""
    return quaternion(*half_turn(heading))


def quaternion(z: object, w: object) -> dict:
    """A unit quaternion about z of its z and w parts (numbers, or a template's marks)."""
    return {"x": 0.0, "y": 0.0, "z": z, "w": w}


def pose(x: float, y: float, heading: float, z: float = 0.0) -> dict[str, dict[str, float]]:
    """A `foxglove.Pose` of a planar pose (x [m], y [m], heading [rad]) at height `z` [m]."""
    return pose_of(x, y, rotation(heading), z)


def pose_of(x: object, y: object, turn: dict, z: float = 0.0) -> dict:
    """`pose` of its parts: the position, a `quaternion` (numbers, or a template's marks)."""
    return {"position": {"x": x, "y": y, "z": z}, "orientation": turn}


IDENTITY = pose(0.0, 0.0, 0.0)


def pose_in_frame(stamp: int, frame: str, x: float, y: float, heading: float) -> dict:
    """A `foxglove.PoseInFrame` message at log time `stamp` [ns]."""
    return placed_in_frame(timestamp(stamp), frame, x, y, rotation(heading))


def placed_in_frame(time: dict, frame: str, x: object, y: object, turn: dict) -> dict:
    """`pose_in_frame` of its parts: a `time_of`, the position, a `quaternion` (or marks)."""
    return {"timestamp": time, "frame_id": frame, "pose": pose_of(x, y, turn)}


def frame_transform(stamp: int, parent: str, child: str, x: float, y: float,
                    heading: float) -> dict:
    """A `foxglove.FrameTransform`: where frame `child` sits in frame `parent`."""
    return transform_of(timestamp(stamp), parent, child, x, y, rotation(heading))


def transform_of(time: dict, parent: str, child: str, x: object, y: object, turn: dict
                 ) -> dict:
    """`frame_transform` of its parts: a `time_of`, the translation, a `quaternion` (or marks)."""
    return {"timestamp": time, "parent_frame_id": parent, "child_frame_id": child,
            "translation": {"x": x, "y": y, "z": 0.0}, "rotation": turn}


def laser_scan(stamp: int, frame: str, first: float, last: float,
               ranges: list[float]) -> dict:
    """A `foxglove.LaserScan` in the sensor's own frame, beams from `first` to `last` [rad]."""
    return scan_of(timestamp(stamp), frame, first, last, ranges)


def scan_of(time: dict, frame: str, first: object, last: object, ranges: list) -> dict:
    """`laser_scan` of its parts: a `time_of`, the angles, the ranges (numbers or marks)."""
    return {"timestamp": time, "frame_id": frame, "pose": IDENTITY,
            "start_angle": first, "end_angle": last,
            "ranges": ranges, "intensities": [0.0] * len(ranges)}


def color(red: float, green: float, blue: float, alpha: float = 1.0) -> dict[str, float]:
    """A `foxglove.Color`, every channel in [0, 1]."""
    return {"r": red, "g": green, "b": blue, "a": alpha}


def scene_entity(stamp: int, frame: str, identifier: str, **primitives: list[dict]) -> dict:
    """A `foxglove.SceneEntity` that lives for ever, with the primitives given by kind."""
    entity = {"timestamp": timestamp(stamp), "frame_id": frame, "id": identifier,
              "lifetime": timestamp(0), "frame_locked": False, "metadata": []}
    for kind in ("arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts",
                 "models"):
        entity[kind] = primitives.pop(kind, [])
    if primitives:
        raise ValueError(f"not primitives of a scene entity: {', '.join(primitives)}")
    return entity
