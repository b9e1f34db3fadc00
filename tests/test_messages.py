"""Mistakes a user makes, each answered with a positioned diagnostic or a one-line fix.

Every test starts from a clean example, makes one mistake in it and finds the message the
mistake deserves: the code, the line of the YAML node at fault and a hint that names the fix.
"""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

from ib2c.cli.main import main
from ib2c.designer.check import check_network
from ib2c.designer.diagnostics import CODES
from tests.helpers import FIXTURES

EXAMPLES = Path(__file__).parent.parent / "examples"
TURN_AND_STOP = FIXTURES / "turn_and_stop.yaml"


def _mistake(tmp_path: Path, old: str, new: str, source: Path = TURN_AND_STOP) -> Path:
    """A copy of `source` with `old` replaced by `new` (which must occur in it)."""
    text = source.read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / source.name
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


def _line_of(path: Path, needle: str) -> int:
    return next(k for k, line in enumerate(path.read_text().splitlines(), 1) if needle in line)


def _only(path: Path, code: str):
    found = [d for d in check_network(path).diagnostics if d.code == code]
    assert len(found) == 1, found
    return found[0]


def test_every_emitted_code_has_a_title():
    emitted = set()
    for file in (Path(__file__).parent.parent / "designer").rglob("*.py"):
        emitted |= set(re.findall(r"[\"']([EPW][0-9]{3})[\"']", file.read_text("utf-8")))
    assert emitted and emitted <= set(CODES), sorted(emitted - set(CODES))


def test_missing_robot_file_is_an_error_at_robot_with_a_suggestion(tmp_path):
    robots = tmp_path / "robots"
    robots.mkdir()
    shutil.copy(EXAMPLES / "robots" / "diff_small.yaml", robots)
    path = _mistake(tmp_path, "dt: 0.02\n", "dt: 0.02\nrobot: robots/diff_smal.yaml\n")
    d = _only(path, "E216")
    assert (d.is_error, d.line) == (True, _line_of(path, "robot:"))
    assert d.hint == "did you mean `robots/diff_small.yaml`?"
    assert main(["sim", str(path), "--seconds", "0.1", "-o", str(tmp_path / "out")]) == 1


def test_unknown_unit_names_the_si_symbol(tmp_path):
    path = _mistake(tmp_path, "{unit: m,", "{unit: meters,")
    d = _only(path, "E217")
    assert d.line == _line_of(path, "meters") and "`m`" in d.hint


def test_unit_mismatch_points_at_the_declaration_too(tmp_path):
    source = EXAMPLES / "04_skills_wall_follower" / "network.yaml"
    path = _mistake(tmp_path, "front:       {unit: m,", "front:       {unit: rad,", source)
    found = [d for d in check_network(path).diagnostics if d.code == "E208"]
    assert found
    declaration = _line_of(path, "front:       {unit: rad")
    for d in found:
        assert [(line, text) for _, line, _, text in d.related] == [
            (declaration, "`front` is declared in [rad] here")]
        assert "declare `front` in [m]" in d.hint


def test_fusion_with_one_channel_is_warned(tmp_path):
    path = _mistake(tmp_path, "channels: [stop, cruise]", "channels: [stop]")
    d = _only(path, "W407")
    assert (d.is_error, d.line) == (False, _line_of(path, "channels: [stop]"))


def test_typo_in_fuse_points_at_fuse_with_did_you_mean(tmp_path):
    path = _mistake(tmp_path, "fuse: [v]", "fuse: [vv]")
    d = _only(path, "E302")
    assert d.line == _line_of(path, "fuse: [vv]") and d.hint == "did you mean `v`?"


def test_error_in_a_group_file_says_where_it_was_included(tmp_path):
    shutil.copytree(EXAMPLES / "03_grouped_drive", tmp_path / "g")
    group = tmp_path / "g" / "groups" / "safety.yaml"
    group.write_text(group.read_text().replace("rating: ramp(d,", "rating: ramp(dd,", 1))
    network = tmp_path / "g" / "network.yaml"
    d = _only(network, "E206")
    assert d.file == str(group)
    assert d.related == ((str(network), _line_of(network, "group: groups/safety.yaml"),
                          12, "included from here"),)


def test_indentation_error_names_the_line_at_fault(tmp_path):
    path = _mistake(tmp_path, "    stimulation: go\n", "   stimulation: go\n")
    d = _only(path, "E101")
    assert f"line {_line_of(path, '   stimulation: go')} is indented 3 spaces" in d.hint


def test_tab_indentation_is_named(tmp_path):
    path = _mistake(tmp_path, "    stimulation: go\n", "\tstimulation: go\n")
    d = _only(path, "E101")
    assert "not tabs" in d.hint and str(_line_of(path, "\tstimulation")) in d.hint


def test_schema_into_an_unwritable_place_is_one_line(tmp_path, capsys):
    (tmp_path / "afile").write_text("")
    assert main(["schema", "-o", str(tmp_path / "afile" / "s.json")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_graph_into_a_file_as_folder_says_so(tmp_path, capsys):
    (tmp_path / "afile").write_text("")
    assert main(["graph", str(TURN_AND_STOP), "-o", str(tmp_path / "afile" / "g.dot")]) == 2
    err = capsys.readouterr().err
    assert "is a file, not a folder" in err and err.count("\n") == 1
    assert main(["graph", str(TURN_AND_STOP), "-o", str(tmp_path / "a" / "b" / "g.dot")]) == 2
    assert "mkdir -p" in capsys.readouterr().err


def test_trace_expect_compares_what_was_computed_not_the_output_file(tmp_path, capsys):
    inputs = tmp_path / "in.csv"
    inputs.write_text("bearing,distance,go\n0.4,4,1\n-0.4,0.65,1\n")
    expected = tmp_path / "out.csv"
    assert main(["trace", str(TURN_AND_STOP), "--inputs", str(inputs), "-o", str(expected)]) == 0
    assert main(["trace", str(TURN_AND_STOP), "--inputs", str(inputs), "-o", "/dev/null",
                 "--expect", str(expected)]) == 0
    assert "traces agree" in capsys.readouterr().err
    expected.write_text(expected.read_text().replace("0.4", "0.5", 1))
    assert main(["trace", str(TURN_AND_STOP), "--inputs", str(inputs), "-o", "/dev/null",
                 "--expect", str(expected)]) == 1


def test_check_json_names_the_files_checked(capsys):
    bad = FIXTURES / "loop_bad_algebraic.yaml"
    assert main(["check", "--format", "json", str(TURN_AND_STOP), str(bad)]) == 1
    files = json.loads(capsys.readouterr().out)["files"]
    assert [(f["file"], f["errors"] > 0) for f in files] == [(str(TURN_AND_STOP), False),
                                                            (str(bad), True)]


def test_every_flag_has_help():
    import argparse

    from ib2c.cli.main import parser

    top, _ = parser(None)
    (commands,) = [a for a in top._actions if isinstance(a, argparse._SubParsersAction)]
    missing = [(name, action.dest) for name, sub in commands.choices.items()
               for action in sub._actions
               if not action.help and not isinstance(action, argparse._HelpAction)]
    assert missing == []


def test_every_command_help_speaks_to_the_user():
    import argparse

    from ib2c.cli.main import parser

    top, _ = parser(None)
    (commands,) = [a for a in top._actions if isinstance(a, argparse._SubParsersAction)]
    for name, sub in commands.choices.items():
        text = sub.format_help()
        assert "`ib2c." not in text, name  # no module of the source named
        usage, _, rest = text.partition("\n\n")
        paragraphs = rest.split("\n\n")
        # The synopsis only once, as the usage line, not again as a paragraph's opening.
        assert not any(p.startswith(f"`ib2c {name}") for p in paragraphs), name
        assert rest.strip(), name


def test_generate_through_a_file_says_so(tmp_path, capsys):
    (tmp_path / "afile").write_text("")
    assert main(["generate", str(TURN_AND_STOP), "--lang", "python",
                 "-o", str(tmp_path / "afile" / "out")]) == 2
    assert "is a file, not a folder" in capsys.readouterr().err
    assert main(["generate", str(TURN_AND_STOP), "--lang", "python",
                 "-o", str(tmp_path / "new" / "out")]) == 0


def test_a_misspelt_reading_gets_did_you_mean(tmp_path, capsys):
    robot = EXAMPLES / "robots" / "diff_small.yaml"
    assert main(["sim", str(TURN_AND_STOP), "--robot", str(robot), "--bind", "go=1",
                 "--bind", "bearing=0.5", "--bind", "distance=frnt", "--seconds", "0.1",
                 "-o", str(tmp_path)]) == 1
    assert "did you mean `--bind distance=front`?" in capsys.readouterr().err


def test_a_group_file_in_error_is_reported_once_not_through_its_users(tmp_path):
    shutil.copytree(EXAMPLES / "03_grouped_drive", tmp_path / "g")
    group = tmp_path / "g" / "groups" / "safety.yaml"
    group.write_text(group.read_text() + "  broken: [\n")
    errors = check_network(tmp_path / "g" / "network.yaml").errors
    assert [(d.code, d.file) for d in errors] == [("E101", str(group))]


def test_an_unknown_skill_is_reported_once_not_through_its_fusion(tmp_path):
    shutil.copytree(EXAMPLES / "04_skills_wall_follower", tmp_path / "example")  # its robot
    path = _mistake(tmp_path / "example", "skill: behaviour.stop_at_distance",
                    "skill: behaviour.stop_at_distanc", tmp_path / "example" / "network.yaml")
    assert [d.code for d in check_network(path).errors] == ["E204"]
