"""Cross-build generated controllers for microcontrollers and run them on emulated chips.

A Cortex-M4F (`arm-none-eabi-g++`, newlib) in QEMU's `mps2-an386` board: the float
controller and its C ABI (`NETWORK_float_c.cpp`) are compiled as firmware would compile them
(-Os, no exceptions or RTTI, separate sections), linked with the bare startup code of
`bench/embedded/` (no C library start-up, no static constructors) and a main that replays
recorded inputs and prints every output's float bits through semihosting. `forbidden_symbols`
names what a float build must not pull in: the heap, operator new, exceptions and double
arithmetic (the soft-double helpers `__aeabi_d*` and libm's double functions).
"""

from __future__ import annotations

import re
import shutil
import struct
import subprocess
from dataclasses import dataclass
from pathlib import Path

from ib2c.codegen.naming import cpp_file_base, sanitise
from ib2c.codegen.writer import render, write
from ib2c.designer.ir import NetworkIR

HERE = Path(__file__).resolve().parent / "embedded"
ARM_CXX = "arm-none-eabi-g++"
ARM_CPU = ("-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16")
ARM_FLAGS = (*ARM_CPU, "-Os", "-ffunction-sections", "-fdata-sections", "-Wall", "-Wextra",
             "-Wpedantic", "-Werror", "-Wdouble-promotion")
ARM_CXX_FLAGS = ("-std=c++17", "-fno-exceptions", "-fno-rtti", "-DIB2C_NO_DOUBLE",
                 "-DIB2C_WITH_FLOAT")
ARM_COMPILE = (ARM_CXX, *ARM_FLAGS, *ARM_CXX_FLAGS)
ARM_NM = "arm-none-eabi-nm"
QEMU = "qemu-system-arm"

# The C library's double functions a controller could call (their float versions end in f).
_DOUBLE_LIBM = ("sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sqrt", "exp", "log",
                "pow", "hypot", "fabs", "floor", "ceil", "fmod", "round", "trunc", "copysign")
_FORBIDDEN = re.compile(r"^(malloc|free|calloc|realloc|_malloc_r|_free_r|_Zn[wa].*|_Zd[la].*|"
                        r"__cxa_.*|__gxx_personality.*|_Unwind_.*|abort|__aeabi_d.*|__aeabi_[fi]2d|"
                        + "|".join(_DOUBLE_LIBM) + r")$")


def have_arm() -> bool:
    """Tell whether the Cortex-M cross compiler with newlib's C++ headers is installed."""
    return shutil.which(ARM_CXX) is not None and Path("/usr/include/newlib/c++").is_dir()


def have_qemu() -> bool:
    """Tell whether QEMU's Arm system emulator is installed."""
    return shutil.which(QEMU) is not None


def generate(ir: NetworkIR, directory: Path, monitors: bool = False) -> Path:
    """Write the C++ controller of `ir` into `directory`; return it."""
    write(render(ir, "cpp", monitors=monitors), directory)
    return directory


def run(command: list[str], what: str) -> str:
    """Run a tool; its stdout, or AssertionError with its stderr."""
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError(f"{what} failed ({result.returncode}):\n{' '.join(command)}\n"
                             f"{result.stderr[:4000]}{result.stdout[:2000]}")
    return result.stdout


def cross_objects(ir: NetworkIR, directory: Path, extra: tuple[str, ...] = (),
                  command: tuple[str, ...] = ARM_COMPILE) -> list[Path]:
    """Compile the float controller and its C ABI of a generated folder; the object files.

    `command` is the compiler and its flags (the Cortex-M4F's unless given), `extra` more flags.
    """
    base = cpp_file_base(ir.name)
    sources = sorted(p for p in directory.glob(f"{base}*.cpp") if p.name != f"{base}_c.cpp")
    objects = []
    for source in sources:
        target = source.with_suffix(".o")
        run([*command, *extra, f"-I{directory}", f"-I{directory / 'include'}", "-c",
             str(source), "-o", str(target)], f"cross-compiling {source.name}")
        objects.append(target)
    return objects


def undefined_symbols(objects: list[Path]) -> set[str]:
    """The symbols the objects need from elsewhere."""
    text = run(["arm-none-eabi-nm", "-u", *map(str, objects)], "nm")
    return {line.split()[-1] for line in text.splitlines() if line.strip().startswith("U ")}


def defined_symbols(image: Path) -> dict[str, str]:
    """Every symbol of a linked image and its nm type letter."""
    text = run(["arm-none-eabi-nm", str(image)], "nm")
    return {parts[-1]: parts[-2] for parts in map(str.split, text.splitlines()) if len(parts) >= 2}


def forbidden_symbols(names: set[str] | dict[str, str]) -> list[str]:
    """The names among `names` a float build must not use (heap, new, exceptions, double)."""
    return sorted(name for name in names if _FORBIDDEN.match(name))


@dataclass(frozen=True)
class Sizes:
    """What a controller adds to a linked image [bytes]."""

    flash: int  # .text, .rodata and the .data image
    ram: int  # .data and .bss, the controller's storage included


def section_sizes(image: Path) -> tuple[int, int, int]:
    """(text, data, bss) of a linked image [bytes]."""
    lines = run(["arm-none-eabi-size", str(image)], "size").splitlines()
    text, data, bss = (int(v) for v in lines[1].split()[:3])
    return text, data, bss


def storage_bytes(ir: NetworkIR, directory: Path, extra: tuple[str, ...] = (),
                  command: tuple[str, ...] = ARM_COMPILE, nm: str = ARM_NM) -> int:
    """sizeof(Controller<float>) on the target [bytes], read from a probe's symbol size.

    `command` and `extra` as for `cross_objects`; `nm` is the target's nm.
    """
    probe = directory / "storage_probe.cpp"
    probe.write_text(f'#include "{cpp_file_base(ir.name)}.hpp"\n'
                     f"extern char ib2c_probe[sizeof({_namespace(ir)}::Controller<float>)];\n"
                     f"char ib2c_probe[sizeof({_namespace(ir)}::Controller<float>)];\n")
    target = probe.with_suffix(".o")
    run([*command, *extra, f"-I{directory}", f"-I{directory / 'include'}", "-c", str(probe),
         "-o", str(target)], "the storage probe")
    text = run([nm, "-S", str(target)], "nm")
    for line in text.splitlines():
        if line.endswith(" ib2c_probe"):
            return int(line.split()[1], 16)
    raise AssertionError(f"no ib2c_probe in {target}")


def _namespace(ir: NetworkIR) -> str:
    from ib2c.codegen.naming import RESERVED

    base = sanitise(ir.name)
    return base + "_" if base in RESERVED else base


def replay_header(ir: NetworkIR, rows: list[list[float]], storage: int,
                  table: bool = True) -> str:
    """replay_inputs.h: the controller's C header, F(name), the sizes and the inputs.

    Without `table` the inputs are left out (an AVR image keeps them in an assembly file).
    """
    prefix = f"ib2c_{sanitise(ir.name)}"
    cells = ",\n".join("{" + ", ".join(float_literal(v) for v in row) + "}" for row in rows)
    return (f'#include "{cpp_file_base(ir.name)}_c.h"\n'
            f"#define F(name) {prefix}_f_##name\n"
            f"#define N_CYCLES {len(rows)}u\n#define N_INPUTS {len(ir.input_columns())}u\n"
            f"#define N_OUTPUTS {len(ir.output_columns())}u\n"
            f"#define STORAGE_WORDS {(storage + 7) // 8}u\n"
            + (f"static const float kInputs[N_CYCLES][N_INPUTS > 0 ? N_INPUTS : 1] = {{\n"
               f"{cells}}};\n" if table else ""))


def float_literal(value: float) -> str:
    """A C float literal of the float nearest `value` (exact: hexadecimal)."""
    if value != value:
        return "__builtin_nanf(\"\")"
    if value in (float("inf"), float("-inf")):
        return ("" if value > 0 else "-") + "__builtin_inff()"
    single = struct.unpack("<f", struct.pack("<f", value))[0]
    return f"{single.hex()}f"


def link_image(ir: NetworkIR, directory: Path, rows: list[list[float]], main: str,
               name: str, defines: tuple[str, ...] = ()) -> Path:
    """A QEMU image of the float controller of a generated folder with a main of HERE.

    `rows` become kInputs of replay_inputs.h; `defines` are passed to the C files.
    """
    objects = [] if "-DBASELINE" in defines else cross_objects(ir, directory)
    (directory / "replay_inputs.h").write_text(replay_header(ir, rows,
                                                             storage_bytes(ir, directory)))
    c_flags = (*ARM_FLAGS, "-std=c11", f"-I{directory}", *defines)
    for source in ("cortex_m_startup.c", main):
        target = directory / f"{name}_{source.replace('.c', '.o')}"
        run(["arm-none-eabi-gcc", *c_flags, "-c", str(HERE / source), "-o", str(target)],
            f"compiling {source}")
        objects.append(target)
    image = directory / f"{name}.elf"
    # nosys: stubs for the system calls of newlib's heap, which only 08's planner reaches
    run([ARM_CXX, *ARM_CPU, "-nostartfiles", "--specs=nano.specs", "--specs=nosys.specs",
         "-Wl,--gc-sections",
         f"-T{HERE / 'mps2_an386.ld'}", *map(str, objects), "-lm", "-o", str(image)],
        f"linking {image.name}")
    return image


def link_replay(ir: NetworkIR, directory: Path, rows: list[list[float]]) -> Path:
    """The QEMU image replaying `rows` through the float controller of a generated folder."""
    return link_image(ir, directory, rows, "replay_main.c", "replay")


def controller_sizes(ir: NetworkIR, directory: Path) -> Sizes:
    """Flash and RAM one cycle of the float controller adds to a bare image [bytes]."""
    rows = [[0.0] * len(ir.input_columns())]
    full = section_sizes(link_image(ir, directory, rows, "size_main.c", "size"))
    bare = section_sizes(link_image(ir, directory, rows, "size_main.c", "baseline",
                                    ("-DBASELINE",)))
    # the one row of inputs is in both images' .rodata only when used: count it out
    inputs = 4 * max(len(ir.input_columns()), 1)
    return Sizes(flash=full[0] + full[1] - bare[0] - bare[1] - inputs,
                 ram=full[1] + full[2] - bare[1] - bare[2])


@dataclass(frozen=True)
class Replay:
    """What a replay image printed on the emulated chip."""

    outputs: list[list[float]]  # per cycle
    instructions: float  # per step, from SysTick under -icount against the calibration loop


CALIBRATION_INSTRUCTIONS = 2 * 100000  # replay_main.c's loop: subs and bne per turn


def run_qemu(image: Path, timeout: float = 60.0) -> Replay:
    """Run an image on the emulated Cortex-M4F; its outputs and instructions per step.

    QEMU writes the semihosting console to its stderr. With -icount every instruction takes
    the same virtual time, so SysTick counts instructions (QEMU models no pipeline: these
    are not a Cortex-M4's cycles).
    """
    result = subprocess.run([QEMU, "-machine", "mps2-an386", "-nographic", "-monitor", "none",
                             "-icount", "shift=0", "-semihosting-config",
                             "enable=on,target=native", "-kernel", str(image)],
                            capture_output=True, text=True, timeout=timeout,
                            stdin=subprocess.DEVNULL)
    if result.returncode != 0:
        raise AssertionError(f"{image.name} on QEMU exited with {result.returncode}:\n"
                             f"{result.stdout[-2000:]}{result.stderr[-2000:]}")
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert lines and lines[-1].startswith("ticks "), lines[-1:]
    step_ticks, loop_ticks = (int(v) for v in lines[-1].split()[1:])
    outputs = [[struct.unpack(">f", bytes.fromhex(word))[0] for word in line.split()]
               for line in lines[:-1]]
    per_tick = CALIBRATION_INSTRUCTIONS / max(loop_ticks, 1)
    return Replay(outputs, step_ticks * per_tick / max(len(outputs), 1))
