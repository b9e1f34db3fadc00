"""Generate the shared test vectors for localization and behaviour skills.

The numbers come from the book's formulas (corrected where the errata say so), hand
geometry and plain numpy matrix algebra. This script deliberately imports nothing from
`ib2c`, so the vectors are an independent check on the library.

Run: `.venv/bin/python tests/vectors/make_localization_vectors.py`
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


# ---------------------------------------------------------------- behaviour skills
def _clip(x: float, lo: float, hi: float) -> float:
    return float(np.clip(x, lo, hi))


def _wrap(angle: float) -> float:
    """(−π, π] by the arctangent of the unit vector (a different route than the library)."""
    w = math.atan2(math.sin(angle), math.cos(angle))
    return math.pi if w <= -math.pi + 1e-15 else w


def _ramp(x: float, x0: float, x1: float) -> float:
    if x0 == x1:
        return 0.0 if x < x0 else 1.0
    return _clip((x - x0) / (x1 - x0), 0.0, 1.0)


def behaviour_cases() -> list[dict]:
    cases = []

    def add(skill, params, inputs, iota, outputs, rating):
        cases.append({"skill": skill, "params": params, "inputs": inputs, "iota": iota,
                      "outputs": outputs, "rating": rating, "activity": iota * rating})

    # turn to object, book eqs. 8.7-8.10, with omega = omega_max * rot
    p = {"beta_max": 0.8, "omega_max": 1.2}
    for beta, iota in [(0.0, 1.0), (0.4, 0.5), (-0.2, 1.0), (1.5, 0.7), (-3.0, 1.0),
                       (2 * math.pi + 0.1, 1.0), (0.8, 0.3)]:
        b = _wrap(beta)
        rot = -1.0 if b < -p["beta_max"] else (1.0 if b > p["beta_max"] else b / p["beta_max"])
        h = abs(b) / p["beta_max"] if abs(b) <= p["beta_max"] else 1.0
        add("behaviour.turn_to_bearing", p, [beta], iota, [p["omega_max"] * rot], h)

    p = {"d_stop": 0.3, "d_slow": 1.0}
    for d, iota in [(2.0, 1.0), (1.0, 1.0), (0.65, 0.8), (0.3, 1.0), (0.0, 0.5), (0.475, 1.0)]:
        r = 0.0 if d >= 1.0 else (1.0 if d <= 0.3 else (1.0 - d) / 0.7)
        add("behaviour.stop_at_distance", p, [d], iota, [0.0], r)

    p = {"d_target": 0.5, "side": 1.0, "k_distance": 2.0, "k_angle": 1.5, "omega_max": 1.0,
         "distance_tolerance": 0.2, "angle_tolerance": 0.5}
    for side in (1.0, -1.0):
        q = dict(p, side=side)
        for d, psi, iota in [(0.5, 0.0, 1.0), (0.6, 0.0, 1.0), (0.4, 0.1, 0.5),
                             (2.0, 0.0, 1.0), (0.5, math.pi - 0.2, 1.0), (0.55, -0.1, 0.9)]:
            psi_line = psi - math.pi * round(psi / math.pi)
            omega = _clip(side * 2.0 * (d - 0.5) + 1.5 * psi_line, -1.0, 1.0)
            r = min(1.0, max(abs(d - 0.5) / 0.2, abs(psi_line) / 0.5))
            add("behaviour.keep_wall_distance", q, [d, psi], iota, [omega], r)

    p = {"stop_distance": 0.3, "margin": 0.1}
    for ds, iota in [([2.0, 1.0, 3.0], 1.0), ([2.0, 0.25, 3.0], 1.0), ([0.35, 1.0, 3.0], 0.6),
                     ([5.0, 5.0, 0.4], 1.0), ([5.0, 5.0, 0.3], 1.0), ([math.inf] * 3, 1.0)]:
        m = min(ds)
        r = 1.0 if m <= 0.3 else (0.0 if m >= 0.4 else (0.4 - m) / 0.1)
        add("behaviour.emergency_stop", p, ds, iota, [0.0], r)
    return cases


def _clean(obj):
    """JSON has no infinity: encode ±inf as the strings "inf"/"-inf"."""
    if isinstance(obj, float) and math.isinf(obj):
        return "inf" if obj > 0 else "-inf"
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    if isinstance(obj, np.floating):
        return float(obj)
    return obj


def main() -> None:
    (HERE / "behaviours.json").write_text(
        json.dumps(_clean({"cases": behaviour_cases()}), indent=1) + "\n")


if __name__ == "__main__":
    main()
