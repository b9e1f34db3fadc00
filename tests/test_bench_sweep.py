"""The sweep benchmark runs end to end on 1 and 2 workers and finds the same table."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("distributed")

ROOT = Path(__file__).resolve().parent.parent


def test_bench_sweep_reports_both_worker_counts() -> None:
    result = subprocess.run([sys.executable, "-m", "bench.bench_sweep", "--seconds", "1",
                             "--seeds", "1"], cwd=ROOT, capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stderr
    assert "flagship: 2 runs of at most 1 s simulated" in result.stdout
    rows = [[cell.strip() for cell in line.strip("|").split("|")]
            for line in result.stdout.splitlines() if line.startswith("| ")
            and not line.startswith("| workers")]
    assert [row[0] for row in rows] == ["1", "2"]
    for row in rows:
        startup, wall, cpu, rate = (float(v) for v in row[2:6])
        # Every figure is printed to 0.01: the rate recomputed from the rounded CPU and wall
        # times may differ from the printed one by that rounding, carried through cpu / wall.
        slack = 0.005 + 0.005 * (1 + cpu / wall) / (wall - 0.005)
        assert startup > 0 and wall > 0 and cpu > 0 and abs(rate - cpu / wall) <= slack
        assert row[-1] == "same"
    assert "speed-up 2 workers / 1:" in result.stdout
