"""Labels on a map that keep out of each other's way: the first free place of a few around a point.

A label's box is estimated from its text (characters × font size) in the map's own units, which
a figure of known scale [inch/m] allows before anything is drawn; each label takes the first
of its candidate offsets whose box meets no label placed before it, or the first offset when
none is free (a crowded map still gets every label).

>>> labels = MapLabels(scale=1.0)
>>> labels.place((0.0, 0.0), "goal 1", 9)
(6, 6)
>>> labels.place((0.0, 0.0), "goal 2", 9)  # the place above-right is taken
(6, -14)
"""

from __future__ import annotations

_POINT = 1 / 72  # [inch]
_CHARACTER = 0.6  # a character's width, share of the font size
_LINE = 1.3  # a line's height, share of the font size
# Offsets [pt] of the label's lower left corner from its point: right, then left, above, below.
_RIGHT = ((6, 6), (6, -14), (6, 16), (6, -24))


class MapLabels:
    """The boxes of the labels placed so far on a map of `scale` [inch/m]."""

    def __init__(self, scale: float) -> None:
        self._metres = _POINT / scale  # one point on the page [m]
        self._boxes: list[tuple[float, float, float, float]] = []

    def place(self, at: tuple[float, float], text: str, size: float) -> tuple[int, int]:
        """The offset [pt] for `text` at `at` [m] in font `size` [pt]; its box is kept."""
        width, height = len(text) * _CHARACTER * size, _LINE * size
        candidates = [*_RIGHT, *((-round(width) - 6, dy) for _, dy in _RIGHT)]
        boxes = [self._box(at, offset, width, height) for offset in candidates]
        free = next((k for k, box in enumerate(boxes) if not any(
            _overlap(box, other) for other in self._boxes)), 0)
        self._boxes.append(boxes[free])
        return candidates[free]

    def _box(self, at, offset, width, height) -> tuple[float, float, float, float]:
        x, y = at[0] + offset[0] * self._metres, at[1] + offset[1] * self._metres
        return x, y, x + width * self._metres, y + height * self._metres


def _overlap(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]
