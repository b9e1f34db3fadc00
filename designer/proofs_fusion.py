"""Principle 4, fusion neutrality, proved once per fusion mode for every channel count.

`fused(mode, iota, activities, ratings)` gives the fused activity and target rating of a mode as
z3 terms, formula for formula as `ib2c.library.fusion` computes them (including the all-zero
cases and the lowest-index tie rule of `maximum`); the tests check the two agree numerically.
`neutrality(mode, p)` proves, for p channels with a_c, r_c, ι ∈ [0, 1], that

    min_c a_c · ι ≤ a ≤ min(1, Σ a_c) · ι   and   min_c r_c ≤ r ≤ max_c r_c

or returns a counterexample. The proof is about the mode, not about p (`mode_lemma`): the
weighted modes read the channels only through the sums p, S1 = Σa_c, S2 = Σa_c², W = Σa_c·r_c,
R = Σr_c and the extremes; `maximum` returns one channel's activity and one channel's rating.
Facts about those quantities that hold for every p come from one channel at a time (a
per-channel inequality whose coefficients do not depend on the channel sums to the same
inequality of the sums), and z3 proves each such channel fact, and then the claim over the
quantities with p symbolic, once per mode. For a given p it remains to see that the terms of
`fused` are an instance of the lemma, a walk over the terms with no solver. A formula that is
no instance (or a lemma that fails) falls back to direct queries over all channels, which also
give the counterexample of a refutation. A mode without formulas here (a fusion the language
does not know) is undecided rather than assumed neutral.

>>> neutrality("weighted_average", 300).status.value
'proved'
>>> mode_lemma("maximum")
True
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import z3

from ib2c.designer.proofs import TIMEOUT_MS, Status
from ib2c.designer.smt import SLACK, one_shot_solver, value_of

MODES = ("maximum", "weighted_average", "weighted_sum")


def fused(mode: str, iota: z3.ArithRef, activities: Sequence[z3.ArithRef],
          ratings: Sequence[z3.ArithRef]) -> tuple[z3.ArithRef, z3.ArithRef]:
    """The fused activity and target rating of `mode` (KeyError for an unknown mode).

    Examples:
        >>> a, r = fused("maximum", z3.RealVal(1), [z3.RealVal("0.2"), z3.RealVal("0.8")],
        ...              [z3.RealVal("0.1"), z3.RealVal("0.5")])
        >>> z3.simplify(a), z3.simplify(r)
        (4/5, 1/2)
    """
    if mode == "maximum":
        best, rating = activities[0], ratings[0]
        for c in range(1, len(activities)):
            better = activities[c] > best  # strict: ties keep the lowest index
            best = z3.If(better, activities[c], best)
            rating = z3.If(better, ratings[c], rating)
        return iota * best, rating
    return weighted(mode, iota, Sums.of(activities, ratings))


@dataclass(frozen=True)
class Sums:
    """What the weighted modes read of their channels.

    Attributes:
        count: p, the number of channels (a number, or a symbol in the lemma).
        total: S1 = Σ a_c.
        squares: S2 = Σ a_c².
        weighted: W = Σ a_c · r_c.
        largest: M = max a_c.
        ratings: R = Σ r_c.
    """

    count: z3.ArithRef | int
    total: z3.ArithRef
    squares: z3.ArithRef
    weighted: z3.ArithRef
    largest: z3.ArithRef
    ratings: z3.ArithRef

    @staticmethod
    def of(activities: Sequence[z3.ArithRef], ratings: Sequence[z3.ArithRef]) -> Sums:
        """The sums of concrete channels."""
        return Sums(len(activities), _sum(activities), _sum([a * a for a in activities]),
                    _sum([a * r for a, r in zip(activities, ratings, strict=True)]),
                    _fold(activities, max), _sum(ratings))


def weighted(mode: str, iota: z3.ArithRef, sums: Sums) -> tuple[z3.ArithRef, z3.ArithRef]:
    """The fused activity and rating of a weighted mode from its sums (KeyError otherwise).

    Examples:
        >>> s = Sums(2, z3.RealVal(1), z3.RealVal("0.68"), z3.RealVal("0.42"), z3.RealVal("0.8"),
        ...          z3.RealVal("0.6"))
        >>> [z3.simplify(t) for t in weighted("weighted_average", z3.RealVal(1), s)]
        [17/25, 21/50]
    """
    if mode not in ("weighted_average", "weighted_sum"):
        raise KeyError(mode)
    zero = z3.RealVal(0)
    mean = sums.ratings / sums.count
    if mode == "weighted_average":
        return (z3.If(sums.total == 0, zero, iota * (sums.squares / sums.total)),
                z3.If(sums.total == 0, mean, sums.weighted / sums.total))
    ratio = sums.squares / sums.largest
    return (z3.If(sums.largest == 0, zero,
                  iota * z3.If(ratio < 1, ratio, z3.RealVal(1))),
            z3.If(sums.largest == 0, mean, sums.weighted / sums.total))


@dataclass(frozen=True)
class FusionOutcome:
    """Whether a mode is neutral for p channels, with a counterexample when it is not.

    Attributes:
        status: proved, refuted or undecided.
        values: for a refutation, the name and value of ι, each a_c and r_c, then a and r.
        reason: why it is undecided.
    """

    status: Status
    values: tuple[tuple[str, float], ...] = ()
    reason: str = ""


@functools.lru_cache(maxsize=256)
def neutrality(mode: str, p: int, timeout_ms: int = TIMEOUT_MS) -> FusionOutcome:
    """Decide principle 4 for `mode` with `p` channels.

    ι is factored out first: every mode computes a = ι·A with A free of ι, and for ι ≥ 0 the
    bounds hold for a exactly when they hold for A (or ι = 0). When the terms of `fused` are an
    instance of the mode's lemma and the lemma holds, that is the proof, whatever p is;
    otherwise each way to fail is a direct query over the channels, and a refutation always
    comes from one.

    Args:
        mode: fusion mode name.
        p: number of channels (at least 1).
        timeout_ms: time box of each solver query [ms].

    Returns:
        The outcome.
    """
    activities = [z3.Real(f"a{c}") for c in range(p)]
    ratings = [z3.Real(f"r{c}") for c in range(p)]
    try:
        activity, rating = fused(mode, z3.RealVal(1), activities, ratings)
    except KeyError:
        return FusionOutcome(Status.UNDECIDED, reason=f"no formulas for fusion mode `{mode}`")
    if _instance(mode, activities, ratings, activity, rating) and mode_lemma(mode, timeout_ms):
        return FusionOutcome(Status.PROVED)
    claims = _violations(activity, rating, _sum(activities), _fold(activities, min),
                         _fold(ratings, min), _fold(ratings, max))
    unit = [z3.And(v >= 0, v <= 1) for v in (*activities, *ratings)]
    reasons = []
    for claim in claims:
        answer, solver = _check([*unit, claim], timeout_ms)
        if answer == z3.sat:
            model = solver.model()
            names = [*(f"a{c}" for c in range(p)), *(f"r{c}" for c in range(p))]
            values = [(n, value_of(model, z3.Real(n))) for n in names]
            values += [("activity / iota", value_of(model, activity)),
                       ("rating", value_of(model, rating))]
            return FusionOutcome(Status.REFUTED, tuple(values))
        if answer == z3.unknown:
            reasons.append(solver.reason_unknown())
    if reasons:
        return FusionOutcome(Status.UNDECIDED, reason=f"the solver gave up ({reasons[0]})")
    return FusionOutcome(Status.PROVED)


def _violations(activity, rating, total, smallest, r_lo, r_hi) -> list[z3.BoolRef]:
    """The four ways principle 4 can fail, for the ι-free activity A."""
    cap = z3.If(total < 1, total, z3.RealVal(1))
    return [activity < smallest - SLACK, activity > cap + SLACK,
            rating < r_lo - SLACK, rating > r_hi + SLACK]


@dataclass(frozen=True)
class _Extremes:
    """The smallest and largest activity and rating over the channels."""

    small: z3.ArithRef
    big: z3.ArithRef
    r_lo: z3.ArithRef
    r_hi: z3.ArithRef


def _symbols() -> tuple[Sums, _Extremes]:
    """The lemma's symbols: p and the sums, and the extremes."""
    sums = Sums(*z3.Reals("p S1 S2 W M R"))
    return sums, _Extremes(z3.Real("m"), sums.largest, *z3.Reals("Rlo Rhi"))


def _channel(a: z3.ArithRef, r: z3.ArithRef, e: _Extremes) -> list[z3.BoolRef]:
    """What every channel satisfies: values in [0, 1], between the extremes."""
    return [a >= 0, a <= 1, r >= 0, r <= 1, a >= e.small, a <= e.big, r >= e.r_lo,
            r <= e.r_hi]


def _monomials(a: z3.ArithRef, r: z3.ArithRef) -> dict[str, z3.ArithRef]:
    return {"1": z3.RealVal(1), "a": a, "aa": a * a, "r": r, "ar": a * r}


def _summable(e: _Extremes) -> list[dict[str, z3.ArithRef | int]]:
    """Per-channel inequalities Σ k·monomial ≥ 0 whose coefficients k are the extremes'."""
    return [{"aa": 1, "a": -e.small},   # a·(a − m) ≥ 0
            {"a": e.big, "aa": -1},     # a·(M − a) ≥ 0
            {"ar": 1, "a": -e.r_lo},    # a·(r − Rlo) ≥ 0
            {"a": e.r_hi, "ar": -1},    # a·(Rhi − r) ≥ 0
            {"r": 1, "1": -e.r_lo},     # r − Rlo ≥ 0
            {"1": e.r_hi, "r": -1},     # Rhi − r ≥ 0
            {"1": e.big, "a": -1}]      # M − a ≥ 0


def _combine(terms: dict[str, z3.ArithRef | int], values: dict[str, z3.ArithRef]):
    return z3.Sum(*[k * values[name] for name, k in terms.items()])


@functools.lru_cache(maxsize=8)
def mode_lemma(mode: str, timeout_ms: int = TIMEOUT_MS) -> bool:
    """Whether principle 4 holds for `mode` with any number of channels (z3, once per mode).

    The argument, step by step, each step a solver query over a handful of symbols:

    1. every channel (a, r) satisfies `_channel`; from that alone each inequality of
       `_summable` holds for it, and a ≥ 0 and a² ≥ 0;
    2. summing step 1 over the p channels replaces each monomial by its sum (1 → p, a → S1,
       a² → S2, r → R, a·r → W): the coefficients are the same for every channel, so the summed
       inequality holds for every p; a sum of nonnegative terms is at least any one of them,
       so S1 ≥ x and S2 ≥ x² for the activity x of any channel;
    3. each extreme is the value of some channel, which satisfies `_channel` too;
    4. from steps 2 and 3, with p ≥ 1 a symbol, no way to fail (`_violations`) is possible: for
       the weighted modes with their formulas over the sums, for `maximum` for any one
       channel's activity and any one channel's rating (`_instance` checks that its terms
       pick channels).

    Args:
        mode: fusion mode name.
        timeout_ms: time box of each solver query [ms].

    Returns:
        True when every step is proved; False when one fails or the mode is unknown.
    """
    if mode not in MODES:
        return False
    sums, e = _symbols()
    a, r = z3.Reals("a r")
    one = _channel(a, r, e)
    per_channel = [_combine(terms, _monomials(a, r)) for terms in _summable(e)] + [a, a * a]
    if any(_check([*one, term < 0], timeout_ms)[0] != z3.unsat for term in per_channel):
        return False
    totals = {"1": sums.count, "a": sums.total, "aa": sums.squares, "r": sums.ratings,
              "ar": sums.weighted}
    facts = [sums.count >= 1] + [_combine(terms, totals) >= 0 for terms in _summable(e)]
    witnesses = [(e.small, z3.Real("r_small")), (e.big, z3.Real("r_big")),
                 (z3.Real("a_lo"), e.r_lo), (z3.Real("a_hi"), e.r_hi), (a, r)]
    for x, y in witnesses:
        facts += [*_channel(x, y, e), sums.total >= x, sums.squares >= x * x]
    activity, rating = (a, r) if mode == "maximum" else weighted(mode, z3.RealVal(1), sums)
    claims = _violations(activity, rating, sums.total, e.small, e.r_lo, e.r_hi)
    return all(_check([*facts, claim], timeout_ms)[0] == z3.unsat for claim in claims)


def _instance(mode: str, activities, ratings, activity, rating) -> bool:
    """Whether `fused`'s terms for these channels are what `mode_lemma` is about."""
    if mode == "maximum":
        return (z3.is_mul(activity) and activity.num_args() == 2
                and z3.eq(activity.arg(0), z3.RealVal(1))
                and _picks(activity.arg(1), activities) and _picks(rating, ratings))
    if mode not in MODES:
        return False
    sums, _ = _symbols()
    concrete = Sums.of(activities, ratings)
    pairs = [(sums.count, z3.RealVal(concrete.count)),
             *((getattr(sums, f), getattr(concrete, f))
               for f in ("total", "squares", "weighted", "largest", "ratings"))]
    expected = [z3.substitute(t, *pairs) for t in weighted(mode, z3.RealVal(1), sums)]
    return all(z3.eq(x, y) for x, y in zip(expected, (activity, rating), strict=True))


def _picks(term: z3.ExprRef, leaves: Sequence[z3.ExprRef]) -> bool:
    """Whether every value `term` can take is one of `leaves` (a tree of `If` over them)."""
    allowed = {leaf.get_id() for leaf in leaves}
    pending, seen = [term], set()
    while pending:  # a loop, not recursion: a chain of p choices is p deep
        node = pending.pop()
        if node.get_id() in seen or node.get_id() in allowed:
            continue
        seen.add(node.get_id())
        if not z3.is_app_of(node, z3.Z3_OP_ITE):
            return False
        pending += [node.arg(1), node.arg(2)]
    return True


def _check(facts: list, timeout_ms: int):
    solver = one_shot_solver()
    solver.set("timeout", timeout_ms)
    solver.add(*facts)
    return solver.check(), solver


def _sum(terms: Sequence[z3.ArithRef]) -> z3.ArithRef:
    return z3.Sum(*terms) if len(terms) > 1 else terms[0]


def _fold(terms: Sequence[z3.ArithRef], pick) -> z3.ArithRef:
    result = terms[0]
    for t in terms[1:]:
        result = z3.If(t < result, t, result) if pick is min else z3.If(t > result, t, result)
    return result
