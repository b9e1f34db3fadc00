"""The JSON Schemas of the description files, each with an `$id`, for editors and validators.

Above the designer and the runtime: network and robot files are the designer's, world and
sweep files the runtime's.

`ib2c schema --kind KIND` prints them; `schemas/` in the source tree holds the published copies
that a `# yaml-language-server: $schema=…` line in a file points at (docs/language.md).

>>> sorted(SCHEMA_IDS), schema("robot")["$id"]
(['network', 'robot', 'sweep', 'world'], 'urn:ib2c:schema:robot:1')
"""

from __future__ import annotations

DRAFT = "https://json-schema.org/draft/2020-12/schema"
SCHEMA_IDS = {kind: f"urn:ib2c:schema:{kind}:1" for kind in ("network", "robot", "world",
                                                              "sweep")}


def schema(kind: str) -> dict:
    """The schema of a network, robot, world or sweep file (format version 1)."""
    if kind == "network":
        from ib2c.designer.language import json_schema

        body = json_schema()
    elif kind == "robot":
        from ib2c.designer.robot_description import RobotSpec

        body = RobotSpec.model_json_schema(by_alias=True)
    elif kind == "world":
        from ib2c.runtime.world_description import WorldSpec

        body = WorldSpec.model_json_schema(by_alias=True)
    elif kind == "sweep":
        from ib2c.runtime.sweep_description import SweepSpec

        body = SweepSpec.model_json_schema(by_alias=True)
    else:
        raise ValueError(f"no schema of {kind!r} files; there are {', '.join(SCHEMA_IDS)}")
    return {**body, "$schema": DRAFT, "$id": SCHEMA_IDS[kind], "title": f"ib2c {kind}"}
