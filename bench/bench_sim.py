"""Time the simulator: bare physics, the control loop and the whole `ib2c sim` command.

`python -m bench.bench_sim` (from the project root) runs the flagship
(`examples/05_flagship_explorer`) in `examples/worlds/two_rooms.yaml` until its goals are
reached (at most `--seconds`, 120 s by default) and prints, side by side, how many times faster
than real time each of these is:

- **bare pymunk** — only the physics of the same world: the body commands the control loop
  recorded, replayed tick by tick (240 Hz) through the backend's velocity servo, without sensors,
  readings or controller;
- **loop pymunk**, **loop pybullet** — `Simulation.run` with the reference interpreter, as
  `ib2c sim` calls it (sensors, readings, controller, recording), without loading the network or
  writing anything;
- **… generated Python**, **… compiled C++** — the same with the generated Python controller
  (`ib2c sim --controller python`) and with the generated C++ controller through its C ABI
  (`--controller cpp`, compiled into the cache before the timing); the same trace;
- **command**, **command, no plots** — the whole `ib2c sim` process (start-up, check, run, MCAP
  and CSV, plots) in a fresh interpreter with its default controller (the compiled C++ one,
  already in the cache), wall time of the process;
- **start-up and check** — `ib2c check` of the flagship in a fresh interpreter: the imports and
  the proofs every `ib2c sim` pays before its first cycle (`ib2c sim` itself skips the proofs
  of a network proved before, `ib2c.designer.check_cache`: the commands here run with the
  check cache filled, as every run after the first does).

`--baseline REV` also runs the command contenders with git revision `REV` of the package (laid
out from `git archive` as the installed package is, and put first on `PYTHONPATH`), in turn
with the current code in every pass: before and after, interleaved, and prints their ratios
pass by pass. The current code then runs from a copy laid out the same way. Without
`--baseline` the commands run through the editable install, the source tree byte-compiled
first (`compile_tree`), as an installed package is: where `PYTHONDONTWRITEBYTECODE` is set
the tree had no bytecode, and every process compiled it again; that, not the editable
install's import hook, made `ib2c check` of the flagship cost more through the install than
from a copy (0.99–1.39 against 1.17–1.66 s CPU in five alternations at load 16–18; both
compiled, five alternations at load about 1: 1.02–1.78 s through the install, 1.00–1.56 s
from a copy).

The contenders take turns in every pass, so a load phase of the shared machine hits all of them;
every figure is the best of `--passes` (default 3). Besides the wall time each row gives the CPU
time the contender used (its own process's, or the child process's user and system time for the
commands): on a machine shared with other jobs the wall time grows with their load, the CPU time
much less, so × real time by CPU time is what the same code does on an idle core (the plots'
child process counts into the command's CPU time, although it runs beside the parent).
Options: `--seconds S`, `--passes N`, `--backends pymunk` (default: both), `--baseline REV`,
`--commands-only` (only the commands and the check).
"""

from __future__ import annotations

import argparse
import io
import os
import resource
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path
from typing import Any

from bench.targets import Target, table
from ib2c.cli.sim_command import _estimate, pose_modules
from ib2c.designer.execution.monitors import Monitor
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import RobotSpec, load_robot
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.compiled_controller import ControllerBuild, compiler
from ib2c.runtime.controllers import make_controller
from ib2c.runtime.simulation import Simulation, SimulationResult
from ib2c.runtime.world_description import load_world

ROOT = Path(__file__).resolve().parent.parent
LOOP_TARGETS = {"pymunk": 150.0, "pybullet": 40.0}
"""Backend → the least × real time the flagship's control loop must run at, with the default
controller (the fastest available: compiled C++ where a compiler is)."""
COMMAND_TARGET = 60.0
"""The least × real time the whole `ib2c sim` command with plots must run at."""
NETWORK = ROOT / "examples" / "05_flagship_explorer" / "network.yaml"
WORLD = ROOT / "examples" / "worlds" / "two_rooms.yaml"


def _flagship() -> tuple[Any, RobotSpec]:
    """The flagship's IR and its robot (the network names it relative to the project root)."""
    ir = build(NETWORK).ir
    assert ir is not None and ir.robot is not None
    return ir, load_robot(str(ROOT / ir.robot))


def control_loop(backend_name: str, seconds: float, controller: str = "interpreter"
                 ) -> tuple[float, SimulationResult, float]:
    """Wall time [s] of one `Simulation.run` of the flagship, its result and its CPU time [s].

    Args:
        backend_name: `pymunk` or `pybullet`.
        seconds: at most this much simulated time [s] (the run ends at the last goal).
        controller: `interpreter`, `python` or `cpp` (`ib2c.runtime.controllers`).
    """
    ir, robot = _flagship()
    world = load_world(WORLD)
    estimate, _ = _estimate(ir, None)
    assert estimate is not None
    compared = [name for name in pose_modules(ir)
                if estimate and name != estimate[0].rsplit(".", 1)[0]]
    backend = make_backend(backend_name, robot, world, ir.dt)
    try:
        _, network = make_controller(controller, ir,
                                     Monitor() if controller == "interpreter" else None)
        simulation = Simulation(network, backend,
                                trace_columns=ir.trace_columns(), network=ir.name,
                                estimate=estimate, compared=compared)
        start, cpu = time.perf_counter(), time.process_time()
        result = simulation.run(seconds, stop_when_done=True)
        elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
    finally:
        backend.close()
    return elapsed, result, cpu


def bare_pymunk(result: SimulationResult) -> tuple[float, float]:
    """Wall and CPU time [s] of replaying the run's body commands on the physics alone."""
    ir, robot = _flagship()
    backend = make_backend("pymunk", robot, load_world(WORLD), ir.dt)
    backend.reset(0)
    ticks_per_cycle = backend.physics_rate * backend.control_period
    tick = backend._tick
    start, cpu = time.perf_counter(), time.process_time()
    done = 0
    for cycle, (vx, vy, omega) in enumerate(result.commands):
        end = int(round((cycle + 1) * ticks_per_cycle))
        while done < end:
            tick(vx, vy, omega)
            done += 1
    return time.perf_counter() - start, time.process_time() - cpu


# Where each folder of the source tree sits in the installed package (pyproject.toml).
PACKAGE_FOLDERS = {"ib2c": "ib2c", "designer": "ib2c/designer", "runtime": "ib2c/runtime",
                   "codegen": "ib2c/codegen", "library": "ib2c/library",
                   "firmware": "ib2c/firmware"}


def compile_tree() -> None:
    """Byte-compile the source tree, as installing the package does.

    The commands run through the editable install from the source folders; where the
    environment sets `PYTHONDONTWRITEBYTECODE`, no process writes `__pycache__`, and every
    fresh `ib2c` process compiled its 170-odd modules from source again (0.37 s of the
    flagship's `ib2c sim` under cProfile), which no installed copy pays.
    """
    subprocess.run([sys.executable, "-m", "compileall", "-q",
                    *(str(ROOT / top) for top in PACKAGE_FOLDERS)], check=True,
                   capture_output=True)


def baseline_package(revision: str | None, folder: Path) -> Path:
    """The package laid out in `folder` as installed; the path entry.

    Args:
        revision: a git revision, or None for the working tree as it is.
        folder: where (empty).
    """
    if revision is None:
        for top, inside in PACKAGE_FOLDERS.items():
            shutil.copytree(ROOT / top, folder / inside, dirs_exist_ok=True,
                            ignore=shutil.ignore_patterns("__pycache__", *PACKAGE_FOLDERS)
                            if top == "ib2c" else shutil.ignore_patterns("__pycache__"))
    else:
        archive = subprocess.run(["git", "archive", revision, *PACKAGE_FOLDERS], cwd=ROOT,
                                 check=True, capture_output=True).stdout
        with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
            for member in tar.getmembers():
                top, _, rest = member.name.partition("/")
                if top in PACKAGE_FOLDERS and (rest or member.isdir()):
                    member.name = f"{PACKAGE_FOLDERS[top]}/{rest}".rstrip("/")
                    tar.extract(member, folder, filter="data")
    # Compiled once here, so that no timed run pays the byte-compilation.
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(folder)], check=True)
    return folder


def whole_command(seconds: float, plots: bool, package: Path | None = None
                  ) -> tuple[float, float]:
    """Wall and CPU time [s] of one `ib2c sim` process of the flagship (`package`: the code's)."""
    with tempfile.TemporaryDirectory() as folder:
        command = [sys.executable, "-m", "ib2c", "sim", str(NETWORK), "--world", str(WORLD),
                   "--seconds", f"{seconds:g}", "--until-goals", "-o", folder]
        if not plots:
            command.append("--no-plots")
        return _process(command, package)


def check_command(package: Path | None = None) -> tuple[float, float]:
    """Wall and CPU time [s] of one `ib2c check` process of the flagship (start-up, proofs)."""
    return _process([sys.executable, "-m", "ib2c", "check", str(NETWORK)], package)


def _process(command: list[str], package: Path | None = None) -> tuple[float, float]:
    """Wall time [s] of a process and the CPU time [s] it and its children used.

    Args:
        command: the process.
        package: a folder holding another `ib2c` package to run (first on `PYTHONPATH`).
    """
    environment = dict(os.environ)
    if package is not None:  # run from its folder: `-m ib2c` imports from the working folder
        environment["PYTHONPATH"] = os.pathsep.join(
            [str(package), *filter(None, [environment.get("PYTHONPATH")])])
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(command, cwd=package or ROOT, check=True, capture_output=True,
                   env=environment)
    elapsed = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return elapsed, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main(argv: list[str] | None = None) -> int:
    """Run every contender `--passes` times and print × real time of the best pass."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=120.0)
    parser.add_argument("--passes", type=int, default=3)
    parser.add_argument("--backends", nargs="+", default=["pymunk", "pybullet"])
    parser.add_argument("--baseline", metavar="REV", help="git revision to compare the "
                        "commands with")
    parser.add_argument("--commands-only", action="store_true")
    args = parser.parse_args(argv)
    if not args.baseline:
        compile_tree()
        return _measure(args, None, None)
    # Both laid out alike: the editable install's import hook costs every start-up more.
    with tempfile.TemporaryDirectory() as before, tempfile.TemporaryDirectory() as after:
        return _measure(args, baseline_package(args.baseline, Path(before)),
                        baseline_package(None, Path(after)))


def _measure(args, baseline: Path | None, current: Path | None) -> int:
    """Time every contender (`main`); the commands with the `baseline` and `current` packages
    (None: the installed one)."""
    best: dict[str, float] = {}
    best_cpu: dict[str, float] = {}
    simulated: dict[str, float] = {}
    controllers = ["interpreter", "python"] + (["cpp"] if compiler() is not None else [])
    if "cpp" in controllers:
        ControllerBuild(_flagship()[0]).build()  # compiled once, before any timing
    labels = {"interpreter": "", "python": ", generated Python", "cpp": ", compiled C++"}

    passes: dict[str, list[tuple[float, float]]] = {}
    loads: list[float] = []  # the 1-minute load average after every contender

    def keep(name: str, times: tuple[float, float], seconds: float) -> None:
        best[name] = min(best.get(name, float("inf")), times[0])
        best_cpu[name] = min(best_cpu.get(name, float("inf")), times[1])
        simulated[name] = seconds
        passes.setdefault(name, []).append(times)
        loads.append(os.getloadavg()[0])

    if args.commands_only:
        args.backends = []
    for _ in range(args.passes):
        for backend in args.backends:
            for controller in controllers:
                elapsed, result, cpu = control_loop(backend, args.seconds, controller)
                run_seconds = len(result.pose) * result.dt
                keep(f"loop {backend}{labels[controller]}", (elapsed, cpu), run_seconds)
                if backend == "pymunk" and controller == "interpreter":
                    keep("bare pymunk", bare_pymunk(result), run_seconds)
        if "loop pymunk" not in simulated:  # the command runs on pymunk: its simulated time
            _, result, _ = control_loop("pymunk", args.seconds, controllers[-1])
            simulated["loop pymunk"] = len(result.pose) * result.dt
        seconds = simulated["loop pymunk"]
        for package, label in ([(baseline, f" ({args.baseline})")] if baseline else []) + [
                (current, "")]:
            for plots in (True, False):
                keep(("command" if plots else "command, no plots") + label,
                     whole_command(args.seconds, plots, package), seconds)
            keep("start-up and check" + label, check_command(package), seconds)
    commands = ["command", "command, no plots", "start-up and check"]
    order = ["bare pymunk", *(f"loop {b}{labels[c]}" for b in args.backends for c in controllers),
             *(f"{name} ({args.baseline})" for name in commands if args.baseline), *commands]
    print("| contender | simulated s | wall s | × real time | CPU s | × real time by CPU |")
    print("|---|---:|---:|---:|---:|---:|")
    for name in order:
        if name in best:
            print(f"| {name} | {simulated[name]:.2f} | {best[name]:.4g} | "
                  f"{simulated[name] / best[name]:.1f} | {best_cpu[name]:.4g} | "
                  f"{simulated[name] / best_cpu[name]:.1f} |")
    print(f"\nload average during the passes: {min(loads):.1f}–{max(loads):.1f}")
    default = controllers[-1]  # what `ib2c sim` runs without --controller
    shown = labels[default].removeprefix(", ") or default
    targets = []
    for backend in args.backends:
        name = f"loop {backend}{labels[default]}"
        if backend in LOOP_TARGETS and name in best:
            targets.append(Target(f"control loop on {backend} ({shown}, wall)",
                                  simulated[name] / best[name], LOOP_TARGETS[backend],
                                  "× real time", at_least=True))
    targets.append(Target("whole `ib2c sim` with plots (wall)",
                          simulated["command"] / best["command"], COMMAND_TARGET,
                          "× real time", at_least=True))
    print("\n" + table(targets))
    if baseline is not None:  # the passes ran the two in turn: their ratios pass by pass
        print()
        for name in commands:
            pairs = zip(passes[f"{name} ({args.baseline})"], passes[name], strict=True)
            ratios = [(after[0] / before[0], after[1] / before[1]) for before, after in pairs]
            print(f"{name}, current : {args.baseline} per pass: wall "
                  + ", ".join(f"{w:.2f}" for w, _ in ratios) + "; CPU "
                  + ", ".join(f"{c:.2f}" for _, c in ratios))
    return 0


if __name__ == "__main__":
    sys.exit(main())
