"""A small 2-D world for closed-loop navigation tests: wall segments, a scanner, a unicycle."""

from __future__ import annotations

import math

import numpy as np


def box(x0: float, y0: float, x1: float, y1: float) -> list[tuple[float, float, float, float]]:
    """The four walls of an axis-aligned rectangle."""
    return [(x0, y0, x1, y0), (x1, y0, x1, y1), (x1, y1, x0, y1), (x0, y1, x0, y0)]


def scan(pose, angles, walls, max_range: float) -> np.ndarray:
    """Ray-cast ranges from pose (x, y, φ) at robot-frame angles; inf where nothing is hit."""
    x, y, heading = pose
    out = np.full(len(angles), math.inf)
    for index, angle in enumerate(angles):
        dx, dy = math.cos(heading + angle), math.sin(heading + angle)
        for ax, ay, bx, by in walls:
            ex, ey = bx - ax, by - ay
            denominator = dx * ey - dy * ex
            if abs(denominator) < 1e-12:
                continue
            t = ((ax - x) * ey - (ay - y) * ex) / denominator
            u = ((ax - x) * dy - (ay - y) * dx) / denominator
            if 0.0 <= u <= 1.0 and 0.0 < t < max_range:
                out[index] = min(out[index], t)
    return out


def clearance(point, walls) -> float:
    """Distance from a point to the nearest wall."""
    px, py = point
    best = math.inf
    for ax, ay, bx, by in walls:
        ex, ey = bx - ax, by - ay
        t = min(1.0, max(0.0, ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey)))
        best = min(best, math.hypot(px - ax - t * ex, py - ay - t * ey))
    return best


def move(pose, speed: float, rate: float, dt: float):
    """One exact step of the unicycle x' = v cos φ, y' = v sin φ, φ' = ω (no wrapping)."""
    x, y, heading = pose
    if abs(rate) < 1e-12:
        return (x + speed * dt * math.cos(heading), y + speed * dt * math.sin(heading), heading)
    radius = speed / rate
    new_heading = heading + rate * dt
    return (x + radius * (math.sin(new_heading) - math.sin(heading)),
            y - radius * (math.cos(new_heading) - math.cos(heading)), new_heading)
