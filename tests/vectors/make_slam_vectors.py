"""Generate the shared vectors of the SLAM library in `tests/vectors/slam/`.

One file per computation: `alignment`, `scan_correlation`, `uncertainty` and
`loop_candidates`. This script imports nothing from `ib2c`, and every expected value takes
another route than the library does:

- alignment (6.19–6.30): the optimal rotation from Horn's unit quaternion, the eigenvector of
  the largest eigenvalue of the symmetric 4×4 matrix N built from H (the library takes the SVD
  of H and guards against reflections); in 2-D also θ = atan2(Σ(x̃ỹ' − ỹx̃'), Σ(x̃x̃' + ỹỹ'))
  with explicit centring and math.fsum. The mirrored sets are cases where V Uᵀ is a
  reflection;
- scan correlation (6.1–6.15): the catalogue's rectangular room, ray-cast with plain loops; the
  histograms are dictionaries of bins, the correlations double loops, the zero crossings
  walked by hand (walls on bin borders make the refined lag of the catalogue's cases
  sensitive to rounding, see `correlation_cases`);
- uncertainty (6.47): Σ = σ_r² u uᵀ + (r σ_b)² v vᵀ with u the line of sight and v across
  it, the eigenvalues and axis of a 2×2 matrix in closed form, ½·atan2(2b, a − c);
- loop candidates (B4): the catalogue's nodes, distances by math.dist.

Tolerances: 1e-9 for rotations and translations, exact for lags and indices.

Run: `.venv/bin/python tests/vectors/make_slam_vectors.py` (`--check` only compares).
"""

from __future__ import annotations

import json
import math
import random
import sys
from pathlib import Path

import numpy as np
from freshness import write_or_check  # beside this script

HERE = Path(__file__).resolve().parent / "slam"


def _json(value):
    """NaN → null, numpy numbers → floats, recursively."""
    if isinstance(value, dict):
        return {k: _json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json(v) for v in value]
    if isinstance(value, np.ndarray):
        return _json(value.tolist())
    if isinstance(value, bool | str) or value is None:
        return value
    if isinstance(value, int | np.integer):
        return int(value)
    value = float(value)
    return None if math.isnan(value) else value


# ---------------------------------------------------------------- alignment
def horn_rotation(model, data):
    """The rotation maximising Σ m̃ᵀ R d̃ from Horn's unit quaternion.

    In 2-D the quaternion is restricted to turns about z, q = (w, 0, 0, z): a free 3-D
    quaternion could turn the plane over, which in the plane is a reflection.
    """
    m, d = np.array(model, dtype=float), np.array(data, dtype=float)
    m = m - m.mean(axis=0)
    d = d - d.mean(axis=0)
    s = d.T @ m  # s[a][b] = Σ d_a m_b
    if len(s) == 2:
        n2 = np.array([[s[0, 0] + s[1, 1], s[0, 1] - s[1, 0]],
                       [s[0, 1] - s[1, 0], -s[0, 0] - s[1, 1]]])
        values, vectors = np.linalg.eigh(n2)
        w, z = vectors[:, int(np.argmax(values))]
        angle = 2.0 * math.atan2(z, w)
        return np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    n = np.array([
        [s[0, 0] + s[1, 1] + s[2, 2], s[1, 2] - s[2, 1], s[2, 0] - s[0, 2], s[0, 1] - s[1, 0]],
        [s[1, 2] - s[2, 1], s[0, 0] - s[1, 1] - s[2, 2], s[0, 1] + s[1, 0], s[2, 0] + s[0, 2]],
        [s[2, 0] - s[0, 2], s[0, 1] + s[1, 0], -s[0, 0] + s[1, 1] - s[2, 2], s[1, 2] + s[2, 1]],
        [s[0, 1] - s[1, 0], s[2, 0] + s[0, 2], s[1, 2] + s[2, 1], -s[0, 0] - s[1, 1] + s[2, 2]],
    ])
    values, vectors = np.linalg.eigh(n)
    w, x, y, z = vectors[:, int(np.argmax(values))]
    return np.array([
        [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z]])


def planar_angle(model, data):
    n = len(model)
    mx = math.fsum(p[0] for p in model) / n
    my = math.fsum(p[1] for p in model) / n
    dx = math.fsum(p[0] for p in data) / n
    dy = math.fsum(p[1] for p in data) / n
    cross = math.fsum((d[0] - dx) * (m[1] - my) - (d[1] - dy) * (m[0] - mx)
                      for m, d in zip(model, data, strict=True))
    dot = math.fsum((d[0] - dx) * (m[0] - mx) + (d[1] - dy) * (m[1] - my)
                    for m, d in zip(model, data, strict=True))
    return math.atan2(cross, dot)


def _rotation_3d(rng):
    q = np.array([rng.gauss(0, 1) for _ in range(4)])
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([
        [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z]])


def alignment_cases():
    rng = random.Random(7)
    cases = []
    for name, dimension, count, noise, mirror in (
            ("2-D exact", 2, 25, 0.0, False), ("2-D noisy", 2, 40, 0.02, False),
            ("3-D exact", 3, 30, 0.0, False), ("3-D noisy", 3, 50, 0.01, False),
            ("2-D mirrored: V Uᵀ is a reflection", 2, 20, 0.0, True),
            ("3-D mirrored: V Uᵀ is a reflection", 3, 20, 0.0, True)):
        data = np.array([[rng.uniform(-3, 3) for _ in range(dimension)] for _ in range(count)])
        if dimension == 2:
            angle = rng.uniform(-math.pi, math.pi)
            rotation = np.array([[math.cos(angle), -math.sin(angle)],
                                 [math.sin(angle), math.cos(angle)]])
        else:
            rotation = _rotation_3d(rng)
        shift = np.array([rng.uniform(-2, 2) for _ in range(dimension)])
        model = data @ rotation.T + shift
        if mirror:
            model[:, 0] = -model[:, 0]
        model = model + np.array([[rng.gauss(0, noise) for _ in range(dimension)]
                                  for _ in range(count)])
        best = horn_rotation(model.tolist(), data.tolist())
        if dimension == 2:
            angle = planar_angle(model.tolist(), data.tolist())
            assert abs(math.atan2(best[1, 0], best[0, 0]) - angle) < 1e-12
        translation = model.mean(axis=0) - best @ data.mean(axis=0)
        cases.append({"name": name, "model": model, "data": data, "rotation": best,
                      "translation": translation,
                      "reflection": bool(mirror)})
    return cases


# ---------------------------------------------------------------- scan correlation (B2)
ROOM = (-3.02, -2.03, 5.01, 1.98)


def room_ranges(pose, beams=720):
    x0, y0, x1, y1 = ROOM
    px, py, heading = pose
    ranges, angles = [], []
    for i in range(beams):
        angle = -math.pi + i * 2 * math.pi / beams
        c, s = math.cos(heading + angle), math.sin(heading + angle)
        hits = []
        if c > 0:
            hits.append((x1 - px) / c)
        if c < 0:
            hits.append((x0 - px) / c)
        if s > 0:
            hits.append((y1 - py) / s)
        if s < 0:
            hits.append((y0 - py) / s)
        ranges.append(min(hits))
        angles.append(angle)
    return ranges, angles


def angle_votes(ranges, angles, step, bins):
    votes = dict.fromkeys(range(bins), 0.0)
    n = len(ranges)
    for i in range(n):
        j = (i + step) % n
        ax, ay = ranges[i] * math.cos(angles[i]), ranges[i] * math.sin(angles[i])
        bx, by = ranges[j] * math.cos(angles[j]), ranges[j] * math.sin(angles[j])
        direction = math.atan2(by - ay, bx - ax) % math.pi
        votes[int(direction // (math.pi / bins)) % bins] += 0.5 * (ranges[i] + ranges[j])
    return [votes[k] for k in range(bins)]


def rotation_peak(h0, h1, limit):
    k = len(h0)
    a = [v - math.fsum(h0) / k for v in h0]
    b = [v - math.fsum(h1) / k for v in h1]

    def r(m):
        return math.fsum(a[j] * b[(j - m) % k] for j in range(k)) / (2 * k)

    peak = max(range(-limit + 1, limit), key=r)
    low = peak
    while r(low - 1) > 0:
        low -= 1
    high = peak
    while r(high + 1) > 0:
        high += 1
    lags = range(low, high + 1)
    centre = math.fsum(r(m) * m for m in lags) / math.fsum(r(m) for m in lags)
    return peak, centre, low, high


def shift_peak(values_0, values_1, width, half, max_shift):
    def histogram(values):
        counts = dict.fromkeys(range(-half, half), 0)
        for v in values:
            n = math.floor(v / width)
            if -half <= n < half:
                counts[n] += 1
        return counts

    h0, h1 = histogram(values_0), histogram(values_1)
    mean0 = sum(h0.values()) / (2 * half)
    mean1 = sum(h1.values()) / (2 * half)

    def q(m):
        return math.fsum((h0[n] - mean0) * (h1[n - m] - mean1) for n in h0 if n - m in h1)

    return max(range(-max_shift, max_shift + 1), key=q)


def correlation_cases():
    """The catalogue's two cases from P0 = (0, 0, 0), and one with the room off the bin borders.

    From P0 = (0, 0, 0) the walls run at exactly 0° and 90°, on bin borders, so the bin of a
    vote there hangs on the last bit of a cosine: the refined lag of those cases is only
    compared to half a bin. With P0 turned by 0.5° the walls fall on bin centres and every
    number is compared tightly.
    """
    cases = []
    for name, start, pose, tight in (
            ("case 1", (0.0, 0.0, 0.0), (0.60, 0.30, 10.0), False),
            ("case 2", (0.0, 0.0, 0.0), (0.45, -0.20, -7.0), False),
            ("walls on bin centres", (0.2, -0.3, 0.5), (0.7, 0.1, 8.5), True)):
        r0, a0 = room_ranges((start[0], start[1], math.radians(start[2])))
        r1, a1 = room_ranges((pose[0], pose[1], math.radians(pose[2])))
        h0, h1 = angle_votes(r0, a0, 4, 180), angle_votes(r1, a1, 4, 180)
        peak, centre, low, high = rotation_peak(h0, h1, 45)
        turn = math.radians(centre)
        shifts = []
        for axis in (math.cos, math.sin):
            v0 = [r * axis(a) for r, a in zip(r0, a0, strict=True)]
            v1 = [r * axis(a + turn) for r, a in zip(r1, a1, strict=True)]
            shifts.append(shift_peak(v0, v1, 0.06, 200, 30))
        cases.append({"name": name, "start": [start[0], start[1], math.radians(start[2])],
                      "pose": [pose[0], pose[1], math.radians(pose[2])],
                      "peak_lag": peak, "rotation_lag": centre, "zero_run": [low, high],
                      "shift_x": shifts[0], "shift_y": shifts[1],
                      "lag_tolerance": 1e-9 if tight else 0.5})
    return cases


# ---------------------------------------------------------------- uncertainty (B5)
def ellipse(a, b, c):
    """Eigenvalues (small, large) and major-axis direction of [[a, b], [b, c]]."""
    middle, radius = 0.5 * (a + c), math.hypot(0.5 * (a - c), b)
    return middle - radius, middle + radius, 0.5 * math.atan2(2 * b, a - c)


def uncertainty_cases():
    r, direction, sigma_r, sigma_b = 29.34, 0.75, 0.1, math.radians(1.0)
    u = (math.cos(direction), math.sin(direction))
    v = (-u[1], u[0])
    along, across = sigma_r ** 2, (r * sigma_b) ** 2
    cov = [[along * u[i] * u[j] + across * v[i] * v[j] for j in range(2)] for i in range(2)]
    cases = [{"name": "FastSLAM first sighting", "range": r, "direction": direction,
              "range_sigma": sigma_r, "bearing_sigma": sigma_b, "covariance": cov}]
    rounded = [[round(x, 4) for x in row] for row in cov]
    for name, matrix in (("Σ rounded to 4 decimals (the catalogue's eigenvalues)", rounded),
                         ("the book's rounded Σ", [[0.13, -0.13], [-0.13, 0.14]])):
        cases.append({"name": name, "covariance": matrix})
    for case in cases:
        (a, b), (_, c) = case["covariance"]
        small, large, axis = ellipse(a, b, c)
        case.update({"eigenvalues": [small, large], "major_axis": axis})
    return cases


# ---------------------------------------------------------------- loop candidates (B4)
def loop_cases():
    nodes = [(0, 0), (1, 0), (2, 0), (3, 0), (4, 0), (4, 1), (4, 2), (4, 3), (3, 3), (2, 3),
             (1, 3), (0, 3), (0, 2), (0, 1.1), (0.3, 0.2)]
    radius, exclude = 0.8, 3
    new = nodes[-1]
    found = sorted((math.dist(p, new), k) for k, p in enumerate(nodes[:len(nodes) - 1 - exclude])
                   if math.dist(p, new) <= radius)
    return [{"name": "catalogue B4", "nodes": nodes, "radius": radius, "exclude_last": exclude,
             "candidates": [[k, d] for d, k in found]}]


def render() -> dict[str, str]:
    files = {"alignment": alignment_cases(), "scan_correlation": correlation_cases(),
             "uncertainty": uncertainty_cases(), "loop_candidates": loop_cases()}
    return {name: json.dumps({"source": f"tests/vectors/make_slam_vectors.py: {name}",
                              "cases": _json(cases)}, indent=1, ensure_ascii=False) + "\n"
            for name, cases in files.items()}


def main(argv: list[str]) -> int:
    return write_or_check({HERE / f"{name}.json": text for name, text in render().items()},
                          argv)

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
