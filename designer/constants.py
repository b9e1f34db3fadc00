"""Param values computed when the network is built: numbers and robot-file values combined.

A param value (or a vector length) written as text is an expression of the language over
numbers, `pi` and robot-file values `robot.PATH` (`ib2c.designer.robot_values`), evaluated once
when the network is built with the language's own IEEE-754 functions — so a laser's first beam
can be written `-robot.sensors.laser.field_of_view / 2` and its spacing
`robot.sensors.laser.field_of_view / (robot.sensors.laser.beams - 1)`, and the network follows
its robot file. A value that is one robot path may be a list (for a skill's vector param).

>>> from ib2c.designer.diagnostics import SourcePosition
>>> from ib2c.designer.robot_values import RobotValues
>>> values = RobotValues("examples/robots/diff_explorer.yaml")
>>> at = SourcePosition("n.yaml", 1, 1)
>>> evaluate("robot.body.radius / 2", at, values), evaluate("2 * pi", at, values) > 6
(0.09, True)
>>> evaluate("robot.drive.width / 2", at, values), values.diagnostics[-1].code
(None, 'E215')
"""

from __future__ import annotations

import re

from ib2c.designer.diagnostics import SourcePosition
from ib2c.designer.expressions import ExpressionError, Symbol, Type, parse, resolve, typecheck
from ib2c.designer.expressions.evaluate import compile_expression
from ib2c.designer.robot_values import RobotValues

ROBOT_PATH = re.compile(r"\brobot(?:\.[A-Za-z_][A-Za-z0-9_]*)+(?:\[[0-9]+\])?")
_PLACEHOLDER = "robot_value_{}"


def evaluate(text: str, pos: SourcePosition, robot: RobotValues
             ) -> float | list[float] | None:
    """The value of a build-time expression; None (with diagnostics in `robot`) on a problem."""
    text = text.strip()
    if ROBOT_PATH.fullmatch(text):
        return robot.value(text, pos)
    paths: list[str] = []

    def placeholder(match: re.Match) -> str:
        paths.append(match.group())
        return _PLACEHOLDER.format(len(paths) - 1)

    try:
        tree = parse(ROBOT_PATH.sub(placeholder, text))
    except ExpressionError as error:
        robot.diagnostics.append(pos.diagnostic(error.code, f"`{text}`: {error.message}",
                                                hint=error.hint))
        return None
    names = {_PLACEHOLDER.format(k): Symbol("param", path) for k, path in enumerate(paths)}
    tree, errors = resolve(tree, names.get, known_names=sorted(names))
    kind, type_errors = typecheck(tree, expected=Type.REAL)
    for problem in errors + type_errors:
        hint = problem.hint
        if problem.code == "E206":
            hint = ("a param value computed at build time reads numbers and `robot.PATH` "
                    "values, not other params or inputs: write the number")
        robot.diagnostics.append(pos.diagnostic(problem.code, f"`{text}`: {problem.message}",
                                                hint=hint))
    if errors or type_errors or kind is not Type.REAL:
        return None
    values: list[float] = []
    for path in paths:
        value = robot.number(path, pos)
        if value is None:
            return None
        values.append(value)
    slots = {Symbol("param", path): k for k, path in enumerate(paths)}
    return float(compile_expression(tree, slots.__getitem__)(values))
