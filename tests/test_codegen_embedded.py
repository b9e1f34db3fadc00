"""The generated C++ controller on microcontrollers: cross-builds, symbols and emulated runs.

Cortex-M4F builds (`arm-none-eabi-g++` with newlib, as `make setup` installs them) of every
example compile warning-free and need no heap, operator new, exception support or double
arithmetic; a global controller is constant-initialised; the sources keep contraction off
and refuse -ffast-math; the flagship's float controller replays recorded simulation inputs on
QEMU's Cortex-M4F board and agrees with the interpreter within FLOAT_TOLERANCE. The float and
double C ABIs refuse null pointers, short or misaligned storage and unknown params (natively).
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from bench.embedded_targets import (
    ARM_CXX,
    ARM_CXX_FLAGS,
    ARM_FLAGS,
    cross_objects,
    defined_symbols,
    forbidden_symbols,
    generate,
    have_arm,
    have_qemu,
    link_replay,
    run,
    run_qemu,
    undefined_symbols,
)
from ib2c.cli.main import main
from ib2c.codegen.naming import cpp_file_base, sanitise
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.runtime.trace_csv import read_inputs
from tests.test_codegen_support import ROOT, compile_cpp_dir, controller_sources, load_ir

EXAMPLES = sorted(p.parent.name for p in (ROOT / "examples").glob("*/network.yaml"))
FLAGSHIP = ROOT / "examples" / "05_flagship_explorer" / "network.yaml"
FLOAT_TOLERANCE = 1e-4
"""|float output - interpreter's double output| <= FLOAT_TOLERANCE * max(1, |double output|):
single precision carries 24 bits (6e-8 relative a rounding); 300 cycles of the flagship's
odometry and filters stay below 2e-6 relative (measured), the bound leaves a factor of 50."""

needs_arm = pytest.mark.skipif(not have_arm(), reason="arm-none-eabi-g++ with newlib's C++ "
                               "headers not installed (make setup installs them)")


@needs_arm
@pytest.mark.parametrize("example", EXAMPLES)
def test_every_example_cross_compiles_warning_free_without_heap_or_double(example, tmp_path):
    ir = load_ir(ROOT / "examples" / example / "network.yaml")
    objects = cross_objects(ir, generate(ir, tmp_path))
    assert objects
    assert forbidden_symbols(undefined_symbols(objects)) == []


@needs_arm
def test_monitors_in_a_float_build_need_no_double(tmp_path):
    ir = load_ir(FLAGSHIP)
    objects = cross_objects(ir, generate(ir, tmp_path, monitors=True))
    assert forbidden_symbols(undefined_symbols(objects)) == []


@needs_arm
def test_the_symbol_check_sees_the_double_c_abi(tmp_path):
    # the heap handle and double params of NETWORK_c.cpp are what float builds leave out
    ir = load_ir(FLAGSHIP)
    directory = generate(ir, tmp_path)
    source = directory / f"{cpp_file_base(ir.name)}_c.cpp"
    target = tmp_path / "double_abi.o"
    run([ARM_CXX, *ARM_FLAGS, "-std=c++17", "-fno-exceptions", "-fno-rtti",
         "-Wno-double-promotion", f"-I{directory}", f"-I{directory / 'include'}", "-c",
         str(source), "-o", str(target)], "the double C ABI")
    found = forbidden_symbols(undefined_symbols([target]))
    assert any(name.startswith("_Znw") for name in found), found


def _compile_arm(directory: Path, source: Path, extra: tuple[str, ...] = ()
                 ) -> subprocess.CompletedProcess:
    return subprocess.run([ARM_CXX, *ARM_FLAGS, *ARM_CXX_FLAGS, *extra, f"-I{directory}",
                           f"-I{directory / 'include'}", "-c", str(source), "-o",
                           str(source.with_suffix(".o"))], capture_output=True, text=True)


@needs_arm
def test_a_global_controller_is_constant_initialised(tmp_path):
    ir = load_ir(FLAGSHIP)
    directory = generate(ir, tmp_path)
    program = directory / "global_controller.cpp"
    namespace = sanitise(ir.name)
    program.write_text(f'#include "{cpp_file_base(ir.name)}.hpp"\n'
                       f"{namespace}::Controller<float> controller;\n")
    assert _compile_arm(directory, program).returncode == 0
    text = run(["arm-none-eabi-nm", str(program.with_suffix(".o"))], "nm")
    symbols = {line.split()[-1]: line.split()[-2] for line in text.splitlines()}
    assert not [name for name in symbols if name.startswith("_GLOBAL__sub_I")]
    # params with nonzero initial values put the object in .data, not .bss
    assert any(p.value != 0.0 for p in ir.params)
    assert symbols["controller"] == "D"


@needs_arm
def test_fast_math_is_refused(tmp_path):
    ir = load_ir(FLAGSHIP)
    directory = generate(ir, tmp_path)
    result = _compile_arm(directory, directory / f"{cpp_file_base(ir.name)}.cpp",
                          ("-ffast-math",))
    assert result.returncode != 0 and "-ffast-math" in result.stderr


_FUSED = re.compile(r"\bv(fma|fms|fnma|fnms)\.f32\b")


def _fused_operations(directory: Path, source: Path) -> int:
    result = _compile_arm(directory, source, ("-ffp-contract=fast",))
    assert result.returncode == 0, result.stderr
    text = run(["arm-none-eabi-objdump", "-d", str(source.with_suffix(".o"))], "objdump")
    return len(_FUSED.findall(text))


@needs_arm
def test_the_sources_turn_contraction_off_themselves(tmp_path):
    ir = load_ir(FLAGSHIP)
    directory = generate(ir, tmp_path)
    part = directory / f"{cpp_file_base(ir.name)}_part0.cpp"
    assert _fused_operations(directory, part) == 0
    # the same unit without the pragma block: GCC fuses multiply-adds on a Cortex-M4F
    text = part.read_text()
    stripped = re.sub(r"#if defined\(__clang__\)\n#pragma.*?#endif\n", "", text, flags=re.S)
    assert stripped != text
    bare = directory / "part0_without_pragma.cpp"
    bare.write_text(stripped)
    assert _fused_operations(directory, bare) > 0


@pytest.fixture(scope="module")
def recorded_inputs(tmp_path_factory) -> list[list[float]]:
    """300 cycles (6 s) of the flagship's inputs in the two-rooms world, recorded by ib2c sim."""
    out = tmp_path_factory.mktemp("flagship_sim")
    assert main(["sim", str(FLAGSHIP), "--world", str(ROOT / "examples/worlds/two_rooms.yaml"),
                 "--seconds", "6", "--no-plots", "-o", str(out)]) == 0
    ir = load_ir(FLAGSHIP)
    with open(out / "inputs.csv", newline="") as stream:
        return read_inputs(stream, ir.input_columns(), "inputs.csv")


def _assert_close(ir, rows: list[list[float]], got: list[list[float]]) -> None:
    interpreter = Interpreter(ir)
    count = len(ir.output_columns())
    assert len(got) == len(rows)
    for cycle, (row, outputs) in enumerate(zip(rows, got, strict=True)):
        interpreter.step_values(row)
        expected = interpreter.row()[:count]
        for name, want, have in zip(ir.output_columns(), expected, outputs, strict=True):
            assert abs(have - want) <= FLOAT_TOLERANCE * max(1.0, abs(want)), (cycle, name)


@needs_arm
@pytest.mark.skipif(not have_qemu(), reason="qemu-system-arm not installed (make setup "
                    "installs it)")
def test_the_flagship_float_controller_on_an_emulated_cortex_m4(recorded_inputs, tmp_path):
    ir = load_ir(FLAGSHIP)
    image = link_replay(ir, generate(ir, tmp_path), recorded_inputs)
    assert forbidden_symbols(defined_symbols(image)) == []
    replay = run_qemu(image)
    got = replay.outputs
    assert replay.instructions > 0
    _assert_close(ir, recorded_inputs, got)
    # single precision indeed: some output differs from the double result
    interpreter = Interpreter(ir)
    exact = []
    for row in recorded_inputs:
        interpreter.step_values(row)
        exact.append(interpreter.row()[:len(ir.output_columns())])
    assert got != exact


_ABI_CHECKS = r"""
#include <cstdint>
#include <cstdio>
#include "BASE_c.h"

#define CHECK(condition) \
  if (!(condition)) { std::printf("failed: %s\n", #condition); return 1; }

alignas(8) static unsigned char storage[1 << 16];

int main() {
  const std::size_t size = PREFIX_f_storage_size();
  CHECK(size > 0 && size <= sizeof storage);
  CHECK(PREFIX_f_init(nullptr, size) == nullptr);
  CHECK(PREFIX_f_init(storage, size - 1) == nullptr);
  CHECK(PREFIX_f_init(storage + 1, size) == nullptr);
  void* controller = PREFIX_f_init(storage, size);
  CHECK(controller == storage);
  float inputs[PREFIX_INPUTS + 1] = {}, outputs[PREFIX_OUTPUTS + 1] = {};
  CHECK(PREFIX_f_step(nullptr, inputs, PREFIX_INPUTS, outputs, PREFIX_OUTPUTS) == -1);
  CHECK(PREFIX_f_step(controller, nullptr, PREFIX_INPUTS, outputs, PREFIX_OUTPUTS) == -1);
  CHECK(PREFIX_f_step(controller, inputs, PREFIX_INPUTS + 1, outputs, PREFIX_OUTPUTS) == -1);
  CHECK(PREFIX_f_step(controller, inputs, PREFIX_INPUTS, outputs, PREFIX_OUTPUTS) == 0);
  CHECK(PREFIX_f_cycle(controller) == 1);
  float value = 0.0f;
  CHECK(PREFIX_f_set_param_at(controller, PREFIX_params, 1.0f) == -1);
  CHECK(PREFIX_f_set_param_at(controller, -1, 1.0f) == -1);
  CHECK(PREFIX_f_get_param_at(controller, 0, nullptr) == -1);
  CHECK(PREFIX_f_set_param_at(controller, PREFIX_params - 1, 0.375f) == 0);
  CHECK(PREFIX_f_get_param_at(controller, PREFIX_params - 1, &value) == 0 && value == 0.375f);
  CHECK(PREFIX_f_set_period(controller, 0.0f) == -1);
  CHECK(PREFIX_f_set_period(nullptr, 0.01f) == -1);
  CHECK(PREFIX_f_cycle(nullptr) == 0);
  PREFIX_f_reset(nullptr);
  PREFIX_f_reset(controller);
  CHECK(PREFIX_f_cycle(controller) == 0);

  double in[PREFIX_INPUTS + 1] = {}, out[PREFIX_OUTPUTS + 1] = {}, got = 0.0;
  CHECK(PREFIX_step(nullptr, in, PREFIX_INPUTS, out, PREFIX_OUTPUTS) == -1);
  CHECK(PREFIX_step_io(nullptr, nullptr, nullptr) == -1);
  CHECK(PREFIX_row(nullptr, out, 0) == -1);
  CHECK(PREFIX_get_signals(nullptr, out, 0) == -1);
  CHECK(PREFIX_set_param(nullptr, PREFIX_param_key(0), 1.0) == -1);
  CHECK(PREFIX_get_param(nullptr, PREFIX_param_key(0), &got) == -1);
  PREFIX_reset(nullptr);
  void* handle = PREFIX_create();
  CHECK(PREFIX_set_param(handle, nullptr, 1.0) == -1);
  CHECK(PREFIX_set_param(handle, "no such param", 1.0) == -1);
  CHECK(PREFIX_param_key(PREFIX_params) == nullptr);
  CHECK(PREFIX_set_param_at(handle, PREFIX_params - 1, 0.625) == 0);
  CHECK(PREFIX_get_param(handle, PREFIX_param_key(PREFIX_params - 1), &got) == 0 &&
        got == 0.625);
  CHECK(PREFIX_get_param(handle, PREFIX_param_key(0), nullptr) == -1);
  PREFIX_destroy(handle);
  std::printf("ok\n");
  return 0;
}
"""


def test_the_c_abis_refuse_null_short_storage_and_unknown_params(tmp_path):
    ir = load_ir(FLAGSHIP)
    directory = generate(ir, tmp_path)
    prefix = f"ib2c_{sanitise(ir.name)}"
    text = (_ABI_CHECKS.replace("BASE", cpp_file_base(ir.name))
            .replace("PREFIX_INPUTS", str(len(ir.input_columns())))
            .replace("PREFIX_OUTPUTS", str(len(ir.output_columns())))
            .replace("PREFIX", prefix))
    (directory / "abi_checks.cpp").write_text(text)
    sources = (*controller_sources(ir), f"{cpp_file_base(ir.name)}_float_c.cpp",
               "abi_checks.cpp")
    program = compile_cpp_dir(directory, sources, "abi_checks", ("-O1", "-DIB2C_WITH_FLOAT"))
    result = subprocess.run([str(program)], capture_output=True, text=True, timeout=30)
    assert result.returncode == 0 and result.stdout == "ok\n", result.stdout
