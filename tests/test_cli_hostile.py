"""Hostile flags and files at the command line: a clear refusal, never a traceback or a hang."""

from __future__ import annotations

import pytest

from ib2c.cli.main import main
from tests.helpers import FIXTURES

ROOT = FIXTURES.parent.parent
FLAGSHIP = ROOT / "examples" / "05_flagship_explorer" / "network.yaml"
WORLD = ROOT / "examples" / "worlds" / "two_rooms.yaml"
SMALL = ROOT / "examples" / "01_turn_and_stop" / "network.yaml"


def _exit(argv: list[str]) -> int:
    try:
        return main(argv)
    except SystemExit as stop:  # argparse refuses with exit status 2
        return int(stop.code)


@pytest.mark.parametrize("flags", [
    ["--seed", "-1"], ["--seed", "2e3"], ["--seed", str(2**64)], ["--seed", "١"],
    ["--seconds", "nan"], ["--seconds", "inf"], ["--seconds", "-1"], ["--seconds", "0"],
    ["--seconds", "1_0"], ["--start", "nan,nan,nan"], ["--start", "1,1"],
    ["--start", "1,1,inf"], ["--max-collisions", "-1"],
])
def test_sim_refuses_bad_flags_as_usage_errors(tmp_path, capsys, flags):
    code = _exit(["sim", str(SMALL), "--robot", str(SMALL.parent / "robot.yaml"), "--no-plots",
                  "-o", str(tmp_path), *flags])
    error = capsys.readouterr().err
    assert code == 2 and "Traceback" not in error
    assert f"argument {flags[0]}" in error
    assert not any(tmp_path.iterdir())


def test_sim_refuses_a_run_longer_than_its_record(tmp_path, capsys):
    code = _exit(["sim", str(FLAGSHIP), "--world", str(WORLD), "--seconds", "1e300",
                  "--no-plots", "-o", str(tmp_path)])
    error = capsys.readouterr().err
    assert code == 2
    assert "may have at most" in error and "run shorter pieces" in error


@pytest.mark.parametrize("start", ["0,0,0", "4,1,0", "2.0,2.2,1.0", "1.2,4.2,0", "1.2,3.9,0"])
def test_sim_refuses_a_start_inside_an_obstacle(tmp_path, capsys, start):
    code = _exit(["sim", str(FLAGSHIP), "--world", str(WORLD), "--start", start,
                  "--no-plots", "-o", str(tmp_path)])
    error = capsys.readouterr().err
    assert code == 1 and "overlaps an obstacle" in error


def test_trace_refuses_a_bad_tolerance_and_a_broken_expectation(tmp_path, capsys):
    inputs = tmp_path / "in.csv"
    inputs.write_text("bearing,distance,go\n0,1,1\n")
    assert _exit(["trace", str(SMALL), "--inputs", str(inputs), "-o", str(tmp_path / "o.csv"),
                  "--expect", str(inputs), "--tolerance", "nan"]) == 2
    broken = tmp_path / "broken.csv"
    broken.write_bytes(b"cycle,v\n0,\x00\n")
    assert _exit(["trace", str(SMALL), "--inputs", str(inputs), "-o", str(tmp_path / "o.csv"),
                  "--expect", str(broken)]) == 1
    assert "not a trace" in capsys.readouterr().err


def test_trace_reports_undecodable_bytes_as_a_cell(tmp_path, capsys):
    inputs = tmp_path / "in.csv"
    inputs.write_bytes(b"bearing,distance,go\n0,\xff\xfe,1\n")
    assert _exit(["trace", str(SMALL), "--inputs", str(inputs), "-o", str(tmp_path / "o.csv")]) \
        == 1
    assert "in.csv:2:2: `\\udcff\\udcfe` is not a number" in capsys.readouterr().err


def test_diagnostics_and_messages_escape_terminal_controls(tmp_path, capsys):
    network = tmp_path / "esc.yaml"
    network.write_text('ib2c: 1\nnetwork: s\n"\\e[31mred\\u202e": 1\ninputs:\n  "x\\r\\e[2J": {}\n')
    assert _exit(["check", str(network)]) == 1
    assert _exit(["skills", "\x1b[2J" + "x" * 500]) == 2
    assert _exit(["explain", str(SMALL), "\x1b]0;title\x07"]) == 2
    error = capsys.readouterr()
    for text in (error.out, error.err):
        assert "\x1b" not in text and "\r" not in text and "\u202e" not in text
    assert "unknown key `\\x1b[31mred\\u202e`" in error.out
    assert len(error.err.splitlines()[0]) < 200


@pytest.mark.parametrize("path", ["/dev/zero", "/", "a" * 300 + ".yaml", "missing.yaml"])
def test_a_path_that_is_not_a_readable_file_is_a_usage_error(capsys, path):
    assert _exit(["check", path]) == 2
    assert _exit(["graph", path, "-o", "x.svg"]) == 2
    error = capsys.readouterr().err
    assert "Traceback" not in error and error.count("ib2c: ") == 2


def test_trace_refuses_devices_and_survives_a_full_disk(tmp_path, capsys):
    inputs = tmp_path / "in.csv"
    inputs.write_text("bearing,distance,go\n0,1,1\n")
    out = str(tmp_path / "o.csv")
    assert _exit(["trace", str(SMALL), "--inputs", "/dev/zero", "-o", out]) == 2
    assert _exit(["trace", str(SMALL), "--inputs", str(inputs), "-o", out, "--expect",
                  "/dev/zero"]) == 2
    assert _exit(["trace", str(SMALL), "--inputs", str(inputs), "-o", "/dev/full"]) == 2
    error = capsys.readouterr().err
    assert error.count("is not a regular file") == 2 and "No space left on device" in error


@pytest.mark.parametrize("flags, code, message", [
    (["--start", "1e300,0,0"], 2, "within 100000 m"),
    (["--bind", "v=zzz"], 1, "bound to `zzz`, which is not a network output"),
    (["--bind", "zzz=front"], 1, "neither a network input"),
    (["--bind", "distance=nan"], 1, "a constant input is finite"),
    (["--bind", "distance=1e300"], 1, "a constant input is finite"),
    (["--bind", "omega=rot*nan"], 1, "scale must be finite"),
])
def test_sim_refuses_absurd_starts_and_bindings(tmp_path, capsys, flags, code, message):
    assert _exit(["sim", str(SMALL), "--robot", str(SMALL.parent / "robot.yaml"), "--no-plots",
                  "--seconds", "0.1", "-o", str(tmp_path), *flags]) == code
    assert message in capsys.readouterr().err


def test_a_diagnostic_on_a_huge_line_shows_a_window(tmp_path, capsys):
    network = tmp_path / "long.yaml"
    network.write_text("ib2c: 1\nnetwork: s\n" + "xé" * 500_000 + ": 1\n", encoding="utf-8")
    assert _exit(["check", str(network)]) == 1
    out = capsys.readouterr().out
    assert "error[" in out and "…" in out and len(out) < 5000
