"""Param values given for a run (`ib2c sim --param NAME=VALUE`, a sweep's grid), checked.

A param may only take values inside the `range:` it declares, where the principle proofs hold
(spec §4); a param without a range is fixed at its value. Every refusal is one line naming the
param, its range and where it is declared, FILE:LINE, and an unknown name gets the nearest
known one as a suggestion.

>>> from ib2c.designer.resolve import build
>>> ir = build("tests/fixtures/sweep/turn_and_stop_ranged.yaml").ir
>>> value_problem(ir, "beta_max", 0.5) is None
True
>>> print(value_problem(ir, "beta_max", 3.0))  # doctest: +ELLIPSIS
`beta_max` = 3 is outside its declared range [0.4, 1.2] (.../turn_and_stop_ranged.yaml:15)...
>>> print(name_problem(ir, "beta_mx"))
no param `beta_mx` in `turn_and_stop_ranged`; did you mean `beta_max`?
>>> print(name_problem(ir, "d_slow"))
no param `d_slow` in `turn_and_stop_ranged`; did you mean `stop.d_slow`?
"""

from __future__ import annotations

import difflib
import math
import re

from ib2c.designer.ir import NetworkIR, ParamIR


class ParamValueError(ValueError):
    """A param value that the network does not take; the message is one line."""


def declared_at(param: ParamIR) -> str:
    """FILE:LINE where the param's value (or its override) is written."""
    return f"{param.pos.file}:{param.pos.line}"


def name_problem(ir: NetworkIR, key: str) -> str | None:
    """Why `key` names no param of `ir` (with the nearest key as a suggestion), or None."""
    keys = [p.key for p in ir.params]
    if key in keys:
        return None
    # A behaviour's param is named with its behaviour (`avoid.near`); the bare name, or a
    # typing mistake in it, is most often that one.
    by_name = {k: k.rsplit(".", 1)[-1] for k in keys if "." in k}
    close = [k for k, name in by_name.items() if name == key]
    if not close:
        close = difflib.get_close_matches(key, keys, n=1)
    if not close:
        names = difflib.get_close_matches(key.rsplit(".", 1)[-1], list(by_name.values()), n=1)
        close = [k for k, name in by_name.items() if names and name == names[0]]
    suggestion = f"; did you mean {' or '.join(f'`{k}`' for k in close[:4])}?" if close else (
        f"; its params: {', '.join(f'`{k}`' for k in keys[:12])}" if keys
        else "; it has no params")
    return f"no param `{key}` in `{ir.name}`{suggestion}"


def value_problem(ir: NetworkIR, key: str, value: float) -> str | None:
    """Why the param `key` cannot take `value`, or None; `key` must name a param."""
    param = ir.param(key)
    if not math.isfinite(value):
        return f"`{key}`: {value!r} is not a finite number"
    if param.range is None:
        return (f"`{key}` declares no range ({declared_at(param)}): it is fixed at "
                f"{param.value:g}, the value the proofs hold for; declare `{{value: "
                f"{param.value:g}, range: [LO, HI]}}` to tune it")
    low, high = param.range
    if not low <= value <= high:
        return (f"`{key}` = {value:g} is outside its declared range [{low:g}, {high:g}] "
                f"({declared_at(param)}), where the proofs hold")
    return None


def parse_param_options(ir: NetworkIR, options: list[str]) -> dict[str, float]:
    """`NAME=VALUE` options as checked values by qualified key, in the order given.

    Raises:
        ParamValueError: on a malformed option, an unknown name or a value outside the range.
    """
    values: dict[str, float] = {}
    for option in options:
        key, equals, text = option.partition("=")
        key = key.strip()
        if not equals or not key:
            raise ParamValueError(f"--param {option}: write NAME=VALUE")
        try:
            value = float(text.strip())
        except ValueError:
            number = re.match(r"\s*([-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?)\s*\S", text)
            unit = f"; write the number alone (`{number.group(1)}`), in the param's unit" \
                if number else ""
            raise ParamValueError(f"--param {option}: `{text.strip()}` is not a number"
                                  + unit) from None
        if math.isinf(value) and "inf" not in text.lower():
            raise ParamValueError(f"--param {option}: `{text.strip()}` is beyond the largest "
                                  "number a double holds (about 1.8e308)")
        if key in values:
            raise ParamValueError(f"--param {option}: `{key}` is given twice; give it once")
        problem = name_problem(ir, key) or value_problem(ir, key, value)
        if problem is not None:
            raise ParamValueError(f"--param {option}: {problem}")
        values[key] = value
    return values


def apply_params(controller, values: dict[str, float]) -> None:
    """Set every value on the controller before its run (its `reset` keeps them)."""
    for key, value in values.items():
        controller.set_param(key, value)
