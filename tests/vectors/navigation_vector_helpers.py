"""Plain-Python pieces the navigation skill vector generators share (they never import ib2c).

>>> unicycle((0.0, 0.0, 0.0), 1.0, 0.0, 2.0)
(2.0, 0.0, 0.0)
>>> wall_scan(1, 0.0, 0.0, [((3.0, -1.0), (3.0, 1.0))])
[3.0]
"""

from __future__ import annotations

import math

NAN = float("nan")
INF = float("inf")


def unicycle(pose, v, omega, dt):
    """The exact arc of a unicycle driving (v, ω) for dt."""
    x, y, heading = pose
    if abs(omega) < 1e-12:
        return (x + v * dt * math.cos(heading), y + v * dt * math.sin(heading), heading)
    turned = heading + omega * dt
    radius = v / omega
    return (x + radius * (math.sin(turned) - math.sin(heading)),
            y - radius * (math.cos(turned) - math.cos(heading)), turned)


MARGIN = 1e-9


def clear_of(value, border, what):
    """Fail when a decision's value lies within MARGIN of its border."""
    if math.isfinite(value) and math.isfinite(border) \
            and abs(value - border) <= MARGIN * max(1.0, abs(border)):
        raise ValueError(f"fragile vector: {what} {value!r} is at its border {border!r}")


def json_range(value):
    """NaN as null (JSON has no NaN), anything else as it is."""
    return None if math.isnan(value) else value


def wall_scan(count, first, step, walls, pose=(0.0, 0.0, 0.0)):
    """Ranges of beams from pose against wall segments ((x0, y0), (x1, y1)); inf: no hit."""
    x, y, heading = pose
    ranges = []
    for i in range(count):
        angle = heading + first + i * step
        dx, dy = math.cos(angle), math.sin(angle)
        best = INF
        for (ax, ay), (bx, by) in walls:
            ex, ey = bx - ax, by - ay
            det = ex * dy - ey * dx
            if abs(det) < 1e-12:
                continue
            t = (ex * (ay - y) - ey * (ax - x)) / det
            u = (dx * (ay - y) - dy * (ax - x)) / det
            if t > 0.0 and 0.0 <= u <= 1.0:
                best = min(best, t)
        ranges.append(best)
    return ranges
