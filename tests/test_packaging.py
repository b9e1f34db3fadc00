"""Every Python package of the source tree is installed: none is left to the editable mode."""

from __future__ import annotations

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_every_package_folder_is_listed_in_pyproject():
    tool = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(tool["packages"])
    found = set()
    for package, folder in tool["package-dir"].items():
        for init in (ROOT / folder).rglob("__init__.py"):
            relative = init.parent.relative_to(ROOT / folder).parts
            if "cpp" in relative or any(part.startswith(".") for part in relative):
                continue
            found.add(".".join((package, *relative)))
    assert found - listed == set(), "add these to [tool.setuptools] packages"


def test_every_data_folder_is_listed_so_setuptools_warns_of_none():
    # setuptools sees any folder of a package with an identifier for a name as an importable
    # package and warns ("Package ... is absent from the `packages` configuration") when the
    # folder holds installed data files but is not listed.
    tool = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(tool["packages"])
    missing = set()
    for package, folder in tool["package-dir"].items():
        for directory in (ROOT / folder).rglob("*"):
            relative = directory.relative_to(ROOT / folder).parts
            if not directory.is_dir() or not all(part.isidentifier() for part in relative) \
                    or "__pycache__" in relative:
                continue
            name = ".".join((package, *relative))
            data = [f for f in directory.iterdir() if f.is_file() and f.suffix not in (".py",
                                                                                        ".pyc")]
            parent = name.rsplit(".", 1)[0]
            if data and name not in listed and parent in listed | {package}:
                missing.add(name)
    assert missing == set(), "add these to [tool.setuptools] packages"
