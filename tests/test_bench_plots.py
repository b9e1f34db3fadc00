"""The plots benchmark draws with the current modules and with those of a git revision."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_bench_plots_times_both_contenders() -> None:
    result = subprocess.run([sys.executable, "-m", "bench.bench_plots", "--seconds", "1",
                             "--passes", "1", "--baseline", "HEAD"],
                            cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    rows = {fields[0]: fields[1:] for fields in (
        [f.strip() for f in line.strip("|").split("|")] for line in result.stdout.splitlines()
        if line.startswith("| ") and not line.startswith("| plots of"))}
    assert set(rows) == {"current", "baseline HEAD"}
    assert all(float(wall) > 0 and float(cpu) > 0 for wall, cpu in rows.values())


def test_bench_plot_child_times_both_contenders() -> None:
    result = subprocess.run([sys.executable, "-m", "bench.bench_plot_child", "--seconds", "1",
                             "--passes", "1", "--baseline", "HEAD"],
                            cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    rows = {fields[0]: fields[1:] for fields in (
        [f.strip() for f in line.strip("|").split("|")] for line in result.stdout.splitlines()
        if line.startswith("| ") and not line.startswith("| contender"))}
    assert set(rows) == {"current", "HEAD"}
    assert all(float(wall) > 0 and float(cpu) > 0 for wall, cpu in rows.values())
    assert "current : baseline per pass: wall " in result.stdout
