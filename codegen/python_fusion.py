"""Fusion as straight-line Python, specialised to its channel and output counts.

`ib2c.library.fusion` loops over flat buffers; unrolled for a known number of channels the
same operations need no buffers and no calls. Every sum starts from `0.0` and adds in
channel order, like the library's `_total`, `_weighted` and `_weighted_column`, every
weight is the same quotient (`a_c / Σa_c` or `a_c / max a_c`), and the strongest channel
is found by the same strict `>` scan from channel 0 (`strongest`), so the results are the
library's to the last bit.

The statements leave the fused activity (before `meta_value`) in `_fa`, the fused target
rating in `_fr` and fused output j in the given target variable.
"""

from __future__ import annotations

from collections.abc import Sequence


def _sum(terms: Sequence[str]) -> str:
    """`(0.0 + t0 + t1 + …)`: Python adds left to right, as the library's loops do."""
    return "(" + " + ".join(["0.0", *terms]) + ")"


def _products(weights: Sequence[str], xs: Sequence[str]) -> list[str]:
    return [f"{w} * {x}" for w, x in zip(weights, xs, strict=True)]


def fusion_lines(mode: str, iota: str, activities: Sequence[str], ratings: Sequence[str],
                 values: Sequence[Sequence[str]], targets: Sequence[str]) -> list[str]:
    """The statements of one fusion.

    Args:
        mode: `maximum`, `weighted_average` or `weighted_sum`.
        iota: the fusion behaviour's activation (a name).
        activities: each channel's activity (names or literals).
        ratings: each channel's target rating.
        values: per channel, the values of the fused outputs.
        targets: the variables receiving the fused outputs.

    Returns:
        Lines of Python, indented relative to the block.

    >>> fusion_lines("maximum", "i", ["a0", "a1"], ["r0", "r1"], [["u0"], ["u1"]], ["u"])
    ['_fb = a0; _fr = r0; u = u0', 'if a1 > _fb: _fb = a1; _fr = r1; u = u1', '_fa = i * _fb']
    """
    p = len(activities)
    columns = [[channel[j] for channel in values] for j in range(len(targets))]
    if mode == "maximum":
        lines = []
        for c in range(p):
            assign = "; ".join([f"_fb = {activities[c]}", f"_fr = {ratings[c]}"]
                               + [f"{t} = {values[c][j]}" for j, t in enumerate(targets)])
            lines.append(assign if c == 0 else f"if {activities[c]} > _fb: {assign}")
        return lines + [f"_fa = {iota} * _fb"]
    count = repr(float(p))
    if mode == "weighted_average":
        # Normalised weights w_c = a_c / Σa_c, like the library: a_c·x_c could underflow.
        weights = [f"_w{c}" for c in range(p)]
        return ([f"_ft = {_sum(activities)}", "if _ft == 0.0:",
                 f"    _fa = {iota} * 0.0", f"    _fr = {_sum(ratings)} / {count}"]
                + [f"    {t} = {_sum(column)} / {count}" for t, column in zip(targets, columns,
                                                                               strict=True)]
                + ["else:"] + [f"    {w} = {a} / _ft" for w, a in zip(weights, activities,
                                                                      strict=True)]
                + [f"    _fa = {iota} * {_sum(_products(weights, activities))}",
                   f"    _fr = {_sum(_products(weights, ratings))}"]
                + [f"    {t} = {_sum(_products(weights, column))}"
                   for t, column in zip(targets, columns, strict=True)])
    assert mode == "weighted_sum", mode
    quotients = [f"_w{c}" for c in range(p)]
    shares = [f"({a} / _fs)" for a in activities]
    lines = [f"_fb = {activities[0]}"] + [f"if {a} > _fb: _fb = {a}" for a in activities[1:]]
    return (lines + ["if _fb == 0.0:", f"    _fa = {iota} * 0.0",
                     f"    _fr = {_sum(ratings)} / {count}"]
            + [f"    {t} = 0.0" for t in targets]
            + ["else:", f"    _fs = {_sum(activities)}"]
            + [f"    {q} = {a} / _fb" for q, a in zip(quotients, activities, strict=True)]
            + [f"    _fq = {_sum(_products(quotients, activities))}",
               f"    _fa = {iota} * (_fq if _fq < 1.0 else 1.0)",
               f"    _fr = {_sum(_products(shares, ratings))}"]
            + [f"    {t} = {_sum(_products(quotients, column))}"
               for t, column in zip(targets, columns, strict=True)])
