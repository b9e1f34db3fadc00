"""`behaviours.png`: the network's outputs, its inputs and every behaviour's ι, a, r over time.

One panel per signal that changes during the run, in this order: the network outputs, up to
`MOST_INPUTS` scalar inputs, then the behaviours (activation ι dotted, activity a a broad pale
line, target rating r dashed with crosses, so a and r stay apart where they are equal). A
signal constant over the whole run gets no panel but a line of the note at the bottom, with its
value. One legend serves every panel; the time marks of `ib2c.runtime.plot_time` are lines in
every panel, coloured like the dots at the same seconds on `trajectory.png`.
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import MaxNLocator, NullLocator  # noqa: E402

from ib2c.runtime import plot_time  # noqa: E402
from ib2c.runtime.mcap_trace import behaviour_names  # noqa: E402
from ib2c.runtime.png_options import PNG  # noqa: E402
from ib2c.runtime.simulation import SimulationResult  # noqa: E402
from ib2c.runtime.split_figure import draw_in_two  # noqa: E402

MOST_INPUTS = 6
# (signal, style, label) of a behaviour panel's lines, drawn in this order.
# The broad pale activity lies under the others, so ι and r stay visible where they equal it.
SIGNALS: tuple[tuple[str, dict[str, Any], str], ...] = (
    ("iota", {"ls": ":", "lw": 1.0, "color": "tab:blue", "zorder": 3}, "ι activation"),
    ("activity", {"ls": "-", "lw": 2.6, "color": "tab:orange", "alpha": 0.55, "zorder": 2},
     "a activity"),
    ("target_rating", {"ls": "--", "lw": 1.0, "color": "tab:green", "marker": "x", "ms": 4,
                       "zorder": 4}, "r target rating"))
# Margins and gaps of the panels [inch], fixed for their fixed fonts: no layout pass per run.
_MARGINS = {"left": 0.45, "right": 0.15, "bottom": 0.51, "top": 0.95}
_GAPS = (0.45, 0.39)  # between columns, between rows
_NOTE_LINE = 0.17  # height of a line of the note [inch]
_MIN_WIDTH = 8.4  # [inch]
_SUPERSCRIPTS = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


@dataclass(frozen=True)
class Panel:
    """One plotted signal: its title, kind (`output`, `input`, `behaviour`) and columns."""

    title: str
    kind: str
    columns: tuple[str, ...]


def _unit(result: SimulationResult, name: str, *, bracket: bool = True) -> str:
    """` [m/s]` after a title (` m/s` after a value) for a signal with a unit, else nothing."""
    unit = result.units.get(name)
    if not unit or unit == "1":
        return ""
    return f" [{unit}]" if bracket else f" {unit}"


def _flat(values: np.ndarray) -> bool:
    return bool(np.all(values == values[0])) if len(values) else True


@dataclass(frozen=True)
class Signals:
    """A run's trace (without `cycle`) and inputs as arrays, cycle by row, and its times [s].

    Converted once from the run's lists: a process forked afterwards reads the arrays and
    leaves the lists' millions of number objects alone, whose reference counts it would
    otherwise write, copying every page of them.
    """

    columns: list[str]
    trace: np.ndarray
    inputs: np.ndarray
    times: np.ndarray


def signal_arrays(result: SimulationResult) -> Signals:
    """The arrays of `result` the panels are drawn from."""
    columns = list(result.trace_columns[1:])
    trace = np.array(result.trace, dtype=float).reshape(len(result.trace), len(columns))
    inputs = np.array(result.inputs, dtype=float).reshape(len(result.inputs),
                                                          len(result.input_columns))
    return Signals(columns, trace, inputs, np.array([p[0] for p in result.pose]))


def panels(result: SimulationResult, arrays: Signals | None = None
           ) -> tuple[list[Panel], list[str]]:
    """The panels drawn and the note's lines for the signals left out (constant or too many).

    `arrays`: `signal_arrays(result)`, if the caller has them.
    """
    arrays = arrays or signal_arrays(result)
    columns, trace, inputs = arrays.columns, arrays.trace, arrays.inputs
    names = behaviour_names(result.trace_columns)
    first = columns.index(f"{names[0]}.iota") if names else len(columns)
    drawn: list[Panel] = []
    constant: list[str] = []
    for k, column in enumerate(columns[:first]):
        values = trace[:, k]
        if _flat(values):
            unit = _unit(result, column, bracket=False)
            constant.append(f"output {column} = {values[0]:g}{unit}" if len(values) else column)
        else:
            drawn.append(Panel(f"output {column}{_unit(result, column)}", "output", (column,)))
    vectors: dict[str, int] = {}
    shown = 0
    skipped: list[str] = []
    for k, column in enumerate(result.input_columns):
        if "[" in column:
            base = column.split("[", 1)[0]
            vectors[base] = vectors.get(base, 0) + 1
        elif _flat(inputs[:, k]):
            unit = _unit(result, column, bracket=False)
            constant.append(f"input {column} = {inputs[0, k]:g}{unit}" if len(inputs) else column)
        elif shown < MOST_INPUTS:
            drawn.append(Panel(f"input {column}{_unit(result, column)}", "input", (column,)))
            shown += 1
        else:
            skipped.append(column)
    for name in names:
        keys = tuple(f"{name}.{signal}" for signal, _, _ in SIGNALS)
        signals = [trace[:, columns.index(key)] for key in keys]
        if all(_flat(v) for v in signals):
            constant.append(f"{name}: " + ", ".join(
                f"{symbol} = {v[0]:g}" for symbol, v in zip("ιar", signals, strict=True))
                if len(signals[0]) else name)
        else:
            drawn.append(Panel(name, "behaviour", keys))
    notes = []
    if constant:
        notes.append("constant over the run (no panel): " + "; ".join(constant))
    if vectors or skipped:
        notes.append("inputs not drawn: " + "; ".join(
            [f"{base} ({count} elements)" for base, count in vectors.items()] + skipped))
    return drawn, notes


def _layout(figure, rows: int, cols: int, note_lines: int) -> None:
    """Place a grid of `rows` × `cols` panels with the fixed margins and gaps."""
    width, height = figure.get_size_inches()
    bottom = _MARGINS["bottom"] + note_lines * _NOTE_LINE
    panel_width = (width - _MARGINS["left"] - _MARGINS["right"] - (cols - 1) * _GAPS[0]) / cols
    panel_height = (height - bottom - _MARGINS["top"] - (rows - 1) * _GAPS[1]) / rows
    figure.subplots_adjust(left=_MARGINS["left"] / width, right=1 - _MARGINS["right"] / width,
                           bottom=bottom / height, top=1 - _MARGINS["top"] / height,
                           wspace=_GAPS[0] / panel_width, hspace=_GAPS[1] / panel_height)


def _behaviour(axes, times: np.ndarray, signals: list[np.ndarray]) -> None:
    """ι, a and r in the styles of `SIGNALS`, r's crosses ten to the run."""
    every = max(len(times) // 10, 1)
    for (_, style, _), values, offset in zip(SIGNALS, signals, (0, 0, every // 2),
                                             strict=True):
        extra = {"markevery": (offset, every)} if "marker" in style else {}
        axes.plot(times, values, **style, **extra)
    axes.set_ylim(-0.05, 1.05)
    axes.set_yticks((0.0, 0.5, 1.0))  # few ticks: each costs its own artists


def _write_notes(figure: Figure, wrapped: list[str]) -> None:
    """The note's lines at the bottom left of `figure`, one `_NOTE_LINE` each."""
    width, height = figure.get_size_inches()
    for k, line in enumerate(wrapped):
        figure.text(_MARGINS["left"] / width, (len(wrapped) - k - 0.2) * _NOTE_LINE / height,
                    line, fontsize=8)


def _notes_only(network: str, wrapped: list[str], width: float) -> Figure:
    """A figure of the title and the notes alone, for a run in which no signal changed."""
    height = 0.6 + len(wrapped) * _NOTE_LINE
    figure = plt.figure(figsize=(width, height), dpi=100)
    figure.suptitle(f"{network}: every signal constant over the run", y=1 - 0.08 / height,
                    va="top")
    _write_notes(figure, wrapped)
    return figure


def _power(values: np.ndarray) -> int:
    """The power of ten a panel's values are drawn in: 0 unless they are tiny or huge.

    >>> _power(np.array([2e-5, -1.5e-5])), _power(np.array([0.5, 40000.0])), _power(np.zeros(2))
    (-5, 0, 0)
    """
    finite = np.abs(values[np.isfinite(values)])
    largest = float(finite.max()) if len(finite) else 0.0
    if largest == 0.0:
        return 0
    power = math.floor(math.log10(largest))
    return power if power <= -3 or power >= 6 else 0


def _titled(title: str, power: int) -> str:
    """The panel's title with the power of ten its values are drawn in before the unit.

    >>> _titled("input field_x [T]", -5), _titled("input go", 6), _titled("input d [m]", 0)
    ('input field_x [10⁻⁵ T]', 'input go [10⁶]', 'input d [m]')
    """
    if power == 0:
        return title
    factor = "10" + str(power).translate(_SUPERSCRIPTS)
    if title.endswith("]") and " [" in title:
        return title.replace(" [", f" [{factor} ", 1)
    return f"{title} [{factor}]"


def grid(count: int) -> tuple[int, int]:
    """The rows and columns of the panels' grid for `count` panels."""
    cols = 3 if count > 4 else 1 if count == 1 else 2
    return math.ceil(count / cols), cols


def plot_behaviours(result: SimulationResult, path: Path) -> None:
    """The panels of `panels(result)` over time, written to `path`."""
    figure = behaviours_figure(result)
    figure.savefig(path, pil_kwargs=PNG)
    plt.close(figure)


def plot_behaviours_in_two(result: SimulationResult, path: Path,
                           arrays: Signals | None = None) -> None:
    """`plot_behaviours`, the lower rows of panels drawn by a forked process meanwhile.

    The same file (`ib2c.runtime.split_figure.draw_in_two`); `arrays`:
    `signal_arrays(result)`, if the caller has them.
    """
    arrays = arrays or signal_arrays(result)  # before the fork
    drawn, _ = panels(result, arrays)
    draw_in_two(lambda rows: behaviours_figure(result, rows, arrays),
                grid(len(drawn))[0] if drawn else 0, path)


def behaviours_figure(result: SimulationResult, rows: tuple[int, int] | None = None,
                      arrays: Signals | None = None) -> Figure:
    """The figure of `plot_behaviours` (the caller closes it).

    Args:
        result: the run.
        rows: only the panels of the grid's rows `first` up to `last` (not included), the title
            and the legend with the first row, the note with the last one; each where the
            whole figure has it, so the parts' pictures put together are the whole figure's
            (`ib2c.runtime.split_figure`).
        arrays: `signal_arrays(result)`, if the caller has them.
    """
    arrays = arrays or signal_arrays(result)
    drawn, notes = panels(result, arrays)
    columns, trace, inputs, times = arrays.columns, arrays.trace, arrays.inputs, arrays.times
    duration = float(times[-1]) if len(times) else 0.0
    marks = plot_time.marks(duration)
    colours = plt.get_cmap(plot_time.COLOURS)(marks / duration if duration else marks)
    count = max(len(drawn), 1)
    rows_all, cols = grid(count)
    first, last = rows if rows is not None else (0, rows_all)
    width = max(4.2 * cols, _MIN_WIDTH)  # the title and the legend's four keys need that much
    wrapped = [line for note in notes
               for line in textwrap.wrap(note, int(width * 15), subsequent_indent="    ")]
    if not drawn:
        return _notes_only(result.network, wrapped, width)
    figure = plt.figure(figsize=(width, 1.9 * rows_all + 0.95 + len(wrapped) * _NOTE_LINE),
                        dpi=100)
    spec = figure.add_gridspec(rows_all, cols)
    # Every panel spans the run's time as autoscaling spans it; only the lowest panel of each
    # column has the time's ticks and labels: above it the time marks' lines stand for them,
    # and no panel pays for tick artists nobody reads.
    span = float(times[-1] - times[0]) if len(times) else 0.0
    margin = plt.rcParams["axes.xmargin"] * span
    # A run of one cycle has no span: each panel autoscales it alike.
    limits = (float(times[0]) - margin, float(times[-1]) + margin) if span > 0 else None
    for k in range(first * cols, min(last * cols, len(drawn))):
        panel = drawn[k]
        axes = figure.add_subplot(spec[k // cols, k % cols])
        lowest = k >= len(drawn) - cols  # the lowest panel of its column
        if not lowest:
            axes.xaxis.set_major_locator(NullLocator())
        elif len(marks):
            axes.set_xticks([0.0, *marks])
        axes.vlines(marks, 0, 1, transform=axes.get_xaxis_transform(), colors=colours,
                    lw=0.8, alpha=0.6, zorder=0)
        title = panel.title
        if panel.kind == "behaviour":
            _behaviour(axes, times, [trace[:, columns.index(key)] for key in panel.columns])
        else:
            values = trace[:, columns.index(panel.columns[0])] if panel.kind == "output" \
                else inputs[:, result.input_columns.index(panel.columns[0])]
            power = _power(values)
            title = _titled(title, power)
            axes.plot(times, values / 10.0 ** power, color="black", lw=1.0)
            axes.yaxis.set_major_locator(MaxNLocator(4))
            # matplotlib would print a factor or an offset over the axes, into the title
            axes.ticklabel_format(axis="y", style="plain", useOffset=False)
        # A fixed title height spares matplotlib measuring every tick label to place it.
        axes.set_title(title, fontsize=9, y=1.0, pad=3)
        axes.tick_params(labelsize=7)
        if limits is not None:
            axes.set_xlim(limits)
        if lowest:
            axes.set_xlabel("time [s]", fontsize=8)
    height = figure.get_size_inches()[1]
    if first == 0:
        handles = [Line2D([], [], **style, label=label) for _, style, label in SIGNALS]
        handles.append(Line2D([], [], color=colours[len(colours) // 2] if len(marks) else "0.5",
                              lw=0.8, label=f"every {plot_time.step(duration):g} s, coloured "
                                            "as the dots on trajectory.png"))
        figure.legend(handles=handles, loc="upper center", ncol=4, fontsize=8, frameon=False,
                      bbox_to_anchor=(0.5, 1 - 0.4 / height))
        figure.suptitle(f"{result.network}: outputs, inputs and behaviour signals",
                        y=1 - 0.08 / height, va="top")
    if last == rows_all:
        _write_notes(figure, wrapped)
    _layout(figure, rows_all, cols, len(wrapped))
    return figure
