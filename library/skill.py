"""Base classes of skills used inside a network's cycle.

The framework owns the cycle: it computes activation, sanitises meta signals and runs the
monitors. A skill fills preallocated output lists and returns its meta values; it never
allocates per cycle.

Processing modules (`sensing:` and `actuation:`) implement `step`. Behaviour skills implement
the transfer function, the target rating — which by its signature cannot see the activation,
so principle 3 holds by construction — and the activity.

>>> class Twice(Module):
...     signature = None
...     def step(self, inputs, dt, outputs):
...         outputs[0] = 2.0 * inputs[0]
>>> out = [0.0]
>>> Twice({}).step([1.5], 0.02, out); out
[3.0]
"""

from __future__ import annotations

from collections.abc import Mapping, MutableSequence, Sequence
from typing import ClassVar

from ib2c.library.signature import Signature


class Module:
    """A processing module without meta signals (sensing or actuation side)."""

    signature: ClassVar[Signature | None]

    numpy_ports: ClassVar[bool] = True
    """Whether the vector ports are numpy arrays. False: the class reads its vector inputs and
    fills its vector outputs by index only and its module imports no numpy, so a generated
    controller gives those ports plain lists and loads no numpy for it."""

    def __init__(self, params: Mapping[str, float]) -> None:
        self.params = dict(params)
        self.reset()

    def reset(self) -> None:
        """Return to the initial state (no-op for stateless modules)."""

    def step(self, inputs: Sequence[float], dt: float, outputs: MutableSequence[float]) -> None:
        """Read `inputs` (in port order), write `outputs` (in port order) in place.

        Args:
            inputs: current input values [port units].
            dt: cycle period of this module (the network period times `every`) [s].
            outputs: preallocated list to fill.
        """
        raise NotImplementedError


class BehaviourSkill:
    """A behaviour module from the library; the framework computes its activation."""

    signature: ClassVar[Signature | None]

    numpy_ports: ClassVar[bool] = True
    """Whether the vector ports are numpy arrays. False: the class reads its vector inputs and
    fills its vector outputs by index only and its module imports no numpy, so a generated
    controller gives those ports plain lists and loads no numpy for it."""

    def __init__(self, params: Mapping[str, float]) -> None:
        self.params = dict(params)
        self.reset()

    def reset(self) -> None:
        """Return to the initial state (no-op for stateless behaviours)."""

    def transfer(self, inputs: Sequence[float], iota: float, dt: float,
                 outputs: MutableSequence[float]) -> None:
        """The transfer function F(e, ι): write the control outputs in place."""
        raise NotImplementedError

    def target_rating(self, inputs: Sequence[float]) -> float:
        """The target rating r in [0, 1]; it never sees the activation (principle 3)."""
        raise NotImplementedError

    def activity(self, inputs: Sequence[float], iota: float, rating: float) -> float:
        """The activity a in [0, ι] (principle 1)."""
        raise NotImplementedError

    def derived(self, inputs: Sequence[float], iota: float, rating: float, activity: float,
                out: MutableSequence[float]) -> None:
        """Fill the derived activities, each ≤ activity; none by default."""

    def commit(self, inputs: Sequence[float], iota: float, dt: float) -> None:
        """Advance internal state after the cycle's values are computed; none by default."""


class RatedBehaviourSkill(BehaviourSkill):
    """A behaviour skill whose params default to its signature's and whose activity is ι·r."""

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        super().__init__({**self.signature.param_defaults(), **params})

    def activity(self, inputs: Sequence[float], iota: float, rating: float) -> float:
        """The activity a = ι·r, in [0, ι] for r ∈ [0, 1]."""
        return iota * rating
