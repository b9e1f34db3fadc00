"""Software in the loop: the compiled C++ controller runs `ib2c sim` with the same trace."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ib2c.cli.main import main
from ib2c.designer.execution.monitors import Monitor
from ib2c.designer.resolve import build
from ib2c.runtime.compiled_controller import CompiledController, ControllerBuild, compiler
from ib2c.runtime.controllers import make_controller
from ib2c.runtime.generated_controller import GeneratedController

ROOT = Path(__file__).resolve().parent.parent
FLAGSHIP = "examples/05_flagship_explorer/network.yaml"
MAPPING = "examples/06_mapping_explorer/network.yaml"
TWO_ROOMS = "examples/worlds/two_rooms.yaml"
FILES = ("trace.mcap", "trace.csv", "inputs.csv", "trajectory.csv")
needs_compiler = pytest.mark.skipif(compiler() is None, reason="no C++ compiler")


@pytest.fixture
def cache(monkeypatch) -> Path:
    """A cache folder of this checkout, kept between test runs (a build costs ~2 s)."""
    folder = ROOT / ".build" / "controller-cache"
    monkeypatch.setenv("IB2C_CACHE", str(folder))
    return folder


def flagship():
    ir = build(FLAGSHIP).ir
    assert ir is not None
    return ir


@needs_compiler
def test_compiled_controller_writes_the_generated_pythons_bytes(tmp_path, cache):
    args = ["sim", FLAGSHIP, "--world", TWO_ROOMS, "--seconds", "6", "--no-plots"]
    for controller in ("python", "cpp"):
        assert main([*args, "--controller", controller, "-o", str(tmp_path / controller)]) == 0
    for name in FILES:
        assert (tmp_path / "python" / name).read_bytes() == \
            (tmp_path / "cpp" / name).read_bytes(), name


@needs_compiler
def test_compiled_controller_signals_and_rows_are_the_generated_pythons(cache):
    ir = flagship()
    compiled, generated = CompiledController(ir), GeneratedController(ir)
    keys = [key for key in generated.locals if key in compiled.positions]
    rng = np.random.default_rng(5)
    columns = sum(shape[0] if shape else 1 for shape in generated.input_shapes)
    for _ in range(5):
        inputs = list(rng.uniform(0.2, 3.0, columns))
        compiled.step_values(inputs)
        generated.step_values(inputs)
        assert np.allclose(list(compiled.outputs.values()), list(generated.outputs.values()),
                           rtol=0, atol=1e-12)
        assert np.allclose(compiled.row(), generated.row(), rtol=0, atol=1e-12, equal_nan=True)
        for key in keys:
            a, b = compiled.signal(key), generated.signal(key)
            if isinstance(b, float):
                assert abs(a - b) <= 1e-12 or (math.isnan(a) and math.isnan(b)), key
    assert {"pose.x", "pose.y", "pose.theta"} <= set(keys) and len(keys) > 100


@needs_compiler
def test_the_library_is_built_once_per_network(cache):
    ir = flagship()
    build_ = ControllerBuild(ir)
    library = build_.build()
    assert build_.built() and library.parent.name.startswith("flagship_explorer-")
    stamp = library.stat().st_mtime_ns
    assert ControllerBuild(ir).build() == library and library.stat().st_mtime_ns == stamp


@needs_compiler
def test_a_cached_library_is_found_without_rendering(cache, monkeypatch):
    import ib2c.codegen.writer as writer

    ir = flagship()
    first = ControllerBuild(ir)
    first.build()

    def refuse(*args, **kwargs):
        raise AssertionError("rendered on a hit")

    monkeypatch.setattr(writer, "render", refuse)
    again = ControllerBuild(ir)
    assert again.folder == first.folder and again.built()
    assert again.elements == first.elements and again.signals == first.signals
    assert CompiledController(ir, again).signal("pose.x") == 0.0


def test_the_cache_key_follows_the_ir_and_the_generators_files(tmp_path):
    import dataclasses
    import os

    from ib2c.codegen.writer import TEMPLATES

    ir = flagship()
    folder = ControllerBuild(ir, tmp_path).folder
    assert ControllerBuild(ir, tmp_path).folder == folder
    assert ControllerBuild(dataclasses.replace(ir, dt=ir.dt / 2), tmp_path).folder != folder
    template = TEMPLATES / "cpp_source.cpp.j2"
    status = template.stat()
    try:
        os.utime(template, ns=(status.st_atime_ns, status.st_mtime_ns + 1))
        assert ControllerBuild(ir, tmp_path).folder != folder
    finally:
        os.utime(template, ns=(status.st_atime_ns, status.st_mtime_ns))
    assert ControllerBuild(ir, tmp_path).folder == folder


def test_no_compiler_is_a_clear_error(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("IB2C_CACHE", str(tmp_path / "empty"))
    monkeypatch.setenv("CXX", str(tmp_path / "no-such-compiler"))
    assert main(["sim", FLAGSHIP, "--world", TWO_ROOMS, "--seconds", "1", "--no-plots",
                 "--controller", "cpp", "-o", str(tmp_path / "out")]) == 1
    error = capsys.readouterr().err
    assert "needs a C++ compiler" in error and "--controller python" in error
    assert "compiling" not in error


def test_default_controller(monkeypatch, tmp_path):
    ir = flagship()
    mapping = build(MAPPING).ir
    assert mapping is not None
    assert make_controller(None, ir, Monitor())[0] == "interpreter"
    assert make_controller(None, mapping)[0] == "python"  # its maps come from Python skills
    monkeypatch.setenv("CXX", str(tmp_path / "no-such-compiler"))
    assert make_controller(None, ir)[0] == "python"


@needs_compiler
def test_default_controller_is_the_compiled_one_with_a_compiler(cache):
    kind, controller = make_controller(None, flagship())
    assert kind == "cpp" and isinstance(controller, CompiledController)


@needs_compiler
def test_a_library_of_another_abi_is_refused(cache, monkeypatch):
    # the library says which runtime ABI it was built for; this ib2c expecting another one
    # (a library left from an older ib2c) is refused before any cycle runs
    import ib2c.runtime.compiled_controller as compiled

    ir = flagship()
    CompiledController(ir)
    monkeypatch.setattr(compiled, "ABI_VERSION", compiled.ABI_VERSION + 1)
    with pytest.raises(RuntimeError, match="runtime ABI"):
        CompiledController(ir)


def test_maps_are_refused_compiled(cache):
    mapping = build(MAPPING).ir
    assert mapping is not None
    with pytest.raises(RuntimeError, match="cannot show the maps"):
        CompiledController(mapping)


def test_the_build_names_the_nodes_that_take_snapshots():
    # What the registry says of each node's skill, noted in the IR by the build.
    import dataclasses

    from ib2c.library import registry
    from ib2c.runtime.compiled_controller import map_skills

    noted = 0
    for path in sorted(ROOT.glob("examples/*/network.yaml")):
        ir = build(path).ir
        assert ir is not None and ir.snapshots is not None
        unknown = dataclasses.replace(ir, snapshots=None)  # as an IR made by hand
        assert map_skills(ir) == map_skills(unknown) == [
            n.name for n in ir.nodes if hasattr(n, "skill") and
            (hasattr(registry.lookup(n.skill), "map_image")
             or hasattr(registry.lookup(n.skill), "plan_points"))]
        noted += bool(ir.snapshots)
    assert noted >= 4  # 06, 07, 08 and 19 build maps


@pytest.mark.parametrize("network", [FLAGSHIP, "examples/01_turn_and_stop/network.yaml"])
def test_build_names_are_the_cpp_targets(network):
    from ib2c.codegen.cpp_target import cpp_model
    from ib2c.codegen.writer import provenance

    ir = build(network).ir
    assert ir is not None
    names, model = ControllerBuild(ir), cpp_model(ir, provenance(ir, "cpp", False))
    assert (names.prefix, names.namespace, names.file_base) == (model.prefix, model.namespace,
                                                               model.file_base)
    assert names.sources == tuple(sorted(model.sources))
