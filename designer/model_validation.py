"""Validating YAML with positions against a pydantic model: diagnostics at file:line:column.

Shared by every kind of description file (network, robot, world, sweep): `validate_model`
turns pydantic's errors into `E1xx` diagnostics at the node concerned, with did-you-mean hints
from the keys the model accepts there; `locate` finds a pydantic location's node. Kept apart
from the network language (`ib2c.designer.loader`), so that a robot or world file is read
without importing the language's models.
"""

from __future__ import annotations

import difflib
import re
import types
import typing
import unicodedata
from typing import Any

from pydantic import BaseModel, ValidationError

from ib2c.designer.diagnostics import Diagnostic, DiagnosticError, SourcePosition
from ib2c.designer.file_kinds import wrong_kind
from ib2c.designer.yaml_source import YamlDocument, YMap, YNode, YSeq

_WRONG_TYPE = {
    "string_type", "float_type", "float_parsing", "int_type", "int_parsing", "dict_type",
    "list_type", "tuple_type", "model_type", "bool_type", "model_attributes_type",
    "int_from_float", "string_sub_type",
}


ModelT = typing.TypeVar("ModelT", bound=BaseModel)


def validate_model(document: YamlDocument, model: type[ModelT]) -> ModelT:
    """Validate a parsed document against any pydantic model, errors at file:line:column.

    Unknown keys get a did-you-mean hint from the keys `model` accepts at that place; missing
    keys, wrong types and invalid values become `E1xx` diagnostics at the node concerned.

    Raises:
        DiagnosticError: with every problem found.

    >>> from pydantic import ConfigDict
    >>> from ib2c.designer.yaml_source import parse_text
    >>> class Box(BaseModel):
    ...     model_config = ConfigDict(extra="forbid")
    ...     width: float
    >>> try:
    ...     validate_model(parse_text("widht: 2", "box.yaml"), Box)
    ... except DiagnosticError as exc:
    ...     [(d.code, d.line, d.column, d.hint) for d in exc.diagnostics]
    [('E102', 1, 1, 'did you mean `width`?'), ('E104', 1, 1, None)]
    """
    root = document.root
    try:
        return model.model_validate(root.plain())
    except ValidationError as exc:
        raise DiagnosticError(_diagnostics(exc, root, document.file, model)) from None


def validate_mapping(document: YamlDocument, model: type[ModelT], keys: str) -> ModelT:
    """`validate_model` of a description file whose root must be a mapping of `keys`.

    Raises:
        DiagnosticError: `E103` at the root when it is no mapping or names itself another kind
            of file (a world file given as `--robot`), else `validate_model`'s.
    """
    root = document.root
    kind = model.__name__.removesuffix('Spec').lower()
    if not isinstance(root, YMap):
        raise DiagnosticError([root.position.diagnostic(
            "E103", f"a {kind} file is a mapping of keys ({keys})")])
    other = wrong_kind(document, kind)
    if other is not None:
        raise DiagnosticError([other])
    return validate_model(document, model)


def locate(root: YNode, loc: tuple, *, key: bool = False) -> SourcePosition:
    """The position of the node at pydantic location `loc` (the key's when `key`)."""
    node = root
    position = root.position
    last = len(loc) - 1
    for index, element in enumerate(loc):
        if isinstance(node, YMap) and isinstance(element, str) and element in node.entries:
            key_node, child = node.entries[element]
            if (key and index == last) or (index < last and loc[index + 1] == "[key]"):
                return key_node.position or position
            node, position = child, child.position
        elif isinstance(node, YSeq) and isinstance(element, int) and 0 <= element < len(node.items):
            node = node.items[element]
            position = node.position
    return position


def _diagnostics(exc: ValidationError, root: YNode, file: str,
                 model: type[BaseModel]) -> list[Diagnostic]:
    seen: set[tuple] = set()
    result: list[Diagnostic] = []
    for error in exc.errors():
        loc = tuple(error["loc"])
        kind = error["type"]
        path = _path(loc, model)
        length = _tuple_length(loc if kind == "too_long" else loc[:-1], model)
        if kind == "extra_forbidden":
            pos = locate(root, loc, key=True)
            name = str(loc[-1])
            allowed = _allowed_keys(loc[:-1], model)
            close = difflib.get_close_matches(name, sorted(allowed), n=1, cutoff=0.6)
            listed = ", ".join(f"`{k}`" for k in sorted(allowed))
            hint = (f"did you mean `{close[0]}`?" if close
                    else f"allowed here: {listed}" if allowed else None)
            diag = pos.diagnostic("E102", f"unknown key `{name}`", hint=hint)
        elif length is not None and (kind == "missing" or kind == "too_long"):
            pos = locate(root, loc[:-1] if kind == "missing" else loc)
            given = _length_at(root, loc[:-1] if kind == "missing" else loc)
            where = _path(loc[:-1], model) if kind == "missing" else path
            diag = pos.diagnostic("E106", f"`{where}` takes {length} numbers, not {given}")
        elif kind == "missing":
            pos = locate(root, loc[:-1], key=True)
            where = ".".join(str(p) for p in loc[:-1]) or "the file"
            diag = pos.diagnostic("E104", f"missing key `{loc[-1]}` in {where}")
        elif loc and loc[0] == "ib2c" and len(loc) == 1:
            pos = locate(root, loc)
            diag = pos.diagnostic("E105", _message(error), hint="write `ib2c: 1`")
        elif kind in _WRONG_TYPE:
            pos = locate(root, loc)
            diag = pos.diagnostic("E103", f"wrong type for `{path}`: {_message(error)}",
                                  hint=_type_hint(error))
        else:
            pos = locate(root, loc)
            subject = f"name `{loc[-2]}`" if loc and loc[-1] == "[key]" else f"`{path}`"
            diag = pos.diagnostic("E106", f"invalid {subject}: {_message(error)}",
                                  hint=_hint(error))
        if (diag.line, diag.column, diag.code) not in seen:
            seen.add((diag.line, diag.column, diag.code))
            result.append(diag)
    return sorted(result, key=Diagnostic.sort_key)


def _path(loc: tuple, model: type[BaseModel]) -> str:
    """`loc` as the keys written in the file: without the tags pydantic adds for unions."""
    shown = []
    current: Any = model
    for element in loc:
        if element == "[key]":
            continue
        if current is not None and _tagged_member(current, element) is not None:
            current = _step(current, element)  # the sensor's `type`, not a key of the file
            continue
        shown.append(str(element))
        current = _step(current, element) if current is not None else None
    return ".".join(shown)


def _tuple_length(loc: tuple, model: type[BaseModel]) -> int | None:
    """The fixed length of the tuple at `loc` (a world's `start`), or None for no tuple."""
    current: Any = model
    for element in loc:
        current = _step(current, element)
        if current is None:
            return None
    current = _unwrap(current)
    args = typing.get_args(current)
    if typing.get_origin(current) is tuple and args and Ellipsis not in args:
        return len(args)
    return None


def _length_at(root: YNode, loc: tuple) -> int:
    node = root
    for element in loc:
        if isinstance(node, YMap) and isinstance(element, str) and element in node.entries:
            node = node.get(element)
        elif isinstance(node, YSeq) and isinstance(element, int) and 0 <= element < len(node.items):
            node = node.items[element]
    return len(node.items) if isinstance(node, YSeq) else 1


def _message(error: Any) -> str:
    msg = str(error["msg"])
    for prefix in ("Value error, ", "Assertion failed, "):
        if msg.startswith(prefix):
            msg = msg[len(prefix):]
    if error["type"] == "string_pattern_mismatch":
        return ("must be an identifier (ASCII letters, digits, underscore; not starting with "
                "a digit)")
    # Model class names mean nothing to the author of a YAML file.
    msg = re.sub(r" or instance of \w+", "", msg)
    return msg[0].lower() + msg[1:] if msg else msg


def identifier(text: str) -> str:
    """The identifier nearest `text`: accents dropped, other characters `_`.

    >>> identifier("my wänder-bot"), identifier("2nd")
    ('my_wander_bot', 'n_2nd')
    """
    plain = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode()
    name = re.sub(r"[^A-Za-z0-9_]+", "_", plain.strip()).strip("_") or "name"
    return f"n_{name}" if name[0].isdigit() else name


def _type_hint(error: Any) -> str | None:
    """For `rate: 10 Hz` the number alone (the key fixes the unit), for `worlds: w.yaml` a list."""
    given = error.get("input")
    if error["type"] == "list_type" and isinstance(given, str | int | float):
        return f"write a list, even of one: `[{given}]`"
    number = re.match(r"\s*([-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?)\s*[A-Za-z°µ/]", str(given))
    if error["type"] == "float_parsing" and number:
        return f"write the number alone, `{number.group(1)}`: the unit is the one the key is in"
    return None


def _hint(error: Any) -> str | None:
    context = error.get("ctx", {})
    if error["type"] == "string_pattern_mismatch" and isinstance(error.get("input"), str):
        return f"write `{identifier(error['input'])}`"
    if error["loc"][-1:] == ("stimulation",) and isinstance(error.get("input"), list):
        return ("a behaviour has one stimulation source: stimulate it from a fusion "
                "behaviour (`fusion: maximum`) of the activities, or from one of them")
    if error["type"] == "literal_error":
        given, listed = str(error.get("input")), str(context.get("expected", ""))
    elif error["type"] == "union_tag_invalid":
        given, listed = str(context.get("tag")), str(context.get("expected_tags", ""))
    else:
        return None
    close = difflib.get_close_matches(given, re.findall(r"'([^']*)'", listed), n=1, cutoff=0.5)
    return f"did you mean `{close[0]}`?" if close else None


def _allowed_keys(loc: tuple, root_model: type[BaseModel]) -> set[str]:
    """Keys the model at `loc` accepts (field names and aliases)."""
    current: Any = root_model
    for element in loc:
        current = _step(current, element)
        if current is None:
            return set()
    model = _model_of(current)
    if model is None:
        return set()
    keys = set()
    for name, info in model.model_fields.items():
        keys.add(info.alias or name)
    return keys


def _unwrap(annotation: Any) -> Any:
    while True:
        origin = typing.get_origin(annotation)
        if origin is typing.Annotated:
            annotation = typing.get_args(annotation)[0]
        elif origin in (typing.Union, types.UnionType):
            options = [a for a in typing.get_args(annotation) if a is not type(None)]
            annotation = options[0]
        else:
            return annotation


def _model_of(annotation: Any) -> type[BaseModel] | None:
    annotation = _unwrap(annotation)
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    return None


def _tagged_member(annotation: Any, element: Any) -> Any:
    """The member of a discriminated union whose tag is `element` (pydantic puts tags in locs)."""
    while typing.get_origin(annotation) is typing.Annotated:
        annotation = typing.get_args(annotation)[0]
    if typing.get_origin(annotation) not in (typing.Union, types.UnionType):
        return None
    for option in typing.get_args(annotation):
        model = _model_of(option)
        if model is None:
            continue
        for info in model.model_fields.values():
            if typing.get_origin(info.annotation) is typing.Literal \
                    and element in typing.get_args(info.annotation):
                return option
    return None


def _step(annotation: Any, element: Any) -> Any:
    tagged = _tagged_member(annotation, element)
    if tagged is not None:
        return tagged
    annotation = _unwrap(annotation)
    model = _model_of(annotation)
    if model is not None:
        for name, info in model.model_fields.items():
            if element in (name, info.alias):
                return info.annotation
        return None
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is dict and isinstance(element, str):
        return args[1]
    if origin in (list, tuple) and isinstance(element, int):
        return args[0]
    return None
