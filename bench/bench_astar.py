"""Grid A*: our Python, a plain heapq Python A*, our C++ and pyastar2d, side by side.

Run `python -m bench.bench_astar [--sizes 100 300 1000] [--runs 3] [--seed 1]` from the project
root. Each size n gets an n × n grid with 20 % random obstacles (numpy seed) and a carved free
corridor from (0, 0) to (n − 1, n − 1) along the first row and the last column, so a path
exists; the straight diagonal is not carved, so the search has to work through the obstacle
field (a carved diagonal would let the octile heuristic walk straight to the goal). The contenders
plan the same query:

- **ours** — `ib2c.library.navigation.astar.grid_astar` (flat indices in a blocked frame, heap
  of (f, h, order, cell), closed set as a numpy boolean array);
- **plain** — the textbook form written below: (row, column) tuples as nodes, dicts for g and
  the parents, a set for the closed nodes, bounds tests per neighbour; same moves, corner rule
  and tie-breaking, so its cost must equal ours within 1e-9;
- **C++** — `ib2c/skills/astar.hpp`, `g++ -O2 -ffp-contract=off`, timed inside the driver
  `bench/astar_driver.cpp` around `plan()` (grid copy into the framed buffer included);
- **pyastar2d** — if importable: `astar_path(weights, start, goal, allow_diagonal=True)` with
  weight 1 for free and inf for blocked cells. It lets diagonal steps cut any corner and
  prices every step by the entered cell's weight, so its cost (the path's Euclidean length,
  printed) may be lower than ours; it is timed for speed only.

The contenders take turns: each pass runs every one of them once (the two compiled ones plan
three times per pass and keep their best, timed around the call, the C++ inside its driver),
so a load phase of the shared machine hits all of them; each contender's best pass of
`--runs` counts. Targets (bench/README.md): ours at most as slow
as plain, C++ at most 1.5 × pyastar2d. Exit status 1 if ours and plain disagree on the cost.
"""

from __future__ import annotations

import argparse
import heapq
import math
import shutil
import subprocess
import sys
import tempfile
import time
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from ib2c.library.navigation.astar import grid_astar

ROOT = Path(__file__).resolve().parent.parent
CXXFLAGS = ("-std=c++17", "-O2", "-ffp-contract=off")
SQRT2 = math.sqrt(2.0)
MOVES = ((0, 1, 1.0), (1, 0, 1.0), (0, -1, 1.0), (-1, 0, 1.0),
         (1, 1, SQRT2), (1, -1, SQRT2), (-1, -1, SQRT2), (-1, 1, SQRT2))


def make_grid(size: int, seed: int) -> np.ndarray:
    """20 % obstacles; the first row and the last column are carved free (start to goal)."""
    blocked = np.random.default_rng(seed).uniform(size=(size, size)) < 0.2
    blocked[0, :] = False
    blocked[:, -1] = False
    return blocked


def plain_astar(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int]):
    """Textbook heapq A* on (row, column) tuples; returns (cost, path) or None."""
    grid = blocked.tolist()
    rows, cols = len(grid), len(grid[0])

    def h(cell):
        dr, dc = abs(cell[0] - goal[0]), abs(cell[1] - goal[1])
        return dr + (SQRT2 - 1.0) * dc if dr > dc else dc + (SQRT2 - 1.0) * dr

    g = {start: 0.0}
    parent: dict[tuple[int, int], tuple[int, int] | None] = {start: None}
    closed = set()
    h0 = h(start)
    frontier = [(h0, h0, 0, start)]
    order = 1
    while frontier:
        _, _, _, cell = heapq.heappop(frontier)
        if cell in closed:
            continue
        closed.add(cell)
        if cell == goal:
            path: list[tuple[int, int]] = []
            step: tuple[int, int] | None = cell
            while step is not None:
                path.append(step)
                step = parent[step]
            return g[cell], path[::-1]
        r, c = cell
        for dr, dc, price in MOVES:
            nr, nc = r + dr, c + dc
            if not (0 <= nr < rows and 0 <= nc < cols) or grid[nr][nc]:
                continue
            if (nr, nc) in closed or (dr and dc and grid[r][nc] and grid[nr][c]):
                continue
            candidate = g[cell] + price
            if candidate < g.get((nr, nc), math.inf):
                g[(nr, nc)] = candidate
                parent[(nr, nc)] = cell
                hn = h((nr, nc))
                heapq.heappush(frontier, (candidate + hn, hn, order, (nr, nc)))
                order += 1
    return None


def timed(function):
    """Wall time of one call and its result."""
    begin = time.perf_counter()
    result = function()
    return time.perf_counter() - begin, result


def best_of(function, repeats: int):
    """Best wall time of `repeats` calls and the result."""
    return min((timed(function) for _ in range(repeats)), key=lambda pair: pair[0])


def cpp_driver(folder: Path) -> Path | None:
    compiler = shutil.which("g++")
    if compiler is None:
        return None
    exe = folder / "astar_driver"
    subprocess.run([compiler, *CXXFLAGS, f"-I{ROOT / 'library' / 'cpp' / 'include'}",
                    str(ROOT / "bench" / "astar_driver.cpp"), "-o", str(exe)], check=True)
    return exe


def cpp_plan(exe: Path, grid_file: Path, size: int, repeats: int):
    """Best in-driver time of `repeats` plans and the cost (None without a path)."""
    output = subprocess.run([str(exe), str(grid_file), str(size), str(size), "0", "0",
                             str(size - 1), str(size - 1), str(repeats)],
                            check=True, capture_output=True, text=True).stdout.split()
    return float(output[0]), (float(output[1]) if output[1] != "none" else None)


def pyastar2d_planner():
    """pyastar2d.astar_path, or None when the package is not installed."""
    try:
        import pyastar2d
    except ImportError:
        return None
    return pyastar2d.astar_path


def run(sizes: list[int], runs: int, seed: int) -> tuple[list[dict], bool]:
    """Every contender once per pass, passes alternating, best pass counted."""
    rows, agree = [], True
    peer = pyastar2d_planner()
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        exe = cpp_driver(folder)
        for size in sizes:
            blocked = make_grid(size, seed)
            goal = (size - 1, size - 1)
            grid_file = folder / f"grid_{size}.bin"
            grid_file.write_bytes(blocked.astype(np.uint8).tobytes())
            weights = np.where(blocked, np.inf, 1.0).astype(np.float32)
            # the compiled contenders are quick: a few repeats inside each pass steady them
            repeats = 3
            times: dict[str, float] = {}
            results: dict[str, Any] = {}
            for _ in range(runs):
                contenders = {"ours": partial(grid_astar, blocked, (0, 0), goal),
                              "plain": partial(plain_astar, blocked, (0, 0), goal)}
                if exe is not None:
                    contenders["cpp"] = partial(cpp_plan, exe, grid_file, size, repeats)
                if peer is not None:
                    contenders["pyastar2d"] = partial(
                        best_of, partial(peer, weights, (0, 0), goal, allow_diagonal=True),
                        repeats)
                for key, function in contenders.items():
                    seconds, result = timed(function)
                    if key in ("cpp", "pyastar2d"):
                        seconds, result = result  # their own best over the repeats
                    times[key] = min(times.get(key, math.inf), seconds)
                    results[key] = result
            ours, (plain_cost, _) = results["ours"], results["plain"]
            row = {"size": size, "ours": times["ours"], "plain": times["plain"],
                   "cost": ours.cost, "plain_cost": plain_cost, "expanded": ours.expanded}
            agree &= abs(ours.cost - plain_cost) <= 1e-9
            if "cpp" in results:
                row["cpp"], row["cpp_cost"] = times["cpp"], results["cpp"]
                agree &= row["cpp_cost"] == ours.cost
            if "pyastar2d" in results:
                path = results["pyastar2d"]
                row["pyastar2d"] = times["pyastar2d"]
                row["pyastar2d_length"] = (float(np.hypot(*np.diff(path, axis=0).T).sum())
                                           if path is not None else None)
            rows.append(row)
    return rows, agree


def _ms(value: float | None) -> str:
    return "-" if value is None else f"{value * 1e3:.2f}"


def report(rows: list[dict]) -> str:
    lines = [f"{'grid':>9} | {'expanded':>8} | {'ours ms':>9} {'plain ms':>9} {'C++ ms':>8} "
             f"{'pyastar2d ms':>12} | {'plain:ours':>10} {'C++:pyastar2d':>13} | "
             f"{'cost ours':>14} {'cost plain':>14} {'|Δ|':>8} {'pyastar2d len':>13}"]
    for r in rows:
        peer = r.get("pyastar2d")
        ratio = f"{r['cpp'] / peer:.2f}" if peer and "cpp" in r else "-"
        length = f"{r['pyastar2d_length']:.4f}" if r.get("pyastar2d_length") else "-"
        lines.append(
            f"{r['size']:>4}×{r['size']:<4} | {r['expanded']:>8} | {_ms(r['ours']):>9} "
            f"{_ms(r['plain']):>9} {_ms(r.get('cpp')):>8} {_ms(peer):>12} | "
            f"{r['plain'] / r['ours']:>10.2f} {ratio:>13} | {r['cost']:>14.6f} "
            f"{r['plain_cost']:>14.6f} {abs(r['cost'] - r['plain_cost']):>8.1e} {length:>13}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print the table."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", type=int, nargs="+", default=[100, 300, 1000])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    try:
        import pyastar2d  # noqa: F401
    except ImportError:
        print("pyastar2d not installed (pip install pyastar2d); its column stays empty")
    rows, agree = run(args.sizes, args.runs, args.seed)
    print(report(rows))
    print("targets: plain:ours ≥ 1, C++:pyastar2d ≤ 1.5; costs of ours, plain and C++ agree"
          f" — {'yes' if agree else 'NO'}")
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
