"""Writing a simulation run: MCAP for Foxglove, CSV exports in the format of spec §5.1.

`write_run(result, directory)` writes

- `trace.mcap`: JSON-encoded channels, log times from the simulated clock —
  `/ib2c/inputs` (every network input), `/ib2c/outputs` (every network output),
  `/ib2c/behaviours` (per behaviour `iota`, `activity`, `target_rating`, `derived`),
  `/ib2c/readings` (every reading), `/ib2c/pose` (x, y, theta, commanded vx, vy, omega) and
  `/ib2c/scan/SENSOR` (`foxglove.LaserScan`) for every laser;
- `trace.csv`: the output trace of spec §5.1 (`cycle`, outputs, ι, a, r, derived activities);
- `inputs.csv`: the input trace (spec §5.1), so `ib2c trace NET --inputs inputs.csv` replays
  the run's controller exactly;
- `trajectory.csv`: cycle, time, pose and body command.

Nothing written depends on wall time, so the same run gives the same bytes.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from mcap.writer import CompressionType, Writer

from ib2c.runtime.simulation import SimulationResult

_OBJECT = {"type": "object"}
_LASER_SCAN = {
    "type": "object", "title": "foxglove.LaserScan",
    "properties": {
        "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"},
                                                       "nsec": {"type": "integer"}}},
        "frame_id": {"type": "string"},
        "pose": {"type": "object"},
        "start_angle": {"type": "number"}, "end_angle": {"type": "number"},
        "ranges": {"type": "array", "items": {"type": "number"}},
        "intensities": {"type": "array", "items": {"type": "number"}},
    },
}


def _number(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def _nanoseconds(time: float) -> int:
    return int(round(time * 1e9))


def behaviour_names(columns: tuple[str, ...]) -> list[str]:
    """Behaviour names in trace order, from the `B.iota` columns.

    >>> behaviour_names(("cycle", "v", "stop.iota", "stop.activity", "g.a.iota"))
    ['stop', 'g.a']
    """
    return [c[: -len(".iota")] for c in columns if c.endswith(".iota")]


def write_mcap(result: SimulationResult, path: Path) -> None:
    """The run as an MCAP file (see the module docstring)."""
    columns = result.trace_columns[1:]
    behaviours = behaviour_names(result.trace_columns)
    outputs = [c for c in columns if not any(c.startswith(b + ".") for b in behaviours)]
    with open(path, "wb") as stream:
        writer = Writer(stream, compression=CompressionType.ZSTD)
        writer.start(profile="", library="ib2c")
        schema = writer.register_schema("ib2c.Record", "jsonschema",
                                        json.dumps(_OBJECT).encode())
        scan_schema = writer.register_schema("foxglove.LaserScan", "jsonschema",
                                             json.dumps(_LASER_SCAN).encode())
        channel = {topic: writer.register_channel(topic, "json", schema) for topic in (
            "/ib2c/inputs", "/ib2c/outputs", "/ib2c/behaviours", "/ib2c/readings", "/ib2c/pose")}
        scans = {}
        for cycle, (time, x, y, heading) in enumerate(result.pose):
            stamp = _nanoseconds(time)
            row = dict(zip(columns, result.trace[cycle], strict=True))
            meta = {}
            for b in behaviours:
                entry = {m: _number(row[f"{b}.{m}"]) for m in ("iota", "activity",
                                                                "target_rating")}
                entry["derived"] = {c[len(b) + 9:]: _number(row[c]) for c in columns
                                    if c.startswith(f"{b}.derived.")}
                meta[b] = entry
            vx, vy, omega = result.commands[cycle]
            messages = {
                "/ib2c/inputs": {n: _number(v) for n, v in zip(
                    result.input_names, result.inputs[cycle], strict=True)},
                "/ib2c/outputs": {n: _number(row[n]) for n in outputs},
                "/ib2c/behaviours": meta,
                "/ib2c/readings": {n: _number(v) for n, v in zip(
                    result.readings, result.reading_rows[cycle], strict=True)},
                "/ib2c/pose": {"x": x, "y": y, "theta": heading, "vx": vx, "vy": vy,
                               "omega": omega},
            }
            for topic, message in messages.items():
                message = {"cycle": cycle, "time": time, **message}
                writer.add_message(channel[topic], stamp, json.dumps(message).encode(), stamp,
                                   sequence=cycle)
        for time, sensor, ranges in result.scans:
            if sensor not in scans:
                scans[sensor] = writer.register_channel(f"/ib2c/scan/{sensor}", "json",
                                                        scan_schema)
            stamp = _nanoseconds(time)
            count = len(ranges)
            first, last = result.scan_angles.get(sensor, (-0.5 * math.pi, 0.5 * math.pi))
            message = {"timestamp": {"sec": stamp // 10**9, "nsec": stamp % 10**9},
                       "frame_id": sensor,
                       "pose": {"position": {"x": 0.0, "y": 0.0, "z": 0.0},
                                "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
                       "start_angle": first, "end_angle": last,
                       "ranges": [float(r) for r in ranges], "intensities": [0.0] * count}
            writer.add_message(scans[sensor], stamp, json.dumps(message).encode(), stamp)
        writer.finish()


def write_csv(result: SimulationResult, directory: Path) -> None:
    """`trace.csv`, `inputs.csv` and `trajectory.csv` (see the module docstring)."""
    with open(directory / "trace.csv", "w", encoding="utf-8", newline="") as stream:
        stream.write(",".join(result.trace_columns) + "\n")
        for cycle, row in enumerate(result.trace):
            stream.write(f"{cycle}," + ",".join(repr(float(v)) for v in row) + "\n")
    with open(directory / "inputs.csv", "w", encoding="utf-8", newline="") as stream:
        stream.write(",".join(result.input_names) + "\n")
        for row in result.inputs:
            stream.write(",".join(repr(float(v)) for v in row) + "\n")
    with open(directory / "trajectory.csv", "w", encoding="utf-8", newline="") as stream:
        stream.write("cycle,time,x,y,theta,vx,vy,omega\n")
        for cycle, (pose, command) in enumerate(zip(result.pose, result.commands, strict=True)):
            stream.write(f"{cycle}," + ",".join(repr(float(v)) for v in (*pose, *command))
                         + "\n")


def write_run(result: SimulationResult, directory: Path | str) -> list[Path]:
    """Write the MCAP file and the CSV exports into `directory`; return the paths."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    write_mcap(result, directory / "trace.mcap")
    write_csv(result, directory)
    return [directory / name for name in ("trace.mcap", "trace.csv", "inputs.csv",
                                          "trajectory.csv")]
