"""Values a network takes from its robot file: `robot.drive.track_width`, `robot.limits.…`.

The robot file is the one the network names (`robot:`), or the one a command names instead
(`ib2c sim --robot`). It is read once, when the first value is needed, and validated like any
robot file; a value's path walks the validated description, defaults included, so
`robot.limits.max_wheel_rate` has a value even where the file does not write one.

>>> from ib2c.designer.diagnostics import SourcePosition
>>> values = RobotValues("examples/robots/diff_explorer.yaml")
>>> at = SourcePosition("n.yaml", 3, 5)
>>> values.number("robot.drive.track_width", at), values.number("robot.sensors.laser.beams", at)
(0.3, 181.0)
>>> values.number("robot.drive.width", at) is None, values.diagnostics[0].code
(True, 'E215')
"""

from __future__ import annotations

import difflib
import re
from pathlib import Path
from typing import Any

from ib2c.designer.diagnostics import Diagnostic, DiagnosticError, SourcePosition

_ELEMENT = re.compile(r"^(?P<path>.*?)(\[(?P<index>[0-9]+)\])?$")


class RobotValues:
    """Looks up `robot.PATH` values in one robot description.

    Args:
        path: the robot file, or None when the network names none.
        shown: how diagnostics name the file (default: `path`).
        missing_reported: the file is known to be missing and this was reported.
    """

    def __init__(self, path: Path | str | None, shown: str | None = None,
                 missing_reported: bool = False) -> None:
        self.path = None if path is None else Path(path)
        self.shown = shown if shown is not None else (str(path) if path is not None else None)
        self.diagnostics: list[Diagnostic] = []
        self._tree: dict | None = None
        # A robot file already reported missing (E216) gives no values and no more diagnostics.
        self._failed = missing_reported

    def _load(self, pos: SourcePosition) -> dict | None:
        if self._tree is not None or self._failed:
            return self._tree
        from ib2c.designer.robot_description import load_robot

        if self.path is None:
            self._failed = True
            self.diagnostics.append(pos.diagnostic(
                "E215", "a `robot.` value needs a robot file, and the network names none",
                hint="add `robot: ROBOT.yaml` at the top of the network file"))
            return None
        try:
            robot = load_robot(self.path)
        except DiagnosticError as error:
            self._failed = True
            self.diagnostics.extend(error.diagnostics)
            self.diagnostics.append(pos.diagnostic(
                "E215", f"the robot file {self.shown} has errors (reported above)"))
            return None
        self._tree = robot.model_dump(mode="python", by_alias=True)
        return self._tree

    def value(self, text: str, pos: SourcePosition) -> float | list[float] | None:
        """The number or list of numbers at `robot.PATH`; None (and a diagnostic) if none."""
        tree = self._load(pos)
        if tree is None:
            return None
        match = _ELEMENT.match(text)
        assert match is not None
        parts = match.group("path").split(".")[1:]
        node: Any = tree
        walked = "robot"
        for part in parts:
            if not isinstance(node, dict) or part not in node:
                known = sorted(node) if isinstance(node, dict) else []
                close = difflib.get_close_matches(part, known, n=1)
                hint = (f"did you mean `{walked}.{close[0]}`?" if close else
                        f"`{walked}` has {', '.join(known)}" if known else None)
                self.diagnostics.append(pos.diagnostic(
                    "E215", f"`{text}`: the robot file {self.shown} has no `{walked}.{part}`",
                    hint=hint))
                return None
            node = node[part]
            walked += f".{part}"
        if match.group("index") is not None:
            index = int(match.group("index"))
            if not isinstance(node, list | tuple) or index >= len(node):
                self.diagnostics.append(pos.diagnostic(
                    "E215", f"`{text}`: `{walked}` has no element {index}"))
                return None
            node = node[index]
        if isinstance(node, bool) or not isinstance(node, int | float | list | tuple):
            self.diagnostics.append(pos.diagnostic(
                "E215", f"`{text}` is not a number in {self.shown} ({_describe(node)})"))
            return None
        if isinstance(node, list | tuple):
            if not node or any(isinstance(v, bool) or not isinstance(v, int | float)
                               for v in node):
                self.diagnostics.append(pos.diagnostic(
                    "E215", f"`{text}` is not a list of numbers in {self.shown}"))
                return None
            return [float(v) for v in node]
        return float(node)

    def number(self, text: str, pos: SourcePosition) -> float | None:
        """The number at `robot.PATH`; None (and a diagnostic) when it is not one number."""
        value = self.value(text, pos)
        if isinstance(value, list):
            self.diagnostics.append(pos.diagnostic(
                "E215", f"`{text}` is a list of {len(value)} numbers, not one",
                hint=f"pick one with `{text}[0]`"))
            return None
        return value


def _describe(node: Any) -> str:
    if isinstance(node, dict):
        return "a mapping of " + ", ".join(sorted(node))
    if node is None:
        return "not set"
    return f"{type(node).__name__} {node!r}"
