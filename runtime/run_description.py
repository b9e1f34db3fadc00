"""What a trace says about the run it records: its clock, provenance and the robot's frames.

An MCAP trace is self-describing: a metadata record `ib2c` names the network (with the
sha256 of its file), the seed, the robot, the world and the versions of the tools that made
it; the network file itself is attached; and the robot's sensors are placed on the robot
(`base → SENSOR` frame transforms) and the robot in the world (`world → base`).

Log times are `epoch` plus the run's time: for `ib2c sim` a fixed epoch
(`ib2c.runtime.foxglove_messages.SIM_EPOCH_NS`), so that the same inputs and seed give the
same bytes; for `ib2c run` the wall clock at the start of the run, each cycle stamped with
the time it was scheduled for.

>>> RunDescription(seed=3).metadata()["seed"]
'3'
"""

from __future__ import annotations

import hashlib
import platform
from dataclasses import dataclass, field
from importlib import metadata as package_metadata
from pathlib import Path

from ib2c.designer.robot_description import RobotSpec
from ib2c.runtime.foxglove_messages import SIM_EPOCH_NS, frame_transform
from ib2c.runtime.world_description import WorldSpec

VERSIONED = ("ib2c", "numpy", "pymunk", "pybullet", "mcap")
"""Packages whose versions the metadata records."""


def _version(package: str) -> str:
    try:
        return package_metadata.version(package)
    except package_metadata.PackageNotFoundError:
        return "absent"


@dataclass(frozen=True)
class RunDescription:
    """The run a trace records, beyond its per-cycle data.

    Attributes:
        network: the network file, attached to the trace (None: no attachment).
        seed: the seed of the sensors' noise (None: not simulated).
        robot: the robot, whose sensors become frames.
        world: the world, drawn as a scene.
        epoch: log time of the run's time 0 [ns].
        settings: further facts for the metadata (`backend`, `controller`, …).
    """

    network: Path | None = None
    seed: int | None = None
    robot: RobotSpec | None = None
    world: WorldSpec | None = None
    epoch: int = SIM_EPOCH_NS
    settings: dict[str, str] = field(default_factory=dict)

    def network_bytes(self) -> bytes:
        """The network file's content (empty without one)."""
        return self.network.read_bytes() if self.network is not None else b""

    def metadata(self) -> dict[str, str]:
        """The `ib2c` metadata record: provenance and versions, every value a string."""
        record = {"network": str(self.network or ""),
                  "network_sha256": hashlib.sha256(self.network_bytes()).hexdigest()
                  if self.network is not None else "",
                  "seed": "" if self.seed is None else str(self.seed),
                  "robot": self.robot.robot if self.robot is not None else "",
                  "world": self.world.world if self.world is not None else "",
                  "epoch_ns": str(self.epoch), "python": platform.python_version()}
        record.update({f"version.{name}": _version(name) for name in VERSIONED})
        record.update(self.settings)
        return record

    def sensor_transforms(self, stamp: int) -> list[dict]:
        """`foxglove.FrameTransform` base → SENSOR of every sensor of the robot."""
        if self.robot is None:
            return []
        return [frame_transform(stamp, "base", name, *map(float, sensor.pose))
                for name, sensor in self.robot.sensors.items()]


def run_settings(start, params: dict[str, float]) -> dict[str, str]:
    """The start pose and the params a run was given, for the trace's metadata.

    >>> run_settings((1.0, 2.0, 0.5), {"v_cruise": 0.3})
    {'start': '1.0,2.0,0.5', 'params': 'v_cruise=0.3'}
    >>> run_settings(None, {})
    {}
    """
    settings = {}
    if start is not None:
        settings["start"] = ",".join(repr(float(v)) for v in start)
    if params:
        settings["params"] = ",".join(f"{key}={value!r}" for key, value in params.items())
    return settings
