"""Plain-Python pieces the scan skill vector generators share (they never import ib2c):
fragility guards, box worlds and ray-cast laser scans.

>>> cast(box_walls(-1.0, -1.0, 2.0, 1.0), 0.0, 0.0, 0.0, 8.0)
2.0
"""

from __future__ import annotations

import math
import random

NAN = float("nan")
INF = float("inf")
MARGIN = 1e-9
"""Discrete decisions (a border, a threshold, the larger of two) must be clear by this much, so
rounding differences between implementations cannot flip them."""


def clear_of(value, border, what):
    """Fail when `value` lies within MARGIN (relative beyond 1) of a decision's `border`."""
    if math.isfinite(value) and math.isfinite(border) \
            and abs(value - border) <= MARGIN * max(1.0, abs(border)):
        raise ValueError(f"fragile vector: {what} {value!r} is at its border {border!r}")


def clear_whole(value, what):
    """Fail when `value` lies within MARGIN of a whole number (a bin border of a floor)."""
    clear_of(value, float(round(value)), what)


# --- worlds and scans ---------------------------------------------------------------------

def box_walls(x0, y0, x1, y1):
    """The four walls of an axis-parallel rectangle."""
    return [((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)), ((x1, y1), (x0, y1)), ((x0, y1), (x0, y0))]


def cast(walls, ox, oy, angle, max_range):
    """Distance along a ray to the first wall, max_range if none is nearer."""
    dx, dy = math.cos(angle), math.sin(angle)
    best = max_range
    for (ax, ay), (bx, by) in walls:
        ex, ey = bx - ax, by - ay
        det = dx * (-ey) - dy * (-ex)
        if abs(det) < 1e-15:
            continue
        rx, ry = ax - ox, ay - oy
        t = (rx * (-ey) - ry * (-ex)) / det
        u = (dx * ry - dy * rx) / det
        if t > 1e-12 and -1e-12 <= u <= 1 + 1e-12 and t < best:
            best = t
    return best


def laser_scan(walls, pose, mount, first_deg, increment_deg, beams, max_range, noise=0.0,
               seed=0):
    """Ranges of a laser at `mount` (x, y, yaw_deg) on a robot at `pose` (x, y, theta_deg)."""
    rng = random.Random(seed)
    px, py, theta = pose[0], pose[1], math.radians(pose[2])
    ox = px + math.cos(theta) * mount[0] - math.sin(theta) * mount[1]
    oy = py + math.sin(theta) * mount[0] + math.cos(theta) * mount[1]
    ranges = []
    for i in range(beams):
        body = mount[2] + first_deg + i * increment_deg
        r = cast(walls, ox, oy, theta + math.radians(body), max_range)
        if noise and r < max_range:
            r = r + rng.gauss(0.0, noise)
        ranges.append(r)
    return ranges


def laser_params(first_deg, increment_deg, mount=(0.0, 0.0, 0.0)):
    return {"first_angle": math.radians(first_deg), "angle_increment": math.radians(increment_deg),
            "mount_x": mount[0], "mount_y": mount[1], "mount_yaw": math.radians(mount[2])}


def body_directions(first_deg, increment_deg, yaw_deg, beams):
    """Beam directions in the body frame [deg], exact for the whole-degree layouts used."""
    return [yaw_deg + first_deg + i * increment_deg for i in range(beams)]


def wrap_degrees(value):
    """A direction in [−180, 180) [deg]."""
    return (value + 180.0) % 360.0 - 180.0
