"""Writing a simulation run: MCAP for Foxglove, CSV exports in the format of spec §5.1.

`write_run(result, directory)` writes

- `trace.mcap`: JSON-encoded channels, log times from the simulated clock —
  `/ib2c/inputs` (every network input), `/ib2c/outputs` (every network output),
  `/ib2c/behaviours` (per behaviour `iota`, `activity`, `target_rating`, `derived`),
  `/ib2c/readings` (every reading), `/ib2c/pose` (x, y, theta, commanded vx, vy, omega) and
  `/ib2c/scan/SENSOR` (`foxglove.LaserScan`) for every laser, `/ib2c/map/MODULE`
  (`foxglove.Grid`, `ib2c.runtime.maps`) for every map the controller builds, `/ib2c/plan/MODULE`
  (the waypoints and length of every plan, `ib2c.runtime.plans`) for every planner; the pose
  carries the controller's estimate and the others it is compared with (`compared`);
- `trace.csv`: the output trace of spec §5.1 (`cycle`, outputs, ι, a, r, derived activities);
- `inputs.csv`: the input trace (spec §5.1), so `ib2c trace NET --inputs inputs.csv` replays
  the run's controller exactly;
- `trajectory.csv`: cycle, time, pose and body command.

Nothing written depends on wall time, so the same run gives the same bytes. `LiveRunWriter`
writes the same files cycle by cycle while a run goes on (`ib2c run` on hardware), flushed
every cycle.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from mcap.writer import CompressionType, Writer

from ib2c.runtime.maps import GRID_SCHEMA, grid_message
from ib2c.runtime.plans import plan_length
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


class _Layout:
    """Where outputs, behaviour values and grouped inputs sit in a result's rows.

    Computed once per run, so writing a cycle indexes its rows instead of scanning names.

    Args:
        trace_columns: the output trace columns, `cycle` first.
        input_columns: the columns of the input rows (`laser[0]`, …).
    """

    def __init__(self, trace_columns: tuple[str, ...], input_columns: tuple[str, ...]) -> None:
        self.columns = trace_columns[1:]
        self.behaviours = behaviour_names(trace_columns)
        position = {c: k for k, c in enumerate(self.columns)}
        self.meta = [(b, position[f"{b}.iota"], position[f"{b}.activity"],
                      position[f"{b}.target_rating"],
                      [(c[len(b) + 9:], k) for k, c in enumerate(self.columns)
                       if c.startswith(f"{b}.derived.")]) for b in self.behaviours]
        outputs = [c for c in self.columns
                   if not any(c.startswith(b + ".") for b in self.behaviours)]
        self.outputs = _grouping([(c, position[c]) for c in outputs])
        self.inputs = _grouping([(c, k) for k, c in enumerate(input_columns)])


def _register(writer: Writer) -> tuple[dict[str, int], dict[str, int]]:
    """The record channels and the schemas of laser scans (`scan`) and maps (`map`)."""
    schema = writer.register_schema("ib2c.Record", "jsonschema", json.dumps(_OBJECT).encode())
    schemas = {"record": schema, "scan": writer.register_schema("foxglove.LaserScan", "jsonschema",
                                              json.dumps(_LASER_SCAN).encode()),
               "map": writer.register_schema("foxglove.Grid", "jsonschema",
                                             json.dumps(GRID_SCHEMA).encode())}
    channel = {topic: writer.register_channel(topic, "json", schema) for topic in (
        "/ib2c/inputs", "/ib2c/outputs", "/ib2c/behaviours", "/ib2c/readings", "/ib2c/pose")}
    return channel, schemas


class _Topics:
    """Channels registered on first use: one per laser and one per map."""

    def __init__(self, writer: Writer, schemas: dict[str, int]) -> None:
        self.writer = writer
        self.schemas = schemas
        self.channels: dict[str, int] = {}

    def channel(self, topic: str, kind: str) -> int:
        """The channel of `topic`, registered with the schema of `kind` the first time."""
        if topic not in self.channels:
            self.channels[topic] = self.writer.register_channel(topic, "json",
                                                                self.schemas[kind])
        return self.channels[topic]

    def write_extras(self, result: SimulationResult) -> None:
        """Every laser scan and map snapshot held in `result`."""
        for time, sensor, ranges in result.scans:
            _write_scan(self.writer, self.channel(f"/ib2c/scan/{sensor}", "scan"), result, time,
                        sensor, ranges)
        for name, snapshots in result.maps.items():
            channel = self.channel(f"/ib2c/map/{name}", "map")
            for time, image in snapshots:
                stamp = _nanoseconds(time)
                self.writer.add_message(channel, stamp,
                                        json.dumps(grid_message(image, time)).encode(), stamp)
        for name, plans in result.plans.items():
            channel = self.channel(f"/ib2c/plan/{name}", "record")
            for time, points in plans:
                stamp = _nanoseconds(time)
                message = {"time": time, "length": plan_length(points),
                           "points": [[_number(x), _number(y)] for x, y in points]}
                self.writer.add_message(channel, stamp, json.dumps(message).encode(), stamp)


def _write_cycle(writer: Writer, channel: dict[str, int], layout: _Layout,
                 result: SimulationResult, index: int, cycle: int) -> None:
    """The messages of the cycle stored at `index` of the result's lists."""
    time, x, y, heading = result.pose[index]
    stamp = _nanoseconds(time)
    row = result.trace[index]
    meta: dict[str, dict] = {
        b: {"iota": _number(row[iota]), "activity": _number(row[activity]),
            "target_rating": _number(row[rating]),
            "derived": {name: _number(row[k]) for name, k in derived}}
        for b, iota, activity, rating, derived in layout.meta}
    vx, vy, omega = result.commands[index]
    messages: dict[str, dict] = {
        "/ib2c/inputs": _grouped(layout.inputs, result.inputs[index]),
        "/ib2c/outputs": _grouped(layout.outputs, row),
        "/ib2c/behaviours": meta,
        "/ib2c/readings": {n: _number(v) for n, v in zip(
            result.readings, result.reading_rows[index], strict=True)},
        "/ib2c/pose": {"x": x, "y": y, "theta": heading, "vx": vx, "vy": vy, "omega": omega},
    }
    if index < len(result.estimates):  # the controller's own belief of the pose
        ex, ey, etheta = result.estimates[index]
        messages["/ib2c/pose"]["estimate"] = {"x": _number(ex), "y": _number(ey),
                                              "theta": _number(etheta)}
    if result.compared:
        messages["/ib2c/pose"]["compared"] = {
            name: {"x": _number(cx), "y": _number(cy), "theta": _number(ctheta)}
            for name, rows in result.compared.items() if index < len(rows)
            for cx, cy, ctheta in (rows[index],)}
    for topic, message in messages.items():
        message = {"cycle": cycle, "time": time, **message}
        writer.add_message(channel[topic], stamp, json.dumps(message).encode(), stamp,
                           sequence=cycle)


def _grouping(columns: list[tuple[str, int]]) -> list[tuple[str, list[int] | int]]:
    """Names and row indices of columns, the columns `V[0]` … `V[N-1]` of a vector as `V`.

    >>> _grouping([("a", 0), ("v[0]", 1), ("v[1]", 2)])
    [('a', 0), ('v', [1, 2])]
    """
    groups: dict[str, list[int] | int] = {}
    for column, index in columns:
        name, bracket, _ = column.partition("[")
        if bracket:
            elements = groups.setdefault(name, [])
            assert isinstance(elements, list)
            elements.append(index)
        else:
            groups[name] = index
    return list(groups.items())


def _grouped(grouping: list[tuple[str, list[int] | int]], row: list[float]) -> dict:
    """One cycle's values by name: a number, or an array for a vector.

    >>> _grouped(_grouping([("a", 0), ("v[0]", 1), ("v[1]", 2)]), [1.0, 2.0, float("nan")])
    {'a': 1.0, 'v': [2.0, None]}
    """
    return {name: [_number(row[k]) for k in index] if isinstance(index, list)
            else _number(row[index]) for name, index in grouping}


def _write_scan(writer: Writer, channel: int, result: SimulationResult, time: float,
                sensor: str, ranges: object) -> None:
    stamp = _nanoseconds(time)
    values = [float(r) for r in ranges]  # type: ignore[attr-defined]
    first, last = result.scan_angles.get(sensor, (-0.5 * math.pi, 0.5 * math.pi))
    message = {"timestamp": {"sec": stamp // 10**9, "nsec": stamp % 10**9},
               "frame_id": sensor,
               "pose": {"position": {"x": 0.0, "y": 0.0, "z": 0.0},
                        "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
               "start_angle": first, "end_angle": last,
               "ranges": values, "intensities": [0.0] * len(values)}
    writer.add_message(channel, stamp, json.dumps(message).encode(), stamp)


def write_mcap(result: SimulationResult, path: Path) -> None:
    """The run as an MCAP file (see the module docstring)."""
    layout = _Layout(result.trace_columns, result.input_columns or result.input_names)
    with open(path, "wb") as stream:
        writer = Writer(stream, compression=CompressionType.ZSTD)
        writer.start(profile="", library="ib2c")
        channel, schemas = _register(writer)
        for cycle in range(len(result.pose)):
            _write_cycle(writer, channel, layout, result, cycle, cycle)
        _Topics(writer, schemas).write_extras(result)
        writer.finish()


def _numbers(values: object) -> str:
    return ",".join(repr(float(v)) for v in values)  # type: ignore[attr-defined]


TRAJECTORY_HEADER = "cycle,time,x,y,theta,vx,vy,omega\n"


def write_csv(result: SimulationResult, directory: Path) -> None:
    """`trace.csv`, `inputs.csv` and `trajectory.csv` (see the module docstring)."""
    with open(directory / "trace.csv", "w", encoding="utf-8", newline="") as stream:
        stream.write(",".join(result.trace_columns) + "\n")
        for cycle, row in enumerate(result.trace):
            stream.write(f"{cycle},{_numbers(row)}\n")
    with open(directory / "inputs.csv", "w", encoding="utf-8", newline="") as stream:
        stream.write(",".join(result.input_columns or result.input_names) + "\n")
        for row in result.inputs:
            stream.write(_numbers(row) + "\n")
    with open(directory / "trajectory.csv", "w", encoding="utf-8", newline="") as stream:
        stream.write(TRAJECTORY_HEADER)
        for cycle, (pose, command) in enumerate(zip(result.pose, result.commands, strict=True)):
            stream.write(f"{cycle},{_numbers((*pose, *command))}\n")


class LiveRunWriter:
    """Writes the same files as `write_run` while a run goes on, flushed every cycle.

    Pass it as `on_cycle` to `Simulation.run`: each call writes the cycles recorded since the
    previous one and clears the result's per-cycle lists, so an endless run on hardware keeps
    no history in memory. The MCAP file is unchunked (every message is on disk after the
    flush); `close()` writes its index. Plots need the whole run and are not drawn.

    Args:
        directory: where to write (created).
    """

    def __init__(self, directory: Path | str) -> None:
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        self.cycles = 0
        self.streams: list = []
        self.writer: Writer | None = None

    @property
    def paths(self) -> list[Path]:
        """The files written."""
        return [self.directory / name for name in ("trace.mcap", "trace.csv", "inputs.csv",
                                                   "trajectory.csv")]

    def _open(self, result: SimulationResult) -> None:
        mcap_path, trace, inputs, trajectory = self.paths
        binary = open(mcap_path, "wb")  # noqa: SIM115 - closed in close()
        self.streams = [binary] + [open(p, "w", encoding="utf-8", newline="")  # noqa: SIM115
                                   for p in (trace, inputs, trajectory)]
        self.streams[1].write(",".join(result.trace_columns) + "\n")
        self.streams[2].write(",".join(result.input_columns or result.input_names) + "\n")
        self.streams[3].write(TRAJECTORY_HEADER)
        self.writer = Writer(binary, use_chunking=False)
        self.writer.start(profile="", library="ib2c")
        self.channel, schemas = _register(self.writer)
        self.topics = _Topics(self.writer, schemas)
        self.layout = _Layout(result.trace_columns, result.input_columns or result.input_names)

    def __call__(self, result: SimulationResult) -> None:
        """Write and forget every cycle recorded in `result`; flush."""
        if self.writer is None:
            self._open(result)
        assert self.writer is not None
        _, trace, inputs, trajectory = self.streams
        for index in range(len(result.pose)):
            cycle = self.cycles + index
            _write_cycle(self.writer, self.channel, self.layout, result, index, cycle)
            trace.write(f"{cycle},{_numbers(result.trace[index])}\n")
            inputs.write(_numbers(result.inputs[index]) + "\n")
            trajectory.write(f"{cycle},{_numbers((*result.pose[index], *result.commands[index]))}"
                             "\n")
        self.topics.write_extras(result)
        self.cycles += len(result.pose)
        for rows in (result.pose, result.trace, result.inputs, result.commands,
                     result.reading_rows, result.scans, result.estimates,
                     *result.compared.values(), *result.maps.values(),
                     *result.plans.values()):
            rows.clear()
        for stream in self.streams:
            stream.flush()

    def close(self) -> None:
        """Finish the MCAP file and close every file (also when nothing was written)."""
        if self.writer is not None:
            self.writer.finish()
            self.writer = None
        for stream in self.streams:
            stream.close()
        self.streams = []


def write_run(result: SimulationResult, directory: Path | str) -> list[Path]:
    """Write the MCAP file and the CSV exports into `directory`; return the paths."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    write_mcap(result, directory / "trace.mcap")
    write_csv(result, directory)
    return [directory / name for name in ("trace.mcap", "trace.csv", "inputs.csv",
                                          "trajectory.csv")]
