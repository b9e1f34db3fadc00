"""IEEE hazards in expression behaviours, possible over the declared ranges.

`W410` division by zero, `W411` square root of a negative, `W412` logarithm of a non-positive
number, `W413` power without a real value. Each is a warning at the expression, naming the
sub-expression and values that reach it.
"""

from __future__ import annotations

from collections.abc import Iterator

from ib2c.designer.diagnostics import Counterexample, Diagnostic, Severity
from ib2c.designer.ir import ExpressionBehaviour
from ib2c.designer.proofs import TIMEOUT_MS
from ib2c.designer.proofs_hazards import hazards
from ib2c.designer.proofs_model import describe

CODES = {"division by zero": "W410", "square root of a negative": "W411",
         "logarithm of a non-positive number": "W412", "power without a real value": "W413"}


def check(context) -> Iterator[Diagnostic]:
    """Yield a warning for every reachable hazard site."""
    timeout = int(context.options.get("proof_timeout_ms", TIMEOUT_MS))
    for node in context.ir.behaviours:
        if not isinstance(node, ExpressionBehaviour):
            continue
        problem, names = describe(node, context.ir)
        fields = [(f"output `{n}`", f, e) for (n, f), e in zip(node.outputs, problem.outputs,
                                                                  strict=True)]
        fields += [("rating", node.rating, problem.rating),
                   ("activity", node.activity, problem.activity)]
        fields += [(f"derived activity `{n}`", f, e) for (n, f), e in zip(
            node.derived, problem.derived, strict=True)]
        fields += [(f"next value of state `{s.name}`", s.next, e) for s, e in zip(
            node.state, problem.states, strict=True)]
        for what, field, expr in fields:
            for site in hazards(problem, expr, timeout):
                text = _balanced(field.text, site.start, site.end) or field.text
                values = tuple((names.variables[k] if k >= 0 else "iota", v)
                               for k, v in site.values
                               if k < 0 or problem.variables[k][0] != "source")
                yield field.pos.diagnostic(
                    CODES[site.kind], f"{site.kind} possible in the {what} of `{node.name}` "
                    f"at `{text}` over the declared ranges", severity=Severity.WARNING,
                    hint="guard it with select(...) or tighten the declared ranges",
                    counterexample=Counterexample(values))


def _balanced(text: str, start: int, end: int) -> str:
    """`text[start:end]` widened over the parentheses that the parser leaves out of spans.

    A parenthesised operand's span excludes its own parentheses, so `a / (b - c)` would be
    quoted as `a / (b - c`. Counting the parentheses is not enough: `x - 1) / (y + 1` has as
    many of each and still needs both ends widened.

    >>> _balanced("(x - 1) / (y + 1)", 1, 16)
    '(x - 1) / (y + 1)'
    >>> _balanced("a / (b - c)", 0, 10)
    'a / (b - c)'
    """
    closing, _ = _unmatched(text[start:end])
    while start > 0 and closing:
        start -= 1
        closing, _ = _unmatched(text[start:end])
    _, opening = _unmatched(text[start:end])
    while end < len(text) and opening:
        end += 1
        _, opening = _unmatched(text[start:end])
    return text[start:end]


def _unmatched(text: str) -> tuple[int, int]:
    """How many `)` in `text` close no `(` of it, and how many `(` stay open."""
    depth = lowest = 0
    for char in text:
        depth += (char == "(") - (char == ")")
        lowest = min(lowest, depth)
    return -lowest, depth - lowest
