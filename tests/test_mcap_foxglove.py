"""The simulated MCAP trace as Foxglove reads it: every message valid under its channel's schema.

The flagship runs for two seconds in two_rooms; the file is read back with the `mcap` reader and
every message is validated against the JSON schema its channel names. The values are compared
with the CSV exports of the same run, the robot file and the world file, read independently.
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
from datetime import UTC, datetime
from pathlib import Path

import jsonschema
import pytest
from mcap.reader import make_reader
from ruamel.yaml import YAML

from ib2c.cli.main import main

NETWORK = Path("examples/05_flagship_explorer/network.yaml")
WORLD = Path("examples/worlds/two_rooms.yaml")
ROBOT = Path("examples/robots/diff_explorer.yaml")
SEED = 5


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """The trace's schemas by channel, its messages, metadata, attachments and the CSV rows."""
    directory = tmp_path_factory.mktemp("flagship")
    assert main(["sim", str(NETWORK), "--world", str(WORLD), "--seconds", "2", "--seed",
                 str(SEED), "--no-plots", "-o", str(directory)]) == 0
    with open(directory / "trace.mcap", "rb") as stream:
        reader = make_reader(stream)
        messages = [(channel.topic, schema, message.log_time, json.loads(message.data))
                    for schema, channel, message in reader.iter_messages()]
        stream.seek(0)
        metadata = {m.name: m.metadata for m in make_reader(stream).iter_metadata()}
        stream.seek(0)
        attachments = list(make_reader(stream).iter_attachments())
    with open(directory / "trajectory.csv", encoding="utf-8") as stream:
        trajectory = list(csv.DictReader(stream))
    with open(directory / "trace.csv", encoding="utf-8") as stream:
        trace = list(csv.DictReader(stream))
    return messages, metadata, attachments, trajectory, trace


def _by_topic(messages, topic):
    return [(stamp, data) for name, _, stamp, data in messages if name == topic]


def _objects(schema):
    """Every sub-schema of type object."""
    if isinstance(schema, dict):
        if schema.get("type") == "object":
            yield schema
        for value in schema.values():
            yield from _objects(value)
    elif isinstance(schema, list):
        for value in schema:
            yield from _objects(value)


def test_every_message_is_valid_under_its_channels_schema(run):
    messages = run[0]
    validators = {}
    for topic, schema, _, data in messages:
        assert schema.encoding == "jsonschema", topic
        if schema.id not in validators:
            document = json.loads(schema.data)
            jsonschema.Draft202012Validator.check_schema(document)
            assert document["title"] == schema.name
            # named fields everywhere: no object schema that lets anything through
            assert all("properties" in o and o.get("additionalProperties") is False
                       for o in _objects(document)), schema.name
            validators[schema.id] = jsonschema.Draft202012Validator(document)
        validators[schema.id].validate(data)
    names = {schema.name for _, schema, _, _ in messages}
    assert {"foxglove.PoseInFrame", "foxglove.FrameTransform", "foxglove.FrameTransforms",
            "foxglove.LaserScan", "foxglove.SceneUpdate", "ib2c.Behaviours", "ib2c.Inputs",
            "ib2c.Outputs", "ib2c.Readings", "ib2c.Pose"} <= names


def test_a_misspelt_field_fails_validation(run):
    messages = run[0]
    _, schema, _, data = next(m for m in messages if m[0] == "/ib2c/robot")
    validator = jsonschema.Draft202012Validator(json.loads(schema.data))
    wrong = {**data, "frame": data["frame_id"]}
    del wrong["frame_id"]
    with pytest.raises(jsonschema.ValidationError):
        validator.validate(wrong)


def test_behaviour_signals_are_named_fields_with_the_traced_values(run):
    messages, _, _, _, trace = run
    behaviours = _by_topic(messages, "/ib2c/behaviours")
    assert len(behaviours) == len(trace)
    names = [c[:-len(".activity")] for c in trace[0] if c.endswith(".activity")]
    assert "approach_goal" in names
    for (_, message), row in zip(behaviours, trace, strict=True):
        assert message["cycle"] == int(row["cycle"])
        for name in names:
            for field in ("iota", "activity", "target_rating"):
                value = float(row[f"{name}.{field}"])
                assert message[name][field] == (value if math.isfinite(value) else None)


def test_simulated_time_is_offset_from_a_fixed_epoch(run):
    messages, _, _, trajectory, _ = run
    epoch = int(datetime(2000, 1, 1, tzinfo=UTC).timestamp()) * 10**9  # [ns]
    poses = _by_topic(messages, "/ib2c/robot")
    assert len(poses) == len(trajectory)
    for (stamp, message), row in zip(poses, trajectory, strict=True):
        assert stamp == epoch + round(float(row["time"]) * 1e9)
        assert message["timestamp"] == {"sec": stamp // 10**9, "nsec": stamp % 10**9}
    assert all(stamp >= epoch for _, _, stamp, _ in messages)


def test_frames_put_the_robot_in_the_world_and_the_sensors_on_the_robot(run):
    messages, _, _, trajectory, _ = run
    transforms = _by_topic(messages, "/ib2c/tf")
    assert len(transforms) == len(trajectory)
    for (_, message), row in zip(transforms, trajectory, strict=True):
        assert (message["parent_frame_id"], message["child_frame_id"]) == ("world", "base")
        assert message["translation"]["x"] == float(row["x"])
        assert message["translation"]["y"] == float(row["y"])
        rotation = message["rotation"]
        heading = 2.0 * math.atan2(rotation["z"], rotation["w"])
        assert abs(math.remainder(heading - float(row["theta"]), 2 * math.pi)) < 1e-12
    robot = YAML(typ="safe").load(ROBOT.read_text())
    (_, static), = _by_topic(messages, "/ib2c/tf_static")
    mounts = {t["child_frame_id"]: t for t in static["transforms"]}
    assert set(mounts) == set(robot["sensors"])
    assert {t["parent_frame_id"] for t in static["transforms"]} == {"base"}
    laser = robot["sensors"]["laser"]
    assert mounts["laser"]["translation"]["x"] == laser["pose"][0]
    scans = _by_topic(messages, "/ib2c/scan/laser")
    assert len(scans) == 20  # 10 Hz for 2 s
    for _, scan in scans:
        assert scan["frame_id"] == "laser" and len(scan["ranges"]) == laser["beams"]
        assert math.isclose(scan["start_angle"], -0.5 * laser["field_of_view"])
        assert math.isclose(scan["end_angle"], 0.5 * laser["field_of_view"])


def test_the_world_is_one_scene_of_its_obstacles_and_goals(run):
    messages = run[0]
    world = YAML(typ="safe").load(WORLD.read_text())
    (_, scene), = _by_topic(messages, "/ib2c/world")
    entities = {e["id"]: e for e in scene["entities"]}
    closed = [d for d in world.get("doors", []) if not d.get("open", True)]
    assert len(entities["obstacles"]["cubes"]) == len(world["walls"]) + len(world["boxes"]) \
        + len(closed)
    assert [(c["pose"]["position"]["x"], c["size"]["x"] / 2)
            for c in entities["obstacles"]["cylinders"]] == \
        [(c["center"][0], c["radius"]) for c in world["cylinders"]]
    goals = entities["goals"]
    assert [(c["pose"]["position"]["x"], c["pose"]["position"]["y"])
            for c in goals["cylinders"]] == [tuple(g) for g in world["goals"]]
    assert [t["text"] for t in goals["texts"]] == [str(k + 1) for k in range(len(world["goals"]))]
    first_wall = next(c for c in entities["obstacles"]["cubes"])
    start, end = world["walls"][0]["from"], world["walls"][0]["to"]
    assert math.isclose(first_wall["size"]["x"], math.dist(start, end))


def test_metadata_and_attachment_name_the_run(run):
    _, metadata, attachments, _, _ = run
    record = metadata["ib2c"]
    content = NETWORK.read_bytes()
    assert record["network_sha256"] == hashlib.sha256(content).hexdigest()
    assert record["seed"] == str(SEED)
    assert record["robot"] == "diff_explorer" and record["world"] == "two_rooms"
    assert record["version.mcap"] and record["python"]
    (attachment,) = attachments
    assert attachment.name == NETWORK.name and attachment.data == content


def test_the_shipped_layout_names_channels_and_fields_the_trace_has(run):
    messages = run[0]
    schemas = {topic: json.loads(schema.data) for topic, schema, _, _ in messages}
    layout = json.loads(Path("examples/foxglove/ib2c_layout.json").read_text())
    panels = layout["configById"]
    scene_topics = {t for p in panels.values() for t in p.get("topics", {})}
    # the layout serves the mapping examples too: the flagship builds no map
    assert {t for t in scene_topics if not t.startswith("/ib2c/map/")} <= set(schemas)
    paths = [path["value"] for p in panels.values() for path in p.get("paths", [])]
    assert "/ib2c/behaviours.approach_goal.activity" in paths
    for path in paths:
        topic, *fields = path.split(".")
        schema = schemas[topic]
        for field in fields:
            schema = schema["properties"][field]
        assert schema["type"] == ["number", "null"], path
