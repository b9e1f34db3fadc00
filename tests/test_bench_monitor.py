"""The monitor benchmark runs end to end: every contender reported, the page got frames."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def consistent(ratio: str, top: str, bottom: str) -> bool:
    """Whether a printed ratio fits the printed times, all three rounded to 3 decimals."""
    low = (float(top) - 5e-4) / (float(bottom) + 5e-4)
    high = (float(top) + 5e-4) / (float(bottom) - 5e-4)
    return low - 5e-4 <= float(ratio) <= high + 5e-4


def test_bench_monitor_reports_every_contender() -> None:
    result = subprocess.run([sys.executable, "-m", "bench.bench_monitor", "--seconds", "2",
                             "--passes", "1"],
                            cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    cycles, frames = map(int, re.search(r"flagship, (\d+) cycles; the page read (\d+) frames",
                                        result.stdout).groups())
    assert cycles == 100  # 2 s at dt = 20 ms
    assert frames >= 1
    rows = {fields[0]: fields[1:] for fields in (
        [f.strip() for f in line.strip("|").split("|")] for line in result.stdout.splitlines()
        if line.startswith("| ") and not line.startswith("| contender"))}
    assert set(rows) == {"loop", "monitor, no page", "monitor, one page"}
    for name, (wall, wall_ratio, cpu, cpu_ratio, share) in rows.items():
        assert float(wall) > 0 and float(cpu) > 0, name
        assert consistent(wall_ratio, wall, rows["loop"][0]), name
        assert consistent(cpu_ratio, cpu, rows["loop"][2]), name
        assert (share == "—") == (name == "loop"), name
