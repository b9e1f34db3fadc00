"""The per-cycle records filled into templates are `json.dumps`'s text of the same records."""

from __future__ import annotations

import csv
import json
import math
import random

import pytest
from mcap.reader import make_reader

from ib2c.runtime.json_templates import Template, mark, value_texts
from ib2c.runtime.mcap_trace import write_run
from ib2c.runtime.simulation import SimulationResult

AWKWARD = [0.0, -0.0, 1e308, -1e308, 5e-324, 0.1, 1 / 3, math.nan, math.inf, -math.inf, 7.0]


def _value(rng: random.Random) -> float:
    return rng.choice(AWKWARD) if rng.random() < 0.3 else rng.uniform(-1e6, 1e6)


def _json_value(value: float) -> float | None:
    return value if math.isfinite(value) else None


@pytest.mark.parametrize("seed", range(20))
def test_a_filled_template_is_the_encoded_record(seed):
    rng = random.Random(seed)
    count = rng.randint(1, 12)
    keys = [f"k{k}%s" if k % 3 == 0 else f"k{k}" for k in range(count)]  # '%' must survive
    order = list(range(count))
    rng.shuffle(order)
    nested = {"cycle": mark(count), "values": {keys[k]: mark(order[k]) for k in range(count)},
              "list": [mark(order[k]) for k in range(count)]}
    values = [_value(rng) for _ in range(count)]
    _, texts = value_texts(values)
    filled = Template(nested, json.dumps).fill([*texts, "12"])
    expected = json.dumps({"cycle": 12,
                           "values": {keys[k]: _json_value(values[order[k]])
                                      for k in range(count)},
                           "list": [_json_value(values[order[k]]) for k in range(count)]})
    assert filled == expected


def test_the_csv_text_is_repr_and_the_json_text_null_where_not_finite():
    csv_text, json_text = value_texts([1e308, 1e308, -0.0])  # the sum overflows, none is inf
    assert csv_text == json_text == ["1e+308", "1e+308", "-0.0"]
    csv_text, json_text = value_texts([math.nan, 2, -math.inf])
    assert csv_text == ["nan", "2.0", "-inf"]
    assert json_text == ["null", "2.0", "null"]


def _result(rng: random.Random, cycles: int) -> SimulationResult:
    trace_columns = ("cycle", "v", "b.iota", "b.activity", "b.target_rating", "b.derived.x")
    result = SimulationResult("made_up", 0.05, ("d", "scan"), trace_columns,
                              input_columns=("d", "scan[0]", "scan[1]"), readings=("front",))
    for cycle in range(cycles):
        result.inputs.append([_value(rng) for _ in range(3)])
        result.trace.append([_value(rng) for _ in range(5)])
        result.pose.append((cycle * 0.05, rng.uniform(-5, 5), rng.uniform(-5, 5), 0.5))
        result.commands.append((0.1, 0.0, -0.2))
        result.reading_rows.append([_value(rng)])
    return result


def test_write_run_writes_each_record_as_json_dumps_and_the_csv_as_repr(tmp_path):
    result = _result(random.Random(5), 40)
    write_run(result, tmp_path)
    by_topic: dict[str, list[str]] = {}
    with open(tmp_path / "trace.mcap", "rb") as stream:
        for _, channel, message in make_reader(stream).iter_messages():
            by_topic.setdefault(channel.topic, []).append(message.data.decode())
    for cycle in range(40):
        time = result.pose[cycle][0]
        d, first, second = map(_json_value, result.inputs[cycle])
        v, iota, activity, rating, derived = map(_json_value, result.trace[cycle])
        head = {"cycle": cycle, "time": time}
        assert by_topic["/ib2c/inputs"][cycle] == json.dumps(
            {**head, "d": d, "scan": [first, second]})
        assert by_topic["/ib2c/outputs"][cycle] == json.dumps({**head, "v": v})
        assert by_topic["/ib2c/behaviours"][cycle] == json.dumps(
            {**head, "b": {"iota": iota, "activity": activity, "target_rating": rating,
                           "derived": {"x": derived}}})
        assert by_topic["/ib2c/readings"][cycle] == json.dumps(
            {**head, "front": _json_value(result.reading_rows[cycle][0])})
    with open(tmp_path / "inputs.csv", encoding="utf-8") as stream:
        rows = list(csv.reader(stream))
    assert rows[0] == ["d", "scan[0]", "scan[1]"]
    assert rows[1:] == [[repr(v) for v in row] for row in result.inputs]
    with open(tmp_path / "trace.csv", encoding="utf-8") as stream:
        rows = list(csv.reader(stream))
    assert rows[1:] == [[str(k), *map(repr, row)] for k, row in enumerate(result.trace)]
