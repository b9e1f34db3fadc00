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
    contenders, targets = result.stdout.split("| target |")
    rows = {fields[0]: fields[1:] for fields in (
        [f.strip() for f in line.strip("|").split("|")] for line in contenders.splitlines()
        if line.startswith("| ") and not line.startswith("| contender"))}
    expected = {"bare pymunk", "loop pymunk", "loop pymunk, generated Python", "command",
                "command, no plots", "start-up and check"}
    if compiler() is not None:
        expected.add("loop pymunk, compiled C++")
    assert set(rows) == expected
    # The targets judged: the loop with the default controller, the whole command.
    judged = {fields[0]: fields[1:] for fields in (
        [f.strip() for f in line.strip("|").split("|")] for line in targets.splitlines()[2:]
        if line.startswith("| "))}
    default = "compiled C++" if compiler() is not None else "generated Python"
    assert set(judged) == {f"control loop on pymunk ({default}, wall)",
                           "whole `ib2c sim` with plots (wall)"}
    assert all(verdict in ("met", "not met") for *_, verdict in judged.values())
    for name, (simulated, wall, speed, cpu, cpu_speed) in rows.items():
        assert float(simulated) == 2.0, name
        for time, factor in ((wall, speed), (cpu, cpu_speed)):
            assert float(time) > 0 and abs(float(factor) - 2.0 / float(time)) < \
                1e-3 * float(factor) + 0.1, name


def test_the_command_rows_count_the_pymunk_run_without_its_loop_row(monkeypatch, capsys) -> None:
    # `ib2c sim` runs on pymunk: with only pybullet's loop timed, the commands' simulated time
    # is still the pymunk run's (which ends at its last goal), not `--seconds`.
    import bench.bench_sim as bench_sim
    from ib2c.runtime.simulation import SimulationResult

    def loop(backend: str, seconds: float, controller: str = "interpreter"):
        cycles = {"pymunk": 75, "pybullet": 80}[backend]  # goals reached before 2 s
        result = SimulationResult("n", 0.02, (), ("cycle",))
        result.pose = [(k * 0.02, 0.0, 0.0, 0.0) for k in range(cycles)]
        return 1.0, result, 1.0

    monkeypatch.setattr(bench_sim, "control_loop", loop)
    monkeypatch.setattr(bench_sim, "whole_command",
                        lambda seconds, plots, package=None: (0.5, 0.25))
    monkeypatch.setattr(bench_sim, "check_command", lambda package=None: (0.5, 0.25))
    monkeypatch.setattr(bench_sim, "compiler", lambda: None)
    assert bench_sim.main(["--seconds", "2", "--passes", "1", "--backends", "pybullet"]) == 0
    rows = {fields[0]: fields[1] for fields in (
        [f.strip() for f in line.strip("|").split("|")] for line in capsys.readouterr().out
        .splitlines() if line.startswith("| ") and not line.startswith("| contender"))}
    assert float(rows["loop pybullet"]) == 80 * 0.02
    assert float(rows["command"]) == float(rows["command, no plots"]) == 75 * 0.02
