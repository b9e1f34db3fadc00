"""Code generation: hostile names, determinism, golden files, builds, monitors and CLI errors.

Golden files live in `tests/golden/`; after an intended change of the generated code run
`IB2C_UPDATE_GOLDEN=1 .venv/bin/pytest -q tests/test_codegen.py` to rewrite them.
"""

from __future__ import annotations

import dataclasses
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from ib2c.cli.main import main as cli_main
from ib2c.codegen.cpp_target import ABI_VERSION
from ib2c.codegen.naming import Namer, sanitise
from ib2c.codegen.writer import CodegenError, render
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.execution.monitors import Monitor
from tests.cpp_support import compiler, have_compiler
from tests.test_codegen_support import (
    FIXTURES,
    ROOT,
    CppController,
    close,
    compile_cpp_dir,
    controller_sources,
    generated_dir,
    load_ir,
    load_python,
    same_bits,
)

GOLDEN = ROOT / "tests" / "golden"
needs_cxx = pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")

HOSTILE = """\
ib2c: 1
network: class
inputs:
  float: {range: [-2, 2]}
  return: {kind: activity}
  version: {range: [0, 5]}
params:
  double: 0.5
behaviours:
  int:
    stimulation: return
    inputs: {new: float}
    params: {delete: 2}
    outputs: {u: "clamp(new * delete, -1, 1)"}
    rating: "ramp(new, 0, double)"
    activity: "iota * rating"
  step:
    stimulation: 1
    inhibition: [int]
    inputs: {self: float, this: {from: std.u, delay: 1}}
    outputs: {u: "self - this"}
    rating: "min(abs(self), 1)"
    activity: "iota * rating"
    derived: {T: "activity * 0.5"}
    state: {signals: {init: 0.25, next: "signals + 0.5 * (self - signals)"}}
  std:
    fusion: weighted_sum
    channels: [int, step.derived.T]
    fuse: [u]
    stimulation: 1
  a__b:
    stimulation: 1
    outputs: {u: 1}
    rating: 0
    activity: iota
  a_b:
    stimulation: a__b
    outputs: {u: 2}
    rating: 0
    activity: iota
  cycle:
    skill: behaviour.stop_at_distance
    stimulation: 1
    inputs: {distance: version}
    params: {d_stop: 0.3, d_slow: 1.0}
  inputs:
    skill: behaviour.turn_to_bearing
    stimulation: cycle
    inputs: {bearing: float}
  Controller:
    fusion: maximum
    channels: [std, a__b, a_b]
    fuse: [u]
    stimulation: 1
outputs:
  int: {from: Controller.u}
  Signals: {from: std.u}
  self: {from: inputs.omega}
"""


def _hostile(tmp_path: Path):
    path = tmp_path / "class.yaml"
    path.write_text(HOSTILE)
    return load_ir(path)


def test_namer_avoids_reserved_words_and_collisions() -> None:
    namer = Namer()
    names = [namer.name(k) for k in ("class", "int", "step", "std", "T", "a__b", "a_b", "a.b",
                                     "_x", "not")]
    assert names == ["class_", "int_", "step_", "std_", "T_", "a_b", "a_b_2", "a_b_3", "x",
                     "not_"]
    assert len(set(names)) == len(names)
    assert all("__" not in n and not n.startswith("_") for n in names)
    assert sanitise("9lives") == "v9lives"


def test_hostile_names_generate_valid_python_that_agrees(tmp_path) -> None:
    ir = _hostile(tmp_path)
    module = load_python(ir)
    interpreter = Interpreter(ir)
    controller = module.Controller()
    for k in range(40):
        values = [(-2.0 + 0.1 * k), (k % 5) / 4.0, 0.125 * k]
        interpreter.step_values(values)
        controller.step_values(values)
        assert all(same_bits(a, b) for a, b in zip(interpreter.row(), controller.row(),
                                                   strict=True))
    assert set(controller.outputs) == {"int", "Signals", "self"}
    assert controller.signals["step"]["derived.T"] == interpreter.signals["step"]["derived.T"]


@needs_cxx
def test_hostile_names_compile_warning_free_and_agree(tmp_path) -> None:
    ir = _hostile(tmp_path)
    directory = generated_dir(ir, "cpp")
    compile_cpp_dir(directory, (*controller_sources(ir), "main.cpp"), "main", ("-O0",))
    cpp = CppController(ir)
    interpreter = Interpreter(ir)
    for k in range(40):
        values = [(-2.0 + 0.1 * k), (k % 5) / 4.0, 0.125 * k]
        interpreter.step_values(values)
        cpp.step_values(values)
        assert all(close(a, b) for a, b in zip(interpreter.row(), cpp.row(), strict=True))
    cpp.close()


_NAMED_OUTPUTS = """ib2c: 1
network: named_outputs
dt: 0.02
inputs:
  x: {range: [-1, 1]}
behaviours:
  pass:
    stimulation: 1
    inputs: {u: x}
    outputs: {y: u}
    rating: 0
    activity: iota
outputs:
  restrict: {from: pass.y}
  a__b: {from: pass.y}
  a_b: {from: pass.y}
  speed: {from: pass.y}
  x: {from: pass.y}
"""


def _output_members(directory: Path, ir) -> tuple[list[str], list[str]]:
    """The members of the C++ `Outputs` struct and of the C ABI's outputs struct, in order."""
    header = (directory / f"{ir.name}.hpp").read_text()
    cpp = header.split("struct Outputs {", 1)[1].split("};", 1)[0]
    c = (directory / f"{ir.name}_c.h").read_text()
    c = c.split(f"typedef struct ib2c_{ir.name}_outputs {{", 1)[1].split("}", 1)[0]
    return (re.findall(r"^\s*T (\w+)", cpp, re.M), re.findall(r"^\s*double (\w+)", c, re.M))


def test_output_members_keep_the_yaml_names(tmp_path) -> None:
    # an output is named as in the YAML: escaped only where a target reserves the word
    # (C's restrict too, for the C header) or two names sanitise alike; an input's name does
    # not clash with an output's (they are members of different structs)
    path = tmp_path / "named_outputs.yaml"
    path.write_text(_NAMED_OUTPUTS)
    ir = load_ir(path)
    directory = generated_dir(ir, "cpp")
    expected = ["restrict_", "a_b", "a_b_2", "speed", "x"]
    assert _output_members(directory, ir) == (expected, expected)
    assert _output_members(generated_dir(_hostile(tmp_path), "cpp"), _hostile(tmp_path)) == (
        ["int_", "Signals_", "self_"], ["int_", "Signals_", "self_"])
    if shutil.which("gcc") is not None:
        program = tmp_path / "use.c"
        program.write_text('#include "named_outputs_c.h"\n'
                           "int main(void) { ib2c_named_outputs_outputs out;\n"
                           "  out.restrict_ = out.a_b_2 = out.x = 1.0;\n"
                           f"  return ib2c_named_outputs_abi_version() == {ABI_VERSION}; }}\n")
        result = subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror",
                                 "-fsyntax-only", f"-I{directory}", str(program)],
                                capture_output=True, text=True)
        assert result.returncode == 0, result.stderr


def test_the_header_refuses_a_runtime_of_another_abi(tmp_path) -> None:
    ir = load_ir(FIXTURES / "turn_and_stop.yaml")
    directory = generated_dir(ir, "cpp")
    abi = (directory / "include" / "ib2c" / "abi.hpp").read_text()
    version = int(re.search(r"#define IB2C_ABI_VERSION (\d+)", abi).group(1))
    assert version == ABI_VERSION
    if not have_compiler():
        return
    older = tmp_path / "older" / "ib2c"
    older.mkdir(parents=True)
    (older / "abi.hpp").write_text(abi.replace(f"VERSION {version}", f"VERSION {version - 1}"))
    for include, refused in ((directory / "include", False), (older.parent, True)):
        result = subprocess.run([compiler(), "-std=c++17", "-fsyntax-only", f"-I{include}",
                                 f"-I{directory / 'include'}", f"-I{directory}",
                                 str(directory / f"{ir.name}.cpp")], capture_output=True,
                                text=True)
        assert (result.returncode != 0) == refused, result.stderr
        assert (f"runtime ABI {ABI_VERSION}" in result.stderr) == refused


_RENDER = """
import sys
from ib2c.codegen.writer import render
from ib2c.designer.resolve import build
ir = build(sys.argv[1]).ir
for lang in ("python", "cpp"):
    for monitors in (False, True):
        for name, text in sorted(render(ir, lang, monitors=monitors).items()):
            sys.stdout.write(f"=== {lang} {monitors} {name}\\n{text}")
"""


def test_output_is_byte_identical_across_hash_seeds(tmp_path) -> None:
    from tests.network_generator import write_network

    path = write_network(tmp_path, 20, 7, groups=True)
    outputs = set()
    for seed in ("0", "1", "12345"):
        env = {**os.environ, "PYTHONHASHSEED": seed}
        result = subprocess.run([sys.executable, "-c", _RENDER, str(path)], capture_output=True,
                                env=env, cwd=ROOT, check=True)
        outputs.add(result.stdout)
    assert len(outputs) == 1
    text = outputs.pop().decode()
    assert "sha256" in text and "Generated by ib2c" in text
    assert "20" + "2" not in text.split("\n", 1)[0].replace("ib2c 0", "")  # no date stamp


def _golden_cases() -> list[tuple[str, str, bool]]:
    return [("turn_and_stop.yaml", "python", False), ("turn_and_stop.yaml", "cpp", False),
            ("grouped_drive.yaml", "python", True), ("priority_arbitration.yaml", "cpp", True)]


@pytest.mark.parametrize(("fixture", "language", "monitors"), _golden_cases())
def test_golden_files(fixture: str, language: str, monitors: bool) -> None:
    ir = load_ir(FIXTURES / fixture)
    files = {name: text for name, text in render(ir, language, monitors=monitors).items()
             if not name.startswith("include/")}
    folder = GOLDEN / f"{ir.name}-{language}{'-monitors' if monitors else ''}"
    if os.environ.get("IB2C_UPDATE_GOLDEN"):
        shutil.rmtree(folder, ignore_errors=True)
        for name, text in files.items():
            (folder / name).parent.mkdir(parents=True, exist_ok=True)
            (folder / name).write_text(text, encoding="utf-8")
    stored = {p.relative_to(folder).as_posix(): p.read_text(encoding="utf-8")
              for p in sorted(folder.rglob("*")) if p.is_file()} if folder.exists() else {}
    hint = ("generated code differs from tests/golden; if intended, run "
            "`IB2C_UPDATE_GOLDEN=1 .venv/bin/pytest -q tests/test_codegen.py`")
    assert stored == files, hint


def test_skill_without_cpp_counterpart_is_an_error(monkeypatch, tmp_path, capsys) -> None:
    from ib2c.library.behaviours.reactive import StopAtDistance

    path = tmp_path / "skilled.yaml"
    path.write_text("ib2c: 1\nnetwork: skilled\ninputs:\n  d: {range: [0, 4], unit: m}\n"
                    "behaviours:\n  stop:\n    skill: behaviour.stop_at_distance\n"
                    "    stimulation: 1\n    inputs: {distance: d}\n"
                    "outputs:\n  v: {from: stop.v}\n")
    assert "ramp<T>(in.d, p.stop_d_slow" in render(load_ir(path), "cpp")["skilled_part0.cpp"]
    # Without a C++ class, a skill that declares its formulas still generates (inline) ...
    plain = dataclasses.replace(StopAtDistance.signature, cpp_class=None, cpp_header=None)
    monkeypatch.setattr(StopAtDistance, "signature", plain)
    assert "ramp" in render(load_ir(path), "cpp")["skilled_part0.cpp"]
    # ... and one that does not is an error for C++ only.
    monkeypatch.setattr(StopAtDistance, "signature", dataclasses.replace(plain, transfer=()))
    with pytest.raises(CodegenError, match="behaviour.stop_at_distance"):
        render(load_ir(path), "cpp")
    code = cli_main(["generate", str(path), "--lang", "cpp", "-o", str(tmp_path / "out")])
    assert code == 1
    assert "behaviour.stop_at_distance" in capsys.readouterr().err
    assert cli_main(["generate", str(path), "--lang", "python", "-o", str(tmp_path / "py")]) == 0
    assert (tmp_path / "py" / "skilled.py").is_file()


def test_python_module_runs_as_a_script(tmp_path) -> None:
    ir = load_ir(FIXTURES / "turn_and_stop.yaml")
    directory = generated_dir(ir, "python")
    trace = "bearing,distance,go\n0.4,4,1\n-2,0.5,1\n0.1,0.2,0\n"
    result = subprocess.run([sys.executable, str(directory / "turn_and_stop.py")],
                            input=trace, capture_output=True, text=True, check=True)
    interpreter = Interpreter(ir)
    lines = result.stdout.splitlines()
    assert lines[0] == ",".join(ir.trace_columns())
    for cycle, row in enumerate(([0.4, 4.0, 1.0], [-2.0, 0.5, 1.0], [0.1, 0.2, 0.0])):
        interpreter.step_values(row)
        assert lines[cycle + 1] == f"{cycle}," + ",".join(map(repr, interpreter.row()))
    bad = subprocess.run([sys.executable, str(directory / "turn_and_stop.py")],
                         input="bearing,go\n1,1\n", capture_output=True, text=True)
    assert bad.returncode == 1 and "distance" in bad.stderr


def _interpreter_trace(ir, rows) -> list[list[float]]:
    interpreter = Interpreter(ir)
    result = []
    for row in rows:
        interpreter.step_values(row)
        result.append(interpreter.row())
    return result


@needs_cxx
@pytest.mark.skipif(shutil.which("cmake") is None, reason="no cmake")
def test_cmake_builds_self_contained_folder_and_main_matches_trace(tmp_path) -> None:
    ir = load_ir(FIXTURES / "grouped_drive.yaml")
    folder = tmp_path / "out"
    assert cli_main(["generate", str(FIXTURES / "grouped_drive.yaml"), "--lang", "cpp", "-o",
                     str(folder)]) == 0
    assert (folder / "include" / "ib2c" / "fusion.hpp").is_file()
    subprocess.run(["cmake", "-S", str(folder), "-B", str(folder / "build")], check=True,
                   capture_output=True)
    subprocess.run(["cmake", "--build", str(folder / "build")], check=True, capture_output=True)
    rows = [[0.2 * k, (k % 3) / 2.0] for k in range(25)]
    trace = "bump,front,ignored\n" + "".join(f"{b},{f},x\n" for f, b in rows)
    result = subprocess.run([str(folder / "build" / "grouped_drive")], input=trace,
                            capture_output=True, text=True, check=True)
    lines = result.stdout.splitlines()
    assert lines[0] == ",".join(ir.trace_columns())
    for cycle, expected in enumerate(_interpreter_trace(ir, rows)):
        cells = [float(c) for c in lines[cycle + 1].split(",")]
        assert cells[0] == cycle
        assert all(close(a, b) for a, b in zip(expected, cells[1:], strict=True))


_FLOAT_MAIN = """
#include <cstdio>
#include "turn_and_stop.hpp"
int main() {
  turn_and_stop::Controller<float> controller;
  turn_and_stop::Inputs<float> in;
  float row[turn_and_stop::Controller<float>::kColumns];
  for (int k = 0; k < 20; ++k) {
    in.bearing = -1.0f + 0.1f * float(k); in.distance = 0.2f * float(k); in.go = 1.0f;
    controller.step(in);
    controller.row(row);
    for (float v : row) std::printf("%.9g ", double(v));
    std::printf("\\n");
  }
}
"""


@needs_cxx
def test_float_build_tracks_double(tmp_path) -> None:
    ir = load_ir(FIXTURES / "turn_and_stop.yaml")
    directory = generated_dir(ir, "cpp")
    (directory / "float_main.cpp").write_text(_FLOAT_MAIN)
    exe = compile_cpp_dir(directory, (*controller_sources(ir), "float_main.cpp"), "float",
                          ("-O1", "-DIB2C_WITH_FLOAT"))
    output = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout
    rows = [[-1.0 + 0.1 * k, 0.2 * k, 1.0] for k in range(20)]
    for line, expected in zip(output.splitlines(), _interpreter_trace(ir, rows), strict=True):
        got = [float(v) for v in line.split()]
        assert got == pytest.approx(expected, abs=1e-5)


@needs_cxx
def test_sanitizers_report_nothing(tmp_path) -> None:
    from tests.network_generator import write_network

    ir = load_ir(write_network(tmp_path, 30, 9, groups=True))
    directory = generated_dir(ir, "cpp", monitors=True)
    exe = compile_cpp_dir(directory, (*controller_sources(ir), "main.cpp"), "asan",
                          ("-O1", "-g", "-fsanitize=address,undefined",
                           "-fno-sanitize-recover=all"))
    names = [i.name for i in ir.inputs]
    rows = [",".join(("nan" if (k + j) % 7 == 0 else repr(0.3 * k - j)) for j in range(len(names)))
            for k in range(50)]
    trace = ",".join(names) + "\n" + "\n".join(rows) + "\n"
    result = subprocess.run([str(exe)], input=trace, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert "runtime error" not in result.stderr
    assert len(result.stdout.splitlines()) == 51


@pytest.mark.skipif(shutil.which("clang++") is None, reason="clang++ not installed")
def test_clang_compiles_warning_free(tmp_path) -> None:
    from tests.network_generator import write_network

    ir = load_ir(write_network(tmp_path, 25, 4, groups=True))
    for monitors in (False, True):
        directory = generated_dir(ir, "cpp", monitors=monitors)
        compile_cpp_dir(directory, (*controller_sources(ir), "main.cpp"), "clang",
                        ("-O1", "-DIB2C_WITH_FLOAT"), cxx="clang++")


MONITORED = ("activity_bad_limit.yaml", "grouped_drive.yaml", "turn_and_stop.yaml")


@pytest.mark.parametrize("fixture", MONITORED)
def test_python_monitors_report_what_the_interpreter_reports(fixture: str) -> None:
    ir = load_ir(FIXTURES / fixture)
    module = load_python(ir, monitors=True)
    seen = []
    controller = module.Controller(seen.append)
    monitor = Monitor()
    interpreter = Interpreter(ir, monitor)
    names = [i.name for i in ir.inputs]
    for k in range(30):
        values = [(-1.0) ** k * 0.37 * k if j % 2 else 0.1 * k for j in range(len(names))]
        values[-1] = float("nan") if k == 5 else values[-1]
        interpreter.step_values(values)
        controller.step_values(values)
        assert controller.row() == pytest.approx(interpreter.row(), nan_ok=True)
    expected = [(v.cycle, v.behaviour, v.kind, v.message) for v in monitor.violations]
    if fixture == "activity_bad_limit.yaml":
        assert expected, "the fixture is meant to violate a principle"
    assert [tuple(v) for v in controller.violations] == expected
    assert [tuple(v) for v in seen] == expected


@needs_cxx
@pytest.mark.parametrize("fixture", MONITORED)
def test_cpp_monitors_count_what_the_interpreter_reports(fixture: str) -> None:
    ir = load_ir(FIXTURES / fixture)
    cpp = CppController(ir, monitors=True)
    monitor = Monitor()
    interpreter = Interpreter(ir, monitor)
    names = [i.name for i in ir.inputs]
    for k in range(30):
        values = [(-1.0) ** k * 0.37 * k if j % 2 else 0.1 * k for j in range(len(names))]
        interpreter.step_values(values)
        cpp.step_values(values)
    assert cpp.fn["violation_count"](cpp.handle) == len(monitor.violations)
    assert monitor.violations or fixture != "activity_bad_limit.yaml"
    cpp.close()


def test_unknown_language_is_an_error() -> None:
    with pytest.raises(CodegenError, match="rust"):
        render(load_ir(FIXTURES / "turn_and_stop.yaml"), "rust")


@pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc not installed")
def test_c_header_is_plain_c(tmp_path) -> None:
    """The C ABI header compiles as strict C and declares what the library defines."""
    ir = load_ir(FIXTURES / "turn_and_stop.yaml")
    directory = generated_dir(ir, "cpp")
    program = tmp_path / "use.c"
    program.write_text('#include "turn_and_stop_c.h"\n'
                       "int main(void) { void* c = ib2c_turn_and_stop_create();\n"
                       "  int version = ib2c_turn_and_stop_abi_version();\n"
                       "  ib2c_turn_and_stop_destroy(c); return version == 1 ? 0 : 1; }\n")
    result = subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror",
                             "-fsyntax-only", f"-I{directory}", str(program)],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_a_failing_skill_stops_the_python_controller_until_reset(tmp_path, monkeypatch) -> None:
    """An exception from a skill reaches the caller; the controller then asks for reset()."""
    from ib2c.library.localization.skills import DeadReckoning
    from tests.network_generator import write_network

    failing = {"now": False}
    original = DeadReckoning.step

    def step(self, inputs, dt, outputs):
        if failing["now"]:
            raise ArithmeticError("sensor fault")
        original(self, inputs, dt, outputs)

    monkeypatch.setattr(DeadReckoning, "step", step)
    ir = load_ir(write_network(tmp_path, 10, seed=1))
    controller = load_python(ir).Controller()
    row = [0.5] * len(ir.inputs)
    controller.step_values(row)
    failing["now"] = True
    with pytest.raises(ArithmeticError, match="sensor fault"):
        controller.step_values(row)
        controller.step_values(row)  # the module runs every second cycle
    with pytest.raises(RuntimeError, match="reset"):
        controller.step_values(row)
    with pytest.raises(RuntimeError, match="reset"):
        controller.row()
    failing["now"] = False
    controller.reset()
    controller.step_values(row)
    interpreter = Interpreter(ir)
    interpreter.step_values(row)
    assert all(same_bits(a, b) for a, b in zip(interpreter.row(), controller.row(), strict=True))
