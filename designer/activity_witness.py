"""A point of a behaviour's own ranges at which its activity is certainly positive.

The activity-flow rule asks z3 whether a behaviour's activity is 0 over its own declared
ranges (`locally_idle`); most behaviours that reach the question are not, and one point shows
it. `active_point(problem)` picks points of the ranges, keeps the first at which the runtime's
float functions give a positive activity, and confirms it with interval enclosures at the point
(`local_meta`), which hold for the real functions z3 reasons about: an activity enclosure above
0, and no hazard site reached (the query assumes none). The point is then a model of the query,
whose answer is "not idle", as z3's is when it finds a model within its resource limit.

>>> from ib2c.designer.check import check_network
>>> from ib2c.designer.proofs_model import describe
>>> ir = check_network("tests/fixtures/turn_and_stop.yaml").ir
>>> point = active_point(describe(ir.node("stop"), ir)[0])
>>> point is not None and 0.0 <= point[0] <= 4.0
True
"""

from __future__ import annotations

import math
import random

from ib2c.designer.activity_ranges import local_meta
from ib2c.designer.expressions import Symbol
from ib2c.designer.intervals import Interval
from ib2c.designer.proofs_hazards import hazard_free
from ib2c.designer.proofs_model import ACTIVITY, Bounds, Problem, evaluate

POINTS = 32
"""How many points are tried before the question goes to the solver."""
SPREAD = 2.0
"""How far from a finite end (or from 0) points are drawn on an unbounded side."""


def active_point(problem: Problem) -> tuple[float, ...] | None:
    """Values of v0, v1, … within their ranges at which the activity is certainly > 0.

    The points are drawn from a generator of fixed seed, so the answer depends only on the
    problem. None: no point was found (which proves nothing).
    """
    draw = random.Random(0)
    for _ in range(POINTS):
        values = [_pick(draw, bounds) for _, bounds in problem.variables]
        iota = _iota(problem, values)
        try:
            positive = evaluate(problem, values, iota).activity > 0
        except (ArithmeticError, ValueError):
            positive = False
        if positive and _confirmed(problem, values, iota):
            return tuple(values)
    return None


def _pick(draw: random.Random, bounds: Bounds) -> float:
    lo, hi = bounds if bounds is not None else (-math.inf, math.inf)
    if lo == -math.inf and hi == math.inf:
        lo, hi = -SPREAD, SPREAD
    elif lo == -math.inf:
        lo = hi - SPREAD
    elif hi == math.inf:
        hi = lo + SPREAD
    return min(max(draw.uniform(lo, hi), lo), hi)


def _iota(problem: Problem, values: list[float]) -> float:
    """ι at the point: its upper end when free, else stimulation · (1 − max inhibition)."""
    if problem.sources is None:
        return problem.iota[1]
    stimulation, inhibitions = problem.sources

    def item(source: int | float) -> float:
        return values[source] if isinstance(source, int) else source

    return item(stimulation) * (1.0 - max([0.0, *(item(i) for i in inhibitions)]))


def _confirmed(problem: Problem, values: list[float], iota: float) -> bool:
    points = {Symbol("input", f"v{k}"): Interval.point(v) for k, v in enumerate(values)}
    boxes = local_meta(problem, points, Interval.point(iota))
    if not boxes[ACTIVITY].lo > 0:
        return False
    return all(hazard_free(expr, boxes.get)
               for expr in (problem.rating, problem.activity, *problem.derived))
