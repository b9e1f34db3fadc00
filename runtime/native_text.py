"""The trace's numbers turned into text by compiled code: the bytes of `json_templates`, sooner.

Writing the flagship's trace files formats some 1.3 million doubles (every cycle's outputs,
behaviour values, inputs and readings), each once for its CSV line and its JSON, and Python's
`repr` of a float took about 0.3 s of the writer's 0.8 s. `runtime/cpp/float_text.cpp`
writes the same text (the shortest digits that read back as the double, laid out as `repr`
lays them out) about four times sooner, a row at a time, copies the text of every value that
repeats the row before's (81-88 % of the flagship's inputs, outputs and behaviour values do)
instead of writing it again, and fills the message templates from it without a Python
string per number. It is compiled on first use into the cache
(`ib2c.runtime.native_library`); without a compiler, when the build fails, or with
`IB2C_NATIVE_TEXT=0`, `native_text()` is None and `json_templates.RowTexts` does it in Python,
byte for byte the same.
"""

from __future__ import annotations

import ctypes
import functools
import struct
from collections.abc import Callable, Sequence

from ib2c.runtime import native_library
from ib2c.runtime.json_templates import RowTexts, Template


@functools.cache
def native_text() -> ctypes.CDLL | None:
    """The compiled kernels `ib2c_texts` and `ib2c_fill`, or None (module docstring)."""
    library = native_library.native_library("float_text", "ib2c_fill", "IB2C_NATIVE_TEXT")
    if library is None:
        return None
    address, count = ctypes.c_void_p, ctypes.c_int64
    library.ib2c_longest_value.restype = count
    library.ib2c_longest_value.argtypes = []
    library.ib2c_texts.argtypes = [address, count, count, address, address, address,
                                   address, address]
    library.ib2c_texts.restype = count
    library.ib2c_fill.argtypes = [address, address, count, address, address, address, address]
    library.ib2c_fill.restype = count
    return library


class NativeRow:
    """`json_templates.RowTexts` in compiled code: a few leading values and a row as text.

    Args:
        library: `native_text()`.
        integers: how many leading values of a head are integers.
    """

    def __init__(self, library: ctypes.CDLL, integers: int = 1) -> None:
        self.library = library
        self.integers = integers
        self.longest = library.ib2c_longest_value()
        self.count = -1  # values held: the head's, then the row's
        self.length = 0  # of the texts joined by commas [bytes]
        self.skip = 0  # the head's values, which the CSV line leaves out

    def _size(self, count: int) -> None:
        """Buffers for `count` values, two sets: this row's and the row's before."""
        self.count = count
        self.pack = struct.Struct(f"<{count}d").pack_into
        self.buffers = [((ctypes.c_double * count)(), ctypes.create_string_buffer(
            count * self.longest), (ctypes.c_int64 * (count + 1))()) for _ in range(2)]
        self.taken = 0  # rows taken at this size: the first has none before it
        self._point(0)

    def _point(self, which: int) -> None:
        """Make buffer set `which` this row's, the other the row's before."""
        self.values, self.text, self.starts = self.buffers[which]
        before = self.buffers[1 - which]
        self.text_address = ctypes.addressof(self.text)
        self.starts_address = ctypes.addressof(self.starts)
        self.arguments = (ctypes.addressof(self.values), self.count, self.integers,
                          self.text_address, self.starts_address,
                          ctypes.addressof(before[0]) if self.taken else None,
                          ctypes.addressof(before[1]), ctypes.addressof(before[2]))

    def take(self, head: Sequence[float], row: Sequence[float]) -> None:
        """The texts of the values `head` followed by `row`."""
        if len(head) + len(row) != self.count:
            self._size(len(head) + len(row))
        elif self.taken:
            self._point(self.taken % 2)
        self.skip = len(head)
        self.pack(self.values, 0, *head, *row)
        self.length = self.library.ib2c_texts(*self.arguments)
        self.taken += 1

    def csv(self) -> str:
        """The row's texts joined by commas."""
        first = self.starts[self.skip]
        if first >= self.length:
            return ""
        return ctypes.string_at(self.text_address + first, self.length - first).decode("ascii")


class NativeTemplate:
    """A `Template` filled in from a `NativeRow` by compiled code, the same bytes.

    Args:
        library: `native_text()`.
        template: the record's template (value 0 the cycle, 1 its time, 2 + k the row's k).
    """

    def __init__(self, library: ctypes.CDLL, template: Template) -> None:
        self.fill_kernel = library.ib2c_fill
        pieces = [piece.encode() for piece in template.pieces]
        self.pieces = ctypes.create_string_buffer(b"".join(pieces))
        starts = [0]
        for piece in pieces:
            starts.append(starts[-1] + len(piece))
        self.piece_starts = (ctypes.c_int64 * len(starts))(*starts)
        holes = len(template.order)
        self.order = (ctypes.c_int64 * max(holes, 1))(*template.order)
        self.needs = max(template.order, default=-1) + 1  # values a row must hold
        self.out = ctypes.create_string_buffer(starts[-1] + holes * library.ib2c_longest_value())
        self.out_address = ctypes.addressof(self.out)
        self.arguments = (ctypes.addressof(self.pieces), ctypes.addressof(self.piece_starts),
                          holes, ctypes.addressof(self.order))

    def fill_row(self, row: NativeRow) -> bytes:
        """The record's JSON of the row's values, encoded.

        Raises:
            IndexError: the row holds fewer values than the template takes (as `Template`).
        """
        if row.count < self.needs:
            raise IndexError("the template takes more values than the row holds")
        length = self.fill_kernel(*self.arguments, row.text_address,
                                  row.starts_address, self.out_address)
        return ctypes.string_at(self.out_address, length)


def row_texts(library: ctypes.CDLL | None, integers: int = 1) -> RowTexts | NativeRow:
    """A row's texts made by `library` (`native_text()`), or in Python when it is None."""
    return RowTexts(integers) if library is None else NativeRow(library, integers)


def template(record: dict, encode: Callable[[dict], str], library: ctypes.CDLL | None
             ) -> Template | NativeTemplate:
    """The `Template` of `record`, filled in by `library` (`native_text()`) unless None."""
    made = Template(record, encode)
    return made if library is None else NativeTemplate(library, made)
