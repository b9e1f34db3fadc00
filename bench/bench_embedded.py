"""Flash, RAM and instructions per step of the generated float controllers on a Cortex-M4F.

`python -m bench.bench_embedded` (from the project root) generates every example's C++
controller, cross-compiles the float controller and its C ABI as firmware would
(`bench.embedded_targets`: arm-none-eabi-g++ -Os, no exceptions or RTTI, separate sections,
--gc-sections, newlib nano) and reports what one cycle adds to a bare image: flash (.text,
.rodata, .data image) and RAM (.data, .bss: the controller's storage). Then the flagship
replays `--seconds` of its inputs recorded by `ib2c sim` in the two-rooms world on QEMU's
mps2-an386 under -icount, where SysTick counts instructions: the table gives instructions per
step and per behaviour (QEMU models no pipeline or wait states, so these are not cycles; a
Cortex-M4 runs about one instruction per cycle plus flash wait states and FPU latencies),
and the worst deviation of the float outputs from the interpreter's double outputs.

With avr-gcc and simavr installed, the same for an ATmega2560 at 16 MHz (`bench.avr_targets`:
avr-g++ 5.4 -Os, C++14 against the freestanding stand-ins): flash of the objects and the
controller's storage for every example that fits its 8 KB of RAM, and the flagship's first
200 recorded cycles (as many as its 256 KB of flash hold) in CPU cycles per step, counted
by Timer1.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from bench.avr_targets import (
    AVR_CLOCK,
    AVR_COMPILE,
    AVR_LEFT_OUT,
    AVR_NM,
    avr_objects,
    freestanding,
    have_avr,
    have_simavr,
    link_avr_replay,
    object_bytes,
    run_simavr,
)
from bench.embedded_targets import (
    controller_sizes,
    generate,
    have_arm,
    have_qemu,
    link_replay,
    run_qemu,
    storage_bytes,
)
from ib2c.cli.main import main as ib2c_main
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.resolve import build
from ib2c.runtime.trace_csv import read_inputs

ROOT = Path(__file__).resolve().parent.parent
FLAGSHIP = ROOT / "examples" / "05_flagship_explorer" / "network.yaml"
AVR_CYCLES = 200  # the flagship's 205 float inputs a cycle: 164 KB of flash


def _sizes(work: Path) -> None:
    print(f"{'example':<24} {'behaviours':>10} {'flash [B]':>10} {'RAM [B]':>8}")
    for network in sorted((ROOT / "examples").glob("*/network.yaml")):
        ir = build(network).ir
        assert ir is not None, network
        sizes = controller_sizes(ir, generate(ir, work / network.parent.name))
        print(f"{network.parent.name:<24} {len(ir.behaviours):>10} {sizes.flash:>10} "
              f"{sizes.ram:>8}")


def _recorded(work: Path, seconds: float) -> list[list[float]]:
    """The flagship's inputs recorded by ib2c sim in the two-rooms world."""
    ir = build(FLAGSHIP).ir
    assert ir is not None
    sim = work / "sim"
    code = ib2c_main(["sim", str(FLAGSHIP), "--world",
                      str(ROOT / "examples" / "worlds" / "two_rooms.yaml"), "--seconds",
                      str(seconds), "--no-plots", "-o", str(sim)])
    assert code == 0, code
    with open(sim / "inputs.csv", newline="") as stream:
        return read_inputs(stream, ir.input_columns(), "inputs.csv")


def _worst(ir, rows: list[list[float]], got: list[list[float]]) -> float:
    """The worst |float - double| / max(1, |double|) against the interpreter."""
    interpreter = Interpreter(ir)
    worst = 0.0
    count = len(ir.output_columns())
    for row, outputs in zip(rows, got, strict=True):
        interpreter.step_values(row)
        for want, have in zip(interpreter.row()[:count], outputs, strict=True):
            worst = max(worst, abs(have - want) / max(1.0, abs(want)))
    return worst


def _flagship(work: Path, rows: list[list[float]]) -> None:
    ir = build(FLAGSHIP).ir
    assert ir is not None
    replay = run_qemu(link_replay(ir, generate(ir, work / "flagship_replay"), rows))
    worst = _worst(ir, rows, replay.outputs)
    print(f"\nflagship on QEMU mps2-an386, {len(rows)} cycles: "
          f"{replay.instructions:.0f} instructions per step, "
          f"{replay.instructions / len(ir.behaviours):.0f} per behaviour "
          f"({len(ir.behaviours)} behaviours); worst |float - double| / max(1, |double|) "
          f"{worst:.2e}")


def _avr_sizes(work: Path) -> None:
    print(f"\n{'example on atmega2560':<24} {'behaviours':>10} {'objects [B]':>11} "
          f"{'storage [B]':>11}")
    for network in sorted((ROOT / "examples").glob("*/network.yaml")):
        if network.parent.name in AVR_LEFT_OUT:
            continue
        ir = build(network).ir
        assert ir is not None, network
        directory = generate(ir, work / f"avr_{network.parent.name}")
        flash = object_bytes(avr_objects(ir, directory))
        storage = storage_bytes(ir, directory, freestanding(directory), AVR_COMPILE, AVR_NM)
        print(f"{network.parent.name:<24} {len(ir.behaviours):>10} {flash:>11} {storage:>11}")


def _avr_flagship(work: Path, rows: list[list[float]]) -> None:
    ir = build(FLAGSHIP).ir
    assert ir is not None
    rows = rows[:AVR_CYCLES]
    replay = run_simavr(link_avr_replay(ir, generate(ir, work / "avr_replay"), rows))
    print(f"\nflagship on simavr atmega2560, {len(rows)} cycles: {replay.cycles:.0f} CPU cycles "
          f"per step ({replay.cycles / AVR_CLOCK * 1000:.1f} ms at {AVR_CLOCK / 1e6:.0f} MHz), "
          f"{replay.cycles / len(ir.behaviours):.0f} per behaviour; worst |float - double| / "
          f"max(1, |double|) {_worst(ir, rows, replay.outputs):.2e}")


def main(argv: list[str] | None = None) -> int:
    """Print the size table and the flagship's emulated run."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=6.0,
                        help="simulated time of the flagship's recorded inputs [s]")
    args = parser.parse_args(argv)
    if not have_arm() and not have_avr():
        print("neither arm-none-eabi-g++ with newlib's C++ headers (make setup) nor avr-g++ "
              "is installed")
        return 1
    with tempfile.TemporaryDirectory() as directory:
        work = Path(directory)
        rows = _recorded(work, args.seconds)
        if have_arm():
            _sizes(work)
            if have_qemu():
                _flagship(work, rows)
        if have_avr():
            _avr_sizes(work)
            if have_simavr():
                _avr_flagship(work, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
