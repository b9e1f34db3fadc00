"""`behaviours.png` and `trajectory.png`, inspected as figures.

The runs are made up here, so which signal is constant, where the robot stands and how long
the run lasts are known without the plotting code: the panels, the note, the shared legend,
the time marks, the key, the colour bar's height against the map's and the heading panel
follow from them.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest

from ib2c.designer.robot_description import load_robot
from ib2c.runtime.plot_behaviours import behaviours_figure, panels
from ib2c.runtime.plot_trajectory import trajectory_figure, turns_in_place
from ib2c.runtime.simulation import SimulationResult
from ib2c.runtime.world_description import load_world

DT = 0.1
CYCLES = 300  # 30 s


def _run(*, stands_from: int | None = None) -> SimulationResult:
    """Behaviour `moving` varies, `idle` is constant, `equal` has a == r; the robot drives
    along x at 0.1 m/s (standing and turning from cycle `stands_from` on)."""
    t = np.arange(CYCLES) * DT
    wave = 0.5 + 0.4 * np.sin(t)
    trace, pose, inputs = [], [], []
    x = heading = 0.0
    for k in range(CYCLES):
        trace.append([wave[k], 1.0, wave[k], 1 - wave[k], 1.0, 0.0, 0.3, 1.0, wave[k],
                      wave[k]])
        inputs.append([1.0, t[k], 2.0, 3.0, 4.0])
        pose.append((t[k], x, 0.0, heading))
        if stands_from is not None and k >= stands_from:
            heading += 0.05
        else:
            x += 0.1 * DT
    return SimulationResult(
        network="made_up", dt=DT, input_names=("go", "clock", "laser"),
        trace_columns=("cycle", "v", "moving.iota", "moving.activity", "moving.target_rating",
                       "idle.iota", "idle.activity", "idle.target_rating", "equal.iota",
                       "equal.activity", "equal.target_rating"),
        inputs=inputs, input_columns=("go", "clock", "laser[0]", "laser[1]", "laser[2]"),
        trace=trace, pose=pose)


def test_panels_leave_constant_signals_to_the_note() -> None:
    drawn, notes = panels(_run())
    assert [p.title for p in drawn] == ["output v", "input clock", "moving", "equal"]
    constant = notes[0]
    assert "input go = 1" in constant and "idle: ι = 1, a = 0, r = 0.3" in constant
    assert "moving" not in constant
    assert notes[1] == "inputs not drawn: laser (3 elements)"


def test_panels_and_the_note_carry_the_declared_units() -> None:
    run = dataclasses.replace(_run(), units={"v": "m/s", "clock": "s", "go": "1", "laser": "m"})
    drawn, notes = panels(run)
    assert [p.title for p in drawn][:2] == ["output v [m/s]", "input clock [s]"]
    assert "input go = 1;" in notes[0]  # a pure number gets no unit
    constant = dataclasses.replace(_constant_run(), units={"v": "m/s"})
    assert "output v = 0.5 m/s" in panels(constant)[1][0]


@pytest.fixture()
def behaviours():
    figure = behaviours_figure(_run())
    yield figure
    plt.close(figure)


def test_one_legend_for_every_panel_and_a_and_r_apart(behaviours) -> None:
    assert len(behaviours.legends) == 1
    assert all(axes.get_legend() is None for axes in behaviours.axes)
    labels = [text.get_text() for text in behaviours.legends[0].get_texts()]
    assert labels[:3] == ["ι activation", "a activity", "r target rating"]
    assert "every 5 s" in labels[3]  # 30 s of run: a mark every 5 s
    equal = next(axes for axes in behaviours.axes if axes.get_title() == "equal")
    lines = {line.get_label(): line for line in equal.get_lines()}
    activity, rating = equal.get_lines()[1], equal.get_lines()[2]
    assert np.array_equal(activity.get_ydata(), rating.get_ydata())  # equal values ...
    assert (activity.get_linestyle(), activity.get_marker()) != (rating.get_linestyle(),
                                                                  rating.get_marker())
    assert activity.get_linewidth() > 2 * rating.get_linewidth()  # ... drawn apart
    assert lines


def test_time_marks_in_every_panel(behaviours) -> None:
    visible = [axes for axes in behaviours.axes if axes.get_visible() and axes.axison]
    assert len(visible) == 4
    for axes in visible:
        marks = axes.collections[0].get_segments()
        assert [segment[0][0] for segment in marks] == [5.0, 10.0, 15.0, 20.0, 25.0]


def _constant_run() -> SimulationResult:
    """Every signal of `_run`'s network held at its first value (a robot in an empty world)."""
    run = _run()
    return SimulationResult(
        network=run.network, dt=DT, input_names=run.input_names,
        trace_columns=run.trace_columns, inputs=[run.inputs[0]] * CYCLES,
        input_columns=run.input_columns, trace=[run.trace[0]] * CYCLES,
        pose=[(k * DT, 0.0, 0.0, 0.0) for k in range(CYCLES)])


def test_a_run_without_change_is_a_readable_note() -> None:
    figure = behaviours_figure(_constant_run())
    try:
        assert figure.axes == [] and figure.legends == []
        figure.canvas.draw()
        frame = figure.bbox
        texts = figure.texts
        assert "every signal constant" in figure._suptitle.get_text()
        assert any("moving: ι = 1, a = 0.5, r = 0.5" in text.get_text() for text in texts)
        for text in texts:  # nothing cut off at the edges
            extent = text.get_window_extent()
            assert frame.x0 <= extent.x0 and extent.x1 <= frame.x1, text.get_text()
            assert frame.y0 <= extent.y0 and extent.y1 <= frame.y1, text.get_text()
    finally:
        plt.close(figure)


ROBOT = "examples/01_turn_and_stop/robot.yaml"
WORLD = "examples/worlds/corridor.yaml"


def test_colour_bar_as_tall_as_the_map_and_a_key() -> None:
    figure = trajectory_figure(_run(), load_robot(ROBOT), load_world(WORLD))
    try:
        figure.canvas.draw()
        world_map = figure.axes[0]
        bar = world_map.child_axes[0]
        assert bar.get_ylabel() == "time [s]"
        a, b = world_map.get_position(), bar.get_position()
        assert b.height == pytest.approx(a.height, rel=1e-3)
        assert b.y0 == pytest.approx(a.y0, abs=1e-3)
        labels = [t.get_text() for t in figure.legends[0].get_texts()]
        assert any(label.startswith("start") for label in labels)
        assert "end" in labels and any(label.startswith("goal") for label in labels)
        assert any(label.startswith("every 5 s") for label in labels)
        assert len(figure.axes) == 1  # no heading panel: the robot never stood
    finally:
        plt.close(figure)


def test_turning_on_the_spot_adds_the_heading_over_time() -> None:
    result = _run(stands_from=200)
    assert turns_in_place(result) and not turns_in_place(_run())
    figure = trajectory_figure(result, load_robot(ROBOT), load_world(WORLD))
    try:
        heading = next(axes for axes in figure.axes if axes.get_ylabel() == "heading [°]")
        drawn = heading.collections[0].get_segments()
        assert drawn[-1][-1][1] == pytest.approx(math.degrees(0.05 * (CYCLES - 1 - 200)),
                                                 rel=1e-6)
        # the marks from 20 s on lie at one place and share one label
        texts = [t.get_text() for t in figure.axes[0].texts]
        assert "20–25 s" in texts and "25 s" not in texts
    finally:
        plt.close(figure)


def test_labels_of_goals_and_time_dots_keep_apart(tmp_path) -> None:
    crowded = tmp_path / "crowded.yaml"  # a goal beside every time dot of `_run`'s path
    crowded.write_text("ib2c: 1\nworld: crowded\nwalls:\n"
                       "  - {from: [-0.5, -1.0], to: [3.5, -1.0]}\n"
                       "start: [0.0, 0.0, 0.0]\n"
                       "goals: [[0.5, 0.02], [1.0, -0.03], [1.5, 0.0], [1.5, 0.0], [2.0, 0.05]]\n"
                       "goal_tolerance: 0.1\n")
    figure = trajectory_figure(_run(), load_robot(ROBOT), load_world(crowded))
    try:
        figure.canvas.draw()
        texts = [t for t in figure.axes[0].texts if t.get_text()]
        assert {t.get_text() for t in texts} >= {"goal 1", "goals 3, 4", "5 s", "10 s"}
        boxes = [(t.get_text(), t.get_window_extent()) for t in texts]
        for k, (a, box) in enumerate(boxes):
            for b, other in boxes[k + 1:]:
                assert not box.overlaps(other), (a, b)
    finally:
        plt.close(figure)


def test_the_title_counts_goals_only_where_the_world_has_some(tmp_path) -> None:
    with_goals = load_world(WORLD)
    assert with_goals.goals
    text = Path(WORLD).read_text()
    bare = tmp_path / "bare.yaml"
    bare.write_text("\n".join(line for line in text.splitlines()
                              if not line.startswith(("goals:", "goal_tolerance:"))) + "\n")
    without = load_world(bare)
    assert not without.goals
    for world, counted in ((with_goals, True), (without, False)):
        figure = trajectory_figure(_run(), load_robot(ROBOT), world)
        try:
            title = figure._suptitle.get_text()
            assert "0 collisions" in title
            assert (f"/{len(world.goals)} goals" in title) is counted, title
        finally:
            plt.close(figure)


def _key_labels(figure) -> list[str]:
    return [t.get_text() for t in figure.legends[0].get_texts()]


def test_the_key_names_goals_and_open_doors_only_where_the_map_draws_them(tmp_path) -> None:
    text = Path(WORLD).read_text()
    bare = tmp_path / "bare.yaml"
    bare.write_text("\n".join(line for line in text.splitlines()
                              if not line.startswith(("goals:", "goal_tolerance:")))
                    + "\ndoors:\n  - {from: [1.0, -1.0], to: [1.0, 1.0], open: true}\n")
    for world, goal, door in ((load_world(WORLD), True, False), (load_world(bare), False, True)):
        figure = trajectory_figure(_run(), load_robot(ROBOT), world)
        try:
            labels = _key_labels(figure)
            assert any(label.startswith("goal") for label in labels) is goal, labels
            assert ("open door" in labels) is door, labels
            dashed = [line for line in figure.axes[0].lines if line.get_linestyle() == "--"]
            assert bool(dashed) is door
        finally:
            plt.close(figure)


def test_a_tall_narrow_world_gets_a_narrow_figure(tmp_path) -> None:
    tall = tmp_path / "tall.yaml"  # 4 m wide (the run drives 3 m along x), 31 m long
    tall.write_text("ib2c: 1\nworld: tall\nwalls:\n  - {from: [-0.5, -1.0], to: [-0.5, 30.0]}\n"
                    "  - {from: [3.5, -1.0], to: [3.5, 30.0]}\nstart: [0.0, 0.0, 0.0]\n")
    figure = trajectory_figure(_run(), load_robot(ROBOT), load_world(tall))
    wide = trajectory_figure(_run(), load_robot(ROBOT), load_world(WORLD))
    try:
        figure.canvas.draw()
        width = figure.get_size_inches()[0]
        world_map = figure.axes[0].get_position()
        assert world_map.width * width < 1.0
        # the figure narrows with the map instead of leaving an empty half beside it
        assert width < wide.get_size_inches()[0]
        key = figure.legends[0].get_window_extent().transformed(
            figure.dpi_scale_trans.inverted())
        assert key.x0 >= 0 and key.x1 <= width  # the key fits the narrower figure
    finally:
        plt.close(figure)
        plt.close(wide)


def test_tiny_values_are_drawn_in_a_power_of_ten_named_in_the_title() -> None:
    result = _run()
    tesla = [[row[0], row[1] * 1e-6, *row[2:]] for row in result.inputs]  # clock in µT
    figure = behaviours_figure(dataclasses.replace(result, inputs=tesla,
                                                   units={"clock": "T"}))
    try:
        figure.canvas.draw()
        panel = next(a for a in figure.axes if a.get_title().startswith("input clock"))
        assert panel.get_title() == "input clock [10⁻⁵ T]"
        assert panel.yaxis.get_offset_text().get_text() == ""  # nothing over the title
        drawn = panel.lines[-1].get_ydata()
        assert drawn.max() == pytest.approx(max(row[1] for row in tesla) * 1e5)
    finally:
        plt.close(figure)
