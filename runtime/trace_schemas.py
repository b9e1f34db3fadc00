"""JSON schemas of ib2c's own MCAP channels, with a named field for every signal.

A plot panel offers the fields a channel's schema names, so `/ib2c/behaviours` has one object
per behaviour (`/ib2c/behaviours.approach_goal.activity`), `/ib2c/inputs` and
`/ib2c/outputs` one field per port (a vector as an array), `/ib2c/readings` one per reading.
Every message also carries its `cycle` and simulated `time` [s]. A value that is not finite is
written as null (JSON has no NaN), so every number field also allows null. Like the Foxglove
schemas (`ib2c.runtime.foxglove_messages`) every field is required and no other is allowed.

>>> schema = behaviours_schema([("stop", ["rest"])])
>>> schema["properties"]["stop"]["required"]
['iota', 'activity', 'target_rating', 'derived']
>>> schema["properties"]["stop"]["properties"]["derived"]["required"]
['rest']
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

VALUE = {"type": ["number", "null"]}
VECTOR = {"type": "array", "items": VALUE}


def _record(title: str, fields: dict[str, Any]) -> dict[str, Any]:
    """An ib2c record schema: `cycle`, `time` [s] and `fields`, all required, none besides."""
    properties = {"cycle": {"type": "integer", "minimum": 0}, "time": {"type": "number"},
                  **fields}
    return {"title": title, "type": "object", "properties": properties,
            "required": list(properties), "additionalProperties": False}


def _fields(names: Iterable[str]) -> dict[str, Any]:
    """Fields that each hold a value (an object without further fields)."""
    properties = {name: VALUE for name in names}
    return {"type": "object", "properties": properties, "required": list(properties),
            "additionalProperties": False}


def signals_schema(title: str, grouping: Sequence[tuple[str, list[int] | int]]) -> dict:
    """Inputs or outputs: a value per port, an array per vector port (`_grouping` of a row)."""
    return _record(title, {name: VECTOR if isinstance(index, list) else VALUE
                           for name, index in grouping})


def behaviours_schema(behaviours: Sequence[tuple[str, Sequence[str]]]) -> dict:
    """Per behaviour ι, a, r and its derived activities by name."""
    meta = {name: {"type": "object",
                   "properties": {"iota": VALUE, "activity": VALUE, "target_rating": VALUE,
                                  "derived": _fields(derived)},
                   "required": ["iota", "activity", "target_rating", "derived"],
                   "additionalProperties": False}
            for name, derived in behaviours}
    return _record("ib2c.Behaviours", meta)


def readings_schema(readings: Sequence[str]) -> dict:
    """Every scalar reading of the robot by name."""
    return _record("ib2c.Readings", {name: VALUE for name in readings})


_PLANAR = {"type": "object", "properties": {"x": VALUE, "y": VALUE, "theta": VALUE},
           "required": ["x", "y", "theta"], "additionalProperties": False}


def pose_schema(estimate: bool, compared: Sequence[str]) -> dict:
    """The true pose, the body command and, when the run has them, the controller's estimates.

    Args:
        estimate: whether the controller has a pose estimate (field `estimate`).
        compared: the further estimates compared with it (field `compared`, by module).
    """
    fields: dict[str, Any] = {name: {"type": "number"}
                              for name in ("x", "y", "theta", "vx", "vy", "omega")}
    if estimate:
        fields["estimate"] = _PLANAR
    if compared:
        fields["compared"] = {"type": "object", "properties": {n: _PLANAR for n in compared},
                              "additionalProperties": False}
    schema = _record("ib2c.Pose", fields)
    schema["required"] = [n for n in schema["required"] if n not in ("estimate", "compared")]
    return schema


PLAN_SCHEMA = {"title": "ib2c.Plan", "type": "object",
               "properties": {"time": {"type": "number"}, "length": {"type": "number"},
                              "points": {"type": "array", "items": {
                                  "type": "array", "items": VALUE,
                                  "minItems": 2, "maxItems": 2}}},
               "required": ["time", "length", "points"], "additionalProperties": False}
"""A planner's waypoints (x [m], y [m]) and the path's length [m]."""
