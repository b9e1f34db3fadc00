"""Shared test vectors of registered skills, run directly through their Python and C++ classes.

A vector file `tests/vectors/skills/NAME.json` (NAME the skill's registered name) holds

    {"skill": "sensing.sector_clearances",
     "source": "how the expected values were derived (formula, book equation)",
     "cases": [
       {"name": "wall ahead",
        "params": {"first_angle": -1.5708, "weights": [1, 2, 3]},   # vectors as lists
        "sizes": {"beams": 5},                                      # optional
        "dt": 0.1,
        "tolerance": 1e-12,                                         # optional, default 1e-12
        "steps": [{"inputs": {"ranges": [1, 2, 3, 4, 5]},
                   "outputs": {"front": 1.0, "points": [0.5, 0.25]}}]}]}

`null` in JSON stands for NaN in inputs and outputs. Expected outputs come from an
independent implementation of the formulas (the `make_*_vectors.py` scripts beside them), not
from the library. Every case starts from a freshly constructed, reset module; steps run in
order, so stateful skills are tested across cycles. `tests/test_skill_vectors.py` runs every
file through Python and C++ directly, `tests/test_skill_networks.py` through one-module
networks in the interpreter, generated Python and generated C++.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ib2c.library import registry
from ib2c.library.signature import Signature, infer_sizes, port_length
from tests.cpp_support import compile_cpp, run_numbers

VECTORS = Path(__file__).resolve().parent / "vectors" / "skills"


def vector_files() -> list[Path]:
    """Every skill vector file, sorted by name."""
    return sorted(VECTORS.glob("*.json"))


def load(path: Path) -> dict:
    """A vector file, with its skill's signature checked to exist."""
    data = json.loads(path.read_text(encoding="utf-8"))
    assert registry.signature(data["skill"]) is not None, f"{path.name}: unknown skill"
    return data


def number(value) -> float:
    """A JSON number, null meaning NaN."""
    return math.nan if value is None else float(value)


def _length(value) -> int:
    return len(value) if isinstance(value, list) else 1


def case_sizes(signature: Signature, case: dict) -> dict[str, int]:
    """The sizes of a case: given, or inferred from its first step's inputs and its params."""
    first = case["steps"][0]["inputs"] if case["steps"] else {}
    return infer_sizes(signature, dict(case.get("sizes", {})),
                       {k: _length(v) for k, v in first.items()},
                       {k: _length(v) for k, v in case.get("params", {}).items()})


def python_params(signature: Signature, case: dict, sizes: dict[str, int]) -> dict:
    """The constructor params of the Python class: floats, lists of floats, sizes as ints."""
    params: dict = {}
    for param in signature.params:
        value = case.get("params", {}).get(param.name, param.default)
        if param.shape:
            length = port_length(param.shape, sizes)
            params[param.name] = ([number(v) for v in value] if isinstance(value, list)
                                  else [number(value)] * length)
        else:
            params[param.name] = number(value)
    params.update(sizes)
    return params


def flat_inputs(signature: Signature, step: dict) -> list[float]:
    """A step's inputs flattened in port order (vector ports element by element)."""
    flat: list[float] = []
    for port in signature.inputs:
        value = step["inputs"][port.name]
        flat += [number(v) for v in value] if isinstance(value, list) else [number(value)]
    return flat


def flat_outputs(signature: Signature, step: dict) -> list[float]:
    """A step's expected outputs flattened in port order."""
    flat: list[float] = []
    for port in signature.outputs:
        value = step["outputs"][port.name]
        flat += [number(v) for v in value] if isinstance(value, list) else [number(value)]
    return flat


def run_python(signature: Signature, case: dict) -> list[list[float]]:
    """Run a case through the skill's Python class; one flat output row per step."""
    cls = registry.lookup(signature.name)
    sizes = case_sizes(signature, case)
    module = cls(python_params(signature, case, sizes))
    module.reset()
    inputs: list = [np.zeros(port_length(p.shape, sizes)) if p.shape else 0.0
                    for p in signature.inputs]
    outputs: list = [np.zeros(port_length(p.shape, sizes)) if p.shape else 0.0
                     for p in signature.outputs]
    rows = []
    for step in case["steps"]:
        for k, port in enumerate(signature.inputs):
            value = step["inputs"][port.name]
            if port.shape:
                inputs[k][:] = [number(v) for v in value]
            else:
                inputs[k] = number(value)
        module.step(inputs, float(case.get("dt", 0.02)), outputs)
        row: list[float] = []
        for k, port in enumerate(signature.outputs):
            row += [float(v) for v in outputs[k]] if port.shape else [float(outputs[k])]
        rows.append(row)
    return rows


def _cpp_value(value: float) -> str:
    if math.isnan(value):
        return "std::numeric_limits<double>::quiet_NaN()"
    if math.isinf(value):
        return ("" if value > 0 else "-") + "std::numeric_limits<double>::infinity()"
    return repr(float(value))


def cpp_program(signature: Signature, case: dict) -> str:
    """A program that runs one case through the C++ class, reading inputs from stdin."""
    sizes = case_sizes(signature, case)
    params = python_params(signature, case, sizes)
    arguments = "".join(f", {sizes[z.name]}" for z in signature.sizes)
    lines = [f'#include "{signature.cpp_header}"', "#include <cstdio>", "#include <limits>",
             "int main() {",
             f"  using Module = {signature.cpp_class}<double{arguments}>;",
             "  Module module{};"]
    for param in signature.params:
        value = params[param.name]
        if param.shape:
            lines.append(f"  module.params.{param.name} = {{"
                         + ", ".join(_cpp_value(v) for v in value) + "};")
        else:
            lines.append(f"  module.params.{param.name} = {_cpp_value(value)};")
    lines += ["  module.reset();",
              "  typename Module::Inputs in{};",
              "  typename Module::Outputs out{};",
              "  for (;;) {",
              "    for (std::size_t k = 0; k < Module::kInputs; ++k) {",
              "      char word[64];",
              "      if (std::scanf(\"%63s\", word) != 1) return 0;",
              "      in[k] = std::strtod(word, nullptr);",
              "    }",
              f"    module.step(in, {_cpp_value(float(case.get('dt', 0.02)))}, out);",
              "    for (std::size_t k = 0; k < Module::kOutputs; ++k) "
              "std::printf(\"%.17g \", static_cast<double>(out[k]));",
              "    std::printf(\"\\n\");",
              "  }",
              "}"]
    return "\n".join(lines[:2] + ["#include <cstdlib>"] + lines[2:]) + "\n"


def run_cpp(signature: Signature, case: dict) -> list[list[float]]:
    """Run a case through the skill's C++ class; one flat output row per step."""
    exe = compile_cpp(cpp_program(signature, case), ("-ffp-contract=off",))
    rows = [flat_inputs(signature, step) for step in case["steps"]]
    if not rows:
        return []
    if not rows[0]:  # a skill without inputs still steps once per row
        raise AssertionError("skills without inputs are not supported by this runner")
    return run_numbers(exe, rows)


def agree(expected: float, got: float, tolerance: float) -> bool:
    """Equal within `tolerance` (relative beyond magnitude 1); NaN matches NaN, inf inf."""
    if math.isnan(expected) or math.isnan(got):
        return math.isnan(expected) and math.isnan(got)
    if math.isinf(expected) or math.isinf(got):
        return expected == got
    return abs(expected - got) <= tolerance * max(1.0, abs(expected))


def compare(signature: Signature, case: dict, rows: list[list[float]], engine: str) -> None:
    """Assert that `rows` match the case's expected outputs."""
    tolerance = float(case.get("tolerance", 1e-12))
    names = [p.name if not p.shape else f"{p.name}[{k}]" for p in signature.outputs
             for k in range(len(case["steps"][0]["outputs"][p.name]) if p.shape else 1)]
    assert len(rows) == len(case["steps"]), (engine, case["name"], "step count")
    for index, (step, row) in enumerate(zip(case["steps"], rows, strict=True)):
        expected = flat_outputs(signature, step)
        assert len(row) == len(expected), (engine, case["name"], index, row, expected)
        for name, want, got in zip(names, expected, row, strict=True):
            assert agree(want, got, tolerance), (
                f"{engine}: {signature.name} case {case['name']!r} step {index} output "
                f"{name}: expected {want!r}, got {got!r}")


# Run in a fresh interpreter in which numpy cannot be imported: the skill class is built
# from its params and stepped with plain lists as vector buffers, as a generated controller
# steps it; the flat output rows come back as JSON (NaN and inf as strings).
_WITHOUT_NUMPY = """
import importlib, json, math, sys
sys.modules["numpy"] = None
job = json.loads(sys.stdin.read())
module_name, class_name = job["python"].split(":")
cls = getattr(importlib.import_module(module_name), class_name)
decode = lambda v: float(v) if isinstance(v, str) else v
result = []
for case in job["cases"]:
    params = {k: [decode(x) for x in v] if isinstance(v, list) else decode(v)
              for k, v in case["params"].items()}
    module = cls(params)
    module.reset()
    inputs = [[0.0] * n if n else 0.0 for n in case["inputs"]]
    outputs = [[0.0] * n if n else 0.0 for n in case["outputs"]]
    rows = []
    for step in case["steps"]:
        for k, value in enumerate(step):
            if isinstance(value, list):
                inputs[k][:] = [decode(x) for x in value]
            else:
                inputs[k] = decode(value)
        module.step(inputs, case["dt"], outputs)
        row = []
        for value in outputs:
            row += list(value) if isinstance(value, list) else [value]
        rows.append([repr(float(v)) for v in row])
    result.append(rows)
print(json.dumps(result))
"""


def _encode(value: float) -> float | str:
    return value if math.isfinite(value) else repr(value)


def run_python_without_numpy(signature: Signature, cases: list[dict]) -> list[list[list[float]]]:
    """Run cases through the skill's Python class on lists, numpy unimportable; rows per case."""
    import subprocess
    import sys

    jobs = []
    for case in cases:
        sizes = case_sizes(signature, case)
        params = {k: [_encode(x) for x in v] if isinstance(v, list) else _encode(v)
                  for k, v in python_params(signature, case, sizes).items()}
        steps = [[[_encode(number(x)) for x in step["inputs"][p.name]] if p.shape
                  else _encode(number(step["inputs"][p.name])) for p in signature.inputs]
                 for step in case["steps"]]
        jobs.append({"params": params, "steps": steps, "dt": float(case.get("dt", 0.02)),
                     "inputs": [port_length(p.shape, sizes) if p.shape else 0
                                for p in signature.inputs],
                     "outputs": [port_length(p.shape, sizes) if p.shape else 0
                                 for p in signature.outputs]})
    job = {"python": signature.python, "cases": jobs}
    done = subprocess.run([sys.executable, "-c", _WITHOUT_NUMPY], input=json.dumps(job),
                          capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    return [[[float(v) for v in row] for row in rows] for rows in json.loads(done.stdout)]
