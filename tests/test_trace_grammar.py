"""One number grammar for input traces: `ib2c trace`, the generated Python and C++ agree.

Every cell below goes through all three readers; each must accept exactly the cells the
others accept and read the same double (NaN as NaN).
"""

from __future__ import annotations

import io
import math
import struct
import subprocess

import pytest

from ib2c.runtime.trace_csv import TraceError, read_inputs
from tests.codegen_support_hostile import network_text
from tests.cpp_support import have_compiler
from tests.test_codegen_support import (
    compile_cpp_dir,
    controller_sources,
    generated_dir,
    load_ir,
    load_python,
)

ACCEPTED = ["0", "-0", "+1", "1.", ".5", "-.5e-3", "1e5", "1E+05", "007", "1e400", "-1e400",
            "4e-320", "nan", "NaN", "-nan", "+inf", "-Inf", "infinity", "-INFINITY",
            "  2.5\t", "0.1", "123456789012345678901234567890"]
REJECTED = ["", " ", "0x1p3", "0X10", "nan(123)", "1_0", "\u0661", "\uff11", "1e", "e5", ".",
            "+", "--1", "1.2.3", '"1"', "inff", "in", "nana", "1 2", "1\r2", "1\x00",
            "\u00a01", "1d0", "0b1", "∞", "1e+", "+-1"]


def _bits(value: float) -> tuple:
    return ("nan",) if math.isnan(value) else struct.unpack("<q", struct.pack("<d", value))


@pytest.fixture(scope="module")
def network(tmp_path_factory):
    path = tmp_path_factory.mktemp("grammar") / "grammar.yaml"
    path.write_text(network_text("grammar", "A pass-through."), encoding="utf-8")
    return load_ir(path)


def _ours(text: str) -> float | None:
    try:
        return read_inputs(io.StringIO(text, newline=""), ("x",), "in.csv")[0][0]
    except TraceError:
        return None


def _generated_python(module, text: str) -> float | None:
    try:
        return module._read_inputs(io.StringIO(text, newline=""), "in.csv")[0][0]
    except ValueError:
        return None


def _readers(network):
    module = load_python(network)
    readers = {"ours": _ours, "python": lambda text: _generated_python(module, text)}
    if have_compiler():
        directory = generated_dir(network, "cpp")
        exe = compile_cpp_dir(directory, ("main.cpp", *controller_sources(network)), "trace",
                              ("-O1",))

        def cpp(text: str) -> float | None:
            run = subprocess.run([str(exe)], input=text.encode("utf-8", "surrogateescape"),
                                 capture_output=True)
            if run.returncode != 0:
                assert b"is not a number" in run.stderr, run.stderr
                return None
            return float(run.stdout.decode().splitlines()[1].split(",")[1])

        readers["cpp"] = cpp
    return readers


def test_every_reader_takes_the_same_numbers(network):
    readers = _readers(network)
    for cell in ACCEPTED:
        text = f"x,other\n{cell},1\n"
        values = {name: read(text) for name, read in readers.items()}
        assert all(v is not None for v in values.values()), (cell, values)
        expected = float(cell)
        assert {name: _bits(v) for name, v in values.items()} == \
            {name: _bits(expected) for name in values}, cell
    for cell in REJECTED:
        text = f"x,other\n{cell},1\n"
        values = {name: read(text) for name, read in readers.items()}
        assert all(v is None for v in values.values()), (cell, values)


def test_line_ends_and_blank_rows_read_alike(network):
    readers = _readers(network)
    for text, expected in [("x\r\n1\r\n", 1.0), ("x,y\n\n , \n2,zz\n", 2.0),
                           ("y, x \n7,3", 3.0)]:
        for name, read in readers.items():
            assert read(text) == expected, (name, text)
    for text in ["x\n1\r\r\n", "x\n1\r"]:
        assert all(read(text) is None for read in readers.values()), text


def test_a_message_quotes_a_bad_cell_briefly():
    with pytest.raises(TraceError) as error:
        read_inputs(io.StringIO("x\n" + "\x1b[2J" + "9" * 100 + "\n", newline=""), ("x",),
                    "in.csv")
    message = str(error.value)
    assert message.startswith("in.csv:2:1: `\\x1b[2J") and "\x1b" not in message
    assert len(message) < 120
    with pytest.raises(TraceError) as error:
        read_inputs(io.StringIO(",".join(f"c{k}" for k in range(1000)) + "\n", newline=""),
                    ("x",), "in.csv")
    assert "and 992 more" in str(error.value) and len(str(error.value)) < 200
