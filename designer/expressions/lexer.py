"""Split expression text into tokens; a problem becomes an error token at its position.

The lexer does not raise: it ends the token list with an "error" token, and the parser raises
when it reaches it. So the first problem in reading order is the one reported, whether it is
lexical (`$`) or syntactic (`a + )`).
"""

from __future__ import annotations

import keyword
import re
from typing import NamedTuple

from ib2c.designer.expressions.errors import SYNTAX

MAX_SOURCE_LENGTH = 4096

# ASCII only: Python's str.isidentifier and \d would accept letters and digits of any script.
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_NUMBER = re.compile(r"(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_WORD_CHARACTERS = re.compile(r"[A-Za-z0-9_.]")
_OPERATORS = ("**", "<=", ">=", "==", "!=", "+", "-", "*", "/", "<", ">", "(", ")", ",", "[",
              "]", ":")
_WORD_OPERATORS = frozenset({"and", "or", "not"})
_WHITESPACE = " \t\r\n"
# The common tokens in one match after any whitespace: a number, a name or an operator (the
# two-character ones first, as in _OPERATORS). Its first characters decide the kind as
# `_lex_at` does; a match that needs a closer look (a number running into a word character,
# `inf`, a reserved word, a name before a '.') goes to `_lex_at`, which alone makes errors.
_TOKEN = re.compile(
    r"[" + re.escape(_WHITESPACE) + r"]*(?:(?P<number>" + _NUMBER.pattern + r")"
    r"|(?P<name>" + _NAME.pattern + r")"
    r"|(?P<op>" + "|".join(re.escape(operator) for operator in _OPERATORS) + r"))?")
_NUMBER_FOLLOWERS = frozenset("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.")

# Characters and digraphs people write from other languages, with what to write instead.
_FOREIGN = {
    "&&": ("'&&' is not an operator", "use 'and'"),
    "||": ("'||' is not an operator", "use 'or'"),
    "=": ("assignment ('=') is not allowed in an expression", "use '==' to compare"),
    "!": ("'!' is not an operator", "use 'not' for negation or '!=' to compare"),
    "&": ("'&' is not an operator", "use 'and'"),
    "|": ("'|' is not an operator", "use 'or'"),
    "^": ("'^' is not an operator", "use '**' for powers"),
    "%": ("'%' is not an operator", "use wrap_angle(x) for angles or floor for remainders"),
    "'": ("strings are not part of the expression language", None),
    '"': ("strings are not part of the expression language", None),
    "?": ("'?' is not part of the expression language", "use select(cond, a, b) for choices"),
    ";": ("';' is not part of the expression language", "write one expression"),
}


class Token(NamedTuple):
    """One token.

    Attributes:
        kind: "number", "name", "op" (symbols and and/or/not), "end" or "error".
        text: the source text of the token (the message for "error" tokens).
        start: offset of the first character.
        end: offset just past the last character.
        value: the literal's value for "number" tokens.
        hint: how to fix it, for "error" tokens.
        code: diagnostic code for "error" tokens.

    A named tuple rather than a frozen dataclass: tokens are made by the ten thousand, and a
    frozen dataclass's constructor costs three times as much.
    """

    kind: str
    text: str
    start: int
    end: int
    value: float = 0.0
    hint: str | None = None
    code: str = SYNTAX


def _error(message: str, start: int, end: int, hint: str | None = None) -> Token:
    return Token("error", message, start, end, hint=hint)


def _lex_number(text: str, position: int) -> Token:
    match = _NUMBER.match(text, position)
    assert match is not None
    end = match.end()
    literal = match.group()
    if end < len(text) and _WORD_CHARACTERS.match(text, end):
        tail = re.compile(r"[A-Za-z0-9_.]*").match(text, end)
        assert tail is not None
        bad = text[position:tail.end()]
        hint = None
        name = _NAME.match(text, end)
        if name is not None and not re.fullmatch(r"[eE][+-]?", name.group()):
            hint = f"write '{literal} * {name.group()}' to multiply"
        return _error(f"malformed number '{bad}'", position, tail.end(), hint)
    value = float(literal)
    if value == float("inf"):
        return _error(f"number '{literal}' is too large for a double", position, end)
    return Token("number", literal, position, end, value=value)


def _lex_name(text: str, position: int) -> Token:
    match = _NAME.match(text, position)
    assert match is not None
    word = match.group()
    end = match.end()
    if word in _WORD_OPERATORS:
        return Token("op", word, position, end)
    if keyword.iskeyword(word):
        return _error(f"'{word}' is a reserved word and cannot be used here", position, end)
    if word.startswith("__"):
        return _error(f"names starting with '__' are not allowed ('{word}')", position, end)
    if end < len(text) and text[end] == "." and not _NUMBER.match(text, end + 1):
        return _error("attribute access ('.') is not part of the expression language",
                      end, end + 1,
                      "refer to other behaviours' values through the behaviour's inputs")
    return Token("name", word, position, end)


def tokenize(text: str) -> list[Token]:
    """Split `text` into tokens ending with an "end" token, or an "error" token at a problem.

    Args:
        text: expression source.

    Returns:
        The tokens in order; the last is of kind "end" or "error".

    Examples:
        >>> [t.text for t in tokenize("a**2 <= .5e1")]
        ['a', '**', '2', '<=', '.5e1', '']
        >>> tokenize("a $ b")[-1].text
        "unexpected character '$'"
    """
    if len(text) > MAX_SOURCE_LENGTH:
        return [_error(f"expression longer than {MAX_SOURCE_LENGTH} characters",
                       MAX_SOURCE_LENGTH, len(text))]
    tokens: list[Token] = []
    position = 0
    length = len(text)
    match_token = _TOKEN.match
    while True:
        match = match_token(text, position)
        assert match is not None  # every part of the pattern may be empty
        kind = match.lastgroup
        start = match.start(kind) if kind is not None else match.end()
        end = match.end()
        token: Token | None = None
        if kind == "name":
            word = match.group(kind)
            if word in _WORD_OPERATORS:
                token = Token("op", word, start, end)
            elif not (keyword.iskeyword(word) or word.startswith("__")
                      or end < length and text[end] == "."):
                token = Token("name", word, start, end)
        elif kind == "number":
            if end >= length or text[end] not in _NUMBER_FOLLOWERS:
                literal = match.group(kind)
                value = float(literal)
                if value != float("inf"):
                    token = Token("number", literal, start, end, value=value)
        elif kind == "op":
            token = Token("op", match.group(kind), start, end)
        elif start >= length:
            tokens.append(Token("end", "", length, length))
            return tokens
        if token is None:
            token = _lex_at(text, start)
            if token.kind == "error":
                tokens.append(token)
                return tokens
        tokens.append(token)
        position = token.end


def _lex_at(text: str, position: int) -> Token:
    """The token or error at `position`, a character that is not whitespace."""
    character = text[position]
    if character.isascii() and (character.isdigit() or character == "."
                                and _NUMBER.match(text, position)):
        return _lex_number(text, position)
    if character.isascii() and (character.isalpha() or character == "_"):
        return _lex_name(text, position)
    return _lex_symbol(text, position)


def _lex_symbol(text: str, position: int) -> Token:
    pair = text[position:position + 2]
    if len(pair) == 2 and pair in _FOREIGN:
        message, hint = _FOREIGN[pair]
        return _error(message, position, position + 2, hint)
    for operator in _OPERATORS:
        if text.startswith(operator, position):
            return Token("op", operator, position, position + len(operator))
    character = text[position]
    if character in _FOREIGN:
        message, hint = _FOREIGN[character]
        return _error(message, position, position + 1, hint)
    if character == ".":
        return _error("'.' is not part of the expression language", position, position + 1)
    if character.isprintable() and not character.isspace():
        shown = repr(character)[1:-1] if character.isascii() else character
        return _error(f"unexpected character '{shown}'", position, position + 1)
    return _error(f"unexpected character U+{ord(character):04X}", position, position + 1)
