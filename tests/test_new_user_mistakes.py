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


def test_a_robot_file_checked_as_a_network_says_what_it_is(capsys):
    assert cli.main(["check", str(ROBOT)]) == 1
    out = capsys.readouterr().out
    assert "this is a robot file, not a network file" in out and out.count("error[") == 1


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


def test_check_json_of_a_world_file_keeps_its_format(capsys):
    assert cli.main(["check", "--format", "json", str(WORLD)]) == 1
    (diagnostic,) = json.loads(capsys.readouterr().out)["diagnostics"]
    assert diagnostic["code"] == "E103" and diagnostic["line"] == _line_of(WORLD, "world:")
