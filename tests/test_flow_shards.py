"""The flow rule's questions decided in two parts, the second in a child process."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from ib2c.designer import forking
from ib2c.designer.check import check_network
from ib2c.designer.checks import activity_flow
from ib2c.designer.checks.activity_flow import SHARD_BEHAVIOURS, _halves
from tests.blocked_network import count_activation_questions, write_blocked_network
from tests.flow_shard_cases import CASES
from tests.network_generator import write_network

ROOT = Path(__file__).resolve().parent.parent
DEAD = ("W402", "W403", "W405")


@pytest.fixture(scope="module")
def network(tmp_path_factory) -> Path:
    return write_network(tmp_path_factory.mktemp("shards"), SHARD_BEHAVIOURS, 1)


@pytest.mark.parametrize("count", [2, 3, 10, 100, 2674])
def test_the_halves_cover_the_list_in_order_and_cut_it_at_58_percent(count: int) -> None:
    first, second = _halves(list(range(count)))
    assert first and second and first + second == list(range(count))
    # The cost estimate grows from 1 to 2 along the list: the first part's share of it.
    weight = [1 + k / count for k in range(count)]
    share = sum(weight[:len(first)]) / sum(weight)
    assert abs(share - 0.5) <= max(weight) / sum(weight)
    if count >= 100:
        assert 0.57 <= len(first) / count <= 0.59


@pytest.mark.skipif(not hasattr(os, "fork"), reason="no os.fork here")
@pytest.mark.parametrize("case", sorted(CASES))
def test_a_child_decides_the_second_part(network: Path, case: str) -> None:
    done = subprocess.run([sys.executable, "-m", "tests.flow_shard_cases", case,
                           str(network)], cwd=ROOT, capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]


def test_two_parts_decide_what_one_pass_decides_but_at_the_edge(network: Path) -> None:
    """Two parts and one pass never disagree; a question at the edge may stay open.

    The second part's queries run in another context, where a query at the edge of its
    resource limit can come out otherwise: here one W402 of the single pass is a W409 note
    in two parts.
    """
    def verdicts(shards: int) -> dict[str, str]:
        found: dict[str, str] = {}
        for d in check_network(network, flow_shards=str(shards)).diagnostics:
            if d.code in ("W402", "W403", "W409") and d.message.startswith("`"):
                found[d.message.split("`")[1]] = d.code
        return found

    one, two = verdicts(1), verdicts(2)
    dead = [name for name, code in one.items() if code != "W409"]
    assert len(dead) > 100
    for name in set(one) | set(two):
        if one.get(name) != two.get(name):  # open in one of them, never the other verdict
            assert "W409" in (one.get(name), two.get(name)), name
    assert sum(two.get(name) != one[name] for name in dead) <= len(dead) // 100


def test_a_proof_of_the_first_part_decides_the_second_again(tmp_path: Path,
                                                             monkeypatch) -> None:
    """The second part cannot see what the first proved; the behaviour it then leaves open is
    decided again after the first part, as one pass decides it."""
    # `full` is always fully active (`tests/blocked_network.py`), proved for `first`;
    # `second`, in the second part, is blocked by that proof without a query.
    path = write_blocked_network(tmp_path / "blocked.yaml")
    monkeypatch.setattr(activity_flow, "SHARD_BEHAVIOURS", 1)
    monkeypatch.setattr(forking.ForkedCall, "start", classmethod(lambda cls, work: None))
    # The second part's prover runs out of solver steps at once: its `second` is undecided.
    real_alike = activity_flow._Prover.alike

    def starved(self):
        prover = real_alike(self)
        prover.rlimit = 1
        return prover

    monkeypatch.setattr(activity_flow._Prover, "alike", starved)
    asked = count_activation_questions(monkeypatch)
    found = [(d.code, d.message) for d in check_network(path, flow_shards="2").diagnostics
             if d.code in ("W403", "W409")]
    assert found == [("W403", f"`{name}` is always fully inhibited by `full`, which is always "
                      "fully active; it can never act") for name in ("first", "second")]
    # Without a child the second part runs first; it asked, and deciding it again did not.
    assert asked == ["second", "first"]
