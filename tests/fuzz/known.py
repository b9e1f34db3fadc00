"""Failure classes the fuzzer still finds in code that is being fixed elsewhere.

Each entry is a shell-style pattern of failure classes (`tests.fuzz.case.failure_class`:
kind, then exception or target, then the file and function of the innermost project frame).
`tests/test_fuzz.py` accepts failures of these classes (reporting an expected failure) and
fails on any other; `make fuzz` marks them in its summary. Remove an entry together with the
fix of its cause: the list is meant to become empty.
"""

from __future__ import annotations

from fnmatch import fnmatchcase

OPEN_CLASSES: tuple[str, ...] = ()


def is_open(signature: str) -> bool:
    """Whether a failure class matches one of OPEN_CLASSES.

    >>> is_open("hang:world:designer/yaml_source.py:_subscript_hint")
    True
    >>> is_open("crash:SIGSEGV:designer/yaml_source.py:parse_text")
    False
    """
    return any(fnmatchcase(signature, pattern) for pattern in OPEN_CLASSES)
