"""The CPU time of each phase of one `ib2c sim` of the flagship, in every process it runs.

`python -m bench.bench_sim_phases [--rounds 3] [--seconds 120] [--baseline REV]` runs the
command of `bench.bench_sim` (the flagship's tour in `two_rooms`, with plots) under
`bench/sim_phase_probe.py`, which stamps the process CPU time where each phase begins and ends
in the parent and in its children, and prints per phase the best over the rounds (with
`--baseline`, the revision's package and the current one laid out alike and taking turns in
every round). CPU time, because on the shared machine a phase's wall time says how loaded it
was; from the phases, the critical path on two free cores: the parent up to the end of the
loop, then the longest of what runs beside each other after it (`write_run` in the parent
against the plotting child's reading of the result and its two plots, before the trace files
and plots followed the run; the two plots in their own processes after), each phase as if it
had a core of its own.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

from bench.bench_sim import NETWORK, ROOT, WORLD, baseline_package, compile_tree

PROBE = Path(__file__).resolve().parent / "sim_phase_probe.py"


def phases(seconds: float, package: Path | None) -> dict[str, float]:
    """CPU time [s] of every phase of one run, and the critical path (module docstring)."""
    with tempfile.TemporaryDirectory() as stamps, tempfile.TemporaryDirectory() as out:
        environment = dict(os.environ, IB2C_PHASES=stamps)
        if package is not None:
            environment["PYTHONPATH"] = os.pathsep.join(
                [str(package), *filter(None, [environment.get("PYTHONPATH")])])
        subprocess.run([sys.executable, str(PROBE), "sim", str(NETWORK), "--world", str(WORLD),
                        "--seconds", f"{seconds:g}", "--until-goals", "-o", out],
                       cwd=package or ROOT, check=True, capture_output=True, env=environment)
        stamps_of: dict[str, list[tuple[float, str]]] = defaultdict(list)
        for path in Path(stamps).iterdir():
            for line in path.read_text(encoding="utf-8").splitlines():
                cpu, pid, what = line.split(" ", 2)
                stamps_of[what].append((float(cpu), pid))
    parent = stamps_of["start"][0][1]

    def span(label: str, own: bool | None = None) -> float:
        """CPU between `label >` and `label <`: the parent's (own), a child's, or the only."""
        begins = [(cpu, pid) for cpu, pid in stamps_of[f"{label} >"]
                  if own is None or (pid == parent) == own]
        ends = [(cpu, pid) for cpu, pid in stamps_of[f"{label} <"]
                if own is None or (pid == parent) == own]
        return ends[-1][0] - begins[-1][0] if begins and ends else 0.0

    result = {"start-up to the check": stamps_of["check >"][0][0],
              "check (from its cache)": span("check"), "controller": span("controller"),
              "loop": span("loop"), "parent up to the loop's end": stamps_of["loop <"][0][0],
              "trajectory.png": span("trajectory.png"),
              "behaviours.png": span("behaviours.png")}
    if "writer <" in stamps_of:  # the children follow the run
        result["writing child, whole run"] = stamps_of["writer <"][0][0]
        after = max(result["trajectory.png"], result["behaviours.png"])
    else:
        result["sending the result to the plots"] = span("send to plots")
        result["write_run"] = span("write_run")
        result["plots reading the result"] = span("unpickle", own=False)
        after = result["sending the result to the plots"] + max(
            result["write_run"], result["plots reading the result"] + result["trajectory.png"]
            + result["behaviours.png"])
    result["critical path on two free cores"] = result["parent up to the loop's end"] + after
    return result


def main(argv: list[str] | None = None) -> int:
    """Time the phases `--rounds` times (in turn with `--baseline`) and print the best."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--seconds", type=float, default=120.0)
    parser.add_argument("--baseline", metavar="REV")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as before, tempfile.TemporaryDirectory() as after:
        contenders: list[tuple[str, Path | None]] = [("current", None)]
        if not args.baseline:
            compile_tree()
        else:
            contenders = [(args.baseline, baseline_package(args.baseline, Path(before))),
                          ("current", baseline_package(None, Path(after)))]
        best: dict[str, dict[str, float]] = {name: {} for name, _ in contenders}
        paths: dict[str, list[float]] = {name: [] for name, _ in contenders}
        loads = []
        for _ in range(args.rounds):
            for name, package in contenders:
                for phase, cpu in phases(args.seconds, package).items():
                    best[name][phase] = min(best[name].get(phase, float("inf")), cpu)
                paths[name].append(cpu)
                loads.append(os.getloadavg()[0])
    names = list(dict.fromkeys(phase for table in best.values() for phase in table))
    print("| phase (CPU s, best of the rounds) | " + " | ".join(best) + " |")
    print("|---|" + "---:|" * len(best))
    for phase in names:
        print(f"| {phase} | " + " | ".join(f"{table[phase]:.3f}" if phase in table else "—"
                                         for table in best.values()) + " |")
    print()
    for name, values in paths.items():
        print(f"{name}: critical path per round " + ", ".join(f"{v:.3f}" for v in values))
    print(f"load average during the rounds: {min(loads):.1f}–{max(loads):.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
