"""Design-time checks over the IR; each rule is one module with a `check(context)` function.

Adding a rule means adding a module here and its name to `RULES`, plus its test. A rule sees a
`CheckContext` (the IR and the loaded documents) and yields diagnostics.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ib2c.designer.diagnostics import Diagnostic
from ib2c.designer.ir import NetworkIR

if TYPE_CHECKING:
    from ib2c.designer.sample_process import Samples

RULES: tuple[str, ...] = (
    "stimulation_sources",
    "signal_availability",
    "principles",
    "fusion_neutrality",
    "ieee_hazards",
    "activity_flow",
)
"""Rule modules of this package, run in this order."""


@dataclass
class CheckContext:
    """What a rule may look at.

    Attributes:
        ir: the network.
        options: the check options.
        samples: the flow rule's activity samples, begun before the rules (`start_samples`)
            so that a child process takes them beside the other rules; None: the flow rule
            samples when it runs.
    """

    ir: NetworkIR
    options: dict = field(default_factory=dict)
    samples: Samples | None = None


def start_samples(context: CheckContext) -> None:
    """Begin the flow rule's samples.

    On large networks a child process takes them (`ib2c.designer.sample_process`), unless the
    option `flow_samples` is `inline`.
    """
    from ib2c.designer.sample_process import Samples

    context.samples = Samples(context.ir,
                              separate=context.options.get("flow_samples", "process") != "inline")


def run_checks(context: CheckContext, rules: Iterable[str] = RULES) -> list[Diagnostic]:
    """Run every rule and return their diagnostics sorted by position."""
    rules = tuple(rules)
    if "activity_flow" in rules and context.samples is None:
        start_samples(context)
    found: list[Diagnostic] = []
    try:
        for name in rules:
            module = importlib.import_module(f"{__name__}.{name}")
            found.extend(module.check(context))
    finally:
        if context.samples is not None:
            context.samples.close()
    return sorted(found, key=Diagnostic.sort_key)

