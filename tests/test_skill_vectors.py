"""Every sensing and actuation skill against its shared vectors, in Python and in C++."""

from __future__ import annotations

import pytest

from ib2c.library import registry
from ib2c.library.signature import SkillKind
from tests.cpp_support import have_compiler
from tests.skill_vectors import compare, load, run_cpp, run_python, vector_files

# Behaviour skills are run directly by tests/test_behaviour_skills.py; here the modules.
MODULE_FILES = [path for path in vector_files()
                if registry.signature(load(path)["skill"]).kind is not SkillKind.BEHAVIOUR]
CASES = [(path, k) for path in MODULE_FILES for k in range(len(load(path)["cases"]))]


def _ids(item) -> str:
    path, k = item
    return f"{path.stem}-{k}"


@pytest.mark.parametrize("item", CASES, ids=[_ids(c) for c in CASES])
def test_python_matches_vectors(item) -> None:
    path, k = item
    data = load(path)
    signature = registry.signature(data["skill"])
    case = data["cases"][k]
    compare(signature, case, run_python(signature, case), "python")


@pytest.mark.skipif(not have_compiler(), reason="no C++ compiler")
@pytest.mark.parametrize("path", MODULE_FILES, ids=[p.stem for p in MODULE_FILES])
def test_cpp_matches_vectors(path) -> None:
    data = load(path)
    signature = registry.signature(data["skill"])
    assert signature.cpp_class and signature.cpp_header, f"{signature.name} has no C++ class"
    for case in data["cases"]:
        compare(signature, case, run_cpp(signature, case), "c++")


def test_every_module_skill_has_vectors() -> None:
    covered = {load(path)["skill"] for path in vector_files()}
    modules = [name for name in registry.names()
               if registry.signature(name).kind is not SkillKind.BEHAVIOUR]
    missing = [name for name in modules if name not in covered]
    assert not missing, f"skills without vectors in tests/vectors/skills: {missing}"
