import doctest
import random
import struct

import pytest
from crc import Calculator, Crc32
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.runtime import serial_messages as messages
from ib2c.runtime import serial_protocol as protocol

ORACLE = Calculator(Crc32.CRC32)  # CRC-32/ISO-HDLC from an independent package


def test_crc_is_crc32_iso_hdlc():
    assert protocol.crc32(b"123456789") == 0xCBF43926  # the catalogued check value
    assert protocol.crc32(b"") == 0


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=300))
def test_crc_matches_an_independent_implementation(data):
    assert protocol.crc32(data) == ORACLE.checksum(data)


kinds = st.sampled_from(protocol.FRAME_TYPES)
sequences = st.integers(0, protocol.SEQUENCE_MODULUS - 1)
payloads = st.binary(max_size=protocol.MAX_PAYLOAD)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(kinds, sequences, payloads), min_size=1, max_size=6),
       st.integers(1, 64))
def test_frames_round_trip_through_any_chunking(frames, chunk):
    wire = b"".join(protocol.encode_frame(*frame) for frame in frames)
    assert wire.count(0) == len(frames)  # 0x00 only ever delimits
    decoder = protocol.FrameDecoder()
    received = []
    for start in range(0, len(wire), chunk):
        received += decoder.feed(wire[start:start + chunk])
    assert [(f.kind, f.sequence, f.payload) for f in received] == frames
    assert decoder.counters.total == 0


def _single_frame_verdict(wire: bytes) -> tuple[list, int]:
    decoder = protocol.FrameDecoder()
    return decoder.feed(wire), decoder.counters.total


@settings(max_examples=60, deadline=None)
@given(kinds, sequences, st.binary(min_size=0, max_size=40))
def test_every_single_byte_error_is_detected(kind, sequence, payload):
    wire = protocol.encode_frame(kind, sequence, payload)
    for position in range(len(wire) - 1):  # every byte but the delimiter
        for value in range(256):
            if value == wire[position]:
                continue
            damaged = wire[:position] + bytes([value]) + wire[position + 1:]
            frames, rejected = _single_frame_verdict(damaged)
            # A byte turned into 0x00 cuts the frame in two; neither part may pass.
            assert frames == [], (position, value)
            assert rejected >= 1


@settings(max_examples=60, deadline=None)
@given(kinds, sequences, st.binary(min_size=0, max_size=60))
def test_every_dropped_or_doubled_byte_is_detected(kind, sequence, payload):
    wire = protocol.encode_frame(kind, sequence, payload)
    for position in range(len(wire) - 1):
        for damaged in (wire[:position] + wire[position + 1:],
                        wire[:position + 1] + wire[position:]):
            assert _single_frame_verdict(damaged)[0] == []


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(kinds, sequences, st.binary(max_size=30)), min_size=1, max_size=20),
       st.integers(0, 2**32 - 1), st.floats(0.001, 0.2))
def test_random_corruption_never_yields_a_frame_that_was_not_sent(frames, seed, rate):
    rng = random.Random(seed)
    wire = bytearray(b"".join(protocol.encode_frame(*frame) for frame in frames))
    for position in range(len(wire)):
        if rng.random() < rate:
            wire[position] = rng.randrange(256)
    decoder = protocol.FrameDecoder()
    sent = set(frames)
    for frame in decoder.feed(bytes(wire)):
        assert (frame.kind, frame.sequence, frame.payload) in sent


def test_decoder_resynchronises_after_junk_and_bounds_its_memory():
    decoder = protocol.FrameDecoder(limit=64)
    good = protocol.encode_frame(protocol.HEARTBEAT, 3, b"\x01" * 7)
    assert decoder.feed(b"\xff" * 1000) == []
    assert len(decoder.buffer) <= 64
    assert decoder.feed(b"\x00boot banner\r\n\x00" + good)[0].sequence == 3
    assert decoder.counters.framing == 2  # the overlong run and the banner


def test_sequence_window_counts_loss_duplicates_and_reordering():
    window = protocol.SequenceWindow()
    arrivals = [0, 1, 3, 2, 3, 4, 4, 7, 6, 5, 8]
    verdicts = [window.classify(s).value for s in arrivals]
    assert verdicts == ["new", "new", "new", "late", "duplicate", "new", "duplicate", "new",
                        "late", "late", "new"]
    assert (window.lost, window.duplicates, window.reordered) == (0, 2, 3)


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 65535), st.lists(st.sampled_from(["keep", "drop", "dup", "swap"]),
                                       min_size=1, max_size=300))
def test_sequence_window_lost_counter_is_exact(first, faults):
    # Frames first, first + 1, ... (wrapping) each kept, dropped, doubled or swapped with the
    # next; at the end `lost` is exactly the dropped ones, duplicates exactly the doubled.
    window = protocol.SequenceWindow()
    stream, dropped, doubled = [], 0, 0
    numbers = [(first + k) % 65536 for k in range(len(faults) + 1)]
    k = 0
    while k < len(faults):
        fault, number = faults[k], numbers[k]
        if fault == "drop" and k > 0:
            dropped += 1
        elif fault == "dup":
            stream += [number, number]
            doubled += 1
        elif fault == "swap" and k > 0 and k + 1 < len(faults):
            stream += [numbers[k + 1], number]
            k += 1
        else:
            stream.append(number)
        k += 1
    stream.append(numbers[len(faults)])  # a last frame closes every gap
    new = [s for s in stream if window.classify(s) is protocol.Verdict.NEW]
    assert window.lost == dropped and window.duplicates == doubled
    assert len(new) == len(set(new))  # never acted on twice
    assert all((b - a) % 65536 < 32768 for a, b in zip(new, new[1:], strict=False))


def test_window_ignores_frames_from_before_a_restart():
    window = protocol.SequenceWindow()
    window.classify(500)
    window.reset()
    assert window.classify(0) is protocol.Verdict.NEW
    assert window.classify(65535) is protocol.Verdict.STALE
    assert window.lost == 0


names = st.from_regex(r"[A-Za-z_][A-Za-z0-9_.]{0,12}", fullmatch=True)
fields = st.builds(messages.Field, names, st.sampled_from(sorted(messages.TYPES)),
                   st.integers(1, 8))


@settings(max_examples=200, deadline=None)
@given(names, st.lists(st.builds(messages.Field, names, st.sampled_from(["f", "d"])),
                       max_size=4),
       st.lists(fields, max_size=12), st.integers(0, 1019))
def test_identity_round_trips(robot, commands, readings, limit):
    identity = messages.Identity(protocol.VERSION, limit, robot, tuple(commands), tuple(readings))
    assert messages.decode_identity(messages.encode_identity(identity)) == identity


def test_identity_with_trailing_or_missing_bytes_is_refused():
    payload = messages.encode_identity(messages.Identity(protocol.VERSION, 250, "bot",
                                                         (messages.Field("left", "f"),), ()))
    for damaged in (payload + b"\x00", payload[:-1], payload.replace(b"f", b"q")):
        with pytest.raises(messages.MessageError):
            messages.decode_identity(damaged)


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(width=32, allow_nan=False),
       st.integers(0, 255), st.integers(-2**31, 2**31 - 1))
def test_typed_readings_round_trip_little_endian(stamp, sonar, bumper, ticks):
    table = (messages.Field("sonar", "f"), messages.Field("bumper", "B"),
             messages.Field("wheels.left", "i"))
    layout = messages.Layout(table, stamped=True)
    payload = layout.pack([stamp, sonar, bumper, ticks])
    assert payload == struct.pack("<IfBi", stamp, sonar, bumper, ticks)
    assert layout.unpack(payload) == (stamp, sonar, bumper, ticks)
    with pytest.raises(messages.MessageError):
        layout.unpack(payload[:-1])


def test_non_finite_values_are_named():
    table = (messages.Field("a", "f"), messages.Field("scan", "f", 3))
    assert messages.first_non_finite(table, (0, 1.0, 2.0, float("inf"), 3.0), 1) == "scan[1]"
    assert messages.first_non_finite(table, (0, 1.0, 2.0, 2.0, 3.0), 1) is None


@pytest.mark.parametrize("module", [protocol, messages])
def test_docstring_examples(module):
    failures, tried = doctest.testmod(module)
    assert tried > 0 and failures == 0
