"""Differential test: interpreter, generated Python and compiled C++ agree cycle by cycle.

The same input traces — random within and beyond the declared ranges, all zero (every
activity 0), constant (ties between channels), with NaN and infinite inputs, at the range
corners, subnormal, and with activity inputs outside [0, 1] — drive the reference interpreter, the
generated Python module and the generated C++ library (through its C ABI). Every output and
every ι, a, r and derived activity must agree: bit for bit for Python, within 1e-12 for C++.
"""

from __future__ import annotations

import math
import random
from pathlib import Path

import pytest

from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.ir import NetworkIR
from tests.cpp_support import have_compiler
from tests.network_generator import write_network
from tests.test_codegen_support import (
    FIXTURES,
    CppController,
    close,
    load_ir,
    load_python,
    same_bits,
)

FIXTURE_FILES = ("turn_and_stop.yaml", "priority_arbitration.yaml", "grouped_drive.yaml",
                 "groups/safety.yaml")
# The heavy mix covers the whole function catalogue; the typical mix what real networks do.
RANDOM_NETWORKS = ((4, 1, False, "heavy"), (8, 2, True, "heavy"), (12, 3, False, "heavy"),
                   (25, 4, True, "heavy"), (40, 5, False, "heavy"), (60, 6, True, "heavy"),
                   (30, 7, True, "typical"), (80, 8, False, "typical"))
CYCLES = 60
ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted(p.parent.name for p in (ROOT / "examples").glob("[0-9]*/network.yaml"))


def _bounds(ir: NetworkIR) -> list[tuple[float, float]]:
    """Per input column (a vector's every element) the bounds its values are drawn around."""
    return [i.bounds or (-3.0, 3.0) for i in ir.inputs for _ in i.columns]


def traces(ir: NetworkIR, seed: int) -> dict[str, list[list[float]]]:
    """Named input traces covering the special cases."""
    rng = random.Random(seed)
    bounds = _bounds(ir)
    n = len(bounds)

    def uniform(lo: float, hi: float) -> float:
        width = hi - lo
        return rng.uniform(lo - 0.2 * width, hi + 0.2 * width)

    # Infinite inputs are left out: the dead-reckoning module raises on them (math.cos(inf)).
    special = (math.nan, 1e300, -1e300, -0.0, 0.0, 1.0)
    if not ir.modules:
        special += (math.inf, -math.inf)
    corners = [[(lo, hi)[(cycle >> k) & 1] for k, (lo, hi) in enumerate(bounds)]
               for cycle in range(min(CYCLES, 2 ** min(n, 6)))]
    return {
        "random": [[uniform(lo, hi) for lo, hi in bounds] for _ in range(CYCLES)],
        "zero": [[0.0] * n for _ in range(10)],
        "constant": [[0.5 * (lo + hi) if lo < hi else lo for lo, hi in bounds]] * 10,
        "ones": [[1.0] * n for _ in range(10)],
        "nan": [[rng.choice(special) if rng.random() < 0.3 else uniform(lo, hi)
                 for lo, hi in bounds] for _ in range(CYCLES)],
        "corners": corners,
        "steps": [[(lo, hi)[(cycle // 7) % 2] for lo, hi in bounds] for cycle in range(30)],
        # Subnormal activities: fusion must normalise before it multiplies.
        "subnormal": [[rng.choice((5e-324, 1e-310, 2.5e-308, -5e-324, lo, hi))
                       for lo, hi in bounds] for _ in range(20)],
    }


def _flat(outputs: dict) -> list[float]:
    """Output values in order, a vector output element by element."""
    return [v for value in outputs.values()
            for v in (value if isinstance(value, list) else [value])]


def _check(ir: NetworkIR, seed: int) -> None:
    module = load_python(ir)
    cpp = CppController(ir) if have_compiler() else None
    columns = ir.trace_columns()[1:]
    try:
        assert tuple(module.COLUMNS) == columns
        for name, trace in traces(ir, seed).items():
            interpreter = Interpreter(ir)
            python = module.Controller()
            if cpp is not None:
                cpp.fn["reset"](cpp.handle)
            for cycle, values in enumerate(trace):
                interpreter.step_values(values)
                python.step_values(values)
                expected = interpreter.row()
                got = python.row()
                for column, a, b in zip(columns, expected, got, strict=True):
                    assert same_bits(a, b), (name, cycle, column, a, b)
                if cpp is not None:
                    cpp.step_values(values)
                    for column, a, b in zip(columns, expected, cpp.row(), strict=True):
                        assert close(a, b), (name, cycle, column, a, b)
            assert _flat(python.outputs) == pytest.approx(_flat(interpreter.outputs),
                                                          nan_ok=True)
            assert python.signals.keys() == interpreter.signals.keys()
    finally:
        if cpp is not None:
            cpp.close()


@pytest.mark.parametrize("fixture", FIXTURE_FILES)
def test_fixtures_agree(fixture: str) -> None:
    _check(load_ir(FIXTURES / fixture), seed=11)


@pytest.mark.parametrize("example", EXAMPLES)
def test_examples_agree(example: str) -> None:
    """The examples use every behaviour skill of the library, generated inline."""
    _check(load_ir(ROOT / "examples" / example / "network.yaml"), seed=5)


@pytest.mark.parametrize(("behaviours", "seed", "groups", "profile"), RANDOM_NETWORKS)
def test_random_networks_agree(tmp_path, behaviours: int, seed: int, groups: bool,
                               profile: str) -> None:
    path = write_network(tmp_path, behaviours, seed, groups=groups, profile=profile)
    _check(load_ir(path), seed=seed)


TUNED = (("turn_and_stop", FIXTURES / "turn_and_stop.yaml",
          (("beta_max", 0.4), ("stop.d_slow", 2.0))),
         # params of a skill that is generated inline
         ("skills", ROOT / "examples" / "04_skills_wall_follower" / "network.yaml",
          (("follow_wall.k_distance", 0.7), ("follow_wall.omega_max", 0.3))))


@pytest.mark.parametrize(("network", "tuned"), [(path, tuned) for _, path, tuned in TUNED],
                         ids=[name for name, _, _ in TUNED])
def test_params_and_reset_agree(network: Path, tuned) -> None:
    """Live-tuned params and reset act the same in all three."""
    ir = load_ir(network)
    module = load_python(ir)
    interpreter = Interpreter(ir)
    python = module.Controller()
    cpp = CppController(ir) if have_compiler() else None
    trace = traces(ir, 3)["random"]
    for key, value in tuned:
        interpreter.set_param(key, value)
        python.set_param(key, value)
        if cpp is not None:
            assert cpp.fn["set_param"](cpp.handle, key.encode(), value) == 0
    assert python.params == interpreter.params
    for values in trace[:20]:
        interpreter.step_values(values)
        python.step_values(values)
        if cpp is not None:
            cpp.step_values(values)
    interpreter.reset()
    python.reset()
    if cpp is not None:
        cpp.fn["reset"](cpp.handle)
        assert cpp.fn["set_param"](cpp.handle, b"no_such_param", 1.0) == -1
    for values in trace[20:]:
        interpreter.step_values(values)
        python.step_values(values)
        assert all(same_bits(a, b) for a, b in zip(interpreter.row(), python.row(), strict=True))
        if cpp is not None:
            cpp.step_values(values)
            assert all(close(a, b) for a, b in zip(interpreter.row(), cpp.row(), strict=True))
    with pytest.raises(KeyError):
        python.set_param("no_such_param", 1.0)
    if cpp is not None:
        cpp.close()


def test_params_tuned_between_cycles_agree(tmp_path) -> None:
    """Values of params only (hoisted in C++) follow a param written between cycles."""
    if not have_compiler():
        pytest.skip("no C++ compiler")
    from ib2c.codegen.cpp_target import cpp_model

    # a size and seed of its own: two networks of one name in a process share template statics
    ir = load_ir(write_network(tmp_path, 33, 21, profile="heavy"))
    assert cpp_model(ir, ()).hoisted, "the network should have values of params only"
    keys = [spec.key for spec in ir.params]
    interpreter, cpp = Interpreter(ir), CppController(ir)
    try:
        rng = random.Random(9)
        for cycle, values in enumerate(traces(ir, 4)["random"]):
            if cycle % 10 == 5:  # every param once in a while, several at a time
                for key in rng.sample(keys, min(3, len(keys))):
                    value = rng.uniform(-2.0, 2.0)
                    interpreter.set_param(key, value)
                    assert cpp.fn["set_param"](cpp.handle, key.encode(), value) == 0
            interpreter.step_values(values)
            cpp.step_values(values)
            for a, b in zip(interpreter.row(), cpp.row(), strict=True):
                assert close(a, b), (cycle, a, b)
    finally:
        cpp.close()
