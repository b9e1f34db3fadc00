"""The Create 2 OI codec against the specification's own tables and examples.

Expected bytes and numbers are copied from the OI specification (Create 2 OI Spec, August 2016)
or worked out from its rules by hand here, never produced by the codec under test.
"""

import random

import pytest

from ib2c.runtime.create2 import oi_codec as oi

# The spec's table of group packets: group id → size [bytes].
GROUP_SIZES = {0: 26, 1: 10, 2: 6, 3: 10, 4: 14, 5: 12, 6: 52, 100: 80, 101: 28, 106: 12,
               107: 9}
# Offsets of single packets inside group 100 [bytes], from the spec's packet table.
GROUP_100_OFFSETS = {7: 0, 8: 1, 9: 2, 12: 5, 13: 6, 14: 7, 17: 10, 18: 11, 19: 12, 20: 14,
                     21: 16, 22: 17, 23: 19, 24: 21, 25: 22, 26: 24, 27: 26, 28: 28, 31: 34,
                     32: 36, 33: 37, 34: 39, 35: 40, 38: 43, 39: 44, 40: 46, 41: 48, 42: 50,
                     43: 52, 44: 54, 45: 56, 46: 57, 51: 67, 52: 69, 53: 70, 54: 71, 57: 77,
                     58: 79}
TWO_BYTE_SIGNED = {19, 20, 23, 39, 40, 41, 42, 54, 55, 56, 57}
TWO_BYTE_UNSIGNED = {22, 25, 26, 27, 28, 29, 30, 31, 33, 43, 44, 46, 47, 48, 49, 50, 51}
# The spec's stream example: left cliff signal (29) = 0x0219, virtual wall (13) = 0.
SPEC_STREAM = bytes([19, 5, 29, 2, 25, 13, 0, 163])


def test_group_sizes_are_the_spec_table():
    assert {g: oi.packet_size(g) for g in oi.GROUPS} == GROUP_SIZES


def test_group_100_decodes_every_packet_at_its_offset():
    data = bytes(range(80))  # byte k holds k: a packet's value tells where it was read
    values = {}
    assert oi.decode_into(100, data, 0, values) == 80
    assert sorted(values) == list(range(7, 59))
    for packet, offset in GROUP_100_OFFSETS.items():
        if packet in TWO_BYTE_SIGNED | TWO_BYTE_UNSIGNED:
            assert values[packet] == offset * 256 + offset + 1, packet  # big-endian
        elif packet == 24:
            assert values[packet] == offset  # 21 is positive as a signed byte too
        else:
            assert values[packet] == offset, packet


@pytest.mark.parametrize("packet, data, value", [
    (19, b"\xff\x38", -200),  # distance: signed
    (20, b"\x00\x5a", 90),  # angle
    (22, b"\xff\x38", 65336),  # voltage: unsigned
    (23, b"\xfc\x18", -1000),  # current: signed, discharging
    (24, b"\xf6", -10),  # battery temperature: signed byte
    (43, b"\x80\x00", 32768),  # encoder counts: the 16-bit counter, read unsigned
    (44, b"\xff\xff", 65535),
    (35, b"\x02", 2),  # OI mode Safe
])
def test_packets_decode_big_endian_with_the_spec_signs(packet, data, value):
    assert oi.decode_packet(packet, data) == value


def test_drive_example_of_the_spec():
    # "−200 mm/s at a radius of 500 mm: [137] [255] [56] [1] [244]"
    assert oi.drive(-200, 500) == bytes([137, 255, 56, 1, 244])
    assert oi.drive(100, -1) == bytes([137, 0, 100, 255, 255])  # turn in place clockwise


def test_drive_direct_sends_the_right_wheel_first_clipped_to_500():
    assert oi.drive_direct(500, -500) == bytes([145, 0x01, 0xF4, 0xFE, 0x0C])
    assert oi.drive_direct(800, -612.7) == bytes([145, 0x01, 0xF4, 0xFE, 0x0C])
    assert oi.drive_direct(-1.4, 99.6) == bytes([145, 0xFF, 0xFF, 0x00, 0x64])
    with pytest.raises(oi.OIError, match="NaN"):
        oi.drive_direct(float("nan"), 0.0)


def test_packet_lists_and_pause():
    assert oi.packet_list(oi.STREAM, [29, 13]) == bytes([148, 2, 29, 13])
    assert oi.packet_list(oi.QUERY_LIST, [7, 13]) == bytes([149, 2, 7, 13])
    assert oi.pause_resume(False) == bytes([150, 0])
    with pytest.raises(oi.OIError, match="no sensor packet 59"):
        oi.packet_list(oi.STREAM, [59])


def test_the_spec_stream_example_parses():
    frames = []
    parser = oi.StreamParser([29, 13], lambda values: frames.append(dict(values)))
    assert sum(SPEC_STREAM) % 256 == 0
    assert parser.feed(SPEC_STREAM) == 1
    assert frames == [{29: 0x0219, 13: 0}]
    assert oi.stream_frame(bytes([29, 2, 25, 13, 0])) == SPEC_STREAM


def test_encoder_delta_wraps_at_16_bits():
    # the cases libcreate's handler gets wrong: +11 and −11 across the roll-over
    assert oi.encoder_delta(5, 65530) == 11
    assert oi.encoder_delta(65530, 5) == -11
    assert oi.encoder_delta(32767, 0) == 32767
    assert oi.encoder_delta(0, 1) == -1


def group_100_frame(seed):
    """A stream frame of group 100 with random data, checksum worked out here."""
    rng = random.Random(seed)
    data = bytes(rng.randrange(256) for _ in range(80))
    body = bytes([19, 81, 100]) + data
    return body + bytes([(256 - sum(body) % 256) % 256]), data


def test_stream_resynchronises_after_junk_and_a_bad_checksum():
    frames = []
    parser = oi.StreamParser([100], lambda values: frames.append(values[43]))
    good, data = group_100_frame(1)
    bad = bytearray(group_100_frame(2)[0])
    bad[-1] ^= 0x40
    junk = bytes([19, 81, 7, 19, 19, 0, 255, 19])
    stream = junk + bytes(bad) + junk[:5] + good + good[:40]
    for k in range(0, len(stream), 7):  # arrives in pieces
        parser.feed(stream[k:k + 7])
    assert frames == [data[52] * 256 + data[53]]  # the good frame only
    assert parser.bad_checksum >= 1 and parser.junk > 0
    parser.feed(good[40:])  # the cut frame completes
    assert frames == [data[52] * 256 + data[53]] * 2


def test_a_frame_with_other_packet_ids_is_rejected():
    parser = oi.StreamParser([29, 13], lambda values: pytest.fail("accepted"))
    other = bytes([19, 5, 28, 2, 25, 13, 0, 164])  # packet 28 instead of 29, sum still 0
    assert sum(other) % 256 == 0
    assert parser.feed(other) == 0 and parser.bad_layout == 1


def test_every_single_byte_error_is_rejected():
    accepted = []
    for position in range(len(SPEC_STREAM)):
        for value in range(256):
            if value == SPEC_STREAM[position]:
                continue
            damaged = bytearray(SPEC_STREAM)
            damaged[position] = value
            parser = oi.StreamParser([29, 13], lambda values: None)
            if parser.feed(bytes(damaged)):
                accepted.append(damaged.hex())
    assert accepted == []


def test_no_wrong_value_is_accepted_from_a_noisy_stream():
    rng = random.Random(7)
    sent = set()
    accepted = []
    parser = oi.StreamParser([100], lambda values: accepted.append(
        bytes(v for p in range(7, 59) for v in oi.encode_packet(p, values[p]))))
    for k in range(1500):
        frame, data = group_100_frame(100 + k)
        sent.add(data)
        noisy = bytearray(frame)
        if rng.random() < 0.3:
            noisy[rng.randrange(len(noisy))] = rng.randrange(256)
        if rng.random() < 0.3:
            del noisy[rng.randrange(len(noisy))]
        parser.feed(bytes(rng.choice([19, 81, 100, rng.randrange(256)])
                          for _ in range(rng.randrange(6))) + bytes(noisy))
    assert 700 < len(accepted) and all(frame in sent for frame in accepted)
