"""`trajectory.png`: the path of a run over the world map, and its heading when it turns in place.

The world (obstacles grey, open doors dashed), the goals with their tolerance, the path
coloured by time with a labelled dot every few seconds (`ib2c.runtime.plot_time`, the same
seconds and colours as the lines of `behaviours.png`), the robot's footprint at the start and
at the end, the pose estimate and the first and last plan of every planner; a key under the
map names each mark, and the colour bar is as tall as the map. A robot that stands or turns
on the spot for a while draws no path there, so then a panel under the map shows its heading
over time, the times it stands shaded.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

from ib2c.designer.robot_description import RobotSpec  # noqa: E402
from ib2c.runtime import plot_time  # noqa: E402
from ib2c.runtime.plot_labels import MapLabels  # noqa: E402
from ib2c.runtime.png_options import PNG  # noqa: E402
from ib2c.runtime.simulation import SimulationResult  # noqa: E402
from ib2c.runtime.world_description import WorldSpec  # noqa: E402

STANDING_SPEED = 0.01  # below this the robot stands [m/s]
# A run shows its heading when it stands this share of the time, or turns this much standing.
STANDING_SHARE = 0.15
STANDING_TURN = math.pi / 4  # [rad]
_WIDTH = 7.0  # the widest figure [inch]
_LEFT, _MAP_WIDTH, _MAP_HEIGHT = 0.75, 5.2, 5.2  # the map's margin and largest size [inch]
_TITLE, _X_LABEL, _HEADING = 0.55, 0.5, 1.35  # heights [inch]
_KEY_ROW, _KEY_AIR = 0.17, 0.12  # a row of the key and the air under it [inch]
_BAR = 1.0  # the colour bar and its label right of the map [inch]
_NARROWEST, _THREE_COLUMNS = 5.0, 6.5  # [inch]: two, three columns of the key fit
_MOST_SEGMENTS = 1000


def _footprint(axes, robot: RobotSpec, pose: tuple[float, float, float], colour: str) -> None:
    x, y, heading = pose
    c, s = math.cos(heading), math.sin(heading)
    body = robot.body
    cx, cy = body.center
    centre = (x + c * cx - s * cy, y + s * cx + c * cy)
    if body.shape == "circle":
        axes.add_patch(Circle(centre, float(body.radius), fill=False, color=colour, lw=1.5))
        reach = float(body.radius)
    else:
        half_x, half_y = 0.5 * float(body.length), 0.5 * float(body.width)
        corners = [(cx + sx * half_x, cy + sy * half_y) for sx, sy in
                   ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        axes.add_patch(Polygon([(x + c * px - s * py, y + s * px + c * py) for px, py in corners],
                               closed=True, fill=False, color=colour, lw=1.5))
        reach = half_x
    axes.plot([x, x + c * reach], [y, y + s * reach], color=colour, lw=1.5)


def standing(result: SimulationResult) -> np.ndarray:
    """Per cycle, whether the robot stands (moves slower than `STANDING_SPEED`)."""
    trajectory = result.trajectory
    if len(trajectory) < 2:
        return np.zeros(len(trajectory), dtype=bool)
    speed = np.hypot(*np.diff(trajectory[:, :2], axis=0).T) / result.dt
    return np.append(speed < STANDING_SPEED, speed[-1] < STANDING_SPEED)


def turns_in_place(result: SimulationResult) -> bool:
    """Whether the run stands long, or turns far while standing: its heading is worth a panel."""
    still = standing(result)
    if not len(still):
        return False
    turn = np.abs(np.diff(np.unwrap(result.trajectory[:, 2])))
    return bool(still.mean() >= STANDING_SHARE or turn[still[:-1]].sum() >= STANDING_TURN)


def _coloured(axes, x: np.ndarray, y: np.ndarray, times: np.ndarray, norm) -> LineCollection:
    """A line through the points coloured by time, of at most `_MOST_SEGMENTS` segments.

    A path of thousands of cycles looks the same through every few of them, and a line costs
    far less to draw than a dot per cycle.
    """
    every = max(1, math.ceil(len(x) / _MOST_SEGMENTS))
    keep = np.unique(np.append(np.arange(0, len(x), every), len(x) - 1))
    points = np.column_stack((x[keep], y[keep]))
    segments = list(np.stack((points[:-1], points[1:]), axis=1))
    line = LineCollection(segments, cmap=plot_time.COLOURS, norm=norm, linewidths=2.0,
                          capstyle="round")
    line.set_array(times[keep][:-1])
    axes.add_collection(line)
    return line


def _world(axes, world: WorldSpec) -> None:
    geometry = world.geometry()
    for polygon in geometry.polygons:
        axes.add_patch(Polygon(polygon, closed=True, color="0.45"))
    for x, y, radius in geometry.circles:
        axes.add_patch(Circle((x, y), radius, color="0.45"))
    for door in world.doors:
        if door.open:
            axes.plot([door.start[0], door.end[0]], [door.start[1], door.end[1]], "--",
                      color="tab:brown", lw=1)


def _goals(axes, world: WorldSpec, labels: MapLabels) -> None:
    # A tour may visit a place twice: one marker per place, labelled with every visit.
    visits: dict[tuple[float, float], list[int]] = {}
    for k, (gx, gy) in enumerate(world.goals):
        visits.setdefault((float(gx), float(gy)), []).append(k + 1)
    for (gx, gy), numbers in visits.items():
        axes.add_patch(Circle((gx, gy), world.goal_tolerance, fill=False, color="tab:orange",
                              ls=":"))
        axes.plot(gx, gy, "*", color="tab:orange", ms=12, zorder=3)
        label = (f"goal {numbers[0]}" if len(numbers) == 1
                 else "goals " + ", ".join(map(str, numbers)))
        axes.annotate(label, (gx, gy), textcoords="offset points",
                      xytext=labels.place((gx, gy), label, 9), fontsize=9,
                      bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                            "alpha": 0.8})


def _time_marks(axes, times: np.ndarray, trajectory: np.ndarray, norm, near: float,
                labels: MapLabels) -> None:
    """A dot every few seconds on the path, coloured by time and labelled with it.

    Marks within `near` [m] of the previous labelled one (the robot stood) share its label.
    """
    marked = plot_time.marks(float(times[-1]))
    at = np.minimum(np.searchsorted(times, marked), len(times) - 1)
    axes.scatter(trajectory[at, 0], trajectory[at, 1], c=marked, cmap=plot_time.COLOURS,
                 norm=norm, s=28, edgecolors="black", linewidths=0.6, zorder=4)
    places: list[tuple[int, list[float]]] = []
    for second, k in zip(marked, at, strict=True):
        if places and math.dist(trajectory[places[-1][0], :2], trajectory[k, :2]) < near:
            places[-1][1].append(second)
        else:
            places.append((k, [second]))
    for k, seconds in places:
        label = f"{seconds[0]:g} s" if len(seconds) == 1 else f"{seconds[0]:g}–{seconds[-1]:g} s"
        at = (float(trajectory[k, 0]), float(trajectory[k, 1]))
        axes.annotate(label, at, textcoords="offset points",
                      xytext=labels.place(at, label, 7), fontsize=7, zorder=5,
                      bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none",
                            "alpha": 0.7})


def _key_handles(result: SimulationResult, world: WorldSpec, step: float) -> list[Line2D]:
    """The key's entries: only the marks the map draws (no goal in a world without goals)."""
    handles = [Line2D([], [], color="tab:green", marker="o", mfc="none", ls="none", ms=9,
                      label="start (footprint, heading)"),
               Line2D([], [], color="tab:red", marker="o", mfc="none", ls="none", ms=9,
                      label="end")]
    if world.goals:
        handles.append(Line2D([], [], color="tab:orange", marker="*", ls="none", ms=10,
                              label="goal (dotted: reached within)"))
    if any(door.open for door in world.doors):
        handles.append(Line2D([], [], color="tab:brown", ls="--", lw=1, label="open door"))
    handles += [Line2D([], [], color=plt.get_cmap(plot_time.COLOURS)(0.6), lw=2,
                       label="path, coloured by time"),
                Line2D([], [], color="black", marker="o",
                       mfc=plt.get_cmap(plot_time.COLOURS)(0.6), ls="none", ms=5,
                       label=f"every {step:g} s (as in behaviours.png)")]
    if result.estimates:
        position, _ = result.localization_errors()
        module = result.estimate[0].rsplit(".", 1)[0]
        handles.append(Line2D([], [], color="black", ls="--", lw=0.8,
                              label=f"estimate `{module}` (error mean {np.nanmean(position):.3f}"
                                    f" m, max {np.nanmax(position):.3f} m)"))
    for module, plans in result.plans.items():
        drawn = [plans[0]] if len(plans) == 1 else [plans[0], plans[-1]]
        for (time, _), style in zip(drawn, (":", "-."), strict=False):
            handles.append(Line2D([], [], color="tab:purple", ls=style, lw=1.2,
                                  label=f"plan `{module}` at {time:.1f} s"))
    return handles


def _key_columns(handles: list[Line2D], width: float) -> int:
    """Three columns of the key where the figure [inch] is wide enough, else two."""
    return 3 if len(handles) <= 6 and width >= _THREE_COLUMNS else 2


def _key_height(handles: list[Line2D], width: float) -> float:
    """The height [inch] the key takes under the map: its rows and a little air."""
    return _KEY_AIR + _KEY_ROW * math.ceil(len(handles) / _key_columns(handles, width))


def _heading(axes, result: SimulationResult, times: np.ndarray, norm) -> None:
    """Heading over time [°], coloured like the path, standing times shaded."""
    heading = np.degrees(np.unwrap(result.trajectory[:, 2]))
    _coloured(axes, times, heading, times, norm)
    axes.set_ylim(heading.min() - 5.0, heading.max() + 5.0)
    still = standing(result)
    edges = np.flatnonzero(np.diff(np.concatenate(([0], still.astype(int), [0]))))
    for first, last in zip(edges[::2], edges[1::2], strict=True):
        axes.axvspan(times[first], times[last - 1], color="0.88", zorder=0, lw=0)
    axes.set_xlim(times[0], times[-1])
    axes.set_xlabel("time [s] (shaded: standing)", fontsize=8)
    axes.set_ylabel("heading [°]", fontsize=8)
    axes.tick_params(labelsize=7)


def plot_trajectory(result: SimulationResult, robot: RobotSpec, world: WorldSpec,
                    path: Path) -> None:
    """The path over the world map (and the heading over time if it turns in place)."""
    figure = trajectory_figure(result, robot, world)
    figure.savefig(path, pil_kwargs=PNG)
    plt.close(figure)


def trajectory_figure(result: SimulationResult, robot: RobotSpec, world: WorldSpec) -> Figure:
    """The figure of `plot_trajectory` (the caller closes it)."""
    trajectory = result.trajectory
    with_heading = turns_in_place(result)
    x_min, y_min, x_max, y_max = world.geometry().bounds()
    if len(trajectory):
        x_min, x_max = min(x_min, trajectory[:, 0].min()), max(x_max, trajectory[:, 0].max())
        y_min, y_max = min(y_min, trajectory[:, 1].min()), max(y_max, trajectory[:, 1].max())
    margin = 0.3
    x_min, x_max, y_min, y_max = x_min - margin, x_max + margin, y_min - margin, y_max + margin
    # The map's axes get the world's own proportions, so no aspect shrinks them afterwards.
    scale = min(_MAP_WIDTH / (x_max - x_min), _MAP_HEIGHT / (y_max - y_min))  # [inch/m]
    map_width, map_height = scale * (x_max - x_min), scale * (y_max - y_min)
    # A tall narrow world gets a narrow figure, not a map beside an empty half.
    width = min(_WIDTH, max(_NARROWEST, _LEFT + map_width + _BAR))
    times = np.array([p[0] for p in result.pose])
    handles = _key_handles(result, world, plot_time.step(float(times[-1]) if len(times) else 0.0))
    key = _key_height(handles, width)
    lower = key + (_HEADING if with_heading else 0.0) + _X_LABEL
    height = lower + map_height + _TITLE
    figure = plt.figure(figsize=(width, height), dpi=110)
    axes = figure.add_axes((_LEFT / width, lower / height, map_width / width,
                            map_height / height))
    _world(axes, world)
    # Goals first: their labels take the free places, the time dots' labels keep out of them.
    labels = MapLabels(scale)
    _goals(axes, world, labels)
    norm = plt.Normalize(0.0, float(times[-1]) if len(times) else 1.0)
    if len(trajectory):
        points = _coloured(axes, trajectory[:, 0], trajectory[:, 1], times, norm)
        # In the map's own coordinates: as tall as the map, whatever its proportions.
        bar = axes.inset_axes((1.03, 0.0, 0.035, 1.0))
        figure.colorbar(points, cax=bar, label="time [s]")
        _time_marks(axes, times, trajectory, norm, near=0.15 / scale, labels=labels)
        _footprint(axes, robot, tuple(trajectory[0]), "tab:green")
        _footprint(axes, robot, tuple(trajectory[-1]), "tab:red")
    if result.estimates:
        estimate = np.array(result.estimates)
        axes.plot(estimate[:, 0], estimate[:, 1], "--", color="black", lw=0.8)
    for plans in result.plans.values():
        drawn = [plans[0]] if len(plans) == 1 else [plans[0], plans[-1]]
        for (_, points), style in zip(drawn, (":", "-."), strict=False):
            if len(points):
                axes.plot(points[:, 0], points[:, 1], style, color="tab:purple", lw=1.2)
    axes.set_xlim(x_min, x_max)
    axes.set_ylim(y_min, y_max)
    axes.set_aspect("equal")
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    # A world without goals (an explorer's) has nothing to count: "0/0 goals" read as a fault.
    goals = f", {result.goals_reached}/{len(world.goals)} goals" if world.goals else ""
    figure.suptitle(f"{result.network} on {robot.robot} in {world.world}\n"
                    f"{len(result.pose) * result.dt:.1f} s, {result.collisions} collisions"
                    f"{goals}", fontsize=10, y=1 - 0.05 / height, va="top")
    if with_heading and len(trajectory):
        panel = max(map_width, width - _LEFT - _BAR)
        _heading(figure.add_axes((_LEFT / width, (key + 0.45) / height, panel / width,
                                  (_HEADING - 0.55) / height)), result, times, norm)
    figure.legend(handles=handles, loc="lower center", ncol=_key_columns(handles, width),
                  fontsize=7.5, frameon=False, bbox_to_anchor=(0.5, 0.0))
    return figure
