r"""YAML documents as trees that remember where every node was written.

Loading never raises anything but `DiagnosticError`: unreadable, oversized, binary or empty
files, syntax errors, duplicate keys, alias bombs, recursive aliases and absurd nesting all
become `E1xx` diagnostics with a position.

>>> doc = parse_text("a: {b: [1, 2.5, x]}\n", "net.yaml")
>>> doc.root.get("a").get("b").items[2].position.column
17
>>> doc.root.plain()
{'a': {'b': [1, 2.5, 'x']}}
"""

from __future__ import annotations

import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode
from ruamel.yaml.resolver import VersionedResolver

from ib2c.designer.diagnostics import Diagnostic, DiagnosticError, Severity, SourcePosition
from ib2c.designer.yaml_hints import alias_hint, indentation_hint

MAX_FILE_BYTES = 8 * 1024 * 1024
MAX_NODES = 200_000
MAX_DEPTH = 64


@dataclass
class YNode:
    """A node of a loaded YAML document with its position."""

    position: SourcePosition

    def plain(self) -> Any:
        """The node as plain Python data (dicts, lists, str, int, float, bool, None)."""
        raise NotImplementedError


@dataclass
class YScalar(YNode):
    """A scalar with its typed value and the text as written."""

    value: Any
    text: str
    quoted: bool = False

    def plain(self) -> Any:
        """The typed value."""
        return self.value


@dataclass
class YSeq(YNode):
    """A sequence."""

    items: list[YNode] = field(default_factory=list)

    def plain(self) -> list:
        """The items as plain data."""
        return [item.plain() for item in self.items]


@dataclass
class YMap(YNode):
    """A mapping with string keys, in document order."""

    entries: dict[str, tuple[YScalar, YNode]] = field(default_factory=dict)

    def get(self, key: str) -> YNode | None:
        """The value node under `key`, or None."""
        entry = self.entries.get(key)
        return None if entry is None else entry[1]

    def key_position(self, key: str) -> SourcePosition | None:
        """Where `key` itself is written, or None."""
        entry = self.entries.get(key)
        return None if entry is None else entry[0].position

    def plain(self) -> dict:
        """The mapping as a plain dict."""
        return {key: value.plain() for key, (_, value) in self.entries.items()}


@dataclass
class YamlDocument:
    """A loaded file: its path as given, its text, bytes' sha256 and the root node."""

    file: str
    text: str
    sha256: str
    root: YNode
    # Expressions whose commas YAML itself would split (`{v: clamp(x, -1, 1)}`), joined back:
    # (start, end) character offsets into `text`, for the warning and `ib2c fmt`.
    rejoined: tuple[tuple[int, int], ...] = ()

    def lines(self) -> list[str]:
        """The source lines (for printing carets)."""
        return self.text.splitlines()


def _error(file: str, line: int, column: int, code: str, message: str,
           hint: str | None = None) -> DiagnosticError:
    return DiagnosticError([Diagnostic(code, Severity.ERROR, file, line, column, message, hint)])


def read_file(path: Path, shown: str | None = None) -> YamlDocument:
    """Read and parse the YAML file at `path`; `shown` is the name used in diagnostics."""
    import hashlib

    name = shown if shown is not None else str(path)
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise _error(name, 1, 1, "E100",
                         f"file is {size / 1e6:.1f} MB; network files are limited to "
                         f"{MAX_FILE_BYTES / 1e6:.0f} MB",
                         "split the network into group files")
        data = path.read_bytes()
    except DiagnosticError:
        raise
    except IsADirectoryError:
        raise _error(name, 1, 1, "E100", "is a directory, not a network file") from None
    except FileNotFoundError:
        raise _error(name, 1, 1, "E100", "no such file") from None
    except OSError as exc:
        raise _error(name, 1, 1, "E100", f"cannot read file: {exc.strerror or exc}") from None
    return parse_bytes(data, name, hashlib.sha256(data).hexdigest())


def parse_bytes(data: bytes, file: str, sha256: str = "") -> YamlDocument:
    """Decode UTF-8 `data` and parse it."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise _error(file, line, column, "E100",
                     f"not UTF-8 text (byte 0x{data[exc.start]:02x})",
                     "network files are UTF-8 encoded YAML") from None
    return parse_text(text, file, sha256)


_CONTROL = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f]")


def parse_text(text: str, file: str, sha256: str = "") -> YamlDocument:
    """Parse YAML text into a positioned tree (one document)."""
    if text.startswith("\ufeff"):
        text = text[1:]
    bad = _CONTROL.search(text)
    if bad:
        line = text.count("\n", 0, bad.start()) + 1
        column = bad.start() - (text.rfind("\n", 0, bad.start()) + 1) + 1
        raise _error(file, line, column, "E100",
                     f"control character U+{ord(bad.group()):04X} in the file; is it binary?")
    if not text.strip() or all(
        not ln.strip() or ln.lstrip().startswith("#") for ln in text.splitlines()
    ):
        raise _error(file, 1, 1, "E100", "empty document",
                     "a network file starts with `ib2c: 1` and `network: NAME`")
    # The safe loader composes through libyaml (ruamel.yaml.clib) when it is installed, seven
    # times faster than the pure parser; positions and tags are the same.
    yaml = YAML(typ="safe", pure=False)
    yaml.Resolver = _Yaml12Resolver
    try:
        _bound_nesting(yaml, text, file)
        composed = yaml.compose(io.StringIO(text))
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        if line > max(1, len(text.splitlines())):  # the end of the file: its last line
            line, column = max(1, len(text.splitlines())), 1
        problem = exc.problem or exc.context or "invalid YAML"
        if problem == "found undefined alias":
            raise _error(file, line, column, "E101", "YAML syntax error: undefined alias",
                         alias_hint(text, line, column)) from None
        raise _error(file, line, column, "E101", f"YAML syntax error: {problem}",
                     _subscript_hint(text, line) or indentation_hint(text, line)
                     ) from None
    except RecursionError:
        raise _error(file, 1, 1, "E108", "the document is nested too deeply") from None
    except (YAMLError, ValueError, TypeError) as exc:
        raise _error(file, 1, 1, "E101", f"YAML syntax error: {exc}") from None
    if composed is None:
        raise _error(file, 1, 1, "E100", "empty document")
    builder = _Builder(file, text)
    root = builder.build(composed, 0)
    return YamlDocument(file, text, sha256, root, tuple(builder.rejoined))


class _Yaml12Resolver(VersionedResolver):
    """ruamel's resolver with the YAML version fixed at 1.2, the one it used here anyway.

    The libyaml parser keeps no scanner, so ruamel looked the version up through a raised and
    caught AttributeError for every scalar, then fell back to 1.2: a third of composing.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._plain_tags: dict[str, Any] = {}

    @property
    def processing_version(self) -> tuple[int, int]:
        """The YAML version of every document: 1.2."""
        return (1, 2)

    def resolve(self, kind: Any, value: Any, implicit: Any) -> Any:
        """The tag of a node; a plain scalar's, which depends on its text alone, remembered.

        A network repeats the same keys and names thousands of times, and ruamel tries its
        implicit patterns afresh for each.
        """
        if kind is not ScalarNode or not implicit[0] or self.yaml_path_resolvers:
            return super().resolve(kind, value, implicit)
        tag = self._plain_tags.get(value)
        if tag is None:
            tag = self._plain_tags[value] = super().resolve(kind, value, implicit)
        return tag


_COLLECTION_STARTS = frozenset({"SequenceStartEvent", "MappingStartEvent"})
_COLLECTION_ENDS = frozenset({"SequenceEndEvent", "MappingEndEvent"})


def _bound_nesting(yaml: YAML, text: str, file: str) -> None:
    """Refuse a document nested deeper than MAX_DEPTH before it is composed.

    libyaml's composer recurses in C for every level and overflows the stack (a crash, not
    an exception) on tens of thousands of nested collections; its event parser does not
    recurse, so the depth is counted on the events and the parse stops at the first level
    too many.
    """
    depth = 0
    for event in yaml.parse(io.StringIO(text)):
        kind = type(event).__name__
        if kind in _COLLECTION_STARTS:
            depth += 1
            if depth > MAX_DEPTH:
                mark = event.start_mark
                raise _error(file, mark.line + 1, mark.column + 1, "E108",
                             f"the document is nested more than {MAX_DEPTH} levels deep",
                             "a network file needs a handful of levels; flatten it")
        elif kind in _COLLECTION_ENDS:
            depth -= 1


_WORD_BRACKET = re.compile(r"[A-Za-z0-9_]\[")


def _flow_subscript(source: str) -> bool:
    """Tell whether a `{...}` on the line holds `key: ...word[`, in time linear in the line.

    >>> _flow_subscript("inputs: {f: laser[90]}"), _flow_subscript("shape: [3]")
    (True, False)
    """
    for segment in source.split("{")[1:]:
        body = segment.split("}", 1)[0]
        colon = body.find(":")
        if colon >= 0 and _WORD_BRACKET.search(body, colon):
            return True
    return False


def _subscript_hint(text: str, line: int) -> str | None:
    """A hint for a subscript written unquoted inside a flow mapping, which YAML cannot read."""
    lines = text.splitlines()
    source = lines[line - 1] if 0 < line <= len(lines) else ""
    if _flow_subscript(source):
        return ('inside `{...}` a value with `[...]` must be quoted, e.g. '
                '`{f: "laser[90]"}`, or written on a line of its own (`f: laser[90]`)')
    return None


class _Builder:
    """Converts composed ruamel nodes, counting expanded nodes so alias bombs stop early."""

    def __init__(self, file: str, text: str = "") -> None:
        self.file = file
        self.text = text
        self.count = 0
        self.stack: set[int] = set()
        self.rejoined: list[tuple[int, int]] = []

    def position(self, node: Node) -> SourcePosition:
        start, end = node.start_mark, node.end_mark
        length = end.column - start.column if end is not None and end.line == start.line else 1
        return SourcePosition(self.file, start.line + 1, start.column + 1,
                              length if length > 1 else 1)

    def fail(self, node: Node, code: str, message: str, hint: str | None = None) -> None:
        pos = self.position(node)
        raise _error(self.file, pos.line, pos.column, code, message, hint)

    def build(self, node: Node, depth: int) -> YNode:
        self.count += 1
        if self.count > MAX_NODES:
            self.fail(node, "E108", f"the document expands to more than {MAX_NODES} nodes",
                      "aliases (`*name`) are expanded; is this an alias bomb?")
        if depth > MAX_DEPTH:
            self.fail(node, "E108", f"the document is nested more than {MAX_DEPTH} levels deep")
        if isinstance(node, ScalarNode):
            return self.scalar(node, str(node.tag))
        if id(node) in self.stack:
            self.fail(node, "E108", "an alias refers to a node that contains it")
        self.stack.add(id(node))
        try:
            if isinstance(node, SequenceNode):
                items = self.rejoin_sequence(node.value) if node.flow_style else node.value
                return YSeq(self.position(node), [self.build(n, depth + 1) for n in items])
            if isinstance(node, MappingNode):
                return self.mapping(node, depth)
        finally:
            self.stack.discard(id(node))
        self.fail(node, "E101", "unsupported YAML node")
        raise AssertionError  # unreachable

    def mapping(self, node: MappingNode, depth: int) -> YMap:
        result = YMap(self.position(node))
        pairs = self.rejoin_mapping(node.value) if node.flow_style else node.value
        for key_node, value_node in pairs:
            # A node's tag is a property that formats ruamel's Tag anew on every access: read
            # once per key, it was the largest single cost of converting a large document.
            tag = str(key_node.tag)
            if tag == "tag:yaml.org,2002:merge":
                self.fail(key_node, "E101", "merge keys (`<<`) are not supported",
                          "write the keys out, or use a group")
            if not isinstance(key_node, ScalarNode):
                self.fail(key_node, "E103", "a key must be a plain name, not a collection")
            key = self.scalar(key_node, tag)
            name = key.text if not isinstance(key.value, str) else key.value
            if name in result.entries:
                first = result.entries[name][0].position
                self.fail(key_node, "E107", f"duplicate key `{name}`",
                          f"first defined at line {first.line}")
            result.entries[name] = (key, self.build(value_node, depth + 1))
        return result

    # In flow collections a comma ends a plain scalar, so `{v: clamp(x, -1, 1)}` arrives as
    # the value `clamp(x` and the keys `-1` and `1)`. Expressions are the language's main
    # content, so pieces with unbalanced parentheses are joined back from the source text.
    def rejoin_mapping(self, pairs: list) -> list:
        result = []
        k = 0
        while k < len(pairs):
            key, value = pairs[k]
            k += 1
            if _open_parens(value) > 0:
                depth = _open_parens(value)
                last = value
                while depth > 0 and k < len(pairs) and _is_bare_key(pairs[k]):
                    last = pairs[k][0]
                    depth += _open_parens(last)
                    k += 1
                value = self.joined(value, last)
            result.append((key, value))
        return result

    def rejoin_sequence(self, items: list) -> list:
        result = []
        k = 0
        while k < len(items):
            item = items[k]
            k += 1
            depth = _open_parens(item)
            if depth > 0:
                last = item
                while depth > 0 and k < len(items) and isinstance(items[k], ScalarNode):
                    last = items[k]
                    depth += _open_parens(last)
                    k += 1
                item = self.joined(item, last)
            result.append(item)
        return result

    def joined(self, first: ScalarNode, last: ScalarNode) -> ScalarNode:
        if first is last:
            return first
        text = self.text[first.start_mark.index:last.end_mark.index]
        self.rejoined.append((first.start_mark.index, last.end_mark.index))
        return ScalarNode("tag:yaml.org,2002:str", text, first.start_mark, last.end_mark)

    def scalar(self, node: ScalarNode, tag: str) -> YScalar:
        """The scalar `node`, whose tag (as text) is `tag`."""
        text = node.value
        quoted = node.style in ("'", '"')
        value: Any = text
        if not quoted and node.style not in ("|", ">"):
            value = _typed(tag, text)
        if isinstance(value, int) and not isinstance(value, bool):
            try:
                float(value)
            except OverflowError:
                self.fail(node, "E106", f"the number {text[:12]}… ({len(text)} characters) is "
                          "too large for a double", "numbers lie within ±1.8e308")
        return YScalar(self.position(node), value, text, quoted)


def _open_parens(node: Node) -> int:
    if not isinstance(node, ScalarNode) or node.style in ("'", '"', "|", ">"):
        return 0
    return node.value.count("(") - node.value.count(")")


def _is_bare_key(pair: tuple) -> bool:
    key, value = pair
    return (isinstance(key, ScalarNode) and isinstance(value, ScalarNode)
            and value.value == "" and str(value.tag).endswith(":null"))


def _typed(tag: str, text: str) -> Any:
    kind = tag.rsplit(":", 1)[-1]
    if kind == "null":
        return None
    if kind == "bool":
        return text.lower() in ("true", "yes", "on")
    if kind == "int":
        cleaned = text.replace("_", "")
        for base in (10, 0):
            try:
                return int(cleaned, base)
            except ValueError:
                continue
        return text
    if kind == "float":
        low = text.lower().replace("_", "")
        if low in (".inf", "+.inf"):
            return math.inf
        if low == "-.inf":
            return -math.inf
        if low == ".nan":
            return math.nan
        try:
            return float(low)
        except ValueError:
            return text
    return text
