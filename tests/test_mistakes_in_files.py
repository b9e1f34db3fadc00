"""Mistakes a new user makes in network, robot and world files, each answered in place.

Like tests/test_messages.py: each test starts from a clean file, makes one mistake a user
writes and finds one diagnostic at the node at fault, saying why and what to write instead.
"""

from __future__ import annotations

from ib2c.cli import main as cli
from ib2c.designer.check import check_network
from tests.test_messages import EXAMPLES, _line_of, _mistake

ROBOT = EXAMPLES / "robots" / "diff_small.yaml"
WORLD = EXAMPLES / "worlds" / "corridor.yaml"
GROUPED = EXAMPLES / "03_grouped_drive" / "network.yaml"


def _errors(path):
    return [d for d in check_network(path).diagnostics if d.is_error]


def _checked(path, capsys) -> str:
    assert cli.main(["check", str(path)]) == 1
    return capsys.readouterr().out


def test_two_stimulation_sources_are_one_error_with_the_fusion_to_use(tmp_path):
    path = _mistake(tmp_path, "    stimulation: go\n", "    stimulation: [go, 1]\n")
    (error,) = _errors(path)
    assert (error.code, error.line) == ("E106", _line_of(path, "stimulation: [go, 1]"))
    assert "a list where one reference" in error.message
    assert "dictionary" not in error.message
    assert "one stimulation source" in error.hint and "fusion: maximum" in error.hint


def test_a_start_of_two_numbers_says_how_many_it_takes(tmp_path, capsys):
    for start, given in (("[0.0, 0.0]", 2), ("[0.0, 0.0, 0.0, 1.0]", 4)):
        world = _mistake(tmp_path, "start: [0.0, 0.0, 0.0]", f"start: {start}", WORLD)
        out = _checked(world, capsys)
        assert f"{world}:{_line_of(world, 'start:')}:8: error[E106]: `start` takes 3 " \
               f"numbers, not {given}" in out
        assert "missing key `2`" not in out and "tuple" not in out


def test_a_sensor_problem_names_the_sensor_once(tmp_path, capsys):
    robot = _mistake(tmp_path, "beams: 181", "beams: 0", ROBOT)
    out = _checked(robot, capsys)
    assert "`sensors.laser.beams`" in out and "laser.laser" not in out


def test_a_number_written_with_its_unit_is_told_to_drop_it(tmp_path, capsys):
    robot = _mistake(tmp_path, "max_range: 8.0, sigma: 0.005, resolution: 0.01, rate: 10}",
                     "max_range: 8.0, sigma: 0.005, resolution: 0.01, rate: 10 Hz}", ROBOT)
    out = _checked(robot, capsys)
    assert "wrong type for `sensors.laser.rate`" in out
    assert "hint: write the number alone, `10`" in out


def test_a_misspelt_alias_names_the_anchor_it_means(tmp_path):
    path = _mistake(tmp_path, "  distance: {unit: m, range: [0, 4]}",
                    "  distance: &metres {unit: m, range: [0, 4]}\n  far: *metrse")
    (error,) = _errors(path)
    assert (error.code, error.line, error.message) == (
        "E101", _line_of(path, "*metrse"), "YAML syntax error: undefined alias")
    assert error.hint == f"did you mean `*metres`? (anchored `&metres` on line " \
                         f"{_line_of(path, '&metres')})"


def test_a_network_name_with_a_space_or_an_accent_gets_an_identifier(tmp_path):
    for name, fix in (("turn and stöp", "turn_and_stop"), ("2nd-try", "n_2nd_try")):
        path = _mistake(tmp_path, "network: turn_and_stop", f"network: {name}")
        (error,) = _errors(path)
        assert (error.code, error.line) == ("E106", 3)
        assert "ASCII letters" in error.message and error.hint == f"write `{fix}`"


def test_an_input_a_group_does_not_have_lists_the_inputs_it_has(tmp_path):
    network = tmp_path / "network.yaml"
    network.write_text(GROUPED.read_text().replace("inputs: {front: front, bump: bump}",
                                                   "inputs: {front: front, bump: bump, "
                                                   "side: front}"))
    (tmp_path / "groups").mkdir()
    group = GROUPED.parent / "groups" / "safety.yaml"
    (tmp_path / "groups" / "safety.yaml").write_text(group.read_text())
    (error,) = _errors(network)
    assert (error.code, error.message) == ("E202", "group `safety` has no input `side`")
    assert error.hint.startswith("its inputs: `front`, `bump`")


def test_a_sensor_named_like_a_derived_reading_is_refused_at_its_name(tmp_path, capsys):
    robot = _mistake(tmp_path, "  sonar:   {type: sonar_ring", "  front:   {type: sonar_ring",
                     ROBOT)
    out = _checked(robot, capsys)
    line = _line_of(robot, "  front:   {type: sonar_ring")
    assert f"{robot}:{line}:3: error[E210]: sensor `front` is named like the reading " \
           "`front` the simulator derives (the front sector clearance)" in out
    assert "hint: rename the sensor, e.g. `front_sonar_ring`" in out
    assert out.count("error[") == 1


def test_a_wall_across_the_start_or_a_goal_in_a_box_is_an_error_in_the_world(tmp_path,
                                                                              capsys):
    crossed = _mistake(tmp_path, "  - {from: [-0.5, -1.0], to: [-0.5, 1.0]}",
                       "  - {from: [-0.5, -1.0], to: [-0.5, 1.0]}\n"
                       "  - {from: [0.0, -1.0], to: [0.0, 0.5]}", WORLD)
    out = _checked(crossed, capsys)
    assert f"{crossed}:{_line_of(crossed, 'start:')}:8: error[E106]: the start (0, 0) lies " \
           "inside wall 5, where no robot can be" in out
    assert f"note: {crossed}:{_line_of(crossed, 'to: [0.0, 0.5]')}:5: the wall it lies in" in out
    boxed = _mistake(tmp_path, "goal_tolerance: 0.25",
                     "goal_tolerance: 0.25\nboxes:\n  - {center: [3.5, 0.6], size: [0.4, 0.4]}",
                     WORLD)
    out = _checked(boxed, capsys)
    assert "error[E106]: goal 1 (3.5, 0.6) lies inside box 1" in out
    assert cli.main(["check", str(WORLD)]) == 0


SWEEP = EXAMPLES / "sweeps" / "flagship.yaml"


def test_a_sweep_naming_a_missing_network_or_world_is_an_error_at_its_name(tmp_path,
                                                                          capsys):
    text = SWEEP.read_text()
    network = "network: ../05_flagship_explorer/network.yaml"
    worlds = "worlds: [../worlds/two_rooms.yaml, ../worlds/two_rooms_pillars.yaml]"
    assert network in text and worlds in text
    base = str(SWEEP.parent.resolve())
    for old, new, at, said in (
            (network, network.replace("network.yaml", "netwrok.yaml"), "network:",
             "network file `../05_flagship_explorer/netwrok.yaml` not found"),
            (worlds, worlds.replace("two_rooms.yaml", "two_room.yaml"), "worlds:",
             "world file `../worlds/two_room.yaml` not found")):
        sweep = tmp_path / "sweep.yaml"
        sweep.write_text(text.replace(old, new).replace("../", f"{base}/../"))
        out = _checked(sweep, capsys)
        assert f"{sweep}:{_line_of(sweep, at)}:" in out and said.replace("../", f"{base}/../") \
            in out, out
        assert f"{_line_of(sweep, at)} | {at}" in out  # the sweep file's line is shown
        assert "did you mean" in out and out.count("error[") == 1


def test_one_world_written_without_a_list_is_told_to_write_one(tmp_path, capsys):
    text = SWEEP.read_text()
    worlds = "worlds: [../worlds/two_rooms.yaml, ../worlds/two_rooms_pillars.yaml]"
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(text.replace(worlds, "worlds: ../worlds/two_rooms.yaml"))
    out = _checked(sweep, capsys)
    assert "wrong type for `worlds`" in out
    assert "hint: write a list, even of one: `[../worlds/two_rooms.yaml]`" in out
