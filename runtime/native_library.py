"""A C++ source of the runtime compiled once into the user's cache and loaded with ctypes.

The compiled kernels (`ib2c.runtime.native_cast`, `ib2c.runtime.native_text`) are built on
first use with the C++ compiler the compiled controllers use (`compiler()`), into
`CACHE/native/NAME-HASH.so` (the hash of the source, the flags and the compiler's path; built
aside and renamed into place, so parallel runs never load half a file; a file in the cache
that does not load is built again). Without a compiler, when the build fails, or with the
kernel's switch set to `0` in the environment, there is no library and the caller takes its
Python path.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import subprocess
from pathlib import Path

from ib2c.designer.check_cache import cache_folder
from ib2c.runtime.compiled_controller import compiler

SOURCES = Path(__file__).resolve().parent / "cpp"
FLAGS = ("-std=c++17", "-O2", "-ffp-contract=off", "-fPIC", "-shared")


def native_library(name: str, symbol: str, switch: str) -> ctypes.CDLL | None:
    """The library built from `SOURCES/NAME.cpp` that holds `symbol`, or None.

    Args:
        name: the source's stem.
        symbol: a function the library must export (a library without it is built again).
        switch: the environment variable that turns the kernel off when `0`.
    """
    if os.environ.get(switch, "1") == "0":
        return None
    cxx = compiler()
    if cxx is None:
        return None
    try:
        library = library_path(name, cxx)
    except OSError:
        return None
    loaded = _load(library, symbol) if library.exists() else None
    # Not built yet, or a damaged file in the cache: built (again).
    if loaded is None and (not _build(cxx, SOURCES / f"{name}.cpp", library)
                           or (loaded := _load(library, symbol)) is None):
        return None
    return loaded


def library_path(name: str, cxx: str) -> Path:
    """Where the library `name` built by the compiler `cxx` lives (OSError: no source)."""
    digest = hashlib.sha256(b"\0".join([(SOURCES / f"{name}.cpp").read_bytes(), cxx.encode(),
                                        *map(str.encode, FLAGS)]))
    return cache_folder() / "native" / f"{name}-{digest.hexdigest()[:16]}.so"


def _load(library: Path, symbol: str) -> ctypes.CDLL | None:
    """The built library, or None when it does not load or lacks `symbol`."""
    try:
        loaded = ctypes.CDLL(str(library))
        getattr(loaded, symbol)
    except (OSError, AttributeError):
        return None
    return loaded


def _build(cxx: str, source: Path, library: Path) -> bool:
    """Compile `source` into `library`; False when that cannot be done."""
    aside = library.with_name(f"{library.name}.{os.getpid()}.tmp")
    try:
        library.parent.mkdir(parents=True, exist_ok=True)
        done = subprocess.run([cxx, *FLAGS, str(source), "-o", str(aside)],
                              capture_output=True, timeout=120)
        if done.returncode != 0:
            return False
        os.replace(aside, library)
        return True
    except (OSError, subprocess.SubprocessError):
        return False
    finally:
        aside.unlink(missing_ok=True)
