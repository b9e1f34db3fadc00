"""The lean message path writes the bytes of the mcap library's own writer."""

from __future__ import annotations

import io
import random

import pytest
from mcap.writer import CompressionType
from mcap.writer import Writer as LibraryWriter

from ib2c.runtime.mcap_writer import Writer


def _cycles(seed: int, published_later: bool = True) -> list:
    """Random cycles: (log time, [(channel index, data, publish time)])."""
    rng = random.Random(seed)
    stamp = 10**18
    cycles = []
    for _ in range(600):
        stamp += rng.choice([0, 1, 20_000_000, -5])  # equal, growing and earlier log times
        cycles.append((stamp, [(k, bytes(rng.getrandbits(8) for _ in range(rng.randint(0, 300))),
                                stamp + (rng.randint(0, 3) if published_later else 0))
                               for k in rng.sample(range(5), rng.randint(0, 5))]))
    return cycles


def _file(writer_class, cycles: list, bulk: bool = False, **options) -> bytes:
    """The cycles' messages written one by one or, with `bulk`, a cycle at once."""
    stream = io.BytesIO()
    writer = writer_class(stream, **options)
    writer.start(profile="", library="ib2c")
    schema = writer.register_schema("s", "jsonschema", b"{}")
    channels = [writer.register_channel(f"/c{k}", "json", schema) for k in range(5)]
    for cycle, (stamp, messages) in enumerate(cycles):
        if bulk:
            writer.add_messages([channels[k] for k, _, _ in messages], stamp,
                                [data for _, data, _ in messages], cycle)
        for k, data, published in [] if bulk else messages:
            writer.add_message(channels[k], stamp, data, published, sequence=cycle)
        if cycle == 300:
            writer.add_metadata("m", {"k": "v"})
    writer.finish()
    return stream.getvalue()


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("options", [
    {"compression": CompressionType.ZSTD},
    {"compression": CompressionType.NONE, "chunk_size": 4096},  # many chunks
    {"use_chunking": False},  # the library's own path
])
def test_the_lean_writer_writes_the_library_writers_bytes(seed, options):
    cycles = _cycles(seed)
    assert _file(Writer, cycles, **options) == _file(LibraryWriter, cycles, **options)


def test_the_lean_path_is_taken_with_chunks():
    assert Writer(io.BytesIO())._lean
    assert not Writer(io.BytesIO(), use_chunking=False)._lean


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("options", [
    {"compression": CompressionType.ZSTD},
    {"compression": CompressionType.NONE, "chunk_size": 4096},  # chunks end inside a cycle
    {"use_chunking": False},  # the library's own path
])
def test_a_cycle_added_at_once_is_its_messages_added_in_turn(seed, options):
    cycles = _cycles(seed, published_later=False)
    assert _file(Writer, cycles, bulk=True, **options) == \
        _file(LibraryWriter, cycles, **options)
