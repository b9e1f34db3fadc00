"""Every registered skill in a network: interpreter, generated Python and C++ against its vectors.

The vectors are those of `tests/vectors/skills/`. The cases of a vector file with the same `dt`
become one network: a module (or behaviour) per case, each with network inputs of its own (a
vector port's input has the port's shape), the case's params and sizes, and a network output
per output port. The cases run side by side, one network cycle per step
(a case that has ended repeats its last inputs, and its later rows are not compared). The
interpreter and the generated Python must agree bit for bit, all three with the expected
values within the case's tolerance.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.resolve import build
from ib2c.library import registry
from ib2c.library.signature import SkillKind
from tests.cpp_support import have_compiler
from tests.skill_vectors import agree, case_sizes, load, number, vector_files
from tests.test_codegen_support import CppController, load_python, same_bits

FILES = vector_files()


def _yaml_value(value) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_yaml_value(v) for v in value) + "]"
    return json.dumps(number(value)) if value is not None and math.isfinite(number(value)) \
        else ".nan" if value is None else (".inf" if number(value) > 0 else "-.inf")


def output_ports(signature) -> list[str]:
    """What a case's steps expect: the output ports, and a behaviour's activity and rating."""
    ports = [p.name for p in signature.outputs]
    if signature.kind is SkillKind.BEHAVIOUR:
        ports += ["activity", "target_rating"]
    return ports


def network_text(data: dict, name: str) -> str:
    """The network of one vector file: one module or behaviour per case."""
    signature = registry.signature(data["skill"])
    cases = data["cases"]
    dts = {float(case.get("dt", 0.02)) for case in cases}
    assert len(dts) == 1, f"{data['skill']}: the cases of a file share one dt"
    lines = ["ib2c: 1", f"network: {name}", f"dt: {dts.pop()!r}", "inputs:"]
    section = {SkillKind.SENSING: "sensing", SkillKind.ACTUATION: "actuation"}.get(
        signature.kind, "behaviours")
    for k, case in enumerate(cases):
        first = case["steps"][0]["inputs"]
        sizes = case_sizes(signature, case)
        for port in signature.inputs:
            if port.name not in first:
                continue
            shape = ""
            if port.shape:
                extent = port.shape[0]
                shape = f", shape: [{extent if isinstance(extent, int) else sizes[extent]}]"
            lines.append(f"  c{k}_{port.name}: {{unit: \"{port.unit}\"{shape}}}")
        if signature.kind is SkillKind.BEHAVIOUR:
            lines.append(f"  c{k}_stimulation: {{kind: activity}}")
    lines.append(f"{section}:")
    for k, case in enumerate(cases):
        first = case["steps"][0]["inputs"]
        lines += [f"  m{k}:", f"    skill: {data['skill']}"]
        if signature.kind is SkillKind.BEHAVIOUR:
            lines.append(f"    stimulation: c{k}_stimulation")
        connected = [p.name for p in signature.inputs if p.name in first]
        if connected:
            lines.append("    inputs:")
            lines += [f"      {port}: c{k}_{port}" for port in connected]
        params = {**case.get("params", {}), **case.get("sizes", {})}
        if params:
            lines.append("    params:")
            lines += [f"      {key}: {_yaml_value(value)}" for key, value in params.items()]
    lines.append("outputs:")
    for k, _ in enumerate(cases):
        lines += [f"  c{k}_{port}: m{k}.{port}" for port in output_ports(signature)]
    return "\n".join(lines) + "\n"


def _flat(value) -> list[float]:
    return [number(v) for v in value] if isinstance(value, list) else [number(value)]


def _rows(data: dict, ir) -> tuple[list[list[float]], list[list[float | None]]]:
    """Per network cycle: the flat inputs, and the expected flat outputs (None: not compared)."""
    signature = registry.signature(data["skill"])
    cases = data["cases"]
    cycles = max(len(case["steps"]) for case in cases)
    inputs, expected = [], []
    names = {i.name for i in ir.inputs}
    for cycle in range(cycles):
        row: dict[str, list[float]] = {}
        want: list[float | None] = []
        for k, case in enumerate(cases):
            steps = case["steps"]
            step = steps[min(cycle, len(steps) - 1)]
            for port in signature.inputs:
                if f"c{k}_{port.name}" in names:
                    row[f"c{k}_{port.name}"] = _flat(step["inputs"][port.name])
            if signature.kind is SkillKind.BEHAVIOUR:
                row[f"c{k}_stimulation"] = _flat(step["inputs"]["stimulation"])
            for port in output_ports(signature):
                values = _flat(step["outputs"][port])
                want += values if cycle < len(steps) else [None] * len(values)
        inputs.append([v for i in ir.inputs for v in row[i.name]])
        expected.append(want)
    return inputs, expected


def _tolerances(data: dict) -> list[float]:
    signature = registry.signature(data["skill"])
    tolerances = []
    for case in data["cases"]:
        tolerance = float(case.get("tolerance", 1e-12))
        for port in output_ports(signature):
            tolerances += [tolerance] * len(_flat(case["steps"][0]["outputs"][port]))
    return tolerances


def _flat_outputs(outputs: dict) -> list[float]:
    return [float(v) for value in outputs.values()
            for v in (value if isinstance(value, list) else [value])]


def _by_dt(data: dict) -> list[dict]:
    """The file split into groups of cases with one `dt` each (a network has one period)."""
    groups: dict[float, list[dict]] = {}
    for case in data["cases"]:
        groups.setdefault(float(case.get("dt", 0.02)), []).append(case)
    return [{**data, "cases": cases} for _, cases in sorted(groups.items())]


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_skill_in_a_network(tmp_path: Path, path: Path) -> None:
    for k, group in enumerate(_by_dt(load(path))):
        _run_group(tmp_path, path, group, k)


def _run_group(tmp_path: Path, path: Path, data: dict, index: int) -> None:
    name = f"skill_{path.stem.replace('.', '_')}_{index}"
    network = tmp_path / f"{name}.yaml"
    network.write_text(network_text(data, name), encoding="utf-8")
    result = build(network)
    assert result.ir is not None, [d.render() if hasattr(d, "render") else d.message
                                   for d in result.diagnostics if d.is_error]
    ir = result.ir
    inputs, expected = _rows(data, ir)
    tolerances = _tolerances(data)
    columns = ir.output_columns()
    interpreter = Interpreter(ir)
    python = load_python(ir).Controller()
    cpp = CppController(ir) if have_compiler() else None
    try:
        for cycle, (values, want) in enumerate(zip(inputs, expected, strict=True)):
            interpreter.step_values(values)
            python.step_values(values)
            ours = _flat_outputs(interpreter.outputs)
            generated = _flat_outputs(python.outputs)
            engines = [("interpreter", ours), ("python", generated)]
            if cpp is not None:
                cpp.step_values(values)
                engines.append(("c++", list(cpp.outputs)))
            for column, a, b in zip(columns, ours, generated, strict=True):
                assert same_bits(a, b), (path.stem, cycle, column, a, b)
            for engine, got in engines:
                for column, w, g, tolerance in zip(columns, want, got, tolerances,
                                                   strict=True):
                    if w is None:
                        continue
                    assert agree(w, g, tolerance), (
                        f"{engine}: {data['skill']} cycle {cycle} {column}: expected {w!r}, "
                        f"got {g!r}")
    finally:
        if cpp is not None:
            cpp.close()


def test_every_skill_is_in_a_vector_file() -> None:
    covered = {load(path)["skill"] for path in FILES}
    missing = [name for name in registry.names() if name not in covered]
    assert not missing, f"registered skills without vectors in tests/vectors/skills: {missing}"
