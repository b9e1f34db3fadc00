"""Plots of a simulation run (matplotlib, Agg backend: no display needed).

- `trajectory.png` (`ib2c.runtime.plot_trajectory`): the world map, goals, the path coloured by
  time with a dot every few seconds, start and end footprints, the pose estimate and plans, a
  key; the heading over time under it when the robot stands or turns on the spot a while.
- `behaviours.png` (`ib2c.runtime.plot_behaviours`): the network's outputs, inputs and every
  behaviour's ι, a, r over simulated time, one panel per signal that changes, the constant ones
  listed in a note; one legend, and lines at the seconds of the trajectory's dots.
- `map_MODULE.png`: for every map the controller builds, its final state (occupied dark, free
  light, never observed tinted, each named in the key), the world's obstacles outlined over
  it, the true path and the estimate, and the agreement with the world in the title.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Patch, Polygon  # noqa: E402

from ib2c.designer.robot_description import RobotSpec  # noqa: E402
from ib2c.runtime.plot_behaviours import plot_behaviours  # noqa: E402
from ib2c.runtime.plot_trajectory import plot_trajectory  # noqa: E402
from ib2c.runtime.png_options import PNG  # noqa: E402
from ib2c.runtime.simulation import SimulationResult  # noqa: E402
from ib2c.runtime.world_description import WorldSpec  # noqa: E402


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
    # The cells' shades are no line of their own: the key names them too.
    shades = [Patch(facecolor="black", label="occupied"),
              Patch(facecolor="white", edgecolor="0.6", label="free"),
              Patch(facecolor="#cfe3f2", label="never observed"),
              Patch(facecolor="none", edgecolor="tab:red", label="world")]
    axes.legend(handles=axes.get_legend_handles_labels()[0] + shades, loc="lower right",
                fontsize=8, framealpha=0.85)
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
    figure.subplots_adjust(left=0.1, right=0.97, bottom=0.08, top=0.9)  # no layout pass per run
    figure.savefig(path, pil_kwargs=PNG)
    plt.close(figure)


def write_plots(result: SimulationResult, robot: RobotSpec, world: WorldSpec,
                directory: Path | str, behaviours: bool = True) -> list[Path]:
    """Every plot into `directory` (`behaviours.png` only with `behaviours`); their paths."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    trajectory = directory / "trajectory.png"
    plot_trajectory(result, robot, world, trajectory)
    written = [trajectory]
    if behaviours:
        plot_behaviours(result, directory / "behaviours.png")
        written.append(directory / "behaviours.png")
    for module in result.maps:
        path = directory / f"map_{module}.png"
        plot_map(result, module, world, path)
        written.append(path)
    return written
