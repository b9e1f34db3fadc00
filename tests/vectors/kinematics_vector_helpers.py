"""Plain-Python rules the kinematics skill vector generators share (they never import ib2c):
commands, rate scaling, angles and the case layout.

>>> round(wrap(3.5 * math.pi), 12)
-1.570796326795
"""

from __future__ import annotations

import math

DEG = math.pi / 180.0
NAN = math.nan
INF = math.inf


# ---- shared rules ------------------------------------------------------------------------------

def command(value: float) -> float:
    """A body command as the kinematics sees it: a non-finite one is no command (0)."""
    return value if math.isfinite(value) else 0.0


def scale_rates(rates: list[float], max_rate: float) -> list[float]:
    """All spin rates times one factor so that the largest magnitude is max_rate."""
    finite = [abs(rate) for rate in rates if not math.isnan(rate)]
    peak = max(finite) if finite else 0.0
    if peak <= max_rate:
        return list(rates)
    return [rate * (max_rate / peak) for rate in rates]


def clip(angle: float, limit: float) -> float:
    """A steering angle within ±limit."""
    return max(-limit, min(limit, angle))


def wrap(angle: float) -> float:
    """An angle in (−π, π]."""
    return math.pi - ((math.pi - angle) % (2.0 * math.pi))


def cosine(angle: float) -> float:
    """cos with IEEE semantics: NaN for a non-finite angle (as C's cos)."""
    return math.cos(angle) if math.isfinite(angle) else NAN


def sine(angle: float) -> float:
    """sin with IEEE semantics."""
    return math.sin(angle) if math.isfinite(angle) else NAN


def tangent(angle: float) -> float:
    """tan with IEEE semantics."""
    return math.tan(angle) if math.isfinite(angle) else NAN


def case(name: str, params: dict, steps: list[dict], **extra) -> dict:
    """One vector case."""
    return {"name": name, "params": params, **extra, "dt": 0.02, "steps": steps}


def step(inputs: dict, outputs: dict) -> dict:
    """One step of a case."""
    return {"inputs": inputs, "outputs": outputs}


def json_ready(value):
    """NaN as null (the vector format's NaN); lists element by element."""
    if isinstance(value, dict):
        return {key: json_ready(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [json_ready(item) for item in value]
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


def no_half_turn(angles: list[float]) -> None:
    """Refuse expected rolling directions at ±π, where (−π, π] and atan2's −π may differ."""
    for angle in angles:
        if abs(abs(angle) - math.pi) < 1e-9:
            raise AssertionError(f"rolling direction {angle} lies at ±π; pick other inputs")
