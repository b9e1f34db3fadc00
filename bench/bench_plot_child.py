"""Time what `ib2c sim`'s plotting child does after the run: the flagship's PNGs, forks and all.

`python -m bench.bench_plot_child [--seconds 120] [--passes 5] [--baseline REV]` simulates the
flagship once (`bench.bench_sim.control_loop`, the compiled C++ controller, until its goals),
keeps the lists the plotting child holds at the run's end (`background_plots.DRAWN_ROWS`,
pickled and loaded again, as the feed hands them over) and times, in a fresh interpreter per
pass, `background_plots._draw_in_two` of it: `trajectory.png` in that process, `behaviours.png`
in the processes it forks. With `--baseline REV` the same runs with git revision `REV`'s
package (`bench.bench_sim.baseline_package`), the contenders taking turns pass by pass. Every
figure: wall time, and CPU time of the process and its children; the best pass of each and
the ratios per pass.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import pickle
import subprocess
import sys
import tempfile
from pathlib import Path

from bench.bench_sim import WORLD, _flagship, baseline_package, control_loop
from ib2c.runtime.background_plots import DRAWN_ROWS
from ib2c.runtime.run_feed import ROWS

# The timed part, run by the contender's interpreter: the run, robot and folder as arguments.
_DRAW = """
import pickle, resource, sys, time
from pathlib import Path
from ib2c.runtime import background_plots
from ib2c.runtime.world_description import load_world
import ib2c.runtime.plots  # imported before the run ends, as the child does
result, robot = pickle.loads(Path(sys.argv[1]).read_bytes())
world = load_world(sys.argv[2])
def cpu():
    own, children = (resource.getrusage(who) for who in (resource.RUSAGE_SELF,
                                                           resource.RUSAGE_CHILDREN))
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime
wall, used = time.perf_counter(), cpu()
background_plots._draw_in_two(result, robot, world, Path(sys.argv[3]))
print(time.perf_counter() - wall, cpu() - used)
"""


def _pass(package: Path, run: Path, out: Path) -> tuple[float, float]:
    """Wall and CPU time [s] of one drawing with the code in `package`."""
    shown = subprocess.run([sys.executable, "-c", _DRAW, str(run), str(WORLD), str(out)],
                           env={**os.environ, "PYTHONPATH": str(package)}, cwd=out.parent,
                           check=True, capture_output=True, text=True).stdout.split()
    return float(shown[0]), float(shown[1])


def main(argv: list[str] | None = None) -> int:
    """Draw the flagship's plots as the child does, `--passes` times per contender."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=120.0)
    parser.add_argument("--passes", type=int, default=5)
    parser.add_argument("--baseline", default=None, help="git revision to compare with")
    args = parser.parse_args(argv)
    _, result, _ = control_loop("pymunk", args.seconds, "cpp")
    _, robot = _flagship()
    drawn = dataclasses.replace(result, **{name: getattr(result, name) if name in DRAWN_ROWS
                                           else [] for name in ROWS}, scans=[])
    with tempfile.TemporaryDirectory() as folder:
        top = Path(folder)
        run = top / "run.pickle"
        run.write_bytes(pickle.dumps((drawn, robot), protocol=pickle.HIGHEST_PROTOCOL))
        contenders = {"current": baseline_package(None, top / "current")}
        if args.baseline:
            contenders[args.baseline] = baseline_package(args.baseline, top / "baseline")
        times: dict[str, list[tuple[float, float]]] = {name: [] for name in contenders}
        for k in range(args.passes):
            for name, package in contenders.items():
                times[name].append(_pass(package, run, top / f"{name}-{k}"))
    print(f"flagship: the plots of {len(result.pose)} cycles "
          f"({len(result.pose) * result.dt:.2f} s simulated), best of {args.passes}; "
          f"load average {os.getloadavg()[0]:.1f}")
    print("| contender | wall s | CPU s |")
    print("|---|---:|---:|")
    for name, rows in times.items():
        print(f"| {name} | {min(w for w, _ in rows):.3f} | {min(c for _, c in rows):.3f} |")
    if args.baseline:
        pairs = list(zip(times["current"], times[args.baseline], strict=True))
        print("current : baseline per pass: wall "
              + ", ".join(f"{now[0] / then[0]:.2f}" for now, then in pairs) + "; CPU "
              + ", ".join(f"{now[1] / then[1]:.2f}" for now, then in pairs))
    return 0


if __name__ == "__main__":
    sys.exit(main())
