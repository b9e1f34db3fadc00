"""`ib2c check` on robot, world and sweep files: validated as their commands read them."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from ib2c.cli.check_descriptions import description_kind
from ib2c.cli.main import main
from ib2c.designer.check import check_network

ROBOT = "examples/robots/diff_explorer.yaml"
WORLD = "examples/worlds/two_rooms.yaml"
SWEEP_NETWORK = os.path.abspath("tests/fixtures/sweep/turn_and_stop_ranged.yaml")
BOX = os.path.abspath("tests/worlds/box.yaml")


def check(capsys, *paths: str) -> tuple[int, str, str]:
    code = main(["check", *paths])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.mark.parametrize("path, kind", [(ROBOT, "robot"), (WORLD, "world"),
                                        ("examples/sweeps/flagship.yaml", "sweep"),
                                        ("examples/02_priority_arbitration/network.yaml", None)])
def test_the_kind_is_read_from_the_top_level_key(path, kind):
    assert description_kind(check_network(path), path) == kind


def test_a_file_that_does_not_parse_goes_the_network_way(tmp_path, capsys):
    bad = tmp_path / "w.yaml"
    bad.write_text("world: w\nwalls: [\n")
    assert description_kind(check_network(bad), str(bad)) is None
    code, out, _ = check(capsys, str(bad))
    assert code == 1 and "E101" in out


def test_clean_descriptions_say_so(capsys):
    code, out, _ = check(capsys, ROBOT, WORLD)
    assert code == 0
    assert f"{ROBOT}: clean" in out and f"{WORLD}: clean" in out


def test_a_robot_file_mistake_is_positioned_with_a_suggestion(tmp_path, capsys):
    text = Path(ROBOT).read_text().replace("kind: differential", "kind: diferential")
    assert text != Path(ROBOT).read_text()
    robot = tmp_path / "r.yaml"
    robot.write_text(text)
    line = next(n for n, row in enumerate(text.splitlines(), 1) if "diferential" in row)
    code, out, _ = check(capsys, str(robot))
    assert code == 1
    assert re.search(rf"r\.yaml:{line}:\d+: error\[E106\]: invalid `drive`", out), out
    assert "did you mean `differential`?" in out


def test_a_world_file_mistake_is_positioned(tmp_path, capsys):
    text = Path(WORLD).read_text().replace("goal_tolerance: 0.45", "goal_tolerance: -1")
    world = tmp_path / "w.yaml"
    world.write_text(text)
    line = next(n for n, row in enumerate(text.splitlines(), 1) if "goal_tolerance" in row)
    code, out, _ = check(capsys, str(world))
    assert code == 1
    assert f"w.yaml:{line}:17: error[E106]: invalid `goal_tolerance`" in out, out


def sweep(tmp_path, body: str) -> str:
    path = tmp_path / "s.yaml"
    path.write_text(f"ib2c: 1\nsweep: s\nnetwork: {SWEEP_NETWORK}\n{body}")
    return str(path)


def test_a_sweep_is_checked_with_its_params_and_worlds(tmp_path, capsys):
    clean = sweep(tmp_path, f"worlds: [{BOX}]\nseconds: 1\nparams:\n  v_cruise: [0.3]\n")
    code, out, _ = check(capsys, clean)
    assert code == 0 and out.strip() == f"{clean}: clean"
    typo = sweep(tmp_path, f"worlds: [{BOX}]\nseconds: 1\nparams:\n  v_cruse: [0.3]\n")
    code, out, _ = check(capsys, typo)
    assert code == 1
    assert re.search(r"s\.yaml:7:3: error\[E205\]: no param `v_cruse`.*did you mean `v_cruise`",
                     out), out
    missing = sweep(tmp_path, "worlds: [nowhere.yaml]\nseconds: 1\n")
    code, out, _ = check(capsys, missing)
    assert code == 1 and "nowhere.yaml" in out and "E100" in out, out


def test_a_sweep_shows_its_networks_errors(tmp_path, capsys):
    network = tmp_path / "n.yaml"
    network.write_text(Path(SWEEP_NETWORK).read_text().replace("dt: 0.05", "dt: 0"))
    assert network.read_text() != Path(SWEEP_NETWORK).read_text()
    path = tmp_path / "s.yaml"
    path.write_text(f"ib2c: 1\nsweep: s\nnetwork: {network}\nworlds: [{BOX}]\nseconds: 1\n")
    code, out, _ = check(capsys, str(path))
    assert code == 1 and "n.yaml:" in out and "invalid `dt`" in out, out
