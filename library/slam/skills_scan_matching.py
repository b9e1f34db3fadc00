"""Scan matching in the loop: odometry corrected by ICP against a keyframe scan (book §6.2.2).

`slam.scan_matcher` takes a laser scan (the conventions of
`ib2c.library.sensing.skills_scan`: NaN or negative no measurement, +inf no echo; ranges at
or beyond max_range are no echo too) and the odometry pose (x, y, θ), e.g. from
`localization.dead_reckoning`. Each update:

1. **predict**: the last corrected pose plus the odometry increment since the last update,
   taken in the odometry's own frame: Δ = ⊖odometry_prev ⊕ odometry, predicted =
   corrected_prev ⊕ Δ;
2. **align**: the scan's points dᵢ, placed by the predicted pose, are registered on the
   keyframe's points (in the world) by point-to-point ICP: each point is paired with its
   nearest keyframe point (exact; of equally near ones the lowest index), pairs farther than
   max_pair_distance are dropped, and the closed-form 2-D alignment
   θ = atan2(Σ(x̃ỹ' − ỹx̃'), Σ(x̃x̃' + ỹỹ')), T = m̄ − R(θ) d̄ is solved from the pairs, up to
   `iterations` times or until the pairs' mean squared error is at most mse_threshold;
3. **accept** the aligned pose only when at least three pairs remain, their MSE is at most
   accept_mse and the matched fraction (pairs / scan points) at least accept_fraction;
   otherwise the prediction stands;
4. **keyframe**: the scan, placed by the resulting pose, replaces the keyframe when the pose
   is more than keyframe_distance or keyframe_angle away from the keyframe's pose, or the
   keyframe holds fewer than three points.

A pose that is not finite — odometry with NaN or infinity, or a match lost to overflow —
makes the module start over: it outputs the odometry as it is (NaN mse and matched_fraction)
and takes the next update as a first one.

The first update after a reset takes the odometry pose as it is and the scan as the keyframe;
its mse and matched_fraction are NaN (no match). mse is NaN without pairs, matched_fraction
NaN without scan points. Meant to run at a fraction of the network rate (`every: N`): the
odometry increment covers however long the module slept. It computes on preallocated lists
(no numpy): the nearest keyframe point of a scan point is looked up in a hash of cells as wide
as max_pair_distance (`point_hash`, rebuilt only with the keyframe; a nearest point beyond
that reach is dropped whichever it is), the alignment sums left to right as the C++ counterpart
does (`paired_alignment`). The C++ counterpart searches a k-d tree and allocates nothing.

>>> angles = [math.radians(2.5 + 5.0 * j) for j in range(72)]
>>> room = [min(2.0 / abs(math.cos(a)), 1.5 / abs(math.sin(a))) for a in angles]
>>> matcher = ScanMatcher({"beams": 72, "first_angle": angles[0],
...                        "angle_increment": math.radians(5.0)})
>>> out = [0.0] * 5
>>> matcher.step([room, 0.0, 0.0, 0.0], 0.1, out); out
[0.0, 0.0, 0.0, nan, nan]
>>> matcher.step([room, 0.05, 0.0, 0.01], 0.1, out)     # odometry drifted, the scan did not
>>> [round(v, 9) + 0.0 for v in out]
[0.0, 0.0, 0.0, 0.0, 1.0]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.localization.scan_points import FEATURE_SCAN_PARAMS, ScanPoints, _whole
from ib2c.library.registry import register
from ib2c.library.sensing.skills_scan import BEAMS, RANGES_DOC
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import Module
from ib2c.library.slam.paired_alignment import paired_alignment
from ib2c.library.slam.point_hash import PointHash

_MODULE = "ib2c.library.slam.skills_scan_matching"
_HEADER = "ib2c/skills/scan_matching.hpp"
MIN_PAIRS = 3
"""Fewest pairs an alignment is solved from and a match is accepted with."""
MAX_ITERATIONS = 200
"""Largest admissible iteration cap."""


@register
class ScanMatcher(Module):
    """Odometry corrected by ICP against a keyframe scan (see the module doc)."""

    signature = Signature(
        name="slam.scan_matcher",
        kind=SkillKind.SENSING,
        doc="Scan matching (book §6.2.2, eqs. 6.16–6.30): predicts the pose from the last "
            "corrected pose and the odometry increment, aligns the scan to a keyframe scan by "
            "point-to-point ICP (nearest neighbours, pairs farther than max_pair_distance "
            "dropped, closed-form 2-D alignment), accepts the correction when the MSE and "
            "matched fraction are good enough, and replaces the keyframe when the robot moved "
            "or turned more than keyframe_distance or keyframe_angle; mse and "
            "matched_fraction are NaN when there is no match.",
        inputs=(Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",),
                     doc=RANGES_DOC),
                Port("x", unit="m", doc="odometry position x"),
                Port("y", unit="m", doc="odometry position y"),
                Port("theta", unit="rad", doc="odometry heading, CCW positive, not wrapped")),
        outputs=(Port("x", unit="m", doc="corrected position x in the odometry's world frame"),
                 Port("y", unit="m", doc="corrected position y"),
                 Port("theta", unit="rad", doc="corrected heading, not wrapped"),
                 Port("mse", unit="m^2", range=(0.0, math.inf),
                      doc="mean squared distance of the final pairs (NaN: no pairs)"),
                 Port("matched_fraction", unit="1", range=(0.0, 1.0),
                      doc="pairs per scan point (NaN: no scan points)")),
        params=FEATURE_SCAN_PARAMS + (
            Param("max_pair_distance", 0.3, range=(1e-3, 100.0), unit="m",
                  doc="pairs farther apart are outliers and dropped"),
            Param("iterations", 20.0, range=(0.0, float(MAX_ITERATIONS)), unit="1",
                  doc="most alignments per update"),
            Param("mse_threshold", 1e-6, range=(0.0, 100.0), unit="m^2",
                  doc="ICP stops when the pairs' MSE is at most this"),
            Param("accept_mse", 0.01, range=(0.0, 100.0), unit="m^2",
                  doc="the correction is taken only when the MSE is at most this"),
            Param("accept_fraction", 0.5, range=(0.0, 1.0), unit="1",
                  doc="... and the matched fraction at least this"),
            Param("keyframe_distance", 0.5, range=(0.0, 100.0), unit="m",
                  doc="a new keyframe when the pose moved farther from the keyframe's"),
            Param("keyframe_angle", 0.3, range=(0.0, 2.0 * math.pi), unit="rad",
                  doc="a new keyframe when the heading turned more than this"),
        ),
        sizes=(BEAMS,),
        python=f"{_MODULE}:ScanMatcher",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::ScanMatcherModule",
    )

    numpy_ports = False

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        count = int(params["beams"])
        self._points = ScanPoints(count)
        self._body_x, self._body_y = [0.0] * count, [0.0] * count
        self._placed_x, self._placed_y = [0.0] * count, [0.0] * count
        self._key_x, self._key_y = [0.0] * count, [0.0] * count
        self._nearest = [0] * count
        self._paired = [False] * count
        self._hash = PointHash()
        super().__init__({**self.signature.param_defaults(), **params})

    def reset(self) -> None:
        """Forget the keyframe and the odometry reference."""
        self._started = False
        self._pose = (0.0, 0.0, 0.0)
        self._odometry = (0.0, 0.0, 0.0)
        self._key_pose = (0.0, 0.0, 0.0)
        self.keyframe_size = 0

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence[float]) -> None:
        """Write (x [m], y [m], theta [rad], mse [m²], matched_fraction [1])."""
        p = self.params
        points = self._points
        points.update_from(inputs[0], p)
        count = 0
        for index in range(points.count):
            if points.valid[index]:
                self._body_x[count] = points.x[index]
                self._body_y[count] = points.y[index]
                count += 1
        odometry = (float(inputs[1]), float(inputs[2]), float(inputs[3]))
        mse = fraction = math.nan
        if not self._started:
            self._pose = odometry
            self._started = True
        else:
            predicted = self._predict(odometry)
            pose, pairs, mse = self._align(predicted, count)
            fraction = pairs / count if count else math.nan
            good = pairs >= MIN_PAIRS and mse <= p["accept_mse"] \
                and fraction >= p["accept_fraction"]
            self._pose = pose if good else predicted
        if not all(math.isfinite(v) for v in self._pose):
            # A pose lost to NaN or overflow: start over from the next finite odometry.
            outputs[0], outputs[1], outputs[2] = odometry
            outputs[3] = outputs[4] = math.nan
            self.reset()
            return
        self._odometry = odometry
        self._update_keyframe(count)
        outputs[0], outputs[1], outputs[2] = self._pose
        outputs[3], outputs[4] = mse, fraction

    def _predict(self, odometry: tuple[float, float, float]) -> tuple[float, float, float]:
        last_x, last_y, last_theta = self._odometry
        c, s = math.cos(last_theta), math.sin(last_theta)
        dx, dy = odometry[0] - last_x, odometry[1] - last_y
        forward, left = c * dx + s * dy, -s * dx + c * dy
        x, y, theta = self._pose
        c, s = math.cos(theta), math.sin(theta)
        return (x + (c * forward - s * left), y + (s * forward + c * left),
                theta + (odometry[2] - last_theta))

    def _pair(self, count: int, angle: float, shift_x: float, shift_y: float) -> tuple[int, float]:
        """Pair the placed points moved by (angle, shift) with the keyframe; (pairs, MSE)."""
        c, s = math.cos(angle), math.sin(angle)
        placed_x, placed_y = self._placed_x, self._placed_y
        key_x, key_y = self._key_x, self._key_y
        nearest_of, nearest, paired = self._hash.nearest, self._nearest, self._paired
        limit = self.params["max_pair_distance"]
        limit = limit * limit
        pairs, total = 0, 0.0
        for i in range(count):
            px, py = placed_x[i], placed_y[i]
            mx = c * px - s * py + shift_x
            my = s * px + c * py + shift_y
            k = nearest_of(mx, my)
            nearest[i] = k
            if k < 0:
                paired[i] = False
                continue
            ex, ey = key_x[k] - mx, key_y[k] - my
            squared = ex * ex + ey * ey
            paired[i] = squared <= limit
            if paired[i]:
                total += squared
                pairs += 1
        return pairs, total / pairs if pairs else math.nan

    def _align(self, predicted: tuple[float, float, float], count: int
               ) -> tuple[tuple[float, float, float], int, float]:
        """ICP of the scan placed by `predicted` on the keyframe; (pose, pairs, MSE)."""
        if count == 0 or self.keyframe_size == 0:
            return predicted, 0, math.nan
        if self._hash.reach != self.params["max_pair_distance"]:
            self._hash.build(self._key_x, self._key_y, self.keyframe_size,
                             self.params["max_pair_distance"])
        x, y, theta = predicted
        c, s = math.cos(theta), math.sin(theta)
        for i in range(count):
            bx, by = self._body_x[i], self._body_y[i]
            self._placed_x[i] = c * bx - s * by + x
            self._placed_y[i] = s * bx + c * by + y
        angle = shift_x = shift_y = 0.0
        pairs, mse = self._pair(count, angle, shift_x, shift_y)
        cap = _whole(self.params["iterations"], 0, MAX_ITERATIONS)
        done = 0
        while pairs >= MIN_PAIRS and not mse <= self.params["mse_threshold"] and done < cap:
            angle, shift_x, shift_y = paired_alignment(
                self._key_x, self._key_y, self._placed_x, self._placed_y, self._nearest,
                self._paired, count)
            done += 1
            pairs, mse = self._pair(count, angle, shift_x, shift_y)
        c, s = math.cos(angle), math.sin(angle)
        return ((c * x - s * y + shift_x, s * x + c * y + shift_y, theta + angle), pairs, mse)

    def _update_keyframe(self, count: int) -> None:
        x, y, theta = self._pose
        key_x, key_y, key_theta = self._key_pose
        p = self.params
        if (self.keyframe_size >= MIN_PAIRS
                and not math.hypot(x - key_x, y - key_y) > p["keyframe_distance"]
                and not abs(theta - key_theta) > p["keyframe_angle"]):
            return
        c, s = math.cos(theta), math.sin(theta)
        for i in range(count):
            bx, by = self._body_x[i], self._body_y[i]
            self._key_x[i] = c * bx - s * by + x
            self._key_y[i] = s * bx + c * by + y
        self.keyframe_size = count
        self._key_pose = self._pose
        self._hash.build(self._key_x, self._key_y, count, p["max_pair_distance"])
