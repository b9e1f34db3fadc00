"""The ray cast of `WorldGeometry` compiled: the same doubles as the numpy code, sooner.

A scan of the flagship's 241 rays against the 40 edges and 3 circles of its world took
about 137 µs in numpy, most of it passes over ten thousand (ray, edge) pairs (30 µs compiled),
and about 500 µs in the office's 88 edges (53 µs compiled); the flagship's control loop on
pymunk spent a sixth of its time in it. `runtime/cpp/ray_cast.cpp` does the same operations
in the same order for every pair (no fused multiply-adds, no fast-math), so both give the
same doubles; the final masking and `arccos` stay numpy's. It is compiled on first use
into the cache (`ib2c.runtime.native_library`); without a compiler, when the build fails, or
with `IB2C_NATIVE_CAST=0`, `native_cast()` is None and the numpy code casts.
"""

from __future__ import annotations

import ctypes
import functools
from collections.abc import Callable
from pathlib import Path

from ib2c.runtime import native_library

CastKernel = Callable[..., None]


@functools.cache
def native_cast() -> CastKernel | None:
    """The compiled kernel `ib2c_ray_cast`, or None (see the module docstring)."""
    library = native_library.native_library("ray_cast", "ib2c_ray_cast", "IB2C_NATIVE_CAST")
    if library is None:
        return None
    kernel = library.ib2c_ray_cast
    # Counts and the addresses of C-contiguous float64 arrays (the caller keeps them alive).
    count, address = ctypes.c_int64, ctypes.c_void_p
    kernel.argtypes = [count, address, address, count, *[address] * 6, count, *[address] * 4,
                       address, address]
    kernel.restype = None
    return kernel


def library_path(cxx: str) -> Path:
    """Where the kernel built by the compiler `cxx` lives in the cache (OSError: no source)."""
    return native_library.library_path("ray_cast", cxx)
