"""Plots of a simulation run (matplotlib, Agg backend: no display needed).

- `trajectory.png`: the world map (obstacles grey, open doors dashed), start, goals, the path
  coloured by time, the robot's footprint at the start and at the end, the pose estimate and
  the first and last plan of every planner.
- `behaviours.png`: for every behaviour its activation ι, activity a and target rating r over
  simulated time, one small panel each.
- `map_MODULE.png`: for every map the controller builds, its final state (occupied dark, free
  light, never observed tinted), the world's obstacles outlined over it, the true path and the
  estimate, and the agreement with the world in the title.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

from ib2c.designer.robot_description import RobotSpec  # noqa: E402
from ib2c.runtime.mcap_trace import behaviour_names  # noqa: E402
from ib2c.runtime.simulation import SimulationResult  # noqa: E402
from ib2c.runtime.world_description import WorldSpec  # noqa: E402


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


def plot_trajectory(result: SimulationResult, robot: RobotSpec, world: WorldSpec,
                    path: Path) -> None:
    """The path over the world map, written to `path`."""
    geometry = world.geometry()
    figure, axes = plt.subplots(figsize=(7, 6), dpi=110)
    for polygon in geometry.polygons:
        axes.add_patch(Polygon(polygon, closed=True, color="0.45"))
    for x, y, radius in geometry.circles:
        axes.add_patch(Circle((x, y), radius, color="0.45"))
    for door in world.doors:
        if door.open:
            axes.plot([door.start[0], door.end[0]], [door.start[1], door.end[1]], "--",
                      color="tab:brown", lw=1)
    trajectory = result.trajectory
    if len(trajectory):
        times = np.array([p[0] for p in result.pose])
        points = axes.scatter(trajectory[:, 0], trajectory[:, 1], c=times, s=2, cmap="viridis")
        figure.colorbar(points, ax=axes, label="time [s]")
        _footprint(axes, robot, tuple(trajectory[0]), "tab:green")
        _footprint(axes, robot, tuple(trajectory[-1]), "tab:red")
    if result.estimates:
        estimate = np.array(result.estimates)
        position, _ = result.localization_errors()
        module = result.estimate[0].rsplit(".", 1)[0]
        axes.plot(estimate[:, 0], estimate[:, 1], "--", color="black", lw=0.8,
                  label=f"estimate `{module}` (error mean {np.nanmean(position):.3f} m, "
                        f"max {np.nanmax(position):.3f} m)")
        axes.legend(loc="lower right", fontsize=8, framealpha=0.85)
    for module, plans in result.plans.items():
        drawn = [plans[0]] if len(plans) == 1 else [plans[0], plans[-1]]
        for (time, points), style in zip(drawn, (":", "-."), strict=False):
            if len(points):
                axes.plot(points[:, 0], points[:, 1], style, color="tab:purple", lw=1.2,
                          label=f"plan `{module}` at {time:.1f} s")
        axes.legend(loc="lower right", fontsize=8, framealpha=0.85)
    # A tour may visit a place twice: one marker per place, labelled with every visit.
    visits: dict[tuple[float, float], list[int]] = {}
    for k, (gx, gy) in enumerate(world.goals):
        visits.setdefault((float(gx), float(gy)), []).append(k + 1)
    for place, ((gx, gy), numbers) in enumerate(visits.items()):
        axes.add_patch(Circle((gx, gy), world.goal_tolerance, fill=False, color="tab:orange",
                              ls=":"))
        axes.plot(gx, gy, "*", color="tab:orange", ms=12)
        label = (f"goal {numbers[0]}" if len(numbers) == 1
                 else "goals " + ", ".join(map(str, numbers)))
        # Alternate above and below so labels of neighbouring goals do not run into each other.
        axes.annotate(label, (gx, gy), textcoords="offset points",
                      xytext=(6, 6 if place % 2 == 0 else -14), fontsize=9,
                      bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                            "alpha": 0.8})
    x_min, y_min, x_max, y_max = geometry.bounds()
    if len(trajectory):
        x_min, x_max = min(x_min, trajectory[:, 0].min()), max(x_max, trajectory[:, 0].max())
        y_min, y_max = min(y_min, trajectory[:, 1].min()), max(y_max, trajectory[:, 1].max())
    margin = 0.3
    axes.set_xlim(x_min - margin, x_max + margin)
    axes.set_ylim(y_min - margin, y_max + margin)
    axes.set_aspect("equal")
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    axes.set_title(f"{result.network} on {robot.robot} in {world.world}\n"
                   f"{len(result.pose) * result.dt:.1f} s, {result.collisions} collisions, "
                   f"{result.goals_reached}/{len(world.goals)} goals", fontsize=10)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


# Margins and gaps of the behaviour panels [inch]: what `tight_layout` finds for their fixed
# fonts and the fixed range of ι, a, r, without measuring every label of every run again.
_PANEL_MARGINS = {"left": 0.40, "right": 0.15, "bottom": 0.51, "top": 0.66}
_PANEL_GAPS = (0.40, 0.39)  # between columns, between rows


def _fixed_layout(figure, rows: int, cols: int) -> None:
    """Place a grid of `rows` × `cols` panels with the margins and gaps above."""
    width, height = figure.get_size_inches()
    margins = _PANEL_MARGINS
    panel_width = (width - margins["left"] - margins["right"] - (cols - 1) * _PANEL_GAPS[0]) / cols
    panel_height = (height - margins["bottom"] - margins["top"]
                    - (rows - 1) * _PANEL_GAPS[1]) / rows
    figure.subplots_adjust(left=margins["left"] / width, right=1 - margins["right"] / width,
                           bottom=margins["bottom"] / height, top=1 - margins["top"] / height,
                           wspace=_PANEL_GAPS[0] / panel_width,
                           hspace=_PANEL_GAPS[1] / panel_height)


def plot_behaviours(result: SimulationResult, path: Path) -> None:
    """ι, a and r of every behaviour over time, written to `path`."""
    names = behaviour_names(result.trace_columns)
    columns = list(result.trace_columns[1:])
    data = np.array(result.trace, dtype=float).reshape(len(result.trace), len(columns))
    times = np.array([p[0] for p in result.pose])
    count = max(len(names), 1)
    cols = 3 if count > 4 else 1 if count == 1 else 2
    rows = math.ceil(count / cols)
    figure, grid = plt.subplots(rows, cols, figsize=(4.2 * cols, 1.9 * rows + 0.6), dpi=100,
                                sharex=True, squeeze=False)
    for k, name in enumerate(names):
        axes = grid[k // cols][k % cols]
        for signal, style, label in (("iota", ":", "ι"), ("activity", "-", "a"),
                                     ("target_rating", "--", "r")):
            axes.plot(times, data[:, columns.index(f"{name}.{signal}")], style, label=label,
                      lw=1.2)
        axes.set_title(name, fontsize=9)
        axes.set_ylim(-0.05, 1.05)
        axes.tick_params(labelsize=7)
        if k == 0:
            axes.legend(fontsize=7, loc="upper right", ncol=3)
    for k in range(len(names), rows * cols):
        grid[k // cols][k % cols].axis("off")
    for axes in grid[-1]:
        axes.set_xlabel("time [s]", fontsize=8)
    figure.suptitle(f"{result.network}: activation ι, activity a, target rating r")
    _fixed_layout(figure, rows, cols)
    figure.savefig(path)
    plt.close(figure)


def plot_map(result: SimulationResult, module: str, world: WorldSpec, path: Path) -> None:
    """The final map of `module` with the world outlined over it, written to `path`."""
    from ib2c.runtime.maps import map_agreement

    time, image = result.maps[module][-1]
    geometry = world.geometry()
    rows, columns = image.values.shape
    extent = (image.origin_x, image.origin_x + columns * image.resolution,
              image.origin_y, image.origin_y + rows * image.resolution)
    figure, axes = plt.subplots(figsize=(7, 6), dpi=110)
    colours = plt.get_cmap("gray_r").with_extremes(bad="#cfe3f2")  # bad: never observed
    axes.imshow(np.ma.masked_invalid(image.values), origin="lower", extent=extent, cmap=colours,
                vmin=0.0, vmax=1.0, interpolation="nearest")
    for polygon in geometry.polygons:
        axes.add_patch(Polygon(polygon, closed=True, fill=False, color="tab:red", lw=0.6))
    for x, y, radius in geometry.circles:
        axes.add_patch(Circle((x, y), radius, fill=False, color="tab:red", lw=0.6))
    trajectory = result.trajectory
    if len(trajectory):
        axes.plot(trajectory[:, 0], trajectory[:, 1], color="tab:green", lw=1.0,
                  label="true path")
    if result.estimates:
        estimate = np.array(result.estimates)
        axes.plot(estimate[:, 0], estimate[:, 1], "--", color="tab:blue", lw=0.8,
                  label=f"estimate `{result.estimate[0].rsplit('.', 1)[0]}`")
    if len(trajectory) or result.estimates:
        axes.legend(loc="lower right", fontsize=8, framealpha=0.85)
    agreement = map_agreement(image, geometry)
    axes.set_xlim(extent[0], extent[1])
    axes.set_ylim(extent[2], extent[3])
    axes.set_aspect("equal")
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    axes.set_title(f"{result.network}: map `{module}` at {time:.1f} s "
                   f"({columns}×{rows} cells of {image.resolution:g} m)\n"
                   f"{agreement.right_percent:.1f} % of observed cells right, "
                   f"{agreement.observed_percent:.1f} % observed; world outlined in red",
                   fontsize=9)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def write_plots(result: SimulationResult, robot: RobotSpec, world: WorldSpec,
                directory: Path | str) -> list[Path]:
    """Every plot into `directory`; return their paths."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    trajectory, behaviours = directory / "trajectory.png", directory / "behaviours.png"
    plot_trajectory(result, robot, world, trajectory)
    plot_behaviours(result, behaviours)
    written = [trajectory, behaviours]
    for module in result.maps:
        path = directory / f"map_{module}.png"
        plot_map(result, module, world, path)
        written.append(path)
    return written
