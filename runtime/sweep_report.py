"""The sweep's report: `report.html`, one self-contained page with its plots embedded as PNG.

It shows, from the table (`runs.csv`): per world the runs, success rate, mean goals reached,
collision rate, mean distance and monitor violations; the success and collision rate over every
param's values (a line per world) and, for every pair of params, both rates as heatmaps; the
distributions of the time to the first goal and to the last; and the worst runs — no success
first, then fewer goals, more collisions, less clearance — each with the `ib2c sim` command
that runs it again alone. Rates are shares of the runs at a value (all seeds, all other
params' values); a run succeeds when it reached every goal of its world (in a world without
goals: when it had no collision and no error).
"""

from __future__ import annotations

import base64
import html
import io
import itertools
from collections.abc import Sequence

import numpy as np

WORST_SHOWN = 12
PAIRS_SHOWN = 6


class Table:
    """The table's rows as columns of text, with numeric views.

    Args:
        columns: the table's columns.
        rows: its rows, in run order.
    """

    def __init__(self, columns: Sequence[str], rows: Sequence[Sequence[str]]) -> None:
        self.columns = tuple(columns)
        self.rows = [tuple(row) for row in rows]

    def text(self, name: str) -> list[str]:
        """The column `name` as written."""
        k = self.columns.index(name)
        return [row[k] for row in self.rows]

    def number(self, name: str) -> np.ndarray:
        """The column `name` as floats, NaN where empty."""
        return np.array([float(v) if v else np.nan for v in self.text(name)])

    @property
    def params(self) -> list[str]:
        """The params the sweep varies, by qualified key."""
        return [c[len("param."):] for c in self.columns if c.startswith("param.")]


def _png(figure) -> str:
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=90, bbox_inches="tight",
                   metadata={"Software": None})
    plt.close(figure)
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _rate_plots(table: Table, key: str) -> str:
    """Success and collision rate over the values of `key`, one line per world."""
    import matplotlib.pyplot as plt

    values = table.number(f"param.{key}")
    worlds = table.text("world")
    success = table.number("success")
    collided = table.number("collisions") > 0
    figure, axes = plt.subplots(1, 2, figsize=(9.0, 3.2))
    for world in dict.fromkeys(worlds):
        mine = np.array([w == world for w in worlds])
        levels = np.unique(values[mine])
        for axis, measure in zip(axes, (success, collided), strict=True):
            axis.plot(levels, [measure[mine & (values == v)].mean() for v in levels], "o-",
                      label=world)
    for axis, title in zip(axes, ("success rate", "collision rate"), strict=True):
        axis.set_xlabel(key)
        axis.set_ylim(-0.05, 1.05)
        axis.set_title(title)
        axis.grid(alpha=0.3)
    axes[0].legend(fontsize="small")
    return _png(figure)


def _heatmap(table: Table, first: str, second: str) -> str:
    """Success and collision rate over every pair of values of two params (all worlds, seeds)."""
    import matplotlib.pyplot as plt

    a, b = table.number(f"param.{first}"), table.number(f"param.{second}")
    rows, cols = np.unique(a), np.unique(b)
    figure, axes = plt.subplots(1, 2, figsize=(10.0, 3.8))
    for axis, title, measure in zip(axes, ("success rate", "collision rate"), (
            table.number("success"), table.number("collisions") > 0), strict=True):
        rate = np.array([[measure[(a == x) & (b == y)].mean() for y in cols] for x in rows])
        image = axis.imshow(rate, origin="lower", vmin=0.0, vmax=1.0, cmap="viridis",
                            aspect="auto")
        axis.set_xticks(range(len(cols)), [f"{v:g}" for v in cols])
        axis.set_yticks(range(len(rows)), [f"{v:g}" for v in rows])
        axis.set_xlabel(second)
        axis.set_ylabel(first)
        axis.set_title(title)
        for (i, j), value in np.ndenumerate(rate):
            axis.text(j, i, f"{value:.2f}", ha="center", va="center",
                      color="white" if value < 0.6 else "black", fontsize="small")
        figure.colorbar(image, ax=axis)
    return _png(figure)


def _goal_times(table: Table) -> str | None:
    """Histograms of the time to the first goal and to the last, per world."""
    import matplotlib.pyplot as plt

    times = [[float(t) for t in cell.split(";")] if cell else []
             for cell in table.text("goal_times")]
    if not any(times):
        return None
    worlds = table.text("world")
    figure, axes = plt.subplots(1, 2, figsize=(9.0, 3.2))
    for world in dict.fromkeys(worlds):
        mine = [t for t, w in zip(times, worlds, strict=True) if w == world and t]
        goals = table.number("goals")[worlds.index(world)]
        last = [t[-1] for t in mine if len(t) == goals]
        axes[0].hist([t[0] for t in mine], bins=20, alpha=0.6, label=world)
        if last:
            axes[1].hist(last, bins=20, alpha=0.6, label=world)
    if not axes[1].patches:
        axes[1].text(0.5, 0.5, "no run reached every goal", ha="center", va="center",
                     transform=axes[1].transAxes)
    for axis, title in zip(axes, ("time to the first goal [s]", "time to every goal [s] "
                                  "(runs that reached all)"), strict=True):
        axis.set_title(title, fontsize="medium")
        axis.set_ylabel("runs")
        axis.grid(alpha=0.3)
    axes[0].legend(fontsize="small")
    return _png(figure)


def _worst(table: Table, limit: int) -> list[int]:
    """Row numbers of the worst runs: failures first, then fewer goals, more collisions."""
    success, reached = table.number("success"), table.number("goals_reached")
    collisions, clearance = table.number("collisions"), table.number("min_clearance")
    order = sorted(range(len(table.rows)), key=lambda k: (
        success[k], reached[k], -collisions[k],
        clearance[k] if np.isfinite(clearance[k]) else np.inf, k))
    return order[:limit]


def _summary(table: Table) -> list[list[str]]:
    worlds = table.text("world")
    success, collisions = table.number("success"), table.number("collisions")
    distance, violations = table.number("distance"), table.number("violations")
    reached, goals = table.number("goals_reached"), table.number("goals")
    lines = []
    for world in dict.fromkeys(worlds):
        mine = np.array([w == world for w in worlds])
        watched = violations[mine]
        lines.append([world, str(int(mine.sum())), f"{success[mine].mean():.0%}",
                      f"{reached[mine].mean():.1f} of {goals[mine][0]:g}",
                      f"{(collisions[mine] > 0).mean():.0%}",
                      f"{np.nanmean(distance[mine]):.2f}",
                      f"{int(np.nansum(watched))}" if np.isfinite(watched).any() else "—"])
    return lines


def _html_table(header: Sequence[str], lines: Sequence[Sequence[str]]) -> str:
    cells = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{cell}</td>" for cell in line) + "</tr>"
                   for line in lines)
    return f"<table><thead><tr>{cells}</tr></thead><tbody>{body}</tbody></table>"


STYLE = """body{font-family:sans-serif;margin:1.5em;max-width:1100px;color:#222}
table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid #ccc;padding:3px 7px;
font-size:0.85em;text-align:left;vertical-align:top}th{background:#f0f0f0}
code{font-size:0.8em;word-break:break-all}img{max-width:100%;margin:0.3em 0}"""


def write_report(path, title: str, table: Table, replay: dict[int, str],
                 failed: int = 0) -> None:
    """Write `report.html` for the table; `replay` maps run numbers to their commands."""
    import matplotlib

    matplotlib.use("Agg")
    parts = [f"<h1>Sweep <code>{html.escape(title)}</code></h1>",
             f"<p>{len(table.rows)} runs in the table"
             + (f", {failed} failed without a row" if failed else "") + ".</p>",
             "<h2>Per world</h2>",
             _html_table(("world", "runs", "success", "mean goals reached", "collided",
                          "mean distance [m]", "monitor violations"), _summary(table))]
    varied = [key for key in table.params if len(set(table.text(f"param.{key}"))) > 1]
    if table.rows and varied:
        parts.append("<h2>Rates over the param values</h2>")
        parts += [f"<h3><code>{html.escape(key)}</code></h3><img alt='{html.escape(key)}' "
                  f"src='data:image/png;base64,{_rate_plots(table, key)}'>" for key in varied]
    pairs = list(itertools.combinations(varied, 2))[:PAIRS_SHOWN]
    if table.rows and pairs:
        parts.append("<h2>Rates over pairs of params</h2>")
        parts += [f"<img alt='{html.escape(a)} × {html.escape(b)}' "
                  f"src='data:image/png;base64,{_heatmap(table, a, b)}'>" for a, b in pairs]
    times = _goal_times(table) if table.rows else None
    if times is not None:
        parts += ["<h2>Time to goal</h2>", f"<img alt='time to goal' "
                  f"src='data:image/png;base64,{times}'>"]
    header = ("run", "world", "seed", *(f"{key}" for key in table.params), "exit", "goals",
              "collisions", "min clearance [m]", "replay")
    lines = []
    for k in _worst(table, WORST_SHOWN):
        row = dict(zip(table.columns, table.rows[k], strict=True))
        run = int(row["run"])
        lines.append([row["run"], html.escape(row["world"]), row["seed"],
                      *(row[f"param.{key}"] for key in table.params),
                      html.escape(row["exit"]) + (f": {html.escape(row['error'])}"
                                                  if row["error"] else ""),
                      f"{row['goals_reached']}/{row['goals']}", row["collisions"],
                      f"{float(row['min_clearance']):.3f}" if row["min_clearance"] else "",
                      f"<code>{html.escape(replay.get(run, ''))}</code>"])
    parts += ["<h2>Worst runs</h2>", _html_table(header, lines)]
    page = ("<!DOCTYPE html><html><head><meta charset='utf-8'>"
            f"<title>ib2c sweep {html.escape(title)}</title><style>{STYLE}</style></head>"
            f"<body>{''.join(parts)}</body></html>\n")
    with open(path, "w", encoding="utf-8") as stream:
        stream.write(page)
