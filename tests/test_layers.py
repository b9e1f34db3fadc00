"""The import arrows point one way: library ← designer ← codegen ← runtime ← command line.

The runtime may render and load generated controllers (software in the loop), so it sits
above the code generators; nothing below may import what sits above it, not even lazily inside
a function, so each layer can be installed, tested and reasoned about without the ones above.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
LAYERS = {"library": 0, "designer": 1, "codegen": 2, "runtime": 3, "cli": 4}
FOLDERS = {"library": ROOT / "library", "designer": ROOT / "designer", "codegen": ROOT / "codegen",
           "runtime": ROOT / "runtime", "cli": ROOT / "ib2c" / "cli"}


def _layer_of(module: str) -> str | None:
    """The layer an absolute `ib2c.…` module name belongs to (None: the package root)."""
    parts = module.split(".")
    if parts[0] != "ib2c" or len(parts) < 2:
        return None
    return parts[1] if parts[1] in LAYERS else None


def _imports(path: Path) -> list[tuple[int, str]]:
    """Every absolute `ib2c` module `path` imports, with its line, nested imports included."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.lineno, node.module))
    return found


@pytest.mark.parametrize("layer", sorted(LAYERS, key=LAYERS.get))
def test_no_import_points_up(layer: str) -> None:
    wrong = []
    for path in sorted(FOLDERS[layer].rglob("*.py")):
        for line, module in _imports(path):
            target = _layer_of(module)
            if target is not None and LAYERS[target] > LAYERS[layer]:
                wrong.append(f"{path.relative_to(ROOT)}:{line} imports {module}")
    assert wrong == []


def test_the_finder_sees_an_upward_import(tmp_path: Path) -> None:
    source = tmp_path / "m.py"
    source.write_text("def f():\n    from ib2c.runtime.world_description import WorldSpec\n")
    assert _imports(source) == [(2, "ib2c.runtime.world_description")]
    assert _layer_of("ib2c.runtime.world_description") == "runtime"
    assert _layer_of("ib2c.schemas") is None
