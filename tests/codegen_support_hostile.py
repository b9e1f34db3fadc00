"""Payloads for the hostile-text tests of code generation, and the network that carries them."""

from __future__ import annotations

import io
import re
import tokenize

# Each would end a literal or a comment, start an escape or a preprocessor line, or run code,
# if it reached generated code as it is. SENTINEL is replaced by a path the test watches.
HOSTILE_DOCS = [
    '""" + __import__("pathlib").Path("SENTINEL").write_text("x") + """',
    "'''\nimport pathlib; pathlib.Path('SENTINEL').write_text('x')\n'''",
    'line\nstatic int run = std::system("touch SENTINEL");\n// ',
    "carriage\r#include <cstdlib>\rreturn\r\n#define T int\n",
    "*/ static int x = std::system(\"touch SENTINEL\"); /* // ??/\n??= ??' ??( trigraphs",
    "escapes \\N{BULLET} \\x41 \\u0041 \\0 \\ trailing backslash\\",
    "NUL \0 inside, bell \a, form \f, vertical \v, escape \x1b[31m",
    "unicode ü 𝄞 \u2028 line separator \u0085 next line \ufeff bom",
    'ends with a quote"',
    "ends with a backslash\\",
]

HOSTILE_FILE_NAMES = [
    'evil\nimport pathlib; pathlib.Path("SENTINEL").touch()\n#.yaml',
    'quote " and * and \\ and ü ??=.yaml',
    "cr\rreturn.yaml",
]


def network_text(name: str, doc: str) -> str:
    """A one-behaviour network named `name` with `doc`, as YAML."""
    return (f"ib2c: 1\nnetwork: {name}\ndoc: {yaml_string(doc)}\ndt: 0.1\n"
            "inputs:\n  x: {}\n"
            "behaviours:\n  pass_on:\n    stimulation: 1\n    inputs: {v: x}\n"
            "    outputs: {y: v}\n    rating: 0\n    activity: iota\n"
            "outputs:\n  y: pass_on.y\n")


_C_LITERAL = re.compile(r'"(?:\\.|[^"\\\n])*"')


def outside_c_literals(text: str) -> str:
    """`text` with every C string literal emptied (what the C lexer reads as code)."""
    return _C_LITERAL.sub('""', text)


def python_code_tokens(text: str) -> list[str]:
    """The names and operators of Python source, without its strings and comments."""
    tokens = tokenize.generate_tokens(io.StringIO(text).readline)
    return [t.string for t in tokens if t.type in (tokenize.NAME, tokenize.OP)]


def yaml_string(text: str) -> str:
    """A YAML double-quoted scalar of `text`, pure printable ASCII (code points, not UTF-16)."""
    out = []
    for c in text:
        code = ord(c)
        if c in '\\"':
            out.append("\\" + c)
        elif 0x20 <= code < 0x7F:
            out.append(c)
        elif code < 0x100:
            out.append(f"\\x{code:02x}")
        elif code < 0x10000:
            out.append(f"\\u{code:04x}")
        else:
            out.append(f"\\U{code:08x}")
    return '"' + "".join(out) + '"'
