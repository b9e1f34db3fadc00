"""Time point-to-point ICP: the library in Python, a plain numpy reference, and the C++ header.

`python -m bench.bench_icp` (from the project root, so `tests` imports) builds, for each
size (1000 and 2000 points), a room-like point set (`tests.slam_scenes.room_cloud`: walls of
an L-shaped room with a pillar, seed 1), moves it by a seeded random rigid motion
(|θ| ≤ 0.1 rad, |T| ≤ 0.2 m) and adds 5 mm noise, and registers the moved set on the original
with three implementations that make the same number of alignments (`--iterations`, default
30; the MSE threshold is 0 so it is never reached first):

- **ours (Python)**: `ib2c.library.slam.icp.icp` (cKDTree pairs, SVD alignment with the
  reflection guard);
- **reference**: the loop written plainly below with numpy and `scipy.spatial.cKDTree`;
- **ours (C++)**: `slam::PointIcp` of `ib2c/skills/scan_matching.hpp` (own k-d tree, warm
  started at the last neighbour, the 2-D closed form), in a small driver compiled with
  `g++ -O2 -ffp-contract=off`, timed inside C++.

Each is run `--repeats` times (default 7) and the best time is kept. The table gives the
times, the ratios to the reference and the pose errors against the true motion. Targets:
ours in Python at most 1.5× the reference, C++ at least 5× faster than the reference.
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
from scipy.spatial import cKDTree

from ib2c.library.slam.icp import icp, rotation_angle
from tests.slam_scenes import room_cloud

ROOT = Path(__file__).resolve().parent.parent
INCLUDE = ROOT / "library" / "cpp" / "include"
CAPACITY = 4096
DRIVER = r"""
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include "ib2c/skills/scan_matching.hpp"

using Icp = ib2c::skills::slam::PointIcp<double, CAPACITY>;
static Icp icp;
static std::array<double, CAPACITY> data_x, data_y;

int main(int argc, char** argv) {
  const std::size_t iterations = std::strtoul(argv[1], nullptr, 10);
  const int repeats = std::atoi(argv[2]);
  std::size_t count = 0;
  if (std::scanf("%zu", &count) != 1 || count > CAPACITY) return 1;
  for (std::size_t i = 0; i < count; ++i)
    if (std::scanf("%lf %lf", &icp.model_x[i], &icp.model_y[i]) != 2) return 1;
  for (std::size_t i = 0; i < count; ++i)
    if (std::scanf("%lf %lf", &data_x[i], &data_y[i]) != 2) return 1;
  icp.model_count = count;
  double best = 1e300;
  ib2c::skills::slam::Motion<double> motion{};
  std::size_t pairs = 0, done = 0;
  double mse = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    icp.build();
    motion = icp.align(data_x, data_y, count, iterations, 0.0,
                       std::numeric_limits<double>::infinity(), pairs, mse, done);
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    if (took.count() < best) best = took.count();
  }
  std::printf("%.9g %.17g %.17g %.17g %zu\n", best, motion.theta, motion.x, motion.y, done);
  return 0;
}
"""


def scene(count: int, seed: int) -> tuple[np.ndarray, np.ndarray, tuple[float, float, float]]:
    """(model, data, true motion (θ, Tx, Ty) with model ≈ R data + T)."""
    rng = np.random.default_rng(seed + 100)
    model = room_cloud(count, seed)
    theta = rng.uniform(-0.1, 0.1)
    shift = rng.uniform(-0.2, 0.2, 2)
    c, s = math.cos(theta), math.sin(theta)
    rotation = np.array([[c, -s], [s, c]])
    data = (model - shift) @ rotation + rng.normal(0.0, 0.005, model.shape)  # Rᵀ(m − T)
    return model, data, (theta, float(shift[0]), float(shift[1]))


def reference_icp(model: np.ndarray, data: np.ndarray, iterations: int
                  ) -> tuple[float, float, float]:
    """Plain point-to-point ICP: cKDTree pairs, SVD of the cross-covariance, fixed iterations."""
    tree = cKDTree(model)
    rotation, translation = np.eye(2), np.zeros(2)
    for _ in range(iterations):
        _, index = tree.query(data @ rotation.T + translation)
        paired = model[index]
        mc, dc = paired.mean(axis=0), data.mean(axis=0)
        u, _, vt = np.linalg.svd((data - dc).T @ (paired - mc))
        rotation = vt.T @ u.T
        if np.linalg.det(rotation) < 0:
            vt[-1] = -vt[-1]
            rotation = vt.T @ u.T
        translation = mc - rotation @ dc
    return math.atan2(rotation[1, 0], rotation[0, 0]), float(translation[0]), float(translation[1])


def best_time(run, repeats: int) -> tuple[float, tuple[float, float, float]]:
    best, result = math.inf, (math.nan, math.nan, math.nan)
    for _ in range(repeats):
        start = time.perf_counter()
        result = run()
        best = min(best, time.perf_counter() - start)
    return best, result


def ours_python(model: np.ndarray, data: np.ndarray, iterations: int
                ) -> tuple[float, float, float]:
    result = icp(model, data, mse_threshold=0.0, max_iterations=iterations)
    return (rotation_angle(result.rotation), float(result.translation[0]),
            float(result.translation[1]))


def build_driver(folder: Path) -> Path | None:
    """The C++ driver compiled with g++ -O2, or None without a compiler."""
    compiler = shutil.which("g++")
    if compiler is None:
        return None
    source = folder / "bench_icp.cpp"
    source.write_text(DRIVER.replace("CAPACITY", str(CAPACITY)), encoding="utf-8")
    exe = folder / "bench_icp"
    subprocess.run([compiler, "-std=c++17", "-O2", "-ffp-contract=off", f"-I{INCLUDE}",
                    str(source), "-o", str(exe)], check=True)
    return exe


def ours_cpp(exe: Path, model: np.ndarray, data: np.ndarray, iterations: int, repeats: int
             ) -> tuple[float, tuple[float, float, float], int]:
    lines = [str(len(model))] + [f"{x:.17g} {y:.17g}" for x, y in np.r_[model, data]]
    result = subprocess.run([str(exe), str(iterations), str(repeats)], input="\n".join(lines),
                            capture_output=True, text=True, check=True)
    seconds, theta, x, y, done = result.stdout.split()
    return float(seconds), (float(theta), float(x), float(y)), int(done)


def pose_error(found: tuple[float, float, float], truth: tuple[float, float, float]
               ) -> tuple[float, float]:
    """(|Δθ| [rad], |ΔT| [m])."""
    return abs(found[0] - truth[0]), math.hypot(found[1] - truth[1], found[2] - truth[2])


def measure(sizes: list[int], iterations: int, repeats: int, seed: int) -> list[dict]:
    """One row per size: seconds, ratios and pose errors of every contender."""
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        exe = build_driver(Path(folder))
        for size in sizes:
            model, data, truth = scene(size, seed)
            row: dict = {"size": size}
            row["python"], found = best_time(lambda m=model, d=data: ours_python(m, d, iterations),
                                             repeats)
            row["python_error"] = pose_error(found, truth)
            row["reference"], found = best_time(
                lambda m=model, d=data: reference_icp(m, d, iterations), repeats)
            row["reference_error"] = pose_error(found, truth)
            if exe is not None:
                row["cpp"], found, done = ours_cpp(exe, model, data, iterations, repeats)
                row["cpp_error"] = pose_error(found, truth)
                if done != iterations:
                    raise SystemExit(f"C++ made {done} alignments, not {iterations}")
            rows.append(row)
    return rows


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print the table."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 2000])
    parser.add_argument("--iterations", type=int, default=30)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    rows = measure(args.sizes, args.iterations, args.repeats, args.seed)
    print(f"ICP, {args.iterations} alignments, best of {args.repeats}; errors |Δθ| [rad] "
          "and |ΔT| [m] against the true motion")
    print(f"{'points':>6} | {'ours Py':>9} {'ref':>9} {'ours C++':>9} | {'Py/ref':>6} "
          f"{'ref/C++':>7} | {'err Py':>17} {'err ref':>17} {'err C++':>17}")
    for row in rows:
        cpp = row.get("cpp", math.nan)
        errors = [row.get(f"{k}_error", (math.nan, math.nan))
                  for k in ("python", "reference", "cpp")]
        print(f"{row['size']:>6} | {row['python'] * 1e3:7.2f}ms {row['reference'] * 1e3:7.2f}ms "
              f"{cpp * 1e3:7.2f}ms | {row['python'] / row['reference']:6.2f} "
              f"{row['reference'] / cpp:7.1f} | "
              + " ".join(f"{e[0]:8.1e} {e[1]:8.1e}" for e in errors))
    return 0


if __name__ == "__main__":
    sys.exit(main())
