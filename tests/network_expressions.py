"""Expression mixes of the random networks (`tests/network_generator.py`): the profiles.

A profile decides which expressions a random behaviour computes. Two exist:

`typical` — what real iB2C networks compute (book ch. 8, the spec's examples, the library's
behaviour skills, `examples/05_flagship_explorer`): ratings are ramps of a sensed value
(literal or param bounds), maxima of ramps, `min(abs(e) / k, 1)` and clamps; outputs are gains,
differences, clamped products, min/max, comparisons (`select`) and sums; activities are
`iota` times a function of the rating. Per expression node of an output the draw is

    ==========================================  ======
    form                                        share
    ==========================================  ======
    leaf (local input, param, literal)           25 %
    `k * a` (gain)                               20 %
    `(a - b)`, `(a + b)`, `(a * b)`              20 %
    `clamp(k * a, -c, c)`                        12 %
    `min(a, b)` / `max(a, b)`                     8 %
    `select(a <= b + c, u, v)`                    7 %
    `a / k` (k a param)                           4 %
    `sin`, `cos`, `atan2`, `hypot`, `sqrt(abs)`   4 %
    ==========================================  ======

and ratings are 45 % `ramp(x, lo, hi)` (literal bounds), 15 % `ramp(x, k0, k1)` (param bounds),
15 % `max(ramp(…), 0.5 * ramp(…))`, 10 % `min(abs(x) / k, 1)`, 10 % `clamp(k * x, 0, 1)` and
5 % `sigmoid(x, lo, hi)` (one cosine). Every rating reads a local input; one activity in
fourteen is the cosine-shaped `iota * sigmoid(rating, 0, 1)`, the rest are products, minima,
maxima and selects of `iota` and the rating. Every expression behaviour reads at least two
locals: a network input (one in twenty a dead-reckoning value, read through `wrap_angle`)
and, mostly, an output or target rating of an earlier behaviour. In the 1000-behaviour
benchmark network (seed 1) 27 % of the expression behaviours evaluate a libm function
(0.38 calls per behaviour: sigmoid, wrap_angle, hypot, sin, atan2, cos, sqrt).

`heavy` — the stress mix: every node draws uniformly from sixteen forms, six of which call
`exp`, `log`, `atan2`, `hypot`, `sqrt` or `tan`, and ratings include the constant `0` and the
step `ramp(a, lo, lo)`. In the same network 87 % of the expression behaviours call libm, 2.6
times per cycle on average. It covers the whole function catalogue (`**`, `floor`, `ceil`,
`tan`, `exp`, `log` only appear here) and is what the differential tests mostly use.

>>> import random
>>> typical = TypicalExpressions(random.Random(1), ["x0", "x1"], ["k0", "k1"])
>>> typical.unit().startswith(("ramp", "max", "min", "clamp", "sigmoid"))
True
"""

from __future__ import annotations

import random

PROFILES = ("typical", "heavy")
_UNARY = ("sin", "cos", "abs", "floor", "ceil", "wrap_angle")


def _pick(rng: random.Random, table: tuple[tuple[int, str], ...]) -> str:
    """A form from (weight, name) pairs."""
    roll = rng.randrange(sum(weight for weight, _ in table))
    for weight, name in table:
        if roll < weight:
            return name
        roll -= weight
    raise AssertionError("weights exhausted")


class HeavyExpressions:
    """Random expressions over a behaviour's locals and the visible params (the heavy mix)."""

    def __init__(self, rng: random.Random, leaves: list[str], params: list[str]) -> None:
        self.rng = rng
        self.leaves = leaves
        self.params = params

    def leaf(self) -> str:
        """A local, a param or a literal."""
        choice = self.rng.random()
        if choice < 0.6 and self.leaves:
            return self.rng.choice(self.leaves)
        if choice < 0.8 and self.params:
            return self.rng.choice(self.params)
        return repr(round(self.rng.uniform(-2.0, 2.0), 2))

    def value(self, depth: int = 2) -> str:
        """An unbounded-sign value whose magnitude stays bounded for bounded leaves."""
        if depth <= 0 or self.rng.random() < 0.25:
            return self.leaf()
        a = self.value(depth - 1)
        form = self.rng.randrange(16)
        if form < 3:
            op = self.rng.choice(("+", "-", "*"))
            return f"({a} {op} {self.value(depth - 1)})"
        if form == 3:
            return f"{self.rng.choice(_UNARY)}({a})"
        if form == 4:
            return f"{a} / (1 + abs({self.value(depth - 1)}))"
        if form == 5:
            return f"{a} / {self.rng.choice(self.params)}" if self.params else f"-{a}"
        if form == 6:
            return f"clamp({a}, -1.5, 1.5)"
        if form == 7:
            fn = self.rng.choice(("min", "max"))
            return f"{fn}({a}, {self.value(depth - 1)}, {self.leaf()})"
        if form == 8:
            return f"sqrt(abs({a}))"
        if form == 9:
            return f"exp(clamp({a}, -3, 3))"
        if form == 10:
            return f"log(1 + abs({a}))"
        if form == 11:
            # times a literal 1: the angle read as whatever unit the expression around needs
            return f"(atan2({a}, {self.value(depth - 1)}) * 1)"
        if form == 12:
            return f"hypot({a}, {self.value(depth - 1)})"
        if form == 13:
            op = self.rng.choice(("<", "<=", ">", ">=", "==", "!="))
            joint = self.rng.choice(("", " and ", " or "))
            condition = f"{a} {op} {self.leaf()}"
            if joint:
                condition = f"{condition}{joint}not {self.leaf()} > {self.value(0)}"
            return f"select({condition}, {self.value(depth - 1)}, {self.value(depth - 1)})"
        if form == 14:
            return f"abs({a}) ** 0.5"
        return f"tan(clamp({a}, -1, 1))"

    def unit(self) -> str:
        """A value in [0, 1] (a target rating)."""
        a = self.value(self.rng.randrange(1, 3))
        lo, hi = sorted(round(self.rng.uniform(-2.0, 2.0), 2) for _ in range(2))
        if self.rng.random() < 0.5:
            lo, hi = hi, lo
        form = self.rng.randrange(6)
        if form == 0:
            return f"ramp({a}, {lo}, {hi})"
        if form == 1:
            return f"sigmoid({a}, {lo}, {hi})"
        if form == 2:
            return f"clamp({a}, 0, 1)"
        if form == 3:
            divisor = self.rng.choice(self.params) if self.params else "0.7"
            return f"min(abs({a}) / {divisor}, 1)"
        if form == 4:
            return "0"
        return f"ramp({a}, {lo}, {lo})"

    def activity(self) -> str:
        """`iota` times a function of the rating in [0, 1]."""
        return self.rng.choice(HEAVY_ACTIVITIES)


HEAVY_ACTIVITIES = ("iota * rating", "iota", "iota * max(0.2, rating)",
                    "iota * min(1, 2 * rating)", "iota * sigmoid(rating, 0, 1)",
                    "select(rating > 0.5, iota, iota * rating)", "iota * (1 - rating)")

_TYPICAL_VALUES = ((25, "leaf"), (20, "gain"), (20, "binary"), (12, "clamp"), (8, "minmax"),
                   (7, "select"), (4, "ratio"), (4, "libm"))
_TYPICAL_UNITS = ((45, "ramp"), (15, "param_ramp"), (15, "max_ramps"), (10, "magnitude"),
                  (10, "clamp"), (5, "sigmoid"))
_TYPICAL_ACTIVITIES = ((6, "iota * rating"), (2, "iota"), (1, "iota * max(0.2, rating)"),
                       (1, "iota * min(1, 2 * rating)"),
                       (1, "select(rating > 0.5, iota, iota * rating)"),
                       (1, "iota * (1 - rating)"), (1, "iota * rating * rating"),
                       (1, "iota * sigmoid(rating, 0, 1)"))


class TypicalExpressions(HeavyExpressions):
    """Random expressions in the proportions of real networks (the typical mix)."""

    def local(self) -> str:
        """One of the behaviour's local inputs (what a rating is computed from)."""
        sensed = [leaf for leaf in self.leaves if leaf not in self.params]
        return self.rng.choice(sensed) if sensed else self.leaf()

    def leaf(self) -> str:
        """A local (70 %), a param (20 %) or a literal."""
        choice = self.rng.random()
        if choice < 0.7 and self.leaves:
            return self.rng.choice(self.leaves)
        if choice < 0.9 and self.params:
            return self.rng.choice(self.params)
        return repr(round(self.rng.uniform(-2.0, 2.0), 2))

    def gain(self) -> str:
        """A literal gain or a param."""
        if self.params and self.rng.random() < 0.3:
            return self.rng.choice(self.params)
        return repr(round(self.rng.uniform(0.2, 3.0), 1))

    def value(self, depth: int = 2) -> str:
        """An output value: gains, differences, clamps, min/max, selects, rarely libm."""
        form = "leaf" if depth <= 0 else _pick(self.rng, _TYPICAL_VALUES)
        if form == "leaf":
            return self.leaf()
        a = self.value(depth - 1)
        if form == "gain":
            return f"{self.gain()} * {a}"
        if form == "binary":
            return f"({a} {self.rng.choice(('-', '+', '*'))} {self.value(depth - 1)})"
        if form == "clamp":
            limit = round(self.rng.uniform(0.3, 2.0), 1)
            sign = "-" if self.rng.random() < 0.2 else ""
            return f"{sign}clamp({self.gain()} * {a}, -{limit}, {limit})"
        if form == "minmax":
            return f"{self.rng.choice(('min', 'max'))}({a}, {self.value(depth - 1)})"
        if form == "select":
            margin = round(self.rng.uniform(0.0, 0.2), 2)
            return (f"select({a} <= {self.leaf()} + {margin}, {self.value(depth - 1)}, "
                    f"{self.value(depth - 1)})")
        if form == "ratio":
            return f"{a} / {self.rng.choice(self.params)}" if self.params else f"0.5 * {a}"
        function = self.rng.choice(("sin", "cos", "atan2", "hypot", "sqrt"))
        if function == "atan2":  # times a literal 1, as above
            return f"(atan2({a}, {self.leaf()}) * 1)"
        if function == "hypot":
            return f"hypot({a}, {self.leaf()})"
        return f"sqrt(abs({a}))" if function == "sqrt" else f"{function}({a})"

    def unit(self) -> str:
        """A target rating in [0, 1] that reads a local."""
        x = self.local()
        lo, hi = (round(self.rng.uniform(-2.0, 2.0), 2) for _ in range(2))
        if lo == hi:
            hi = round(lo + 0.5, 2)
        form = _pick(self.rng, _TYPICAL_UNITS)
        if form == "ramp":
            return f"ramp({x}, {lo}, {hi})"
        if form == "param_ramp" and len(self.params) >= 2:
            first, second = self.rng.sample(self.params, 2)
            return f"ramp({x}, {first}, {second})"
        if form in ("max_ramps", "param_ramp"):
            return f"max(ramp({x}, {lo}, {hi}), 0.5 * ramp({self.local()}, {hi}, {lo}))"
        if form == "magnitude":
            divisor = self.rng.choice(self.params) if self.params else "0.7"
            return f"min(abs({x}) / {divisor}, 1)"
        if form == "clamp":
            return f"clamp({self.gain()} * {x}, 0, 1)"
        return f"sigmoid({x}, {lo}, {hi})"

    def activity(self) -> str:
        """`iota` times a function of the rating in [0, 1]."""
        return _pick(self.rng, _TYPICAL_ACTIVITIES)


EXPRESSIONS = {"typical": TypicalExpressions, "heavy": HeavyExpressions}
"""The expression class of each profile."""
