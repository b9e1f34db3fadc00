r"""Load a network file: YAML with positions → validated `NetworkSpec`, errors at file:line:column.

>>> from ib2c.designer.yaml_source import parse_text
>>> doc = parse_text("ib2c: 1\nnetwork: n\nbehaviours: {b: {stimulaton: 1}}\n", "n.yaml")
>>> try:
...     validate(doc)
... except DiagnosticError as exc:
...     [(d.code, d.line, d.column, d.hint) for d in exc.diagnostics]
[('E104', 3, 14, None), ('E102', 3, 18, 'did you mean `stimulation`?')]
"""

from __future__ import annotations

from pathlib import Path

from ib2c.designer.diagnostics import Diagnostic, DiagnosticError, Severity
from ib2c.designer.file_kinds import wrong_kind
from ib2c.designer.language import COMMON_KEYS, FORM_KEYS, BehaviourSpec, NetworkSpec
from ib2c.designer.model_validation import locate, validate_mapping, validate_model
from ib2c.designer.yaml_source import YamlDocument, YMap, read_file


def load(path: Path | str, shown: str | None = None) -> tuple[NetworkSpec, YamlDocument]:
    """Read and validate the network file at `path`; raise DiagnosticError with every problem."""
    document = read_file(Path(path), shown if shown is not None else str(path))
    return validate(document), document


def validate(document: YamlDocument) -> NetworkSpec:
    """Validate a parsed document against the language."""
    root = document.root
    if not isinstance(root, YMap):
        raise DiagnosticError([root.position.diagnostic(
            "E103", "a network file is a mapping of keys (`ib2c:`, `network:`, …)")])
    kind = wrong_kind(document, "network")
    if kind is not None:
        raise DiagnosticError([kind])
    if root.get("ib2c") is None:
        raise DiagnosticError([root.position.diagnostic(
            "E104", "missing format version", hint="start the file with `ib2c: 1`")])
    spec = validate_model(document, NetworkSpec)
    problems = _form_problems(spec, root)
    if problems:
        raise DiagnosticError(problems)
    return spec


def _form_problems(spec: NetworkSpec, root: YMap) -> list[Diagnostic]:
    """Keys that exist in the language but do not belong to the behaviour's form."""
    problems: list[Diagnostic] = []
    behaviours = root.get("behaviours")
    if not isinstance(behaviours, YMap):
        return problems
    for name, behaviour in spec.behaviours.items():
        node = behaviours.get(name)
        if not isinstance(node, YMap):
            continue
        form = behaviour.form
        allowed = COMMON_KEYS | FORM_KEYS[form]
        forms_present = [f for f in ("skill", "group", "fusion") if f in node.entries]
        if len(forms_present) > 1:
            pos = node.key_position(forms_present[1]) or node.position
            problems.append(pos.diagnostic(
                "E106", f"behaviour `{name}` cannot be both a {forms_present[0]} and a "
                        f"{forms_present[1]}"))
            continue
        for key in node.entries:
            if key not in allowed:
                pos = node.key_position(key) or node.position
                problems.append(pos.diagnostic(
                    "E102", f"key `{key}` does not belong in a {form} behaviour",
                    hint=_form_hint(form, key)))
        required = {"expression": ("rating", "activity"),
                    "fusion": ("fusion", "channels", "fuse")}.get(form, ())
        for key in required:
            if getattr(behaviour, key) is None:
                pos = behaviours.key_position(name) or node.position
                problems.append(pos.diagnostic(
                    "E104", f"missing key `{key}` in {form} behaviour `{name}`",
                    hint=_required_hint(form)))
    return problems


def _form_hint(form: str, key: str) -> str:
    owners = [f for f, keys in FORM_KEYS.items() if key in keys]
    if form == "fusion" and key in ("rating", "activity", "outputs"):
        return "a fusion behaviour's outputs, activity and rating follow from its channels"
    if owners:
        return f"`{key}` belongs to {' or '.join(owners)} behaviours"
    return "allowed here: " + ", ".join(f"`{k}`" for k in sorted(COMMON_KEYS | FORM_KEYS[form]))


def _required_hint(form: str) -> str:
    if form == "expression":
        return "an expression behaviour has `rating` and `activity` (and usually `outputs`)"
    return "a fusion behaviour has `fusion: MODE`, `channels: [...]` and `fuse: [...]`"


__all__ = ["load", "validate", "validate_model", "validate_mapping", "locate", "BehaviourSpec",
           "Severity"]
