"""The sweep's Parquet table holds what runs.csv holds, with numeric columns typed."""

from __future__ import annotations

import csv

import pytest

from ib2c.runtime.sweep_table import PARQUET, TABLE, SweepTable

parquet = pytest.importorskip("pyarrow.parquet")

COLUMNS = ("run", "world", "exit", "goals_reached", "distance", "time_to_last_goal")
ROWS = [("2", "box", "goals", "3", "4.25", "17.5"), ("0", "box", "time", "0", "1.5", ""),
        ("1", "corner", "collisions", "1", "0.125", "inf")]


def test_parquet_equals_the_csv_with_typed_columns(tmp_path):
    table = SweepTable(tmp_path, COLUMNS, "digest", resume=False)
    for row in ROWS:
        table.append(row, (row[0], "1.0", "1.0", "w"))
    table.finish()
    with open(tmp_path / TABLE, newline="", encoding="utf-8") as stream:
        header, *rows = list(csv.reader(stream))
    read = parquet.read_table(tmp_path / PARQUET)
    assert tuple(read.column_names) == tuple(header) == COLUMNS
    assert [str(read.schema.field(name).type) for name in COLUMNS] == [
        "int64", "string", "string", "int64", "double", "double"]
    columns = read.to_pydict()
    for k, name in enumerate(COLUMNS):  # the same cells, in run order
        expected = [row[k] for row in rows]
        got = ["" if value is None else value for value in columns[name]]
        assert [str(value) if isinstance(value, str) else value for value in got] == [
            cell if name in ("world", "exit") or cell == ""
            else (int(cell) if name in ("run", "goals_reached") else float(cell))
            for cell in expected]
    assert columns["run"] == [0, 1, 2]
