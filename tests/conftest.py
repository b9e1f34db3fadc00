"""Shared pytest configuration: the `slow` marker, and reproducible property tests in CI.

In CI (`CI` set in the environment) hypothesis runs derandomized: every run tries the same
examples, so a red build always means a change broke something, never an unlucky draw. Local
runs keep exploring new examples (and remember failures in `.hypothesis/`).
"""

import functools
import os
import sys

import pytest
from hypothesis import settings

settings.register_profile("ci", derandomize=True, database=None)
if os.environ.get("CI"):
    settings.load_profile("ci")


def pytest_sessionstart(session: pytest.Session) -> None:
    """Start with the engine's result caches empty.

    mutmut runs each mutant's tests in a process forked from one that has run them on the
    original code; with derandomized examples every cached proof would be the original's
    answer, and no mutant of what it calls could fail a test.
    """
    for name, module in list(sys.modules.items()):
        if name.startswith("ib2c.") and module is not None:
            for value in list(vars(module).values()):
                if isinstance(value, functools._lru_cache_wrapper):
                    value.cache_clear()


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "slow: long soak runs; select them with `-m slow`")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if "slow" in (config.getoption("-m") or ""):
        return
    kept = [item for item in items if "slow" not in item.keywords]
    if len(kept) != len(items):
        config.hook.pytest_deselected(items=[i for i in items if "slow" in i.keywords])
        items[:] = kept
