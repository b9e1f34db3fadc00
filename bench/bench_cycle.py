"""Cycle time of random networks: interpreter, generated Python, generated C++ and py_trees.

Run `python -m bench.bench_cycle [--sizes 10 100 1000] [--profiles typical heavy]`. For each
expression mix (`tests/network_expressions.py`) and size a random network
(`tests/network_generator.py`, seed 1) is built, interpreted, generated as Python and as C++
(compiled with -O2 -ffp-contract=off, compile time measured), written as a hand-written C++
cycle by `bench.hand_written` (the reference of the generated C++), and a py_trees tree of the
same node count is ticked as the peer, beside a bare py_trees leaf ticked once per behaviour
(the cheapest py_trees node); from `VECTORISE_FROM` behaviours the Python generated with
`vectorise` runs too. All run on the same input rows, twice: a bounded
random walk over each input's declared range (`smooth`, how sensor values move at 50 Hz; the
targets are judged on it) and independent uniform draws every cycle (`random`, which mostly
measures branch misprediction). Prints one table with per-cycle and per-node times and the
ratios the targets in bench/README.md are stated in. Exit status 0 always (a report, not a
test).
"""

from __future__ import annotations

import argparse
import gc
import importlib.util
import random
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench.hand_written import hand_written_program
from bench.targets import Target, table
from ib2c.codegen.cpp_target import cpp_model
from ib2c.codegen.writer import generate
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.resolve import build
from tests.network_generator import write_network

ROOT = Path(__file__).resolve().parent.parent

CXXFLAGS = ("-std=c++17", "-O2", "-ffp-contract=off")
ROWS = 1000  # input rows, cycled through by every contender

_BENCH_MAIN = """
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>
#include "NETWORK.hpp"
// Reads input rows (whitespace-separated numbers) on stdin, cycles through them for
// argv[1] cycles, seven times; prints the best nanoseconds per cycle.
int main(int argc, char** argv) {
  using C = NS::Controller<double>;
  static C controller;
  NS::Inputs<double> in{};
  double* fields = reinterpret_cast<double*>(&in);
  const std::size_t n = sizeof(in) / sizeof(double);
  std::vector<double> rows;
  for (double v; std::scanf("%lf", &v) == 1;) rows.push_back(v);
  const std::size_t count = n ? rows.size() / n : 1;
  const long cycles = argc > 1 ? std::atol(argv[1]) : 100000;
  double sink = 0;
  double best = 1e300;
  for (int pass = 0; pass < 7; ++pass) {
    const auto start = std::chrono::steady_clock::now();
    std::size_t r = 0;
    for (long k = 0; k < cycles; ++k) {
      for (std::size_t j = 0; j < n; ++j) fields[j] = rows[r * n + j];
      r = r + 1 == count ? 0 : r + 1;
      sink += controller.step(in).OUTPUT;
    }
    const auto stop = std::chrono::steady_clock::now();
    const double ns = std::chrono::duration<double, std::nano>(stop - start).count();
    if (ns / double(cycles) < best) best = ns / double(cycles);
  }
  std::printf("%.3f %.17g\\n", best, sink);
}
"""


def _random_inputs(ir, count: int, seed: int) -> list[list[float]]:
    """Independent uniform values in each input's declared range, a new draw every cycle."""
    rng = random.Random(seed)
    bounds = [i.bounds or (0.0, 1.0) for i in ir.inputs]
    return [[rng.uniform(lo, hi) for lo, hi in bounds] for _ in range(count)]


def _smooth_inputs(ir, count: int, seed: int) -> list[list[float]]:
    """A bounded random walk per input, as sensor values sampled at 50 Hz move.

    Each cycle an input moves by a normal step of 2 % of its range (reflected at the
    bounds), so it crosses its whole range in a few seconds. The walk runs forward for half
    the rows and back the same way for the other half, so cycling through the rows never
    jumps.
    """
    rng = random.Random(seed)
    bounds = [i.bounds or (0.0, 1.0) for i in ir.inputs]
    row = [rng.uniform(lo, hi) for lo, hi in bounds]
    rows = []
    for _ in range((count + 1) // 2):
        for j, (lo, hi) in enumerate(bounds):
            x = row[j] + rng.gauss(0.0, 0.02 * (hi - lo))
            x = lo + (lo - x) if x < lo else hi - (x - hi) if x > hi else x
            row[j] = min(hi, max(lo, x))
        rows.append(list(row))
    return rows + rows[::-1]


INPUT_TRACES = {"smooth": _smooth_inputs, "random": _random_inputs}


VECTORISE_FROM = 200
"""Networks of at least this many behaviours also run generated with `vectorise`."""

PASSES = 11
"""Timed passes per contender; the contenders' passes alternate, the best counts."""


def _time_python(steps: dict[str, object], rows: list[list[float]], cycles: int
                 ) -> dict[str, float]:
    """Seconds per cycle of each step function, best of `PASSES` interleaved passes.

    On a shared machine the load comes and goes; alternating the contenders pass by pass
    exposes them to the same phases, and the best pass of each is its least disturbed one.
    Passes are timed in this process's CPU time, so that the slices the other jobs of a
    shared machine take are not counted (wall time moved by up to 2.5 times between runs
    under a load of 7 on 2 cores, CPU time by a few per cent). The garbage collector is off
    while timing, as `timeit` does.
    """
    best = {name: float("inf") for name in steps}
    schedule = [rows[k % len(rows)] for k in range(cycles)]
    enabled = gc.isenabled()
    gc.disable()
    try:
        for _ in range(PASSES):
            for name, step in steps.items():
                if step is None:
                    continue
                start = time.process_time()
                for row in schedule:
                    step(row)  # type: ignore[operator]
                best[name] = min(best[name], (time.process_time() - start) / cycles)
    finally:
        if enabled:
            gc.enable()
    return {name: value for name, value in best.items() if steps[name] is not None}


def _py_trees(nodes: int, rows: list[list[float]]):
    """A step function ticking a sequence of `nodes` blackboard conditions, inputs written first.

    Every node reads one input from the blackboard and compares it with its threshold (the
    smallest work a behaviour does), then succeeds so that every node is ticked each cycle.
    """
    try:
        import py_trees
        from py_trees.common import Access, Status
    except ImportError:
        return None

    class Condition(py_trees.behaviour.Behaviour):
        def __init__(self, name: str, key: str, threshold: float) -> None:
            super().__init__(name)
            self.key = key
            self.threshold = threshold
            self.satisfied = False
            self.blackboard = self.attach_blackboard_client(name=name)
            self.blackboard.register_key(key=key, access=Access.READ)

        def update(self) -> Status:
            self.satisfied = self.blackboard.get(self.key) > self.threshold
            return Status.SUCCESS

    py_trees.blackboard.Blackboard.clear()
    keys = [f"in{k}" for k in range(len(rows[0]))]
    writer = py_trees.blackboard.Client(name="inputs")
    for key in keys:
        writer.register_key(key=key, access=Access.WRITE)
        writer.set(key, 0.0)
    root = py_trees.composites.Sequence(name="root", memory=False)
    root.add_children([Condition(f"n{k}", keys[k % len(keys)], 0.1 * (k % 7))
                       for k in range(nodes - 1)])
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup()

    def tick(row: list[float]) -> None:
        for key, value in zip(keys, row, strict=True):
            writer.set(key, value)
        tree.tick()

    return tick


def _py_trees_leaf(nodes: int):
    """A step function ticking one bare py_trees leaf `nodes` times, or None without py_trees.

    The leaf's `update()` only returns SUCCESS: `tick_once` is then the least a py_trees node
    costs per tick (no blackboard, no composite, no tree), the cheapest peer per node. Ticking
    it once per behaviour of the network makes its cycle as long as the others' (the loop
    adds about 0.5 % to a tick).
    """
    try:
        import py_trees
        from py_trees.common import Status
    except ImportError:
        return None

    class Leaf(py_trees.behaviour.Behaviour):
        def update(self) -> Status:
            return Status.SUCCESS

    leaf = Leaf("leaf")
    leaf.setup()
    tick_once = leaf.tick_once
    ticks = range(nodes)

    def tick(row: list[float]) -> None:
        for _ in ticks:
            tick_once()

    return tick


def _seconds(command: list[str], **options) -> float:
    return _timed(command, **options)[0]


def _timed(command: list[str], **options) -> tuple[float, float]:
    """Wall-clock seconds of `command` and the CPU seconds it and its children used.

    On a shared machine the wall-clock time of a parallel build depends on what else runs;
    the CPU time says how much work the build is.
    """
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True, **options)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _cpp(ir, folder: Path, rows: list[list[float]], cycles: int, cmake: bool,
         compile_again: bool = True) -> dict:
    """Per-cycle seconds of the generated and the hand-written -O2 builds, compile seconds.

    The two programs run alternately, twice each, so that both meet the same load phases of
    the machine; the best run of each counts. With `cmake`, also the time of `cmake --build
    -j2` of the generated folder.
    """
    compiler = shutil.which("g++")
    if compiler is None:
        return {}
    exe, hand = folder / "bench", folder / "hand_written"
    result = {}
    if compile_again or not exe.exists():
        start = time.perf_counter()
        generate(ir, "cpp", folder)
        result["generate_cpp"] = time.perf_counter() - start
        model = cpp_model(ir, ())
        main = (_BENCH_MAIN.replace("NETWORK", ir.name).replace("NS", model.namespace)
                .replace("OUTPUT", model.outputs[0].ident))
        (folder / "bench_main.cpp").write_text(main)
        sources = [str(folder / name) for name in model.sources]
        result["compile"] = _seconds([compiler, *CXXFLAGS, f"-I{folder}",
                                      f"-I{folder / 'include'}", *sources,
                                      str(folder / "bench_main.cpp"), "-o", str(exe)])
        program, _ = hand_written_program(ir)
        (folder / "hand_written.cpp").write_text(program)
        result["hand_compile"] = _seconds([compiler, *CXXFLAGS, f"-I{folder / 'include'}",
                                           str(folder / "hand_written.cpp"), "-o", str(hand)])
    text = "\n".join(" ".join(repr(v) for v in row) for row in rows) + "\n"
    result["cpp"] = result["hand"] = float("inf")
    for _ in range(2):
        for key, program in (("cpp", exe), ("hand", hand)):
            output = subprocess.run([str(program), str(cycles)], input=text,
                                    capture_output=True, text=True, check=True)
            nanoseconds, total = output.stdout.split()
            result[key] = min(result[key], float(nanoseconds) * 1e-9)
            result[f"{key}_sum"] = float(total)  # the first output summed over all cycles
    if cmake:
        result |= _cmake_build(folder)
    return result


def _cmake_build(folder: Path) -> dict:
    """Wall and CPU seconds of `cmake --build -j2` of the generated folder (none without cmake)."""
    if not shutil.which("cmake"):
        return {}
    build_dir = folder / "build"
    subprocess.run(["cmake", "-S", str(folder), "-B", str(build_dir),
                    "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG"],
                   check=True, capture_output=True)
    wall, cpu = _timed(["cmake", "--build", str(build_dir), "-j2"])
    return {"cmake": wall, "cmake_cpu": cpu}


def _floor_program(folder: Path) -> Path | None:
    """`bench/floor_behaviour.cpp` compiled with the controllers' flags, or None."""
    compiler = shutil.which("g++")
    if compiler is None:
        return None
    exe = folder / "floor"
    subprocess.run([compiler, *CXXFLAGS, str(ROOT / "bench" / "floor_behaviour.cpp"), "-o",
                    str(exe)], check=True, capture_output=True)
    return exe


def _floor(exe: Path | None) -> float | None:
    """Nanoseconds per behaviour of the floor program: the least a behaviour costs here."""
    if exe is None:
        return None
    output = subprocess.run([str(exe)], capture_output=True, text=True, check=True)
    return float(output.stdout.split()[0]) * 1e-9


def _load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run(sizes: list[int], cycles: int, profiles: list[str], traces: list[str],
        cpp_only: bool = False, cmake_sizes: tuple[int, ...] | None = None,
        compile_only: bool = False) -> list[dict]:
    """Measure every contender for every profile, size and input trace.

    `cpp_only` leaves out the Python contenders and py_trees; `compile_only` only builds the
    generated C++ with `cmake --build -j2` (no contender runs); `cmake_sizes` are the sizes
    whose generated folder is also built with `cmake --build -j2` (default: 1000 and up).
    """
    results = []
    with tempfile.TemporaryDirectory() as scratch:
        floor = _floor_program(Path(scratch))
        for profile in profiles:
            for size in sizes:
                folder = Path(scratch) / f"{profile}{size}"
                ir = build(write_network(folder, size, seed=1, profile=profile)).ir
                assert ir is not None
                nodes = len(ir.behaviours)
                if compile_only:  # the compile target alone: generated, built with cmake
                    start = time.perf_counter()
                    generate(ir, "cpp", folder / "cpp")
                    results.append({"profile": profile, "size": size, "nodes": nodes,
                                    "inputs": "-", "py_trees": None, "leaf": None,
                                    "vectorised": None, "floor": None,
                                    "generate_cpp": time.perf_counter() - start}
                                   | _cmake_build(folder / "cpp"))
                    continue
                python_cycles = max(30, cycles // max(1, size // 10))
                start = time.perf_counter()
                written = None if cpp_only else generate(ir, "python", folder / "python")[0]
                generated_python = time.perf_counter() - start
                module = None if written is None else _load(written)
                vectorised = (_load(generate(ir, "python", folder / "vectorised",
                                             vectorise=True)[0])
                              if size >= VECTORISE_FROM and not cpp_only else None)
                cmake = size >= 1000 if cmake_sizes is None else size in cmake_sizes
                for k, trace in enumerate(traces):
                    rows = INPUT_TRACES[trace](ir, ROWS, seed=size)
                    result = {"profile": profile, "size": size, "nodes": nodes,
                              "inputs": trace, "py_trees": None, "leaf": None,
                              "vectorised": None}
                    if k == 0 and module is not None:
                        result["generate_python"] = generated_python
                    if module is not None:
                        result |= _time_python({"interpreter": Interpreter(ir).step_values,
                                                "python": module.Controller().step_values,
                                                "py_trees": _py_trees(nodes, rows),
                                                "leaf": _py_trees_leaf(nodes),
                                                "vectorised": vectorised
                                                and vectorised.Controller().step_values},
                                               rows, python_cycles)
                    result |= _cpp(ir, folder / "cpp", rows,
                                   max(4000, cycles * 400 // max(1, size // 10)),
                                   cmake and k == 0, compile_again=k == 0)
                    result["floor"] = _floor(floor)  # in the same load phase as the C++ run
                    results.append(result)
    return results


def _ratio(a: float | None, b: float | None, digits: int) -> str:
    return "n/a" if not a or not b else f"{a / b:.{digits}f}"


def _difference(result: dict) -> str:
    """How far the hand-written cycle's sum of the first output is from the generated one's."""
    cpp, hand = result.get("cpp_sum"), result.get("hand_sum")
    if cpp is None or hand is None:
        return "n/a"
    return "0" if cpp == hand else f"{abs(cpp - hand) / max(abs(cpp), abs(hand)):.0e}"


def _per_node(seconds: float | None, nodes: int) -> str:
    return "n/a" if seconds is None else format(seconds / nodes * 1e9, ".2f")


def report(results: list[dict]) -> str:
    """The table: µs per cycle, ns per node, ratios per node, compile seconds."""
    lines = [f"{'profile':>7} {'size':>5} {'inputs':>6} | {'interpreter':>11} "
             f"{'gen. Py':>9} {'gen. C++':>9} {'py_trees':>9} {'leaf':>7} | {'C++':>7} "
             f"{'hand':>7} {'floor':>6} {'C++:':>5} {'C++:':>6} {'Py:':>5} {'Py:':>5} {'Py:':>6} | "
             f"{'g++ -O2':>8} {'cmake':>6} {'cmake':>6} | {'vect. Py':>9} {'Py:':>5} | "
             f"{'sum':>7}",
             f"{'':>7} {'':>5} {'':>6} | {'us/cycle':>11} {'us/cycle':>9} {'us/cycle':>9} "
             f"{'us/cycle':>9} {'us/cycle':>7} | {'ns/node':>7} {'ns/node':>7} {'ns':>6} "
             f"{'hand':>5} {'pytree':>6} {'pytr':>5} {'leaf':>5} {'interp':>6} | {'1 proc.':>8} "
             f"{'-j2':>6} {'CPU':>6} | {'us/cycle':>9} {'vect':>5} | {'C++:hand':>7}"]
    for r in results:
        nodes = r["nodes"]
        cpp = r.get("cpp")
        us = {k: "n/a" if r.get(k) is None else f"{r[k] * 1e6:.3f}"
              for k in ("interpreter", "python", "cpp", "py_trees", "leaf", "vectorised")}
        compile_text = f"{r['compile']:.2f}s" if "compile" in r else "-"
        cmake_text = f"{r['cmake']:.2f}s" if "cmake" in r else "-"
        cmake_cpu = f"{r['cmake_cpu']:.2f}s" if "cmake_cpu" in r else "-"
        lines.append(
            f"{r['profile']:>7} {r['size']:>5} {r['inputs']:>6} | {us['interpreter']:>11} "
            f"{us['python']:>9} {us['cpp']:>9} {us['py_trees']:>9} {us['leaf']:>7} | "
            f"{_per_node(cpp, nodes):>7} {_per_node(r.get('hand'), nodes):>7} "
            f"{'n/a' if r.get('floor') is None else format(r['floor'] * 1e9, '.2f'):>6} "
            f"{_ratio(cpp, r.get('hand'), 2):>5} "
            f"{_ratio(r['py_trees'], cpp, 0):>6} {_ratio(r['py_trees'], r.get('python'), 1):>5} "
            f"{_ratio(r.get('leaf'), r.get('python'), 1):>5} "
            f"{_ratio(r.get('interpreter'), r.get('python'), 1):>6} | {compile_text:>8} "
            f"{cmake_text:>6} {cmake_cpu:>6} | {us['vectorised']:>9} "
            f"{_ratio(r.get('vectorised'), r.get('python'), 2):>5} | {_difference(r):>7}")
    lines.append("targets (typical profile): generated C++ <= 1.25x the hand-written cycle "
                 "(smooth and random inputs) and >= 500x py_trees; generated Python >= 20x "
                 "py_trees, >= 40x a bare py_trees leaf (tick_once, once per behaviour) and "
                 "faster than the interpreter; C++ compile of 2000 behaviours <= 10 s with "
                 "cmake -j2")
    lines.append(f"vect. Py: generated with vectorise (numpy per schedule level), from "
                 f"{VECTORISE_FROM} behaviours; Py:vect above 1 means the scalar code is faster")
    lines.append("hand: bench/hand_written.py, the same network as one straight C++ function of "
                 "plain doubles (no NaN guards), same flags, run alternately with the generated "
                 "C++; floor: bench/floor_behaviour.cpp, the least a behaviour does in a tight "
                 "loop; sum C++:hand: relative difference of the first output summed over every "
                 "cycle (not 0 where wrap_angle's floor formula of the hand-written cycle rounds "
                 "otherwise than fmod)")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000])
    parser.add_argument("--profiles", nargs="+", default=["typical", "heavy"],
                        choices=["typical", "heavy"])
    parser.add_argument("--cycles", type=int, default=1000,
                        help="Python cycles of the 10-behaviour network (fewer for larger)")
    parser.add_argument("--inputs", nargs="+", default=["smooth", "random"],
                        choices=sorted(INPUT_TRACES),
                        help="input traces: a bounded random walk (smooth, the targets are "
                             "judged on it) and independent uniform draws (random)")
    parser.add_argument("--cpp-only", action="store_true",
                        help="time only the generated and the hand-written C++")
    parser.add_argument("--compile-only", action="store_true",
                        help="only build the generated C++ with cmake --build -j2 and time it")
    parser.add_argument("--cmake-sizes", type=int, nargs="*", default=None,
                        help="sizes also built with cmake --build -j2 (default: 1000 and up), "
                             "e.g. --sizes 500 1000 2000 --cmake-sizes 500 1000 2000")
    args = parser.parse_args(argv)
    results = run(args.sizes, args.cycles, args.profiles, args.inputs, args.cpp_only,
                  None if args.cmake_sizes is None else tuple(args.cmake_sizes),
                  args.compile_only)
    print(report(results))
    print("\n" + generation(results))
    print("\n" + table(targets(results)))
    return 0


def generation(results: list[dict]) -> str:
    """A table of `ib2c generate`'s wall seconds per network, and per 1000 behaviours."""
    lines = ["| profile | behaviours | generate C++ s | per 1000 | generate Python s | per 1000 |",
             "|---|---:|---:|---:|---:|---:|"]
    for r in results:
        if "generate_cpp" not in r:
            continue
        thousands = r["nodes"] / 1000
        cells = [f"{r[key]:.3f} | {r[key] / thousands:.3f}" if key in r else "n/a | n/a"
                 for key in ("generate_cpp", "generate_python")]
        lines.append(f"| {r['profile']} | {r['nodes']} | {cells[0]} | {cells[1]} |")
    return "\n".join(lines)


HAND_WRITTEN_TARGET = 1.25
"""The most times the hand-written cycle's time the generated C++ may take (100 and 1000
behaviours, every profile and input trace)."""
LEAF_TARGET = 40.0
"""The least times faster than a bare py_trees leaf per node the generated Python must be."""
COMPILE_TARGET = 10.0
"""The most seconds `cmake --build -j2` of 2000 behaviours may take."""


def targets(results: list[dict]) -> list[Target]:
    """The targets the rows of `results` measure, in the order of the rows."""
    found = []
    for r in results:
        where = f"{r['profile']} {r['size']}, {r['inputs']}"
        if r["size"] in (100, 1000) and r.get("cpp") and r.get("hand"):
            found.append(Target(f"generated C++ : hand-written cycle, {where}",
                                r["cpp"] / r["hand"], HAND_WRITTEN_TARGET, "×"))
        if r["size"] == 2000 and "cmake" in r:
            found.append(Target(f"`cmake --build -j2`, {r['profile']} 2000 (wall)",
                                r["cmake"], COMPILE_TARGET, "s"))
        if r["inputs"] != "smooth":
            continue
        if r.get("leaf") and r.get("python"):
            found.append(Target(f"generated Python : bare py_trees leaf per node, {where}",
                                r["leaf"] / r["python"], LEAF_TARGET, "× faster",
                                at_least=True))
        if r.get("vectorised") and r.get("python"):
            found.append(Target(f"vectorise : scalar generated Python, {where}",
                                r["vectorised"] / r["python"], 1.0, "×"))
    return found


if __name__ == "__main__":
    sys.exit(main())
