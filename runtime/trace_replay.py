"""A recorded MCAP trace as the live monitor's session: the same page, scrubbing a finished run.

`load_replay(path)` reads a trace of `ib2c sim` or `ib2c run` (`ib2c.runtime.mcap_trace`): the
network from the file its metadata names when that file still has the recorded sha256, else
from the attached copy; the world from the `/ib2c/world` scene (cubes back to rectangles,
cylinders to circles, the goal discs to goals and their tolerance); the frames from
`/ib2c/behaviours`, `/ib2c/outputs`, `/ib2c/pose` and the laser scans, one every 1/25 s of the
run's time (every second cycle at dt = 20 ms) and the last cycle. A `ReplaySession` serves
them like a live session's history and refuses every command.
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

from mcap.reader import make_reader

from ib2c.designer.ir import NetworkIR
from ib2c.designer.resolve import build
from ib2c.runtime.monitor_session import DISPLAY_RATE, CommandRefused
from ib2c.runtime.world_geometry import box_polygon


class ReplayError(ValueError):
    """A file that is not a trace the monitor can replay."""


def _heading(rotation: dict) -> float:
    return 2.0 * math.atan2(rotation["z"], rotation["w"])


def world_from_scene(scene: dict | None) -> dict:
    """The monitor's world (`ib2c.runtime.monitor_description.world_description`) of a scene."""
    world: dict = {"polygons": [], "circles": [], "goals": [], "tolerance": 0.0}
    for entity in (scene or {}).get("entities", []):
        if entity["id"] == "obstacles":
            for cube in entity["cubes"]:
                position, size = cube["pose"]["position"], cube["size"]
                world["polygons"].append(box_polygon(
                    (position["x"], position["y"]), (size["x"], size["y"]),
                    _heading(cube["pose"]["orientation"])).tolist())
            world["circles"] = [[c["pose"]["position"]["x"], c["pose"]["position"]["y"],
                                 0.5 * c["size"]["x"]] for c in entity["cylinders"]]
        elif entity["id"] == "goals":
            world["goals"] = [[c["pose"]["position"]["x"], c["pose"]["position"]["y"]]
                              for c in entity["cylinders"]]
            if entity["cylinders"]:
                world["tolerance"] = 0.5 * entity["cylinders"][0]["size"]["x"]
    return world


def _network(metadata: dict[str, str], attachments: dict[str, bytes]) -> NetworkIR:
    """The recorded network: its file if unchanged, else the attached copy."""
    recorded = metadata.get("network", "")
    digest = metadata.get("network_sha256", "")
    path = Path(recorded) if recorded else None
    if path is not None and path.is_file() and \
            hashlib.sha256(path.read_bytes()).hexdigest() == digest:
        result = build(path)
    else:
        name = path.name if path is not None else "network.yaml"
        if name not in attachments:
            raise ReplayError("the trace names no network file that still exists and has none "
                              "attached")
        with tempfile.TemporaryDirectory() as folder:
            copy = Path(folder) / name
            copy.write_bytes(attachments[name])
            result = build(copy)
    if result.ir is None:
        raise ReplayError(f"the recorded network `{recorded}` does not build")
    return result.ir


def _value(message: dict, column: str) -> float | None:
    """An output column (`v`, `wheels[1]`) of an `/ib2c/outputs` message."""
    name, bracket, rest = column.partition("[")
    value = message.get(name)
    return value[int(rest[:-1])] if bracket and isinstance(value, list) else value


@dataclass
class Replay:
    """What a trace holds for the monitor."""

    ir: NetworkIR
    world: dict
    reach: float
    frames: list[dict]


MAGIC = b"\x89MCAP0\r\n"  # an MCAP file begins and ends with it


def _refuse_cut_short(stream: BinaryIO) -> None:
    """An MCAP file that begins but does not end like one was cut off while it was written."""
    head = stream.read(len(MAGIC))
    size = stream.seek(0, io.SEEK_END)
    stream.seek(max(0, size - len(MAGIC)))
    tail = stream.read()
    stream.seek(0)
    if head == MAGIC and tail != MAGIC:
        raise ReplayError(f"the trace is cut short ({size} bytes, without the end an MCAP file "
                          "has): the run that wrote it did not finish; run it again")


def load_replay(path: Path | str, display_rate: float = DISPLAY_RATE) -> Replay:
    """Read a trace (see the module docstring).

    Raises:
        ReplayError: when the file is not such a trace.
        OSError: when it cannot be read.
    """
    with open(path, "rb") as stream:
        _refuse_cut_short(stream)
        try:
            metadata = next((m.metadata for m in make_reader(stream).iter_metadata()
                             if m.name == "ib2c"), {})
            stream.seek(0)
            attachments = {a.name: a.data for a in make_reader(stream).iter_attachments()}
            stream.seek(0)
            messages = [(channel.topic, json.loads(message.data)) for _, channel, message
                        in make_reader(stream).iter_messages(log_time_order=True)]
        except Exception as error:  # noqa: BLE001 - the reader's errors have no common base
            raise ReplayError(f"not an MCAP trace: {error}") from error
    if not metadata:
        raise ReplayError("the trace has no `ib2c` metadata record (written before ib2c "
                          "recorded it)")
    ir = _network(metadata, attachments)
    scene = next((m for topic, m in messages if topic == "/ib2c/world"), None)
    mounts = {t["child_frame_id"]: _heading(t["rotation"]) for topic, m in messages
              if topic == "/ib2c/tf_static" for t in m["transforms"]}
    behaviours = list(ir.behaviours)
    outputs = ir.output_columns()
    records: dict[int, dict] = {}
    scan: dict | None = None
    for topic, message in messages:
        if topic.startswith("/ib2c/scan/"):
            sensor = topic.rsplit("/", 1)[1]
            yaw = mounts.get(sensor, 0.0)
            scan = {"sensor": sensor, "first": message["start_angle"] + yaw,
                    "last": message["end_angle"] + yaw, "ranges": message["ranges"]}
        elif topic in ("/ib2c/behaviours", "/ib2c/outputs", "/ib2c/pose"):
            entry = records.setdefault(message["cycle"], {"time": message["time"]})
            entry[topic] = message
            entry["scan"] = scan
    frames: list[dict] = []
    cycles = sorted(records)
    every = max(1, round(1.0 / (display_rate * ir.dt)))  # cycles per frame
    for cycle in cycles:
        if cycle % every and cycle != cycles[-1]:
            continue
        entry = records[cycle]
        meta, pose = entry.get("/ib2c/behaviours", {}), entry.get("/ib2c/pose", {})
        values = [meta.get(b.name, {}) for b in behaviours]
        frame = {"type": "frame", "cycle": cycle, "time": entry["time"],
                 "pose": [pose.get("x", 0.0), pose.get("y", 0.0), pose.get("theta", 0.0)],
                 "meta": [[v.get("iota"), v.get("activity"), v.get("target_rating")]
                          for v in values],
                 "derived": [[v.get("derived", {}).get(d) for d in b.derived_names]
                             for v, b in zip(values, behaviours, strict=True)],
                 "outputs": {c: _value(entry.get("/ib2c/outputs", {}), c) for c in outputs},
                 "paused": True}
        if entry["scan"] is not None:
            frame["scan"] = entry["scan"]
        frames.append(frame)
    reach = float(metadata.get("body_reach") or 0.2)
    return Replay(ir, world_from_scene(scene), reach, frames)


class ReplaySession:
    """A recorded run served as a session: its frames as the history, no commands.

    Args:
        replay: the trace's contents.
    """

    def __init__(self, replay: Replay) -> None:
        self.replay = replay

    def frames(self) -> list[dict]:
        """Every frame of the trace."""
        return self.replay.frames

    def status(self) -> dict:
        """A finished run that cannot be paused, every behaviour as it was recorded."""
        ir = self.replay.ir
        return {"type": "status", "paused": True, "finished": True, "pausable": False,
                "cycle": self.replay.frames[-1]["cycle"] if self.replay.frames else -1,
                "stopped_at": None, "modes": {b.name: "auto" for b in ir.behaviours},
                "breakpoints": [], "params": {p.key: p.value if math.isfinite(p.value)
                                              else None for p in ir.params}}

    def submit(self, command: dict) -> None:
        """Refuse: a recorded run takes no commands."""
        raise CommandRefused("a recorded trace takes no commands")
