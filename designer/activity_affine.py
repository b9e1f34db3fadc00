"""Affine enclosures of a behaviour's ι, r and a over its own ranges.

`local_activity(problem)` of `activity_ranges` encloses the activity with intervals, which
forget that the rating and the activity read the same inputs: `iota * (1 - rating)` with a
rating of 1 wherever ι is positive is 0, but its interval is [0, 1]. `affine_activity(problem)`
follows the same steps with affine forms (`affine.py`), one noise symbol per variable, so such
correlations survive, and proves more behaviours idle without a solver. Like the intervals, it
leaves hazard points out (the queries it replaces assume none).

>>> from ib2c.designer.check import check_network
>>> from ib2c.designer.proofs_model import describe
>>> ir = check_network("tests/fixtures/turn_and_stop.yaml").ir
>>> affine_activity(describe(ir.node("stop"), ir)[0]).hi > 0
True
"""

from __future__ import annotations

from ib2c.designer.activity_ranges import meta_interval
from ib2c.designer.affine import Affine, Noise, evaluate
from ib2c.designer.expressions import Expr, Symbol
from ib2c.designer.intervals import Interval
from ib2c.designer.proofs_model import IOTA, RATING, Problem

_UNIT = Interval(0.0, 1.0)


def affine_activity(problem: Problem) -> Interval:
    """An enclosure of the activity over the problem's own declared ranges.

    The whole unit interval when some form is unbounded (nothing is proved then).
    """
    noise = Noise()
    forms: dict[Symbol, Affine | None] = {
        Symbol("input", f"v{k}"): noise.of(Interval(*bounds)) if bounds is not None else None
        for k, (_, bounds) in enumerate(problem.variables)}
    if problem.sources is None:
        forms[IOTA] = noise.of(Interval(*problem.iota))
    else:
        stimulation, inhibitions = problem.sources
        inhibition: Affine | None = Affine(0.0)
        for item in inhibitions:
            term = _item(forms, item)
            inhibition = _larger(inhibition, term, noise)
        source = _item(forms, stimulation)
        forms[IOTA] = None if source is None or inhibition is None \
            else source * (Affine(1.0) - inhibition)
    forms[RATING] = _meta(problem.rating, forms, noise)
    activity = _meta(problem.activity, forms, noise)
    return activity.range() if activity is not None else _UNIT


def _item(forms: dict[Symbol, Affine | None], item: int | float) -> Affine | None:
    return forms[Symbol("input", f"v{item}")] if isinstance(item, int) else Affine(item)


def _larger(a: Affine | None, b: Affine | None, noise: Noise) -> Affine | None:
    """max(a, b), as the model's If(b > a, b, a)."""
    if a is None or b is None:
        return None
    difference = (b - a).range()
    if difference.hi <= 0:
        return a
    if difference.lo >= 0:
        return b
    return noise.of(Interval(max(a.range().lo, b.range().lo), max(a.range().hi, b.range().hi)))


def _meta(expr: Expr, forms: dict[Symbol, Affine | None], noise: Noise) -> Affine | None:
    """The form of a meta value: the raw one when it lies in [0, 1], else a fresh symbol."""
    raw = evaluate(expr, forms.get, noise)
    if raw is None:
        return noise.of(_UNIT)
    box = raw.range()
    if box.lo >= 0 and box.hi <= 1:
        return raw
    return noise.of(meta_interval(box))
