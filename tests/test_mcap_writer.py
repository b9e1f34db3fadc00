"""The lean message path writes the bytes of the mcap library's own writer."""

from __future__ import annotations

import io
import random

import pytest
from mcap.writer import CompressionType
from mcap.writer import Writer as LibraryWriter

from ib2c.runtime.mcap_writer import Writer


def _file(writer_class, seed: int, **options) -> bytes:
    rng = random.Random(seed)
    stream = io.BytesIO()
    writer = writer_class(stream, **options)
    writer.start(profile="", library="ib2c")
    schema = writer.register_schema("s", "jsonschema", b"{}")
    channels = [writer.register_channel(f"/c{k}", "json", schema) for k in range(5)]
    stamp = 10**18
    for cycle in range(600):
        stamp += rng.choice([0, 1, 20_000_000, -5])  # equal, growing and earlier log times
        for channel in rng.sample(channels, rng.randint(1, len(channels))):
            data = bytes(rng.getrandbits(8) for _ in range(rng.randint(0, 300)))
            writer.add_message(channel, stamp, data, stamp + rng.randint(0, 3),
                               sequence=cycle)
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
    assert _file(Writer, seed, **options) == _file(LibraryWriter, seed, **options)


def test_the_lean_path_is_taken_with_chunks():
    assert Writer(io.BytesIO())._lean
    assert not Writer(io.BytesIO(), use_chunking=False)._lean
