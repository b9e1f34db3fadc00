"""Cases of `tests/test_sample_process.py` that need a process without other threads.

`Samples` forks only in a process with one thread, and a test worker may hold threads other
tests started (tqdm's monitor, an executor's), so each case runs here in a fresh process:
`python -m tests.sample_process_cases CASE NETWORK.yaml` exits 0 when the case holds (an
assertion error otherwise).
"""

from __future__ import annotations

import os
import signal
import sys
import time

from ib2c.designer import sample_process
from ib2c.designer.activity_samples import Observer
from ib2c.designer.check import check_network
from ib2c.designer.report import as_json
from ib2c.designer.resolve import build
from ib2c.designer.sample_process import Samples


def _inline(ir) -> tuple[set[str], set[str]]:
    observer = Observer(ir)
    observer.sample()
    return observer.active, observer.activated


def _children() -> list[int]:
    """This process's live (or unreaped) children."""
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat", encoding="utf-8") as stream:
                    fields = stream.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == os.getpid():
                found.append(int(entry))
    return found


def same_answer(network: str) -> None:
    """A child sees what this process sees, and is reaped."""
    ir = build(network).ir
    assert ir is not None
    samples = Samples(ir)
    assert samples.separate
    seen = samples.seen()
    assert not samples.separate
    assert seen.active and (set(seen.active), set(seen.activated)) == _inline(ir)
    assert _children() == []


def same_warnings(network: str) -> None:
    """`ib2c check`'s diagnostics with the child and without it."""
    inline = check_network(network, flow_samples="inline")
    separate = check_network(network)
    assert any(d.code.startswith("W4") for d in inline.diagnostics)
    assert as_json(separate.diagnostics) == as_json(inline.diagnostics)


def nonsense(network: str) -> None:
    """A child that writes something else: sampled again here."""
    ir = build(network).ir
    assert ir is not None
    parent = os.getpid()
    real = sample_process._sample

    def answers_nonsense(ir):
        if os.getpid() != parent:
            return {"not": "a pair"}
        return real(ir)

    sample_process._sample = answers_nonsense  # type: ignore[assignment]
    samples = Samples(ir)
    assert samples.separate
    seen = samples.seen()
    assert (set(seen.active), set(seen.activated)) == _inline(ir)


def killed(network: str) -> None:
    """A child killed before it answers: sampled again here."""
    ir = build(network).ir
    assert ir is not None
    parent = os.getpid()
    real = sample_process._sample

    def dies_in_the_child(ir):
        if os.getpid() != parent:
            os.kill(os.getpid(), signal.SIGKILL)
        return real(ir)

    sample_process._sample = dies_in_the_child
    samples = Samples(ir)
    assert samples.separate
    seen = samples.seen()
    assert (set(seen.active), set(seen.activated)) == _inline(ir)
    assert _children() == []


def closed(network: str) -> None:
    """`close` ends a child still running, at once, and reaps it."""
    ir = build(network).ir
    assert ir is not None
    parent = os.getpid()

    def hangs_in_the_child(ir):
        if os.getpid() != parent:
            time.sleep(60)
        raise AssertionError("sampled in the parent")

    sample_process._sample = hangs_in_the_child
    samples = Samples(ir)
    assert samples.separate and _children()
    began = time.perf_counter()
    samples.close()
    assert time.perf_counter() - began < 5
    assert not samples.separate and _children() == []


def rule_fails(network: str) -> None:
    """An error in another rule ends the child."""
    from ib2c.designer.checks import principles

    def fails(context):
        assert context.samples is not None and context.samples.separate
        raise RuntimeError("a rule's fault")

    principles.check = fails
    try:
        check_network(network)
    except RuntimeError as error:
        assert str(error) == "a rule's fault"
    else:
        raise AssertionError("the rule's error did not come through")
    assert _children() == []


CASES = {f.__name__: f for f in (same_answer, same_warnings, nonsense, killed, closed,
                                 rule_fails)}

if __name__ == "__main__":
    CASES[sys.argv[1]](sys.argv[2])
