"""Behaviours seen active in interpreter runs over sampled inputs.

A behaviour whose activity (or activation) is seen positive in a run of the reference
interpreter can be active (activated): no solver query is needed to settle that. `Observer`
runs the network over its input ranges' corners and random points.

>>> from ib2c.designer.check import check_network
>>> observer = Observer(check_network("tests/fixtures/turn_and_stop.yaml").ir)
>>> observer.sample()
>>> "stop" in observer.active and "cruise" in observer.active
True
"""

from __future__ import annotations

import random

from ib2c.designer.ir import NetworkIR
from ib2c.designer.schedule import node_reads, read_closure

SAMPLES = 160
SAMPLE_BUDGET = 2_000_000  # input elements drawn over all samples
RUN_BUDGET = 80_000  # behaviour evaluations over all samples: 160 runs up to 500 behaviours
MIN_SAMPLES = 8


class Observer:
    """Runs of one interpreter, and what they showed.

    Attributes:
        active: behaviours seen with a positive activity.
        activated: behaviours seen with a positive activation.
    """

    def __init__(self, ir: NetworkIR) -> None:
        from ib2c.designer.execution.interpreter import Interpreter

        self.ir = ir
        self.active: set[str] = set()
        self.activated: set[str] = set()
        self._rng = random.Random(0)
        try:
            self._interpreter: Interpreter | None = Interpreter(ir)
        except Exception:  # noqa: BLE001 - a network the interpreter cannot run is not sampled
            self._interpreter = None
        self._spans = []
        for i in ir.inputs:
            lo, hi = i.bounds if i.bounds is not None else (-10.0, 10.0)
            self._spans.append((max(lo, -1e6), min(hi, 1e6), i.columns))
        names = [b.name for b in ir.behaviours]
        # Once seen, a behaviour stays seen: each run reads only the signals still unseen.
        self._unseen = {f"{name}.activity": (name, self.active) for name in names}
        self._unseen.update({f"{name}.iota": (name, self.activated) for name in names})
        self._reads: dict[str, frozenset[str]] | None = None  # made at the first restriction

    def sample(self) -> None:
        """Run the corners of the input ranges and random points of them."""
        elements = max(1, sum(len(columns) for _, _, columns in self._spans))
        # Wide vector inputs and many behaviours make each run costly: fewer samples keep
        # the check's time bounded. Samples only spare solver queries.
        samples = min(SAMPLES, max(1, SAMPLE_BUDGET // elements),
                      max(MIN_SAMPLES, RUN_BUDGET // max(1, len(self.ir.behaviours))))
        for plan in ["lo", "hi"] + ["random"] * samples:
            if not self._run(self._draw(plan)):
                return

    def _draw(self, kind: str) -> list[float]:
        row: list[float] = []
        for lo, hi, columns in self._spans:
            if kind == "random":
                row.extend(self._rng.uniform(lo, hi) for _ in columns)
                continue
            for _ in columns:  # every plan advances the generator alike
                self._rng.random()
            row.extend([lo if kind == "lo" else hi] * len(columns))
        return row

    def _run(self, row: list[float]) -> bool:
        """One cycle over `row`; False when the interpreter cannot run (nothing is seen)."""
        if self._interpreter is None:
            return False
        try:
            self._interpreter.step_values(row)
        except Exception:  # noqa: BLE001 - a crashing run proves nothing; the solver decides
            self._interpreter = None
            return False
        signal = self._interpreter.signal
        found = False
        for key, (name, seen) in list(self._unseen.items()):
            if signal(key) > 0:
                seen.add(name)
                del self._unseen[key]
                found = True
        if found:
            # The next runs need only the nodes the unseen behaviours read (about 70 % of
            # them after a few runs of the generated networks), which compute the same values.
            if self._reads is None:
                self._reads = node_reads(self.ir.nodes)
            self._interpreter.run_only(read_closure(
                self._reads, {name for name, _ in self._unseen.values()}))
        return True
