"""Differential test of `vectorise`: array operations per level agree bit for bit.

The generated Python with `vectorise` (`ib2c.codegen.python_vector`) must give the
interpreter's every output and every ι, a, r and derived activity to the last bit: on the
random networks of the differential test, the examples and a network made of the vectorised
functions' edge cases (signed zeros, NaN, infinities, equal ramp bounds) fed every pair of
special values, all with groups of two lanes and the cost estimate overruled, so that
nearly every shape runs as array operations; and on the benchmark's 200- and 1000-behaviour
networks as generated.
"""

from __future__ import annotations

import importlib.util
import itertools
import math
from pathlib import Path

import pytest

from ib2c.codegen import python_vector
from ib2c.codegen.errors import CodegenError
from ib2c.codegen.writer import render, write
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.ir import NetworkIR
from tests.network_generator import write_network
from tests.test_codegen_support import FIXTURES, load_ir, same_bits
from tests.test_equivalence import traces

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted(p.parent.name for p in (ROOT / "examples").glob("[0-9]*/network.yaml"))
SPECIAL = (0.0, -0.0, math.nan, math.inf, -math.inf, 1.0, -1.0, 0.5, 1.5, 5e-324)
# Output expressions over the local inputs a and b, each the same in every behaviour (its
# literals the same in every lane) or, in the `varied` network, with the literal of `k`.
EDGE_CASES = ("min(a, b)", "max(a, b)", "min(a, {k})", "max({k}, a)", "min(a, b, {k})",
              "clamp(a, {k}, b)", "clamp(a, {k}, 1)", "ramp(a, b, {k})", "ramp(a, {k}, {k})",
              "ramp(a, b, b)", "abs(a) / b", "a / {k}", "-(a - b) * {k}",
              "select(a < b and not (a == {k}), a - b, -a)", "select(a >= b or b != b, {k}, a)")
LITERALS = ("0", "-0.0", "1.5", "0", "-0.0")


def _every_group(monkeypatch) -> None:
    """Groups of two lanes run as arrays whatever the cost estimate says."""
    monkeypatch.setattr(python_vector, "MIN_LANES", 2)
    monkeypatch.setattr(python_vector, "SCALAR_SHARE", 1e9)


def _load(ir: NetworkIR, folder: Path):
    """Import the vectorised controller of `ir` written into `folder`."""
    (path,) = write(render(ir, "python", vectorise=True), folder)
    spec = importlib.util.spec_from_file_location(f"vectorised_{folder.name}", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module, path.read_text()


def _agree(ir: NetworkIR, folder: Path, named: dict[str, list[list[float]]]) -> str:
    """Run the traces through both; every trace column must be the same bits. The source."""
    module, text = _load(ir, folder)
    columns = ir.trace_columns()[1:]
    for name, trace in named.items():
        interpreter = Interpreter(ir)
        python = module.Controller()
        for cycle, values in enumerate(trace):
            interpreter.step_values(values)
            python.step_values(values)
            for column, a, b in zip(columns, interpreter.row(), python.row(), strict=True):
                assert same_bits(a, b), (name, cycle, column, a, b)
    return text


@pytest.mark.parametrize(("behaviours", "seed", "groups", "profile"),
                         ((25, 4, True, "heavy"), (40, 5, False, "heavy"),
                          (60, 6, True, "heavy"), (30, 7, True, "typical"),
                          (80, 8, False, "typical")))
def test_random_networks_agree_in_lanes_of_two(tmp_path, monkeypatch, behaviours: int,
                                               seed: int, groups: bool, profile: str) -> None:
    _every_group(monkeypatch)
    ir = load_ir(write_network(tmp_path, behaviours, seed, groups=groups, profile=profile))
    text = _agree(ir, tmp_path / "python", traces(ir, seed))
    assert text.count(" lanes\n") >= 3  # the array code ran, not only the scalar fallback


@pytest.mark.parametrize(("behaviours", "profile"), ((200, "typical"), (200, "heavy"),
                                                     (1000, "typical")))
def test_benchmark_networks_agree(tmp_path, behaviours: int, profile: str) -> None:
    ir = load_ir(write_network(tmp_path, behaviours, 1, profile=profile))
    named = {name: trace[:12] for name, trace in traces(ir, 1).items()}
    text = _agree(ir, tmp_path / "python", named)
    assert behaviours < 1000 or " lanes\n" in text  # the estimate takes the widest groups


@pytest.mark.parametrize("example", EXAMPLES)
def test_examples_agree_in_lanes_of_two(tmp_path, monkeypatch, example: str) -> None:
    _every_group(monkeypatch)
    ir = load_ir(ROOT / "examples" / example / "network.yaml")
    _agree(ir, tmp_path / "python", traces(ir, 5))


def _edge_network(folder: Path, varied: bool) -> Path:
    lines = ["ib2c: 1", f"network: edges_{'varied' if varied else 'same'}", "dt: 0.02", "",
             "inputs:", "  x: {range: [-1, 1]}", "  y: {range: [-1, 1]}", "", "behaviours:"]
    for k in range(len(LITERALS)):
        literal = LITERALS[k] if varied else "0"
        lines += [f"  b{k}:", "    stimulation: 1", "    inputs: {a: x, b: y}", "    outputs:"]
        lines += [f"      o{j}: {text.format(k=literal)}" for j, text in enumerate(EDGE_CASES)]
        lines += [f"    rating: ramp(a, {literal}, 1)", "    activity: iota * rating"]
    lines += ["", "outputs:"]  # every output, so that the trace holds them all
    lines += [f"  v{k}_{j}: {{from: b{k}.o{j}}}" for k in range(len(LITERALS))
              for j in range(len(EDGE_CASES))]
    path = folder / f"edges_{varied}.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize("varied", (False, True), ids=("same literal", "literal per lane"))
def test_edge_cases_agree(tmp_path, monkeypatch, varied: bool) -> None:
    _every_group(monkeypatch)
    ir = load_ir(_edge_network(tmp_path, varied))
    pairs = [list(pair) for pair in itertools.product(SPECIAL, repeat=2)]
    text = _agree(ir, tmp_path / "python", {"pairs": pairs})
    # every output and the rating of every behaviour ran in one group
    assert text.count(" lanes\n") >= len(EDGE_CASES) + 1


def test_vectorise_refuses_monitors_and_cpp() -> None:
    ir = load_ir(FIXTURES / "turn_and_stop.yaml")
    with pytest.raises(CodegenError, match="monitors"):
        render(ir, "python", monitors=True, vectorise=True)
    with pytest.raises(CodegenError, match="--lang python"):
        render(ir, "cpp", vectorise=True)


def test_generate_command_writes_the_vectorised_module(tmp_path, capsys) -> None:
    from ib2c.cli.main import main

    network = write_network(tmp_path, 200, 1, profile="typical")
    assert main(["generate", str(network), "--lang", "python", "--vectorise", "-o",
                 str(tmp_path / "out")]) == 0
    (path,) = (tmp_path / "out").glob("*.py")
    assert "# schedule level 0: " in path.read_text()  # laid out level by level
    assert main(["generate", str(network), "--lang", "cpp", "--vectorise", "-o",
                 str(tmp_path / "cpp")]) == 1
    assert "--vectorise needs --lang python" in capsys.readouterr().err


def test_tuned_params_reach_the_hoisted_arrays(tmp_path, monkeypatch) -> None:
    """Columns of params are arrays built after each set_param: tuning must reach them."""
    _every_group(monkeypatch)
    ir = load_ir(write_network(tmp_path, 200, 1, profile="typical"))
    module, text = _load(ir, tmp_path / "python")
    tuned = [p.key for p in ir.params if p.key.endswith(".d_slow")][:3]
    hoisted = [line for line in text.splitlines() if line.strip().startswith("_h")]
    assert tuned and any("_np.array((" in line and "d_slow" in line for line in hoisted)
    interpreter, python = Interpreter(ir), module.Controller()
    trace = traces(ir, 2)["random"]
    for cycle, values in enumerate(trace[:30]):
        if cycle == 10:
            for k, key in enumerate(tuned):
                interpreter.set_param(key, 0.25 * k)
                python.set_param(key, 0.25 * k)
        interpreter.step_values(values)
        python.step_values(values)
        assert all(same_bits(a, b) for a, b in zip(interpreter.row(), python.row(),
                                                   strict=True)), cycle
