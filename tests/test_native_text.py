"""The compiled text of the trace's numbers is Python's, byte for byte, and is optional."""

from __future__ import annotations

import json
import math
import random
import struct
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from ib2c.runtime import foxglove_messages as foxglove
from ib2c.runtime import mcap_trace
from ib2c.runtime import native_text as native
from ib2c.runtime.compiled_controller import compiler
from ib2c.runtime.json_templates import RowTexts, Template, mark
from ib2c.runtime.run_description import RunDescription
from ib2c.runtime.simulation import SimulationResult

needs_compiler = pytest.mark.skipif(compiler() is None, reason="no C++ compiler")
AWKWARD = [0.0, -0.0, 1.0, -1.0, 0.1, 1 / 3, 0.5, 100.0, 1234.5, 5e-324, 2.2250738585072014e-308,
           1.7976931348623157e308, -1.7976931348623157e308, 1e16, 1e15, 9999999999999998.0,
           1e17, 1e22, 1e23, 1e-4, 1e-5, 0.0001234, 0.00001234, 1e-7, 2.0**53, 2.0**63,
           -(2.0**63), 123456789012345678.0, 12345678901234567.0, 1e100, 1e-100, math.nan,
           -math.nan, math.inf, -math.inf]


@pytest.fixture
def library(monkeypatch, tmp_path):
    """The kernels, built into a cache folder of their own."""
    monkeypatch.setenv("IB2C_CACHE", str(tmp_path / "cache"))
    native.native_text.cache_clear()
    built = native.native_text()
    assert built is not None
    yield built
    native.native_text.cache_clear()


def _csv(library, values) -> str:
    row = native.NativeRow(library)
    row.take((0, 0.0), values)
    return row.csv()


@needs_compiler
def test_the_text_of_every_double_is_its_repr(library) -> None:
    rng = np.random.default_rng(7)
    bits = rng.integers(0, 2**64, size=200_000, dtype=np.uint64, endpoint=False)
    samples = [AWKWARD, bits.view(np.float64).tolist(),
               # numbers with few digits, as a trace's are, at every magnitude
               [round(float(x) * 10.0 ** int(e), int(d)) for x, e, d in zip(
                   rng.normal(size=50_000), rng.integers(-12, 20, 50_000),
                   rng.integers(0, 14, 50_000), strict=True)],
               rng.uniform(-10, 10, 50_000).tolist()]
    for values in samples:
        assert _csv(library, values) == ",".join(map(repr, values))


@needs_compiler
def test_neighbours_of_the_layout_bounds_are_their_repr(library) -> None:
    # Where repr turns from positional to exponent, one ulp either side.
    values = []
    for bound in (1e16, 1e-4, 1e-5, 1e15, 1.0, 10.0, 0.1):
        for sign in (1.0, -1.0):
            value = sign * bound
            values += [math.nextafter(value, -math.inf), value, math.nextafter(value, math.inf)]
    assert _csv(library, values) == ",".join(map(repr, values))


@needs_compiler
def test_a_row_reads_what_python_rows_read(library) -> None:
    rng = random.Random(3)
    for count in [0, 1, 2, 7, 205]:
        for integers in (1, 3):
            python, compiled = RowTexts(integers), native.NativeRow(library, integers)
            head = (rng.randrange(10**9), rng.randrange(10**9), 0.25)[:integers] + (0.5,)
            values = [rng.choice(AWKWARD) if rng.random() < 0.3 else rng.uniform(-1e6, 1e6)
                      for _ in range(count)]
            python.take(head, values)
            compiled.take(head, values)
            assert compiled.csv() == python.csv()
            marks = list(range(len(head) + count))
            rng.shuffle(marks)
            template = Template({"h": [mark(k) for k in marks], "%s": mark(0)}, json.dumps)
            filled = native.NativeTemplate(library, template).fill_row(compiled)
            assert filled == template.fill_row(python)
            json.loads(filled)  # every number that is not finite is null


@needs_compiler
def test_a_row_after_another_reads_its_own_values(library) -> None:
    # Texts of values equal to the row before's are copied: never a stale one.
    rng = random.Random(9)
    python, compiled = RowTexts(), native.NativeRow(library)
    template = Template({"v": [mark(k) for k in range(12)]}, json.dumps)
    compiled_template = native.NativeTemplate(library, template)
    row = [0.5] * 10
    for cycle in range(300):
        for k in rng.sample(range(10), rng.randint(0, 4)):
            row[k] = rng.choice([*AWKWARD, 0.0, -0.0, row[k] * 10, 1e16 * rng.random()])
        python.take((cycle, cycle * 0.02), row)
        compiled.take((cycle, cycle * 0.02), row)
        assert compiled.csv() == python.csv() == ",".join(map(repr, row))
        assert compiled_template.fill_row(compiled) == template.fill_row(python)
        if cycle % 50 == 49:  # a row of another size starts afresh
            row = row + [1.0] if cycle % 100 == 49 else row[:-1]


@needs_compiler
def test_rows_change_size_and_a_template_taking_more_values_is_refused(library) -> None:
    row = native.NativeRow(library)
    template = native.NativeTemplate(library, Template({"v": mark(4)}, json.dumps))
    row.take((1, 0.5), [1.0, 2.0, 3.0])
    assert template.fill_row(row) == b'{"v": 3.0}'
    row.take((2, 1.0), [4.0])
    assert row.csv() == "4.0"
    with pytest.raises(IndexError):
        template.fill_row(row)
    with pytest.raises(struct.error):  # not a number
        row.take((3, 1.5), ["x"])  # type: ignore[list-item]


def test_switched_off(monkeypatch) -> None:
    monkeypatch.setenv("IB2C_NATIVE_TEXT", "0")
    native.native_text.cache_clear()
    try:
        assert native.native_text() is None
    finally:
        native.native_text.cache_clear()


def _run(rng: random.Random, cycles: int) -> SimulationResult:
    """A run with an estimate and two compared estimators, one of them cut short."""
    trace_columns = ("cycle", "v", "b.iota", "b.activity", "b.target_rating", "b.derived.x")
    result = SimulationResult("made_up", 0.05, ("d", "scan"), trace_columns,
                              input_columns=("d", "scan[0]", "scan[1]"), readings=("front",),
                              estimate=("filter.x", "filter.y", "filter.theta"),
                              compared={"odometry": [], "slam": []})

    def value() -> float:
        return rng.choice(AWKWARD) if rng.random() < 0.2 else rng.uniform(-1e3, 1e3)

    for cycle in range(cycles):
        result.inputs.append([value() for _ in range(3)])
        result.trace.append([value() for _ in range(5)])
        result.pose.append((cycle * 0.05, rng.uniform(-5, 5), rng.uniform(-5, 5),
                            rng.uniform(-3, 3)))
        result.commands.append((rng.uniform(-1, 1), 0.0, value()))
        result.reading_rows.append([value()])
        if cycle < cycles - 3:  # the last cycles have no estimate
            result.estimates.append((value(), value(), value()))
        result.compared["odometry"].append((value(), 1.0, -2.5))
        if cycle % 2 == 0 or cycle < 10:
            result.compared["slam"].append((value(), value(), 0.0))
    result.estimates[5] = (1.0, 2.0, math.inf)  # estimates gone astray
    result.compared["slam"][3] = (math.nan, 0.0, -math.inf)
    return result


def _messages(path: Path) -> dict[str, list[str]]:
    by_topic: dict[str, list[str]] = {}
    with open(path, "rb") as stream:
        for _, channel, message in make_reader(stream).iter_messages():
            by_topic.setdefault(channel.topic, []).append(message.data.decode())
    return by_topic


@pytest.fixture(params=["compiled", "python"])
def text(request, monkeypatch) -> str:
    """The trace's text made by the compiled kernels, or in Python."""
    if request.param == "compiled" and compiler() is None:
        pytest.skip("no C++ compiler")
    if request.param == "python":
        monkeypatch.setattr(mcap_trace, "native_text", lambda: None)
    return request.param


@pytest.mark.usefixtures("text")
def test_the_pose_messages_are_the_records_encoded(tmp_path) -> None:
    result = _run(random.Random(11), 40)
    description = RunDescription()
    mcap_trace.write_run(result, tmp_path, description)
    messages = _messages(tmp_path / "trace.mcap")
    encode = json.JSONEncoder(check_circular=False).encode
    stamps = [description.epoch + round(time * 1e9) for time, *_ in result.pose]
    for cycle, ((_, x, y, heading), stamp) in enumerate(zip(result.pose, stamps, strict=True)):
        record = mcap_trace._pose_record(result, cycle, cycle, cycle < len(result.estimates))
        assert messages["/ib2c/pose"][cycle] == encode(record)
        assert messages["/ib2c/robot"][cycle] == encode(
            foxglove.pose_in_frame(stamp, "world", x, y, heading))
        assert messages["/ib2c/tf"][cycle] == encode(
            foxglove.frame_transform(stamp, "world", "base", x, y, heading))
    estimates = [encode(foxglove.pose_in_frame(stamp, "world", *pose))
                 for pose, stamp in zip(result.estimates, stamps, strict=False)
                 if math.isfinite(sum(pose))]
    assert messages["/ib2c/estimate"] == estimates
    for name, rows in result.compared.items():
        assert messages[f"/ib2c/compared/{name}"] == [
            encode(foxglove.pose_in_frame(stamp, "world", *pose))
            for pose, stamp in zip(rows, stamps, strict=False) if math.isfinite(sum(pose))]


@needs_compiler
def test_compiled_and_python_text_write_the_same_files(monkeypatch, tmp_path) -> None:
    result = _run(random.Random(2), 60)
    mcap_trace.write_run(result, tmp_path / "compiled")
    monkeypatch.setattr(mcap_trace, "native_text", lambda: None)
    mcap_trace.write_run(result, tmp_path / "python")
    for name in ("trace.mcap", *mcap_trace.CSV_FILES):
        assert (tmp_path / "compiled" / name).read_bytes() == \
            (tmp_path / "python" / name).read_bytes()


@pytest.mark.usefixtures("text")
def test_laser_scans_follow_their_cycle_encoded(tmp_path) -> None:
    result = _run(random.Random(4), 30)
    result.scan_angles = {"front": (-1.0, 2.0)}
    rng = np.random.default_rng(1)
    for cycle in range(0, 30, 3):
        ranges = rng.uniform(0.1, 5.0, 7)
        ranges[cycle % 7] = math.inf if cycle % 2 else math.nan
        result.scans.append((result.pose[cycle][0], "front", ranges))
        result.scans.append((result.pose[cycle][0], "rear", rng.uniform(0, 1, 3)))
    description = RunDescription()
    mcap_trace.write_run(result, tmp_path, description)
    encode = json.JSONEncoder(check_circular=False).encode
    expected: dict[str, list[str]] = {"front": [], "rear": []}
    for time, sensor, ranges in result.scans:
        first, last = result.scan_angles.get(sensor, (-0.5 * math.pi, 0.5 * math.pi))
        middle = 0.5 * (first + last)
        expected[sensor].append(encode(foxglove.laser_scan(
            description.epoch + round(time * 1e9), sensor, first - middle, last - middle,
            [float(r) if math.isfinite(r) else None for r in ranges])))
    messages = _messages(tmp_path / "trace.mcap")
    assert messages["/ib2c/scan/front"] == expected["front"]
    assert messages["/ib2c/scan/rear"] == expected["rear"]
    # In the file, each scan right after the messages of its cycle.
    with open(tmp_path / "trace.mcap", "rb") as stream:
        order = [(channel.topic, message.log_time) for _, channel, message
                 in make_reader(stream).iter_messages(log_time_order=False)]
    for k, (topic, stamp) in enumerate(order):
        if topic.startswith("/ib2c/scan/"):
            assert order[k - 1][1] == stamp and order[k - 1][0] in ("/ib2c/tf", "/ib2c/scan/front")
