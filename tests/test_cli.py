"""The command line: exit codes, JSON diagnostics, traces, schema, skills."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import pytest

from ib2c.cli.main import main
from tests.helpers import FIXTURES

IB2C = [sys.executable, "-m", "ib2c"]


def test_check_clean_and_errors(capsys):
    assert main(["check", str(FIXTURES / "turn_and_stop.yaml")]) == 0
    assert main(["check", str(FIXTURES / "loop_bad_algebraic.yaml")]) == 1
    out = capsys.readouterr().out
    assert "loop_bad_algebraic.yaml:13:27: error[E301]" in out and "^^^^^^^^" in out


def test_check_missing_file_is_usage_error(capsys):
    assert main(["check", "does/not/exist.yaml"]) == 2


def test_check_json_is_the_spec_shape():
    result = subprocess.run([*IB2C, "check", "--format", "json",
                             str(FIXTURES / "stimulation_bad_rating.yaml")],
                            capture_output=True, text=True)
    assert result.returncode == 1
    data = json.loads(result.stdout)
    (diagnostic,) = [d for d in data["diagnostics"] if d["severity"] == "error"]
    assert set(diagnostic) >= {"code", "severity", "file", "line", "column", "message", "hint"}
    assert (diagnostic["code"][:2], diagnostic["line"], diagnostic["severity"]) == (
        "P5", 19, "error")


def test_trace_round_trip(tmp_path):
    inputs = tmp_path / "in.csv"
    inputs.write_text("bearing,distance,go,ignored\n0.4,4,1,x\n-0.4,0.65,1,y\n0,0.1,0,z\n")
    out = tmp_path / "out.csv"
    assert main(["trace", str(FIXTURES / "turn_and_stop.yaml"), "--inputs", str(inputs),
                 "-o", str(out)]) == 0
    rows = list(csv.DictReader(out.open()))
    assert [r["cycle"] for r in rows] == ["0", "1", "2"]
    assert rows[0]["v"] == "0.4" and rows[0]["rot"] == "0.25"
    assert float(rows[2]["stop.activity"]) == 1.0
    header = out.read_text().splitlines()[0].split(",")
    assert header[:3] == ["cycle", "v", "rot"]
    assert "turn_to_target.iota" in header and "fuse_rot.target_rating" in header


def test_trace_missing_column(tmp_path, capsys):
    inputs = tmp_path / "in.csv"
    inputs.write_text("bearing,go\n0.4,1\n")
    assert main(["trace", str(FIXTURES / "turn_and_stop.yaml"), "--inputs", str(inputs)]) == 1
    assert "missing input column `distance`" in capsys.readouterr().err


def test_trace_bad_number(tmp_path, capsys):
    inputs = tmp_path / "in.csv"
    inputs.write_text("bearing,distance,go\n0.4,far,1\n")
    assert main(["trace", str(FIXTURES / "turn_and_stop.yaml"), "--inputs", str(inputs)]) == 1
    assert "in.csv:2:2" in capsys.readouterr().err


def test_trace_unwritable_violations_file_is_a_usage_error(tmp_path, capsys):
    inputs = tmp_path / "in.csv"
    inputs.write_text("bearing,distance,go\n0.4,4,1.5\n")  # go outside [0, 1] is a violation
    target = tmp_path / "missing" / "violations.txt"
    assert main(["trace", str(FIXTURES / "turn_and_stop.yaml"), "--inputs", str(inputs),
                 "-o", str(tmp_path / "out.csv"), "--violations", str(target)]) == 2
    assert f"ib2c: {target}: No such file or directory" in capsys.readouterr().err


def test_trace_refuses_a_network_with_errors(tmp_path, capsys):
    inputs = tmp_path / "in.csv"
    inputs.write_text("x\n1\n")
    assert main(["trace", str(FIXTURES / "loop_bad_algebraic.yaml"), "--inputs",
                 str(inputs)]) == 1
    assert "E301" in capsys.readouterr().err


def test_schema_is_json_schema(capsys):
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert schema["title"] == "ib2c network"
    assert "behaviours" in schema["properties"] and "ib2c" in schema["required"]


def test_skills_listing(capsys):
    assert main(["skills", "--format", "json"]) == 0
    names = {s["name"] for s in json.loads(capsys.readouterr().out)}
    assert "behaviour.turn_to_bearing" in names
    assert main(["skills", "behaviour.stop_at_distance"]) == 0
    assert "d_stop" in capsys.readouterr().out
    assert main(["skills", "behaviour.nope"]) == 2


def test_skills_json_is_strict_and_every_loop_side_skill_is_there(capsys):
    assert main(["skills", "--format", "json"]) == 0
    text = capsys.readouterr().out
    # Strict JSON: no Infinity or NaN, which Python's parser would otherwise accept.
    data = json.loads(text, parse_constant=lambda word: pytest.fail(f"{word} in the JSON"))
    kinds: dict[str, set] = {}
    for skill in data:
        kinds.setdefault(skill["kind"], set()).add(skill["name"])
        assert skill["cpp"] is not None, f"{skill['name']} has no C++ counterpart"
    drives = ("differential", "tricycle", "ackermann", "double_ackermann", "synchro",
              "omni_two_steered", "omni_steered", "mecanum", "generalized_omni")
    assert {f"kinematics.{d}.inverse" for d in drives} == kinds["actuation"]
    assert {f"kinematics.{d}.forward" for d in drives} <= kinds["sensing"]
    assert {"sensing.encoder_speed", "sensing.compass_heading", "sensing.inclinometer",
            "sensing.gyro_heading", "sensing.strapdown", "sensing.infrared_range",
            "sensing.sonar_range", "sensing.laser_range", "sensing.safety_fence",
            "sensing.scan_clearances", "sensing.wall_direction", "sensing.wall_line",
            "sensing.box_feature", "sensing.scan_edges", "localization.three_bearings",
            "localization.trilateration", "localization.twin_laser_beacon",
            "localization.odometry", "localization.dead_reckoning",
            "localization.visual_odometry", "localization.kalman", "localization.ekf",
            "localization.gps_local"} <= kinds["sensing"]
    infinite = next(s for s in data if s["name"] == "kinematics.differential.inverse")
    limit = next(p for p in infinite["params"] if p["name"] == "max_wheel_rate")
    assert limit["default"] is None  # inf: no limit
    scan = next(s for s in data if s["name"] == "sensing.scan_clearances")
    assert scan["inputs"][0]["shape"] == ["beams"] and scan["sizes"][0]["name"] == "beams"
    assert main(["skills"]) == 0
    listing = capsys.readouterr().out.splitlines()
    assert [line for line in listing if not line.startswith(" ")] == [
        f"sensing ({len(kinds['sensing'])}):", f"behaviour ({len(kinds['behaviour'])}):",
        f"actuation ({len(kinds['actuation'])}):"]


@pytest.mark.parametrize("args", [[], ["check"], ["trace", "x.yaml"]])
def test_usage_errors(args):
    with pytest.raises(SystemExit) as exc:
        code = main(args)
        raise SystemExit(code)
    assert exc.value.code == 2


def test_trace_identical_under_hash_seeds(tmp_path):
    inputs = tmp_path / "in.csv"
    inputs.write_text("front,bump\n" + "".join(f"{d / 10},{d % 3 == 0:d}\n" for d in range(40)))
    outputs = []
    for seed in ("0", "1", "4242"):
        out = tmp_path / f"out{seed}.csv"
        subprocess.run([*IB2C, "trace", str(FIXTURES / "grouped_drive.yaml"), "--inputs",
                        str(inputs), "-o", str(out)], check=True,
                       env={**__import__("os").environ, "PYTHONHASHSEED": seed})
        outputs.append(out.read_bytes())
    assert outputs[0] == outputs[1] == outputs[2]


def test_trace_expect_compares(tmp_path, capsys):
    inputs = tmp_path / "in.csv"
    inputs.write_text("bearing,distance,go\n0.4,4,1\n-0.4,0.65,1\n")
    out = tmp_path / "out.csv"
    net = str(FIXTURES / "turn_and_stop.yaml")
    assert main(["trace", net, "--inputs", str(inputs), "-o", str(out)]) == 0
    expected = tmp_path / "expected.csv"
    expected.write_text(out.read_text())
    assert main(["trace", net, "--inputs", str(inputs), "-o", str(tmp_path / "again.csv"),
                 "--expect", str(expected)]) == 0
    lines = expected.read_text().splitlines()
    cells = lines[2].split(",")
    cells[1] = repr(float(cells[1]) + 1e-9)
    expected.write_text("\n".join([*lines[:2], ",".join(cells), *lines[3:]]) + "\n")
    assert main(["trace", net, "--inputs", str(inputs), "-o", str(tmp_path / "again.csv"),
                 "--expect", str(expected)]) == 1
    assert "column `v` at cycle 1" in capsys.readouterr().err
    assert main(["trace", net, "--inputs", str(inputs), "-o", str(tmp_path / "again.csv"),
                 "--expect", str(expected), "--tolerance", "1e-6"]) == 0


def test_syntax_errors_show_their_source_line(tmp_path, capsys):
    path = tmp_path / "dup.yaml"
    path.write_text("ib2c: 1\nnetwork: n\ndt: 0.1\ndt: 0.2\n")
    assert main(["check", str(path)]) == 1
    out = capsys.readouterr().out
    assert "error[E107]" in out and "    4 | dt: 0.2" in out and "^" in out


def test_sim_writes_violations(tmp_path, capsys):
    net = tmp_path / "net.yaml"
    net.write_text("""ib2c: 1
network: drift
inputs: {front: {unit: m, range: [0, 10]}}
behaviours:
  crawl:
    stimulation: 1
    inputs: {d: front}
    outputs: {v: 0.1, probe: 0 / (d - d)}
    rating: 0
    activity: 0.5 * iota
  hold:
    stimulation: 1
    inhibition: [crawl]
    outputs: {v: 0}
    rating: 0
    activity: iota
  fuse_v:
    fusion: maximum
    channels: [crawl, hold]
    fuse: [v]
    stimulation: 1
outputs: {v: fuse_v.v}
""")
    violations = tmp_path / "violations.txt"
    code = main(["sim", str(net), "--robot", "examples/robots/diff_small.yaml", "--world",
                 "examples/worlds/corridor.yaml", "--seconds", "2", "-o", str(tmp_path / "out"),
                 "--violations", str(violations)])
    assert code == 0
    lines = violations.read_text().splitlines()
    assert lines and all(": crawl: output crawl.probe is nan" in line for line in lines)
    assert "monitors: non_finite:" in capsys.readouterr().out


def test_help_imports_no_subcommand_module():
    probe = ("import sys\nfrom ib2c.cli.main import main\n"
             "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
             "print(sorted(m for m in sys.modules if m.startswith('ib2c.cli.')\n"
             "             and m.endswith('_command') or m.startswith('ib2c.designer')))")
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                            check=True)
    assert "check" in result.stdout and "generate" in result.stdout  # the commands are listed
    assert result.stdout.strip().splitlines()[-1] == "[]"


def test_only_the_chosen_subcommand_is_configured():
    from ib2c.cli.main import parser

    _, handlers = parser(["skills", "--format", "json"])
    assert list(handlers) == ["skills"]
    _, everything = parser()
    assert "check" in everything and "generate" in everything


def test_a_fault_of_ib2c_itself_is_one_line_and_exit_70(monkeypatch, capsys):
    """An exception no handler expected: no traceback, exit 70; -v shows the traceback."""
    import ib2c.cli.check_command as check_command

    def broken(args):
        raise ValueError("a bug in a rule")

    monkeypatch.setattr(check_command, "run", broken)
    assert main(["check", str(FIXTURES / "turn_and_stop.yaml")]) == 70
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "ib2c check: internal error: ValueError: a bug in a rule" in err
    assert main(["-v", "check", str(FIXTURES / "turn_and_stop.yaml")]) == 70
    err = capsys.readouterr().err
    assert "Traceback" in err and 'raise ValueError("a bug in a rule")' in err


def _script(snippet: str) -> subprocess.CompletedProcess:
    """`snippet`, then the console script's `script()` checking a network, in a process."""
    network = str(FIXTURES / "turn_and_stop.yaml")
    code = ("import sys\nfrom ib2c.cli.main import script\n" + snippet
            + f"\nsys.argv = ['ib2c', 'check', {network!r}, '-q']\nscript()\n")
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)


def test_the_script_flushes_its_output_and_runs_the_exit_handlers(tmp_path) -> None:
    # The whole report of a piped `ib2c check`, as `main` in this process writes it.
    network = FIXTURES / "turn_and_stop.yaml"
    done = subprocess.run([sys.executable, "-m", "ib2c", "check", str(network), "--format",
                           "json"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0
    assert json.loads(done.stdout) == json.loads(_run_main_json(network))
    marker = tmp_path / "handler ran"
    done = _script(f"import atexit, pathlib\n"
                   f"atexit.register(pathlib.Path({str(marker)!r}).write_text, 'yes')\n"
                   "print('buffered', end='')")
    assert done.returncode == 0 and done.stdout.startswith("buffered")
    assert marker.read_text() == "yes"


def test_the_script_waits_for_a_thread_still_running() -> None:
    # The thread ends only once the interpreter's exit has begun, which waits for it.
    done = _script("import threading, time\n"
                   "def last():\n"
                   "    while threading.main_thread().is_alive():\n"
                   "        time.sleep(0.01)\n"
                   "    print('thread done')\n"
                   "threading.Thread(target=last).start()")
    assert done.returncode == 0 and done.stdout.rstrip().endswith("thread done")


def _run_main_json(path) -> str:
    import contextlib
    import io

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["check", str(path), "--format", "json"]) == 0
    return out.getvalue()
