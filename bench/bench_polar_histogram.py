"""Polar-histogram steering per cycle: the Python behaviour skill against its C++ counterpart.

Run `python -m bench.bench_polar_histogram [--beams 181 720] [--cycles 200] [--seed 1]` from
the project root. Each beam count gets one scan over the half plane ahead (181 beams of 1°,
or 720 beams of 0.25°) of a room 2 … 4 m away with a wall 0.8 m ahead that leaves a doorway,
plus seeded noise, and a goal bearing behind the wall, so the steering has to search the
valleys. The contenders compute the same cycle — transfer, target_rating and activity, as a
generated controller calls them:

- **Python** — `ib2c.library.navigation.skills_steering.PolarHistogramSteering`, best of five
  passes of `--cycles` cycles;
- **C++** — `ib2c/skills/navigation_behaviours.hpp`, `g++ -O2 -ffp-contract=off`, timed
  inside `bench/polar_histogram_driver.cpp`, best of five passes.

The table gives the time per cycle and the ratio Python : C++; exit status 1 if their (v, ω,
rating) differ by more than 1e-12.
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

from ib2c.library.navigation.skills_steering import PolarHistogramSteering

ROOT = Path(__file__).resolve().parent.parent
CXXFLAGS = ("-std=c++17", "-O2", "-ffp-contract=off")
HORIZON = 1.2
"""Clearance from which a beam is free [m]."""
GAP = 0.4
"""Opening a valley needs [rad]."""
GOAL_BEARING = 0.5
"""Goal direction, behind the wall [rad]."""


def make_scan(beams: int, seed: int) -> tuple[float, float, np.ndarray]:
    """(first_angle [rad], angle_increment [rad], ranges [m]) of the bench's scene."""
    increment = math.pi / (beams - 1 if beams % 2 else beams)
    first = -math.pi / 2
    angles = first + increment * np.arange(beams)
    ranges = 3.0 + np.sin(3.0 * angles) + 0.02 * np.random.default_rng(seed).standard_normal(beams)
    wall = (np.abs(angles) < 1.0) & ~((angles > -0.45) & (angles < -0.15))
    ranges[wall] = 0.8 / np.cos(angles[wall])
    ranges[::97] = math.inf  # a few open beams
    return first, increment, ranges


def python_cycle(beams: int, seed: int, cycles: int) -> tuple[float, tuple[float, ...]]:
    """Best per-cycle time of five passes [s] and the last (v, ω, rating)."""
    first, increment, ranges = make_scan(beams, seed)
    skill = PolarHistogramSteering({"beams": beams, "first_angle": first,
                                    "angle_increment": increment, "horizon": HORIZON,
                                    "gap": GAP})
    inputs = [ranges, GOAL_BEARING]
    out = [0.0, 0.0]
    best, rating = math.inf, 0.0
    for _ in range(5):
        begin = time.perf_counter()
        for _ in range(cycles):
            skill.transfer(inputs, 1.0, 0.05, out)
            rating = skill.target_rating(inputs)
            skill.activity(inputs, 1.0, rating)
        best = min(best, (time.perf_counter() - begin) / cycles)
    return best, (out[0], out[1], rating)


def cpp_driver(folder: Path) -> Path | None:
    """The compiled driver, or None without g++."""
    compiler = shutil.which("g++")
    if compiler is None:
        return None
    exe = folder / "polar_histogram_driver"
    subprocess.run([compiler, *CXXFLAGS, f"-I{ROOT / 'library' / 'cpp' / 'include'}",
                    f"-I{ROOT / 'runtime' / 'cpp' / 'include'}",
                    str(ROOT / "bench" / "polar_histogram_driver.cpp"), "-o", str(exe)],
                   check=True)
    return exe


def cpp_cycle(exe: Path, beams: int, seed: int, cycles: int) -> tuple[float, tuple[float, ...]]:
    """The driver's best per-cycle time [s] and its last (v, ω, rating)."""
    first, increment, ranges = make_scan(beams, seed)
    numbers = [first, increment, HORIZON, GAP, *ranges.tolist(), GOAL_BEARING]
    text = " ".join(repr(float(v)) for v in numbers)
    output = subprocess.run([str(exe), str(beams), str(cycles)], input=text, check=True,
                            capture_output=True, text=True).stdout.split()
    return float(output[0]), tuple(float(v) for v in output[1:4])


def run(beam_counts: list[int], cycles: int, seed: int) -> tuple[list[dict], bool]:
    """One row per beam count; True when Python and C++ agree within 1e-12."""
    rows, agree = [], True
    with tempfile.TemporaryDirectory() as name:
        exe = cpp_driver(Path(name))
        for beams in beam_counts:
            seconds, values = python_cycle(beams, seed, cycles)
            row = {"beams": beams, "python": seconds, "values": values}
            if exe is not None:
                # C++ is fast: many more cycles keep the clock's resolution out of the result
                row["cpp"], cpp_values = cpp_cycle(exe, beams, seed, cycles * 100)
                agree &= all(abs(a - b) <= 1e-12 for a, b in zip(values, cpp_values,
                                                                 strict=True))
            rows.append(row)
    return rows, agree


def report(rows: list[dict]) -> str:
    """The table: µs per cycle, the ratio, the steering's outputs."""
    lines = [f"{'beams':>5} | {'Python µs':>10} {'C++ µs':>8} {'Python:C++':>10} | "
             f"{'v m/s':>8} {'ω rad/s':>8} {'rating':>8}"]
    for r in rows:
        cpp = f"{r['cpp'] * 1e6:.2f}" if "cpp" in r else "-"
        ratio = f"{r['python'] / r['cpp']:.0f}" if "cpp" in r else "-"
        v, omega, rating = r["values"]
        lines.append(f"{r['beams']:>5} | {r['python'] * 1e6:>10.1f} {cpp:>8} {ratio:>10} | "
                     f"{v:>8.4f} {omega:>8.4f} {rating:>8.4f}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print the table."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--beams", type=int, nargs="+", default=[181, 720],
                        choices=[181, 720])
    parser.add_argument("--cycles", type=int, default=200)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    rows, agree = run(args.beams, args.cycles, args.seed)
    print(report(rows))
    print(f"Python and C++ agree within 1e-12 — {'yes' if agree else 'NO'}")
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
