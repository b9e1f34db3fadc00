"""Principles 1–3 for every behaviour: decided for expression behaviours, declared by skills.

Expression behaviours are decided by `ib2c.designer.proofs` over the declared ranges: a
refutation is an error with its counterexample (`P101` a > ι, `P102` a derived activity above
the activity, `P103` a meta value outside [0, 1], `P201` goal-state activity, `P301` the rating
depends on ι); an undecided proof is a note (`P109`, `P209`, `P309`) saying why. Behaviour
skills declare in their signature's `properties` which principles their property tests prove;
a missing one is an undecided note. With the option `proofs`, every proved result is listed as
a note (`P100`, `P200`, `P300`) too.
"""

from __future__ import annotations

from collections.abc import Iterator

from ib2c.designer.diagnostics import Diagnostic, Severity
from ib2c.designer.ir import ExpressionBehaviour, SkillBehaviour
from ib2c.designer.proofs import TIMEOUT_MS, ProofResult, Status, prove_behaviour
from ib2c.library import registry

_PRINCIPLES = ("P1", "P2", "P3")


def check(context) -> Iterator[Diagnostic]:
    """Yield principle 1–3 results for each expression and skill behaviour."""
    listing = bool(context.options.get("proofs"))
    timeout = int(context.options.get("proof_timeout_ms", TIMEOUT_MS))
    for node in context.ir.behaviours:
        if isinstance(node, ExpressionBehaviour):
            for result in prove_behaviour(node, context.ir, timeout):
                diagnostic = _report(result, listing)
                if diagnostic is not None:
                    yield diagnostic
        elif isinstance(node, SkillBehaviour):
            yield from _skill(node, listing)


def _report(result: ProofResult, listing: bool) -> Diagnostic | None:
    pos = result.field.pos
    number = result.principle[1]
    if result.status is Status.REFUTED:
        example = result.counterexample
        remark = f" ({result.reason})" if result.reason else ""
        return pos.diagnostic(
            result.code, f"principle {number} refuted for `{result.behaviour}`: "
            f"{result.claim} fails{remark}",
            hint=_HINTS.get(result.code), counterexample=example)
    if result.status is Status.UNDECIDED:
        return pos.diagnostic(
            f"P{number}09", f"principle {number} not decided for `{result.behaviour}`: "
            f"{result.claim}: {result.reason}", severity=Severity.NOTE,
            hint="declare tighter input, param or state ranges, or simplify the expression")
    if listing:
        return pos.diagnostic(f"P{number}00", f"principle {number} proved for "
                              f"`{result.behaviour}`: {result.claim}", severity=Severity.NOTE)
    return None


def _skill(node: SkillBehaviour, listing: bool) -> Iterator[Diagnostic]:
    signature = registry.signature(node.skill)
    declared = signature.properties if signature is not None else frozenset()
    for principle in _PRINCIPLES:
        number = principle[1]
        if principle not in declared:
            yield node.pos.diagnostic(
                f"P{number}09", f"principle {number} not decided for `{node.name}`: skill "
                f"`{node.skill}` does not declare it among its proved properties",
                severity=Severity.NOTE,
                hint="the library skill needs a property test and a `properties` entry")
        elif listing:
            yield node.pos.diagnostic(
                f"P{number}00", f"principle {number} proved for `{node.name}` by the property "
                f"tests of skill `{node.skill}`", severity=Severity.NOTE)


_HINTS = {
    "P101": "bound the activity by the activation, e.g. `iota * rating` or `min(iota, ...)`",
    "P102": "derive from the activity, e.g. `activity * 0.5`",
    "P103": "clamp the value into [0, 1] or tighten the declared ranges",
    "P201": "make the activity a function of iota and rating alone when rating is 0",
    "P301": "compute the rating from inputs and from state that iota and activity do not feed",
}
