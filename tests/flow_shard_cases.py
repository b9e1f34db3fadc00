"""Cases of `tests/test_flow_shards.py` that need a process without other threads.

The flow rule forks its second part only in a process with one thread, and a test worker may
hold threads other tests started, so each case runs here in a fresh process:
`python -m tests.flow_shard_cases CASE NETWORK.yaml` exits 0 when the case holds (an
assertion error otherwise).
"""

from __future__ import annotations

import os
import signal
import sys

from ib2c.designer import forking
from ib2c.designer.check import check_network
from ib2c.designer.checks import activity_flow
from ib2c.designer.report import as_json
from tests.sample_process_cases import _children

_REAL_START = forking.ForkedCall.start


def _flow(network: str) -> str:
    """The flow rule's diagnostics of `network` (every rule runs), as JSON."""
    return as_json([d for d in check_network(network).diagnostics if d.code.startswith("W4")])


def _in_process(network: str) -> str:
    forking.ForkedCall.start = classmethod(lambda cls, work: None)  # type: ignore[assignment]
    try:
        return _flow(network)
    finally:
        forking.ForkedCall.start = _REAL_START  # type: ignore[assignment]


def same_verdicts(network: str) -> None:
    """The second part decided by a child gives what it gives decided here; no child left."""
    forked = []

    def counted(cls, work):
        call = _REAL_START.__func__(cls, work)
        if getattr(work, "func", None) is activity_flow._shard:  # not the samples' child
            forked.append(call is not None)
        return call

    forking.ForkedCall.start = classmethod(counted)  # type: ignore[assignment]
    try:
        separate = _flow(network)
    finally:
        forking.ForkedCall.start = _REAL_START  # type: ignore[assignment]
    assert forked == [True], forked
    assert _children() == []
    assert separate == _in_process(network)
    assert '"W402"' in separate and '"W409"' in separate


def killed(network: str) -> None:
    """A child killed before it answers: its part is decided here, with the same verdicts."""
    parent = os.getpid()
    real = activity_flow._shard

    def dies_in_the_child(*arguments):
        if os.getpid() != parent:
            os.kill(os.getpid(), signal.SIGKILL)
        return real(*arguments)

    activity_flow._shard = dies_in_the_child  # type: ignore[assignment]
    try:
        separate = _flow(network)
    finally:
        activity_flow._shard = real  # type: ignore[assignment]
    assert _children() == []
    assert separate == _in_process(network)


CASES = {f.__name__: f for f in (same_verdicts, killed)}

if __name__ == "__main__":
    CASES[sys.argv[1]](sys.argv[2])
