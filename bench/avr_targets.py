"""Cross-build generated controllers for an 8-bit AVR (ATmega2560) and run them on simavr.

avr-gcc 5.4 with avr-libc has no libstdc++ and no C++17: the controller is built as C++14
against the stand-ins of `include/ib2c/freestanding` (on the include path with -I). avr-gcc's
double is a 32-bit float, so only `Controller<float>` is built (-DIB2C_NO_DOUBLE). The replay
main of `bench/embedded/avr_replay_main.c` reads the recorded inputs from flash (an assembly
table: AVR objects end at 32 KB) and prints the outputs' float bits on USART0, which simavr
writes to its stderr, with the CPU cycles of the steps counted by Timer1.
"""

from __future__ import annotations

import re
import shutil
import struct
import subprocess
from dataclasses import dataclass
from pathlib import Path

from bench.embedded_targets import HERE, cross_objects, replay_header, run, storage_bytes
from ib2c.designer.ir import NetworkIR

AVR_CXX = "avr-g++"
AVR_NM = "avr-nm"
AVR_MCU = "atmega2560"
AVR_CLOCK = 16_000_000  # [Hz], the Arduino Mega's crystal
AVR_FLAGS = (f"-mmcu={AVR_MCU}", "-Os", "-ffunction-sections", "-fdata-sections", "-Wall",
             "-Wextra", "-Wpedantic", "-Werror")
AVR_COMPILE = (AVR_CXX, *AVR_FLAGS, "-std=c++14", "-fno-exceptions", "-fno-rtti",
               "-fno-threadsafe-statics", "-DIB2C_NO_DOUBLE", "-DIB2C_WITH_FLOAT")
SIMAVR = "simavr"
AVR_RAM = 8192  # [bytes] of the ATmega2560
# The examples whose controllers hold maps, scans or particles far beyond AVR_RAM (and whose
# types pass the 32 KB avr-gcc allows an object; 08's planner also allocates).
AVR_LEFT_OUT = ("06_mapping_explorer", "07_scan_matching", "08_planned_explorer", "09_fastslam",
                "19_explorer")

# What a controller must not pull in on an AVR: the heap, operator new and exception support.
# (Double arithmetic is float arithmetic there, so the Cortex-M's double check has no meaning.)
_FORBIDDEN = re.compile(r"^(malloc|free|calloc|realloc|_Zn[wa].*|_Zd[la].*|__cxa_.*|"
                        r"__gxx_personality.*|_Unwind_.*|abort)$")
_COLOUR = re.compile(r"\x1b\[[0-9;]*m")


def have_avr() -> bool:
    """Tell whether avr-g++ and avr-libc are installed."""
    return shutil.which(AVR_CXX) is not None and Path("/usr/lib/avr/include/math.h").is_file()


def have_simavr() -> bool:
    """Tell whether the simavr AVR simulator is installed."""
    return shutil.which(SIMAVR) is not None


def freestanding(directory: Path) -> tuple[str, ...]:
    """The include flag of the standard-header stand-ins of a generated folder."""
    return (f"-I{directory / 'include' / 'ib2c' / 'freestanding'}",)


def avr_objects(ir: NetworkIR, directory: Path) -> list[Path]:
    """Compile the float controller and its C ABI of a generated folder for the ATmega2560."""
    return cross_objects(ir, directory, freestanding(directory), AVR_COMPILE)


def object_bytes(objects: list[Path]) -> int:
    """Flash of the objects before linking: .text and .data of each [bytes]."""
    lines = run(["avr-size", *map(str, objects)], "avr-size").splitlines()[1:]
    return sum(int(line.split()[0]) + int(line.split()[1]) for line in lines)


def undefined_symbols(objects: list[Path]) -> set[str]:
    """The symbols the AVR objects need from elsewhere."""
    text = run([AVR_NM, "-u", *map(str, objects)], "avr-nm")
    return {line.split()[-1] for line in text.splitlines() if line.strip().startswith("U ")}


def forbidden_symbols(names: set[str]) -> list[str]:
    """The names among `names` an AVR build must not use (heap, new, exceptions)."""
    return sorted(name for name in names if _FORBIDDEN.match(name))


def link_avr_replay(ir: NetworkIR, directory: Path, rows: list[list[float]]) -> Path:
    """The ATmega2560 image replaying `rows` through the float controller of a folder."""
    objects = avr_objects(ir, directory)
    storage = storage_bytes(ir, directory, freestanding(directory), AVR_COMPILE, AVR_NM)
    (directory / "replay_inputs.h").write_text(replay_header(ir, rows, storage, table=False))
    (directory / "replay_inputs.S").write_text(input_table(rows))
    for source in (HERE / "avr_replay_main.c", directory / "replay_inputs.S"):
        target = directory / f"{source.stem}.o"
        run(["avr-gcc", *AVR_FLAGS, "-std=gnu11", f"-I{directory}", "-c", str(source), "-o",
             str(target)], f"compiling {source.name}")
        objects.append(target)
    image = directory / "avr_replay.elf"
    run([AVR_CXX, f"-mmcu={AVR_MCU}", "-Wl,--gc-sections", *map(str, objects), "-lm", "-o",
         str(image)], f"linking {image.name}")
    return image


def input_table(rows: list[list[float]]) -> str:
    """replay_inputs.S: the float bits of `rows`, row after row, as `replay_inputs` in flash.

    In a .text section, after the code of the low 128 KB, the table may exceed 64 KB: the
    main reads it with far loads.
    """
    words = "\n".join("  .long " + ", ".join(f"0x{_bits(v):08x}" for v in row) for row in rows)
    return ('  .section .text.replay_inputs,"a",@progbits\n  .global replay_inputs\n'
            f"replay_inputs:\n{words}\n")


def _bits(value: float) -> int:
    """The bits of the float nearest `value` (NaN and infinities included)."""
    return struct.unpack("<I", struct.pack("<f", value))[0]


def link_avr_program(directory: Path, source: Path) -> Path:
    """An ATmega2560 image of one C++ source against the stand-ins of a generated folder.

    The source may include `avr_usart.h` (bench/embedded) to print its results.
    """
    target = source.with_suffix(".o")
    run([*AVR_COMPILE, *freestanding(directory), f"-I{directory / 'include'}", f"-I{HERE}",
         "-c", str(source), "-o", str(target)], f"compiling {source.name}")
    image = source.with_suffix(".elf")
    run([AVR_CXX, f"-mmcu={AVR_MCU}", "-Wl,--gc-sections", str(target), "-lm", "-o",
         str(image)], f"linking {image.name}")
    return image


@dataclass(frozen=True)
class AvrReplay:
    """What a replay image printed on the simulated ATmega2560."""

    outputs: list[list[float]]  # per cycle
    cycles: float  # CPU cycles per step


def simavr_lines(image: Path, timeout: float = 120.0) -> list[str]:
    """Run an image on simavr's ATmega2560 at AVR_CLOCK; the lines it wrote on USART0.

    simavr prints USART0's text to its stderr in colour, a line at a time with a '.' for the
    newline, and a line longer than its buffer in pieces of 256 characters without one.
    """
    result = subprocess.run([SIMAVR, "-m", AVR_MCU, "-f", str(AVR_CLOCK), str(image)],
                            capture_output=True, text=True, timeout=timeout,
                            stdin=subprocess.DEVNULL)
    if result.returncode != 0:
        raise AssertionError(f"{image.name} on simavr exited with {result.returncode}:\n"
                             f"{result.stdout[-2000:]}{result.stderr[-2000:]}")
    lines, pending = [], ""
    for piece in result.stderr.splitlines():
        pending += _COLOUR.sub("", piece)
        if pending.endswith("."):
            lines.append(pending[:-1].strip())
            pending = ""
    return [line for line in lines if line]


def float_words(line: str) -> list[float]:
    """The floats of a line of hexadecimal float bits."""
    return [struct.unpack(">f", bytes.fromhex(word))[0] for word in line.split()]


def run_simavr(image: Path, timeout: float = 120.0) -> AvrReplay:
    """Run a replay image on simavr; its outputs and CPU cycles per step."""
    lines = simavr_lines(image, timeout)
    if not lines or not lines[-1].startswith("cycles "):
        raise AssertionError(f"{image.name} on simavr ended without its cycles:\n"
                             + "\n".join(lines[-20:]))
    outputs = [float_words(line) for line in lines[:-1]]
    return AvrReplay(outputs, int(lines[-1].split()[1]) / max(len(outputs), 1))
