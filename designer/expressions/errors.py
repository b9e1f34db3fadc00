"""The one exception type of the expression language, with a position for carets."""

from __future__ import annotations

SYNTAX = "E110"
UNKNOWN_NAME = "E206"
TYPE_ERROR = "E207"
UNKNOWN_FUNCTION = "E209"


class ExpressionError(Exception):
    """A positioned problem in an expression's source text.

    Attributes:
        message: one line saying what is wrong.
        start: offset of the first offending character in the source.
        end: offset just past the last offending character (== start at end of text).
        code: stable diagnostic code: "E110" syntax, "E206" unknown name,
            "E207" type error, "E209" unknown function or wrong arity.
        hint: how to fix it, or None.

    Examples:
        >>> error = ExpressionError("unknown name 'bta'", 0, 3, "E206", "did you mean 'beta'?")
        >>> str(error), error.code, (error.start, error.end)
        ("unknown name 'bta'", 'E206', (0, 3))
    """

    def __init__(
        self, message: str, start: int, end: int, code: str = SYNTAX, hint: str | None = None
    ) -> None:
        super().__init__(message)
        self.message = message
        self.start = start
        self.end = end
        self.code = code
        self.hint = hint

    def __repr__(self) -> str:
        return (
            f"ExpressionError({self.message!r}, {self.start}, {self.end}, {self.code!r}, "
            f"{self.hint!r})"
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ExpressionError):
            return NotImplemented
        return (self.message, self.start, self.end, self.code, self.hint) == (
            other.message, other.start, other.end, other.code, other.hint)

    def __hash__(self) -> int:
        return hash((self.message, self.start, self.end, self.code))
