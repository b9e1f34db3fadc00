import doctest

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.runtime import serial_protocol as protocol


def reference_crc8(data: bytes) -> int:
    # Table-free, bit-reflected-free CRC-8 with polynomial x^8 + x^2 + x + 1, computed as the
    # remainder of the message polynomial times x^8 (long division over GF(2)).
    remainder = int.from_bytes(data, "big") << 8
    generator = 0x107
    for bit in range(remainder.bit_length() - 1, 7, -1):
        if remainder >> bit & 1:
            remainder ^= generator << (bit - 8)
    return remainder


def test_crc8_is_crc8_smbus():
    assert protocol.crc8(b"123456789") == 0xF4  # the catalogued check value
    assert protocol.crc8(b"") == 0


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=64))
def test_crc8_matches_polynomial_division(data):
    assert protocol.crc8(data) == reference_crc8(data)


names = st.from_regex(r"[A-Za-z_][A-Za-z0-9_.]{0,8}", fullmatch=True)
numbers = st.floats(allow_nan=False, width=64)


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 65535), st.dictionaries(names, numbers, max_size=6))
def test_commands_round_trip_exactly(sequence, values):
    message = protocol.parse(protocol.encode("C", [sequence], values))
    assert message.kind == "C" and message.fields == (str(sequence),)
    assert message.values == values
    assert list(message.values) == list(values)


def test_nan_and_infinities_travel():
    message = protocol.parse(protocol.encode("S", [1, 2], {"a": float("nan"),
                                                           "b": float("-inf")}))
    assert message.values["a"] != message.values["a"] and message.values["b"] == float("-inf")


def test_identity_lists():
    line = protocol.encode("I", [1, "bot", "commands=left,right", "readings="])
    # Plain fields may not follow pairs, so an `I` line carries its lists as the pairs.
    assert b"commands=left,right readings= *" in line
    message = protocol.parse(line)
    assert message.fields == ("1", "bot")
    assert message.lists == {"commands": ("left", "right"), "readings": ()}


@pytest.mark.parametrize("line, error", [
    (b"C 1 left=1 right=2", protocol.ChecksumError),
    (b"C 1 left=1 right=2 *ZZ", protocol.ChecksumError),
    (b"C 1 left=1 right=3 *" + b"%02X" % protocol.crc8(b"C 1 left=1 right=2"),
     protocol.ChecksumError),
    (b"C 1 left=x *" + b"%02X" % protocol.crc8(b"C 1 left=x"), protocol.ProtocolError),
    (b"C 1 2x=1 *" + b"%02X" % protocol.crc8(b"C 1 2x=1"), protocol.ProtocolError),
    (b"C 1 a=1 a=2 *" + b"%02X" % protocol.crc8(b"C 1 a=1 a=2"), protocol.ProtocolError),
    (b"C a=1 7 *" + b"%02X" % protocol.crc8(b"C a=1 7"), protocol.ProtocolError),
])
def test_bad_lines_are_rejected(line, error):
    with pytest.raises(error):
        protocol.parse(line)


def test_a_flipped_character_is_caught():
    line = protocol.encode("S", [5, 100], {"sonar": 1.25, "bumper": 0})
    damaged = line.replace(b"1.25", b"1.26")
    with pytest.raises(protocol.ChecksumError):
        protocol.parse(damaged)


def test_splitter_joins_fragments_and_drops_overlong_lines():
    splitter = protocol.LineSplitter(limit=16)
    assert splitter.feed(b"ab") == []
    assert splitter.feed(b"c\r\nde\nf") == [b"abc", b"de"]
    assert splitter.feed(b"x" * 40) == []
    assert splitter.overlong == 1
    assert splitter.feed(b"yyy\nok\n") == [b"ok"]  # the rest of the long line is dropped


def test_docstring_examples():
    failures, tried = doctest.testmod(protocol)
    assert tried > 0 and failures == 0
