"""The interpreter's value store: every value of a cycle lives at a fixed index of one flat list.

Signals use their IR keys (`stop.activity`); params `param:KEY`; state `state:KEY`; delayed
reads get a slot of their own that is refreshed at the end of every cycle; constants get a slot
that is never written.
"""

from __future__ import annotations

from ib2c.designer.ir import Ref, SignalKind


class Slots:
    """Assigns slots and remembers initial values and end-of-cycle copies."""

    def __init__(self) -> None:
        self.index: dict[str, int] = {}
        self.initial: list[float] = []
        self.delays: list[tuple[int, int]] = []  # (source slot, delayed slot)

    def slot(self, key: str, initial: float = 0.0) -> int:
        """The slot of `key`, created with `initial` if new."""
        found = self.index.get(key)
        if found is not None:
            return found
        self.index[key] = len(self.initial)
        self.initial.append(initial)
        return self.index[key]

    def of(self, ref: Ref) -> int:
        """The slot a reference reads."""
        if ref.kind is SignalKind.CONSTANT:
            assert ref.constant is not None
            return self.slot(f"const:{ref.constant!r}", ref.constant)
        source = self.slot(ref.key)
        if not ref.delay:
            return source
        key = f"delayed:{ref.key}:{ref.init!r}"
        if key not in self.index:
            delayed = self.slot(key, ref.init)
            self.delays.append((source, delayed))
        return self.index[key]
