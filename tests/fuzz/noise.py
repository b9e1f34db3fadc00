"""Unstructured inputs: random bytes, random Unicode text and soups of YAML tokens."""

from __future__ import annotations

import random

from tests.fuzz.mutate import EXPRESSION_TOKENS, KEYS, WEIRD_TEXT, YAML_TOKENS, hostile_piece


def random_bytes(rng: random.Random) -> bytes:
    """Up to 4 KiB of random bytes."""
    return rng.randbytes(rng.choice((0, 1, 16, 256, 4096)))


def random_text(rng: random.Random) -> bytes:
    """Random code points of every plane (surrogates too, written as they would be)."""
    points = []
    for _ in range(rng.choice((1, 30, 500))):
        plane = rng.random()
        points.append(rng.randrange(0x80) if plane < 0.5 else rng.randrange(0x800)
                      if plane < 0.7 else rng.randrange(0x110000))
    return "".join(map(chr, points)).encode("utf-8", "surrogatepass")


def token_soup(rng: random.Random) -> bytes:
    """Keys, YAML punctuation, expression tokens and hostile pieces glued together."""
    pieces = []
    for _ in range(rng.randint(1, 80)):
        roll = rng.random()
        pieces.append(rng.choice(KEYS) + ": " if roll < 0.3 else rng.choice(YAML_TOKENS)
                      if roll < 0.5 else rng.choice(EXPRESSION_TOKENS) if roll < 0.65
                      else rng.choice(WEIRD_TEXT) if roll < 0.7 else hostile_piece(rng))
        pieces.append(rng.choice(("", " ", "\n", "\n  ", "\n    ", ", ")))
    return "".join(pieces).encode("utf-8", "surrogatepass")
