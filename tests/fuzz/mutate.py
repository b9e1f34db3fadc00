"""Mutations of seed files: byte flips, splices, line edits and hostile insertions.

Every function takes a `random.Random` and bytes and returns new bytes; `mutate` applies a
few drawn at random. The hostile pieces are what a parser, a validator or a file-system call
handles worst: deep nesting, numbers beyond float range, integers of hundreds of digits,
control characters, NUL, invalid UTF-8, lookalike Unicode, names of thousands of characters
and paths to devices, fifos, directories and symlink loops.
"""

from __future__ import annotations

import random
from collections.abc import Callable

HUGE_NUMBERS = ("1e300", "-1e300", "1e999", "-1e999", "1" + "0" * 400, "-" + "9" * 320,
                ".inf", "-.inf", ".nan", "nan", "inf", "-inf", "NaN", "0x1p3", "1_000",
                "4.9e-324", "-0.0", "0b1111", "0o777", "0x" + "f" * 300, "1e-400",
                "123456789012345678901234567890", "2**1000", "9" * 5000)
WEIRD_TEXT = ("\x00", "\ufeff", "\u202e", "\u200b", "\u2028", "\u2029", "\x85", "\r", "\r\n",
              "\t", "\x1b[31m", "\udcff", "\U0001f600", "\u0663", "\uff11", "µ", "Ω",
              "e\u0301", "\u0430", "i\u0307", "ǅ", "\x7f", "\x0c", "\x0b", "ß", "ﬁ")
PATHS = ("/dev/zero", "/dev/urandom", "/dev/stdin", "/proc/self/mem", "/etc/shadow", "/",
         ".", "..", "folder", "fifo", "loop", "missing.yaml", "../../../../etc/passwd",
         "groups", "groups/safety.yaml", "~root/x", "C:\\x", "a" * 300 + ".yaml",
         "network.yaml", "base/robot.yaml", "../robots/diff_explorer.yaml", "map.png",
         "/dev/null", "file:///etc/passwd", "\x00.yaml")
YAML_TOKENS = (":", "-", "[", "]", "{", "}", ",", "&a", "*a", "!!python/object:os.system",
               "!!binary", "!!float", "!!int", "!!str", "!!set", "!!omap", "? ", "'", '"', "#",
               "|", ">", "%YAML 1.1\n---\n", "---\n", "...\n", "<<: *a", "~", "null", "true",
               "yes", "on", "no", "=", "@", "`", "\\", "{{", "}}", "${x}", "%s", "{0}")
EXPRESSION_TOKENS = ("(", ")", "**", "/", "*", "+", "-", "<", "<=", "==", "!=", "and", "or",
                     "not", "select(", "iota", "rating", "activity", "__import__('os')",
                     "min(", "max(", "ramp(", "sigmoid(", "clamp(", "sqrt(-1)", "log(0)",
                     "1/0", "x.y.z", "[0]", "[1:2]", "[-1]", "[::]", "pi", "lambda",
                     "exp(1e300)", "min_of(", "mean_of(", "range", "0" * 400)
KEYS = ("ib2c", "network", "dt", "doc", "robot", "inputs", "outputs", "params", "behaviours",
        "sensing", "actuation", "interface", "characteristic", "stimulation", "inhibition",
        "rating", "activity", "fusion", "channels", "fuse", "group", "skill", "state", "init",
        "next", "derived", "from", "delay", "constant", "unit", "range", "kind", "shape",
        "value", "every", "world", "walls", "boxes", "cylinders", "doors", "map", "image",
        "resolution", "origin", "threshold", "start", "goals", "goal_tolerance", "drive",
        "body", "limits", "sensors", "readings", "bind", "sector", "scale", "pose", "rate",
        "beams", "type", "radius", "count", "rays")


def hostile_piece(rng: random.Random) -> str:
    """One hostile fragment of text."""
    pool = rng.choice((HUGE_NUMBERS, WEIRD_TEXT, PATHS, YAML_TOKENS, EXPRESSION_TOKENS, KEYS))
    return rng.choice(pool)


def long_name(rng: random.Random) -> str:
    """An identifier-like name of up to tens of thousands of characters."""
    return rng.choice("abcxyz_") * rng.choice((64, 255, 256, 4096, 70_000))


def deep_nesting(rng: random.Random) -> str:
    """Brackets, braces, block lists or expression parentheses nested very deeply."""
    depth = rng.choice((50, 99, 100, 101, 1000, 5000, 30_000))
    style = rng.randrange(5)
    if style == 0:
        return "[" * depth + "1" + "]" * depth
    if style == 1:
        return "{a: " * depth + "1" + "}" * depth
    if style == 2:
        return "".join("  " * i + "- \n" for i in range(min(depth, 300)))
    if style == 3:
        return "(" * depth + "1" + ")" * depth
    return "-" * depth + "1"


def _insert(rng: random.Random, data: bytes, piece: bytes) -> bytes:
    at = rng.randint(0, len(data))
    return data[:at] + piece + data[at:]


def flip_bits(rng: random.Random, data: bytes) -> bytes:
    """Flip one to eight random bits."""
    if not data:
        return bytes([rng.randrange(256)])
    buffer = bytearray(data)
    for _ in range(rng.randint(1, 8)):
        buffer[rng.randrange(len(buffer))] ^= 1 << rng.randrange(8)
    return bytes(buffer)


def set_bytes(rng: random.Random, data: bytes) -> bytes:
    """Overwrite a few bytes with interesting values."""
    if not data:
        return b"\0"
    buffer = bytearray(data)
    for _ in range(rng.randint(1, 4)):
        buffer[rng.randrange(len(buffer))] = rng.choice(
            (0, 0x7F, 0x80, 0xFF, 0xC0, 0xE2, 0x0A, 0x0D, 0x09, 0x3A, 0x22, 0x27, 0x5B, 0x7B))
    return bytes(buffer)


def delete_span(rng: random.Random, data: bytes) -> bytes:
    """Delete up to 40 bytes."""
    at = rng.randint(0, len(data))
    return data[:at] + data[at + rng.randint(1, 40):]


def splice(rng: random.Random, data: bytes, other: bytes) -> bytes:
    """Replace a span of `data` with a span of `other`."""
    at, end = sorted(rng.randint(0, len(data)) for _ in range(2))
    start = rng.randint(0, len(other))
    return data[:at] + other[start:start + rng.randint(0, 400)] + data[end:]


def _lines(data: bytes) -> list[bytes]:
    return data.splitlines(keepends=True) or [b""]


def duplicate_line(rng: random.Random, data: bytes) -> bytes:
    """Copy one line to another place (duplicate keys, repeated entries)."""
    lines = _lines(data)
    lines.insert(rng.randint(0, len(lines)), rng.choice(lines))
    return b"".join(lines)


def delete_line(rng: random.Random, data: bytes) -> bytes:
    """Remove one line."""
    lines = _lines(data)
    del lines[rng.randrange(len(lines))]
    return b"".join(lines)


def swap_lines(rng: random.Random, data: bytes) -> bytes:
    """Exchange two lines."""
    lines = _lines(data)
    i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
    lines[i], lines[j] = lines[j], lines[i]
    return b"".join(lines)


def reindent_line(rng: random.Random, data: bytes) -> bytes:
    """Change the indentation of one line (tabs included)."""
    lines = _lines(data)
    k = rng.randrange(len(lines))
    lines[k] = rng.choice((b"", b" ", b"\t", b"    ", b"  " * 40)) + lines[k].lstrip()
    return b"".join(lines)


def replace_scalar(rng: random.Random, data: bytes) -> bytes:
    """Replace a number or word after a `: `, `[` or `, ` with a hostile piece."""
    text = data.decode("utf-8", "surrogateescape")
    anchors = [i for i in range(len(text) - 1) if text[i] in ":[," and text[i + 1] == " "]
    if not anchors:
        return _insert(rng, data, hostile_piece(rng).encode("utf-8", "surrogatepass"))
    at = rng.choice(anchors) + 2
    end = at
    while end < len(text) and text[end] not in ",]}\n#":
        end += 1
    piece = rng.choice((hostile_piece(rng), long_name(rng), deep_nesting(rng)))
    return (text[:at] + piece + text[end:]).encode("utf-8", "surrogatepass")


def insert_hostile(rng: random.Random, data: bytes) -> bytes:
    """Insert a hostile fragment anywhere."""
    piece = rng.choice((hostile_piece, hostile_piece, hostile_piece, long_name, deep_nesting))(rng)
    return _insert(rng, data, piece.encode("utf-8", "surrogatepass"))


def insert_invalid_utf8(rng: random.Random, data: bytes) -> bytes:
    """Insert bytes that are not UTF-8 (lone continuation, overlong, surrogate, BOMs)."""
    return _insert(rng, data, rng.choice((b"\x80", b"\xc0\xaf", b"\xed\xa0\x80", b"\xff\xfe",
                                          b"\xfe\xff", b"\xf8\x88\x80\x80\x80", b"\xef\xbb")))


def repeat_span(rng: random.Random, data: bytes) -> bytes:
    """Repeat a span many times (long lines, many keys, large files)."""
    at = rng.randint(0, len(data))
    span = data[at:at + rng.randint(1, 80)] or b"a"
    return data[:at] + span * rng.choice((2, 10, 100, 1000)) + data[at:]


MUTATIONS: tuple[Callable[[random.Random, bytes], bytes], ...] = (
    flip_bits, set_bytes, delete_span, duplicate_line, delete_line, swap_lines, reindent_line,
    replace_scalar, replace_scalar, replace_scalar, insert_hostile, insert_hostile,
    insert_invalid_utf8, repeat_span)


MAX_SIZE = 1 << 19  # [bytes]; larger files only slow the run down


def mutate(rng: random.Random, data: bytes, others: list[bytes]) -> bytes:
    """Apply one to five random mutations (a splice with one of `others` among them)."""
    for _ in range(rng.choice((1, 1, 2, 3, 5))):
        if others and rng.random() < 0.1:
            data = splice(rng, data, rng.choice(others))
        else:
            data = rng.choice(MUTATIONS)(rng, data)[:MAX_SIZE]
    return data
