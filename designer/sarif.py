"""SARIF 2.1.0 output, so CI systems annotate the YAML lines (`ib2c check --format sarif`).

One run, one rule per code that occurs (titles from `CODES`), one result per diagnostic with
its level, message, physical location (1-based line and column, the caret's length), related
locations, and the counterexample as a property.

>>> from ib2c.designer.diagnostics import Diagnostic, Severity
>>> log = sarif([Diagnostic("P101", Severity.ERROR, "n.yaml", 17, 15, "a > iota")])
>>> result = log["runs"][0]["results"][0]
>>> result["ruleId"], result["level"], result["locations"][0]["physicalLocation"]["region"]
('P101', 'error', {'startLine': 17, 'startColumn': 15, 'endColumn': 16})
"""

from __future__ import annotations

from collections.abc import Sequence

from ib2c import __version__
from ib2c.designer.diagnostics import CODES, Diagnostic, Severity

SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"
_LEVELS = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.NOTE: "note"}


def _location(file: str, line: int, column: int, length: int = 1) -> dict:
    return {"physicalLocation": {
        "artifactLocation": {"uri": file.replace("\\", "/")},
        "region": {"startLine": max(1, line), "startColumn": max(1, column),
                   "endColumn": max(1, column) + max(1, length)}}}


def sarif(diagnostics: Sequence[Diagnostic]) -> dict:
    """The SARIF log of the diagnostics, as a JSON-ready dict."""
    codes = sorted({d.code for d in diagnostics})
    index = {code: k for k, code in enumerate(codes)}
    rules = [{"id": code, "name": code,
              "shortDescription": {"text": CODES.get(code, code)},
              "defaultConfiguration": {"level": "error" if code[0] in "EP" else "warning"}}
             for code in codes]
    results = []
    for d in diagnostics:
        text = d.message + (f" (hint: {d.hint})" if d.hint else "")
        result: dict = {
            "ruleId": d.code, "ruleIndex": index[d.code], "level": _LEVELS[d.severity],
            "message": {"text": text},
            "locations": [_location(d.file, d.line, d.column, d.length)],
        }
        if d.related:
            result["relatedLocations"] = [
                {**_location(file, line, column), "id": k, "message": {"text": note}}
                for k, (file, line, column, note) in enumerate(d.related)]
        if d.counterexample is not None:
            result["properties"] = {"counterexample": {
                "values": dict(d.counterexample.assignment),
                "results": dict(d.counterexample.results),
                "text": d.counterexample.describe()}}
        results.append(result)
    return {
        "$schema": SCHEMA,
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {"name": "ib2c", "version": __version__, "rules": rules}},
            "columnKind": "unicodeCodePoints",
            "results": results,
        }],
    }
