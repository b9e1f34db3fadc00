"""A figure drawn in two processes and put together is the file of the figure drawn whole."""

from __future__ import annotations

import os

import matplotlib.pyplot as plt
import numpy as np
import pytest

from ib2c.runtime import split_figure
from ib2c.runtime.plot_behaviours import (
    behaviours_figure,
    grid,
    panels,
    plot_behaviours,
    plot_behaviours_in_two,
)
from ib2c.runtime.simulation import SimulationResult

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="no fork")

DT = 0.05
CYCLES = 400


def _run(behaviours: int) -> SimulationResult:
    """`behaviours` behaviours whose signals change, each at its own pace, one constant input."""
    rng = np.random.default_rng(7)
    t = np.arange(CYCLES) * DT
    rates = rng.uniform(0.2, 2.0, size=behaviours)
    columns = ["cycle", "v"]
    for k in range(behaviours):
        columns += [f"b{k}.iota", f"b{k}.activity", f"b{k}.target_rating"]
    trace, pose, inputs = [], [], []
    for c in range(CYCLES):
        row = [0.1 * np.sin(t[c])]
        for rate in rates:
            wave = 0.5 + 0.45 * np.sin(rate * t[c])
            row += [wave, wave * 0.8, 1 - wave]
        trace.append(row)
        inputs.append([1.0, t[c]])
        pose.append((t[c], 0.01 * c, 0.0, 0.0))
    return SimulationResult(network="made_up", dt=DT, input_names=("go", "clock"),
                            trace_columns=tuple(columns), inputs=inputs,
                            input_columns=("go", "clock"), trace=trace, pose=pose)


@pytest.fixture
def joined(monkeypatch):
    """The outcomes of putting the two parts together, in order."""
    outcomes: list[bool] = []
    receive = split_figure._receive

    def recorded(reading, pixels):
        outcomes.append(receive(reading, pixels))
        return outcomes[-1]

    monkeypatch.setattr(split_figure, "_receive", recorded)
    return outcomes


@pytest.mark.parametrize("behaviours", [4, 9, 17])
def test_the_parts_put_together_are_the_whole_file(tmp_path, joined, behaviours):
    result = _run(behaviours)
    rows = grid(len(panels(result)[0]))[0]
    assert rows >= 2  # the made-up runs are split
    plot_behaviours(result, tmp_path / "whole.png")
    plot_behaviours_in_two(result, tmp_path / "two.png")
    assert joined == [True]  # put together, not drawn whole again
    assert (tmp_path / "two.png").read_bytes() == (tmp_path / "whole.png").read_bytes()


def test_the_upper_part_draws_no_panel_of_the_lower_rows():
    result = _run(9)
    drawn = len(panels(result)[0])
    rows, cols = grid(drawn)
    upper = behaviours_figure(result, (0, rows // 2))
    lower = behaviours_figure(result, (rows // 2, rows))
    try:
        assert len(upper.axes) == rows // 2 * cols
        assert len(lower.axes) == drawn - rows // 2 * cols
        assert upper.legends and not lower.legends  # the key with the first row
        title = "made_up: outputs, inputs and behaviour signals"
        assert [t.get_text() for t in upper.texts] == [title]  # no note
        assert lower.texts and all(t.get_text() != title for t in lower.texts)
        assert "constant over the run" in lower.texts[0].get_text()  # the note with the last
    finally:
        plt.close(upper)
        plt.close(lower)


def _crossing(rows: tuple[int, int] | None) -> plt.Figure:
    """A figure whose lower part paints over the upper part's line."""
    figure = plt.figure(figsize=(3, 3), dpi=50)
    axes = figure.add_axes((0.1, 0.1, 0.8, 0.8))
    axes.set_xlim(0, 1)
    axes.set_ylim(0, 1)
    if rows is None or rows[0] == 0:
        axes.plot([0, 1], [0.5, 0.5], color="tab:blue", lw=4)
    if rows is None or rows[0] > 0:
        axes.plot([0.5, 0.5], [0, 1], color="tab:red", lw=4)
    return figure


def test_parts_painting_the_same_pixels_are_drawn_whole_instead(tmp_path, joined):
    split_figure.draw_in_two(_crossing, 2, tmp_path / "two.png")
    whole = _crossing(None)
    whole.savefig(tmp_path / "whole.png", pil_kwargs=split_figure.PNG)
    plt.close(whole)
    assert joined == [False]
    assert (tmp_path / "two.png").read_bytes() == (tmp_path / "whole.png").read_bytes()


def test_a_failing_lower_part_has_the_figure_drawn_whole(tmp_path, joined):
    def figure(rows):
        if rows is not None and rows[0] > 0 and os.getpid() != parent:
            raise RuntimeError("the lower part fails")
        return _crossing(rows)

    parent = os.getpid()
    split_figure.draw_in_two(figure, 2, tmp_path / "two.png")
    whole = _crossing(None)
    whole.savefig(tmp_path / "whole.png", pil_kwargs=split_figure.PNG)
    plt.close(whole)
    assert joined == [False]  # nothing came to put together
    assert (tmp_path / "two.png").read_bytes() == (tmp_path / "whole.png").read_bytes()
