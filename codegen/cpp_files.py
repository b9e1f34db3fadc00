"""The files of a C++ output folder: controller, `main`, CMake file and the headers they need.

The folder is self-contained: the runtime headers (`ib2c/*.hpp`) and the C++ skill headers
the network uses, with every header they include in turn, are copied under `include/`, so it
builds on a computer without ib2c.
"""

from __future__ import annotations

import re
from pathlib import Path

import jinja2

from ib2c.codegen.cpp_notes import annotate
from ib2c.codegen.cpp_target import cpp_model
from ib2c.codegen.errors import CodegenError

RUNTIME_INCLUDE = Path(__file__).resolve().parent.parent / "runtime" / "cpp" / "include"
LIBRARY_INCLUDE = Path(__file__).resolve().parent.parent / "library" / "cpp" / "include"
RUNTIME_HEADERS = ("ib2c/abi.hpp", "ib2c/fusion.hpp", "ib2c/language.hpp", "ib2c/math.hpp",
                   "ib2c/meta.hpp", "ib2c/monitors.hpp")
# Stand-ins for the standard headers on toolchains without libstdc++ (avr-gcc), put on the
# include path by such builds only (-I include/ib2c/freestanding).
FREESTANDING_HEADERS = tuple(f"ib2c/freestanding/{name}" for name in (
    "algorithm", "array", "cmath", "cstddef", "cstdint", "cstring", "limits", "new",
    "type_traits", "utility"))
_INCLUDE = re.compile(r'^\s*#\s*include\s+"(ib2c/[^"]+)"', re.MULTILINE)


def _include_roots() -> tuple[Path, ...]:
    """Where headers are found: beside the package (installed) or in the source tree."""
    from ib2c import library, runtime

    roots = [Path(runtime.__file__).resolve().parent / "cpp" / "include",
             Path(library.__file__).resolve().parent / "cpp" / "include",
             RUNTIME_INCLUDE, LIBRARY_INCLUDE]
    return tuple(dict.fromkeys(root for root in roots if root.is_dir()))


def header_text(relative: str) -> str:
    """The text of a header named like `ib2c/fusion.hpp`."""
    for root in _include_roots():
        path = root / relative
        if path.is_file():
            return path.read_text(encoding="utf-8")
    raise FileNotFoundError(f"header {relative} not found under {_include_roots()}")


def headers_closure(names: tuple[str, ...]) -> dict[str, str]:
    """The headers and everything they include (quoted `ib2c/...` includes), by name."""
    found: dict[str, str] = {}
    pending = list(names)
    while pending:
        name = pending.pop(0)
        if name in found:
            continue
        text = header_text(name)
        found[name] = text
        pending += _INCLUDE.findall(text)
    return dict(sorted(found.items()))


def cpp_files(ir, env: jinja2.Environment, provenance: tuple[str, ...],
              monitors: bool, serial: bool = False) -> dict[str, str]:
    """Every file of the output folder as relative path → text.

    With `serial`, also `serial_main.cpp`, the controller against a robot's firmware over the
    serial link, its CMake target and README section and `ib2c/serial_link.hpp`.

    Raises:
        CodegenError: with `serial`, when the network's dt is not a whole number of
            milliseconds from 1 to 65 535 (the HELLO's period field).
    """
    model = annotate(cpp_model(ir, provenance, monitors), ir)
    files = {
        f"{model.file_base}.hpp": env.get_template("cpp_header.hpp.j2").render(model=model),
        f"{model.file_base}_c.h": env.get_template("cpp_c_header.h.j2").render(model=model),
        f"{model.file_base}.cpp": env.get_template("cpp_source.cpp.j2").render(model=model),
        f"{model.file_base}_c.cpp": env.get_template("cpp_c_source.cpp.j2").render(model=model),
        f"{model.file_base}_float_c.cpp":
            env.get_template("cpp_float_c_source.cpp.j2").render(model=model),
        "main.cpp": env.get_template("cpp_main.cpp.j2").render(model=model),
        "CMakeLists.txt": env.get_template("CMakeLists.txt.j2").render(model=model),
        "cmake/arm-none-eabi.cmake":
            env.get_template("cpp_toolchain_arm.cmake.j2").render(model=model),
        "README.md": env.get_template("cpp_readme.md.j2").render(model=model),
    }
    part_template = env.get_template("cpp_part.cpp.j2")
    for unit in model.units:
        files[unit.file] = part_template.render(model=model, unit=unit)
    headers = RUNTIME_HEADERS + model.headers
    if serial:
        headers += _serial_files(ir, env, model, files)
    for name, text in headers_closure(headers).items():
        files[f"include/{name}"] = text
    for name in FREESTANDING_HEADERS:
        files[f"include/{name}"] = header_text(name)
    return files


def _serial_files(ir, env: jinja2.Environment, model, files: dict[str, str]) -> tuple[str, ...]:
    """Add the serial main and its CMake and README parts to `files`; the headers it needs."""
    period_ms = round(ir.dt * 1000.0)
    if not (1 <= period_ms <= 65535 and abs(period_ms - ir.dt * 1000.0) < 1e-6):
        raise CodegenError(f"--serial needs a dt of whole milliseconds from 0.001 to 65.535 s, "
                           f"not {ir.dt!r}")
    values = {"model": model, "period": repr(float(ir.dt)), "period_ms": period_ms}
    files["serial_main.cpp"] = env.get_template("cpp_serial_main.cpp.j2").render(**values)
    files["CMakeLists.txt"] += env.get_template("cpp_serial_cmake.txt.j2").render(**values)
    files["README.md"] += env.get_template("cpp_serial_readme.md.j2").render(**values)
    return ("ib2c/serial_link.hpp",)
