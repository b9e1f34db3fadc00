"""The registry of library skills, keyed by their dotted names.

Skill modules register their classes with `@register`; `load()` imports every skill module
of the library in a fixed order so the registry's content never depends on import history. A
skill module is `ib2c.library.behaviours.reactive` or any module of the library whose name is
`skills` or starts with `skills_` (`ib2c.library.sensing.skills_ranges`), imported in sorted
order of their dotted names.

>>> from ib2c.library import registry
>>> "behaviour.turn_to_bearing" in registry.names()
True
"""

from __future__ import annotations

import importlib
import pkgutil
from pathlib import Path

from ib2c.library.signature import Signature

_EXPLICIT_MODULES: tuple[str, ...] = ("ib2c.library.behaviours.reactive",)


def skill_modules() -> tuple[str, ...]:
    """Every skill module of the library, in the order `load()` imports them."""
    root = Path(__file__).resolve().parent
    found = set(_EXPLICIT_MODULES)
    for info in pkgutil.walk_packages([str(root)], prefix="ib2c.library."):
        leaf = info.name.rsplit(".", 1)[-1]
        if not info.ispkg and (leaf == "skills" or leaf.startswith("skills_")):
            found.add(info.name)
    return tuple(sorted(found))

_skills: dict[str, type] = {}
_loaded = False


def register(cls: type) -> type:
    """Class decorator adding a skill class (with a `signature` attribute) to the registry."""
    signature: Signature = cls.signature  # type: ignore[attr-defined]
    if signature.name in _skills and _skills[signature.name] is not cls:
        raise ValueError(f"skill {signature.name!r} registered twice")
    _skills[signature.name] = cls
    return cls


def load() -> None:
    """Import every skill module of the library (idempotent)."""
    global _loaded
    if not _loaded:
        for module in skill_modules():
            importlib.import_module(module)
        _loaded = True


def names() -> list[str]:
    """All registered skill names, sorted."""
    load()
    return sorted(_skills)


def lookup(name: str) -> type | None:
    """The class of skill `name`, or None."""
    load()
    return _skills.get(name)


def takes_snapshots(name: str) -> bool:
    """Whether skill `name` builds a map (`map_image()`) or plans a path (`plan_points()`)."""
    cls = lookup(name)
    return hasattr(cls, "map_image") or hasattr(cls, "plan_points")


def signature(name: str) -> Signature | None:
    """The signature of skill `name`, or None."""
    cls = lookup(name)
    return None if cls is None else cls.signature  # type: ignore[attr-defined]
