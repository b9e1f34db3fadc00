"""Shared vectors of `kinematics.relative_target`, computed independently of the library.

The point is rotated into the body frame with the rotation matrix R(θ)ᵀ (book eq. 2.1 in the
plane) with the matrix written out, its bearing is the angle of the body-frame point (0 at
the point itself), its distance the length of the body-frame vector.

Run: `python tests/vectors/make_frame_skill_vectors.py`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

OUT = Path(__file__).resolve().parent / "skills"
NAN = math.nan


def seen(target, pose):
    tx, ty = target
    x, y, theta = pose
    r = ((math.cos(theta), -math.sin(theta)), (math.sin(theta), math.cos(theta)))
    dx, dy = tx - x, ty - y
    bx = r[0][0] * dx + r[1][0] * dy  # Rᵀ d
    by = r[0][1] * dx + r[1][1] * dy
    if any(math.isnan(v) for v in (*target, *pose)):
        # The distance does not depend on the heading; everything else does.
        distance = NAN if any(math.isnan(v) for v in (tx, ty, x, y)) else math.dist(target,
                                                                                    (x, y))
        return {"distance": distance, "bearing": NAN, "body_x": NAN, "body_y": NAN}
    bearing = math.atan2(by, bx) if (bx, by) != (0.0, 0.0) else 0.0
    return {"distance": math.sqrt(bx * bx + by * by), "bearing": bearing,
            "body_x": bx, "body_y": by}


def case(name, items):
    steps = [{"inputs": {"target_x": t[0], "target_y": t[1], "x": p[0], "y": p[1],
                         "theta": p[2]}, "outputs": seen(t, p)} for t, p in items]
    return {"name": name, "params": {}, "dt": 0.02, "steps": steps}


def cases():
    quarter = math.pi / 2
    return [
        case("axes", [((2.0, 0.0), (0.0, 0.0, 0.0)), ((0.0, 2.0), (0.0, 0.0, 0.0)),
                      ((0.0, 2.0), (0.0, 0.0, quarter)), ((-1.0, 0.0), (0.0, 0.0, quarter))]),
        case("a tour", [((3.3, 2.9), (1.0, 1.0, 0.0)), ((4.7, 2.9), (3.1, 2.7, 0.3)),
                        ((5.2, 1.9), (4.6, 2.95, -1.2)), ((1.0, 1.0), (1.2, 4.8, -2.9)),
                        ((6.3, 3.7), (6.25, 2.4, 1.62))]),
        case("headings beyond ±π", [((1.0, 1.0), (0.0, 0.0, 7.0)),
                                    ((1.0, -1.0), (0.5, 0.5, -9.5))]),
        case("at the point, and NaN", [((1.0, 1.0), (1.0, 1.0, 0.4)),
                                      ((NAN, 1.0), (0.0, 0.0, 0.0)),
                                      ((1.0, 1.0), (0.0, 0.0, NAN))]),
    ]


def _clean(value):
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    return None if isinstance(value, float) and math.isnan(value) else value


def main() -> None:
    data = {"skill": "kinematics.relative_target",
            "source": "tests/vectors/make_frame_skill_vectors.py: x_b = R(θ)ᵀ(p − t), bearing "
                      "atan2 of x_b, distance |x_b| (book §2.1)",
            "cases": _clean(cases())}
    (OUT / "kinematics.relative_target.json").write_text(json.dumps(data, indent=1) + "\n",
                                                         encoding="utf-8")


if __name__ == "__main__":
    main()
