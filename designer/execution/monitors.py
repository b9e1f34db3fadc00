"""Run-time monitors (spec §7): principles 1 and 2, the derived-activity bound, NaN guards.

Each violation is reported with the behaviour's name and the cycle number, through a callback,
without stopping the controller. The default sink keeps the violations in a list.

>>> m = Monitor()
>>> m.activity(3, "push", iota=0.2, activity=0.5, rating=0.1)
>>> m.violations[0].describe()
'cycle 3: push: activity 0.5 exceeds activation 0.2 (principle 1)'
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

TOLERANCE = 1e-6
"""Absolute tolerance of the principle checks [1]."""


@dataclass(frozen=True)
class Violation:
    """One monitored violation.

    Attributes:
        cycle: cycle number, from 0.
        behaviour: qualified behaviour name.
        kind: `P1`, `P2`, `derived`, `meta_range` or `non_finite`.
        message: what happened.
    """

    cycle: int
    behaviour: str
    kind: str
    message: str

    def describe(self) -> str:
        """One line for logs."""
        return f"cycle {self.cycle}: {self.behaviour}: {self.message}"


class Monitor:
    """Collects violations; pass `callback` to receive each one as it happens."""

    def __init__(self, callback: Callable[[Violation], None] | None = None,
                 limit: int = 10_000) -> None:
        self.callback = callback
        self.limit = limit
        self.violations: list[Violation] = []
        self.counts: dict[str, int] = {}
        self._previous: dict[str, tuple[float, float, float]] = {}

    def reset(self) -> None:
        """Forget the history used by the principle-2 check (not the violations)."""
        self._previous.clear()

    def report(self, cycle: int, behaviour: str, kind: str, message: str) -> None:
        """Record one violation."""
        self.counts[kind] = self.counts.get(kind, 0) + 1
        violation = Violation(cycle, behaviour, kind, message)
        if len(self.violations) < self.limit:
            self.violations.append(violation)
        if self.callback is not None:
            self.callback(violation)

    def meta(self, cycle: int, behaviour: str, name: str, value: float) -> float:
        """Guard a meta value: NaN or outside [0, 1] is reported and replaced by 0."""
        if 0.0 <= value <= 1.0:
            return value
        self.report(cycle, behaviour, "meta_range",
                    f"{name} {value!r} is {'NaN' if math.isnan(value) else 'outside [0, 1]'}; "
                    "replaced by 0")
        return 0.0

    def activity(self, cycle: int, behaviour: str, iota: float, activity: float,
                 rating: float, goal_state: bool = True) -> None:
        """Check principles 1 (a ≤ ι) and 2 (r = 0 and ι constant ⇒ a constant).

        Principle 2 concerns a behaviour's own activity function; fusion behaviours and groups
        pass `goal_state=False`: their activity follows their channels' (principle 4), which
        may change in their own goal states when their activations change.
        """
        if activity > iota + TOLERANCE:
            self.report(cycle, behaviour, "P1",
                        f"activity {activity!r} exceeds activation {iota!r} (principle 1)")
        if not goal_state:
            return
        previous = self._previous.get(behaviour)
        if previous is not None:
            p_iota, p_activity, p_rating = previous
            if (rating == 0.0 and p_rating == 0.0 and abs(iota - p_iota) <= TOLERANCE
                    and abs(activity - p_activity) > TOLERANCE):
                self.report(cycle, behaviour, "P2",
                            f"activity changed from {p_activity!r} to {activity!r} while the "
                            f"target rating is 0 and the activation stays {iota!r} "
                            "(principle 2)")
        self._previous[behaviour] = (iota, activity, rating)

    def derived(self, cycle: int, behaviour: str, name: str, value: float,
                activity: float) -> None:
        """Check a derived activity against the activity (a_k ≤ a)."""
        if value > activity + TOLERANCE:
            self.report(cycle, behaviour, "derived",
                        f"derived activity {name} {value!r} exceeds activity {activity!r}")

    def finite(self, cycle: int, behaviour: str, name: str, value: float) -> None:
        """Report a control value that is NaN or infinite."""
        if not math.isfinite(value):
            self.report(cycle, behaviour, "non_finite", f"output {name} is {value!r}")

    def summary(self) -> str:
        """Counts by kind, e.g. `P1: 3, meta_range: 1`, or `no violations`."""
        if not self.counts:
            return "no violations"
        return ", ".join(f"{k}: {v}" for k, v in sorted(self.counts.items()))
