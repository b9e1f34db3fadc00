"""A figure of many rows of panels drawn by two processes at once, then put together.

`behaviours.png` of a large network (the flagship's 20 panels) is the last plot to be done
after a run, and matplotlib draws it on one core. `draw_in_two` forks a process that draws the
lower rows (`figure(rows)` with the rows it gets) while the caller draws the upper ones, each
at the place it has in the whole figure; the lower part's pixels come back through a pipe, and
every pixel the lower part painted (not the background) replaces the upper part's. That is the
whole figure's picture when no pixel was painted by both parts (the panels' rows keep a gap
between them), which is checked: where both painted, and wherever the process fails, the
whole figure is drawn in place instead. The file is written as `savefig` writes it
(`matplotlib.image.imsave` of the canvas), so it has the bytes of the whole figure's.
"""

from __future__ import annotations

import os
import struct
from collections.abc import Callable
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import image
from matplotlib.figure import Figure

from ib2c.runtime.png_options import PNG

_SIZE = struct.Struct("<QQ")  # the lower part's height and width [pixel]


def draw_in_two(figure: Callable[[tuple[int, int] | None], Figure], rows: int,
                path: Path) -> None:
    """Write the figure of `rows` rows to `path`, its lower rows drawn in a forked process.

    Args:
        figure: makes the figure of the rows `(first, last)` given (None: all of them); the
            caller closes it.
        rows: how many rows of panels the whole figure has; under two, nothing is forked.
        path: the PNG file written.
    """
    if rows < 2 or not hasattr(os, "fork"):
        _save(figure(None), path)
        return
    middle = rows // 2  # the upper part also puts the picture together and writes it
    reading, writing = os.pipe()
    child = os.fork()
    if child == 0:
        os.close(reading)
        _send_lower(figure, (middle, rows), writing)
    os.close(writing)
    try:
        upper = figure((0, middle))
        upper.canvas.draw()
        pixels = np.array(upper.canvas.buffer_rgba())  # a copy the lower part is put into
        lower = _receive(reading, pixels.shape)
    finally:
        os.close(reading)
        os.waitpid(child, 0)
    if lower is None or not _join(pixels, lower):
        plt.close(upper)
        _save(figure(None), path)
        return
    image.imsave(path, pixels, format="png", origin="upper", dpi=upper.dpi,
                            pil_kwargs=PNG)
    plt.close(upper)


def _save(figure: Figure, path: Path) -> None:
    figure.savefig(path, pil_kwargs=PNG)
    plt.close(figure)


def _send_lower(figure: Callable[[tuple[int, int] | None], Figure], rows: tuple[int, int],
                writing: int) -> None:
    """The forked process: draw the rows `rows`, write their pixels into `writing`, leave."""
    status = 1
    try:
        lower = figure(rows)
        lower.canvas.draw()
        pixels = np.asarray(lower.canvas.buffer_rgba())
        with os.fdopen(writing, "wb") as stream:
            stream.write(_SIZE.pack(*pixels.shape[:2]))
            stream.write(pixels.tobytes())
        status = 0
    finally:  # leave without the parent's exit hooks; a failure sends nothing whole
        os._exit(status)


def _receive(reading: int, shape: tuple[int, ...]) -> np.ndarray | None:
    """The lower part's pixels from `reading`, None unless they came whole in `shape`."""
    with os.fdopen(reading, "rb", closefd=False) as stream:
        head = stream.read(_SIZE.size)
        if len(head) != _SIZE.size or _SIZE.unpack(head) != shape[:2]:
            return None
        body = stream.read()
    if len(body) != int(np.prod(shape)):
        return None
    return np.frombuffer(body, dtype=np.uint8).reshape(shape)


def _join(upper: np.ndarray, lower: np.ndarray) -> bool:
    """Put the pixels `lower` painted into `upper`; False if both painted one, `upper` unchanged.

    Such a pixel's colour would depend on the order of drawing.
    """
    background = upper[0, 0]  # the figure's face: the corner lies outside every panel
    painted = (lower != background).any(axis=2)
    if ((upper != background).any(axis=2) & painted).any():
        return False
    upper[painted] = lower[painted]
    return True
