"""The runs of a sweep, fixed before any of them starts: their order, seeds and params.

Runs go world by world, within a world through every combination of param values (the first
param of the file varying slowest), within that through the seeds. Each run's noise seed is
drawn up front from `numpy.random.SeedSequence(entropy=SEED, spawn_key=(WORLD,))`: the listed
seed and the world's index name it, the param values do not, so every param value of a world
meets the same sensor noise and the same random start (common random numbers: a difference
between two values is the params', not the dice's). A run is a pure function of its task, so
the table is the same on any number of workers.

>>> from ib2c.runtime.sweep_description import SweepSpec
>>> spec = SweepSpec(sweep="s", network="n.yaml", worlds=["a.yaml", "b.yaml"], seconds=2,
...                  seeds=(0, 1), params={"k": (1.0, 2.0)})
>>> tasks = plan(spec, "n.yaml", None)
>>> [(t.index, t.world_index, t.params, t.seed) for t in tasks[:3]]
[(0, 0, (('k', 1.0),), 0), (1, 0, (('k', 1.0),), 1), (2, 0, (('k', 2.0),), 0)]
>>> tasks[0].noise_seed == tasks[2].noise_seed != tasks[4].noise_seed
True
"""

from __future__ import annotations

import hashlib
import itertools
import json
import os
import shlex
from dataclasses import asdict, dataclass

import numpy as np

from ib2c.designer.diagnostics import Diagnostic
from ib2c.designer.ir import NetworkIR
from ib2c.designer.loader import locate
from ib2c.designer.yaml_source import YamlDocument
from ib2c.runtime.param_values import name_problem, value_problem
from ib2c.runtime.sweep_description import SweepSpec


@dataclass(frozen=True)
class RunTask:
    """Everything one run needs, as plain data (a worker builds its own world from it).

    Attributes:
        index: the run's place in the table, from 0.
        network: the network file.
        robot: the robot file, or None for the network's `robot:`.
        world: the world file.
        world_index: its place in the sweep's `worlds`.
        backend: the physics engine.
        controller: interpreter, python or cpp.
        seconds: simulated time at most [s].
        until_goals: end once every goal is reached.
        max_collisions: end once there are more collisions, or None.
        seed: the seed as listed in the sweep.
        noise_seed: the seed of the run's sensor noise and random start.
        random_start: start from a free pose drawn from `noise_seed`.
        params: (qualified key, value) of every param the sweep varies.
        until_output: end once this network output reads 0.5 or more, or None.
    """

    index: int
    network: str
    robot: str | None
    world: str
    world_index: int
    backend: str
    controller: str
    seconds: float
    until_goals: bool
    max_collisions: int | None
    seed: int
    noise_seed: int
    random_start: bool
    params: tuple[tuple[str, float], ...]
    until_output: str | None = None

    def replay_command(self) -> str:
        """The `ib2c sim` command that runs this run again, alone."""
        words = ["ib2c", "sim", _shown(self.network)]
        if self.robot is not None:
            words += ["--robot", _shown(self.robot)]
        words += ["--world", _shown(self.world), "--backend", self.backend, "--controller",
                  self.controller, "--seconds", f"{self.seconds:g}", "--seed",
                  str(self.noise_seed)]
        if self.random_start:
            words.append("--random-start")
        if self.until_goals:
            words.append("--until-goals")
        if self.until_output is not None:
            words += ["--until", self.until_output]
        for key, value in self.params:
            words += ["--param", f"{key}={value!r}"]
        return shlex.join(words)


def _shown(path: str) -> str:
    """`path` relative to the working folder when it lies inside it."""
    relative = os.path.relpath(path)
    return path if relative.startswith("..") else relative


def noise_seed(seed: int, world_index: int) -> int:
    """The run's noise seed in [0, 2⁶³) from the listed seed and the world's index.

    >>> noise_seed(0, 0) == noise_seed(0, 0) != noise_seed(0, 1)
    True
    """
    sequence = np.random.SeedSequence(entropy=seed, spawn_key=(world_index,))
    return int(sequence.generate_state(1, np.uint64)[0] >> np.uint64(1))


def plan(spec: SweepSpec, network: str, robot: str | None) -> list[RunTask]:
    """Every run of the sweep in table order; `network`, `robot` are the resolved paths.

    The tasks name every file by its absolute path: a worker may run in another folder.
    """
    network = os.path.abspath(network)
    robot = os.path.abspath(robot) if robot is not None else None
    keys = tuple(spec.params)
    combinations = list(itertools.product(*(spec.params[key] for key in keys)))
    tasks: list[RunTask] = []
    for world_index, world in enumerate(spec.worlds):
        seeds = [(seed, noise_seed(seed, world_index)) for seed in spec.seeds]
        for values in combinations:
            for seed, derived in seeds:
                tasks.append(RunTask(
                    index=len(tasks), network=network, robot=robot,
                    world=os.path.abspath(spec.path(world)),
                    world_index=world_index, backend=spec.backend,
                    controller=spec.controller, seconds=float(spec.seconds),
                    until_goals=spec.stop.goals, max_collisions=spec.stop.collisions,
                    seed=seed, noise_seed=derived, random_start=spec.start == "random",
                    params=tuple(zip(keys, values, strict=True)),
                    until_output=spec.stop.output))
    return tasks


def plan_digest(tasks: list[RunTask]) -> str:
    """sha256 of every task: a table belongs to the plan whose digest it was started with."""
    text = json.dumps([asdict(task) for task in tasks], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def param_diagnostics(spec: SweepSpec, document: YamlDocument, ir: NetworkIR
                      ) -> list[Diagnostic]:
    """The sweep's params the network does not have or cannot take, at the sweep file's lines."""
    problems = []
    for key, values in spec.params.items():
        problem = name_problem(ir, key)
        if problem is not None:
            problems.append(locate(document.root, ("params", key), key=True).diagnostic(
                "E205", problem))
            continue
        for k, value in enumerate(values):
            problem = value_problem(ir, key, value)
            if problem is not None:
                where = ("params", key, k) if not isinstance(
                    document.root.plain()["params"][key], str) else ("params", key)
                problems.append(locate(document.root, where).diagnostic("E106", problem))
                break
    return problems
