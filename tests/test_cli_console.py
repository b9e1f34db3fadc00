"""What the command line prints around a run: -q and -v, the progress bar, the summary."""

from __future__ import annotations

import io
import math
import subprocess
import sys
from pathlib import Path

from ib2c.cli.main import main
from ib2c.cli.progress import ProgressBar
from ib2c.cli.sim_command import run_summary, turned

ROOT = Path(__file__).resolve().parent.parent
NETWORK = ROOT / "examples" / "01_turn_and_stop" / "network.yaml"
ROBOT = ROOT / "examples" / "robots" / "diff_small.yaml"
# A robot asked to turn and never to move: bearing stays 0.5 rad, the stop sees no obstacle.
TURNING = ["--robot", str(ROBOT), "--bind", "go=1", "--bind", "bearing=0.5",
           "--bind", "distance=4", "--bind", "vx=v*0", "--bind", "omega=rot", "--no-plots"]


def test_progress_bar_ends_full_when_the_run_stops_early():
    stream = io.StringIO()
    bar = ProgressBar("net", stream=stream, enabled=True)
    for done in range(1, 31):  # a stop condition after 30 of 100 cycles
        bar(done, 100)
    assert "100%" not in stream.getvalue()
    bar.finish()
    assert stream.getvalue().rstrip().split("\r")[-1].count("100/100") == 1
    assert "100%" in stream.getvalue()


def test_progress_bar_is_silent_off_a_terminal():
    stream = io.StringIO()
    bar = ProgressBar("net", stream=stream)  # a StringIO is not a terminal
    bar(5, 10)
    bar.finish()
    assert stream.getvalue() == ""


def test_turned_unwraps_the_heading():
    step = 0.3
    pose = [(k * 0.1, 0.0, 0.0, math.remainder(k * step, 2 * math.pi)) for k in range(50)]
    assert math.isclose(turned(pose), 49 * step, rel_tol=1e-9)


def test_summary_of_a_robot_turning_in_place_in_a_world_without_goals(tmp_path, capsys):
    assert main(["sim", str(NETWORK), *TURNING, "--seconds", "1", "-o", str(tmp_path)]) == 0
    summary = capsys.readouterr().out.splitlines()[0]
    assert "turned" in summary and "goals" not in summary


def test_quiet_prints_nothing_and_verbose_adds_details(tmp_path, capsys):
    assert main(["-q", "sim", str(NETWORK), *TURNING, "--seconds", "0.2",
                 "-o", str(tmp_path)]) == 0
    captured = capsys.readouterr()
    assert (captured.out, captured.err) == ("", "")
    assert main(["sim", str(NETWORK), *TURNING, "--seconds", "0.2", "-o", str(tmp_path),
                 "-v"]) == 0
    captured = capsys.readouterr()
    assert "10 cycles in" in captured.err and "wrote" in captured.out
    assert main(["check", "-q", str(NETWORK)]) == 0


def test_summary_wording():
    assert run_summary("n", 1.0, "pymunk", 2.0, 0.0, 1, 2, 3).endswith(
        "2.00 m travelled, 1 collision, 2/3 goals reached")


def test_pybullet_prints_no_build_banner(tmp_path):
    result = subprocess.run([sys.executable, "-m", "ib2c", "sim", str(NETWORK), *TURNING,
                             "--backend", "pybullet", "--seconds", "0.2", "-o", str(tmp_path)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "build time" not in result.stdout + result.stderr
    assert result.stdout.startswith("turn_and_stop: 0.20 s simulated on pybullet")
