"""Diagnostics: what the designer reports, with stable codes and source positions.

Codes (spec §4): `E1xx` YAML syntax and schema, `E2xx` references and types, `E3xx` structure,
`P1xx`–`P6xx` the principles, `W4xx` design warnings. Every code the product emits is listed
in `CODES` with its title, so documentation and SARIF rules come from one table.

>>> d = Diagnostic("E301", Severity.ERROR, "net.yaml", 13, 27, "algebraic loop: a → b → a")
>>> d.location
'net.yaml:13:27'
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum


class Severity(StrEnum):
    """How bad a diagnostic is; only errors make `ib2c check` fail."""

    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


CODES: dict[str, str] = {
    "E100": "file cannot be read (missing, too large, not UTF-8, or empty)",
    "E101": "YAML syntax error",
    "E102": "unknown key",
    "E103": "wrong type",
    "E104": "missing key",
    "E105": "unsupported format version",
    "E106": "invalid value",
    "E107": "duplicate key",
    "E108": "document too complex (alias expansion or nesting)",
    "E109": "expression with commas inside a flow collection (not plain YAML)",
    "E110": "expression syntax error",
    "E201": "unknown behaviour",
    "E202": "unknown network input",
    "E203": "unknown output of a behaviour or module",
    "E204": "unknown skill",
    "E205": "unknown param",
    "E206": "unknown name in an expression",
    "E207": "type mismatch",
    "E208": "unit mismatch",
    "E209": "unknown function or wrong number of arguments",
    "E210": "duplicate or conflicting name",
    "E211": "unknown derived activity",
    "E212": "reference of the wrong kind",
    "E213": "shape mismatch: a vector where a scalar belongs, or lengths that disagree",
    "E214": "index not a whole number, or outside its vector",
    "E215": "robot-file value missing, not a number, or no robot file named",
    "E216": "robot file cannot be read",
    "E217": "unknown unit",
    "E301": "algebraic loop",
    "E302": "fusion channel lacks a fused output",
    "E303": "group file cannot be loaded",
    "E304": "group includes itself",
    "E305": "group characteristic invalid",
    "E306": "fusion behaviour malformed",
    "P100": "principle 1 proved (activity limitation and meta ranges)",
    "P101": "principle 1 refuted: activity can exceed the activation",
    "P102": "principle 1 refuted: a derived activity can exceed the activity",
    "P103": "a meta signal (activity, target rating, derived activity) can leave [0, 1]",
    "P109": "principle 1 not decided",
    "P200": "principle 2 proved (goal-state activity)",
    "P201": "principle 2 refuted: the activity changes in the goal state",
    "P209": "principle 2 not decided",
    "P300": "principle 3 proved (target-rating independence)",
    "P301": "principle 3 refuted: the target rating depends on the activation",
    "P309": "principle 3 not decided",
    "P400": "principle 4 proved (fusion neutrality)",
    "P401": "principle 4 refuted: a fusion injects or removes activity or satisfaction",
    "P409": "principle 4 not decided",
    "P501": "principle 5 refuted: stimulation from something other than an activity",
    "P502": "principle 5 refuted: inhibition from something other than an activity",
    "P601": "a control value is read without its source's activity",
    "P602": "a control value leaves the network without activity and target rating",
    "W401": "activity-flow cycle (oscillation risk)",
    "W402": "behaviour can never be active",
    "W403": "behaviour always fully inhibited",
    "W404": "unused output",
    "W405": "network output can be left with no active behaviour",
    "W406": "actuator output does not pass through a fusion behaviour",
    "W407": "fusion behaviour with one channel",
    "W409": "activity-flow question left undecided by the solver's resource limit",
    "W410": "division by zero possible over the declared ranges",
    "W411": "square root of a negative possible over the declared ranges",
    "W412": "logarithm of a non-positive number possible over the declared ranges",
    "W413": "power without a real value possible over the declared ranges",
    "W414": "a network output is sensor data, not a behaviour's control value",
}


@dataclass(frozen=True)
class Counterexample:
    """Concrete values that refute a principle: the inputs, params and ι, and what they give."""

    assignment: tuple[tuple[str, float], ...]
    results: tuple[tuple[str, float], ...] = ()

    def describe(self) -> str:
        """One line such as `go=0.2, d=5 gives activity=0.5, iota=0.2`."""
        given = ", ".join(f"{k}={v:.9g}" for k, v in self.assignment)
        gives = ", ".join(f"{k}={v:.9g}" for k, v in self.results)
        return f"{given} gives {gives}" if gives else given


@dataclass(frozen=True)
class Diagnostic:
    """One finding of the designer, attached to a YAML node.

    Attributes:
        code: stable code, e.g. `E301`.
        severity: error, warning or note.
        file: path of the YAML file as given by the user (or resolved for group files).
        line: 1-based line of the node.
        column: 1-based column of the node.
        message: one line.
        hint: what to do about it, or None.
        length: how many characters the caret underlines (at least 1).
        counterexample: for refuted principles, the values that refute it.
        related: further positions (e.g. the other edges of a cycle) as (file, line, column, text).
    """

    code: str
    severity: Severity
    file: str
    line: int
    column: int
    message: str
    hint: str | None = None
    length: int = 1
    counterexample: Counterexample | None = None
    related: tuple[tuple[str, int, int, str], ...] = field(default=())

    @property
    def location(self) -> str:
        """`file:line:column`."""
        return f"{self.file}:{self.line}:{self.column}"

    @property
    def is_error(self) -> bool:
        """True for errors."""
        return self.severity is Severity.ERROR

    def sort_key(self) -> tuple:
        """Order by file, position, then code, so output is stable."""
        return (self.file, self.line, self.column, self.code, self.message)

    def to_json(self) -> dict:
        """The object printed by `--format json` (spec §4), plus optional extras."""
        out: dict = {
            "code": self.code,
            "severity": self.severity.value,
            "file": self.file,
            "line": self.line,
            "column": self.column,
            "message": self.message,
            "hint": self.hint,
        }
        if self.counterexample is not None:
            out["counterexample"] = {
                "values": dict(self.counterexample.assignment),
                "results": dict(self.counterexample.results),
            }
        return out


@dataclass(frozen=True)
class SourcePosition:
    """Where a YAML node starts: file, 1-based line and column, and its text length."""

    file: str
    line: int
    column: int
    length: int = 1

    def shifted(self, offset: int, length: int = 1) -> SourcePosition:
        """The position `offset` characters further on the same line (inside an expression)."""
        return SourcePosition(self.file, self.line, self.column + offset, max(1, length))

    def diagnostic(self, code: str, message: str, *, hint: str | None = None,
                   severity: Severity = Severity.ERROR, **extra) -> Diagnostic:
        """A diagnostic at this position."""
        return Diagnostic(code, severity, self.file, self.line, self.column, message, hint,
                          self.length, **extra)


class DiagnosticError(Exception):
    """Raised when a stage cannot go on; carries every diagnostic found so far."""

    def __init__(self, diagnostics: list[Diagnostic]) -> None:
        super().__init__("; ".join(f"{d.location}: {d.message}" for d in diagnostics))
        self.diagnostics = diagnostics
