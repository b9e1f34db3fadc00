"""A figure of many rows of panels drawn by two processes at once, then put together.

`behaviours.png` of a large network (the flagship's 20 panels) is the last plot to be done
after a run, and matplotlib draws it on one core. `draw_in_two` forks a process that draws the
lower rows (`figure(rows)` with the rows it gets) while the caller draws the upper ones, each
at the place it has in the whole figure. The lower part sends its pixels from its first row
that is not all background, and they replace the upper part's from there on. That is the whole
figure's picture when the upper part painted nothing from that row on (the panels' rows keep a
gap between them), which is checked: where it did, and wherever the process fails, the whole
figure is drawn in place instead. The pixels go straight from one canvas into the other, no
image is copied (on this 2-core VM every fresh page costs a fault of 10–20 µs), and the file is
written as `savefig` writes it (`matplotlib.image.imsave` of the canvas), so it has the bytes of
the whole figure's.
"""

from __future__ import annotations

import os
import struct
from collections.abc import Callable
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import image
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ib2c.runtime.png_options import PNG

_HEAD = struct.Struct("<QQQ")  # the lower part's height and width, its first row sent [pixel]
_BAND = 16  # rows compared at a time: small temporaries, taken from the heap again and again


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
    upper, joined = None, False
    try:
        upper = figure((0, middle))
        joined = _receive(reading, _drawn(upper))
    finally:
        os.close(reading)
        os.waitpid(child, 0)
        if upper is not None and not joined:
            plt.close(upper)
    if not joined:
        _save(figure(None), path)
        return
    image.imsave(path, _pixels(upper), format="png", origin="upper", dpi=upper.dpi,
                 pil_kwargs=PNG)
    plt.close(upper)


def _pixels(figure: Figure) -> np.ndarray:
    """The canvas of `figure` as drawn last, rows × columns × RGBA (no copy)."""
    canvas = figure.canvas
    assert isinstance(canvas, FigureCanvasAgg)  # plt.figure's under the Agg backend
    return np.asarray(canvas.buffer_rgba())


def _drawn(figure: Figure) -> np.ndarray:
    """`figure` drawn, its canvas (`_pixels`)."""
    figure.canvas.draw()
    return _pixels(figure)


def _save(figure: Figure, path: Path) -> None:
    figure.savefig(path, pil_kwargs=PNG)
    plt.close(figure)


def _first_painted(pixels: np.ndarray, start: int = 0) -> int:
    """The first row from `start` on with a pixel not of the background; else the height.

    The background is the top left corner's colour, which lies outside every panel.
    """
    background = pixels[0, 0]
    for row in range(start, len(pixels), _BAND):
        band = (pixels[row:row + _BAND] != background).any(axis=(1, 2))
        if band.any():
            return row + int(band.argmax())
    return len(pixels)


def _send_lower(figure: Callable[[tuple[int, int] | None], Figure], rows: tuple[int, int],
                writing: int) -> None:
    """The forked process: draw the rows `rows`, write their pixels into `writing`, leave."""
    status = 1
    try:
        pixels = _drawn(figure(rows))
        top = _first_painted(pixels)
        with os.fdopen(writing, "wb", buffering=0) as stream:
            stream.write(_HEAD.pack(*pixels.shape[:2], top))
            stream.write(pixels[top:].data.cast("B"))
        status = 0
    finally:  # leave without the parent's exit hooks; a failure sends nothing whole
        os._exit(status)


def _receive(reading: int, pixels: np.ndarray) -> bool:
    """Read the lower part's pixels from `reading` into the upper part's `pixels`.

    False if they did not come whole (`pixels` then partly overwritten) or the upper part
    painted a row they cover (unchanged).
    """
    with os.fdopen(reading, "rb", buffering=0, closefd=False) as stream:
        head = stream.read(_HEAD.size)
        if len(head) != _HEAD.size:
            return False
        height, width, top = _HEAD.unpack(head)
        if (height, width) != pixels.shape[:2] or _first_painted(pixels, top) < height:
            return False
        target = pixels[top:].data.cast("B")
        got = 0
        while got < len(target):
            count = stream.readinto(target[got:])
            if not count:
                break
            got += count
    return got == len(target)  # else torn: the whole figure is drawn again anyway
