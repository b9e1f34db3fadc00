"""Whether a written vector file still holds what its generator computes now.

The generators compare numbers, not text: a libm or a numpy build that rounds the last bit of a
sine differently (SIMD loops on one machine, scalar on another) must not make a vector file
"stale", while a changed case, a changed count or a number that moved by more than
`TOLERANCE` must. Plain Python only, like the generators, which never import the product.

>>> same_data({"a": [1.0, None, "x"]}, {"a": [1.0 + 1e-15, None, "x"]})
True
>>> same_data({"a": [1.0]}, {"a": [1.0001]}), same_data([1, 2], [1, 2, 3])
(False, False)
"""

from __future__ import annotations

import json
import math
from pathlib import Path

TOLERANCE = 1e-12
"""Relative (and, near zero, absolute) difference two numbers may have and still agree."""


def same_data(old: object, new: object, tolerance: float = TOLERANCE) -> bool:
    """Tell whether two parsed JSON values agree: the same structure and strings, every number
    within `tolerance` (NaN agrees with NaN, an infinity with the same infinity)."""
    if isinstance(old, bool) or isinstance(new, bool):
        return old is new
    if isinstance(old, int | float) and isinstance(new, int | float):
        if math.isnan(old) or math.isnan(new):
            return math.isnan(old) and math.isnan(new)
        if math.isinf(old) or math.isinf(new):
            return old == new
        return abs(old - new) <= tolerance * max(1.0, abs(old), abs(new))
    if isinstance(old, list) and isinstance(new, list):
        return len(old) == len(new) and all(same_data(a, b, tolerance)
                                            for a, b in zip(old, new, strict=True))
    if isinstance(old, dict) and isinstance(new, dict):
        return old.keys() == new.keys() and all(same_data(old[k], new[k], tolerance)
                                                for k in old)
    return old == new


def is_fresh(path: Path, text: str, tolerance: float = TOLERANCE) -> bool:
    """Tell whether the JSON file at `path` holds the data of `text` (see `same_data`)."""
    if not path.exists():
        return False
    try:
        old = json.loads(path.read_text(encoding="utf-8"))
    except ValueError:
        return False
    return same_data(old, json.loads(text), tolerance)


def write_or_check(files: dict[Path, str], argv: list[str]) -> int:
    """A generator's `main`: write every file, or with `--check` in `argv` only compare them.

    Args:
        files: path → text of every vector file the generator writes.
        argv: the command line after the script's name.

    Returns:
        The exit code: 1 when `--check` found a file stale (they are listed on stdout), else 0.
    """
    if "--check" in argv:
        stale = [path.name for path, text in files.items() if not is_fresh(path, text)]
        print("stale: " + ", ".join(stale) if stale else "up to date")
        return 1 if stale else 0
    for path, text in files.items():
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return 0
