"""The activity samples of a large network, taken in a forked process beside the other checks.

The flow rule starts from the behaviours interpreter runs saw active (`Observer`); on large
networks those runs take a fifth to a third of the rule (about 1 s at 2000 behaviours, 3 s at
10 000), and they need nothing the other rules compute. `Samples` forks a process that runs
them while this one goes on with the principles, fusion and hazard rules and the flow rule's
own preparation, and reads what the child saw when the flow rule needs it. The runs are
deterministic (`Observer` draws from its own seeded generator), so the child sees what this
process would: the warnings are the same bytes either way.

The child is forked only where that is safe (`ib2c.designer.forking.ForkedCall`: `os.fork`
exists and no other thread runs) and pays: for networks of at least `SEPARATE_BEHAVIOURS`
behaviours. The child sends what it saw back pickled through a pipe and leaves by `os._exit`,
so it runs none of the parent's exit handlers and flushes none of its buffers. A child that
fails, is killed or answers something else is no error: the samples are taken again here.

>>> from ib2c.designer.check import check_network
>>> samples = Samples(check_network("tests/fixtures/turn_and_stop.yaml").ir)
>>> samples.separate  # a small network: sampled here, when asked
False
>>> seen = samples.seen()
>>> {"cruise", "stop"} <= seen.active <= seen.activated
True
"""

from __future__ import annotations

import time
from functools import partial
from typing import NamedTuple

from ib2c.designer.activity_samples import Observer
from ib2c.designer.forking import ForkedCall
from ib2c.designer.ir import NetworkIR

SEPARATE_BEHAVIOURS = 300
"""From this many behaviours on the samples run in a child: below, they take less time (about
0.1 s at 300 behaviours) than the fork and the child's copies of the pages it writes."""


class Seen(NamedTuple):
    """What the samples showed.

    Attributes:
        active: behaviours seen with a positive activity.
        activated: behaviours seen with a positive activation.
    """

    active: frozenset[str]
    activated: frozenset[str]


class Samples:
    """The samples of `ir`: begun in a child process now where that pays, else taken on request.

    Args:
        ir: the network.
        separate: allow a child process (the check option `flow_samples: inline` forbids it).
    """

    def __init__(self, ir: NetworkIR, separate: bool = True) -> None:
        self.ir = ir
        self.waited = 0.0  # wall time [s] `seen` waited for the child
        self._seen: Seen | None = None
        self._child: ForkedCall | None = None
        if separate and len(ir.behaviours) >= SEPARATE_BEHAVIOURS:
            self._child = _fork(ir)

    @property
    def separate(self) -> bool:
        """Whether a child process takes the samples (until `seen` has its answer)."""
        return self._child is not None

    def seen(self) -> Seen:
        """What the samples showed: the child's answer (waited for), else sampled here."""
        if self._seen is None:
            if self._child is not None:
                began = time.perf_counter()
                self._seen = _collect(self._child)
                self.waited = time.perf_counter() - began
                self._child = None
            if self._seen is None:
                self._seen = _sample(self.ir)
        return self._seen

    def close(self) -> None:
        """End a child whose answer was not asked for (an error or Ctrl-C in another rule)."""
        if self._child is not None:
            self._child.close()
            self._child = None


def _sample(ir: NetworkIR) -> Seen:
    observer = Observer(ir)
    observer.sample()
    return Seen(frozenset(observer.active), frozenset(observer.activated))


def _fork(ir: NetworkIR) -> ForkedCall | None:
    """Start the child (None if no process could start)."""
    import ib2c.designer.execution.interpreter  # noqa: F401 - imported before the fork

    return ForkedCall.start(partial(_sample, ir))


def _collect(child: ForkedCall) -> Seen | None:
    """The child's answer; None when it did not give one whole."""
    seen = child.answer()
    if not isinstance(seen, Seen) or not all(
            isinstance(names, frozenset) and all(isinstance(n, str) for n in names)
            for names in seen):
        return None
    return seen
