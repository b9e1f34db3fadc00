"""The simulator benchmark runs end to end and reports every contender."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from ib2c.runtime.compiled_controller import compiler

ROOT = Path(__file__).resolve().parent.parent


def test_bench_sim_reports_every_contender() -> None:
    result = subprocess.run([sys.executable, "-m", "bench.bench_sim", "--seconds", "2",
                             "--passes", "1", "--backends", "pymunk"],
                            cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    rows = {fields[0]: fields[1:] for fields in (
        [f.strip() for f in line.strip("|").split("|")] for line in result.stdout.splitlines()
        if line.startswith("| ") and not line.startswith("| contender"))}
    expected = {"bare pymunk", "loop pymunk", "loop pymunk, generated Python", "command",
                "command, no plots", "start-up and check"}
    if compiler() is not None:
        expected.add("loop pymunk, compiled C++")
    assert set(rows) == expected
    for name, (simulated, wall, speed, cpu, cpu_speed) in rows.items():
        assert float(simulated) == 2.0, name
        for time, factor in ((wall, speed), (cpu, cpu_speed)):
            assert float(time) > 0 and abs(float(factor) - 2.0 / float(time)) < \
                1e-3 * float(factor) + 0.1, name
