"""Mute native code that prints while it loads (pybullet's build-time banner, on stderr).

The banner is written by C's stdio, so the file descriptors themselves are pointed at
/dev/null, and C's buffers flushed before they are restored: redirecting `sys.stderr` would not
reach it. A Python exception raised inside the block still propagates and is printed after it.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys
from collections.abc import Iterator

DESCRIPTORS = (1, 2)


@contextlib.contextmanager
def muted_native_output() -> Iterator[None]:
    """Standard output and error write to /dev/null inside the block."""
    try:
        sys.stdout.flush()
        sys.stderr.flush()
        saved = [os.dup(fd) for fd in DESCRIPTORS]
    except (OSError, ValueError, AttributeError):  # no descriptors (an embedding host)
        yield
        return
    try:
        with open(os.devnull, "wb") as null:
            for fd in DESCRIPTORS:
                os.dup2(null.fileno(), fd)
            try:
                yield
            finally:
                _flush_c_stdio()
                for fd, copy in zip(DESCRIPTORS, saved, strict=True):
                    os.dup2(copy, fd)
    finally:
        for copy in saved:
            os.close(copy)


def _flush_c_stdio() -> None:
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):  # no C library to ask (not on POSIX)
        pass
