"""Time drawing a run's plots: `write_plots` of the flagship's run, against an older revision.

`python -m bench.bench_plots [--seconds 120] [--passes 5] [--baseline REV]` simulates the
flagship once (`bench.bench_sim.control_loop`, generated Python controller, until its goals) and
then draws `trajectory.png` and `behaviours.png` of that one result `--passes` times with the
current `ib2c.runtime.plots` and, taking turns with it, with the plotting modules of git
revision `--baseline` (loaded from `git show` into a temporary package; none: no baseline).
Every figure is the best pass, wall and CPU time of the drawing process; matplotlib is imported
before the first pass, so neither side pays for it.
"""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from types import ModuleType

from bench.bench_sim import NETWORK, ROOT, WORLD, _flagship, control_loop
from ib2c.runtime import plots
from ib2c.runtime.world_description import load_world

# The plotting modules a revision may have; the first is the one holding `write_plots`.
_MODULES = ("plots", "plot_time", "plot_behaviours", "plot_trajectory")


def baseline(revision: str, folder: Path) -> ModuleType:
    """`ib2c.runtime.plots` as it was at `revision`, its sibling plot modules beside it."""
    package = folder / "baseline_plots"
    package.mkdir()
    for name in _MODULES:
        shown = subprocess.run(["git", "show", f"{revision}:runtime/{name}.py"], cwd=ROOT,
                               capture_output=True, text=True)
        if shown.returncode == 0:
            text = shown.stdout.replace("from ib2c.runtime import plot_time",
                                        "from baseline_plots import plot_time")
            for sibling in _MODULES[1:]:
                text = text.replace(f"from ib2c.runtime.{sibling} import",
                                    f"from baseline_plots.{sibling} import")
            (package / f"{name}.py").write_text(text, encoding="utf-8")
    (package / "__init__.py").write_text("", encoding="utf-8")
    sys.path.insert(0, str(folder))
    spec = importlib.util.spec_from_file_location("baseline_plots.plots", package / "plots.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["baseline_plots.plots"] = module
    spec.loader.exec_module(module)
    return module


def main(argv: list[str] | None = None) -> int:
    """Draw the flagship's plots `--passes` times per contender; print the best of each."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=120.0)
    parser.add_argument("--passes", type=int, default=5)
    parser.add_argument("--baseline", default=None, help="git revision to compare with")
    args = parser.parse_args(argv)
    _, result, _ = control_loop("pymunk", args.seconds, "python")
    _, robot = _flagship()
    world = load_world(WORLD)
    with tempfile.TemporaryDirectory() as folder:
        contenders = {"current": plots}
        if args.baseline:
            contenders[f"baseline {args.baseline}"] = baseline(args.baseline, Path(folder))
        best: dict[str, tuple[float, float]] = {}
        for _ in range(args.passes):
            for name, module in contenders.items():
                out = Path(folder) / name.replace(" ", "_")
                start, cpu = time.perf_counter(), time.process_time()
                module.write_plots(result, robot, world, out)
                times = (time.perf_counter() - start, time.process_time() - cpu)
                old = best.get(name, (float("inf"), float("inf")))
                best[name] = (min(old[0], times[0]), min(old[1], times[1]))
    print(f"{NETWORK.parent.name}: {len(result.pose)} cycles ({len(result.pose) * result.dt:.1f}"
          f" s simulated), best of {args.passes}")
    print("| plots of | wall s | CPU s |")
    print("|---|---:|---:|")
    for name, (wall, cpu) in best.items():
        print(f"| {name} | {wall:.3f} | {cpu:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
