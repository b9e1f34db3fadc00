"""The vector generators' freshness check: numbers within 1e-12, everything else exact."""

import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent / "vectors"))
from freshness import is_fresh, same_data  # noqa: E402 - the generators' own helper


def test_a_last_bit_is_fresh_and_a_real_change_is_stale():
    value = math.sin(1.2345)
    assert same_data([value], [math.nextafter(value, 2.0)])
    assert not same_data([value], [value + 1e-9])
    assert same_data([0.0], [1e-13]) and not same_data([0.0], [1e-11])


def test_structure_strings_and_special_values_compare_exactly():
    assert not same_data({"a": 1.0}, {"b": 1.0})
    assert not same_data(["x"], ["y"]) and not same_data([1.0], [1.0, 2.0])
    assert same_data([float("nan"), math.inf], [float("nan"), math.inf])
    assert not same_data([math.inf], [-math.inf]) and not same_data([None], [0.0])
    assert not same_data([True], [1.0])


def test_a_missing_or_broken_file_is_stale(tmp_path):
    path = tmp_path / "v.json"
    text = json.dumps({"cases": [1.5]})
    assert not is_fresh(path, text)
    path.write_text("{", encoding="utf-8")
    assert not is_fresh(path, text)
    path.write_text(json.dumps({"cases": [1.5 + 1e-15]}), encoding="utf-8")
    assert is_fresh(path, text)
