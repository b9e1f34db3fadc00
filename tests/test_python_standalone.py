"""`ib2c generate --lang python --standalone`: the module runs on plain CPython without ib2c.

Each example without library skills is generated standalone, copied alone into an empty
folder and run there as a script under `python -S` (no site-packages, so no ib2c and no
numpy) on an input trace of seeded random values with the special ones mixed in; its output
trace must equal the interpreter's bit for bit. The module generated without the switch,
run the same way, fails for want of ib2c: the check can tell the two apart.
"""

from __future__ import annotations

import math
import random
import struct
import subprocess
import sys

import pytest

from ib2c.codegen.errors import CodegenError
from ib2c.codegen.naming import python_file_base
from ib2c.codegen.writer import render
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.runtime.trace_csv import format_number
from tests.test_codegen_support import ROOT, load_ir

NETWORKS = sorted((ROOT / "examples").glob("*/network.yaml"))
SPECIAL = (0.0, -0.0, 1.0, 0.5, math.inf, -math.inf, math.nan, 1e308, -5e-324)


def _standalone_or_none(ir):
    try:
        return render(ir, "python", standalone=True)
    except CodegenError:
        return None


def _inputs(ir, cycles: int = 60) -> list[list[float]]:
    rng = random.Random(7)
    columns = ir.input_columns()
    return [[rng.choice(SPECIAL) if rng.random() < 0.1 else rng.uniform(-2.0, 3.0)
             for _ in columns] for _ in range(cycles)]


def _run_alone(files: dict[str, str], name: str, rows: list[list[float]], columns, folder):
    for relative, text in files.items():
        (folder / relative).write_text(text)
    trace = ",".join(columns) + "\n" + "".join(
        ",".join(format_number(v) for v in row) + "\n" for row in rows)
    return subprocess.run([sys.executable, "-S", str(folder / name)], input=trace,
                          capture_output=True, text=True, cwd=folder, timeout=60,
                          env={"PATH": "/usr/bin:/bin"})


def _bits(value: float) -> bytes:
    return b"nan" if value != value else struct.pack("<d", value)


@pytest.mark.parametrize("network", NETWORKS, ids=lambda p: p.parent.name)
def test_a_standalone_module_runs_without_ib2c_and_agrees_bit_for_bit(network, tmp_path):
    ir = load_ir(network)
    files = _standalone_or_none(ir)
    if files is None:
        pytest.skip("uses library skills or numpy: refused, as tested below")
    text = "".join(files.values())
    assert "ib2c" not in "".join(line for line in text.splitlines(keepends=True)
                                 if line.startswith(("import", "from")))
    rows = _inputs(ir)
    name = f"{python_file_base(ir.name)}.py"
    result = _run_alone(files, name, rows, ir.input_columns(), tmp_path)
    assert result.returncode == 0, result.stderr[-2000:]
    lines = result.stdout.splitlines()
    assert lines[0].split(",") == list(ir.trace_columns())
    interpreter = Interpreter(ir)
    for row, line in zip(rows, lines[1:], strict=True):
        interpreter.step_values(row)
        got = [float(cell) for cell in line.split(",")[1:]]
        assert list(map(_bits, got)) == list(map(_bits, interpreter.row()))


def test_without_the_switch_the_module_needs_ib2c(tmp_path):
    ir = load_ir(ROOT / "examples" / "01_turn_and_stop" / "network.yaml")
    name = f"{python_file_base(ir.name)}.py"
    result = _run_alone(render(ir, "python"), name, _inputs(ir, 2), ir.input_columns(), tmp_path)
    assert result.returncode != 0 and "No module named 'ib2c'" in result.stderr


def test_networks_with_library_skills_are_refused():
    ir = load_ir(ROOT / "examples" / "04_skills_wall_follower" / "network.yaml")
    with pytest.raises(CodegenError, match="library skills"):
        render(ir, "python", standalone=True)
    with pytest.raises(CodegenError, match="needs --lang python"):
        render(ir, "cpp", standalone=True)


def test_the_vendored_functions_are_mathfn_s_own():
    from ib2c.codegen.python_standalone import PREFIX, vendored_source
    from ib2c.library import mathfn

    names = ["div", "power", "hypot", "ramp", "wrap_angle", "atan2", "sigmoid"]
    namespace = {"_math": math}
    exec(vendored_source(names), namespace)
    rng = random.Random(3)
    values = [*SPECIAL, *(rng.uniform(-10.0, 10.0) for _ in range(40))]
    for name in names:
        ours, theirs = namespace[PREFIX + name], getattr(mathfn, name)
        arity = theirs.__code__.co_argcount
        for _ in range(200):
            args = [rng.choice(values) for _ in range(arity)]
            assert _bits(ours(*args)) == _bits(theirs(*args)), (name, args)
