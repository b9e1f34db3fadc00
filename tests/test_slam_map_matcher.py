"""slam.map_matcher against the truth: a known offset recovered on a map of a ray-cast room."""

from __future__ import annotations

import math
import subprocess
import sys
import warnings
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ib2c.library.localization.skills_pose import PoseEkf
from ib2c.library.slam.map_matching import PointMap, ScanMatch
from ib2c.library.slam.skills_map_matching import MapMatcher
from tests.slam_scenes import room_scan

BOX = (-3.0, -2.5, 4.0, 2.0)
BEAMS = 360
NAN = math.nan
VECTORS = Path(__file__).resolve().parent / "vectors"


def _matcher(**params) -> MapMatcher:
    return MapMatcher({"beams": BEAMS, "first_angle": -math.pi,
                       "angle_increment": 2 * math.pi / BEAMS, "columns": 160, "rows": 110,
                       "origin_x": -3.6, "origin_y": -2.9, "resolution": 0.05,
                       "period": 1.0, **params})


def _step(matcher: MapMatcher, truth, estimate, v=0.0, omega=0.0) -> list[float]:
    """Match the scan of `truth` with `estimate` as last cycle's pose; the six outputs."""
    ranges, _ = room_scan(truth, BEAMS, BOX)
    out = [0.0] * 6
    matcher.step([ranges, *estimate, v, omega], 0.02, out)
    return out


def _mapped(matcher: MapMatcher) -> MapMatcher:
    """The matcher after mapping the room from a few true poses (estimate = truth)."""
    poses = [(-1.0, -0.5, 0.3), (-0.6, -0.3, 0.5), (0.0, 0.1, 1.2), (0.8, 0.4, 2.0)]
    for scanned, estimate in zip(poses, [poses[0]] + poses[:-1], strict=True):
        _step(matcher, scanned, estimate)     # the estimate also places the last scan
    _step(matcher, poses[-1], poses[-1])      # the last scan mapped, this one is pending
    _step(matcher, poses[-1], (NAN, NAN, NAN))   # ... and dropped
    return matcher


@pytest.mark.parametrize("offset", [(0.04, -0.03, 0.02), (-0.06, 0.02, -0.03),
                                    (0.0, 0.07, 0.0)])
def test_a_known_offset_of_the_estimate_is_recovered(offset) -> None:
    # point-to-point ICP closes a few centimetres slowly: 20 alignments, not the default 5
    matcher = _mapped(_matcher(iterations=20.0))
    truth = (0.3, 0.2, 1.6)
    estimate = tuple(t + o for t, o in zip(truth, offset, strict=True))
    x, y, theta, sigma, rms, fraction = _step(matcher, truth, estimate)
    assert math.hypot(x - truth[0], y - truth[1]) < 0.1 * math.hypot(*offset[:2])
    assert math.hypot(x - truth[0], y - truth[1]) < 0.003
    assert abs(theta - truth[2]) < 0.002
    assert fraction > 0.95 and rms < 0.02 and sigma == max(rms / math.sqrt(fraction * BEAMS), 0.01)


def test_the_prediction_moves_the_last_estimate_by_this_cycles_motion() -> None:
    matcher = _mapped(_matcher(iterations=0.0))     # no alignment: the fix is the prediction
    v, omega, dt = 0.5, 1.0, 0.02
    last = (0.3, 0.2, 1.6)
    heading = last[2] + 0.5 * omega * dt
    truth = (last[0] + v * dt * math.cos(heading), last[1] + v * dt * math.sin(heading),
             last[2] + omega * dt)
    x, y, theta, *_ = _step(matcher, truth, last, v, omega)
    assert (x, y, theta) == pytest.approx(truth, abs=1e-12)


def test_the_gate_refuses_a_match_that_moves_the_estimate_too_far() -> None:
    matcher = _mapped(_matcher(max_correction=0.03))
    out = _step(matcher, (0.3, 0.2, 1.6), (0.34, 0.17, 1.6))   # 5 cm off: a 5 cm shift
    assert all(math.isnan(v) for v in out[:4]) and out[5] > 0.9
    out = _step(_mapped(_matcher(accept_rms=0.001)), (0.3, 0.2, 1.6), (0.3, 0.2, 1.6))
    assert math.isnan(out[0]) and out[4] > 0.001


def test_an_empty_map_or_an_unknown_estimate_gives_no_fix() -> None:
    matcher = _matcher()
    out = _step(matcher, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    assert all(math.isnan(v) for v in out[:5]) and out[5] == 0.0
    matcher = _matcher()
    out = _step(matcher, (0.0, 0.0, 0.0), (NAN, 0.0, 0.0))
    assert all(math.isnan(v) for v in out)
    _step(matcher, (0.0, 0.0, 0.0), (NAN, 0.0, 0.0))
    assert not any(matcher._grid.hits)


def test_it_matches_every_period_th_call_and_maps_the_scan_on_the_next() -> None:
    matcher = _matcher(period=3.0, min_hits=1.0)
    pose = (0.3, 0.2, 1.6)
    fixes = []
    for _ in range(7):
        before = sum(matcher._grid.hits)
        out = _step(matcher, pose, pose)
        fixes.append(not math.isnan(out[0]))
        assert (sum(matcher._grid.hits) > before) == (len(fixes) % 3 == 2)
    assert fixes == [False, False, False, True, False, False, True]


def test_the_scan_is_mapped_by_the_next_estimate() -> None:
    matcher = _matcher(min_hits=1.0)
    _step(matcher, (0.0, 0.0, 0.0), (5.0, 5.0, 0.0))     # matched from a wrong estimate
    _step(matcher, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))     # the filter's estimate after it
    grid = matcher._grid
    mapped = [cell for cell, hits in enumerate(grid.hits) if hits > 0]
    # the room's walls, seen from the origin, land on them: no mean beyond the box
    assert mapped
    assert max(grid.mean_x[cell] for cell in mapped) <= BOX[2] + 1e-9
    assert max(grid.mean_y[cell] for cell in mapped) <= BOX[3] + 1e-9


def test_a_reset_forgets_the_map() -> None:
    matcher = _mapped(_matcher())
    matcher.reset()
    assert not any(matcher._grid.hits)
    assert math.isnan(_step(matcher, (0.3, 0.2, 1.6), (0.3, 0.2, 1.6))[0])


def test_a_cell_mean_lies_on_the_wall_not_at_the_cell_centre() -> None:
    grid = PointMap(4, 4, 0.0, 0.0, 0.05)
    grid.insert([0.061] * 5, [0.051 + 0.009 * k for k in range(5)], 5)   # a wall in cell (1, 1)
    match = ScanMatch(3)     # the second point lies beyond the grid's neighbourhood
    match.nearest(grid, [0.07, 0.3, NAN], [0.07, 0.3, 0.0], 3, 2, 1.0)
    cell = int(match.partner[0])
    assert cell == 1 * 4 + 1
    assert grid.mean_x[cell] == pytest.approx(0.061, abs=1e-12)
    assert match.squared[0] == pytest.approx(0.009 ** 2 + (0.069 - 0.07) ** 2, abs=1e-12)
    assert match.partner[1:] == [-1, -1] and all(math.isnan(v) for v in match.squared[1:])


def test_the_ekf_weighs_a_fix_by_its_own_sigma() -> None:
    def pulled(fix_sigma: float) -> float:
        ekf = PoseEkf({"position_sigma": 1.0, "initial_position_sigma": 0.1,
                       "speed_sigma": 0.0, "turn_rate_sigma": 0.0})
        out = [0.0] * 6
        start = [NAN] * 7 + [0.0, 0.0, 0.0]
        ekf.step([0.0, 0.0, *start, NAN], 0.1, out)
        ekf.step([0.0, 0.0, NAN, 1.0, 0.0, NAN, NAN, NAN, NAN, 0.0, 0.0, 0.0, fix_sigma],
                 0.1, out)
        return out[0]
    # x moves by P/(P + R) of the 1 m innovation, P = 0.1², R = σ²
    assert pulled(0.1) == pytest.approx(0.5, abs=1e-12)
    assert pulled(NAN) == pytest.approx(0.01 / 1.01, abs=1e-12)
    assert pulled(-1.0) == pulled(0.0) == pulled(math.inf) == pulled(NAN)


def test_the_vectors_are_fresh() -> None:
    result = subprocess.run([sys.executable, str(VECTORS / "make_map_matching_skill_vectors.py"),
                             "--check"], capture_output=True, text=True, cwd=VECTORS)
    assert result.returncode == 0, result.stdout + result.stderr


EXTREMES = st.one_of(st.floats(-50.0, 50.0), st.sampled_from([NAN, math.inf, -math.inf, 1e300]))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(EXTREMES, EXTREMES, EXTREMES, EXTREMES, EXTREMES, EXTREMES),
                min_size=1, max_size=6))
def test_it_never_raises_nor_warns(rows) -> None:
    matcher = _matcher(min_hits=1.0, min_pairs=3.0)
    out = [0.0] * 6
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for scale, x, y, theta, v, omega in rows:
            ranges, _ = room_scan((0.0, 0.0, 0.0), BEAMS, BOX)
            matcher.step([ranges * scale, x, y, theta, v, omega], 0.02, out)
            assert all(isinstance(value, float) for value in out)
            assert math.isnan(out[3]) or out[3] >= 0.01
