"""Vectors in the language: shapes, element and slice references, reductions, robot values.

The diagnostics of every misuse (E213 shape, E214 index, E215 robot value) at their positions;
the semantics of subscripts and reductions in the interpreter; interpreter, generated Python
and C++ agreeing on vector networks (flat and struct C ABI); traces with vector columns.
"""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import pytest

from ib2c.designer.execution.interpreter import Interpreter
from tests.cpp_support import have_compiler
from tests.helpers import HEADER, build_text, write
from tests.test_codegen_support import CppController, generated_dir, load_ir, load_python
from tests.test_equivalence import _check

ROOT = Path(__file__).resolve().parent.parent
ROBOT = ROOT / "examples" / "robots" / "diff_explorer.yaml"
VECTOR_NETWORK = ROOT / "tests" / "networks" / "vectors" / "vector_expressions.yaml"

SCAN = HEADER + """
inputs:
  scan: {unit: m, range: [0, 5], shape: [5]}
  d: {unit: m, range: [0, 5]}
"""


def errors(result) -> list[tuple[str, int, int]]:
    """(code, line, column) of every error."""
    return [(d.code, d.line, d.column) for d in result.diagnostics if d.is_error]


def behaviour(inputs: str, rating: str = "0", outputs: str = "v: 0") -> str:
    return SCAN + f"""behaviours:
  b:
    stimulation: 1
    inputs:
{inputs}
    outputs:
      {outputs}
    rating: {rating}
    activity: iota
"""


# -- diagnostics -------------------------------------------------------------------------------

def test_element_index_outside_the_vector_is_E214_at_the_reference(tmp_path):
    result = build_text(tmp_path, behaviour("      f: scan[5]"))
    assert errors(result) == [("E214", 11, 10)]
    assert "outside `scan`, which has 5 elements (0 … 4)" in result.diagnostics[0].message


def test_empty_slice_and_scalar_subscript(tmp_path):
    result = build_text(tmp_path, behaviour("      f: scan[3:3]\n      g: d[0]"))
    assert [e[0] for e in errors(result)] == ["E214", "E213"]
    assert "`d` is a scalar" in result.diagnostics[1].message


def test_indices_in_expressions(tmp_path):
    result = build_text(tmp_path, behaviour("      s: scan", rating="ramp(s[7], 1, 0)"))
    (error,) = [d for d in result.diagnostics if d.is_error]
    assert (error.code, error.line) == ("E214", 14)
    assert error.column == 18  # `s[7]` inside the rating
    result = build_text(tmp_path, behaviour("      s: scan", rating="ramp(s[1.5], 1, 0)"))
    assert [e[0] for e in errors(result)] == ["E214"]


def test_a_vector_used_as_a_number_names_the_reductions(tmp_path):
    result = build_text(tmp_path, behaviour("      s: scan", rating="ramp(s, 1, 0)"))
    (error,) = [d for d in result.diagnostics if d.is_error]
    assert error.code == "E213" and "vector of 5, not a number" in error.message
    assert "min_of(s)" in error.hint
    result = build_text(tmp_path, behaviour("      s: scan", rating="ramp(s[1:3], 1, 0)"))
    assert [e[0] for e in errors(result)] == ["E213"]
    assert "reduce it" in result.diagnostics[0].hint


def test_a_vector_cannot_stimulate_or_be_delayed(tmp_path):
    text = SCAN + """behaviours:
  b:
    stimulation: 1
    inhibition: [scan]
    inputs:
      old: {from: scan, delay: 1}
      fine: {from: "scan[2]", delay: 1}
    outputs: {v: fine}
    rating: 0
    activity: iota
"""
    result = build_text(tmp_path, text)
    assert [(e[0], e[1]) for e in errors(result)] == [("E213", 10), ("E213", 12)]


def test_skill_ports_check_shapes(tmp_path):
    text = SCAN + """sensing:
  points:
    skill: sensing.scan_points
    inputs: {ranges: d}
  sectors:
    skill: sensing.scan_clearances
    inputs: {ranges: scan}
  wrong:
    skill: sensing.encoder_speed
    inputs: {ticks: scan}
"""
    result = build_text(tmp_path, text)
    assert [(e[0], e[1]) for e in errors(result) if e[0] != "E208"] == [("E213", 10),
                                                                         ("E213", 16)]
    shapes = [d.message for d in result.diagnostics if d.code == "E213"]
    assert "is a vector, but `d` is a scalar" in shapes[0]
    assert "is a scalar, but `scan` is a vector of 5" in shapes[1]


def test_fixed_length_ports_check_the_length(tmp_path):
    text = SCAN + """sensing:
  fusion:
    skill: sensing.clearance_fusion
    inputs: {first: scan, second: scan}
"""
    result = build_text(tmp_path, text)
    assert [e[0] for e in errors(result)] == ["E213"]
    assert "has 7 elements, not 5" in result.diagnostics[0].message


def test_robot_values_and_their_errors(tmp_path):
    robot = shutil.copy(ROBOT, tmp_path / "robot.yaml")
    text = HEADER + f"""robot: {Path(robot).name}
inputs:
  laser: {{unit: m, shape: [robot.sensors.laser.beams]}}
params:
  width: robot.drive.track_width
  wrong: robot.drive.track
  many: robot.sensors.laser.pose
behaviours:
  b:
    stimulation: 1
    outputs: {{v: width}}
    rating: 0
    activity: iota
"""
    result = build_text(tmp_path, text)
    found = [(d.code, d.line) for d in result.diagnostics if d.is_error]
    assert found == [("E215", 8), ("E213", 9)]
    missing = next(d for d in result.diagnostics if d.code == "E215")
    assert "has no `robot.drive.track`" in missing.message
    assert "did you mean `robot.drive.track_width`?" == missing.hint
    ok = build_text(tmp_path, text.replace("  wrong: robot.drive.track\n", "")
                    .replace("  many: robot.sensors.laser.pose\n", ""))
    assert ok.ir is not None
    assert ok.ir.input("laser").shape == (181,) and ok.ir.param("width").value == 0.3


def test_robot_values_need_a_robot_file(tmp_path):
    result = build_text(tmp_path, HEADER + """params:
  width: robot.drive.track_width
""")
    assert [(d.code, d.line) for d in result.diagnostics if d.is_error] == [("E215", 4)]
    assert "names none" in result.diagnostics[0].message


def test_computed_param_values_follow_the_robot_file(tmp_path):
    shutil.copy(ROBOT, tmp_path / "robot.yaml")
    result = build_text(tmp_path, HEADER + """robot: robot.yaml
inputs:
  laser: {unit: m, shape: [robot.sensors.laser.beams]}
sensing:
  sectors:
    skill: sensing.scan_clearances
    inputs: {ranges: laser}
    params:
      first_angle: -robot.sensors.laser.field_of_view / 2
      angle_increment: robot.sensors.laser.field_of_view / (robot.sensors.laser.beams - 1)
      mount_x: robot.sensors.laser.pose[0]
      body_radius: robot.body.radius + 0.01
""")
    assert result.ir is not None, [d.message for d in result.diagnostics]
    value = {p.name: p.value for p in result.ir.node("sectors").params}
    assert value["first_angle"] == -3.1416 / 2
    assert value["angle_increment"] == 3.1416 / 180
    assert value["mount_x"] == 0.08 and value["body_radius"] == 0.18 + 0.01


def test_a_computed_value_with_a_problem_is_positioned(tmp_path):
    shutil.copy(ROBOT, tmp_path / "robot.yaml")
    result = build_text(tmp_path, HEADER + """robot: robot.yaml
params:
  a: robot.body.radius +
  b: width * 2
""")
    found = [(d.code, d.line) for d in result.diagnostics if d.is_error]
    assert found == [("E110", 5), ("E206", 6)]
    unknown = result.diagnostics[1]
    assert "reads numbers and `robot.PATH` values" in unknown.hint


def test_sim_robot_replaces_the_networks_robot_values(tmp_path):
    from ib2c.designer.resolve import build

    small = write(tmp_path, "small.yaml", ROBOT.read_text().replace("beams: 181", "beams: 91"))
    path = write(tmp_path, "net.yaml", HEADER + f"""robot: {ROBOT}
inputs:
  laser: {{unit: m, shape: [robot.sensors.laser.beams]}}
""")
    assert build(path).ir.input("laser").shape == (181,)
    assert build(path, robot=small).ir.input("laser").shape == (91,)


def test_a_subscript_in_a_flow_mapping_gets_a_hint(tmp_path):
    result = build_text(tmp_path, SCAN + """behaviours:
  b:
    stimulation: 1
    inputs: {f: scan[1]}
    outputs: {v: f}
    rating: 0
    activity: iota
""")
    (error,) = result.diagnostics
    assert error.code == "E101" and '"laser[90]"' in error.hint


# -- semantics ---------------------------------------------------------------------------------

def test_reductions_and_elements_in_the_interpreter(tmp_path):
    result = build_text(tmp_path, HEADER + """
params:
  k: 3
inputs:
  scan: {unit: m, shape: [6]}
behaviours:
  b:
    stimulation: 1
    inputs:
      s: scan
      e: scan[k]
    outputs:
      low: min_of(s)
      high: max_of(s[1:])
      mean: mean_of(s[:5])
      element: e + s[0]
    rating: 0
    activity: iota
outputs: {low: b.low, high: b.high, mean: b.mean, element: b.element}
""")
    net = Interpreter(result.ir)
    values = [0.1, 0.7, 0.2, 0.3, 0.4, 0.6]
    out = net.step({"scan": values})
    assert out["low"] == 0.1 and out["high"] == 0.7 and out["element"] == 0.3 + 0.1
    # pairwise: the first ⌊5/2⌋ = 2 elements, then the other 3 split after 1
    assert out["mean"] == ((0.1 + 0.7) + (0.2 + (0.3 + 0.4))) / 5
    values[4] = math.nan
    out = net.step({"scan": values})
    assert math.isnan(out["low"]) and math.isnan(out["high"]) and math.isnan(out["mean"])
    with pytest.raises(ValueError, match="has 6 elements, got 2"):
        net.step({"scan": [1.0, 2.0]})


def test_vector_expressions_agree_in_all_three_engines():
    _check(load_ir(VECTOR_NETWORK), seed=7)


MODULES = HEADER + """
inputs:
  laser: {unit: m, range: [0, 6], shape: [9]}
  ring: {unit: m, range: [0, 6], shape: [4]}
sensing:
  points:
    skill: sensing.scan_points
    inputs: {ranges: laser}
    params: {first_angle: -1.2, angle_increment: 0.3}
  laser_sectors:
    skill: sensing.scan_clearances
    inputs:
      ranges: laser
    params: {first_angle: -1.2, angle_increment: 0.3, body_radius: 0.1}
  ring_sectors:
    skill: sensing.ring_clearances
    inputs: {ranges: ring}
    params: {ring_radius: 0.1, body_radius: 0.1}
  fused:
    skill: sensing.clearance_fusion
    inputs: {first: laser_sectors.sectors, second: ring_sectors.sectors}
  ahead:
    skill: sensing.sector_clearance
    inputs:
      ranges: laser[2:7]
    params: {first_angle: -0.6, angle_increment: 0.3}
behaviours:
  stop:
    stimulation: 1
    inputs:
      f: fused.front
      x: points.x[4]
      a: ahead.clearance
    outputs:
      v: select(f > 0.5 and x < a, 0.2, 0.0)
    rating: ramp(f, 1, 0.2)
    activity: iota * rating
actuation:
  wheels:
    skill: kinematics.generalized_omni.inverse
    inputs: {vx: stop.v, vy: 0, omega: 0.2}
    params: {wheel_x: [0.2, -0.1, -0.1], wheel_y: [0.0, 0.17, -0.17], wheel_radius: 0.05}
outputs:
  steer: wheels.steer
  speed: wheels.speed
  front: fused.front
  xs: points.x[1:4]
"""


def test_vector_modules_agree_in_all_three_engines(tmp_path):
    ir = build_text(tmp_path, MODULES).ir
    assert ir is not None
    assert ir.output_columns()[:3] == ("steer[0]", "steer[1]", "steer[2]")
    assert dict(ir.node("wheels").sizes) == {"wheels": 3}
    _check(ir, seed=2)


def test_live_tuning_of_a_vector_param_element(tmp_path):
    ir = build_text(tmp_path, MODULES).ir
    interpreter, python = Interpreter(ir), load_python(ir).Controller()
    cpp = CppController(ir) if have_compiler() else None
    key = "wheels.wheel_x[1]"
    assert ir.param(key).value == -0.1
    values = [1.0] * 9 + [2.0] * 4
    for engine in (interpreter, python):
        engine.set_param(key, -0.3)
        engine.step_values(values)
    assert interpreter.outputs["speed"] == python.outputs["speed"]
    assert interpreter.outputs["speed"][1] != interpreter.outputs["speed"][0]
    if cpp is not None:
        assert cpp.fn["set_param"](cpp.handle, key.encode(), -0.3) == 0
        cpp.step_values(values)
        flat = [v for out in interpreter.outputs.values()
                for v in (out if isinstance(out, list) else [out])]
        assert list(cpp.outputs) == pytest.approx(flat, rel=1e-12)
        cpp.close()


C_PROGRAM = r"""
#include <stdio.h>
#include "t_c.h"
int main(void) {
  void* controller = ib2c_t_create();
  ib2c_t_inputs in;
  ib2c_t_outputs out;
  int k;
  for (k = 0; k < 9; ++k) in.laser[k] = 0.5 + 0.25 * k;
  for (k = 0; k < 4; ++k) in.ring[k] = 1.0 + k;
  if (ib2c_t_step_io(controller, &in, &out) != 0) return 1;
  for (k = 0; k < 3; ++k) printf("%.17g ", out.steer[k]);
  for (k = 0; k < 3; ++k) printf("%.17g ", out.speed[k]);
  printf("%.17g ", out.front);
  for (k = 0; k < 3; ++k) printf("%.17g ", out.xs[k]);
  printf("\n");
  ib2c_t_destroy(controller);
  return 0;
}
"""


@pytest.mark.skipif(not have_compiler() or shutil.which("gcc") is None,
                    reason="no C and C++ compiler")
def test_the_plain_c_abi_passes_vectors_as_arrays_in_structs(tmp_path):
    ir = build_text(tmp_path, MODULES).ir
    directory = generated_dir(ir, "cpp")
    from ib2c.codegen.cpp_target import cpp_model

    objects = []
    for source in cpp_model(ir, ()).sources:
        target = tmp_path / (Path(source).stem + ".o")
        subprocess.run(["g++", "-std=c++17", "-O1", "-c", f"-I{directory}",
                        f"-I{directory / 'include'}", str(directory / source), "-o",
                        str(target)], check=True)
        objects.append(str(target))
    program = write(tmp_path, "main.c", C_PROGRAM)
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-c", f"-I{directory}",
                    str(program), "-o", str(tmp_path / "main.o")], check=True)
    exe = tmp_path / "main"
    subprocess.run(["g++", str(tmp_path / "main.o"), *objects, "-o", str(exe)], check=True)
    got = [float(v) for v in subprocess.run([str(exe)], capture_output=True, text=True,
                                             check=True).stdout.split()]
    interpreter = Interpreter(ir)
    out = interpreter.step({"laser": [0.5 + 0.25 * k for k in range(9)],
                            "ring": [1.0 + k for k in range(4)]})
    expected = [*out["steer"], *out["speed"], out["front"], *out["xs"]]
    assert got == pytest.approx(expected, rel=1e-12)


# -- traces ------------------------------------------------------------------------------------

def test_trace_reads_and_writes_vector_columns(tmp_path):
    from ib2c.cli.main import main

    ir = load_ir(VECTOR_NETWORK)
    assert ir.input_columns() == ("scan[0]", "scan[1]", "scan[2]", "scan[3]", "scan[4]", "go",
                                  "d")
    rows = ["go,scan[4],scan[3],scan[2],scan[1],scan[0],d", "1,1,2,3,4,5,0.5",
            "1,5,4,3,2,1,0.5"]
    inputs = write(tmp_path, "in.csv", "\n".join(rows) + "\n")
    output = tmp_path / "out.csv"
    assert main(["trace", str(VECTOR_NETWORK), "--inputs", str(inputs), "-o",
                 str(output)]) == 0
    header, first, _ = output.read_text().splitlines()
    assert header.split(",")[:2] == ["cycle", "v"]
    net = Interpreter(ir)
    net.step({"scan": [5, 4, 3, 2, 1], "go": 1, "d": 0.5})
    assert float(first.split(",")[1]) == net.outputs["v"]
    broken = write(tmp_path, "broken.csv", "go,d,scan[0]\n1,2,3\n")
    assert main(["trace", str(VECTOR_NETWORK), "--inputs", str(broken), "-o",
                 str(output)]) == 1


def test_generated_programs_read_vector_columns(tmp_path):
    ir = load_ir(VECTOR_NETWORK)
    module = load_python(ir)
    assert module.INPUT_COLUMNS == ir.input_columns()
    assert module.Controller().step({"scan": [1, 2, 3, 4, 5], "go": 1, "d": 0.5}) == \
        Interpreter(ir).step({"scan": [1, 2, 3, 4, 5], "go": 1, "d": 0.5})


def test_a_module_output_leaving_the_network_is_sensor_data_not_an_error(tmp_path):
    from tests.helpers import check_text

    result = check_text(tmp_path, SCAN + """sensing:
  sectors:
    skill: sensing.scan_clearances
    inputs: {ranges: scan}
outputs:
  front: sectors.front
  all: sectors.sectors
  echo: d
""")
    found = [(d.code, d.line) for d in result.diagnostics if d.code in ("W414", "P602")]
    assert found == [("W414", 12), ("W414", 13), ("P602", 14)]
    assert not [d for d in result.diagnostics if d.is_error and d.code != "P602"]
