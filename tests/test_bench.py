"""The benchmark runs end to end on a small network and reports every contender."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from tests.cpp_support import have_compiler

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_bench_cycle_reports_a_row_per_size() -> None:
    result = subprocess.run([sys.executable, "-m", "bench.bench_cycle", "--sizes", "10",
                             "--profiles", "typical", "--inputs", "smooth", "--cycles", "50"],
                            cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    rows = [line for line in result.stdout.splitlines() if line.startswith("typical")]
    assert len(rows) == 1
    fields = rows[0].replace("|", " ").split()
    # profile size inputs, five cycle times (the bare leaf's last), C++ and hand-written
    # ns/node, floor ns, five ratios, three compile times, the vectorised time and its ratio
    numbers = [float(f) for f in fields[3:16]]
    assert all(value > 0 for value in numbers), rows[0]
    assert fields[16].endswith("s")
    # ib2c generate's seconds for the network, both languages, and per 1000 behaviours.
    generated = [line for line in result.stdout.splitlines() if line.startswith("| typical |")]
    assert len(generated) == 1
    assert all(float(f) > 0 for f in generated[0].strip("|").split("|")[2:])


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
def test_bench_fastslam_contenders_agree() -> None:
    result = subprocess.run([sys.executable, "-m", "bench.bench_fastslam", "--particles", "20",
                             "--steps", "6", "--passes", "1"],
                            cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    rows = [line for line in result.stdout.splitlines() if line.startswith("| 20 |")]
    assert len(rows) == 2  # the contenders' table, then the list filter's
    fields = [f.strip() for f in rows[0].strip("|").split("|")]
    assert all(float(f) > 0 for f in fields[1:6]), rows[0]
    # the last column: "x, y (loop difference; C++ difference)"
    loop_gap, cpp_gap = fields[6].split("(")[1].rstrip(")").split(";")
    assert float(loop_gap) < 1e-9 and float(cpp_gap) < 1e-9, rows[0]
    # the second table: the skill's list filter, its estimate the C++ one's to the bit
    (lists,) = [line for line in result.stdout.splitlines()
                if line.startswith("| 20 |") and line.endswith("| yes |")]
    assert float(lists.split("|")[2]) > 0, lists

def test_bench_occupancy_agrees_on_a_tiny_grid() -> None:
    result = subprocess.run([sys.executable, "-m", "bench.bench_occupancy", "--columns", "60",
                             "--rows", "50", "--beams", "36", "--repeats", "1"],
                            cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    exact = next(line for line in lines if line.startswith("  skill in Python vs C++"))
    assert "(0 of 3000)" in exact, result.stdout
    against = next(line for line in lines if line.startswith("  library vs numpy ref"))
    share = float(against.split(":")[1].split("%")[0])
    assert 0.0 <= share < 10.0, result.stdout  # the two ways of marking cells mostly agree
    assert "observed: library 0" not in against, result.stdout
