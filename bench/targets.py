"""The speed targets a benchmark measures, judged: what each bench prints after its table.

A target is a bound on one measured figure (a time at most so long, a ratio at least so
large). `table` prints the figures of one run beside their bounds, so a run of `make bench`
says which targets that run met on that machine, in the load phase it met.

>>> print(table([Target("check, 2000 behaviours", 4.2, 5.0, "s"),
...              Target("loop on pymunk", 140.0, 150.0, "× real time", at_least=True)]))
| target | measured | bound | this run |
|---|---:|---:|---|
| check, 2000 behaviours | 4.2 s | ≤ 5 s | met |
| loop on pymunk | 140 × real time | ≥ 150 × real time | not met |
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass


@dataclass(frozen=True)
class Target:
    """One measured figure and its bound.

    Attributes:
        name: what was measured.
        measured: the figure of this run (NaN: not measured, e.g. no compiler).
        bound: the target.
        unit: the unit of both, as printed (`s`, `× real time`, `×`).
        at_least: the figure must reach the bound (a speed-up); else stay within it (a time).
    """

    name: str
    measured: float
    bound: float
    unit: str
    at_least: bool = False

    @property
    def met(self) -> bool | None:
        """Whether this run met the target; None when it measured nothing."""
        if math.isnan(self.measured):
            return None
        return self.measured >= self.bound if self.at_least else self.measured <= self.bound


def _figure(value: float, unit: str) -> str:
    return "n/a" if math.isnan(value) else f"{value:.4g} {unit}"


def table(targets: Iterable[Target]) -> str:
    """A markdown table of the targets: the figure, its bound, met or not in this run."""
    lines = ["| target | measured | bound | this run |", "|---|---:|---:|---|"]
    for target in targets:
        verdict = {True: "met", False: "not met", None: "not measured"}[target.met]
        lines.append(f"| {target.name} | {_figure(target.measured, target.unit)} | "
                     f"{'≥' if target.at_least else '≤'} {target.bound:g} {target.unit} | "
                     f"{verdict} |")
    return "\n".join(lines)
