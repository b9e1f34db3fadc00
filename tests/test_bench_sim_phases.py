"""The phase benchmark of `ib2c sim` stamps every phase in the parent and in its children."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_bench_sim_phases_reports_every_phase() -> None:
    result = subprocess.run([sys.executable, "-m", "bench.bench_sim_phases", "--seconds", "2",
                             "--rounds", "1"], cwd=ROOT, capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stderr
    rows = {fields[0]: float(fields[1]) for fields in (
        [f.strip() for f in line.strip("|").split("|")] for line in result.stdout.splitlines()
        if line.startswith("| ") and not line.startswith("| phase"))}
    assert set(rows) == {"start-up to the check", "check (from its cache)", "controller",
                         "loop", "parent up to the loop's end", "trajectory.png",
                         "behaviours.png", "writing child, whole run",
                         "critical path on two free cores"}
    assert all(cpu > 0 for cpu in rows.values()), rows
    # The parent's phases add up to at most its CPU at the end of the loop; the plots, drawn
    # beside each other, add the longer one.
    assert rows["start-up to the check"] + rows["loop"] <= rows["parent up to the loop's end"]
    assert abs(rows["critical path on two free cores"] - rows["parent up to the loop's end"]
               - max(rows["trajectory.png"], rows["behaviours.png"])) < 2e-3
