"""Principle 3 across cycles: the verdict on state against two runs that differ only in ι.

A rating may read state; if a state's next value depends on ι (directly, through the
activity, or through other states), ι reaches the rating one cycle or more later. Each case is
decided, then replayed in the reference interpreter: the same inputs, two stimulation
sequences. A proved independence must give the same rating at every cycle for every pair of
sequences tried; a refutation must be reproduced by one of them.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from ib2c.designer.check import check_network
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.proofs import Status, prove_behaviour

_NETWORK = """\
ib2c: 1
network: p3state
inputs:
  go: {{kind: activity}}
  d: {{range: [0, 5]}}
behaviours:
  b:
    stimulation: go
    inputs: {{x: d}}
    outputs: {{u: x}}
    rating: "{rating}"
    activity: "{activity}"
    state:
{states}
outputs:
  u: {{from: b.u}}
"""

# (rating, activity, states as name → next value, whether ι reaches the rating)
CASES = [
    ("clamp(m, 0, 1)", "iota * max(rating, 0.2)", {"m": "0.5 * m + 0.5 * activity"}, True),
    ("clamp(n, 0, 1)", "iota * max(rating, 0.2)", {"m": "0.5 * m + 0.5 * activity", "n": "m"},
     True),
    ("clamp(n, 0, 1)", "iota * rating", {"n": "m", "m": "0.5 * iota"}, True),
    # fed in a later pass, behind a state fed in the first
    ("clamp(c, 0, 1)", "iota * max(rating, 0.2)", {"a": "0.5 * activity", "c": "b", "b": "a"},
     True),
    ("clamp(k, 0, 1)", "iota * rating", {"k": "ramp(x, 0, 5)", "m": "activity"}, False),
    ("m", "iota * max(rating, 0.2)", {"m": "0.5 * m + 0.5 * iota"}, True),
    ("clamp(x / 5, 0, 1)", "iota * rating", {"m": "activity"}, False),
    ("clamp(0.5 * m + x / 10, 0, 1)", "iota * rating", {"m": "rating"}, False),
    ("clamp(0.5 * k + x / 10, 0, 1)", "iota * rating", {"k": "n", "n": "ramp(x, 1, 4)"},
     False),
]


def _path(tmp_path: Path, rating: str, activity: str, states: dict[str, str]) -> Path:
    block = "\n".join(f'      {name}: {{init: 0, next: "{nxt}", range: [0, 1]}}'
                      for name, nxt in states.items())
    path = tmp_path / "p3state.yaml"
    path.write_text(_NETWORK.format(rating=rating, activity=activity, states=block))
    return path


def _ratings(ir, inputs: list[float], stimulation: list[float]) -> list[float]:
    run = Interpreter(ir)
    found = []
    for d, go in zip(inputs, stimulation, strict=True):
        run.step({"go": go, "d": d})
        found.append(run.signal("b.target_rating"))
    return found


@pytest.mark.parametrize("case", CASES, ids=[c[0] + " | " + ", ".join(c[2].values())
                                              for c in CASES])
def test_state_verdict_replays(case, tmp_path: Path) -> None:
    rating, activity, states, reaches = case
    ir = check_network(_path(tmp_path, rating, activity, states)).ir
    (verdict,) = [r for r in prove_behaviour(ir.node("b"), ir) if r.code == "P301"]
    assert verdict.status is (Status.REFUTED if reaches else Status.PROVED)
    rng = random.Random(3)
    inputs = [rng.uniform(0.0, 5.0) for _ in range(12)]
    patterns = [[1.0] * 12, [0.0] * 12, [rng.random() for _ in range(12)],
                [float(k % 2) for k in range(12)]]
    runs = [_ratings(ir, inputs, p) for p in patterns]
    differ = any(run != runs[0] for run in runs[1:])
    assert differ is reaches
