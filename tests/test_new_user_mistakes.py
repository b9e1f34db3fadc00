"""More mistakes of a new user, each answered by one positioned diagnostic or one line.

Like tests/test_messages.py: each test starts from a clean file, makes one mistake through
what a user writes or types, and finds one message at the place at fault with the fix.
"""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema

from ib2c.cli import main as cli
from ib2c.designer.check import check_network
from ib2c.designer.yaml_source import read_file
from ib2c.schemas import schema
from tests.test_messages import EXAMPLES, TURN_AND_STOP, _line_of, _mistake

ROBOT = EXAMPLES / "robots" / "diff_small.yaml"
WORLD = EXAMPLES / "worlds" / "corridor.yaml"


def _errors(path: Path):
    return [d for d in check_network(path).diagnostics if d.is_error]


def test_a_param_computed_from_another_param_is_one_error_with_the_fix(tmp_path):
    path = _mistake(tmp_path, "params: {d_stop: 0.3, d_slow: 1.0}",
                    "params: {d_stop: 0.3, d_slow: d_stop}")
    (error,) = _errors(path)  # the uses of d_slow raise no second error
    assert (error.code, error.line) == ("E206", _line_of(path, "d_slow: d_stop"))
    assert "not other params" in error.hint and "write the number" in error.hint


def test_a_keyword_or_function_as_a_local_name_is_reported_at_its_declaration(tmp_path):
    for word, why in (("and", "is a keyword"), ("if", "is a keyword"),
                      ("min", "names a function")):
        path = _mistake(tmp_path, "inputs: {d: distance}", f"inputs: {{{word}: distance}}")
        (first, *_) = _errors(path)
        assert (first.code, first.line) == ("E210", _line_of(path, f"{{{word}: distance}}"))
        assert first.message == f"`{word}` {why} and cannot name an input"
        assert first.hint == f"rename it, e.g. `{word}_value`"
    path = _mistake(tmp_path, "{d_stop: 0.3, d_slow: 1.0}", "{d_stop: 0.3, max: 1.0}")
    (first, *_) = _errors(path)
    assert (first.code, first.message) == ("E210", "`max` names a function and cannot name "
                                                   "a param")


def test_a_world_file_given_as_the_robot_is_one_error_naming_the_flag(tmp_path, capsys):
    assert cli.main(["sim", str(TURN_AND_STOP), "--robot", str(WORLD), "--seconds", "0.1",
                     "-o", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert f"{WORLD}:{_line_of(WORLD, 'world:')}:1: error[E103]: this is a world file, not " \
           "a robot file" in err
    assert err.count("error[") == 1 and "--world" in err
    assert cli.main(["sim", str(TURN_AND_STOP), "--robot", str(ROBOT), "--world", str(ROBOT),
                     "--seconds", "0.1", "-o", str(tmp_path)]) == 1
    assert "this is a robot file, not a world file" in capsys.readouterr().err


def test_a_robot_file_is_checked_as_a_robot_and_refused_as_a_network(tmp_path, capsys):
    assert cli.main(["check", str(ROBOT)]) == 0
    assert capsys.readouterr().out.strip() == f"{ROBOT}: clean"
    assert cli.main(["generate", str(ROBOT), "--lang", "python", "-o", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "this is a robot file, not a network file" in err and err.count("error[") == 1


def test_unit_one_written_as_a_number_is_a_pure_number(tmp_path):
    path = _mistake(tmp_path, "  rot: {from: fuse_rot.rot}", "  rot: {from: fuse_rot.rot, unit: 1}")
    assert check_network(path).diagnostics == check_network(TURN_AND_STOP).diagnostics
    validator = jsonschema.Draft202012Validator(schema("network"))
    assert list(validator.iter_errors(read_file(path).root.plain())) == []
    two = _mistake(tmp_path, "  rot: {from: fuse_rot.rot}", "  rot: {from: fuse_rot.rot, unit: 2}")
    assert [d.code for d in _errors(two)] == ["E103"]


def test_a_byte_order_mark_and_windows_line_ends_change_nothing(tmp_path):
    text = TURN_AND_STOP.read_text(encoding="utf-8")
    path = tmp_path / "windows.yaml"
    path.write_bytes(b"\xef\xbb\xbf" + text.replace("\n", "\r\n").encode())
    shown = [(d.code, d.line, d.column) for d in check_network(path).diagnostics]
    assert shown == [(d.code, d.line, d.column) for d in check_network(TURN_AND_STOP).diagnostics]


def test_ctrl_c_while_the_command_is_still_loading_is_one_line(monkeypatch, capsys):
    def interrupted(words):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "parser", interrupted)
    assert cli.main(["check", str(TURN_AND_STOP)]) == 130
    assert capsys.readouterr().err == "ib2c: interrupted\n"


def test_check_json_of_a_world_file_keeps_its_format(tmp_path, capsys):
    assert cli.main(["check", "--format", "json", str(WORLD)]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report == {"diagnostics": [], "files": [{"file": str(WORLD), "errors": 0,
                                                    "warnings": 0}]}
    broken = tmp_path / "w.yaml"
    broken.write_text(WORLD.read_text() + "colour: red\n")
    assert cli.main(["check", "--format", "json", str(broken)]) == 1
    (diagnostic,) = json.loads(capsys.readouterr().out)["diagnostics"]
    colour_line = len(WORLD.read_text().splitlines()) + 1
    assert (diagnostic["code"], diagnostic["line"]) == ("E102", colour_line)


PRIORITY = EXAMPLES / "02_priority_arbitration"


def test_a_channel_output_with_a_typing_mistake_is_named_in_the_hint(tmp_path):
    path = _mistake(tmp_path, "    outputs: {omega: -1.0}", "    outputs: {omgea: -1.0}",
                    PRIORITY / "network.yaml")
    (error,) = _errors(path)
    assert (error.code, error.line) == ("E302", _line_of(path, "channels: [escape, avoid"))
    assert error.message == "channel `avoid` has no output `omega` to fuse"
    assert error.hint.endswith("`avoid` has `omgea` (a typing mistake: `omgea` for `omega`?)")


def test_a_mistyped_choice_gets_a_suggestion(capsys):
    for words, wrong, right in ((["chek", "n.yaml"], "chek", "check"),
                                (["sim", "n.yaml", "--backend", "pybulet"], "pybulet",
                                 "pybullet")):
        try:
            cli.main(words)
        except SystemExit as ended:
            assert ended.code == 2
        err = capsys.readouterr().err
        assert f"invalid choice: '{wrong}'; did you mean '{right}'?" in err, err


def test_a_bare_behaviour_param_name_suggests_the_qualified_one(tmp_path, capsys):
    network, robot = PRIORITY / "network.yaml", PRIORITY / "robot.yaml"
    for given in ("near", "nera", "avoid.nera"):
        code = cli.main(["sim", str(network), "--robot", str(robot), "--seconds", "0.1",
                         "--param", f"{given}=0.5", "-o", str(tmp_path), "--no-plots"])
        assert code == 2
        assert f"no param `{given}` in `priority_arbitration`; did you mean `avoid.near`?" \
            in capsys.readouterr().err


def test_a_start_or_goal_outside_the_house_is_warned_of(tmp_path, capsys):
    network, robot = PRIORITY / "network.yaml", PRIORITY / "robot.yaml"
    world = EXAMPLES / "worlds" / "open_box.yaml"  # walls from -3 to 3 around the start
    base = ["sim", str(network), "--robot", str(robot), "--seconds", "0.1", "-o",
            str(tmp_path), "--no-plots", "--controller", "interpreter"]
    assert cli.main([*base, "--world", str(world), "--start", "100,100,0"]) == 0
    assert "warning: --start (100, 100) lies outside the walls around the world's start " \
           "(0, 0)" in capsys.readouterr().err
    assert cli.main([*base, "--world", str(world), "--start", "2.5,-2.5,0"]) == 0
    assert "warning" not in capsys.readouterr().err
    text = world.read_text()
    moved = tmp_path / "box.yaml"
    moved.write_text(text.replace("goals: [[-2.0, 1.0]]", "goals: [[-2.0, 1.0], [-20.0, 1.0]]"))
    assert moved.read_text() != text
    assert cli.main([*base, "--world", str(moved)]) == 0
    err = capsys.readouterr().err
    assert "goal 2 (-20, 1) of world `open_box` lies outside the walls" in err
    assert "goal 1" not in err
