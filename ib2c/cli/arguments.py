"""Argument types of the command line: each refuses what the run could not use.

argparse turns the `ArgumentTypeError` into a usage message and exit status 2, before
anything is loaded or run.

>>> seed("7"), count("0"), duration("2.5"), pose("1,-2,0.5")
(7, 0, 2.5, (1.0, -2.0, 0.5))
>>> duration("nan")
Traceback (most recent call last):
argparse.ArgumentTypeError: `nan` is not a positive finite number of seconds
"""

from __future__ import annotations

import argparse
import math

from ib2c.designer.quantities import MAX_ANGLE, MAX_COORDINATE
from ib2c.designer.report import visible

SEED_LIMIT = 2**63


def seed(text: str) -> int:
    """A noise seed: a whole number in [0, 2⁶³)."""
    value = _integer(text, "a seed")
    if not 0 <= value < SEED_LIMIT:
        raise argparse.ArgumentTypeError(f"seed {visible(text.strip(), 60)} is outside [0, 2**63)")
    return value


def count(text: str) -> int:
    """A whole number ≥ 0."""
    value = _integer(text, "a count")
    if value < 0:
        raise argparse.ArgumentTypeError(f"`{visible(text.strip(), 60)}` is negative")
    return value


def duration(text: str) -> float:
    """A positive, finite time [s]."""
    value = _number(text)
    if not 0.0 < value < math.inf:
        raise argparse.ArgumentTypeError(f"`{visible(text.strip(), 60)}` is not a positive "
                                         "finite number of seconds")
    return value


def tolerance(text: str) -> float:
    """A relative tolerance: finite and ≥ 0."""
    value = _number(text)
    if not 0.0 <= value < math.inf:
        raise argparse.ArgumentTypeError(f"`{visible(text.strip(), 60)}` is not a finite "
                                         "tolerance ≥ 0")
    return value


def pose(text: str) -> tuple[float, float, float]:
    """X,Y,THETA: a finite position [m, m] and heading [rad]."""
    parts = text.split(",")
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"`{visible(text, 60)}`: write X,Y,THETA")
    values = tuple(_number(part) for part in parts)
    if not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"`{visible(text, 60)}`: the pose must be finite")
    x, y, theta = values
    if max(abs(x), abs(y)) > MAX_COORDINATE or abs(theta) > MAX_ANGLE:
        raise argparse.ArgumentTypeError(
            f"`{visible(text, 60)}`: a position lies within {MAX_COORDINATE:g} m of the origin "
            f"and a heading within {MAX_ANGLE:g} rad")
    return (x, y, theta)


def _integer(text: str, what: str) -> int:
    word = text.strip()
    if not (word.isascii() and word.lstrip("+-").isdigit()) or len(word) > 40:
        raise argparse.ArgumentTypeError(f"`{visible(text, 60)}` is not {what} (a whole number)")
    return int(word)


def _number(text: str) -> float:
    word = text.strip()
    try:
        if not word.isascii() or "_" in word or len(word) > 60:
            raise ValueError
        return float(word)
    except ValueError:
        raise argparse.ArgumentTypeError(f"`{visible(text, 60)}` is not a number") from None
