"""Design-time checks over the IR; each rule is one module with a `check(context)` function.

Adding a rule means adding a module here and its name to `RULES`, plus its test. A rule sees a
`CheckContext` (the IR and the loaded documents) and yields diagnostics.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterable
from dataclasses import dataclass, field

from ib2c.designer.diagnostics import Diagnostic
from ib2c.designer.ir import NetworkIR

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
    """What a rule may look at."""

    ir: NetworkIR
    options: dict = field(default_factory=dict)


def run_checks(context: CheckContext, rules: Iterable[str] = RULES) -> list[Diagnostic]:
    """Run every rule and return their diagnostics sorted by position."""
    found: list[Diagnostic] = []
    for name in rules:
        module = importlib.import_module(f"{__name__}.{name}")
        found.extend(module.check(context))
    return sorted(found, key=Diagnostic.sort_key)

