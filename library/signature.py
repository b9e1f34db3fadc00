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

import math
from dataclasses import dataclass, field
from enum import StrEnum

Shape = tuple[int | str, ...]
"""The shape of a port or param: `()` for a scalar, `(N,)` for a vector of N elements, N an
integer or the name of one of the signature's `sizes`."""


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
        shape: `()` for a scalar, `(N,)` for a vector of N elements.
        default: for an input port, the value it reads when the network leaves it
            unconnected (NaN allowed: "no measurement"); None when it must be connected.
    """

    name: str
    unit: str = "1"
    range: tuple[float, float] | None = None
    doc: str = ""
    shape: Shape = ()
    default: float | None = None

    @property
    def is_vector(self) -> bool:
        """True for a vector port."""
        return bool(self.shape)


@dataclass(frozen=True)
class Size:
    """A length that vector ports and params of a skill share, fixed when the network is built.

    A size is found from the shape of a vector connected to an input port that names it, or
    from the length of a vector param that names it, or set in YAML `params:` like a param
    (`params: {beams: 181}`). The C++ counterpart takes the sizes as template arguments after
    the scalar type, in the signature's order: `SectorClearances<T, 181>`.

    A derived size is the product of other sizes of the signature (`Size("cells",
    product=("columns", "rows"))` for a flat grid): it is always computed, a network may not
    set it, and a vector connected to a port of that shape must have exactly that length.

    Attributes:
        name: identifier used in shapes and YAML.
        doc: one line of description.
        range: smallest and largest admissible length.
        product: names of the sizes whose product this size is; empty for a free size.

    >>> Size("cells", product=("columns", "rows")).formula
    'columns·rows'
    """

    name: str
    doc: str = ""
    range: tuple[int, int] = (1, 4096)
    product: tuple[str, ...] = ()

    @property
    def formula(self) -> str:
        """The product as text, `columns·rows`; empty for a free size."""
        return "·".join(self.product)


@dataclass(frozen=True)
class Param:
    """A tunable parameter of a skill.

    Attributes:
        name: identifier used in YAML `params:`.
        default: value used when the network does not set it; for a vector param, the value
            of every element.
        range: closed interval of admissible values (of every element), or None when any
            float is admissible.
        unit: physical unit.
        doc: one line of description.
        shape: `()` for a scalar param, `(N,)` for a vector param (a YAML list).
    """

    name: str
    default: float
    range: tuple[float, float] | None = None
    unit: str = "1"
    doc: str = ""
    shape: Shape = ()

    def admits(self, value: float | list[float] | tuple[float, ...]) -> bool:
        """Tell whether `value` lies in the declared range.

        A vector value is admitted when every element is.

        >>> Param("k", 1.0, range=(0.0, 2.0)).admits(3.0)
        False
        >>> Param("w", 0.0, range=(-1.0, 1.0), shape=("n",)).admits([0.5, -0.5])
        True
        """
        if self.range is None:
            return True
        values = value if isinstance(value, list | tuple) else (value,)
        return all(self.range[0] <= v <= self.range[1] for v in values)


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
        sizes: lengths shared by vector ports and params, in template-argument order.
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
    sizes: tuple[Size, ...] = ()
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

    def size(self, name: str) -> Size | None:
        """Return the size called `name`, or None."""
        return next((z for z in self.sizes if z.name == name), None)

    def param_defaults(self) -> dict[str, float]:
        """Map every param name to its default."""
        return {p.name: p.default for p in self.params}

    def to_json(self) -> dict:
        """A JSON-ready description, as printed by `ib2c skills --format json`."""

        def port(p: Port) -> dict:
            return {"name": p.name, "unit": p.unit, "range": _json_range(p.range),
                    "shape": list(p.shape), "doc": p.doc,
                    "optional": p.default is not None,
                    "default": None if p.default is None else _json_number(p.default)}

        return {
            "name": self.name,
            "kind": self.kind.value,
            "doc": self.doc,
            "inputs": [port(p) for p in self.inputs],
            "outputs": [port(p) for p in self.outputs],
            "params": [
                {"name": p.name, "default": _json_number(p.default),
                 "range": _json_range(p.range), "unit": p.unit, "shape": list(p.shape),
                 "doc": p.doc}
                for p in self.params
            ],
            "sizes": [{"name": z.name, "range": list(z.range), "doc": z.doc,
                       "product": list(z.product)}
                      for z in self.sizes],
            "derived": list(self.derived),
            "activity": self.activity,
            "rating": self.rating,
            "transfer": list(self.transfer),
            "properties": sorted(self.properties),
            "python": self.python,
            "cpp": {"header": self.cpp_header, "class": self.cpp_class} if self.cpp_class else None,
        }


def _json_number(value: float) -> float | None:
    """A number for JSON: infinities and NaN, which JSON has no words for, become null."""
    return float(value) if math.isfinite(value) else None


def _json_range(bounds: tuple[float, float] | None) -> list[float | None] | None:
    """A range for JSON; an infinite bound is null (unbounded on that side)."""
    return None if bounds is None else [_json_number(bounds[0]), _json_number(bounds[1])]


class ShapeError(ValueError):
    """Lengths that do not fit a signature's shapes; the message names the port or param."""


def port_length(shape: Shape, sizes: dict[str, int]) -> int:
    """The number of elements of a port or param of `shape`; 1 for a scalar.

    >>> port_length(("n",), {"n": 5}), port_length((), {}), port_length((3,), {})
    (5, 1, 3)
    """
    if not shape:
        return 1
    (extent,) = shape
    return extent if isinstance(extent, int) else sizes[extent]


def infer_sizes(signature: Signature, given: dict[str, int],
                input_lengths: dict[str, int], param_lengths: dict[str, int]) -> dict[str, int]:
    """The value of every size of `signature`, from what a use of the skill connects.

    Args:
        signature: the skill.
        given: sizes set explicitly (YAML `params: {beams: 181}`).
        input_lengths: for each connected input port, the length of the value connected (1 for
            a scalar).
        param_lengths: for each param set, the length of its value (1 for a scalar).

    Returns:
        Size name → length, in the signature's order.

    Raises:
        ShapeError: when a size cannot be found, lengths disagree, a scalar meets a vector, a
            size lies outside its range, or a derived size is set.

    >>> sig = Signature(name="demo.sum", kind=SkillKind.SENSING, doc="",
    ...                 inputs=(Port("v", shape=("n",)),), sizes=(Size("n"),))
    >>> infer_sizes(sig, {}, {"v": 4}, {})
    {'n': 4}
    >>> grid = Signature(name="demo.grid", kind=SkillKind.SENSING, doc="",
    ...                  inputs=(Port("map", shape=("cells",)),),
    ...                  sizes=(Size("columns"), Size("rows"),
    ...                         Size("cells", product=("columns", "rows"))))
    >>> infer_sizes(grid, {"columns": 3, "rows": 2}, {"map": 6}, {})
    {'columns': 3, 'rows': 2, 'cells': 6}
    """
    for size in signature.sizes:
        if size.product and size.name in given:
            raise ShapeError(f"size `{size.name}` is {size.formula} and cannot be set")
    found: dict[str, tuple[int, str]] = {name: (value, f"`{name}`") for name, value in
                                         given.items()}
    for kind, items, lengths in (("input", signature.inputs, input_lengths),
                                 ("param", signature.params, param_lengths)):
        for item in items:
            if item.name not in lengths:
                continue
            length = lengths[item.name]
            if not item.shape:
                if length != 1:
                    raise ShapeError(f"{kind} `{item.name}` is a scalar, not a vector of "
                                     f"{length}")
                continue
            (extent,) = item.shape
            if isinstance(extent, int):
                if length != extent:
                    raise ShapeError(f"{kind} `{item.name}` has {extent} elements, not {length}")
                continue
            if kind == "param" and length == 1 and extent not in found:
                continue  # a scalar given for a vector param fills every element
            if extent in found and found[extent][0] != length and not (
                    kind == "param" and length == 1):
                raise ShapeError(f"{kind} `{item.name}` has {length} elements but "
                                 f"{found[extent][1]} makes `{extent}` {found[extent][0]}")
            found.setdefault(extent, (length, f"{kind} `{item.name}`"))
    result: dict[str, int] = {}
    for size in signature.sizes:
        if size.product:
            continue
        result[size.name] = _known_size(size, found)
    for size in signature.sizes:
        if size.product:
            result[size.name] = _derived_size(size, result, found)
    return {size.name: result[size.name] for size in signature.sizes}


def _known_size(size: Size, found: dict[str, tuple[int, str]]) -> int:
    """The length of a free size as found, checked against its range."""
    if size.name not in found:
        raise ShapeError(f"size `{size.name}` is not known: connect a vector to a port "
                         f"that has it or set `{size.name}` in `params:`")
    return _in_range(size, found[size.name][0])


def _derived_size(size: Size, known: dict[str, int], found: dict[str, tuple[int, str]]) -> int:
    """The product of a derived size's factors, checked against what was connected."""
    value = math.prod(known[factor] for factor in size.product)
    factors = " · ".join(str(known[factor]) for factor in size.product)
    if size.name in found and found[size.name][0] != value:
        length, source = found[size.name]
        raise ShapeError(f"{source} has {length} elements but `{size.name}` = {size.formula} "
                         f"= {factors} = {value}")
    return _in_range(size, value)


def _in_range(size: Size, value: int) -> int:
    """`value`, or a ShapeError when it lies outside the size's range."""
    low, high = size.range
    if not low <= value <= high:
        what = f"`{size.name}` = {size.formula} = {value}" if size.product \
            else f"`{size.name}` = {value}"
        raise ShapeError(f"size {what} lies outside [{low}, {high}]")
    return value
