"""Actuator limits of a drive: wheel spin rates scaled together, car-like steering clipped.

A drive's inverse kinematics can ask for more than its motors give. `limit_commands` scales
every wheel-spin command down by one common factor so that none exceeds `max_wheel_rate`;
scaling all wheels alike scales the body velocity as a whole, so the path's curvature (the
ratio ω/v) and the direction of travel are kept. Then it clips steering angles to
±`max_steer`, which only car-like drives (`CAR_LIKE_KINDS`) have a mechanical stop for.
`finite_or_zero` is how a body command that is NaN or infinite enters the kinematics: as 0,
so a missing command stops that degree of freedom instead of poisoning every wheel with NaN.
The same functions exist in C++ (`ib2c/skills/kinematics_modules.hpp`), with the spin and
steer commands given as contiguous index ranges.

>>> commands = [6.0, 14.0]
>>> limit_commands(commands, spin=(0, 1), steer=(), max_wheel_rate=7.0, max_steer=1.0)
[3.0, 7.0]
"""

from __future__ import annotations

import math
from collections.abc import MutableSequence, Sequence
from typing import TypeVar

__all__ = ["CAR_LIKE_KINDS", "finite_or_zero", "limit_commands"]

CAR_LIKE_KINDS: tuple[str, ...] = ("tricycle", "ackermann", "double_ackermann")
"""Drive kinds whose steering angle has a mechanical limit (`max_steer`)."""

Commands = TypeVar("Commands", bound=MutableSequence[float])


def finite_or_zero(value: float) -> float:
    """`value` when it is finite, else 0.0: a non-finite body command counts as no command.

    Args:
        value: one body command component [m/s or rad/s].

    Returns:
        `value` as a float, or 0.0 for NaN and ±inf.

    >>> finite_or_zero(0.5), finite_or_zero(float("nan")), finite_or_zero(-math.inf)
    (0.5, 0.0, 0.0)
    """
    return float(value) if math.isfinite(value) else 0.0


def limit_commands(commands: Commands, spin: Sequence[int], steer: Sequence[int],
                   max_wheel_rate: float, max_steer: float) -> Commands:
    """Scale the spin-rate commands together to `max_wheel_rate`; clip steering angles.

    The largest magnitude of the commands at `spin` is found (NaN entries are skipped); when
    it exceeds `max_wheel_rate`, every spin command is multiplied by max_wheel_rate / peak.
    Then every command at `steer` is clipped to [−max_steer, max_steer]. Infinite limits
    change nothing. Operates in place, allocates nothing.

    Args:
        commands: actuator commands of one cycle, changed in place [rad/s, rad].
        spin: indices of the wheel-spin commands [rad/s].
        steer: indices of the steering angles to clip [rad]; empty for drives without a
            steering stop.
        max_wheel_rate: largest admissible spin rate of any wheel [rad/s], > 0 or inf.
        max_steer: largest admissible steering magnitude [rad], ≥ 0 or inf.

    Returns:
        `commands`.

    >>> limit_commands([1.2, 10.0], spin=(1,), steer=(0,), max_wheel_rate=4.0, max_steer=0.5)
    [0.5, 4.0]
    >>> limit_commands([-3.0, 2.0], (0, 1), (), math.inf, math.inf)
    [-3.0, 2.0]
    """
    peak = 0.0
    for k in spin:
        magnitude = abs(commands[k])
        if magnitude > peak:
            peak = magnitude
    if peak > max_wheel_rate:
        scale = max_wheel_rate / peak
        for k in spin:
            commands[k] = commands[k] * scale
    for k in steer:
        commands[k] = min(max(commands[k], -max_steer), max_steer)
    return commands
