"""The JSON text of a message whose shape every cycle repeats, filled in with its values' text.

A trace writes the same records every cycle with other numbers: `Template` encodes the record
once with a mark in place of every number and keeps the text around them, so a cycle joins
the numbers' text into it instead of building and encoding a dict, and the same text of a
number serves the CSV line too. The text is what `json.dumps` writes of the record (the
encoder given), byte for byte, when each value's text is `repr` of its float (`null` for
a value that is not finite): the JSON encoder writes a float as its `repr`.

>>> import json
>>> template = Template({"cycle": mark(0), "v": [mark(2), mark(1)], "w%": mark(1)}, json.dumps)
>>> template.fill(["7", "0.5", "null"])
'{"cycle": 7, "v": [null, 0.5], "w%": 0.5}'
>>> json.dumps({"cycle": 7, "v": [None, 0.5], "w%": 0.5})
'{"cycle": 7, "v": [null, 0.5], "w%": 0.5}'
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from operator import itemgetter

_MARK = "\x01"
_MARKED = re.compile(r'"\\u0001(\d+)"')  # a mark as the JSON encoder writes it


def mark(index: int) -> str:
    """What stands for value `index` in a template's record."""
    return f"{_MARK}{index}"


def value_texts(values: Sequence[float]) -> tuple[list[str], list[str]]:
    """The values' text for CSV (`repr`) and for JSON (`null` where not finite).

    >>> value_texts([1, 2.5, float("nan")])
    (['1.0', '2.5', 'nan'], ['1.0', '2.5', 'null'])
    """
    numbers = list(map(float, values))
    texts = list(map(repr, numbers))
    if math.isfinite(sum(numbers)):  # a NaN or an infinity among them makes the sum one
        return texts, texts
    return texts, [text if math.isfinite(v) else "null"
                   for v, text in zip(numbers, texts, strict=True)]


class Template:
    """A record's JSON text with a hole for every marked value (`mark`).

    Args:
        record: the record with `mark(k)` in place of value k (any k, any order, each once
            or more).
        encode: the JSON encoder (`json.dumps` or an encoder's `encode`).
    """

    def __init__(self, record: dict, encode: Callable[[dict], str]) -> None:
        parts = _MARKED.split(encode(record))
        self.pieces: list[str] = parts[::2]  # the text between the holes
        self.order = order = [int(k) for k in parts[1::2]]  # the value of each hole
        self.text = "%s".join(piece.replace("%", "%%") for piece in self.pieces)
        self.pick: Callable[[Sequence[str]], tuple] = (
            itemgetter(*order) if len(order) > 1 else lambda values: tuple(values[k]
                                                                           for k in order))

    def fill(self, texts: Sequence[str]) -> str:
        """The record's JSON with value k's text `texts[k]`."""
        return self.text % self.pick(texts)

    def fill_row(self, row: RowTexts) -> bytes:
        """The record's JSON of a row's values (a cycle, its time, the row's), encoded."""
        return (self.text % self.pick(row.json)).encode()


class RowTexts:
    """A few leading values (a cycle, its time) and a row of values as text, for CSV and JSON.

    `take(head, row)` makes the texts, the first `integers` values of `head` written as
    integers; `csv()` joins the row's for its CSV line, and a `Template` whose value k is the
    k-th of `head` followed by `row` fills itself in with them (`Template.fill_row`).
    `ib2c.runtime.native_text.NativeRow` does the same with compiled code.

    >>> import json
    >>> row = RowTexts()
    >>> row.take((3, 0.06), [1, float("inf")])
    >>> row.csv()
    '1.0,inf'
    >>> Template({"c": mark(0), "t": mark(1), "v": [mark(2), mark(3)]}, json.dumps).fill_row(row)
    b'{"c": 3, "t": 0.06, "v": [1.0, null]}'

    Args:
        integers: how many leading values of a head are integers.
    """

    def __init__(self, integers: int = 1) -> None:
        self.integers = integers
        self.texts: list[str] = []
        self.json: list[str] = []

    def take(self, head: Sequence[float], row: Sequence[float]) -> None:
        """The texts of the values `head` followed by `row`."""
        self.texts, json_texts = value_texts(row)
        self.json = [*map(str, map(int, head[:self.integers])),
                     *value_texts(head[self.integers:])[1], *json_texts]

    def csv(self) -> str:
        """The row's texts joined by commas."""
        return ",".join(self.texts)
