"""Time of one FastSLAM step: vectorised Python, Python loops and the C++ header.

Run `python -m bench.bench_fastslam [--particles 100 500] [--steps 40]`. One step is what the
`slam.fastslam` skill does per cycle with known association: sample the motion of every
particle, fuse 5 range–bearing observations of 20 landmarks, normalise, estimate the pose,
N_eff, and low-variance resampling when N_eff < M/2. The three contenders run the same
scripted drive (an arc through 20 landmarks, the 5 nearest observed with noise every step):

- **vectorised** — `ib2c.library.slam.fastslam.FastSlam`, numpy over the particles and over
  the step's observations (`observe_many`, as the skill does for distinct landmarks);
- **loop** — `LoopFastSlam` below, the same maths written particle by particle in plain
  Python (what FastSLAM looks like without vectorisation);
- **lists** — `ib2c.library.slam.fastslam_lists.ListFastSlam`, the filter the `slam.fastslam`
  skill runs: plain Python lists, the C++ header's operations in their order, so its final
  estimate must equal the C++ one to the bit (printed in the second table);
- **C++** — `ib2c/skills/fastslam.hpp`'s `FastSlam<double, M, 20>` in a g++ -O2 driver that
  times the same drive in a loop (no foreign-call overhead), the step's observations also as
  one batch (`observe_many`).

Each contender gets the drive in its own form before the timing: lists for the loops, arrays
for the vectorised code, text for the C++ driver. All three draw the same
counter-based noise, so their final estimates agree; the bench prints them as a check. The
Python contenders are timed in five alternating passes with the garbage collector off, C++ in
fifteen; the best pass counts. Exit status 0 always (a report, not a test).
"""

from __future__ import annotations

import argparse
import gc
import math
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ib2c.library.slam.counter_noise import splitmix64_int
from ib2c.library.slam.fastslam import FastSlam
from ib2c.library.slam.fastslam_lists import ListFastSlam

ROOT = Path(__file__).resolve().parent.parent
LANDMARKS, OBSERVATIONS = 20, 5
SIGMAS = {"range_sigma": 0.1, "bearing_sigma": math.pi / 180.0, "speed_sigma": 0.05,
          "turn_rate_sigma": 0.02, "seed": 7}
DT = 0.5
CXXFLAGS = ("-std=c++17", "-O2", "-ffp-contract=off")

Step = tuple[float, float, list[float], list[float], list[int]]


def drive(steps: int, seed: int = 3) -> list[Step]:
    """The scripted drive: (v, ω, ranges, bearings, ids) per step, the 5 nearest landmarks."""
    rng = random.Random(seed)
    landmarks = [(rng.uniform(-8, 8), rng.uniform(-8, 8)) for _ in range(LANDMARKS)]
    x, y, theta, v, omega = 0.0, -4.0, 0.0, 0.6, 0.12
    script = []
    for _ in range(steps):
        x += v / omega * (math.sin(theta + omega * DT) - math.sin(theta))
        y += v / omega * (math.cos(theta) - math.cos(theta + omega * DT))
        theta += omega * DT
        nearest = sorted(range(LANDMARKS), key=lambda k: math.hypot(landmarks[k][0] - x,
                                                                   landmarks[k][1] - y))
        ranges, bearings, ids = [], [], []
        for k in nearest[:OBSERVATIONS]:
            dx, dy = landmarks[k][0] - x, landmarks[k][1] - y
            ranges.append(math.hypot(dx, dy) + rng.gauss(0, 0.05))
            bearings.append(math.remainder(math.atan2(dy, dx) - theta + rng.gauss(0, 0.01),
                                           2 * math.pi))
            ids.append(k)
        script.append((v + rng.gauss(0, 0.02), omega + rng.gauss(0, 0.01), ranges, bearings,
                       ids))
    return script


# --- contender: vectorised ---------------------------------------------------------------

ArrayStep = tuple[float, float, np.ndarray, np.ndarray, np.ndarray]


def as_arrays(script: list[Step]) -> list[ArrayStep]:
    """The drive with each step's observations as arrays, the skill's input form."""
    return [(v, omega, np.array(ranges), np.array(bearings), np.array(ids, dtype=np.intp))
            for v, omega, ranges, bearings, ids in script]


def run_vectorised(particles: int, rows: list[ArrayStep]) -> tuple[float, float, float]:
    """Run the drive (`as_arrays`) through the library's FastSlam; the final estimate."""
    slam = FastSlam(particles, LANDMARKS, **SIGMAS)
    slam.reset()
    for v, omega, ranges, bearings, ids in rows:
        slam.predict(v, omega, DT)
        slam.observe_many(ranges, bearings, ids)  # the 5 landmarks of a step are distinct
        weights = slam.normalise()
        estimate = slam.estimate(weights)
        if slam.effective_particles(weights) < 0.5 * particles:
            slam.resample_low_variance(weights)
    return estimate


# --- contender: per-particle loop --------------------------------------------------------

def _uniform(seed: int, step: int, particle: int, k: int) -> float:
    h = splitmix64_int(splitmix64_int(splitmix64_int(splitmix64_int(seed) ^ step)
                                      ^ particle) ^ k)
    return ((h >> 11) + 0.5) * 2.0 ** -53


def _normals(seed: int, step: int, particle: int) -> tuple[float, float]:
    radius = math.sqrt(-2.0 * math.log(_uniform(seed, step, particle, 0)))
    angle = 2.0 * math.pi * _uniform(seed, step, particle, 1)
    return radius * math.cos(angle), radius * math.sin(angle)


def _wrap(angle: float) -> float:
    return angle - 2.0 * math.pi * math.ceil((angle - math.pi) / (2.0 * math.pi))


class LoopFastSlam:
    """FastSLAM 1.0, one particle at a time: lists of floats, no numpy."""

    def __init__(self, particles: int) -> None:
        self.count = particles
        self.poses = [[0.0, 0.0, 0.0] for _ in range(particles)]
        # per particle and landmark: [x, y, a, b, c] or None before the first sighting
        self.maps: list[list[list[float] | None]] = [[None] * LANDMARKS
                                                     for _ in range(particles)]
        self.log_weights = [0.0] * particles
        self.step = 0

    def predict(self, v: float, omega: float) -> None:
        seed = SIGMAS["seed"]
        for m, pose in enumerate(self.poses):
            first, second = _normals(seed, self.step, m)
            speed = v + SIGMAS["speed_sigma"] * first
            turn = omega + SIGMAS["turn_rate_sigma"] * second
            x, y, theta = pose
            if abs(turn) > 1e-9:
                ratio = speed / turn
                pose[0] = x + (math.sin(theta + turn * DT) - math.sin(theta)) * ratio
                pose[1] = y + (math.cos(theta) - math.cos(theta + turn * DT)) * ratio
            else:
                pose[0] = x + math.cos(theta) * speed * DT
                pose[1] = y + math.sin(theta) * speed * DT
            pose[2] = _wrap(turn * DT + theta)
        self.step += 1

    def observe(self, r: float, b: float, k: int) -> None:
        along = SIGMAS["range_sigma"] ** 2
        across_unit = SIGMAS["bearing_sigma"] ** 2
        for m, (x, y, theta) in enumerate(self.poses):
            landmark = self.maps[m][k]
            if landmark is None:
                c, s = math.cos(theta + b), math.sin(theta + b)
                across = across_unit * r * r
                self.maps[m][k] = [x + c * r, y + s * r, c * c * along + s * s * across,
                                   c * s * (along - across), s * s * along + c * c * across]
                continue
            lx, ly, a, bb, cc = landmark
            d1, d2 = lx - x, ly - y
            q = d1 * d1 + d2 * d2
            dist = math.sqrt(q)
            h11, h12, h21, h22 = d1 / dist, d2 / dist, -d2 / q, d1 / q
            t11, t12 = h11 * a + h12 * bb, h11 * bb + h12 * cc
            t21, t22 = h21 * a + h22 * bb, h21 * bb + h22 * cc
            s11 = t11 * h11 + t12 * h12 + along
            s12 = t11 * h21 + t12 * h22
            s22 = t21 * h21 + t22 * h22 + across_unit
            det = s11 * s22 - s12 * s12
            e1, e2 = r - dist, _wrap(b - (math.atan2(d2, d1) - theta))
            maha = (e1 * e1 * s22 - 2.0 * e1 * e2 * s12 + e2 * e2 * s11) / det
            self.log_weights[m] += -0.5 * (math.log(det) + maha) - math.log(2.0 * math.pi)
            k11, k12 = (t11 * s22 - t21 * s12) / det, (t21 * s11 - t11 * s12) / det
            k21, k22 = (t12 * s22 - t22 * s12) / det, (t22 * s11 - t12 * s12) / det
            off = bb - 0.5 * ((k11 * t12 + k12 * t22) + (k21 * t11 + k22 * t21))
            self.maps[m][k] = [lx + k11 * e1 + k12 * e2, ly + k21 * e1 + k22 * e2,
                               a - (k11 * t11 + k12 * t21), off, cc - (k21 * t12 + k22 * t22)]

    def weights(self) -> list[float]:
        top = max(self.log_weights)
        raw = [math.exp(w - top) for w in self.log_weights]
        total = sum(raw)
        return [w / total for w in raw]

    def finish_step(self) -> tuple[float, float, float]:
        """Normalise, estimate, and resample when N_eff < M/2; the estimate."""
        weights = self.weights()
        self.log_weights = [math.log(w) for w in weights]
        x = sum(w * p[0] for w, p in zip(weights, self.poses, strict=True))
        y = sum(w * p[1] for w, p in zip(weights, self.poses, strict=True))
        theta = math.atan2(sum(w * math.sin(p[2]) for w, p in zip(weights, self.poses,
                                                                  strict=True)),
                           sum(w * math.cos(p[2]) for w, p in zip(weights, self.poses,
                                                                  strict=True)))
        if 1.0 / sum(w * w for w in weights) < 0.5 * self.count:
            draw = _uniform(SIGMAS["seed"], self.step, 0, 2)
            chosen, cumulative, i = [], weights[0], 0
            for m in range(self.count):
                position = (m + draw) / self.count
                while position > cumulative and i < self.count - 1:
                    i += 1
                    cumulative += weights[i]
                chosen.append(i)
            self.poses = [list(self.poses[i]) for i in chosen]
            self.maps = [[None if mark is None else list(mark) for mark in self.maps[i]]
                         for i in chosen]
            self.log_weights = [0.0] * self.count
        return x, y, theta


def run_loop(particles: int, script: list[Step]) -> tuple[float, float, float]:
    """Run the drive through LoopFastSlam; the final estimate."""
    slam = LoopFastSlam(particles)
    for v, omega, ranges, bearings, ids in script:
        slam.predict(v, omega)
        for r, b, k in zip(ranges, bearings, ids, strict=True):
            slam.observe(r, b, k)
        estimate = slam.finish_step()
    return estimate


# --- contender: lists (the skill's filter) ------------------------------------------------

def run_lists(particles: int, script: list[Step]) -> tuple[float, float, float]:
    """Run the drive through the library's ListFastSlam; the final estimate."""
    slam = ListFastSlam(particles, LANDMARKS, **SIGMAS)
    slam.reset()
    for v, omega, ranges, bearings, ids in script:
        slam.predict(v, omega, DT)
        slam.observe_many(ranges, bearings, ids, OBSERVATIONS)
        weights = slam.normalise()
        estimate = slam.estimate(weights)
        if slam.effective_particles(weights) < 0.5 * particles:
            slam.resample_low_variance(weights)
    return estimate


# --- contender: C++ ----------------------------------------------------------------------

_DRIVER = """
#include <chrono>
#include <cstdio>
#include <vector>
#include "ib2c/skills/fastslam.hpp"
// Reads the drive (steps, then v omega r[5] b[5] id[5] per step) on stdin; for each size
// prints: particles, best nanoseconds per step of 15 passes, the final estimate x y theta.
constexpr std::size_t kLandmarks = LANDMARKS, kObservations = OBSERVATIONS;
std::vector<double> script;
std::size_t steps = 0;

template <std::size_t P>
void run() {
  using Filter = ib2c::skills::FastSlam<double, P, kLandmarks>;
  static Filter slam;
  std::size_t slots[kObservations];
  double best = 1e300, x = 0, y = 0, theta = 0;
  for (int pass = 0; pass < 15; ++pass) {
    slam.range_sigma = RANGE_SIGMA;
    slam.bearing_sigma = BEARING_SIGMA;
    slam.speed_sigma = SPEED_SIGMA;
    slam.turn_rate_sigma = TURN_RATE_SIGMA;
    slam.seed = SEED;
    slam.reset(0, 0, 0);
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t s = 0; s < steps; ++s) {
      const double* row = &script[s * (2 + 3 * kObservations)];
      slam.predict(row[0], row[1], DT);
      for (std::size_t j = 0; j < kObservations; ++j)
        slots[j] = static_cast<std::size_t>(row[2 + 2 * kObservations + j]);
      // the 5 landmarks of a step are distinct: one batch, as the Python contender
      slam.observe_many(row + 2, row + 2 + kObservations, slots, kObservations);
      const auto& weights = slam.normalise();
      slam.estimate(x, y, theta, weights);
      if (slam.effective_particles(weights) < 0.5 * double(P)) slam.resample_low_variance(weights);
    }
    const auto stop = std::chrono::steady_clock::now();
    const double ns = std::chrono::duration<double, std::nano>(stop - start).count();
    if (ns / double(steps) < best) best = ns / double(steps);
  }
  std::printf("%zu %.1f %.17g %.17g %.17g\\n", P, best, x, y, theta);
}

int main() {
  if (std::scanf("%zu", &steps) != 1) return 1;
  for (double v; std::scanf("%lf", &v) == 1;) script.push_back(v);
  SIZES
}
"""


def run_cpp(sizes: list[int], script: list[Step]) -> dict[int, tuple[float, tuple]]:
    """Compile and run the C++ driver; per size (ns per step, final estimate)."""
    source = _DRIVER
    for name, value in (("LANDMARKS", LANDMARKS), ("OBSERVATIONS", OBSERVATIONS),
                        ("RANGE_SIGMA", repr(SIGMAS["range_sigma"])),
                        ("BEARING_SIGMA", repr(SIGMAS["bearing_sigma"])),
                        ("SPEED_SIGMA", repr(SIGMAS["speed_sigma"])),
                        ("TURN_RATE_SIGMA", repr(SIGMAS["turn_rate_sigma"])),
                        ("SEED", str(SIGMAS["seed"])), ("DT", repr(DT)),
                        ("SIZES", " ".join(f"run<{p}>();" for p in sizes))):
        source = source.replace(name, str(value))
    rows = [str(len(script))] + [" ".join(repr(float(v)) for v in
                                          (v, omega, *ranges, *bearings, *ids))
                                 for v, omega, ranges, bearings, ids in script]
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "fastslam_bench.cpp"
        path.write_text(source, encoding="utf-8")
        exe = Path(folder) / "fastslam_bench"
        subprocess.run(["g++", *CXXFLAGS, "-I", str(ROOT / "library" / "cpp" / "include"),
                        str(path), "-o", str(exe)], check=True)
        output = subprocess.run([str(exe)], input="\n".join(rows), capture_output=True,
                                text=True, check=True).stdout
    result = {}
    for line in output.split("\n"):
        if line.strip():
            fields = line.split()
            result[int(fields[0])] = (float(fields[1]),
                                      tuple(float(f) for f in fields[2:5]))
    return result


def best_times(functions: list, passes: int) -> list[tuple[float, tuple]]:
    """Best wall time [s] and result of each function over `passes` alternating passes.

    The garbage collector is off; the passes of the contenders alternate, so a load phase
    of the shared machine hits all of them.
    """
    best: list[tuple[float, tuple]] = [(math.inf, ())] * len(functions)
    enabled = gc.isenabled()
    gc.disable()
    try:
        for _ in range(passes):
            for index, function in enumerate(functions):
                start = time.perf_counter()
                result = function()
                elapsed = time.perf_counter() - start
                if elapsed < best[index][0]:
                    best[index] = (elapsed, result)
    finally:
        if enabled:
            gc.enable()
    return best


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--particles", type=int, nargs="+", default=[100, 500])
    parser.add_argument("--steps", type=int, default=40)
    parser.add_argument("--passes", type=int, default=5)
    args = parser.parse_args(argv)
    script = drive(args.steps)
    rows = as_arrays(script)  # each contender gets the drive in its own form, untimed
    cpp = run_cpp(args.particles, script)
    print(f"FastSLAM step: {LANDMARKS} landmarks, {OBSERVATIONS} observations, "
          f"{args.steps} steps")
    print("| particles | loop ms | vectorised ms | C++ µs | loop : vectorised | "
          "vectorised : C++ | final x, y (vectorised; loop, C++ differences) |")
    print("|---:|---:|---:|---:|---:|---:|---|")
    lists_rows = []
    for particles in args.particles:
        (loop_time, loop), (vector_time, vector), (lists_time, lists) = best_times(
            [lambda p=particles: run_loop(p, script),
             lambda p=particles: run_vectorised(p, rows),
             lambda p=particles: run_lists(p, script)], args.passes)
        cpp_ns, cpp_estimate = cpp[particles]
        loop_ms = 1e3 * loop_time / args.steps
        vector_ms = 1e3 * vector_time / args.steps
        gap_loop = max(abs(a - b) for a, b in zip(vector, loop, strict=True))
        gap_cpp = max(abs(a - b) for a, b in zip(vector, cpp_estimate, strict=True))
        print(f"| {particles} | {loop_ms:.2f} | {vector_ms:.3f} | {cpp_ns / 1e3:.1f} | "
              f"{loop_ms / vector_ms:.1f} | {vector_ms * 1e6 / cpp_ns:.1f} | "
              f"{vector[0]:.4f}, {vector[1]:.4f} ({gap_loop:.1e}; {gap_cpp:.1e}) |")
        lists_ms = 1e3 * lists_time / args.steps
        same = "yes" if lists == cpp_estimate else "no"
        lists_rows.append(f"| {particles} | {lists_ms:.3f} | {vector_ms:.3f} | "
                          f"{lists_ms / vector_ms:.1f} | {same} |")
    print()
    print("| particles | lists ms | vectorised ms | lists : vectorised | "
          "lists' final estimate = C++'s to the bit |")
    print("|---:|---:|---:|---:|---|")
    print("\n".join(lists_rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
