"""Time one occupancy-grid update per scan: the library in Python, a plain numpy reference, C++.

`python -m bench.bench_occupancy` (from the project root) builds a seeded random room (outer
walls and boxes) in a 400×400 grid of 0.05 m cells (20 m × 20 m), places the robot in it and
ray-casts a scan of 360 beams, 1° apart, max range 10 m. Then, best of `--repeats` runs each:

- **library** — `OccupancyGrid.update` (`ib2c.library.mapping.occupancy`): exact traversal of
  every beam's cells (`grid.trace_rays`), hits and misses counted with `numpy.bincount`;
- **numpy ref** — a straightforward boolean-mask update: points sampled every half cell
  along every beam up to its range, the cells of those points marked in a free mask, the end
  cells of beams with an echo in a hit mask, the log-odds changed by l_free and l_occ through
  the masks and clamped;
- **skill step** — for information, a step of the Python skill `mapping.occupancy_grid`: the
  update, P = 1 − 1/(1 + eᴸ) of every cell and its copy into the output vector;
- **C++** — `ib2c::skills::OccupancyGridModule` (`mapping_modules.hpp`) stepped by a small
  driver compiled with `g++ -O2 -ffp-contract=off`, timed inside C++ (its step also copies the
  whole probability grid out, as a network module does).

Agreement: the share of cells whose state (unknown, free: L < 0, occupied: L > 0) differs
between the library and the reference (they differ by design: sampling skips cells a beam only
clips, and a cell crossed by several beams counts each), and between the Python skill
`mapping.occupancy_grid` and the C++ module, which trace the same cells with the same
floating-point operations and must agree on every cell's log-odds exactly.
Options: `--columns`, `--rows`, `--beams`, `--repeats`, `--seed`.
"""

from __future__ import annotations

import argparse
import math
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ib2c.library.mapping.grid import GridGeometry
from ib2c.library.mapping.occupancy import OccupancyGrid
from ib2c.library.mapping.skills_occupancy import OccupancyGridSkill

ROOT = Path(__file__).resolve().parent.parent
CXXFLAGS = ("-std=c++17", "-O2", "-ffp-contract=off")
RESOLUTION = 0.05
MAX_RANGE = 10.0
HIT, MISS, CLAMP = 0.85, -0.4, (-4.0, 4.0)

_DRIVER = """
#include <chrono>
#include <cstdio>
#include "ib2c/skills/mapping_modules.hpp"
using Module = ib2c::skills::OccupancyGridModule<double, BEAMS, COLUMNS, ROWS, COLUMNS * ROWS>;
static Module module;  // fixed storage, far too large for the stack
static Module::Inputs in;
static Module::Outputs out;
int main(int argc, char** argv) {
  const int repeats = std::atoi(argv[1]);
  for (std::size_t k = 0; k < Module::kInputs; ++k) {
    if (std::scanf("%lf", &in[k]) != 1) return 1;
  }
  module.params.first_angle = FIRST;
  module.params.angle_increment = INCREMENT;
  module.params.resolution = RESOLUTION;
  module.params.max_range = MAX_RANGE;
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    module.reset();
    const auto start = std::chrono::steady_clock::now();
    module.step(in, 0.1, out);
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    if (took.count() < best) best = took.count();
  }
  std::printf("%.9g\\n", best);
  for (std::size_t k = 0; k < ROWS; ++k)
    for (std::size_t i = 0; i < COLUMNS; ++i) std::printf("%.17g\\n", module.log_odds(k, i));
  return 0;
}
"""


def room(rng: np.random.Generator, width: float, height: float
         ) -> tuple[np.ndarray, tuple[float, float, float]]:
    """Wall segments (n, 4: x₀, y₀, x₁, y₁) of a random room with boxes, and a free pose."""
    x0, y0 = rng.uniform(0.05, 0.15) * width, rng.uniform(0.05, 0.15) * height
    x1, y1 = rng.uniform(0.85, 0.95) * width, rng.uniform(0.85, 0.95) * height
    boxes = [(x0, y0, x1, y1)]
    side = 0.075 * min(width, height)  # 1.5 m in the 20 m room
    for _ in range(8):
        bx, by = rng.uniform(x0, x1 - side), rng.uniform(y0, y1 - side)
        boxes.append((bx, by, bx + rng.uniform(0.1, 1.0) * side,
                      by + rng.uniform(0.1, 1.0) * side))
    walls = []
    for a, b, c, d in boxes:
        walls += [(a, b, c, b), (c, b, c, d), (c, d, a, d), (a, d, a, b)]
    for _ in range(10000):
        x, y = rng.uniform(x0 + 0.5 * side, x1 - 0.5 * side), rng.uniform(y0 + 0.5 * side,
                                                                            y1 - 0.5 * side)
        if not any(a - 0.2 * side < x < c + 0.2 * side and b - 0.2 * side < y < d + 0.2 * side
                   for a, b, c, d in boxes[1:]):
            return np.array(walls), (x, y, rng.uniform(-math.pi, math.pi))
    raise ValueError("no free place for the robot in the room")


def cast(walls: np.ndarray, pose: tuple[float, float, float], angles: np.ndarray) -> np.ndarray:
    """Ranges from the pose along every beam to the nearest wall, +inf beyond MAX_RANGE [m]."""
    dx = np.cos(pose[2] + angles)[:, None]
    dy = np.sin(pose[2] + angles)[:, None]
    ex, ey = (walls[:, 2] - walls[:, 0])[None, :], (walls[:, 3] - walls[:, 1])[None, :]
    rx, ry = (walls[:, 0] - pose[0])[None, :], (walls[:, 1] - pose[1])[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        det = -dx * ey + dy * ex
        t = (-rx * ey + ry * ex) / det
        u = (dx * ry - dy * rx) / det
    t = np.where((t > 1e-9) & (u >= 0.0) & (u <= 1.0), t, np.inf).min(axis=1)
    return np.where(t < MAX_RANGE, t, np.inf)


def reference_update(log_odds: np.ndarray, pose: tuple[float, float, float],
                     angles: np.ndarray, ranges: np.ndarray) -> None:
    """The plain boolean-mask update of a (columns, rows) log-odds grid from origin (0, 0)."""
    columns, rows = log_odds.shape
    echo = np.isfinite(ranges) & (ranges < MAX_RANGE)
    reach = np.where(echo, ranges, MAX_RANGE)
    steps = np.arange(0.0, MAX_RANGE, 0.5 * RESOLUTION)
    directions = pose[2] + angles
    xs = pose[0] + steps[None, :] * np.cos(directions)[:, None]
    ys = pose[1] + steps[None, :] * np.sin(directions)[:, None]
    before = steps[None, :] < reach[:, None]
    i = np.floor(xs / RESOLUTION).astype(np.int64)
    k = np.floor(ys / RESOLUTION).astype(np.int64)
    inside = before & (i >= 0) & (i < columns) & (k >= 0) & (k < rows)
    free = np.zeros((columns, rows), dtype=bool)
    free[i[inside], k[inside]] = True
    end_i = np.floor((pose[0] + reach * np.cos(directions)) / RESOLUTION).astype(np.int64)
    end_k = np.floor((pose[1] + reach * np.sin(directions)) / RESOLUTION).astype(np.int64)
    ends = echo & (end_i >= 0) & (end_i < columns) & (end_k >= 0) & (end_k < rows)
    hit = np.zeros((columns, rows), dtype=bool)
    hit[end_i[ends], end_k[ends]] = True
    free &= ~hit
    log_odds[free] += MISS
    log_odds[hit] += HIT
    np.clip(log_odds, CLAMP[0], CLAMP[1], out=log_odds)


def best_of(repeats: int, run) -> float:
    """The shortest of `repeats` timed calls of `run()` [s]."""
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        best = min(best, time.perf_counter() - start)
    return best


def states(log_odds: np.ndarray) -> np.ndarray:
    """−1 free, 0 unknown, +1 occupied per cell."""
    return np.sign(log_odds).astype(np.int64)


def cpp_update(columns: int, rows: int, angles: np.ndarray, pose, ranges: np.ndarray,
               repeats: int, folder: Path) -> tuple[float, np.ndarray] | None:
    """Seconds per C++ update and its (rows, columns) log-odds; None without g++."""
    compiler = shutil.which("g++")
    if compiler is None:
        return None
    source = (_DRIVER.replace("BEAMS", str(len(angles))).replace("COLUMNS", str(columns))
              .replace("ROWS", str(rows)).replace("FIRST", repr(float(angles[0])))
              .replace("INCREMENT", repr(float(angles[1] - angles[0])))
              .replace("MAX_RANGE", repr(MAX_RANGE)).replace("RESOLUTION", repr(RESOLUTION)))
    (folder / "driver.cpp").write_text("#include <cstdlib>\n" + source)
    exe = folder / "driver"
    subprocess.run([compiler, *CXXFLAGS, f"-I{ROOT / 'library' / 'cpp' / 'include'}",
                    str(folder / "driver.cpp"), "-o", str(exe)], check=True,
                   capture_output=True)
    text = " ".join(repr(float(v)) for v in (*ranges, *pose)) + "\n"
    output = subprocess.run([str(exe), str(repeats)], input=text, capture_output=True,
                            text=True, check=True).stdout.split()
    return float(output[0]), np.array(output[1:], dtype=float).reshape(rows, columns)


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print times, ratios and agreement."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--columns", type=int, default=400)
    parser.add_argument("--rows", type=int, default=400)
    parser.add_argument("--beams", type=int, default=360)
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    width, height = args.columns * RESOLUTION, args.rows * RESOLUTION
    walls, pose = room(rng, width, height)
    angles = -math.pi + np.arange(args.beams) * (2.0 * math.pi / args.beams)
    ranges = cast(walls, pose, angles)
    geometry = GridGeometry((args.columns, args.rows), RESOLUTION)

    grid = OccupancyGrid(geometry, HIT, MISS, CLAMP)

    def library() -> None:
        grid.reset()
        grid.update(pose, angles, ranges, MAX_RANGE)

    reference = np.zeros((args.columns, args.rows))

    def plain() -> None:
        reference.fill(0.0)
        reference_update(reference, pose, angles, ranges)

    times = {"library": best_of(args.repeats, library), "numpy ref": best_of(args.repeats, plain)}
    skill = OccupancyGridSkill({"beams": args.beams, "columns": args.columns, "rows": args.rows,
                                "first_angle": float(angles[0]),
                                "angle_increment": float(angles[1] - angles[0]),
                                "resolution": RESOLUTION, "max_range": MAX_RANGE})
    outputs = [np.zeros(args.columns * args.rows), 0.0]

    def step() -> None:
        skill.reset()
        skill.step([ranges, *pose], 0.1, outputs)

    times["skill step"] = best_of(args.repeats, step)
    with tempfile.TemporaryDirectory() as folder:
        cpp = cpp_update(args.columns, args.rows, angles, pose, ranges, args.repeats,
                         Path(folder))
    cells = args.columns * args.rows
    echoes = int(np.isfinite(ranges).sum())
    print(f"grid {args.columns}×{args.rows} at {RESOLUTION} m, {args.beams} beams "
          f"({echoes} with an echo), seed {args.seed}, best of {args.repeats}")
    for name, seconds in times.items():
        print(f"  {name:<10} {seconds * 1e3:9.3f} ms")
    print("             (skill step: the library update, its probabilities of every cell "
          "and their copy to the output)")
    ratio = times["library"] / times["numpy ref"]
    print(f"  library : numpy ref  {ratio:6.2f}×   (target ≤ 1.5×: "
          f"{'met' if ratio <= 1.5 else 'MISSED'})")
    differing = np.count_nonzero(states(grid.log_odds) != states(reference))
    print(f"  library vs numpy ref: {100.0 * differing / cells:.3f} % of cells differ in state "
          f"({differing} of {cells}; observed: library {np.count_nonzero(grid.log_odds)}, "
          f"ref {np.count_nonzero(reference)})")
    if cpp is None:
        print("  C++: no g++")
        return 0
    seconds, cpp_log_odds = cpp
    speedup = times["numpy ref"] / seconds
    print(f"  {'C++':<10} {seconds * 1e3:9.3f} ms")
    print(f"  C++ faster than numpy ref {speedup:6.1f}×   (target ≥ 5×: "
          f"{'met' if speedup >= 5.0 else 'MISSED'})")
    exact = np.count_nonzero(cpp_log_odds != skill.log_odds())
    print(f"  skill in Python vs C++: {100.0 * exact / cells:.3f} % of cells differ in log-odds "
          f"({exact} of {cells})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
