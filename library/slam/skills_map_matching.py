"""Scan-to-map matching in the loop: a pose fix for the pose filter from the map (§6.2.2).

`slam.map_matcher` corrects a pose estimate (an EKF of odometry, gyro and compass) by matching
each laser scan against a map of all scans before it, and hands the matched pose to the
estimator as a measurement with its standard deviation. It builds its own map, a `PointMap`
(`ib2c.library.slam.map_matching`: the mean of the scan points per cell, walls at sub-cell
precision) on the grid given by the params.

The estimator reads the fix and the matcher reads the estimate, so one of the two edges must
be delayed: the matcher reads the estimate of the last cycle (x, y, θ, a `delay: 1` edge) and
this cycle's speed v and turn rate ω, and predicts the pose of this cycle along the mid-step
heading (x + v·Δt·cos(θ + ω·Δt/2), …, θ + ω·Δt, Δt the module's dt; no motion when v or ω is
not finite), so the fix is one of this cycle and the estimator takes it at once. Hence the
module runs every cycle (no `every:`); it matches on every `period`-th call (the first call and
every period-th after it), which should be the laser's period in cycles, so that every scan is
matched once and a fix never reaches the estimator twice. On the other calls, and when the
estimate is not finite, all outputs are NaN and no scan is matched.

A match (scan conventions of `ib2c.library.sensing.skills_scan`: points of the beams with
0 ≤ r < max_range, mount applied):

1. ICP of the scan's points on the map from the predicted pose, `iterations` alignments
   (`ScanMatch`: partners the mean points of the 3 × 3 cells around a point that hold at
   least `min_hits` points, pairs within max_pair_distance);
2. **gate**: the match is taken when it has at least min_pairs pairs, at least
   accept_fraction of the scan's points are paired, their RMS distance is at most accept_rms,
   and it moves the prediction by at most max_correction and turns it by at most max_turn;
   a scan of unmapped space, a corridor's blank walls or a wrong match fail it;
3. **fix**: when taken, (x, y, θ) are the matched pose and sigma the standard deviation of
   its position per axis: the standard error of the alignment's shift, rms/√pairs, but at
   least min_sigma, the error of the map itself, which no number of pairs averages out;
   otherwise all NaN; rms and matched_fraction say how good the match was in both cases;
4. **map**: the scan's points join the map on the next call, placed by the estimate given
   then, which is the filter's estimate of the cycle of the scan, made with this fix (with
   none when the match was refused); so the map is built from the best estimate, as an
   occupancy grid from the same filter would be, and grows into unmapped space. A next call
   without a finite estimate drops the scan.

The C++ counterpart allocates nothing; this class's per-match work is plain Python loops
(about 2 000 cell look-ups per alignment at 181 beams).

>>> angles = [math.radians(a) for a in range(-90, 91, 2)]
>>> room = [min(1.98 / abs(math.cos(a)), 1.48 / abs(math.sin(a)) if a else 9.0) for a in angles]
>>> matcher = MapMatcher({"beams": 91, "columns": 100, "rows": 80, "origin_x": -2.5,
...                       "origin_y": -2.0, "resolution": 0.05, "first_angle": -math.pi / 2,
...                       "angle_increment": math.radians(2.0), "min_pairs": 20,
...                       "min_hits": 1})
>>> out = [0.0] * 6
>>> matcher.step([room, 0.0, 0.0, 0.0, 0.0, 0.0], 0.02, out); out[:4]   # an empty map
[nan, nan, nan, nan]
>>> for _ in range(4):
...     matcher.step([room, 0.0, 0.0, 0.0, 0.0, 0.0], 0.02, out)
>>> matcher.step([room, 0.03, -0.02, 0.01, 0.0, 0.0], 0.02, out)   # the estimate drifted
>>> [round(v, 3) + 0.0 for v in out[:3]], out[3], out[5]
([0.0, 0.0, 0.0], 0.01, 1.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.localization.scan_points import FEATURE_SCAN_PARAMS, ScanPoints, _whole
from ib2c.library.mapping.grid_signature import GRID_PARAMS, GRID_SIZES
from ib2c.library.registry import register
from ib2c.library.sensing.skills_scan import BEAMS, RANGES_DOC
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import Module
from ib2c.library.slam.map_matching import PointMap, ScanMatch

_MODULE = "ib2c.library.slam.skills_map_matching"
_HEADER = "ib2c/skills/map_matching.hpp"
_NAN = math.nan
MAX_PERIOD = 1000
"""Largest admissible period [cycles]."""
MAX_ITERATIONS = 50
"""Largest admissible number of alignments per match."""
MAX_HITS = 1000
"""Largest admissible min_hits."""


@register
class MapMatcher(Module):
    """A pose fix from matching each scan against the map of the scans before (module doc)."""

    signature = Signature(
        name="slam.map_matcher",
        kind=SkillKind.SENSING,
        doc="Scan-to-map matching (book §6.2.2, ICP with the 2-D closed form) for a pose "
            "filter: predicts this cycle's pose from last cycle's estimate (a delayed edge) "
            "and this cycle's speed and turn rate, registers the scan by point-to-point ICP "
            "on a grid of the mean scan points per cell built from all scans before, and "
            "outputs the matched pose with the standard deviation of its position when the "
            "match passes its gate (pairs, paired fraction, RMS, size of the correction), "
            "else NaN; matches every period-th call, NaN in between.",
        inputs=(Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",),
                     doc=RANGES_DOC),
                Port("x", unit="m", doc="estimated x at the end of the last cycle (delay: 1)"),
                Port("y", unit="m", doc="estimated y at the end of the last cycle"),
                Port("theta", unit="rad", doc="estimated heading at the end of the last cycle"),
                Port("v", unit="m/s", default=0.0,
                     doc="odometric speed of this cycle; not finite: no motion predicted"),
                Port("omega", unit="rad/s", default=0.0,
                     doc="turn rate of this cycle (odometry or gyro), CCW positive")),
        outputs=(Port("x", unit="m", doc="matched position x; NaN: no fix this cycle"),
                 Port("y", unit="m", doc="matched position y; NaN: no fix"),
                 Port("theta", unit="rad", doc="matched heading, not wrapped; NaN: no fix"),
                 Port("sigma", unit="m", range=(0.0, math.inf),
                      doc="standard deviation of the matched position per axis; NaN: no fix"),
                 Port("rms", unit="m", range=(0.0, math.inf),
                      doc="RMS distance of the final pairs (NaN: no match or no pairs)"),
                 Port("matched_fraction", unit="1", range=(0.0, 1.0),
                      doc="pairs per scan point (NaN: no match or no scan points)")),
        params=FEATURE_SCAN_PARAMS + GRID_PARAMS + (
            Param("period", 5.0, range=(1.0, float(MAX_PERIOD)), unit="1",
                  doc="calls from one match to the next [cycles]: the laser's period"),
            Param("iterations", 5.0, range=(0.0, float(MAX_ITERATIONS)), unit="1",
                  doc="alignments per match"),
            Param("max_pair_distance", 0.1, range=(1e-3, 10.0), unit="m",
                  doc="pairs farther apart are dropped; at most a cell keeps the 3 × 3 "
                      "cells' search exact"),
            Param("min_hits", 2.0, range=(1.0, float(MAX_HITS)), unit="1",
                  doc="fewest scan points a cell needs before its mean is a partner"),
            Param("min_pairs", 30.0, range=(3.0, 1e6), unit="1",
                  doc="fewest pairs a match is taken with"),
            Param("accept_fraction", 0.5, range=(0.0, 1.0), unit="1",
                  doc="smallest share of the scan's points paired for a match to be taken"),
            Param("accept_rms", 0.03, range=(0.0, 10.0), unit="m",
                  doc="largest RMS pair distance of a match that is taken"),
            Param("max_correction", 0.2, range=(0.0, 100.0), unit="m",
                  doc="largest shift of the predicted position a taken match makes"),
            Param("max_turn", 0.1, range=(0.0, math.pi), unit="rad",
                  doc="largest turn of the predicted heading a taken match makes"),
            Param("min_sigma", 0.01, range=(1e-6, 100.0), unit="m",
                  doc="least standard deviation of a fix's position (the map's own error); "
                      "above it rms/√pairs"),
        ),
        sizes=(BEAMS,) + GRID_SIZES,
        python=f"{_MODULE}:MapMatcher",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::MapMatcherModule",
    )

    numpy_ports = False

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        merged = {**self.signature.param_defaults(), **params}
        count = int(merged["beams"])
        self._points = ScanPoints(count)
        self._body_x = [0.0] * count
        self._body_y = [0.0] * count
        self._placed_x = [0.0] * count
        self._placed_y = [0.0] * count
        self._grid = PointMap(int(merged["columns"]), int(merged["rows"]), merged["origin_x"],
                              merged["origin_y"], merged["resolution"])
        self._match = ScanMatch(count)
        super().__init__(merged)

    def reset(self) -> None:
        """Forget the map; the next call matches (against nothing) and starts it again."""
        self._grid.reset()
        self._calls = 0
        self._pending = 0

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence[float]) -> None:
        """Write (x [m], y [m], theta [rad], sigma [m], rms [m], matched_fraction [1])."""
        p = self.params
        call = self._calls
        self._calls += 1
        for k in range(6):
            outputs[k] = _NAN
        x, y, theta = float(inputs[1]), float(inputs[2]), float(inputs[3])
        known = math.isfinite(x) and math.isfinite(y) and math.isfinite(theta)
        grid = self._grid
        grid.origin_x, grid.origin_y, grid.resolution = (p["origin_x"], p["origin_y"],
                                                         p["resolution"])
        if self._pending and known:
            # the last call's scan, placed by the estimate the filter made with its fix
            c, s = math.cos(theta), math.sin(theta)
            body_x, body_y = self._body_x, self._body_y
            placed_x, placed_y = self._placed_x, self._placed_y
            for index in range(self._pending):
                bx, by = body_x[index], body_y[index]
                placed_x[index] = c * bx - s * by + x
                placed_y[index] = s * bx + c * by + y
            grid.insert(placed_x, placed_y, self._pending)
        self._pending = 0
        if call % _whole(p["period"], 1, MAX_PERIOD) or not known:
            return
        speed, turn = float(inputs[4]), float(inputs[5])
        if math.isfinite(speed) and math.isfinite(turn):
            heading = theta + 0.5 * turn * dt
            distance = speed * dt
            x += distance * math.cos(heading)
            y += distance * math.sin(heading)
            theta += turn * dt
        points = self._points
        points.update_from(inputs[0], p)
        count = 0
        for index in range(points.count):
            if points.valid[index]:
                self._body_x[count] = points.x[index]
                self._body_y[count] = points.y[index]
                count += 1
        match = self._match
        pairs = match.match(grid, self._body_x, self._body_y, count, (x, y, theta),
                            _whole(p["iterations"], 0, MAX_ITERATIONS),
                            _whole(p["min_hits"], 1, MAX_HITS), p["max_pair_distance"])
        fraction = pairs / count if count else _NAN
        mx, my, mtheta = match.pose
        dx, dy = mx - x, my - y
        limit = p["max_correction"]
        if (pairs >= p["min_pairs"] and fraction >= p["accept_fraction"]
                and match.rms <= p["accept_rms"] and dx * dx + dy * dy <= limit * limit
                and abs(mtheta - theta) <= p["max_turn"]):
            outputs[0], outputs[1], outputs[2] = mx, my, mtheta
            outputs[3] = max(match.rms / math.sqrt(pairs), p["min_sigma"])
        outputs[4], outputs[5] = match.rms, fraction
        self._pending = count
