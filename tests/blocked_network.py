"""A network whose behaviours `first` and `second` are blocked by a source always fully active.

`full`'s activity is ι · (x·x − x·x + 1), which is 1, but the intervals cannot see it (they
read x twice): the solver proves `full` always fully active, once, and `first` and `second`,
both inhibited by it, are blocked (a stimulation that is never negative, 0 included, times
1 − 1). Used by the flow rule's tests.
"""

from __future__ import annotations

from pathlib import Path

_BEHAVIOUR = """
  {name}:
    stimulation: {stimulation}
    inhibition: [full]
    inputs: {{x: x}}
    outputs: {{v: x}}
    rating: 1
    activity: iota"""


def write_blocked_network(path: Path, stimulation: str = "1") -> Path:
    """Write the network to `path`; `stimulation` of `first` and `second` (`s`: an input)."""
    blocked = "".join(_BEHAVIOUR.format(name=name, stimulation=stimulation)
                      for name in ("first", "second"))
    path.write_text(f"""ib2c: 1
network: blocked
inputs:
  x: {{range: [0, 5]}}
  s: {{kind: activity}}
behaviours:
  full:
    stimulation: 1
    inputs: {{x: x}}
    outputs: {{v: 0}}
    rating: 1
    activity: iota * (x * x - x * x + 1)
{blocked}
  fuse:
    fusion: maximum
    channels: [full, first, second]
    fuse: [v]
    stimulation: 1
outputs:
  v: {{from: fuse.v}}
""")
    return path


def count_activation_questions(monkeypatch) -> list[str]:
    """The names of the behaviours the flow rule asks whether they are ever activated.

    The list grows as the rule asks, during the check.
    """
    from ib2c.designer.checks import activity_flow

    asked: list[str] = []
    real = activity_flow._activated

    def counted(node, model):
        asked.append(node.name)
        return real(node, model)

    monkeypatch.setattr(activity_flow, "_activated", counted)
    return asked
