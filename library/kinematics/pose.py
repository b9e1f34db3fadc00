"""Planar pose integration from body-frame velocities (book §2.2.4, §2.3.1, §4.1).

The book integrates the robot-frame velocity as if it were world-frame (eqs. 2.35–2.37);
here it is rotated by the heading first: ẋ = v_x cos θ − v_y sin θ, ẏ = v_x sin θ + v_y cos θ.

>>> [round(v, 12) for v in integrate_arc(0.0, 0.0, 0.0, 1.0, 0.0, math.pi / 2, 1.0)]
[0.636619772368, 0.636619772368, 1.570796326795]
"""

from __future__ import annotations

import math

_SERIES_LIMIT = 1e-4


def body_to_world_velocity(heading: float, vx: float, vy: float) -> tuple[float, float]:
    """World-frame velocity (ẋ, ẏ) [m/s] of a body moving with (vx, vy) [m/s] at `heading` [rad].

    >>> [round(v, 12) for v in body_to_world_velocity(math.pi / 2, 1.0, 0.0)]
    [0.0, 1.0]
    """
    c, s = math.cos(heading), math.sin(heading)
    return vx * c - vy * s, vx * s + vy * c


def integrate_euler(x: float, y: float, heading: float, vx: float, vy: float, omega: float,
                    dt: float) -> tuple[float, float, float]:
    """One forward-Euler step (eq. 2.34 with the body velocity rotated into the world frame).

    Args:
        x: world x [m].
        y: world y [m].
        heading: world heading θ [rad].
        vx: body forward velocity [m/s].
        vy: body leftward velocity [m/s].
        omega: yaw rate [rad/s].
        dt: step [s].

    Returns:
        The new pose (x [m], y [m], θ [rad]).

    >>> integrate_euler(0.0, 0.0, math.pi, 1.0, 0.0, 0.0, 2.0)[:2]
    (-2.0, 2.4492935982947064e-16)
    """
    world_x, world_y = body_to_world_velocity(heading, vx, vy)
    return x + world_x * dt, y + world_y * dt, heading + omega * dt


def _arc_factors(turn: float) -> tuple[float, float]:
    """(sin Δθ / Δθ, (1 − cos Δθ) / Δθ), by their Taylor series near Δθ = 0."""
    if abs(turn) < _SERIES_LIMIT:
        square = turn * turn
        return 1.0 - square / 6.0 * (1.0 - square / 20.0), turn / 2.0 * (1.0 - square / 12.0)
    half_sine = math.sin(0.5 * turn)
    return math.sin(turn) / turn, 2.0 * half_sine * half_sine / turn


def integrate_arc(x: float, y: float, heading: float, vx: float, vy: float, omega: float,
                  dt: float) -> tuple[float, float, float]:
    """Exact pose after moving `dt` with constant body velocity (vx, vy, ω).

    The body sweeps the arc Δθ = ω dt; in the start frame the displacement is
    dt·[[sinc, −c], [c, sinc]]·(vx, vy) with sinc = sin Δθ / Δθ and c = (1 − cos Δθ)/Δθ —
    the book's chord form (eqs. 2.42–2.43) written without R = v/ω, so straight driving
    (ω → 0) needs no special case.

    Args:
        x: world x [m].
        y: world y [m].
        heading: world heading θ [rad].
        vx: body forward velocity [m/s].
        vy: body leftward velocity [m/s].
        omega: yaw rate [rad/s].
        dt: step [s].

    Returns:
        The new pose (x [m], y [m], θ [rad]).

    >>> integrate_arc(1.0, 2.0, 0.0, 0.5, 0.0, 0.0, 2.0)
    (2.0, 2.0, 0.0)
    """
    turn = omega * dt
    along, across = _arc_factors(turn)
    local_x = (along * vx - across * vy) * dt
    local_y = (across * vx + along * vy) * dt
    world_x, world_y = body_to_world_velocity(heading, local_x, local_y)
    return x + world_x, y + world_y, heading + turn


def integrate_trapezoid(x: float, y: float, heading: float,
                        previous: tuple[float, float, float],
                        current: tuple[float, float, float],
                        dt: float) -> tuple[float, float, float]:
    """One trapezoid dead-reckoning step (eqs. 4.5–4.7, heading first, lateral speed added).

    θ_i = θ_{i−1} + (ω_{i−1} + ω_i) dt/2, then x and y by the trapezoid of the world-frame
    velocities at θ_{i−1} and θ_i.

    Args:
        x: world x [m].
        y: world y [m].
        heading: world heading θ_{i−1} [rad].
        previous: body velocity (vx [m/s], vy [m/s], ω [rad/s]) at the start of the step.
        current: body velocity (vx [m/s], vy [m/s], ω [rad/s]) at the end of the step.
        dt: step [s].

    Returns:
        The new pose (x [m], y [m], θ [rad]).

    >>> integrate_trapezoid(0.0, 0.0, 0.0, (1.0, 0.0, 0.0), (3.0, 0.0, 0.0), 1.0)
    (2.0, 0.0, 0.0)
    """
    new_heading = heading + 0.5 * (previous[2] + current[2]) * dt
    start_x, start_y = body_to_world_velocity(heading, previous[0], previous[1])
    end_x, end_y = body_to_world_velocity(new_heading, current[0], current[1])
    return (x + 0.5 * (start_x + end_x) * dt, y + 0.5 * (start_y + end_y) * dt, new_heading)
