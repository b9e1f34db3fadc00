"""Units as written in network files and skill signatures, compared after normalisation.

>>> same_unit("m/s", "m s^-1"), same_unit("rad", "m"), same_unit("1", ""), same_unit("rad", "1")
(True, False, True, True)
>>> same_unit("1/s", "s^-1"), same_unit("rad/s", "1/s")
(True, True)
"""

from __future__ import annotations

import re

_POWER = re.compile(r"^([A-Za-z]+)\^?(-?\d+)?$")


def _factors(unit: str) -> dict[str, int]:
    text = unit.replace("·", " ").replace("*", " ").strip()
    if text in ("", "1", "-"):
        return {}
    factors: dict[str, int] = {}
    sign = 1
    for token in re.split(r"\s+|(/)", text):
        if not token:
            continue
        if token == "/":
            sign = -1
            continue
        if token == "1":  # `1/s`
            continue
        match = _POWER.match(token)
        if match is None:
            return {unit: 1}
        base, power = match.group(1), int(match.group(2) or 1)
        factors[base] = factors.get(base, 0) + sign * power
    return {k: v for k, v in factors.items() if v}


def same_unit(a: str, b: str) -> bool:
    """Tell whether two unit strings mean the same unit (`m/s` = `m s^-1`; `1` = `` = `rad`).

    Angles in rad are pure numbers, as in SI.
    """
    def pure(unit: str) -> dict[str, int]:
        return {k: v for k, v in _factors(unit).items() if k != "rad"}

    return pure(a) == pure(b)
