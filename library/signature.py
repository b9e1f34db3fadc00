"""Skill signatures: what a library skill declares so the designer can check it and codegen bind it.

A signature is static data. The designer type-checks a network's use of a skill against it
(port names, units, param names and ranges) when the network is built, never while it runs;
codegen binds the skill's Python class or C++ class from it.

>>> s = Signature(
...     name="demo.scale", kind=SkillKind.SENSING, doc="Scales a distance.",
...     inputs=(Port("d", unit="m"),), outputs=(Port("d2", unit="m"),),
...     params=(Param("gain", 2.0, range=(0.0, 10.0)),))
>>> s.input_names, s.param_defaults()
(('d',), {'gain': 2.0})
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum


class SkillKind(StrEnum):
    """Where a skill may be used in a network."""

    SENSING = "sensing"
    BEHAVIOUR = "behaviour"
    ACTUATION = "actuation"


@dataclass(frozen=True)
class Port:
    """One scalar value entering or leaving a skill.

    Attributes:
        name: identifier used in YAML (`inputs: {name: REF}`, `B.name`).
        unit: physical unit, e.g. `m`, `rad`, `m/s`; `1` for dimensionless.
        range: closed interval the value lies in, or None when unbounded.
        doc: one line of description.
    """

    name: str
    unit: str = "1"
    range: tuple[float, float] | None = None
    doc: str = ""


@dataclass(frozen=True)
class Param:
    """A tunable parameter of a skill.

    Attributes:
        name: identifier used in YAML `params:`.
        default: value used when the network does not set it.
        range: closed interval of admissible values, or None when any float is admissible.
        unit: physical unit.
        doc: one line of description.
    """

    name: str
    default: float
    range: tuple[float, float] | None = None
    unit: str = "1"
    doc: str = ""

    def admits(self, value: float) -> bool:
        """Tell whether `value` lies in the declared range.

        >>> Param("k", 1.0, range=(0.0, 2.0)).admits(3.0)
        False
        """
        return self.range is None or self.range[0] <= value <= self.range[1]


@dataclass(frozen=True)
class Signature:
    """The static description of one library skill.

    Attributes:
        name: dotted registry name, e.g. `behaviour.turn_to_bearing`.
        kind: where the skill may be used.
        doc: what it does, one paragraph.
        inputs: ports read each cycle, in the order the implementation receives them.
        outputs: ports written each cycle, in the order the implementation fills them.
        params: parameters with defaults and ranges.
        derived: names of derived activities (behaviour skills only).
        activity: the activity function as a formula (behaviour skills only).
        rating: the target-rating function as a formula (behaviour skills only).
        transfer: the transfer function as formulas, one per output in order (stateless
            behaviour skills only); generated controllers evaluate these inline instead of
            calling the skill, so they must repeat the implementation's operations exactly.
        properties: principles the implementation is proved (by property tests) to obey,
            e.g. `{"P1", "P2", "P3"}`.
        python: the implementing class, `module:Class`.
        cpp_header: header under `library/cpp/include/` declaring the C++ counterpart, if any.
        cpp_class: fully qualified C++ class template, e.g. `ib2c::skills::TurnToBearing`.
    """

    name: str
    kind: SkillKind
    doc: str
    inputs: tuple[Port, ...] = ()
    outputs: tuple[Port, ...] = ()
    params: tuple[Param, ...] = ()
    derived: tuple[str, ...] = ()
    activity: str = ""
    rating: str = ""
    transfer: tuple[str, ...] = ()
    properties: frozenset[str] = field(default_factory=frozenset)
    python: str = ""
    cpp_header: str | None = None
    cpp_class: str | None = None

    @property
    def input_names(self) -> tuple[str, ...]:
        """Names of the input ports in order."""
        return tuple(p.name for p in self.inputs)

    @property
    def output_names(self) -> tuple[str, ...]:
        """Names of the output ports in order."""
        return tuple(p.name for p in self.outputs)

    def param(self, name: str) -> Param | None:
        """Return the param called `name`, or None."""
        return next((p for p in self.params if p.name == name), None)

    def param_defaults(self) -> dict[str, float]:
        """Map every param name to its default."""
        return {p.name: p.default for p in self.params}

    def to_json(self) -> dict:
        """A JSON-ready description, as printed by `ib2c skills --format json`."""

        def port(p: Port) -> dict:
            return {"name": p.name, "unit": p.unit, "range": list(p.range) if p.range else None,
                    "doc": p.doc}

        return {
            "name": self.name,
            "kind": self.kind.value,
            "doc": self.doc,
            "inputs": [port(p) for p in self.inputs],
            "outputs": [port(p) for p in self.outputs],
            "params": [
                {"name": p.name, "default": p.default,
                 "range": list(p.range) if p.range else None, "unit": p.unit, "doc": p.doc}
                for p in self.params
            ],
            "derived": list(self.derived),
            "activity": self.activity,
            "rating": self.rating,
            "transfer": list(self.transfer),
            "properties": sorted(self.properties),
            "python": self.python,
            "cpp": {"header": self.cpp_header, "class": self.cpp_class} if self.cpp_class else None,
        }
