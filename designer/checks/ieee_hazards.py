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
    quoted as `a / (b - c`.
    """
    while start > 0 and text[start:end].count(")") > text[start:end].count("("):
        start -= 1
    while end < len(text) and text[start:end].count("(") > text[start:end].count(")"):
        end += 1
    return text[start:end]
