"""Time `ib2c check` on random networks (the design-time pipeline: build, proofs, flow).

`python -m bench.bench_check` (from the project root, so `tests` imports) generates networks
of 500, 1000, 2000 and 10 000 behaviours with `tests/network_generator.py` (seed 1) and
reports, per size, the time to build the IR and the time of each check rule, then the total
(a large network's activity samples run in a child process beside the rules,
`ib2c.designer.sample_process`, and from 1000 behaviours the flow rule decides a second part
of its questions in another: their CPU time has a row, their wall time is inside the rules').
Each size is measured in a fresh process, so no size profits from the proofs another one
cached. Then `ib2c --help` runs in fresh interpreters (the best of `HELP_RUNS`). Targets,
judged in a table at the end: 2000 behaviours in 5 s, 10000 in 25 s, `ib2c --help` in 0.3 s.
Options: `--sizes 500 1000 2000 10000` (the default), `--seed N`, `--option
flow_contexts=query` (a check option, as `check_network` takes them; repeatable).
"""

from __future__ import annotations

import argparse
import importlib
import multiprocessing
import resource
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from bench.targets import Target, table
from ib2c.designer.checks import RULES, CheckContext, start_samples
from ib2c.designer.collection import fewer_collections
from ib2c.designer.resolve import build
from tests.network_generator import generate_network

CHECK_TARGETS = {2000: 5.0, 10000: 25.0}
"""Behaviours → the most seconds building and checking them may take (every rule, proofs
included; imports and the report's printing not)."""
HELP_TARGET = 0.3
"""The most seconds `ib2c --help` may take, in a fresh interpreter."""
HELP_RUNS = 7


def measure(behaviours: int, seed: int, options: dict[str, str] | None = None
            ) -> tuple[dict[str, tuple[float, float]], float]:
    """(wall, CPU) seconds of building and of each rule for one generated network, and the
    wall time [s] the flow rule waited for the samples' child."""
    with tempfile.TemporaryDirectory() as folder, fewer_collections():
        path = Path(folder) / f"bench_{behaviours}.yaml"
        path.write_text(generate_network(behaviours, seed), encoding="utf-8")
        start, cpu = time.perf_counter(), time.process_time()
        built = build(path)
        times = {"build": (time.perf_counter() - start, time.process_time() - cpu)}
        if built.ir is None:
            raise SystemExit(f"generated network does not build: {built.diagnostics[:3]}")
        context = CheckContext(built.ir, dict(options or {}))
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        child_cpu = before.ru_utime + before.ru_stime
        # As `run_checks` does: a large network's samples begin in a child beside the rules.
        start, cpu = time.perf_counter(), time.process_time()
        start_samples(context)
        times["starting the samples"] = (time.perf_counter() - start, time.process_time() - cpu)
        try:
            for name in RULES:
                module = importlib.import_module(f"ib2c.designer.checks.{name}")
                start, cpu = time.perf_counter(), time.process_time()
                list(module.check(context))
                times[name] = (time.perf_counter() - start, time.process_time() - cpu)
        finally:
            assert context.samples is not None
            context.samples.close()
        # The children's CPU time beside the rules (their wall time is inside theirs): the
        # samples' and the flow rule's second part's; and how long the flow rule waited for
        # the samples (inside the flow rule's row).
        children = resource.getrusage(resource.RUSAGE_CHILDREN)
        times["children (samples, flow)"] = (0.0, children.ru_utime + children.ru_stime
                                             - child_cpu)
        waited = context.samples.waited
    return times, waited


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print one table per size."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sizes", type=int, nargs="+", default=[500, 1000, 2000, 10000])
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--option", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args(argv)
    options = dict(item.split("=", 1) for item in args.option)
    spawn = multiprocessing.get_context("spawn")
    targets = []
    for size in args.sizes:
        with ProcessPoolExecutor(1, mp_context=spawn) as fresh:
            times, waited = fresh.submit(measure, size, args.seed, options).result()
        print(f"{size} behaviours (wall, CPU)")
        for name, (wall, cpu) in times.items():
            print(f"  {name:<22} {wall:8.3f} s {cpu:8.3f} s")
            if name == "activity_flow" and waited:
                print(f"    of it waiting for the samples {waited:.3f} s")
        total = sum(w for w, _ in times.values())
        print(f"  {'total':<22} {total:8.3f} s {sum(c for _, c in times.values()):8.3f} s")
        if size in CHECK_TARGETS:
            targets.append(Target(f"build and check, {size} behaviours (wall)", total,
                                  CHECK_TARGETS[size], "s"))
    help_seconds = help_time(HELP_RUNS)
    print(f"\n`ib2c --help` in a fresh interpreter, best of {HELP_RUNS}: {help_seconds:.3f} s")
    targets.append(Target("`ib2c --help` (wall)", help_seconds, HELP_TARGET, "s"))
    print("\n" + table(targets))
    return 0


def help_time(runs: int) -> float:
    """Wall seconds of `ib2c --help` in a fresh interpreter, the best of `runs`.

    The installed script beside this interpreter, as a user runs it (else `python -m ib2c`).
    """
    script = Path(sys.executable).with_name("ib2c")
    command = [str(script)] if script.exists() else [sys.executable, "-m", "ib2c"]
    best = float("inf")
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run([*command, "--help"], check=True, capture_output=True)
        best = min(best, time.perf_counter() - start)
    return best


if __name__ == "__main__":
    sys.exit(main())
