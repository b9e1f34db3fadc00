r"""The one way text from a network reaches generated code: as a literal the target reads back.

A network's docs and the names of its files are free text; a generated file holds them only
inside string literals, escaped so that the target language's own lexer reads the exact text
back — never in a comment, never as code. Everything else that appears in generated code
comes from names the language has validated as identifiers (`designer.language.IDENTIFIER`)
and the keys built from them (`stop.activity`, `laser[3]`), which `comment_safe` checks once
more before they are written into a comment.

>>> import ast
>>> hostile = 'say ' + '"' * 3 + 'hi \\N{x} \x00 \r\n ü'
>>> ast.literal_eval(python_docstring(hostile)) == hostile
True
>>> print(c_string('a "b"??='))
"a \"b\"\?\?="
"""

from __future__ import annotations

import re

from ib2c.codegen.errors import CodegenError

_COMMENT_SAFE = re.compile(r"[A-Za-z0-9_.:\[\]\-+ ,`()]*\Z")


def python_string(text: str) -> str:
    r"""A one-line Python string literal of `text`, pure ASCII.

    >>> import ast
    >>> ast.literal_eval(python_string("über\n'x'\x00")) == "über\n'x'\x00"
    True
    """
    return '"' + "".join(_python_char(c, quote='"') for c in text) + '"'


def python_docstring(text: str) -> str:
    r"""A triple-quoted Python literal of `text`, pure ASCII.

    Its line breaks stay lines; everything that could end the literal or start an escape is
    escaped.

    >>> print(python_docstring("a\nb'c")[3:-3])
    a
    b'c
    """
    body = "".join("\n" if c == "\n" else _python_char(c, quote='"') for c in text)
    return f'"""{body}"""'


def _python_char(c: str, quote: str) -> str:
    if c == "\\":
        return "\\\\"
    if c == quote:
        return "\\" + quote
    code = ord(c)
    if 0x20 <= code < 0x7F:
        return c
    if code < 0x100:
        return f"\\x{code:02x}"
    if code < 0x10000:
        return f"\\u{code:04x}"
    return f"\\U{code:08x}"


def c_string(text: str) -> str:
    r"""A C and C++ string literal of `text` (its UTF-8 bytes), pure printable ASCII.

    Octal escapes (always three digits, so a following digit cannot join them) stand for
    every byte outside printable ASCII; `?` is escaped so no trigraph forms in C.

    >>> print(c_string("ü\n"))
    "\303\274\n"
    """
    out = []
    for byte in text.encode("utf-8", errors="surrogatepass"):
        c = chr(byte)
        if c in '\\"?':
            out.append("\\" + c)
        elif c == "\n":
            out.append("\\n")
        elif 0x20 <= byte < 0x7F:
            out.append(c)
        else:
            out.append(f"\\{byte:03o}")
    return '"' + "".join(out) + '"'


def comment_safe(text: str) -> str:
    """`text` for a comment of generated code, if it is made of identifier-like words only.

    Raises:
        CodegenError: for anything else (free text belongs in a literal).

    >>> comment_safe("stop.activity")
    'stop.activity'
    """
    if not _COMMENT_SAFE.match(text):
        raise CodegenError(f"refusing to write {text[:40]!r} into a comment of generated code")
    return text
