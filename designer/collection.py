"""Fewer garbage collections while a large network is built and checked.

Building and checking allocate millions of small objects that all stay alive (YAML nodes,
expression trees, IR, z3 terms), so the collector's default thresholds run a full collection
again and again over a heap that only grows: at 10000 behaviours that made the build a third
slower. Raising the first threshold for the duration keeps collections rare; cycles are still
collected, and the thresholds are restored afterwards.

>>> import gc
>>> before = gc.get_threshold()
>>> with fewer_collections():
...     gc.get_threshold()[0]
100000
>>> gc.get_threshold() == before
True
"""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator

_FIRST_THRESHOLD = 100_000  # allocations between young collections (default 700)


@contextlib.contextmanager
def fewer_collections() -> Iterator[None]:
    """Raise the collector's first threshold inside the block."""
    thresholds = gc.get_threshold()
    gc.set_threshold(_FIRST_THRESHOLD, *thresholds[1:])
    try:
        yield
    finally:
        gc.set_threshold(*thresholds)
