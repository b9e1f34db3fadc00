"""Scan correlation in the loop: rotation and shift of each scan against a reference (§6.2.1).

`slam.scan_correlation` runs the book's correlation of laser scans (eqs. 6.1–6.15, see
`ib2c.library.slam.scan_correlation`) between every scan and a reference scan, the first
one after a reset: the angle histograms (pairs `step` beams apart, cyclic, weighted by their
mean distance, modulo π) give the rotation Δα by the centre of gravity of the correlation
peak, searched within |Δα| < max_rotation (a rectangular room's histogram repeats every
quarter turn); the scans turned into the reference's frame (φ + Δα, the corrected sign of
6.7–6.8) give the shifts of the x and y point histograms. The outputs are the pose of the
current scan in the frame of the reference: rotation Δα [rad] and x = m_x·δx, y = m_y·δx [m],
all NaN when the correlation has no positive peak (a scan without pairs).

The book's scanner sits on the turning centre; here a beam's end point is taken from the body
origin (distance |p| and bearing of p = mount + r·(cos φ, sin φ), the scan conventions of
`ib2c.library.sensing.skills_scan`; ranges at or beyond max_range are no echo), so the result
is the body's motion. Histograms are capped at 720 angle bins (δα ≥ 0.25°) and the point
histograms at 4·512 bins (P ≤ 512). It is slow (K² operations for K angle bins) and meant to
run at a fraction of the network rate (`every: N`); the C++ counterpart allocates nothing.

>>> angles = np.radians(np.arange(-180.0, 180.0, 1.0))
>>> room = np.minimum(3.0 / np.abs(np.cos(angles + 0.2)), 2.0 / np.abs(np.sin(angles + 0.2)))
>>> module = ScanCorrelation({"beams": 360, "first_angle": -math.pi,
...                          "angle_increment": math.radians(1.0)})
>>> out = [0.0, 0.0, 0.0]
>>> module.step([room], 0.1, out); [round(v, 9) + 0.0 for v in out]
[0.0, 0.0, 0.0]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

import numpy as np

from ib2c.library.localization.skills_features import (
    FEATURE_SCAN_PARAMS,
    MAX_BINS,
    ScanPoints,
    _whole,
)
from ib2c.library.registry import register
from ib2c.library.sensing.skills_scan import BEAMS, RANGES_DOC
from ib2c.library.signature import Param, Port, Signature, SkillKind
from ib2c.library.skill import Module
from ib2c.library.slam.scan_correlation import correlate_scans

_MODULE = "ib2c.library.slam.skills_scan_correlation"
_HEADER = "ib2c/skills/scan_correlation.hpp"
MAX_HALF_RANGE = 512
"""Largest P: the point histograms have 4P bins."""


@register
class ScanCorrelation(Module):
    """Rotation and shift of each scan against the first scan after a reset (module doc)."""

    signature = Signature(
        name="slam.scan_correlation",
        kind=SkillKind.SENSING,
        doc="Correlation of laser scans (book §6.2.1, eqs. 6.1–6.15): the circular "
            "cross-correlation of the angle histograms gives the rotation (centre of gravity "
            "of the peak between its zero crossings), the correlation of the x and y point "
            "histograms of the scans turned into the reference's frame (φ + Δα, 6.7–6.8 "
            "corrected) the shift; the pose of each scan relative to the first one after a "
            "reset, NaN without a positive correlation peak.",
        inputs=(Port("ranges", unit="m", range=(0.0, math.inf), shape=("beams",),
                     doc=RANGES_DOC),),
        outputs=(Port("rotation", unit="rad", doc="Δα of the scan against the reference"),
                 Port("x", unit="m", doc="Δx in the reference's frame, a whole number of bins"),
                 Port("y", unit="m", doc="Δy in the reference's frame, a whole number of bins")),
        params=FEATURE_SCAN_PARAMS + (
            Param("step", 4.0, range=(1.0, 64.0), unit="1",
                  doc="k: the beams paired in the angle histogram are k apart (cyclic)"),
            Param("angle_bin", math.pi / 180.0, range=(math.pi / MAX_BINS, math.pi / 4),
                  unit="rad", doc="δα; π/δα is rounded to whole bins"),
            Param("max_rotation", math.pi / 4, range=(1e-3, math.pi / 2), unit="rad",
                  doc="the rotation searched, |Δα| below this"),
            Param("point_bin", 0.06, range=(1e-3, 1.0), unit="m",
                  doc="δx of the point histograms, best the range resolution"),
            Param("half_range", 100.0, range=(1.0, float(MAX_HALF_RANGE)), unit="1",
                  doc="P: the maximum range in bins; the histograms hold 4P bins"),
            Param("max_shift", 30.0, range=(1.0, 2.0 * MAX_HALF_RANGE), unit="1",
                  doc="largest shift searched [bins], below 4P"),
        ),
        sizes=(BEAMS,),
        python=f"{_MODULE}:ScanCorrelation",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::ScanCorrelationModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        count = int(params["beams"])
        self._points = ScanPoints(count)
        self._distance = np.zeros(count)
        self._bearing = np.zeros(count)
        self._reference_distance = np.zeros(count)
        self._reference_bearing = np.zeros(count)
        super().__init__({**self.signature.param_defaults(), **params})

    def reset(self) -> None:
        """Forget the reference scan."""
        self._have_reference = False

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence[float]) -> None:
        """Write (rotation [rad], x [m], y [m]) of the scan against the reference."""
        p = self.params
        points = self._points
        points.update_from(inputs[0], p)
        for index in range(points.count):
            if points.valid[index]:
                x, y = points.x[index], points.y[index]
                self._distance[index] = math.sqrt(x * x + y * y)
                self._bearing[index] = math.atan2(y, x)
            else:
                self._distance[index] = self._bearing[index] = math.nan
        if not self._have_reference:
            self._reference_distance[:] = self._distance
            self._reference_bearing[:] = self._bearing
            self._have_reference = True
        half_range = _whole(p["half_range"], 1, MAX_HALF_RANGE)
        with np.errstate(invalid="ignore"):
            result = correlate_scans(
                self._reference_distance, self._reference_bearing, self._distance,
                self._bearing, step=_whole(p["step"], 1, points.count - 1),
                angle_bin=max(p["angle_bin"], math.pi / MAX_BINS),
                max_rotation=p["max_rotation"], point_bin=p["point_bin"],
                half_range=half_range, max_shift=_whole(p["max_shift"], 1, 4 * half_range - 1))
        if math.isnan(result.rotation):
            outputs[0] = outputs[1] = outputs[2] = math.nan
        else:
            outputs[0], outputs[1], outputs[2] = result.rotation, result.x, result.y
