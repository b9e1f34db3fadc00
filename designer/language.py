"""The YAML language as pydantic models (spec §3): what a network file may say.

The models check shape and local validity only; references are resolved later, by
`ib2c.designer.resolve`. `ib2c schema` exports `NetworkSpec`'s JSON Schema so editors can
autocomplete network files.

>>> spec = NetworkSpec.model_validate({"ib2c": 1, "network": "n", "behaviours": {
...     "b": {"stimulation": 1, "outputs": {"v": 0}, "rating": 0, "activity": "iota"}}})
>>> spec.behaviours["b"].form, spec.behaviours["b"].stimulation.constant
('expression', 1.0)
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Any, Literal

from pydantic import (
    BeforeValidator,
    Field,
    StringConstraints,
    WithJsonSchema,
    field_validator,
    model_validator,
)

from ib2c.designer.model_base import IDENTIFIER, Identifier, Strict  # noqa: F401 - re-exported

FORMAT_VERSION = 1
_INDEX = r"[A-Za-z0-9_]*"
REFERENCE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*"
                       rf"(\[\s*{_INDEX}\s*(:\s*{_INDEX}\s*)?\])?$")
MAX_COMPUTED_LENGTH = 1024


def _expression_text(value: Any) -> Any:
    if isinstance(value, bool):
        raise ValueError("expected an expression, got a boolean")
    if isinstance(value, int | float):
        if not math.isfinite(value):
            raise ValueError("a literal must be finite")
        return repr(float(value)) if isinstance(value, float) else str(value)
    return value


def _unit_text(value: Any) -> Any:
    # `unit: 1` is what a pure number is naturally written as; YAML reads it as an integer.
    if value == 1 and not isinstance(value, bool):
        return "1"
    return value


UnitText = Annotated[str, BeforeValidator(_unit_text), WithJsonSchema(
    {"anyOf": [{"type": "string"}, {"const": 1}],
     "description": "an SI unit such as `m/s`, or 1 for a pure number"})]

ExpressionText = Annotated[
    str, BeforeValidator(_expression_text), StringConstraints(min_length=1, max_length=4096),
    WithJsonSchema({"anyOf": [{"type": "string", "minLength": 1}, {"type": "number"}],
                    "description": "an expression (spec §3.1), e.g. `iota * rating`"}),
]


def _finite(value: float) -> float:
    if not math.isfinite(value):
        raise ValueError("must be a finite number")
    return value


def _number(value: Any) -> Any:
    if isinstance(value, bool):
        raise ValueError("expected a number, got a boolean")
    return value


Number = Annotated[float, BeforeValidator(_number)]


class Range(Strict):
    """A closed interval `[lo, hi]` with lo ≤ hi."""

    lo: float
    hi: float


def _range(value: Any) -> Any:
    if isinstance(value, list | tuple):
        if len(value) != 2:
            raise ValueError("a range is a list of two numbers, [lo, hi]")
        lo, hi = value
        for v in (lo, hi):
            if isinstance(v, bool) or not isinstance(v, int | float):
                raise ValueError("a range is a list of two numbers, [lo, hi]")
        if math.isnan(lo) or math.isnan(hi):
            raise ValueError("a range bound must not be NaN")
        if lo > hi:
            raise ValueError(f"empty range: lower bound {lo} exceeds upper bound {hi}")
        return (float(lo), float(hi))
    raise ValueError("a range is a list of two numbers, [lo, hi]")


RangeValue = Annotated[tuple[float, float], BeforeValidator(_range)]


class RefSpec(Strict):
    """A reference, optionally delayed: `{from: REF, delay: 1, init: 0}`; or a constant."""

    source: str | None = Field(default=None, alias="from", max_length=512)
    delay: Literal[0, 1] = 0
    init: float = 0.0
    constant: float | None = None

    @model_validator(mode="after")
    def _one_source(self) -> RefSpec:
        if self.constant is None and self.source is None:
            raise ValueError("a reference needs `from`")
        if self.source is not None and not REFERENCE.match(self.source):
            raise ValueError(f"`{self.source}` is not a reference (NAME or NAME.PORT)")
        return self


def _ref(value: Any) -> Any:
    if isinstance(value, bool):
        raise ValueError("expected a reference or a number, got a boolean")
    if isinstance(value, int | float):
        if not math.isfinite(value):
            raise ValueError("a constant must be finite")
        return {"constant": float(value)}
    if isinstance(value, str):
        return {"from": value.strip()}
    if isinstance(value, list):
        raise ValueError("a list where one reference (NAME, B.OUTPUT) or a number belongs")
    return value


_REF_SCHEMA = {"anyOf": [
    {"type": "string", "description": "NAME, B.OUTPUT, B.activity, B.target_rating, "
     "B.derived.NAME or group"},
    {"type": "number", "description": "a constant"},
    {"x-ib2c-ref": "RefSpec"},
]}
RefLike = Annotated[RefSpec, BeforeValidator(_ref), WithJsonSchema(_REF_SCHEMA)]


def _computed(value: Any) -> Any:
    if isinstance(value, str):
        value = value.strip()
        if not value:
            raise ValueError("expected a number, `robot.PATH` or an expression of them")
        if len(value) > MAX_COMPUTED_LENGTH:
            raise ValueError(f"a computed value is at most {MAX_COMPUTED_LENGTH} characters")
    return value


Computed = Annotated[str, BeforeValidator(_computed)]
"""A value computed when the network is built (`ib2c.designer.constants`)."""


class ParamSpec(Strict):
    """A param: a number, or `{value: V, range: [lo, hi], unit: U, doc: D}`.

    The value may also be text: `robot.PATH` or an expression over numbers and robot values,
    computed when the network is built (`ib2c.designer.constants`); or, for a skill's vector
    param, a list of numbers.
    """

    value: Number | list[Number] | Computed
    range: RangeValue | None = None
    unit: UnitText | None = None
    doc: str = ""

    @model_validator(mode="after")
    def _inside(self) -> ParamSpec:
        values = self.value if isinstance(self.value, list) else [self.value]
        if isinstance(self.value, list) and not self.value:
            raise ValueError("a vector param needs at least one element")
        for value in values:
            if isinstance(value, str):
                continue
            if math.isnan(value):
                raise ValueError("a param value must not be NaN")
            if self.range is not None and not self.range[0] <= value <= self.range[1]:
                raise ValueError(f"value {value} lies outside its range {list(self.range)}")
        return self

    @property
    def computed(self) -> str | None:
        """The text of a value computed when the network is built, or None for a number."""
        return self.value if isinstance(self.value, str) else None


def _param(value: Any) -> Any:
    if isinstance(value, bool):
        raise ValueError("expected a number, got a boolean")
    if isinstance(value, int | float | str | list):
        return {"value": value}
    return value


ParamLike = Annotated[ParamSpec, BeforeValidator(_param), WithJsonSchema(
    {"anyOf": [{"type": "number"}, {"type": "string", "description": "robot.PATH or an "
                                     "expression of numbers and robot values"},
               {"type": "array", "items": {"type": "number"}}, {"x-ib2c-ref": "ParamSpec"}]})]


def _extent(value: Any) -> Any:
    if isinstance(value, bool):
        raise ValueError("a length is a whole number, a param name or robot.PATH")
    if isinstance(value, int):
        if value < 1:
            raise ValueError(f"a vector has at least one element, not {value}")
        return value
    if isinstance(value, float):
        raise ValueError(f"a length is a whole number, not {value!r}")
    if isinstance(value, str) and value.strip() and len(value) <= MAX_COMPUTED_LENGTH:
        return value.strip()
    raise ValueError("a length is a whole number, a param name or robot.PATH")


Extent = Annotated[int | str, BeforeValidator(_extent), WithJsonSchema(
    {"anyOf": [{"type": "integer", "minimum": 1}, {"type": "string"}]})]


class InputSpec(Strict):
    """A network input: `{unit: m, range: [0, 4]}`, `{kind: activity}` or a vector.

    A vector input has a shape of one length: `{unit: m, shape: [181]}`.
    """

    kind: Literal["value", "activity"] = "value"
    unit: UnitText | None = None
    range: RangeValue | None = None
    shape: Annotated[list[Extent], Field(min_length=1, max_length=1)] | None = None
    doc: str = ""

    @model_validator(mode="after")
    def _scalar_activity(self) -> InputSpec:
        if self.kind == "activity" and self.shape is not None:
            raise ValueError("an activity input is a scalar; it has no `shape`")
        return self


class OutputSpec(Strict):
    """A network output: `{from: REF, unit: U}` or just `REF`."""

    source: RefLike = Field(alias="from")
    unit: UnitText | None = None
    doc: str = ""


def _output(value: Any) -> Any:
    return {"from": value} if isinstance(value, str) else value


OutputLike = Annotated[OutputSpec, BeforeValidator(_output), WithJsonSchema(
    {"anyOf": [{"type": "string"}, {"x-ib2c-ref": "OutputSpec"}]})]


class StateSpec(Strict):
    """Internal state of an expression behaviour: `{init: 0, next: EXPR, range: [lo, hi]}`."""

    init: Number = 0.0
    next: ExpressionText
    range: RangeValue | None = None
    doc: str = ""


class ModuleSpec(Strict):
    """A processing module in `sensing:` or `actuation:`."""

    skill: str
    inputs: dict[Identifier, RefLike] = {}
    params: dict[Identifier, ParamLike] = {}
    every: Annotated[int, Field(ge=1, le=100000)] = 1
    doc: str = ""


FORMS = ("expression", "skill", "group", "fusion")

# Keys each behaviour form accepts besides the common ones.
FORM_KEYS: dict[str, frozenset[str]] = {
    "expression": frozenset({"inputs", "params", "outputs", "rating", "activity", "derived",
                             "state"}),
    "skill": frozenset({"skill", "inputs", "params"}),
    "group": frozenset({"group", "inputs", "params"}),
    "fusion": frozenset({"fusion", "channels", "fuse"}),
}
COMMON_KEYS = frozenset({"doc", "stimulation", "inhibition"})


def _listed(value: Any) -> Any:
    return [value] if isinstance(value, str | dict) else value


class BehaviourSpec(Strict):
    """A behaviour: an expression behaviour, a library skill, a group or a fusion behaviour."""

    doc: str = ""
    stimulation: RefLike
    inhibition: Annotated[list[RefLike], BeforeValidator(_listed), WithJsonSchema(
        {"anyOf": [{"type": "array", "items": _REF_SCHEMA}, _REF_SCHEMA]})] = []
    inputs: dict[Identifier, RefLike] = {}
    params: dict[Identifier, ParamLike] = {}
    outputs: dict[Identifier, ExpressionText] | None = None
    rating: ExpressionText | None = None
    activity: ExpressionText | None = None
    derived: dict[Identifier, ExpressionText] = {}
    state: dict[Identifier, StateSpec] = {}
    skill: str | None = None
    group: str | None = None
    fusion: Literal["maximum", "weighted_average", "weighted_sum"] | None = None
    channels: list[RefLike] | None = None
    fuse: list[Identifier] | None = None

    @field_validator("group")
    @classmethod
    def _group_file(cls, value: str | None) -> str | None:
        return _yaml_file(value, "group")

    @property
    def form(self) -> str:
        """Which of the four forms this behaviour has."""
        if self.fusion is not None or self.channels is not None or self.fuse is not None:
            return "fusion"
        if self.skill is not None:
            return "skill"
        if self.group is not None:
            return "group"
        return "expression"


class InterfaceSpec(Strict):
    """What a network offers when used as a group: its characteristic member."""

    characteristic: Identifier
    doc: str = ""


class NetworkSpec(Strict):
    """A network file (spec §3)."""

    ib2c: int = Field(description="format version; must be 1")
    network: Identifier
    doc: str = ""
    dt: Annotated[float, Field(gt=0.0, le=3600.0)] = 0.02
    robot: str | None = None
    inputs: dict[Identifier, InputSpec] = {}
    params: dict[Identifier, ParamLike] = {}
    sensing: dict[Identifier, ModuleSpec] = {}
    behaviours: dict[Identifier, BehaviourSpec] = {}
    actuation: dict[Identifier, ModuleSpec] = {}
    outputs: dict[Identifier, OutputLike] = {}
    interface: InterfaceSpec | None = None

    @field_validator("robot")
    @classmethod
    def _robot_file(cls, value: str | None) -> str | None:
        return _yaml_file(value, "robot")

    @field_validator("ib2c")
    @classmethod
    def _version(cls, value: int) -> int:
        if value != FORMAT_VERSION:
            raise ValueError(f"format version {value} is not supported; this ib2c reads "
                             f"version {FORMAT_VERSION}")
        return value


def _yaml_file(value: str | None, what: str) -> str | None:
    """A file a network names: a YAML file with a name of reasonable length."""
    if value is None:
        return None
    if len(value) > 1024 or "\x00" in value:
        raise ValueError(f"a {what} file name is at most 1024 characters, without NUL")
    if not value.lower().endswith((".yaml", ".yml")):
        raise ValueError(f"a {what} file is a YAML file ending in .yaml or .yml")
    return value


def _link(node: Any) -> Any:
    if isinstance(node, dict):
        if "x-ib2c-ref" in node:
            return {"$ref": f"#/$defs/{node['x-ib2c-ref']}"}
        return {k: _link(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_link(v) for v in node]
    return node


def json_schema() -> dict:
    """The JSON Schema of a network file, for editors."""
    schema = NetworkSpec.model_json_schema(by_alias=True)
    # The hand-written schemas of the shorthand forms name these models by placeholder.
    definitions = schema.setdefault("$defs", {})
    for model in (RefSpec, ParamSpec, OutputSpec):
        definition = model.model_json_schema(by_alias=True)
        definitions.update(definition.pop("$defs", {}))
        definitions.setdefault(model.__name__, definition)
    schema = _link(schema)
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "ib2c network"
    return schema
