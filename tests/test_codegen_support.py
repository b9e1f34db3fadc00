"""Shared helpers of the codegen tests: generate, import, compile and drive controllers.

C++ builds are cached under `.build/codegen/` by the hash of the generated sources and the
flags, so each network compiles once however many tests use it.
"""

from __future__ import annotations

import ctypes
import hashlib
import importlib.util
import math
import os
import shutil
import subprocess
from pathlib import Path

from ib2c.codegen.naming import python_file_base
from ib2c.codegen.writer import render, write
from ib2c.designer.ir import NetworkIR
from ib2c.designer.resolve import build
from tests.cpp_support import compiler

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = ROOT / "tests" / "fixtures"
BUILD = ROOT / ".build" / "codegen"
WARNINGS = ("-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-ffp-contract=off")


def load_ir(path: Path | str) -> NetworkIR:
    """The IR of a network file (resolution errors fail the test)."""
    result = build(path)
    assert result.ir is not None, [d.message for d in result.diagnostics if d.is_error]
    return result.ir


def generated_dir(ir: NetworkIR, language: str, monitors: bool = False) -> Path:
    """Write the generated files into a cache folder named by their hash; return it."""
    files = render(ir, language, monitors=monitors)
    digest = hashlib.sha256(repr(sorted(files.items())).encode()).hexdigest()[:16]
    directory = BUILD / f"{ir.name}-{language}-{digest}"
    if not directory.exists():
        # Parallel test workers may build the same folder: write aside, then rename.
        temporary = directory.with_name(f"{directory.name}.{os.getpid()}.tmp")
        shutil.rmtree(temporary, ignore_errors=True)
        write(files, temporary)
        try:
            temporary.rename(directory)
        except OSError:
            shutil.rmtree(temporary, ignore_errors=True)
    return directory


def load_python(ir: NetworkIR, monitors: bool = False):
    """Import the generated Python module of `ir` (not registered in sys.modules)."""
    directory = generated_dir(ir, "python", monitors)
    path = directory / f"{python_file_base(ir.name)}.py"
    spec = importlib.util.spec_from_file_location(f"generated_{directory.name}", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def controller_sources(ir: NetworkIR) -> tuple[str, ...]:
    """The controller's translation units in a generated folder (without `main.cpp`)."""
    from ib2c.codegen.cpp_target import cpp_model

    return cpp_model(ir, ()).sources


def compile_cpp_dir(directory: Path, sources: tuple[str, ...], output: str,
                    flags: tuple[str, ...] = (), cxx: str | None = None) -> Path:
    """Compile sources of a generated folder into `output` there (cached); return its path."""
    tag = hashlib.sha256(repr((sources, flags, cxx)).encode()).hexdigest()[:10]
    target = directory / f"{output}-{tag}"
    if target.exists():
        return target
    cmd = [cxx or compiler(), *WARNINGS, *flags, f"-I{directory}", f"-I{directory / 'include'}",
           *(str(directory / s) for s in sources), "-o", f"{target}.{os.getpid()}.tmp"]
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError(f"C++ compilation failed:\n{' '.join(cmd)}\n{result.stderr[:4000]}")
    os.replace(f"{target}.{os.getpid()}.tmp", target)
    return target


class CppController:
    """The compiled controller of a network, driven through its C ABI with ctypes."""

    def __init__(self, ir: NetworkIR, monitors: bool = False) -> None:
        directory = generated_dir(ir, "cpp", monitors)
        library = compile_cpp_dir(directory, controller_sources(ir), "lib.so",
                                  ("-O1", "-shared", "-fPIC"))
        self.lib = ctypes.CDLL(str(library))
        from ib2c.codegen.naming import sanitise

        prefix = f"ib2c_{sanitise(ir.name)}"
        self.fn = {name: getattr(self.lib, f"{prefix}_{name}") for name in (
            "create", "destroy", "reset", "step", "row", "get_signals", "set_param",
            "get_param", "input_count", "output_count", "column_count", "signal_count",
            "column_name", "abi_version")}
        self.fn["create"].restype = ctypes.c_void_p
        for name in ("destroy", "reset"):
            self.fn[name].argtypes = [ctypes.c_void_p]
        for name in ("input_count", "output_count", "column_count", "signal_count"):
            self.fn[name].restype = ctypes.c_size_t
        self.fn["column_name"].restype = ctypes.c_char_p
        self.fn["column_name"].argtypes = [ctypes.c_size_t]
        double_p = ctypes.POINTER(ctypes.c_double)
        self.fn["step"].argtypes = [ctypes.c_void_p, double_p, ctypes.c_size_t, double_p,
                                    ctypes.c_size_t]
        self.fn["row"].argtypes = [ctypes.c_void_p, double_p, ctypes.c_size_t]
        self.fn["get_signals"].argtypes = [ctypes.c_void_p, double_p, ctypes.c_size_t]
        self.fn["set_param"].argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_double]
        self.fn["get_param"].argtypes = [ctypes.c_void_p, ctypes.c_char_p, double_p]
        if monitors:
            self.fn["violation_count"] = getattr(self.lib, f"{prefix}_violation_count")
            self.fn["violation_count"].restype = ctypes.c_uint64
            self.fn["violation_count"].argtypes = [ctypes.c_void_p]
        self.handle = self.fn["create"]()
        self.n_inputs = self.fn["input_count"]()
        self.n_outputs = self.fn["output_count"]()
        self.n_columns = self.fn["column_count"]()
        self.inputs = (ctypes.c_double * self.n_inputs)()
        self.outputs = (ctypes.c_double * self.n_outputs)()
        self.columns = (ctypes.c_double * self.n_columns)()

    def step_values(self, values: list[float]) -> None:
        """One cycle."""
        for k, v in enumerate(values):
            self.inputs[k] = v
        code = self.fn["step"](self.handle, self.inputs, self.n_inputs, self.outputs,
                               self.n_outputs)
        assert code == 0

    def row(self) -> list[float]:
        """The trace row of the last cycle."""
        assert self.fn["row"](self.handle, self.columns, self.n_columns) == 0
        return list(self.columns)

    def close(self) -> None:
        """Free the controller."""
        if self.handle:
            self.fn["destroy"](self.handle)
            self.handle = None


def same_bits(a: float, b: float) -> bool:
    """Equal doubles, or both NaN."""
    return repr(a) == repr(b) or (math.isnan(a) and math.isnan(b))


def close(a: float, b: float, tolerance: float = 1e-12) -> bool:
    """Equal within `tolerance` (relative beyond magnitude 1), inf equal to inf, NaN to NaN."""
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= tolerance * max(1.0, abs(a))
