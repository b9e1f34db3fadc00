"""Lower bounds of pure-Python versions of the array skills, at the examples' sizes.

Run `python -m bench.bench_pure_bounds [--passes 5]` from the project root. No pure-Python
occupancy grid, ICP or FastSLAM exists; this times, in plain Python floats and lists, only the
innermost work each of them cannot avoid per call, so a full version could only be slower:

- **occupancy grid** (examples 06–08): walking the cells of 181 beams over a 180° scan
  through a grid of 5 cm cells (one addition per cell visited, Amanatides–Woo traversal),
  ranges uniform in 0.5–6 m (the laser's max range) — without the log-odds clamp, the
  probabilities or the copy of the 22100-cell output;
- **ICP** (example 07): one nearest-neighbour pass pairing 181 scan points with 181 keyframe
  points by brute force, of the skill's up to 20 iterations — without the fit or the
  transform;
- **FastSLAM** (example 09): for 100 particles, the closed-form 2 × 2 EKF update of each of 5
  observed landmarks (Jacobian, innovation covariance, its inverse, gain, covariance,
  weight) — without the motion sampling, the landmark creation or the resampling.

The best of `--passes` passes of 20 calls each counts (process CPU time, garbage collector
off). Compare with the numpy skill's mean per call inside the controller
(`bench.bench_skill_cycles`) and with the 20 ms cycle that runs it (bench/README.md,
"Pure-Python skills").
"""

from __future__ import annotations

import argparse
import gc
import math
import random
import sys
import time
from collections.abc import Callable


def traverse(grid: list[float], columns: int, rows: int, x: float, y: float, angle: float,
             reach: float, resolution: float) -> int:
    """Add 1 to every cell a ray crosses (Amanatides–Woo); the number of cells visited."""
    dx, dy = math.cos(angle), math.sin(angle)
    i, k = int(x // resolution), int(y // resolution)
    step_i, step_k = (1 if dx > 0 else -1), (1 if dy > 0 else -1)
    next_x = (i + (step_i > 0)) * resolution
    next_y = (k + (step_k > 0)) * resolution
    t_x = (next_x - x) / dx if dx else math.inf
    t_y = (next_y - y) / dy if dy else math.inf
    delta_x = resolution / abs(dx) if dx else math.inf
    delta_y = resolution / abs(dy) if dy else math.inf
    visited = 0
    while 0 <= i < columns and 0 <= k < rows:
        grid[k * columns + i] += 1.0
        visited += 1
        if t_x < t_y:
            if t_x > reach:
                break
            t_x += delta_x
            i += step_i
        else:
            if t_y > reach:
                break
            t_y += delta_y
            k += step_k
    return visited


def occupancy_call(rng: random.Random) -> Callable[[], int]:
    """One scan's traversal over example 06's 170 × 130 grid of 5 cm cells."""
    columns, rows, resolution = 170, 130, 0.05
    grid = [0.0] * (columns * rows)
    ranges = [rng.uniform(0.5, 6.0) for _ in range(181)]
    angles = [-math.pi / 2 + b * math.pi / 180 for b in range(181)]

    def call() -> int:
        return sum(traverse(grid, columns, rows, 4.2, 3.2, a, r, resolution)
                   for a, r in zip(angles, ranges, strict=True))
    return call


def icp_call(rng: random.Random) -> Callable[[], int]:
    """One brute-force pairing of 181 scan points with 181 keyframe points."""
    keys = [(rng.uniform(-5, 5), rng.uniform(-5, 5)) for _ in range(181)]
    scan = [(x + rng.gauss(0, 0.02), y + rng.gauss(0, 0.02)) for x, y in keys]
    pairs = [0] * len(scan)

    def call() -> int:
        for index, (x, y) in enumerate(scan):
            best, nearest = math.inf, -1
            for other, (u, v) in enumerate(keys):
                ex, ey = u - x, v - y
                distance = ex * ex + ey * ey
                if distance < best:
                    best, nearest = distance, other
            pairs[index] = nearest
        return len(scan) * len(keys)
    return call


def fastslam_call(rng: random.Random) -> Callable[[], int]:
    """The landmark EKF updates of 100 particles seeing 5 landmarks."""
    particles = [[rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(-1, 1)] for _ in range(100)]
    landmarks = [[[rng.uniform(0, 8), rng.uniform(0, 8), 0.1, 0.0, 0.1] for _ in range(5)]
                 for _ in particles]
    weights = [1.0] * len(particles)
    seen = [(rng.uniform(0.5, 4.0), rng.uniform(-math.pi, math.pi)) for _ in range(5)]
    range_var, bearing_var = 0.05 * 0.05, 0.02 * 0.02

    def call() -> int:
        for p, (x, y, theta) in enumerate(particles):
            weight = 1.0
            for landmark, (measured, bearing) in zip(landmarks[p], seen, strict=True):
                mx, my, a, b, d = landmark
                ex, ey = mx - x, my - y
                q = ex * ex + ey * ey
                r = math.sqrt(q)
                h00, h01, h10, h11 = ex / r, ey / r, -ey / q, ex / q
                # S = H Σ Hᵀ + R with Σ = [[a, b], [b, d]]
                s00 = h00 * (a * h00 + b * h01) + h01 * (b * h00 + d * h01) + range_var
                s01 = h00 * (a * h10 + b * h11) + h01 * (b * h10 + d * h11)
                s11 = h10 * (a * h10 + b * h11) + h11 * (b * h10 + d * h11) + bearing_var
                det = s00 * s11 - s01 * s01
                i00, i01, i11 = s11 / det, -s01 / det, s00 / det
                nu0 = measured - r
                nu1 = math.remainder(bearing - (math.atan2(ey, ex) - theta), 2 * math.pi)
                # K = Σ Hᵀ S⁻¹
                p00, p01 = a * h00 + b * h01, a * h10 + b * h11
                p10, p11 = b * h00 + d * h01, b * h10 + d * h11
                k00, k01 = p00 * i00 + p01 * i01, p00 * i01 + p01 * i11
                k10, k11 = p10 * i00 + p11 * i01, p10 * i01 + p11 * i11
                landmark[0] = mx + k00 * nu0 + k01 * nu1
                landmark[1] = my + k10 * nu0 + k11 * nu1
                landmark[2] = a - (k00 * p00 + k01 * p01)
                landmark[3] = b - (k00 * p10 + k01 * p11)
                landmark[4] = d - (k10 * p10 + k11 * p11)
                mahalanobis = nu0 * (i00 * nu0 + i01 * nu1) + nu1 * (i01 * nu0 + i11 * nu1)
                weight *= math.exp(-0.5 * mahalanobis) / (2 * math.pi * math.sqrt(det))
            weights[p] = weight
        return len(particles) * len(seen)
    return call


def best_of(call: Callable[[], int], passes: int, calls: int = 20) -> tuple[float, int]:
    """The best mean CPU time per call [s] over `passes`, and the work count of one call."""
    best, work = math.inf, call()
    for _ in range(passes):
        gc.disable()
        start = time.process_time()
        for _ in range(calls):
            call()
        best = min(best, (time.process_time() - start) / calls)
        gc.enable()
    return best, work


def main(argv: list[str] | None = None) -> int:
    """Time the three bounds, interleaved pass by pass, and print them."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--passes", type=int, default=5)
    args = parser.parse_args(argv)
    rng = random.Random(1)
    contenders = {"occupancy grid: cells of 181 beams": occupancy_call(rng),
                  "ICP: one pairing pass, 181 x 181": icp_call(rng),
                  "FastSLAM: 100 particles x 5 updates": fastslam_call(rng)}
    best = {name: (math.inf, 0) for name in contenders}
    for _ in range(args.passes):
        for name, call in contenders.items():
            time_, work = best_of(call, 1)
            best[name] = min(best[name], (time_, work))
    for name, (spent, work) in best.items():
        print(f"{name:38s} {spent * 1e3:8.2f} ms per call  ({work} visits, pairs or updates)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
