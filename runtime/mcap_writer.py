"""The mcap library's chunked `Writer` with a leaner path for a message, the same bytes.

A trace adds some 34 000 messages for the flagship's 83 s: the library's `add_message` builds
a `Message` record object and writes its six fields one `struct.pack` and one buffer write at
a time, then seeks back to fill in the length (about 8 µs a message, most of what
`write_run` spends besides the JSON). `Writer.add_message` here keeps the same statistics,
chunk times and message index and writes the record's header in one `pack`: the bytes are
the library's (`tests/test_mcap_writer.py` compares them). It reaches into the library's
private state, read once at construction; a version of the library without that state, or
a writer without chunks, takes the library's own path.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from typing import Any

from mcap.opcode import Opcode
from mcap.records import MessageIndex
from mcap.writer import Writer as LibraryWriter

# Opcode, record length, then the message's channel, sequence, log time and publish time.
_MESSAGE_HEADER = struct.Struct("<BQHIQQ")
_MESSAGE_OPCODE = int(Opcode.MESSAGE)
_MESSAGE_FIELDS = 22  # the bytes of the record before its data


class Writer(LibraryWriter):
    """`mcap.writer.Writer` (same arguments) whose `add_message` writes the same bytes faster."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._statistics: Any = getattr(self, "_Writer__statistics", None)
        self._chunks: Any = getattr(self, "_Writer__chunk_builder", None)
        self._finish_chunk: Any = getattr(self, "_Writer__maybe_finalize_chunk", None)
        self._chunk_size: Any = getattr(self, "_Writer__chunk_size", None)
        self._lean = (self._chunks is not None and self._statistics is not None
                      and self._finish_chunk is not None
                      and isinstance(self._chunk_size, int)
                      and hasattr(self._chunks, "record_writer")
                      and hasattr(self._chunks.record_writer, "_buffer"))

    def add_message(self, channel_id: int, log_time: int, data: bytes, publish_time: int,
                    sequence: int = 0) -> None:
        """Add a message to the current chunk, as the library's `add_message` does."""
        if not self._lean:
            super().add_message(channel_id, log_time, data, publish_time, sequence)
            return
        self._add((channel_id,), log_time, (data,), publish_time, sequence)

    def add_messages(self, channel_ids: Sequence[int], log_time: int, data: Sequence[bytes],
                     sequence: int = 0) -> None:
        """`add_message` of each channel's data in turn, all at `log_time` (also published).

        The same bytes as one `add_message` after another, with the statistics' times
        updated once for all of them (a cycle's records share their time).
        """
        if not self._lean:
            for channel_id, message in zip(channel_ids, data, strict=True):
                super().add_message(channel_id, log_time, message, log_time, sequence)
            return
        self._add(channel_ids, log_time, data, log_time, sequence)

    def _add(self, channel_ids: Sequence[int], log_time: int, data: Sequence[bytes],
             publish_time: int, sequence: int) -> None:
        """The lean path of `add_message` for messages that share their times."""
        if not channel_ids:
            return
        statistics = self._statistics
        if statistics.message_count == 0:
            statistics.message_start_time = log_time
        else:
            statistics.message_start_time = min(log_time, statistics.message_start_time)
        statistics.message_end_time = max(log_time, statistics.message_end_time)
        statistics.message_count += len(channel_ids)
        counts = statistics.channel_message_counts
        chunks = self._chunks
        pack = _MESSAGE_HEADER.pack
        for channel_id, message in zip(channel_ids, data, strict=True):
            counts[channel_id] += 1
            # The chunk's times, a new chunk's after a finished one, as the library keeps them.
            if chunks.num_messages == 0:
                chunks.message_start_time = log_time
            else:
                chunks.message_start_time = min(chunks.message_start_time, log_time)
            chunks.message_end_time = max(chunks.message_end_time, log_time)
            indices = chunks.message_indices
            index = indices.get(channel_id)
            if index is None:
                index = indices[channel_id] = MessageIndex(channel_id=channel_id, records=[])
            buffer = chunks.record_writer._buffer  # a new one after every finished chunk
            index.records.append((log_time, buffer.tell()))
            chunks.num_messages += 1
            buffer.write(pack(_MESSAGE_OPCODE, _MESSAGE_FIELDS + len(message), channel_id,
                              sequence, log_time, publish_time))
            buffer.write(message)
            if buffer.tell() > self._chunk_size:  # the library's test, without its calls
                self._finish_chunk()
