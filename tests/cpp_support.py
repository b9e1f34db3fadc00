"""Compile and run small C++ programs from tests (C++ counterparts, generated code)."""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
INCLUDES = (ROOT / "library" / "cpp" / "include", ROOT / "runtime" / "cpp" / "include")
BUILD = ROOT / ".build" / "cpp-tests"
FLAGS = ("-std=c++17", "-O1", "-Wall", "-Wextra", "-Wpedantic", "-Werror")


def compiler() -> str:
    """The C++ compiler to use (g++ unless CXX names another)."""
    return os.environ.get("CXX", "g++")


def have_compiler() -> bool:
    """Tell whether a C++ compiler is on PATH."""
    return shutil.which(compiler()) is not None


def compile_cpp(source: str, extra_flags: tuple[str, ...] = ()) -> Path:
    """Compile one translation unit given as text; return the executable's path.

    Builds are cached by the hash of the source, the flags and the headers' contents, so a
    test suite that compiles the same program twice pays once.
    """
    headers = b"".join(
        p.read_bytes() for inc in INCLUDES if inc.exists() for p in sorted(inc.rglob("*.hpp"))
    )
    key = hashlib.sha256(source.encode() + repr(extra_flags).encode() + headers).hexdigest()[:16]
    BUILD.mkdir(parents=True, exist_ok=True)
    exe = BUILD / f"prog_{key}"
    if exe.exists():
        return exe
    # Parallel workers may build the same program: each writes files of its own, then renames.
    own = f"{os.getpid()}"
    src = BUILD / f"prog_{key}.{own}.cpp"
    src.write_text(source)
    temporary = f"{exe}.{own}.tmp"
    cmd = [compiler(), *FLAGS, *extra_flags, *(f"-I{inc}" for inc in INCLUDES),
           str(src), "-o", temporary, "-lm"]
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError(f"C++ compilation failed:\n{' '.join(cmd)}\n{result.stderr}")
    os.replace(temporary, exe)
    return exe


def run_numbers(exe: Path, numbers: list[float] | list[list[float]]) -> list[list[float]]:
    """Feed whitespace-separated numbers (one row per line) to `exe`; parse its rows back.

    The program prints one row of numbers per line with `%.17g`.
    """
    rows = numbers if numbers and isinstance(numbers[0], list) else [numbers]
    text = "\n".join(" ".join(repr(float(v)) for v in row) for row in rows) + "\n"
    result = subprocess.run([str(exe)], input=text, capture_output=True, text=True, timeout=60)
    if result.returncode != 0:
        raise AssertionError(f"{exe} failed ({result.returncode}):\n{result.stderr}")
    return [[float(v) for v in line.split()] for line in result.stdout.splitlines() if line.strip()]
