"""Wavefront flooding per plan: our Python, a plain Python breadth-first search and our C++.

Run `python -m bench.bench_wavefront [--grids 160x120 400x400] [--runs 5] [--seed 1]` from the
project root. Each grid (columns × rows) gets 20 % random obstacles (numpy seed) with the seed
cell (0, 0) free; every contender floods it from there with the 8-neighbourhood that
`navigation.grid_planner` plans with:

- **ours** — `ib2c.library.navigation.wavefront.flood` (one numpy step per wave);
- **plain** — the textbook form written below: a deque of (row, column) tuples, nested lists,
  bounds tests per neighbour, the same corner rule; its numbers must equal ours;
- **C++** — `GridWavefront::flood` of `ib2c/skills/wavefront.hpp` (`g++ -O2 -ffp-contract=off`),
  timed inside `bench/wavefront_driver.cpp` (the grid's copy into the framed buffer included),
  best of five per pass; its count of reached cells and the sum of their numbers must equal
  ours.

The contenders take turns in every pass, so a load phase of the shared machine hits all of
them; each keeps its best pass of `--runs`. Exit status 1 if the numbers disagree.
"""

from __future__ import annotations

import argparse
import math
import shutil
import subprocess
import sys
import tempfile
import time
from collections import deque
from pathlib import Path

import numpy as np

from ib2c.library.navigation.wavefront import flood

ROOT = Path(__file__).resolve().parent.parent
CXXFLAGS = ("-std=c++17", "-O2", "-ffp-contract=off")
STEPS = ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, -1), (-1, 1))


def make_grid(columns: int, rows: int, seed: int) -> np.ndarray:
    """(rows, columns) with 20 % obstacles; cell (0, 0), where the waves start, is free."""
    blocked = np.random.default_rng(seed).uniform(size=(rows, columns)) < 0.2
    blocked[0, 0] = False
    return blocked


def plain_flood(blocked: np.ndarray, seed: tuple[int, int]) -> list[list[int]]:
    """Breadth-first numbers on nested lists: −1 obstacle, 0 unreached, steps + 1."""
    rows, cols = blocked.shape
    wall = blocked.tolist()
    numbers = [[-1 if cell else 0 for cell in row] for row in wall]
    numbers[seed[0]][seed[1]] = 1
    queue = deque([seed])
    while queue:
        r, c = queue.popleft()
        following = numbers[r][c] + 1
        for dr, dc in STEPS:
            nr, nc = r + dr, c + dc
            if not (0 <= nr < rows and 0 <= nc < cols) or numbers[nr][nc] != 0:
                continue
            if dr and dc and wall[r][nc] and wall[nr][c]:
                continue
            numbers[nr][nc] = following
            queue.append((nr, nc))
    return numbers


def timed(function):
    """Wall time of one call and its result."""
    begin = time.perf_counter()
    result = function()
    return time.perf_counter() - begin, result


def cpp_driver(folder: Path) -> Path | None:
    compiler = shutil.which("g++")
    if compiler is None:
        return None
    exe = folder / "wavefront_driver"
    subprocess.run([compiler, *CXXFLAGS, f"-I{ROOT / 'library' / 'cpp' / 'include'}",
                    str(ROOT / "bench" / "wavefront_driver.cpp"), "-o", str(exe)], check=True)
    return exe


def cpp_flood(exe: Path, grid_file: Path, shape: tuple[int, int], repeats: int):
    """Best in-driver time of `repeats` floods, the cells reached and their numbers' sum."""
    output = subprocess.run([str(exe), str(grid_file), str(shape[0]), str(shape[1]), "0", "0",
                             "8", str(repeats)],
                            check=True, capture_output=True, text=True).stdout.split()
    return float(output[0]), (int(output[1]), int(output[2]))


def summary(numbers: np.ndarray) -> tuple[int, int]:
    """Cells reached and the sum of their numbers."""
    reached = numbers > 0
    return int(reached.sum()), int(numbers[reached].sum())


def run(grids: list[tuple[int, int]], runs: int, seed: int) -> tuple[list[dict], bool]:
    """Every contender once per pass, passes alternating, best pass counted."""
    rows, agree = [], True
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        exe = cpp_driver(folder)
        for columns, height in grids:
            blocked = make_grid(columns, height, seed)
            grid_file = folder / f"grid_{columns}x{height}.bin"
            grid_file.write_bytes(blocked.astype(np.uint8).tobytes())
            times: dict[str, float] = {}
            results: dict[str, object] = {}
            for _ in range(runs):
                contenders = {"ours": lambda b=blocked: flood(b, (0, 0), 8),
                              "plain": lambda b=blocked: plain_flood(b, (0, 0))}
                if exe is not None:
                    contenders["cpp"] = lambda f=grid_file, s=blocked.shape: cpp_flood(
                        exe, f, s, 5)
                for key, function in contenders.items():
                    seconds, result = timed(function)
                    if key == "cpp":
                        seconds, result = result  # its own best over the repeats
                    times[key] = min(times.get(key, math.inf), seconds)
                    results[key] = result
            ours = results["ours"]
            assert isinstance(ours, np.ndarray)
            same = bool(np.array_equal(ours, np.array(results["plain"])))
            row = {"grid": f"{columns}×{height}", "reached": summary(ours)[0],
                   "waves": int(ours.max()), "ours": times["ours"], "plain": times["plain"],
                   "agree": same}
            if "cpp" in results:
                row["cpp"] = times["cpp"]
                row["agree"] = same and results["cpp"] == summary(ours)
            agree &= row["agree"]
            rows.append(row)
    return rows, agree


def _ms(value: float | None) -> str:
    return "-" if value is None else f"{value * 1e3:.3f}"


def _ratio(slow: float, fast: float | None) -> str:
    return "-" if fast is None else f"{slow / fast:.1f}"


def report(rows: list[dict]) -> str:
    lines = [f"{'grid':>9} | {'reached':>7} {'waves':>5} | {'ours ms':>9} {'plain ms':>9} "
             f"{'C++ ms':>8} | {'plain:ours':>10} {'ours:C++':>9} {'plain:C++':>9} | agree"]
    for r in rows:
        cpp = r.get("cpp")
        lines.append(
            f"{r['grid']:>9} | {r['reached']:>7} {r['waves']:>5} | {_ms(r['ours']):>9} "
            f"{_ms(r['plain']):>9} {_ms(cpp):>8} | {r['plain'] / r['ours']:>10.2f} "
            f"{_ratio(r['ours'], cpp):>9} {_ratio(r['plain'], cpp):>9} | "
            f"{'yes' if r['agree'] else 'NO'}")
    return "\n".join(lines)


def _grid(text: str) -> tuple[int, int]:
    columns, rows = text.lower().split("x")
    return int(columns), int(rows)


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print the table."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--grids", type=_grid, nargs="+", default=[(160, 120), (400, 400)])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    rows, agree = run(args.grids, args.runs, args.seed)
    print(report(rows))
    print(f"numbers of ours, plain and C++ agree — {'yes' if agree else 'NO'}")
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
