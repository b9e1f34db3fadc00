"""Cycle time of random networks: interpreter, generated Python, generated C++ and py_trees.

Run `python bench/bench_cycle.py [--sizes 10 100 1000] [--cycles N]`. For each size a random
network (tests/network_generator.py) is built, interpreted, generated as Python and as C++
(compiled with -O2, compile time measured), and a py_trees tree of the same node count is
ticked as the peer. Prints one table with per-cycle and per-node times and the ratios the
targets in bench/README.md are stated in. Exit status 0 always (a report, not a test).
"""

from __future__ import annotations

import argparse
import importlib.util
import random
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # run as a script from anywhere: `tests` is a package there
    sys.path.insert(0, str(ROOT))

from ib2c.codegen.writer import generate  # noqa: E402
from ib2c.designer.resolve import build  # noqa: E402
from ib2c.runtime.interpreter import Interpreter  # noqa: E402
from tests.network_generator import write_network  # noqa: E402

_BENCH_MAIN = """
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include "NETWORK.hpp"
int main(int argc, char** argv) {
  using C = NS::Controller<double>;
  static C controller;
  NS::Inputs<double> in{};
  const long cycles = argc > 1 ? std::atol(argv[1]) : 100000;
  double sink = 0;
  double* fields = reinterpret_cast<double*>(&in);
  const std::size_t n = sizeof(in) / sizeof(double);
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < cycles; ++k) {
    for (std::size_t j = 0; j < n; ++j) fields[j] = 0.001 * double((k * 7 + j * 13) % 1000) - 0.3;
    sink += controller.step(in).OUTPUT;
  }
  const auto stop = std::chrono::steady_clock::now();
  const double ns = std::chrono::duration<double, std::nano>(stop - start).count() / double(cycles);
  std::printf("%.3f %g\\n", ns, sink);
}
"""


def _inputs(ir, cycles: int, seed: int) -> list[list[float]]:
    rng = random.Random(seed)
    bounds = [i.bounds or (-1.0, 1.0) for i in ir.inputs]
    return [[rng.uniform(lo, hi) for lo, hi in bounds] for _ in range(cycles)]


def _time_python(step, rows) -> float:
    """Seconds per cycle (best of three passes)."""
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        for row in rows:
            step(row)
        best = min(best, (time.perf_counter() - start) / len(rows))
    return best


def _py_trees(nodes: int, cycles: int) -> float | None:
    try:
        import py_trees
    except ImportError:
        return None
    root = py_trees.composites.Sequence(name="root", memory=False)
    root.add_children([py_trees.behaviours.Success(name=f"n{k}") for k in range(nodes - 1)])
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup()
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        for _ in range(cycles):
            tree.tick()
        best = min(best, (time.perf_counter() - start) / cycles)
    return best


def _cpp(ir, folder: Path, cycles: int) -> tuple[float, float] | None:
    """(seconds per cycle, compile seconds) of the -O2 build, or None without g++."""
    compiler = shutil.which("g++")
    if compiler is None:
        return None
    generate(ir, "cpp", folder)
    from ib2c.codegen.cpp_target import cpp_model

    model = cpp_model(ir, ())
    main = (_BENCH_MAIN.replace("NETWORK", ir.name).replace("NS", model.namespace)
            .replace("OUTPUT", model.outputs[0].ident))
    (folder / "bench_main.cpp").write_text(main)
    exe = folder / "bench"
    start = time.perf_counter()
    subprocess.run([compiler, "-std=c++17", "-O2", "-ffp-contract=off", f"-I{folder}",
                    f"-I{folder / 'include'}", str(folder / f"{ir.name}.cpp"),
                    str(folder / "bench_main.cpp"), "-o", str(exe)], check=True)
    compile_seconds = time.perf_counter() - start
    output = subprocess.run([str(exe), str(cycles)], capture_output=True, text=True, check=True)
    return float(output.stdout.split()[0]) * 1e-9, compile_seconds


def _load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run(sizes: list[int], cycles: int) -> list[dict]:
    results = []
    with tempfile.TemporaryDirectory() as scratch:
        for size in sizes:
            folder = Path(scratch) / f"n{size}"
            ir = build(write_network(folder, size, seed=1)).ir
            assert ir is not None
            nodes = len(ir.behaviours)
            python_cycles = max(20, cycles // max(1, size // 10))
            rows = _inputs(ir, python_cycles, seed=size)
            interpreter = Interpreter(ir)
            module = _load(generate(ir, "python", folder / "python")[0])
            controller = module.Controller()
            result = {"size": size, "nodes": nodes,
                      "interpreter": _time_python(interpreter.step_values, rows),
                      "python": _time_python(controller.step_values, rows),
                      "py_trees": _py_trees(nodes, python_cycles)}
            cpp = _cpp(ir, folder / "cpp", max(1000, cycles * 100 // max(1, size // 10)))
            result["cpp"], result["compile"] = cpp if cpp else (None, None)
            results.append(result)
    return results


def _fmt(seconds: float | None, scale: float, unit: str) -> str:
    return "n/a" if seconds is None else f"{seconds * scale:10.3f} {unit}"


def report(results: list[dict]) -> str:
    lines = [f"{'size':>5} {'nodes':>5} | {'interpreter':>14} {'gen. Python':>14} "
             f"{'gen. C++ -O2':>14} {'py_trees':>14} | {'C++ ns/node':>11} "
             f"{'C++:pytrees':>11} {'Py:pytrees':>10} {'Py:interp':>9} {'compile':>8}"]
    for r in results:
        nodes = r["nodes"]
        per_node = {k: (r[k] / nodes if r[k] is not None else None)
                    for k in ("interpreter", "python", "cpp", "py_trees")}
        peer = per_node["py_trees"]
        cpp_ratio = f"{peer / per_node['cpp']:11.0f}" if peer and per_node["cpp"] else "n/a"
        py_ratio = f"{peer / per_node['python']:10.1f}" if peer else "n/a"
        lines.append(
            f"{r['size']:>5} {nodes:>5} | {_fmt(r['interpreter'], 1e6, 'us')} "
            f"{_fmt(r['python'], 1e6, 'us')} {_fmt(r['cpp'], 1e6, 'us')} "
            f"{_fmt(r['py_trees'], 1e6, 'us')} | "
            f"{(per_node['cpp'] or 0) * 1e9:11.2f} {cpp_ratio:>11} {py_ratio:>10} "
            f"{r['interpreter'] / r['python']:9.1f} "
            f"{'n/a' if r['compile'] is None else format(r['compile'], '7.2f') + 's'}")
    lines.append("targets: C++ <= 5 ns/node and >= 500x py_trees per node; generated Python "
                 ">= 20x py_trees per node and faster than the interpreter; C++ compile of "
                 "1000 behaviours < 10 s")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000])
    parser.add_argument("--cycles", type=int, default=2000,
                        help="Python cycles of the 10-behaviour network (fewer for larger)")
    args = parser.parse_args(argv)
    print(report(run(args.sizes, args.cycles)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
