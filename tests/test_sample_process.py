"""The flow rule's samples in a child process: the same answer as here, and no child left over."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from ib2c.designer.activity_samples import Observer
from ib2c.designer.resolve import build
from ib2c.designer.sample_process import SEPARATE_BEHAVIOURS, Samples
from tests.network_generator import write_network
from tests.sample_process_cases import CASES

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def network(tmp_path_factory) -> Path:
    return write_network(tmp_path_factory.mktemp("samples"), SEPARATE_BEHAVIOURS, 1)


@pytest.mark.skipif(not hasattr(os, "fork"), reason="no os.fork here")
@pytest.mark.parametrize("case", sorted(CASES))
def test_a_child_process_takes_the_samples(network: Path, case: str) -> None:
    # In a fresh process: this worker may hold threads of other tests, and then no child
    # is forked (`tests/sample_process_cases.py`).
    done = subprocess.run([sys.executable, "-m", "tests.sample_process_cases", case,
                           str(network)], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]


def test_small_networks_and_other_threads_sample_here(tmp_path: Path) -> None:
    small = build(write_network(tmp_path, SEPARATE_BEHAVIOURS - 1, 1)).ir
    assert small is not None
    assert not Samples(small).separate
    large = build(write_network(tmp_path, SEPARATE_BEHAVIOURS, 2)).ir
    assert large is not None
    assert not Samples(large, separate=False).separate
    stop = threading.Event()
    other = threading.Thread(target=stop.wait)  # as the live monitor's server runs
    other.start()
    try:
        samples = Samples(large)
        assert not samples.separate
    finally:
        stop.set()
        other.join()
    observer = Observer(large)
    observer.sample()
    seen = samples.seen()
    assert seen.active and (set(seen.active), set(seen.activated)) == (observer.active,
                                                                       observer.activated)
