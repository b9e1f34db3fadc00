"""The ray cast of `WorldGeometry` compiled: the same doubles as the numpy code, sooner.

A scan of the flagship's 241 rays against the 40 edges and 3 circles of its world took
about 137 µs in numpy, most of it passes over ten thousand (ray, edge) pairs (30 µs compiled),
and about 500 µs in the office's 88 edges (53 µs compiled); the flagship's control loop on
pymunk spent a sixth of its time in it. `runtime/cpp/ray_cast.cpp` does the same operations
in the same order for every pair (no fused multiply-adds, no fast-math), so both give the
same doubles; the final masking and `arccos` stay numpy's. It is compiled on first use with
the C++ compiler the compiled controllers use (`compiler()`), into
`CACHE/native/ray_cast-HASH.so` (the hash of the source, the flags and the compiler's path;
built aside and renamed into place, so parallel runs never load half a file). Without a
compiler, when the build fails, or with `IB2C_NATIVE_CAST=0`, `native_cast()` is None and
the numpy code casts.
"""

from __future__ import annotations

import ctypes
import functools
import hashlib
import os
import subprocess
from collections.abc import Callable
from pathlib import Path

from ib2c.designer.check_cache import cache_folder
from ib2c.runtime.compiled_controller import compiler

SOURCE = Path(__file__).resolve().parent / "cpp" / "ray_cast.cpp"
FLAGS = ("-std=c++17", "-O2", "-ffp-contract=off", "-fPIC", "-shared")

CastKernel = Callable[..., None]


@functools.cache
def native_cast() -> CastKernel | None:
    """The compiled kernel `ib2c_ray_cast`, or None (see the module docstring)."""
    if os.environ.get("IB2C_NATIVE_CAST", "1") == "0":
        return None
    cxx = compiler()
    if cxx is None:
        return None
    try:
        library = library_path(cxx)
    except OSError:
        return None
    kernel = _load(library) if library.exists() else None
    # Not built yet, or a damaged file in the cache: built (again).
    if kernel is None and (not _build(cxx, library) or (kernel := _load(library)) is None):
        return None
    # Counts and the addresses of C-contiguous float64 arrays (the caller keeps them alive).
    count, address = ctypes.c_int64, ctypes.c_void_p
    kernel.argtypes = [count, address, address, count, *[address] * 6, count, *[address] * 4,
                       address, address]
    kernel.restype = None
    return kernel


def library_path(cxx: str) -> Path:
    """Where the kernel built by the compiler `cxx` lives in the cache (OSError: no source)."""
    digest = hashlib.sha256(b"\0".join([SOURCE.read_bytes(), cxx.encode(),
                                        *map(str.encode, FLAGS)]))
    return cache_folder() / "native" / f"ray_cast-{digest.hexdigest()[:16]}.so"


def _load(library: Path):
    """The kernel of a built library, or None when it does not load."""
    try:
        return ctypes.CDLL(str(library)).ib2c_ray_cast
    except (OSError, AttributeError):
        return None


def _build(cxx: str, library: Path) -> bool:
    """Compile the kernel into `library`; False when that cannot be done."""
    aside = library.with_name(f"{library.name}.{os.getpid()}.tmp")
    try:
        library.parent.mkdir(parents=True, exist_ok=True)
        done = subprocess.run([cxx, *FLAGS, str(SOURCE), "-o", str(aside)],
                              capture_output=True, timeout=120)
        if done.returncode != 0:
            return False
        os.replace(aside, library)
        return True
    except (OSError, subprocess.SubprocessError):
        return False
    finally:
        aside.unlink(missing_ok=True)
