"""Fusion as straight-line C++, specialised to its channel and output counts.

The same operations as `ib2c.library.fusion` (and `ib2c.codegen.python_fusion`) in the same
order: sums start from `T(0)` and add in channel order (C++ `+` associates to the left, and
-ffp-contract=off keeps every product rounded), the strongest channel is found by a strict
`>` scan from channel 0, and every weight is the same quotient (`a_c / sum a_c` or
`a_c / max a_c`). Unrolled, the compiler keeps every value in registers and needs no
buffers, loops or calls.

The statements declare `_fa` (the fused activity before `meta_value`) and `_fr` (the fused
target rating) and assign fused output j to the given target.
"""

from __future__ import annotations

from collections.abc import Sequence


def _sum(terms: Sequence[str]) -> str:
    return "(" + " + ".join(["T(0)", *terms]) + ")"


def _products(weights: Sequence[str], xs: Sequence[str]) -> list[str]:
    return [f"{w} * {x}" for w, x in zip(weights, xs, strict=True)]


def cpp_fusion_lines(mode: str, iota: str, activities: Sequence[str], ratings: Sequence[str],
                     values: Sequence[Sequence[str]], targets: Sequence[str]) -> list[str]:
    """The statements of one fusion.

    Args:
        mode: `maximum`, `weighted_average` or `weighted_sum`.
        iota: the fusion behaviour's activation.
        activities: each channel's activity (C++ expressions without side effects).
        ratings: each channel's target rating.
        values: per channel, the values of the fused outputs.
        targets: where the fused outputs go.

    Returns:
        Lines of C++.

    >>> cpp_fusion_lines("maximum", "i", ["a0", "a1"], ["r0", "r1"], [["u0"], ["u1"]], ["u"])
    ... # doctest: +NORMALIZE_WHITESPACE
    ['T _fb = a0; T _fr = r0; T _fu0 = u0;',
     'if (a1 > _fb) { _fb = a1; _fr = r1; _fu0 = u1; }', 'const T _fa = i * _fb;', 'u = _fu0;']
    """
    p = len(activities)
    columns = [[channel[j] for channel in values] for j in range(len(targets))]
    pairs = list(zip(targets, columns, strict=True))
    if mode == "maximum":
        first = [f"T _fb = {activities[0]};", f"T _fr = {ratings[0]};"]
        first += [f"T _fu{j} = {values[0][j]};" for j in range(len(targets))]
        lines = [" ".join(first)]
        for c in range(1, p):
            assign = [f"_fb = {activities[c]};", f"_fr = {ratings[c]};"]
            assign += [f"_fu{j} = {values[c][j]};" for j in range(len(targets))]
            lines.append(f"if ({activities[c]} > _fb) {{ {' '.join(assign)} }}")
        return (lines + [f"const T _fa = {iota} * _fb;"]
                + [f"{t} = _fu{j};" for j, t in enumerate(targets)])
    count = f"T({float(p)!r})"
    if mode == "weighted_average":
        # Normalised weights w_c = a_c / sum a_c, like the library: a_c * x_c could underflow.
        weights = [f"_w{c}" for c in range(p)]
        return (["T _fa;", "T _fr;", f"const T _ft = {_sum(activities)};",
                 "if (_ft == T(0)) {", f"  _fa = {iota} * T(0);",
                 f"  _fr = {_sum(ratings)} / {count};"]
                + [f"  {t} = {_sum(column)} / {count};" for t, column in pairs]
                + ["} else {"]
                + [f"  const T {w} = {a} / _ft;" for w, a in zip(weights, activities,
                                                                 strict=True)]
                + [f"  _fa = {iota} * {_sum(_products(weights, activities))};",
                   f"  _fr = {_sum(_products(weights, ratings))};"]
                + [f"  {t} = {_sum(_products(weights, column))};" for t, column in pairs]
                + ["}"])
    assert mode == "weighted_sum", mode
    quotients = [f"_w{c}" for c in range(p)]
    shares = [f"({a} / _fs)" for a in activities]
    lines = ["T _fa;", "T _fr;", f"T _fb = {activities[0]};"]
    lines += [f"_fb = ib2c::math::maximum_with_number<T>(_fb, {a});" for a in activities[1:]]
    return (lines + ["if (_fb == T(0)) {", f"  _fa = {iota} * T(0);",
                     f"  _fr = {_sum(ratings)} / {count};"]
            + [f"  {t} = T(0);" for t in targets]
            + ["} else {", f"  const T _fs = {_sum(activities)};"]
            + [f"  const T {q} = {a} / _fb;" for q, a in zip(quotients, activities, strict=True)]
            + [f"  const T _fq = {_sum(_products(quotients, activities))};",
               f"  _fa = {iota} * (_fq < T(1) ? _fq : T(1));",
               f"  _fr = {_sum(_products(shares, ratings))};"]
            + [f"  {t} = {_sum(_products(quotients, column))};" for t, column in pairs]
            + ["}"])
