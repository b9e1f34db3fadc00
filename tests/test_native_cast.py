"""The compiled ray cast gives the numpy cast's doubles, bit for bit, and is optional."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ib2c.runtime import native_cast as native
from ib2c.runtime.compiled_controller import compiler
from ib2c.runtime.world_description import load_world
from ib2c.runtime.world_geometry import WorldGeometry, box_polygon

ROOT = Path(__file__).resolve().parent.parent
needs_compiler = pytest.mark.skipif(compiler() is None, reason="no C++ compiler")


@pytest.fixture
def fresh(monkeypatch, tmp_path):
    """A kernel looked up again, in a cache folder of its own."""
    monkeypatch.setenv("IB2C_CACHE", str(tmp_path / "cache"))
    native.native_cast.cache_clear()
    yield
    native.native_cast.cache_clear()


def _both(world: WorldGeometry, origins, directions, max_range):
    world.native = True
    compiled = world.cast(origins, directions, max_range)
    world.native = False
    with np.errstate(invalid="ignore"):  # numpy's own warnings of infinite rays
        plain = world.cast(origins, directions, max_range)
    return compiled, plain


def _same(first, second) -> None:
    for a, b in zip(first, second, strict=True):
        assert a.dtype == b.dtype and a.tobytes() == b.tobytes()


def _random_world(rng: np.random.Generator) -> WorldGeometry:
    boxes = [box_polygon(rng.uniform(-4, 4, 2), rng.uniform(0.05, 2.0, 2), rng.uniform(-4, 4))
             for _ in range(rng.integers(0, 12))]
    circles = [(*rng.uniform(-4, 4, 2), rng.uniform(0.05, 1.0)) for _ in range(rng.integers(0, 4))]
    return WorldGeometry(boxes, circles)


@needs_compiler
@pytest.mark.usefixtures("fresh")
def test_random_worlds_and_rays_give_the_same_doubles() -> None:
    assert native.native_cast() is not None
    rng = np.random.default_rng(7)
    for _ in range(200):
        world = _random_world(rng)
        count = int(rng.integers(1, 300))
        origins = rng.uniform(-5, 5, (count, 2))
        angles = rng.uniform(-math.pi, math.pi, count)
        directions = np.column_stack([np.cos(angles), np.sin(angles)])
        ranges = rng.uniform(0.1, 8.0, count) if rng.random() < 0.5 else 6.0
        _same(*_both(world, origins, directions, ranges))


@needs_compiler
@pytest.mark.usefixtures("fresh")
def test_edge_cases_give_the_same_doubles() -> None:
    box = box_polygon((2.0, 0.0), (1.0, 1.0), 0.0)
    world = WorldGeometry([box, box_polygon((0.0, 3.0), (2.0, 0.0), 0.3)],  # a flat one too
                          [(0.0, -3.0, 0.5)])
    corners = np.vstack([box, box])
    origins = np.array([
        [0.0, 0.0], [0.0, 0.5], [1.5, 0.0],  # a ray along an edge's line; one from an edge
        [2.0, 0.0],  # from inside a box
        [0.0, -3.0], [0.5, -3.0],  # from the circle's centre and from its rim
        *corners,  # from every corner
        [0.0, 0.0], [0.0, 0.0], [np.nan, 0.0], [np.inf, 0.0]])
    directions = np.array([
        [1.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [0.0, 1.0],
        *([[math.cos(0.7), math.sin(0.7)]] * len(corners)),
        # towards a corner exactly, grazing the circle, NaN and infinite rays
        [2.0 / math.hypot(1.5, 0.5) * 0.75, 0.5 / math.hypot(1.5, 0.5)], [0.5 / 3.0, -1.0],
        [1.0, 0.0], [1.0, 0.0]])
    compiled, plain = _both(world, origins, directions, 6.0)
    _same(compiled, plain)
    assert np.isfinite(plain[0]).sum() >= 6  # the cases hit things


@needs_compiler
@pytest.mark.usefixtures("fresh")
@pytest.mark.parametrize("name", ["two_rooms", "office", "apartment"])
def test_the_example_worlds_give_the_same_scans(name: str) -> None:
    world = load_world(ROOT / "examples" / "worlds" / f"{name}.yaml").geometry()
    low_x, low_y, high_x, high_y = world.bounds()
    rng = np.random.default_rng(3)
    angles = np.linspace(-math.pi, math.pi, 241)
    for _ in range(50):
        x, y, heading = rng.uniform(low_x, high_x), rng.uniform(low_y, high_y), rng.uniform(-3, 3)
        origins = np.tile([x, y], (len(angles), 1))
        directions = np.column_stack([np.cos(angles + heading), np.sin(angles + heading)])
        _same(*_both(world, origins, directions, 6.0))


@pytest.mark.usefixtures("fresh")
def test_switched_off_without_a_compiler_or_when_the_build_fails(monkeypatch) -> None:
    monkeypatch.setenv("IB2C_NATIVE_CAST", "0")
    assert native.native_cast() is None
    monkeypatch.delenv("IB2C_NATIVE_CAST")
    native.native_cast.cache_clear()
    monkeypatch.setenv("CXX", "/nonexistent/c++")
    assert native.native_cast() is None
    native.native_cast.cache_clear()
    monkeypatch.setenv("CXX", "false")  # a compiler that fails
    assert native.native_cast() is None
    world = WorldGeometry([box_polygon((2.0, 0.0), (1.0, 1.0), 0.0)], [])
    ranges, incidence = world.cast(np.zeros((1, 2)), np.array([[1.0, 0.0]]), 6.0)
    assert ranges.tolist() == [1.5] and incidence.tolist() == [0.0]


@needs_compiler
@pytest.mark.usefixtures("fresh")
def test_built_once_into_the_cache(tmp_path: Path) -> None:
    assert native.native_cast() is not None
    built = list((tmp_path / "cache" / "native").iterdir())
    assert [p.suffix for p in built] == [".so"]  # no temporary file left
    stamp = built[0].stat().st_mtime_ns
    native.native_cast.cache_clear()
    assert native.native_cast() is not None
    assert built[0].stat().st_mtime_ns == stamp


@needs_compiler
@pytest.mark.usefixtures("fresh")
def test_a_damaged_library_in_the_cache_is_built_again() -> None:
    cxx = compiler()
    assert cxx is not None
    # Damaged before this process loads it (a loaded library is mapped: not to be touched).
    library = native.library_path(cxx)
    library.parent.mkdir(parents=True)
    library.write_bytes(b"not a shared library")
    kernel = native.native_cast()
    assert kernel is not None and library.read_bytes().startswith(b"\x7fELF")


@needs_compiler
@pytest.mark.usefixtures("fresh")
def test_casts_of_many_sizes_keep_few_buffers() -> None:
    world = WorldGeometry([box_polygon((2.0, 0.0), (1.0, 1.0), 0.0)], [(0.0, 2.0, 0.3)])
    rng = np.random.default_rng(5)
    for count in range(1, 30):
        origins = rng.uniform(-1, 1, (count, 2))
        angles = rng.uniform(-math.pi, math.pi, count)
        directions = np.column_stack([np.cos(angles), np.sin(angles)])
        _same(*_both(world, origins, directions, 6.0))
    assert 0 < len(world._buffers) <= 8
