"""Failure classes the fuzzer still finds in code that is being fixed elsewhere.

Each entry is the start of a failure class (`tests.fuzz.case.failure_class`) with the file it
points into. `tests/test_fuzz.py` accepts failures of these classes (reporting them as an
expected failure) and fails on any other; `make fuzz` lists them apart. Remove an entry once
its cause is fixed: the list is meant to become empty.
"""

from __future__ import annotations

OPEN_CLASSES: tuple[str, ...] = ()


def is_open(signature: str) -> bool:
    """Whether a failure class is one of OPEN_CLASSES."""
    return any(signature.startswith(prefix) for prefix in OPEN_CLASSES)
