"""Every sensing and actuation skill against its shared vectors, in Python and in C++."""

from __future__ import annotations

import pytest

from ib2c.library import registry
from ib2c.library.signature import SkillKind
from tests.cpp_support import have_compiler
from tests.skill_vectors import (
    compare,
    load,
    run_cpp,
    run_python,
    run_python_without_numpy,
    vector_files,
)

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


# Skills whose vector ports are lists in a generated controller (numpy_ports False), and the
# pose EKF, which a controller runs without numpy: their vectors once more in an interpreter
# where numpy cannot be imported, on plain lists.
PURE_FILES = [path for path in MODULE_FILES
              if not registry.lookup(load(path)["skill"]).numpy_ports
              or load(path)["skill"] == "localization.ekf"]


def test_the_in_loop_skills_of_the_examples_are_pure() -> None:
    pure = {load(path)["skill"] for path in PURE_FILES}
    assert {"sensing.scan_clearances", "sensing.ring_clearances", "sensing.clearance_fusion",
            "sensing.safety_fence", "sensing.sector_clearance", "localization.ekf"} <= pure


@pytest.mark.parametrize("path", PURE_FILES, ids=[p.stem for p in PURE_FILES])
def test_pure_python_matches_vectors_without_numpy(path) -> None:
    data = load(path)
    signature = registry.signature(data["skill"])
    for case, rows in zip(data["cases"], run_python_without_numpy(signature, data["cases"]),
                          strict=True):
        compare(signature, case, rows, "python without numpy")


def test_every_module_skill_has_vectors() -> None:
    covered = {load(path)["skill"] for path in vector_files()}
    modules = [name for name in registry.names()
               if registry.signature(name).kind is not SkillKind.BEHAVIOUR]
    missing = [name for name in modules if name not in covered]
    assert not missing, f"skills without vectors in tests/vectors/skills: {missing}"
