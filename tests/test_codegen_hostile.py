"""Hostile text in a network never becomes code: docs, file names and network names.

Every payload here would run (or break the build) if the generator copied text into a
comment or a docstring verbatim. The generated files must compile or import, contain no
byte of it outside a literal, execute nothing of it, and give the exact text back.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

from ib2c.codegen.naming import cpp_file_base, python_file_base
from ib2c.codegen.writer import render, write
from tests.codegen_support_hostile import (
    HOSTILE_DOCS,
    HOSTILE_FILE_NAMES,
    network_text,
    outside_c_literals,
    python_code_tokens,
)
from tests.cpp_support import compiler, have_compiler
from tests.test_codegen_support import load_ir

CPP_FLAGS = ("-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-ffp-contract=off")


def _build(tmp_path: Path, doc: str, file_name: str = "net.yaml", name: str = "hostile"):
    path = tmp_path / file_name
    path.write_text(network_text(name, doc), encoding="utf-8")
    return load_ir(path)


def _import(path: Path):
    spec = importlib.util.spec_from_file_location(f"hostile_{abs(hash(path))}", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("doc", HOSTILE_DOCS, ids=range(len(HOSTILE_DOCS)))
def test_python_keeps_a_hostile_doc_in_its_docstring(tmp_path, doc):
    sentinel = tmp_path / "SENTINEL"
    doc = doc.replace("SENTINEL", str(sentinel))
    ir = _build(tmp_path, doc)
    files = render(ir, "python")
    text = files["hostile.py"]
    assert text.isascii()
    assert not {"__import__", "pathlib", "import pathlib"} & set(python_code_tokens(text))
    write(files, tmp_path / "out")
    module = _import(tmp_path / "out" / "hostile.py")
    assert not sentinel.exists()
    assert module.__doc__.startswith(f"Controller of the `hostile` network: {doc}\n")
    assert module.Controller().step({"x": 0.5})["y"] == 0.5


@pytest.mark.parametrize("file_name", HOSTILE_FILE_NAMES, ids=range(len(HOSTILE_FILE_NAMES)))
def test_python_holds_a_hostile_file_name_only_as_a_literal(tmp_path, file_name):
    sentinel = tmp_path / "SENTINEL"
    file_name = file_name.replace("SENTINEL", "sentinel")
    ir = _build(tmp_path, "plain", file_name)
    files = render(ir, "python")
    assert file_name not in files["hostile.py"]
    assert "pathlib" not in python_code_tokens(files["hostile.py"])
    write(files, tmp_path / "out")
    module = _import(tmp_path / "out" / "hostile.py")
    assert not sentinel.exists()
    assert module.SOURCES[0][0] == file_name


@pytest.mark.skipif(not have_compiler(), reason="needs a C++ compiler")
def test_cpp_keeps_hostile_docs_and_file_names_as_literals(tmp_path):
    sentinel = tmp_path / "SENTINEL"
    doc = "".join(HOSTILE_DOCS).replace("SENTINEL", str(sentinel))
    file_name = HOSTILE_FILE_NAMES[0]
    ir = _build(tmp_path, doc, file_name)
    files = render(ir, "cpp")
    for name, text in files.items():
        if name.startswith(("hostile", "main", "CMake", "README")):
            assert text.isascii(), name
            code = outside_c_literals(text)
            assert "system" not in code and "#define T" not in code, name
    out = tmp_path / "out"
    write(files, out)
    program = out / "print_description.cpp"
    program.write_text('#include <cstdio>\n#include "hostile.hpp"\n'
                       "int main() {\n"
                       "  std::fputs(hostile::kDescription, stdout);\n"
                       '  std::fputs("\\n--\\n", stdout);\n'
                       "  std::fputs(hostile::kSources[0][0], stdout);\n"
                       "  return hostile::kSources[1][0] == nullptr ? 0 : 3;\n}\n")
    exe = out / "print_description"
    sources = [str(out / s) for s in ("hostile.cpp", "hostile_part0.cpp", "print_description.cpp")]
    # -trigraphs: a `??/` in the doc must not turn into a backslash either.
    result = subprocess.run([compiler(), *CPP_FLAGS, "-trigraphs", f"-I{out}",
                             f"-I{out / 'include'}", *sources, "-o", str(exe)],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[:3000]
    run = subprocess.run([str(exe)], capture_output=True)
    assert run.returncode == 0
    description, _, source = run.stdout.partition(b"\n--\n")
    # A C string ends at NUL: what precedes it must be exact.
    assert description == doc.encode().split(b"\0")[0]
    assert source == file_name.encode().split(b"\0")[0]
    assert not sentinel.exists()


@pytest.mark.parametrize("name", ["main", "ib2c", "csv", "sys", "numpy", "README", "class"])
def test_network_names_do_not_collide_with_files_or_modules(tmp_path, name):
    python = render(_build(tmp_path, "plain", name=name), "python")
    (module,) = python
    assert module == f"{python_file_base(name)}.py"
    assert Path(module).stem not in sys.stdlib_module_names | {"ib2c", "numpy"}
    write(python, tmp_path / "py")
    # Run as a script from its own folder: the folder is first on sys.path, so a module
    # named like a package it imports would import itself.
    run = subprocess.run([sys.executable, module], cwd=tmp_path / "py", input="x\n0.25\n",
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.splitlines()[1].startswith("0,0.25")
    cpp = render(_build(tmp_path, "plain", name=name), "cpp")
    base = cpp_file_base(name)
    assert {f"{base}.hpp", f"{base}_c.h", f"{base}.cpp", "main.cpp"} <= set(cpp)
    assert len({file.lower() for file in cpp}) == len(cpp)


@pytest.mark.skipif(not have_compiler(), reason="needs a C++ compiler")
def test_a_network_called_main_links(tmp_path):
    out = tmp_path / "out"
    write(render(_build(tmp_path, "plain", name="main"), "cpp"), out)
    sources = sorted(str(p) for p in out.glob("*.cpp"))
    exe = out / "trace"
    result = subprocess.run([compiler(), *CPP_FLAGS, f"-I{out}", f"-I{out / 'include'}",
                             *sources, "-o", str(exe)], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[:3000]
    run = subprocess.run([str(exe)], input="x\n0.25\n", capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert run.stdout.splitlines()[1].startswith("0,0.25")
