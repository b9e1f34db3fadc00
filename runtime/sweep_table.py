r"""The sweep's table: one CSV row per run, appended as runs finish, in run order at the end.

`runs.csv` is written row by row as the workers finish runs (each row flushed and fsynced,
so an interrupted sweep keeps every row it finished), then rewritten in run order when the
sweep ends (atomically: a temporary file renamed over it), so the table of a sweep is the same
bytes on one worker or many and on a rerun. `timing.csv` beside it holds what differs from run
to run — each run's wall and CPU time and the worker that ran it — and `runs.parquet` a copy of
the table when pyarrow is importable. `sweep.json` names the plan the table belongs to
(`ib2c.runtime.sweep_plan.plan_digest`), so `--resume` only continues the same sweep.

>>> import tempfile
>>> folder = Path(tempfile.mkdtemp())
>>> table = SweepTable(folder, ("run", "x"), "digest", resume=False)
>>> table.append(("1", "b"), ("1", "0.5", "0.4", "w"))
>>> table.append(("0", "a"), ("0", "1", "1", "w"))
>>> table.finish()
>>> (folder / "runs.csv").read_text()
'run,x\n0,a\n1,b\n'
>>> sorted(SweepTable(folder, ("run", "x"), "digest", resume=True).done)
[0, 1]
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path

TABLE, TIMING, PLAN, PARQUET = "runs.csv", "timing.csv", "sweep.json", "runs.parquet"
TIMING_COLUMNS = ("run", "wall_seconds", "cpu_seconds", "worker")


class ResumeRefused(ValueError):
    """The folder holds the table of another sweep (or none) and `--resume` was asked."""


def _line(cells) -> str:
    text = io.StringIO()
    csv.writer(text, lineterminator="\n").writerow(cells)
    return text.getvalue()


def _complete_rows(path: Path) -> list[list[str]]:
    """The rows of a CSV file written line by line, without a line cut short by a crash."""
    text = path.read_text(encoding="utf-8") if path.is_file() else ""
    if text and not text.endswith("\n"):
        text = text[:text.rfind("\n") + 1]
    return list(csv.reader(io.StringIO(text)))


class SweepTable:
    """The table and timing files of a sweep in `folder`.

    Args:
        folder: the output folder (created).
        columns: the table's columns, `run` first.
        digest: the plan's digest.
        resume: keep the rows of an earlier start of the same plan (`done` lists their runs).

    Raises:
        ResumeRefused: `resume` on a folder of another plan.
    """

    def __init__(self, folder: Path, columns: tuple[str, ...], digest: str, *,
                 resume: bool) -> None:
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.columns = tuple(columns)
        self.rows: dict[int, tuple[str, ...]] = {}
        self.timings: dict[int, tuple[str, ...]] = {}
        plan = self.folder / PLAN
        if resume:
            recorded = json.loads(plan.read_text(encoding="utf-8")) if plan.is_file() else {}
            if recorded.get("plan_sha256") != digest or tuple(recorded.get("columns", ())) \
                    != self.columns:
                raise ResumeRefused(f"{self.folder} holds no table of this sweep to resume "
                                    "(its sweep file, network or worlds changed, or it never "
                                    "started here): run without --resume")
            for name, store in ((TABLE, self.rows), (TIMING, self.timings)):
                for row in _complete_rows(self.folder / name)[1:]:
                    if row and row[0].isdigit():
                        store.setdefault(int(row[0]), tuple(row))
        self.done = set(self.rows)
        plan.write_text(json.dumps({"plan_sha256": digest, "columns": list(self.columns)},
                                   indent=1) + "\n", encoding="utf-8")
        # Rewritten in run order: what a crash left after the last complete row goes.
        self._rewrite()
        self.table = open(self.folder / TABLE, "a", encoding="utf-8")
        self.timing = open(self.folder / TIMING, "a", encoding="utf-8")

    def append(self, row: tuple[str, ...], timing: tuple[str, ...]) -> None:
        """Add a finished run's row and timing, on disk before this returns."""
        index = int(row[0])
        if index in self.rows:  # a run reported twice is written once
            return
        self.rows[index], self.timings[index] = tuple(row), tuple(timing)
        for stream, cells in ((self.table, row), (self.timing, timing)):
            stream.write(_line(cells))
            stream.flush()
            os.fsync(stream.fileno())

    def finish(self) -> None:
        """Close the files and rewrite them in run order; write the Parquet copy."""
        self.table.close()
        self.timing.close()
        self._rewrite()
        self._parquet()

    def _rewrite(self) -> None:
        for name, columns, store in ((TABLE, self.columns, self.rows),
                                     (TIMING, TIMING_COLUMNS, self.timings)):
            path = self.folder / name
            aside = path.with_name(path.name + ".tmp")
            with open(aside, "w", encoding="utf-8") as stream:
                stream.write(_line(columns))
                stream.writelines(_line(store[k]) for k in sorted(store))
                stream.flush()
                os.fsync(stream.fileno())
            os.replace(aside, path)

    def _parquet(self) -> None:
        try:
            import pyarrow as arrow
            import pyarrow.parquet as parquet
        except ImportError:
            return
        ordered = [self.rows[k] for k in sorted(self.rows)]
        table = arrow.table({name: typed([row[k] for row in ordered])
                             for k, name in enumerate(self.columns)})
        parquet.write_table(table, self.folder / PARQUET)


def typed(cells: list[str]) -> list:
    """A column's CSV cells as the values a data frame wants: integers, numbers or text.

    A column whose every cell is an integer becomes int, one whose every cell is a number (an
    empty cell a missing one) float, any other stays text, so `runs.parquet` loads with numeric
    columns where `runs.csv` has them.

    >>> typed(["0", "12"]), typed(["0.5", "", "inf"]), typed(["time", "goals"])
    ([0, 12], [0.5, None, inf], ['time', 'goals'])
    """
    for kind in (int, float):
        try:
            values = [kind(cell) if cell != "" else None for cell in cells]
        except ValueError:
            continue
        if kind is float or None not in values:
            return values
    return list(cells)
