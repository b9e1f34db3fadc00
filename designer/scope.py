"""What a network file declares, so references inside it can be resolved (one scope per file use).

A scope knows the file's inputs (bound to the enclosing network's values when the file is used
as a group), its params with their final values, its modules and behaviours with their output
ports and derived activities, and the qualified-name prefix of the group use.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable
from dataclasses import dataclass, field, replace

from ib2c.designer.diagnostics import Diagnostic, SourcePosition
from ib2c.designer.ir import RESERVED_PORTS, ParamIR, Ref, SignalKind
from ib2c.designer.language import RefSpec


@dataclass
class Declared:
    """A behaviour or module of the file: its kind, outputs with known units, derived names."""

    name: str
    kind: str  # "behaviour", "group", "sensing", "actuation"
    outputs: dict[str, str | None]
    derived: tuple[str, ...] = ()
    # Shapes of module outputs; None while a vector's length is not known yet (its module
    # is resolved later in the file).
    shapes: dict[str, tuple[int, ...] | None] = field(default_factory=dict)
    # Where an output's unit comes from: the expression that computes it, and the value it
    # computes (another behaviour's for a fused output).
    origins: dict[str, tuple[SourcePosition, str]] = field(default_factory=dict)
    # False when its outputs are unknown because its group file or skill is itself in error
    # (reported there): what it lacks then is no error of its own.
    known: bool = True


_SUBSCRIPT = re.compile(r"^(?P<base>[^\[]+)\[\s*(?P<first>[A-Za-z0-9_]*)\s*"
                        r"(?:(?P<colon>:)\s*(?P<last>[A-Za-z0-9_]*)\s*)?\]$")


@dataclass
class Scope:
    """Names visible inside one use of a network file."""

    file: str
    prefix: str  # "" at the root, "safety." inside the group use `safety`
    inputs: dict[str, Ref] = field(default_factory=dict)  # input name → what it reads
    input_units: dict[str, str | None] = field(default_factory=dict)
    params: dict[str, ParamIR] = field(default_factory=dict)
    declared: dict[str, Declared] = field(default_factory=dict)
    group_stimulation: Ref | None = None
    group_inhibition: tuple[Ref, ...] = ()
    diagnostics: list[Diagnostic] = field(default_factory=list)

    def qualified(self, name: str) -> str:
        """The qualified node name of a behaviour or module declared here."""
        return self.prefix + name

    def error(self, pos: SourcePosition, code: str, message: str, hint: str | None = None,
              related: tuple[tuple[str, int, int, str], ...] = ()) -> None:
        """Record an error (`related`: further positions as (file, line, column, text))."""
        self.diagnostics.append(pos.diagnostic(code, message, hint=hint, related=related))

    def declared_at(self, ref: Ref) -> SourcePosition | None:
        """Where the value `ref` reads gets its unit, else None.

        That is a network input's entry, or the expression of a behaviour output (for a fused
        value, a channel's).
        """
        if ref.kind is SignalKind.CONSTANT:
            return None
        if ref.node is not None:
            local = ref.node[len(self.prefix):] if ref.node.startswith(self.prefix) else None
            declared = self.declared.get(local) if local is not None else None
            origin = declared.origins.get(ref.port) if declared is not None else None
            return origin[0] if origin is not None else None
        bound = self.inputs.get(ref.port)
        return bound.pos if bound is not None else None

    def origin_name(self, ref: Ref) -> str:
        """The value computed at `declared_at(ref)`: `ref` itself, or a fused channel's."""
        local = ref.node[len(self.prefix):] if ref.node and ref.node.startswith(self.prefix) \
            else None
        declared = self.declared.get(local) if local is not None else None
        origin = declared.origins.get(ref.port) if declared is not None else None
        return origin[1] if origin is not None else ref.text

    def origin_note(self, ref: Ref, unit: str) -> str:
        """The note at `declared_at(ref)`: what is in [unit] there."""
        verb = "computed" if ref.node else "declared"
        return f"`{self.origin_name(ref)}` is {verb} in [{unit}] here"

    def unit_of(self, ref: Ref) -> str | None:
        """The unit of the referenced value when it is known."""
        if ref.kind in (SignalKind.ACTIVITY, SignalKind.DERIVED, SignalKind.TARGET_RATING,
                        SignalKind.ACTIVATION, SignalKind.ACTIVITY_INPUT):
            return "1"
        if ref.node is None or ref.kind is SignalKind.CONSTANT:
            return self.input_units.get(ref.port)
        local = ref.node[len(self.prefix):] if ref.node.startswith(self.prefix) else None
        declared = self.declared.get(local) if local is not None else None
        return declared.outputs.get(ref.port) if declared else None

    def resolve(self, spec: RefSpec, pos: SourcePosition, *, allow_group: bool = False,
                units: dict[str, str | None] | None = None) -> Ref | None:
        """Resolve a written reference; record a diagnostic and return None when it fails."""
        if spec.constant is not None:
            return Ref(None, "", SignalKind.CONSTANT, pos, repr(spec.constant),
                       constant=spec.constant)
        text = spec.source or ""
        match = _SUBSCRIPT.match(text)
        base = match.group("base").strip() if match else text
        ref = self._resolve_text(base, pos, allow_group)
        if ref is None:
            return None
        if match:
            ref = self.subscript(ref, match, pos, text)
            if ref is None:
                return None
        if spec.delay:
            if ref.shape:
                self.error(pos, "E213", f"`{text}` is a vector; a delayed reference reads one "
                           "element", hint=f"write `{{from: {text}[k], delay: 1}}` per element")
                return None
            ref = replace(ref, pos=pos, text=text, delay=1, init=spec.init)
        return ref

    def index_value(self, token: str, pos: SourcePosition, text: str) -> int | None:
        """The whole number an index token stands for: a literal or a fixed network param."""
        if token.isdigit():
            return int(token)
        param = self.params.get(token)
        if param is None:
            self.error(pos, "E214", f"index `{token}` in `{text}` is not a whole number or a "
                       "param", hint=suggest(token, list(self.params)))
            return None
        if param.range is not None or param.value != int(param.value) or param.value < 0:
            self.error(pos, "E214", f"index param `{token}` = {param.value:g} must be a whole "
                       "number fixed at build time (no `range`)")
            return None
        return int(param.value)

    def subscript(self, ref: Ref, match: re.Match, pos: SourcePosition, text: str
                  ) -> Ref | None:
        """Element or slice `match` of the vector `ref` reads."""
        if ref.shape == () and ref.kind is not SignalKind.CONSTANT and ref.index is None \
                and not self.vector_pending(ref):
            self.error(pos, "E213", f"`{match.group('base').strip()}` is a scalar and has no "
                       "elements", hint=f"write `{match.group('base').strip()}`")
            return None
        if not ref.shape:
            self.error(pos, "E213", f"the length of `{match.group('base').strip()}` is not "
                       "known here", hint="declare the module before the references to its "
                       "vector outputs")
            return None
        length = ref.shape[0]
        first_token, last_token = match.group("first"), match.group("last")
        if match.group("colon") is None:
            if not first_token:
                self.error(pos, "E214", f"`{text}`: write an index between the brackets")
                return None
            index = self.index_value(first_token, pos, text)
            if index is None:
                return None
            if index >= length:
                self.error(pos, "E214", f"index {index} is outside `{match.group('base')}`, "
                           f"which has {length} elements (0 … {length - 1})")
                return None
            return replace(ref.element(index), text=text)
        first = self.index_value(first_token, pos, text) if first_token else 0
        last = self.index_value(last_token, pos, text) if last_token else length
        if first is None or last is None:
            return None
        if not 0 <= first < last <= length:
            self.error(pos, "E214", f"slice [{first}:{last}] of `{match.group('base')}` is "
                       f"empty or outside its {length} elements")
            return None
        return replace(ref, text=text, shape=(last - first,), index=(ref.index or 0) + first)

    def vector_pending(self, ref: Ref) -> bool:
        """True for a module output whose length is not known yet."""
        declared = self.declared_of(ref)
        return declared is not None and declared.shapes.get(ref.port, ()) is None

    def declared_of(self, ref: Ref) -> Declared | None:
        """What declares the node `ref` reads, if it is declared in this file."""
        if ref.node is None or not ref.node.startswith(self.prefix):
            return None
        return self.declared.get(ref.node[len(self.prefix):])

    def _resolve_text(self, text: str, pos: SourcePosition, allow_group: bool) -> Ref | None:
        parts = text.split(".")
        head = parts[0]
        if text == "group":
            if not allow_group:
                self.error(pos, "E212", "`group` names the group's stimulation and may only be "
                           "used as `stimulation: group`")
                return None
            if self.group_stimulation is None:
                self.error(pos, "E212", "`stimulation: group` outside a group")
                return None
            return replace(self.group_stimulation, pos=pos, text=text)
        if len(parts) == 1:
            if head in self.inputs:
                return replace(self.inputs[head], pos=pos, text=text)
            declared = self.declared.get(head)
            if declared is not None and declared.kind in ("behaviour", "group"):
                return Ref(self.qualified(head), "activity", SignalKind.ACTIVITY, pos, text)
            if declared is not None:
                self.error(pos, "E212", f"module `{head}` has no activity; it is a {declared.kind}"
                           " module", hint=f"read one of its outputs, e.g. `{head}."
                           f"{next(iter(declared.outputs), 'OUTPUT')}`")
                return None
            if head in self.params:
                self.error(pos, "E212", f"`{head}` is a param; a reference names an input, a "
                           "behaviour or a behaviour's port")
                return None
            known = list(self.inputs) + [n for n, d in self.declared.items()
                                          if d.kind in ("behaviour", "group")]
            self.error(pos, "E201", f"unknown input or behaviour `{head}`",
                       hint=suggest(head, known))
            return None
        declared = self.declared.get(head)
        if declared is None:
            known = [n for n in self.declared] + list(self.inputs)
            self.error(pos, "E201", f"unknown behaviour or module `{head}`",
                       hint=suggest(head, known))
            return None
        node = self.qualified(head)
        if declared.kind in ("sensing", "actuation"):
            port = ".".join(parts[1:])
            if port not in declared.outputs:
                self.error(pos, "E203", f"module `{head}` has no output `{port}`",
                           hint=suggest(port, list(declared.outputs)))
                return None
            kind = SignalKind.SENSOR if declared.kind == "sensing" else SignalKind.ACTUATION
            return Ref(node, port, kind, pos, text, shape=declared.shapes.get(port) or ())
        if parts[1] == "derived":
            if len(parts) != 3 or parts[2] not in declared.derived:
                name = parts[2] if len(parts) > 2 else ""
                self.error(pos, "E211", f"behaviour `{head}` has no derived activity `{name}`",
                           hint=suggest(name, list(declared.derived)) or (
                               None if declared.derived else f"`{head}` declares no `derived:`"))
                return None
            return Ref(node, f"derived.{parts[2]}", SignalKind.DERIVED, pos, text)
        if len(parts) != 2:
            self.error(pos, "E203", f"`{text}` names no port of `{head}`",
                       hint="write B, B.OUTPUT, B.activity, B.target_rating or B.derived.NAME")
            return None
        port = parts[1]
        meta = {"activity": SignalKind.ACTIVITY, "target_rating": SignalKind.TARGET_RATING,
                "iota": SignalKind.ACTIVATION}
        if port in meta:
            return Ref(node, port, meta[port], pos, text)
        if port in declared.outputs:
            return Ref(node, port, SignalKind.CONTROL, pos, text)
        if not declared.known:
            return None
        self.error(pos, "E203", f"behaviour `{head}` has no output `{port}`",
                   hint=suggest(port, list(declared.outputs) + sorted(meta)))
        return None


def suggest(name: str, known: list[str]) -> str | None:
    """`did you mean `x`?` for the closest known name, or None."""
    close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
    return f"did you mean `{close[0]}`?" if close else None


def listed(names: Iterable[str]) -> str:
    """Names for a hint, each in backticks: `a`, `b` (none: `none`)."""
    return ", ".join(f"`{name}`" for name in names) or "none"


def reserved_output(name: str) -> bool:
    """Tell whether an output name collides with a meta port name."""
    return name in RESERVED_PORTS
