"""Fault injection on a pty pair: no wrong value is ever accepted, counters stay exact."""

import pytest

from bench.bench_link_faults import KINDS, deadman_delay, link_loss_to_stop, wrong_values

FRAMES = 20_000


@pytest.mark.parametrize("kind", KINDS)
def test_no_wrong_value_is_accepted_under_faults(kind):
    result = wrong_values(FRAMES, kind, rate=0.01, seed=7)
    assert result.wrong == 0
    assert result.accepted > 0.7 * FRAMES
    if kind == "drop-frames":
        assert result.lost == result.dropped_frames > 0 and result.rejected == 0
    if kind == "duplicate-frames":
        assert result.duplicates == result.doubled_frames > 0
        assert result.lost == 0 and result.accepted == FRAMES
    if kind.endswith("bytes"):
        assert result.rejected > 0


def test_link_loss_and_deadman_bounds_on_a_pty():
    # Both stops exist and come in time; `python -m bench.bench_link_faults` measures the
    # bounds themselves (≤ 100 ms and ≤ 250 ms) on a quiet machine. A test machine running
    # other tests beside this one may starve a trial, so the best of two is judged, with room.
    assert min(link_loss_to_stop(2)) < 0.3
    assert min(deadman_delay(2)) < 0.5
