"""Principle 4, fusion neutrality, decided for the fusion modes (book §8.3.2, spec §2.1).

`fused(mode, iota, activities, ratings)` gives the fused activity and target rating of a mode as
z3 terms, formula for formula as `ib2c.library.fusion` computes them (including the all-zero
cases and the lowest-index tie rule of `maximum`); the tests check the two agree numerically.
`neutrality(mode, p)` proves, for p channels with a_c, r_c, ι ∈ [0, 1], that

    min_c a_c · ι ≤ a ≤ min(1, Σ a_c) · ι   and   min_c r_c ≤ r ≤ max_c r_c

or returns a counterexample. Results are cached by (mode, p): a network pays once per
channel count. A mode without formulas here (a fusion the language does not know) is
undecided rather than assumed neutral.

>>> neutrality("weighted_average", 3).status.value
'proved'
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import z3

from ib2c.designer.proofs import TIMEOUT_MS, Status
from ib2c.designer.smt import SLACK, value_of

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
    p = len(activities)
    zero = z3.RealVal(0)
    if mode == "maximum":
        best, rating = activities[0], ratings[0]
        for c in range(1, p):
            better = activities[c] > best  # strict: ties keep the lowest index
            best = z3.If(better, activities[c], best)
            rating = z3.If(better, ratings[c], rating)
        return iota * best, rating
    if mode not in ("weighted_average", "weighted_sum"):
        raise KeyError(mode)
    total = _sum(activities)
    squares = _sum([a * a for a in activities])
    mean = _sum(ratings) / p
    weighted = _sum([a * r for a, r in zip(activities, ratings, strict=True)])
    if mode == "weighted_average":
        return (z3.If(total == 0, zero, iota * (squares / total)),
                z3.If(total == 0, mean, weighted / total))
    largest = _fold(activities, max)
    ratio = squares / largest
    return (z3.If(largest == 0, zero, iota * z3.If(ratio < 1, ratio, z3.RealVal(1))),
            z3.If(largest == 0, mean, weighted / total))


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
    bounds hold for a exactly when they hold for A (or ι = 0). For the weighted modes a direct
    query is nonlinear in all channels at once, so the proof goes in two steps: elementary
    lemmas over the sums S1 = Σa_c, S2 = Σa_c², W = Σa_c·r_c, M = max a_c, m = min a_c (each
    checked by the solver on the channel variables, where it is linear in the monomials), then
    the claim over those few quantities alone. A refutation always comes from the direct query.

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
    claims = _claims(activities, ratings, activity, rating)
    unit = [z3.And(v >= 0, v <= 1) for v in (*activities, *ratings)]
    if mode != "maximum" and _by_lemmas(activities, ratings, claims, unit, timeout_ms):
        return FusionOutcome(Status.PROVED)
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


def _claims(activities, ratings, activity, rating) -> list[z3.BoolRef]:
    """The four ways principle 4 can fail, for the ι-free activity A."""
    total = _sum(activities)
    cap = z3.If(total < 1, total, z3.RealVal(1))
    return [activity < _fold(activities, min) - SLACK, activity > cap + SLACK,
            rating < _fold(ratings, min) - SLACK, rating > _fold(ratings, max) + SLACK]


def _by_lemmas(activities, ratings, claims, unit, timeout_ms: int) -> bool:
    p = len(activities)
    s1, s2, w, big, small, r_lo, r_hi, r_sum = z3.Reals("S1 S2 W M m Rlo Rhi Rsum")
    atoms = [(_sum(activities), s1), (_sum([a * a for a in activities]), s2),
             (_sum([a * r for a, r in zip(activities, ratings, strict=True)]), w),
             (_fold(activities, max), big), (_fold(activities, min), small),
             (_fold(ratings, min), r_lo), (_fold(ratings, max), r_hi), (_sum(ratings), r_sum)]
    # Each lemma over the few quantities, and the same lemma with every product of a channel
    # value written as its own variable (P = a², Q = a·M, N = a·m, U = a·r, L = a·Rlo,
    # H = a·Rhi, BB = M²): then the lemma follows linearly from per-channel facts that are
    # instances of x·y ≥ 0 for x, y ≥ 0.
    mono = {name: [z3.Real(f"{name}{c}") for c in range(p)] for name in "PQNULH"}
    squared = z3.Real("BB")
    total, ratings_sum = _sum(activities), _sum(ratings)
    lemmas = [
        (small >= 0, small >= 0), (small <= big, small <= big), (big <= 1, big <= 1),
        (big <= s1, big <= total), (r_lo >= 0, r_lo >= 0), (r_hi <= 1, r_hi <= 1),
        (r_lo <= r_hi, r_lo <= r_hi), ((s1 == 0) == (big == 0), (total == 0) == (big == 0)),
        (p * r_lo <= r_sum, p * r_lo <= ratings_sum), (r_sum <= p * r_hi, ratings_sum <= p * r_hi),
        (small * s1 <= s2, _sum(mono["N"]) <= _sum(mono["P"])),
        (s2 <= big * s1, _sum(mono["P"]) <= _sum(mono["Q"])),
        (s2 >= big * big, _sum(mono["P"]) >= squared),
        (r_lo * s1 <= w, _sum(mono["L"]) <= _sum(mono["U"])),
        (w <= r_hi * s1, _sum(mono["U"]) <= _sum(mono["H"])),
    ]
    facts = []
    for extreme, terms, above in ((big, activities, True), (small, activities, False),
                                  (r_hi, ratings, True), (r_lo, ratings, False)):
        facts += [extreme >= t if above else extreme <= t for t in terms]
        facts.append(z3.Or(*[extreme == t for t in terms]))
    for c in range(p):
        P, Q, N, U, L, H = (mono[name][c] for name in "PQNULH")
        facts += [P <= Q, P >= N, U >= L, U <= H, P >= 0]
    facts.append(z3.Or(*[z3.And(big == a, mono["P"][c] == squared)
                         for c, a in enumerate(activities)]))
    for _, concrete in lemmas:
        answer, _ = _check([*unit, *facts, z3.Not(concrete)], timeout_ms)
        if answer != z3.unsat:
            return False
    channels = set(map(str, (*activities, *ratings)))
    abstract_lemmas = [lemma for lemma, _ in lemmas]
    for claim in claims:
        abstract = z3.substitute(claim, *atoms)
        if _mentions(abstract, channels):
            return False
        answer, _ = _check([*abstract_lemmas, abstract], timeout_ms)
        if answer != z3.unsat:
            return False
    return True


def _check(facts: list, timeout_ms: int):
    solver = z3.Solver()
    solver.set("timeout", timeout_ms)
    solver.add(*facts)
    return solver.check(), solver


def _mentions(term: z3.ExprRef, names: set[str]) -> bool:
    if z3.is_const(term) and term.decl().kind() == z3.Z3_OP_UNINTERPRETED:
        return str(term) in names
    return any(_mentions(child, names) for child in term.children())


def _sum(terms: Sequence[z3.ArithRef]) -> z3.ArithRef:
    return z3.Sum(*terms) if len(terms) > 1 else terms[0]


def _fold(terms: Sequence[z3.ArithRef], pick) -> z3.ArithRef:
    result = terms[0]
    for t in terms[1:]:
        result = z3.If(t < result, t, result) if pick is min else z3.If(t > result, t, result)
    return result
