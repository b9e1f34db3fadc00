"""Recursive-descent (precedence-climbing) parser from text to the expression tree.

Precedence, loosest first, as in Python: `or`, `and`, `not`, comparisons (which do not
chain), `+ -`, `* /`, unary `- +`, `**` (right-associative, and binding tighter than a unary
minus on its left: `-x**2` is `-(x**2)`). Both the syntactic nesting and the depth of the
resulting tree are limited, so neither parsing nor any later recursive walk can exhaust the
interpreter's stack.
"""

from __future__ import annotations

import difflib
import functools

from ib2c.designer.expressions.ast import (
    COMPARISON_OPERATORS,
    Binary,
    Call,
    Compare,
    Expr,
    Logic,
    Name,
    Number,
    Reduce,
    Subscript,
    Unary,
)
from ib2c.designer.expressions.errors import SYNTAX, UNKNOWN_FUNCTION, ExpressionError
from ib2c.designer.expressions.functions import CONSTANTS, FUNCTIONS, REDUCTIONS
from ib2c.designer.expressions.lexer import Token, tokenize

MAX_DEPTH = 64

_OR, _AND, _NOT, _COMPARE, _SUM, _PRODUCT, _UNARY, _POWER = range(1, 9)
_BINARY_PRECEDENCE = {
    "or": _OR, "and": _AND,
    **{op: _COMPARE for op in COMPARISON_OPERATORS},
    "+": _SUM, "-": _SUM, "*": _PRODUCT, "/": _PRODUCT, "**": _POWER,
}


def parse(text: str) -> Expr:
    """Parse one expression.

    Args:
        text: expression source (at most 4096 characters).

    Returns:
        The tree, with unresolved names (`symbol` None).

    Raises:
        ExpressionError: for the first problem in the text (code E110 for syntax, E209 for an
            unknown function or a wrong number of arguments).

    Examples:
        >>> parse("-x**2") == Unary("-", Binary("**", Name("x"), Number(2.0)))
        True
        >>> parse("a < b < c")
        Traceback (most recent call last):
        ...
        ib2c.designer.expressions.errors.ExpressionError: comparisons do not chain
    """
    return _parsed(text)


@functools.lru_cache(maxsize=8192)
def _parsed(text: str) -> Expr:
    # Trees are immutable and their offsets count from the start of the text, so one tree
    # serves every field of that text: a generated network of 2000 behaviours writes 4916
    # expressions in 2307 texts. An error is raised again each time (errors are not kept).
    return _Parser(text).parse_all()


class _Parser:
    def __init__(self, text: str) -> None:
        self.text = text
        self.tokens = tokenize(text)
        self.index = 0
        self.nesting = 0

    # -- token access ---------------------------------------------------------------------

    def peek(self) -> Token:
        token = self.tokens[self.index]
        if token.kind == "error":
            raise ExpressionError(token.text, token.start, token.end, token.code, token.hint)
        return token

    def advance(self) -> Token:
        token = self.tokens[self.index]  # peek's check, inlined: the parser's busiest call
        if token.kind == "error":
            raise ExpressionError(token.text, token.start, token.end, token.code, token.hint)
        self.index += 1
        return token

    def is_op(self, token: Token, *texts: str) -> bool:
        return token.kind == "op" and token.text in texts

    def expect(self, text: str, context: str) -> Token:
        token = self.peek()
        if not self.is_op(token, text):
            raise self.unexpected(token, f"expected '{text}' {context}")
        return self.advance()

    def unexpected(self, token: Token, expected: str) -> ExpressionError:
        found = "the end of the expression" if token.kind == "end" else f"'{token.text}'"
        hint = None
        if token.kind in ("name", "number"):
            hint = "is an operator missing?"
        elif self.is_op(token, "("):
            hint = "only the built-in functions can be called"
        elif self.is_op(token, ":"):
            hint = "use select(cond, a, b) for choices; ':' only separates the bounds of a " \
                   "slice v[i:j]"
        elif self.is_op(token, "["):
            hint = "only a vector name can be subscripted: v[k]"
        return ExpressionError(f"{expected}, found {found}", token.start, token.end, SYNTAX,
                               hint)

    def enter(self, token: Token) -> None:
        self.nesting += 1
        if self.nesting > MAX_DEPTH:
            raise ExpressionError(f"expression nested more than {MAX_DEPTH} levels deep",
                                  token.start, token.end, SYNTAX, "simplify the expression")

    def node(self, node: Expr, depth: int) -> tuple[Expr, int]:
        if depth > MAX_DEPTH:
            raise ExpressionError(f"expression nested more than {MAX_DEPTH} levels deep",
                                  node.start, node.end, SYNTAX,
                                  "split long sums or products with intermediate values")
        return node, depth

    # -- grammar --------------------------------------------------------------------------

    def parse_all(self) -> Expr:
        if self.peek().kind == "end":
            raise ExpressionError("empty expression", 0, len(self.text), SYNTAX)
        expr, _ = self.parse_expression(_OR)
        token = self.peek()
        if token.kind != "end":
            if self.is_op(token, ")"):
                raise ExpressionError("unbalanced ')'", token.start, token.end, SYNTAX)
            raise self.unexpected(token, "expected an operator or the end of the expression")
        return expr

    def parse_expression(self, min_precedence: int) -> tuple[Expr, int]:
        left, depth = self.parse_prefix(min_precedence)
        while True:
            token = self.peek()
            precedence = _BINARY_PRECEDENCE.get(token.text) if token.kind == "op" else None
            if precedence is None or precedence < min_precedence:
                return left, depth
            self.advance()
            if precedence == _POWER:
                self.enter(token)
                right, right_depth = self.parse_expression(_UNARY)
                self.nesting -= 1
            else:
                right, right_depth = self.parse_expression(precedence + 1)
            span = {"start": left.start, "end": right.end}
            if precedence in (_OR, _AND):
                node: Expr = Logic(token.text, left, right, **span)
            elif precedence == _COMPARE:
                node = Compare(token.text, left, right, **span)
                following = self.peek()
                if self.is_op(following, *COMPARISON_OPERATORS):
                    raise ExpressionError(
                        "comparisons do not chain", left.start, following.end, SYNTAX,
                        f"write '... {token.text} b and b {following.text} ...' with 'and'")
            else:
                node = Binary(token.text, left, right, **span)
            left, depth = self.node(node, 1 + max(depth, right_depth))

    def parse_prefix(self, min_precedence: int) -> tuple[Expr, int]:
        token = self.peek()
        if self.is_op(token, "not"):
            if min_precedence > _NOT:
                raise ExpressionError("'not' needs parentheses here", token.start, token.end,
                                      SYNTAX, "write '(not ...)'")
            return self.parse_unary(token, _NOT)
        if self.is_op(token, "-", "+"):
            return self.parse_unary(token, _UNARY)
        return self.parse_atom()

    def parse_unary(self, token: Token, operand_precedence: int) -> tuple[Expr, int]:
        self.advance()
        self.enter(token)
        operand, depth = self.parse_expression(operand_precedence)
        self.nesting -= 1
        return self.node(Unary(token.text, operand, start=token.start, end=operand.end),
                         depth + 1)

    def parse_atom(self) -> tuple[Expr, int]:
        token = self.peek()
        if token.kind == "number":
            self.advance()
            return Number(token.value, start=token.start, end=token.end), 1
        if token.kind == "name":
            return self.parse_name()
        if self.is_op(token, "("):
            self.advance()
            self.enter(token)
            expr, depth = self.parse_expression(_OR)
            self.expect(")", f"to close the '(' at offset {token.start}")
            self.nesting -= 1
            return expr, depth
        raise self.unexpected(token, "expected a number, a name or '('")

    def parse_name(self) -> tuple[Expr, int]:
        token = self.advance()
        called = self.is_op(self.peek(), "(")
        if token.text in CONSTANTS:
            if called:
                raise ExpressionError(f"'{token.text}' is a constant, not a function",
                                      token.start, token.end, UNKNOWN_FUNCTION)
            return Number(CONSTANTS[token.text], start=token.start, end=token.end), 1
        if not called:
            if token.text in FUNCTIONS:
                spec = FUNCTIONS[token.text]
                raise ExpressionError(f"'{token.text}' is a function", token.start, token.end,
                                      UNKNOWN_FUNCTION, f"call it as {spec.signature()}")
            if token.text in REDUCTIONS:
                raise ExpressionError(f"'{token.text}' is a function", token.start, token.end,
                                      UNKNOWN_FUNCTION, f"call it as {token.text}(v[i:j])")
            name = Name(token.text, start=token.start, end=token.end)
            if self.is_op(self.peek(), "["):
                return self.parse_subscript(name), 1
            return name, 1
        if token.text in REDUCTIONS:
            return self.parse_reduction(token), 1
        if token.text not in FUNCTIONS:
            known = [*FUNCTIONS, *REDUCTIONS]
            close = difflib.get_close_matches(token.text, known, n=1)
            hint = f"did you mean '{close[0]}'?" if close else (
                "the functions are " + ", ".join(known))
            raise ExpressionError(f"unknown function '{token.text}'", token.start, token.end,
                                  UNKNOWN_FUNCTION, hint)
        return self.parse_call(token)

    def parse_bound(self) -> Number | Name | None:
        """A subscript bound: a whole-number literal or a name; None when omitted."""
        token = self.peek()
        if self.is_op(token, "]", ":"):
            return None
        if token.kind == "number":
            self.advance()
            if not token.text.isdigit():
                raise ExpressionError(f"index '{token.text}' is not a whole number",
                                      token.start, token.end, "E214",
                                      "indices count elements from 0: v[0], v[1], ...")
            return Number(token.value, start=token.start, end=token.end)
        if token.kind == "name" and token.text not in FUNCTIONS and \
                token.text not in CONSTANTS:
            self.advance()
            return Name(token.text, start=token.start, end=token.end)
        raise self.unexpected(token, "expected an index (a whole number or a param name)")

    def parse_subscript(self, name: Name) -> Subscript:
        """`name[k]`, `name[i:j]`, `name[:j]`, `name[i:]` after the name."""
        opening = self.advance()
        first = self.parse_bound()
        is_slice = False
        last = None
        if self.is_op(self.peek(), ":"):
            self.advance()
            is_slice = True
            last = self.parse_bound()
        elif first is None:
            raise ExpressionError("write an index between the brackets", opening.start,
                                  opening.end + 1, "E214")
        closing = self.expect("]", f"to close the '[' at offset {opening.start}")
        return Subscript(name, first, last, is_slice, start=name.start, end=closing.end)

    def parse_reduction(self, name: Token) -> Reduce:
        """`min_of(v)`, `max_of(v[i:j])`, `mean_of(...)`: one vector name or slice."""
        self.advance()
        token = self.peek()
        if token.kind != "name":
            raise ExpressionError(f"{name.text} takes a vector: {name.text}(v) or "
                                  f"{name.text}(v[i:j])", token.start, token.end,
                                  UNKNOWN_FUNCTION)
        self.advance()
        operand: Name | Subscript = Name(token.text, start=token.start, end=token.end)
        if self.is_op(self.peek(), "["):
            operand = self.parse_subscript(operand)
        closing = self.expect(")", f"after the vector of {name.text}")
        return Reduce(name.text, operand, start=name.start, end=closing.end)

    def parse_call(self, name: Token) -> tuple[Expr, int]:
        spec = FUNCTIONS[name.text]
        opening = self.advance()
        self.enter(opening)
        args: list[Expr] = []
        depth = 0
        if not self.is_op(self.peek(), ")"):
            while True:
                arg, arg_depth = self.parse_expression(_OR)
                args.append(arg)
                depth = max(depth, arg_depth)
                token = self.peek()
                if self.is_op(token, ","):
                    self.advance()
                    continue
                if self.is_op(token, ")"):
                    break
                raise self.unexpected(token, f"expected ',' or ')' in the call of {name.text}")
        closing = self.advance()
        self.nesting -= 1
        if not spec.accepts(len(args)):
            raise ExpressionError(
                f"{name.text} takes {spec.arity_text()}, got {len(args)}",
                name.start, closing.end, UNKNOWN_FUNCTION, f"write {spec.signature()}")
        return self.node(Call(name.text, tuple(args), start=name.start, end=closing.end),
                         depth + 1)
