"""Writing a simulation run: MCAP for Foxglove, CSV exports in the format of spec §5.1.

`write_run(result, directory, description)` writes

- `trace.mcap`: JSON-encoded channels, every one under a schema with named fields
  (`ib2c.runtime.trace_schemas`, `ib2c.runtime.foxglove_messages`), log times the run's time
  after the description's epoch (`ib2c.runtime.run_description`) —
  `/ib2c/inputs` (every network input), `/ib2c/outputs` (every network output),
  `/ib2c/behaviours` (per behaviour `iota`, `activity`, `target_rating`, `derived`),
  `/ib2c/readings` (every reading), `/ib2c/pose` (x, y, theta, commanded vx, vy, omega; the
  controller's estimate and the others it is compared with, `compared`), `/ib2c/robot`
  (`foxglove.PoseInFrame` of the true pose in `world`), `/ib2c/estimate` and
  `/ib2c/compared/MODULE` (the same of the controller's estimates), `/ib2c/tf`
  (`foxglove.FrameTransform` world → base every cycle), `/ib2c/tf_static`
  (`foxglove.FrameTransforms` base → SENSOR, once), `/ib2c/world` (`foxglove.SceneUpdate` of
  the world's obstacles and goals, once, `ib2c.runtime.world_scene`), `/ib2c/scan/SENSOR`
  (`foxglove.LaserScan` in the sensor's frame) for every laser, `/ib2c/map/MODULE`
  (`foxglove.Grid`, `ib2c.runtime.maps`) for every map the controller builds, `/ib2c/plan/MODULE`
  (the waypoints and length of every plan, `ib2c.runtime.plans`) for every planner; a metadata
  record `ib2c` (network sha256, seed, robot, world, versions) and the network file attached;
- `trace.csv`: the output trace of spec §5.1 (`cycle`, outputs, ι, a, r, derived activities);
- `inputs.csv`: the input trace (spec §5.1), so `ib2c trace NET --inputs inputs.csv` replays
  the run's controller exactly;
- `trajectory.csv`: cycle, time, pose and body command.

Nothing `write_run` writes depends on wall time, so the same run gives the same bytes.
`LiveRunWriter` writes the same files cycle by cycle while a run goes on (`ib2c run` on
hardware), flushed every cycle.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence
from contextlib import ExitStack
from pathlib import Path
from typing import Any, BinaryIO

from mcap.writer import CompressionType

from ib2c.runtime import foxglove_messages as foxglove
from ib2c.runtime import trace_schemas
from ib2c.runtime.json_templates import mark
from ib2c.runtime.maps import grid_message
from ib2c.runtime.mcap_writer import Writer
from ib2c.runtime.native_text import native_text, row_texts
from ib2c.runtime.native_text import template as native_text_template
from ib2c.runtime.plans import plan_length
from ib2c.runtime.run_description import RunDescription
from ib2c.runtime.simulation import SimulationResult
from ib2c.runtime.world_scene import scene_update


def _number(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


# One encoder for every message: `json.dumps`'s output, without its per-call setup and
# its search for reference cycles, which the trace's fresh dicts and lists never have.
_encode = json.JSONEncoder(check_circular=False).encode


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
        self.input_columns = input_columns
        self.inputs = _grouping([(c, k) for k, c in enumerate(input_columns)])



class _PoseTemplates:
    """The pose record and the poses' messages of a cycle, filled in from one row of values.

    The row: the cycle, the log time's seconds and nanoseconds (integers), the
    time [s], the true pose and its rotation's quaternion parts, the body command, then per
    estimate (the controller's, when it has one, then each compared) its pose and quaternion.

    Args:
        estimated: whether the controller estimates its pose.
        compared: the names of the estimators compared with it.
        library: `native_text()`, or None.
    """

    def __init__(self, estimated: bool, compared: tuple[str, ...], library: Any) -> None:
        def template(record: dict) -> Any:
            return native_text_template(record, _encode, library)

        time = foxglove.time_of(mark(1), mark(2))
        self.row: Any = row_texts(library, 3)
        self.robot = template(foxglove.placed_in_frame(
            time, "world", mark(4), mark(5), foxglove.quaternion(mark(10), mark(11))))
        self.transform = template(foxglove.transform_of(
            time, "world", "base", mark(4), mark(5), foxglove.quaternion(mark(10), mark(11))))
        # Each estimate's x, y, theta, z and w from value 12 on (the controller's first).
        slots = [12 + 5 * k for k in range(estimated + len(compared))]
        self.estimates = [template(foxglove.placed_in_frame(
            time, "world", mark(k), mark(k + 1), foxglove.quaternion(mark(k + 3), mark(k + 4))))
            for k in slots]

        def pose(with_estimate: bool) -> Any:
            record = {"cycle": mark(0), "time": mark(3), "x": mark(4), "y": mark(5),
                      "theta": mark(6), "vx": mark(7), "vy": mark(8), "omega": mark(9)}
            if with_estimate:
                record["estimate"] = _xy_theta(slots[0])
            if compared:
                record["compared"] = {name: _xy_theta(k)
                                      for name, k in zip(compared, slots[estimated:],
                                                         strict=True)}
            return template(record)

        # The pose record with the controller's estimate and without (cycles it has none).
        self.pose = {False: pose(False), True: pose(True) if estimated else None}


def _xy_theta(first: int) -> dict:
    """A pose's record of the marks from `first` on."""
    return {"x": mark(first), "y": mark(first + 1), "theta": mark(first + 2)}


_MISSING = (math.nan, math.nan, math.nan)  # an estimate this cycle has none of


def _half_turn(heading: float) -> tuple[float, float]:
    """`foxglove.half_turn`, NaN for a heading that is not finite (an estimate gone astray)."""
    return foxglove.half_turn(heading) if math.isfinite(heading) else (math.nan, math.nan)


class _Channels:
    """The trace's channels and the writing of everything but the per-cycle records.

    The per-cycle channels are registered at once, those of lasers, maps and plans on first
    use; every schema once.

    Args:
        writer: the started MCAP writer.
        layout: where the values sit in the result's rows.
        result: the run (its first cycle at least: the names of its readings and estimates).
        description: the run's clock, provenance, robot and world.
    """

    def __init__(self, writer: Writer, layout: _Layout, result: SimulationResult,
                 description: RunDescription) -> None:
        self.writer = writer
        self.epoch = description.epoch
        self.schemas: dict[str, int] = {}
        self.channels: dict[str, int] = {}
        records = {
            "/ib2c/inputs": trace_schemas.signals_schema("ib2c.Inputs", layout.inputs),
            "/ib2c/outputs": trace_schemas.signals_schema("ib2c.Outputs", layout.outputs),
            "/ib2c/behaviours": trace_schemas.behaviours_schema(
                [(b, [name for name, _ in derived]) for b, _, _, _, derived in layout.meta]),
            "/ib2c/readings": trace_schemas.readings_schema(result.readings),
            "/ib2c/pose": trace_schemas.pose_schema(bool(result.estimate),
                                                    tuple(result.compared)),
        }
        self.record = {topic: self.channel(topic, schema) for topic, schema in records.items()}
        # Values 0 and 1 are the cycle and its time, then the row's: inputs, trace, readings.
        row = [mark(2 + k) for k in range(len(layout.columns))]
        head = {"cycle": mark(0), "time": mark(1)}
        # The numbers' text made by compiled code where it can be built (`native_text`).
        self.library = library = native_text()
        self.inputs, self.outputs, self.behaviours, self.readings = [
            native_text_template(record, _encode, library) for record in (
                {**head, **_grouped(layout.inputs, [
                    mark(2 + k) for k in range(len(layout.input_columns))])},
                {**head, **_grouped(layout.outputs, row)},
                {**head, **_behaviours(layout, row)},
                {**head, **{name: mark(2 + k) for k, name in enumerate(result.readings)}})]
        # The texts of the cycle being written: its trace row, input row, readings.
        self.rows = [row_texts(library) for _ in range(3)]
        self.robot = self.channel("/ib2c/robot", foxglove.POSE_IN_FRAME)
        self.transform = self.channel("/ib2c/tf", foxglove.FRAME_TRANSFORM)
        self.estimate = self.channel("/ib2c/estimate", foxglove.POSE_IN_FRAME) \
            if result.estimate else None
        self.compared = {name: self.channel(f"/ib2c/compared/{name}", foxglove.POSE_IN_FRAME)
                         for name in result.compared}
        self.poses = _PoseTemplates(self.estimate is not None, tuple(result.compared), library)
        self.scan_templates: dict[tuple[str, int], Any] = {}  # by sensor and beam count
        self.scan_row: Any = row_texts(library, 2)

    def channel(self, topic: str, schema: dict) -> int:
        """The channel of `topic`, registered with `schema` (named by its title) the first time."""
        if topic not in self.channels:
            title = schema["title"]
            if title not in self.schemas:
                self.schemas[title] = self.writer.register_schema(
                    title, "jsonschema", json.dumps(schema).encode())
            self.channels[topic] = self.writer.register_channel(topic, "json",
                                                                self.schemas[title])
        return self.channels[topic]

    def stamp(self, time: float) -> int:
        """The log time of the run's time `time` [s] (see the module docstring) [ns]."""
        return self.epoch + _nanoseconds(time)

    def write(self, channel: int, stamp: int, message: dict, sequence: int = 0) -> None:
        """One JSON message at log time `stamp` [ns]."""
        self.writer.add_message(channel, stamp, _encode(message).encode(), stamp,
                                sequence=sequence)

    def write_start(self, description: RunDescription) -> None:
        """What holds for the whole run: metadata, the network file, the frames, the world."""
        self.writer.add_metadata("ib2c", description.metadata())
        if description.network is not None:
            self.writer.add_attachment(self.epoch, self.epoch, description.network.name,
                                       "application/yaml", description.network_bytes())
        transforms = description.sensor_transforms(self.epoch)
        if transforms:
            self.write(self.channel("/ib2c/tf_static", foxglove.FRAME_TRANSFORMS), self.epoch,
                       {"transforms": transforms})
        if description.world is not None:
            self.write(self.channel("/ib2c/world", foxglove.SCENE_UPDATE), self.epoch,
                       scene_update(description.world, self.epoch))

    def write_scan(self, scan: tuple[float, str, Any], angles: dict) -> None:
        """One laser scan (time [s], sensor, ranges [m]) as a `foxglove.LaserScan`.

        Args:
            scan: the scan.
            angles: the first and last beam's angles on the robot of every laser [rad].
        """
        time, sensor, ranges = scan
        first, last = angles.get(sensor, (-0.5 * math.pi, 0.5 * math.pi))
        middle = 0.5 * (first + last)  # the sensor's heading on the robot: its frame's x
        stamp = self.stamp(time)
        key = (sensor, len(ranges))
        template = self.scan_templates.get(key)
        if template is None:
            template = self.scan_templates[key] = native_text_template(
                foxglove.scan_of(foxglove.time_of(mark(0), mark(1)), sensor, mark(2), mark(3),
                                 [mark(4 + k) for k in range(len(ranges))]),
                _encode, self.library)
        self.scan_row.take((*foxglove.seconds(stamp), first - middle, last - middle),
                           ranges.tolist() if hasattr(ranges, "tolist") else ranges)
        self.writer.add_message(self.channel(f"/ib2c/scan/{sensor}", foxglove.LASER_SCAN),
                                stamp, template.fill_row(self.scan_row), stamp)

    def write_snapshots(self, result: SimulationResult) -> None:
        """Every map and plan snapshot held in `result`."""
        for name, snapshots in result.maps.items():
            channel = self.channel(f"/ib2c/map/{name}", foxglove.GRID)
            for time, image in snapshots:
                self.write(channel, self.stamp(time), grid_message(image, time,
                                                                   epoch=self.epoch))
        for name, plans in result.plans.items():
            channel = self.channel(f"/ib2c/plan/{name}", trace_schemas.PLAN_SCHEMA)
            for time, points in plans:
                self.write(channel, self.stamp(time),
                           {"time": time, "length": plan_length(points),
                            "points": [[_number(x), _number(y)] for x, y in points]})


def _behaviours(layout: _Layout, row: Sequence) -> dict[str, dict]:
    """Every behaviour's values of a trace row (numbers, or a template's marks)."""
    return {b: {"iota": row[iota], "activity": row[activity], "target_rating": row[rating],
                "derived": {name: row[k] for name, k in derived}}
            for b, iota, activity, rating, derived in layout.meta}


def _write_cycle(channels: _Channels, result: SimulationResult, index: int, cycle: int,
                 csv: Sequence | None = None) -> None:
    """The messages of the cycle stored at `index` of the result's lists, and its CSV lines.

    Args:
        channels: the trace's channels.
        result: the run.
        index: where the cycle sits in the result's lists.
        cycle: its number.
        csv: the streams of `trace.csv`, `inputs.csv` and `trajectory.csv`, or None.
    """
    time, x, y, heading = result.pose[index]
    stamp = channels.stamp(time)
    trace, inputs, readings = channels.rows
    trace.take((cycle, time), result.trace[index])
    inputs.take((cycle, time), result.inputs[index])
    readings.take((cycle, time), result.reading_rows[index])
    if csv is not None:
        # The same text of every number in the CSV lines and in the JSON (`json_templates`).
        trace_csv, inputs_csv, trajectory_csv = csv
        trace_csv.write(f"{cycle},{trace.csv()}\n")
        inputs_csv.write(inputs.csv() + "\n")
        trajectory_csv.write(f"{cycle},{_numbers((*result.pose[index], *result.commands[index]))}"
                             "\n")
    vx, vy, omega = result.commands[index]
    poses = channels.poses
    estimate = channels.estimate
    estimated = index < len(result.estimates) and estimate is not None
    estimates = [] if estimate is None else [result.estimates[index] if estimated else _MISSING]
    compared = [rows[index] if index < len(rows) else _MISSING
                for rows in result.compared.values()]
    complete = all(pose is not _MISSING for pose in compared)  # every estimator compared has one
    values = [time, x, y, heading, vx, vy, omega, *_half_turn(heading)]
    for pose_x, pose_y, pose_theta in (*estimates, *compared):
        values += (pose_x, pose_y, pose_theta, *_half_turn(pose_theta))
    poses.row.take((cycle, *foxglove.seconds(stamp)), values)
    # The cycle's messages in their order, handed to the writer at once (one log time).
    channel_ids: list[int] = []
    messages: list[bytes] = []
    if estimate is not None and estimated:
        ex, ey, etheta = result.estimates[index]  # the controller's own belief of the pose
        if math.isfinite(ex + ey + etheta):
            channel_ids.append(estimate)
            messages.append(poses.estimates[0].fill_row(poses.row))
    for k, (name, rows) in enumerate(result.compared.items(), start=len(estimates)):
        if index < len(rows) and math.isfinite(sum(rows[index])):
            channel_ids.append(channels.compared[name])
            messages.append(poses.estimates[k].fill_row(poses.row))
    record = channels.record
    channel_ids += (record["/ib2c/inputs"], record["/ib2c/outputs"], record["/ib2c/behaviours"],
                    record["/ib2c/readings"], record["/ib2c/pose"], channels.robot,
                    channels.transform)
    messages += (channels.inputs.fill_row(inputs), channels.outputs.fill_row(trace),
                 channels.behaviours.fill_row(trace), channels.readings.fill_row(readings),
                 poses.pose[estimated].fill_row(poses.row) if complete
                 # an estimator compared that has no pose this cycle: a record without it
                 else _encode(_pose_record(result, index, cycle, estimated)).encode(),
                 poses.robot.fill_row(poses.row), poses.transform.fill_row(poses.row))
    channels.writer.add_messages(channel_ids, stamp, messages, cycle)


def _pose_record(result: SimulationResult, index: int, cycle: int, estimated: bool) -> dict:
    """The pose record of the cycle at `index` (`_PoseTemplates` fills in the same).

    A number that is not finite is null, as in every record of the trace.
    """
    time, x, y, heading = result.pose[index]
    vx, vy, omega = result.commands[index]
    pose: dict = {"cycle": cycle, "time": time,
                  **{name: _number(value) for name, value in zip(
                      ("x", "y", "theta", "vx", "vy", "omega"), (x, y, heading, vx, vy, omega),
                      strict=True)}}
    if estimated:
        ex, ey, etheta = result.estimates[index]
        pose["estimate"] = {"x": _number(ex), "y": _number(ey), "theta": _number(etheta)}
    if result.compared:
        pose["compared"] = {
            name: {"x": _number(cx), "y": _number(cy), "theta": _number(ctheta)}
            for name, rows in result.compared.items() if index < len(rows)
            for cx, cy, ctheta in (rows[index],)}
    return pose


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


def _grouped(grouping: list[tuple[str, list[int] | int]], row: Sequence[float | None]
             ) -> dict:
    """One cycle's values by name (a row of numbers or marks): a number, or an array.

    >>> _grouped(_grouping([("a", 0), ("v[0]", 1), ("v[1]", 2)]), [1.0, 2.0, None])
    {'a': 1.0, 'v': [2.0, None]}
    """
    return {name: [row[k] for k in index] if isinstance(index, list) else row[index]
            for name, index in grouping}



def write_mcap(result: SimulationResult, path: Path,
               description: RunDescription | None = None) -> None:
    """The run as an MCAP file (see the module docstring).

    Args:
        result: the run.
        path: the file to write.
        description: the run's clock, provenance, robot and world (default: simulated time
            after the fixed epoch, nothing else known).
    """
    with open(path, "wb") as stream:
        _write_files(result, stream, None, description)


def _write_files(result: SimulationResult, mcap: BinaryIO, csv: Sequence | None,
                 description: RunDescription | None) -> None:
    """The MCAP file into `mcap` and, unless None, the CSV lines into the streams `csv`."""
    _RunWriter(mcap, csv, description).finish(result)


class _RunWriter:
    """The MCAP file and, unless None, the CSV lines of a run, written as its cycles come.

    Whether the cycles come at once or in pieces, the calls on the MCAP writer are the same,
    so are the bytes.

    Args:
        mcap: the MCAP file's stream.
        csv: the streams of `trace.csv`, `inputs.csv` and `trajectory.csv`, or None.
        description: the run's clock, provenance, robot and world (default: simulated time
            after the fixed epoch, nothing else known).
    """

    def __init__(self, mcap: BinaryIO, csv: Sequence | None,
                 description: RunDescription | None) -> None:
        self.description = description if description is not None else RunDescription()
        self.csv = csv
        self.writer = Writer(mcap, compression=CompressionType.ZSTD)
        self.channels: _Channels | None = None
        self.cycles = 0
        self.scans = 0  # of `result.scans` written (they are never dropped)

    def write(self, result: SimulationResult, first: int = 0) -> None:
        """The cycles of `result` not written yet; its lists hold the cycles from `first` on.

        The first call also writes what holds for the whole run and the CSV headers.
        """
        if self.channels is None:
            layout = _Layout(result.trace_columns, result.input_columns or result.input_names)
            self.writer.start(profile="", library="ib2c")
            self.channels = _Channels(self.writer, layout, result, self.description)
            self.channels.write_start(self.description)
            if self.csv is not None:
                _write_headers(result, self.csv)
        scans = result.scans
        for index in range(self.cycles - first, len(result.pose)):
            _write_cycle(self.channels, result, index, first + index, self.csv)
            # The laser scans taken in the cycle follow its messages.
            time = result.pose[index][0]
            while self.scans < len(scans) and scans[self.scans][0] <= time:
                self.channels.write_scan(scans[self.scans], result.scan_angles)
                self.scans += 1
        self.cycles = first + len(result.pose)

    def finish(self, result: SimulationResult, first: int = 0) -> None:
        """The cycles not written yet, then every map and plan, and the MCAP index."""
        self.write(result, first)
        assert self.channels is not None
        for scan in result.scans[self.scans:]:  # none of a run: each has its cycle
            self.channels.write_scan(scan, result.scan_angles)
        self.scans = len(result.scans)
        self.channels.write_snapshots(result)
        self.writer.finish()


def _numbers(values: Iterable[float]) -> str:
    return ",".join(map(repr, map(float, values)))


TRAJECTORY_HEADER = "cycle,time,x,y,theta,vx,vy,omega\n"
CSV_FILES = ("trace.csv", "inputs.csv", "trajectory.csv")


def _write_headers(result: SimulationResult, csv: Sequence) -> None:
    """The header lines of `trace.csv`, `inputs.csv` and `trajectory.csv`."""
    trace, inputs, trajectory = csv
    trace.write(",".join(result.trace_columns) + "\n")
    inputs.write(",".join(result.input_columns or result.input_names) + "\n")
    trajectory.write(TRAJECTORY_HEADER)


def write_csv(result: SimulationResult, directory: Path) -> None:
    """`trace.csv`, `inputs.csv` and `trajectory.csv` (see the module docstring)."""
    with ExitStack() as files:
        csv = [files.enter_context(open(directory / name, "w", encoding="utf-8", newline=""))
               for name in CSV_FILES]
        _write_headers(result, csv)
        for cycle, row in enumerate(result.trace):
            csv[0].write(f"{cycle},{_numbers(row)}\n")
        for row in result.inputs:
            csv[1].write(_numbers(row) + "\n")
        for cycle, (pose, command) in enumerate(zip(result.pose, result.commands, strict=True)):
            csv[2].write(f"{cycle},{_numbers((*pose, *command))}\n")


class LiveRunWriter:
    """Writes the same files as `write_run` while a run goes on, flushed every cycle.

    Pass it as `on_cycle` to `Simulation.run`: each call writes the cycles recorded since the
    previous one and clears the result's per-cycle lists, so an endless run on hardware keeps
    no history in memory. The MCAP file is unchunked (every message is on disk after the
    flush); `close()` writes its index. Plots need the whole run and are not drawn.

    Args:
        directory: where to write (created).
        description: the run's clock, provenance, robot and world; `ib2c run` gives the wall
            clock at the start of the run as its epoch.
    """

    def __init__(self, directory: Path | str,
                 description: RunDescription | None = None) -> None:
        self.description = description if description is not None else RunDescription()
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
        _write_headers(result, self.streams[1:])
        self.writer = Writer(binary, use_chunking=False)
        self.writer.start(profile="", library="ib2c")
        self.layout = _Layout(result.trace_columns, result.input_columns or result.input_names)
        self.channels = _Channels(self.writer, self.layout, result, self.description)
        self.channels.write_start(self.description)

    def __call__(self, result: SimulationResult) -> None:
        """Write and forget every cycle recorded in `result`; flush."""
        if self.writer is None:
            self._open(result)
        assert self.writer is not None
        for index in range(len(result.pose)):
            _write_cycle(self.channels, result, index, self.cycles + index, self.streams[1:])
        for scan in result.scans:
            self.channels.write_scan(scan, result.scan_angles)
        self.channels.write_snapshots(result)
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


class RunFiles:
    """The files of `write_run` in `directory`, written as the run's cycles come.

    `write(result)` writes the cycles recorded since the last call, `finish(result)` the rest
    and closes the files: the same bytes as `write_run` of the whole run.

    Args:
        directory: where to write (created).
        description: what the MCAP file says of the run besides its cycles (`write_mcap`).

    Raises:
        OSError: the folder or a file cannot be made.
    """

    def __init__(self, directory: Path | str, description: RunDescription | None = None) -> None:
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        self.files = ExitStack()
        with self.files:
            mcap = self.files.enter_context(open(self.directory / "trace.mcap", "wb"))
            csv = [self.files.enter_context(open(self.directory / name, "w", encoding="utf-8",
                                                 newline="")) for name in CSV_FILES]
            self.files = self.files.pop_all()
        self.writer = _RunWriter(mcap, csv, description)

    @property
    def cycles(self) -> int:
        """How many cycles are written."""
        return self.writer.cycles

    def write(self, result: SimulationResult, first: int = 0) -> None:
        """The cycles of `result` not written yet; its lists hold the cycles from `first` on."""
        self.writer.write(result, first)

    def finish(self, result: SimulationResult, first: int = 0) -> list[Path]:
        """The cycles not written yet, every scan, map and plan; close; return the paths."""
        with self.files:
            self.writer.finish(result, first)
        return [self.directory / name for name in ("trace.mcap", *CSV_FILES)]

    def close(self) -> None:
        """Close the files, finished or not."""
        self.files.close()


def write_run(result: SimulationResult, directory: Path | str,
              description: RunDescription | None = None) -> list[Path]:
    """Write the MCAP file and the CSV exports into `directory`; return the paths.

    One pass over the cycles writes all four files, every number's text made once for its CSV
    line and its JSON (`ib2c.runtime.json_templates`); `RunFiles` writes them piece by piece.

    Args:
        result: the run.
        directory: where to write (created).
        description: what the MCAP file says of the run besides its cycles (`write_mcap`).
    """
    files = RunFiles(directory, description)
    try:
        return files.finish(result)
    finally:
        files.close()
