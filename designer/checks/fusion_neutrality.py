"""Principle 4, fusion neutrality, decided for every fusion behaviour's mode and channel count.

A refutation is a `P401` error with the channel values that break it; an undecided proof is a
`P409` note. With the option `proofs` a proved result is listed as a `P400` note.
"""

from __future__ import annotations

from collections.abc import Iterator

from ib2c.designer.diagnostics import Counterexample, Diagnostic, Severity
from ib2c.designer.ir import FusionBehaviour
from ib2c.designer.proofs import TIMEOUT_MS, Status
from ib2c.designer.proofs_fusion import neutrality


def check(context) -> Iterator[Diagnostic]:
    """Yield principle 4 results for each fusion behaviour."""
    listing = bool(context.options.get("proofs"))
    timeout = int(context.options.get("proof_timeout_ms", TIMEOUT_MS))
    for node in context.ir.behaviours:
        if not isinstance(node, FusionBehaviour):
            continue
        outcome = neutrality(node.mode, len(node.channels), timeout)
        what = f"`{node.mode}` fusion `{node.name}` with {len(node.channels)} channels"
        if outcome.status is Status.REFUTED:
            yield node.pos.diagnostic(
                "P401", f"principle 4 refuted: {what} injects or removes activity or "
                "satisfaction", counterexample=Counterexample(outcome.values[:-2],
                                                              outcome.values[-2:]))
        elif outcome.status is Status.UNDECIDED:
            yield node.pos.diagnostic("P409", f"principle 4 not decided for {what}: "
                                      f"{outcome.reason}", severity=Severity.NOTE)
        elif listing:
            yield node.pos.diagnostic("P400", f"principle 4 proved for {what}",
                                      severity=Severity.NOTE)
