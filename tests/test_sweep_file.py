"""Sweep files and the run options they build on, without Dask: diagnostics, params, starts."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from ib2c.cli.main import main
from ib2c.designer.diagnostics import DiagnosticError
from ib2c.designer.yaml_source import parse_text
from ib2c.runtime.sweep_description import validate

FOLDER = "tests/fixtures/sweep"
NETWORK = f"{FOLDER}/turn_and_stop_ranged.yaml"
BOX = "tests/worlds/box.yaml"


def diagnostics(text: str):
    with pytest.raises(DiagnosticError) as raised:
        validate(parse_text(text, "s.yaml"))
    return [(d.code, d.line, d.column, d.message, d.hint) for d in raised.value.diagnostics]


def test_seed_ranges_grids_and_lists():
    spec = validate(parse_text("sweep: s\nnetwork: n\nworlds: [w]\nseconds: 1\nseeds: 0..99\n"
                               "params: {a: '0.2:0.5:4', b: [3, 1]}\n", "s.yaml"))
    assert spec.seeds == tuple(range(100))
    expected = [0.2 + k * 0.1 for k in range(4)]
    assert all(math.isclose(a, b, abs_tol=1e-12) for a, b in zip(spec.params["a"], expected,
                                                                  strict=True))
    assert spec.params["a"][1] == 0.3  # rounded to 12 digits, not 0.30000000000000004
    assert spec.params["b"] == (3.0, 1.0)


@pytest.mark.parametrize(("line", "column", "needle"), [
    ("seeds: 5..2", 5, "below the first"),
    ("seeds: [1, 1]", 5, "listed twice"),
    ("seeds: nine", 5, "FIRST..LAST"),
    ("params: {a: '1:0:3'}", 5, "LO ≤ HI"),
    ("params: {a: '0:1'}", 5, "grid `LO:HI:N`"),
    ("params: {a: []}", 5, "empty"),
])
def test_bad_values_are_positioned(line, column, needle):
    text = f"sweep: s\nnetwork: n\nworlds: [w]\nseconds: 1\n{line}\n"
    found = diagnostics(text)
    assert len(found) == 1
    code, at_line, at_column, message, _ = found[0]
    assert (code, at_line) == ("E106", 5) and at_column >= column and needle in message


def test_unknown_keys_get_a_suggestion():
    found = diagnostics("sweep: s\nnetwork: n\nworlds: [w]\nseconds: 1\nseed: 3\n")
    assert ("E102", 5, 1, "unknown key `seed`", "did you mean `seeds`?") in found
    found = diagnostics("sweep: s\nnetwork: n\nworlds: [w]\nseconds: 1\nbackend: pymunc\n")
    assert found[0][0] == "E106" and found[0][4] == "did you mean `pymunk`?"


def test_missing_keys_and_empty_worlds():
    codes = {(code, message) for code, *_, message, _ in
             [(d[0], d[3], d[4]) for d in diagnostics("sweep: s\nnetwork: n\nworlds: []\n")]}
    assert any("seconds" in message for _, message in codes)
    assert any("worlds" in message for _, message in codes)


def run(tmp_path, body, capsys):
    sweep = tmp_path / "s.yaml"
    sweep.write_text(body)
    code = main(["sweep", str(sweep), "-o", str(tmp_path / "out")])
    return code, capsys.readouterr().err


def test_params_the_network_lacks_or_cannot_take(tmp_path, capsys):
    import os

    network = os.path.abspath(NETWORK)
    box = os.path.abspath(BOX)
    head = f"ib2c: 1\nsweep: s\nnetwork: {network}\nworlds: [{box}]\nseconds: 1\n"
    code, err = run(tmp_path, head + "params:\n  v_cruse: [0.3]\n", capsys)
    assert code == 1
    assert re.search(r"s\.yaml:7:3: error\[E205\]: no param `v_cruse` in "
                     r"`turn_and_stop_ranged`; did you mean `v_cruise`\?", err), err
    code, err = run(tmp_path, head + "params:\n  v_cruise: [0.3, 0.9]\n", capsys)
    assert code == 1
    # the second value, where it is written, and the declaration's FILE:LINE
    assert re.search(r"s\.yaml:7:19: error\[E106\]: `v_cruise` = 0.9 is outside its declared "
                     r"range \[0.1, 0.6\] \(.*turn_and_stop_ranged.yaml:16\)", err), err
    code, err = run(tmp_path, head + "params:\n  stop.d_slow: 0.5:1.5:3\n", capsys)
    assert code == 1 and "s.yaml:7:16" in err and "declares no range" in err
    assert not (tmp_path / "out").exists()


def test_a_missing_world_is_refused_before_any_run(tmp_path, capsys):
    import os

    code, err = run(tmp_path, f"sweep: s\nnetwork: {os.path.abspath(NETWORK)}\n"
                    "worlds: [nowhere.yaml]\nseconds: 1\n", capsys)
    assert code == 2 and "world file `nowhere.yaml` not found" in err


def test_sim_param_messages_name_the_range_and_the_declaration(tmp_path, capsys):
    arguments = ["sim", NETWORK, "--world", BOX, "--seconds", "0.5", "--no-plots",
                 "-o", str(tmp_path)]
    assert main([*arguments, "--param", "beta_mx=0.5"]) == 2
    assert "did you mean `beta_max`?" in capsys.readouterr().err
    assert main([*arguments, "--param", "stop.d_stop=0.5"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "`stop.d_stop` = 0.5 is outside its declared range [0.2, 0.4]" in err
    assert f"{NETWORK}:31)" in err
    assert main([*arguments, "--param", "stop.d_slow=1"]) == 2
    assert "declares no range" in capsys.readouterr().err


def distance_travelled(tmp_path, *extra):
    out = tmp_path / "_".join(extra).replace("=", "-")
    assert main(["sim", NETWORK, "--world", BOX, "--seconds", "3", "--no-plots",
                 "--controller", "interpreter", "-o", str(out), *extra]) == 0
    trajectory = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1)
    return float(np.hypot(*np.diff(trajectory[:, 2:4], axis=0).T).sum()), out


def test_a_param_changes_the_run_the_same_way_on_every_controller(tmp_path, capsys):
    slow, _ = distance_travelled(tmp_path, "--param", "v_cruise=0.2")
    fast, out = distance_travelled(tmp_path, "--param", "v_cruise=0.5")
    assert fast > 1.5 * slow
    reference = (out / "trace.csv").read_bytes()
    for controller in ("python", "cpp"):
        folder = tmp_path / controller
        assert main(["sim", NETWORK, "--world", BOX, "--seconds", "3", "--no-plots",
                     "--controller", controller, "-o", str(folder),
                     "--param", "v_cruise=0.5"]) == 0
        assert (folder / "trace.csv").read_bytes() == reference, controller


def test_random_start_is_free_seeded_and_refused_in_an_empty_world(tmp_path, capsys):
    from ib2c.runtime.free_starts import START_MARGIN, random_start
    from ib2c.runtime.world_description import load_world

    geometry = load_world(BOX).geometry()
    reach = 0.18
    starts = {random_start(geometry, reach, seed) for seed in range(40)}
    assert len(starts) == 40
    for x, y, theta in starts:
        # inside the box's walls (inner faces at ±1.95) and off the pillar, by hand
        assert max(abs(x), abs(y)) <= 1.95 - reach - START_MARGIN
        assert math.hypot(x - 0.8, y - 0.8) >= 0.25 + reach + START_MARGIN
        assert -math.pi <= theta < math.pi
    assert random_start(geometry, reach, 3) == random_start(geometry, reach, 3)
    assert main(["sim", NETWORK, "--seconds", "0.5", "--no-plots", "--random-start",
                 "-o", str(tmp_path)]) == 1
    assert "--random-start: a random start needs a world" in capsys.readouterr().err


def test_random_start_follows_the_seed_into_the_trace(tmp_path, capsys):
    from ib2c.runtime.free_starts import random_start
    from ib2c.runtime.world_description import load_world

    _, out = distance_travelled(tmp_path, "--random-start", "--seed", "11")
    trajectory = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1)
    x, y, _ = random_start(load_world(BOX).geometry(), 0.18, 11)
    assert math.hypot(trajectory[0, 2] - x, trajectory[0, 3] - y) < 1e-6


def test_the_report_draws_every_param_and_pair_and_lists_the_worst_first(tmp_path):
    from ib2c.runtime.sweep_report import Table, write_report
    from ib2c.runtime.sweep_run import columns

    table_columns = columns(("a", "b"))
    rows = []
    for k, (a, b) in enumerate([(1.0, 5.0), (1.0, 6.0), (2.0, 5.0), (2.0, 6.0)]):
        success = int(k != 2)
        rows.append((str(k), "w", "0", "9", "0.0", "0.0", "0.0", repr(a), repr(b),
                     "goals" if success else "time", str(success), "9.0", "2",
                     "2" if success else "1", "1.5;3.0" if success else "1.5", "4.0",
                     str(3 if k == 2 else 0), "0.25", "0", "", "", "", "", ""))
    page = tmp_path / "report.html"
    write_report(page, "s", Table(table_columns, rows), {2: "ib2c sim REPLAY-OF-2"})
    text = page.read_text()
    # a line plot per param, one heatmap pair, the time-to-goal histograms
    assert text.count("data:image/png;base64,") == 4
    worst = text[text.index("Worst runs"):]
    assert worst.index("<td>2</td>") < worst.index("<td>0</td>")
    assert "ib2c sim REPLAY-OF-2" in worst
    assert "<td>75%</td>" in text  # 3 of the 4 runs succeeded


def test_a_stop_output_reaches_the_task_and_its_replay_command():
    from ib2c.runtime.sweep_plan import plan

    spec = validate(parse_text("sweep: s\nnetwork: n.yaml\nworlds: [w.yaml]\nseconds: 5\n"
                               "stop: {goals: false, output: explored}\nseeds: [3]\n", "s.yaml"))
    task = plan(spec, "n.yaml", None)[0]
    assert task.until_output == "explored" and not task.until_goals
    assert task.replay_command().endswith("--until explored")
