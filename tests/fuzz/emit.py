"""A small YAML writer for generated documents, able to write what a real one refuses.

`Raw` text is written verbatim (hostile numbers such as `1e999`, `.nan` or 400-digit
integers, tags, aliases); other strings are written plain when YAML reads them back as the
same string and double-quoted otherwise. Mappings are block style, lists of scalars flow
style; `as_flow` writes a whole document on one line.

>>> print(dump({"a": [1, Raw(".nan")], "b": {"c": "x: y"}}), end="")
a: [1, .nan]
b:
  c: "x: y"
"""

from __future__ import annotations

import json
import re
from typing import Any


class Raw(str):
    """Text written into the document exactly as it is."""


_PLAIN = re.compile(r"[A-Za-z_(][A-Za-z0-9_ .()*+/<>=!-]*\Z")
_RESERVED = {"null", "true", "false", "yes", "no", "on", "off", "y", "n", "~"}


def scalar(value: Any) -> str:
    """One scalar as YAML text."""
    if isinstance(value, Raw):
        return str(value)
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and value != value:
        return ".nan"
    if isinstance(value, float) and abs(value) == float("inf"):
        return ".inf" if value > 0 else "-.inf"
    if isinstance(value, int | float):
        return repr(value)
    text = str(value)
    if _PLAIN.match(text) and text.lower() not in _RESERVED and not text.endswith(" ") \
            and " #" not in text:
        return text
    return json.dumps(text, ensure_ascii=False)


def _is_scalar(value: Any) -> bool:
    return not isinstance(value, dict | list | tuple)


def dump(document: Any, indent: int = 0) -> str:
    """A document as block-style YAML text."""
    pad = "  " * indent
    if isinstance(document, dict):
        if not document:
            return pad + "{}\n"
        lines = []
        for key, value in document.items():
            head = f"{pad}{scalar(key)}:"
            if _is_scalar(value) or (isinstance(value, list | tuple)
                                     and all(_is_scalar(v) for v in value)) or value == {}:
                lines.append(f"{head} {as_flow(value)}\n")
            else:
                lines.append(head + "\n" + dump(value, indent + 1))
        return "".join(lines)
    if isinstance(document, list | tuple):
        if all(_is_scalar(v) for v in document):
            return pad + as_flow(document) + "\n"
        return "".join(f"{pad}-\n" + dump(item, indent + 1) for item in document)
    return pad + scalar(document) + "\n"


def as_flow(document: Any) -> str:
    """A document as one line of flow-style YAML."""
    if isinstance(document, dict):
        return "{" + ", ".join(f"{scalar(k)}: {as_flow(v)}" for k, v in document.items()) + "}"
    if isinstance(document, list | tuple):
        return "[" + ", ".join(as_flow(v) for v in document) + "]"
    text = scalar(document)
    if not isinstance(document, Raw) and any(c in text for c in ",[]{}") \
            and not text.startswith('"'):
        return json.dumps(str(document), ensure_ascii=False)
    return text
