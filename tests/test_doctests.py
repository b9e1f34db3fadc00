"""Every docstring example in the package runs (library skills carry one per public function)."""

from __future__ import annotations

import doctest
import importlib
import os
import pkgutil

import pytest

import ib2c

PACKAGES = ("ib2c.library", "ib2c.designer", "ib2c.runtime", "ib2c.codegen")


def modules() -> list[str]:
    names = []
    for package in PACKAGES:
        module = importlib.import_module(package)
        names.append(package)
        for info in pkgutil.walk_packages(module.__path__, package + "."):
            names.append(info.name)
    names += ["ib2c.schemas", "ib2c.cli.help_text"]  # above the layers
    return sorted(set(names))


@pytest.mark.parametrize("name", modules())
def test_doctests(name, monkeypatch):
    monkeypatch.chdir(os.path.dirname(os.path.dirname(os.path.abspath(ib2c.__file__))))
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0
