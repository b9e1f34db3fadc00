"""Rung 19: the explorer maps a flat it has no map of and stops when nothing is left to see.

One run of about a minute of simulated time (some 15 s of CPU time): the free space the laser
has seen and the collisions are measured by the simulator from the true poses, which the network
never reads. And 15 s out of a corner of the office that once held the robot for good.
"""

from __future__ import annotations

from ib2c.cli.main import main

EXPLORER = "examples/19_explorer/network.yaml"
FLAT = "tests/worlds/flat.yaml"


def test_the_explorer_sees_the_flat_and_stops_by_itself(tmp_path, capsys):
    assert main(["sim", EXPLORER, "--world", FLAT, "--seconds", "150", "--until", "explored",
                 "--max-collisions", "0", "--no-plots", "-o", str(tmp_path)]) == 0
    report = capsys.readouterr().out
    summary = report.splitlines()[0]
    assert "0 collisions" in summary
    seconds = float(summary.split(": ", 1)[1].split(" s simulated")[0])
    assert seconds < 150.0  # ended by `explored`, not by the time limit
    line = next(line for line in report.splitlines() if line.startswith("exploration: "))
    seen = float(line.split("exploration: ")[1].split(" %")[0])
    error = float(line.split("(`pose`) ")[1].split(" m")[0])
    assert seen >= 90.0, line
    assert error < 0.1, line


def test_the_explorer_turns_out_of_a_corner_with_its_plan_behind_it(tmp_path, capsys):
    """Facing the corner between the office's pillar and table, both avoidances active: the
    network with the avoidance inhibiting face_plan stood there for good (0.04 m in 15 s)."""
    assert main(["sim", EXPLORER, "--world", "examples/worlds/office.yaml", "--start",
                 "5.6,5.1,0.785", "--seconds", "15", "--max-collisions", "0", "--no-plots",
                 "-o", str(tmp_path)]) == 0
    summary = capsys.readouterr().out.splitlines()[0]
    travelled = float(summary.split(" s simulated on pymunk, ")[1].split(" m travelled")[0])
    assert "0 collisions" in summary
    assert travelled > 1.0, summary


def test_until_names_an_output(capsys):
    assert main(["sim", EXPLORER, "--world", FLAT, "--seconds", "1", "--until", "nothing",
                 "--no-plots"]) == 2
    assert "--until nothing: not an output of `explorer`" in capsys.readouterr().err
