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
>>> with no_collections():
...     gc.isenabled()
False
>>> gc.isenabled()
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


@contextlib.contextmanager
def no_collections() -> Iterator[None]:
    """No collection inside the block (the collector's state is restored after it).

    For work whose results must not depend on when the collector runs: z3 reuses the ids
    of freed terms and breaks ties by ids, so a solver query at the edge of its resource
    limit decided differently depending on whether a collection had freed (cyclic) garbage
    holding terms just before it — at 2000 behaviours the flow rule's W409 notes came out
    97, 98 or 99 with the first threshold at 50, 700 or 100 000.
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()
