"""Generate tests/vectors/sensing.json and odometry.json from the book's formulas.

Written without importing the library, and where possible by a different route than the
library takes (circle geometry instead of chord steps, projection instead of triangulation),
so the vectors check the implementation rather than repeat it.
Run: .venv/bin/python tests/vectors/make_sensing_vectors.py
"""

from __future__ import annotations

import json
import math
from pathlib import Path

HERE = Path(__file__).resolve().parent


def encoder_cases() -> list[dict]:
    cases = []
    for ticks, n0, radius in ((4096, 4096, 0.1), (1, 4096, 0.1), (-300, 500, 0.25),
                              (12345, 2048, 0.05), (0, 100, 1.0)):
        turns = ticks / n0
        cases.append({"ticks": ticks, "ticks_per_revolution": n0, "wheel_radius": radius,
                      "angle": turns * 360.0 * math.pi / 180.0,
                      "distance": turns * 2.0 * math.pi * radius})
    return cases


def wheel_speed_cases() -> list[dict]:
    cases = []
    for delta, dt, n0 in ((512, 0.5, 4096), (-20, 0.02, 1000), (3, 0.01, 360)):
        revolutions_per_second = delta / n0 / dt
        cases.append({"delta_ticks": delta, "dt": dt, "ticks_per_revolution": n0,
                      "wheel_speed": revolutions_per_second * 2.0 * math.pi})
    return cases


def time_of_flight_cases() -> list[dict]:
    cases = []
    for temperature, distance in ((20.0, 1.0), (0.0, 3.3), (-10.0, 10.5), (35.0, 0.2)):
        speed = 331.3 + 0.606 * temperature
        cases.append({"temperature": temperature, "speed": speed, "range": distance,
                      "time_of_flight": 2.0 * distance / speed})
    # The book's constant 330 m/s: 3.3 m is a 20 ms round trip; the Polaroid 10.5 m limit.
    cases.append({"temperature": None, "speed": 330.0, "range": 3.3, "time_of_flight": 0.02})
    return cases


def laser_pulse_cases() -> list[dict]:
    c = 299_792_458.0
    # 1 m takes 6.671 ns round trip; a 5 cm counter tick is 0.3336 ns.
    return [{"time_of_flight": t, "range": c * t / 2.0}
            for t in (2.0 / c, 0.1 / c, 1e-9, 53.3e-9)]


def stereo_cases() -> list[dict]:
    cases = []
    for point, baseline, focal in (((1.0, 0.0, 0.05), 0.2, 100.0), ((6.0, 0.5, -0.3), 0.12, 500.0),
                                   ((2.5, -1.2, 0.7), 0.3, 800.0), ((15.0, 2.0, 1.0), 0.5, 640.0)):
        x, y, z = point
        # Angles to each camera (eqs. 3.13, 3.14, 3.18) give the image coordinates.
        left_x = focal * math.tan(math.atan2(baseline / 2.0 - y, x))
        right_x = -focal * math.tan(math.atan2(baseline / 2.0 + y, x))
        left_y = focal * math.tan(math.atan2(z, x))
        cases.append({"left_x": left_x, "right_x": right_x, "left_y": left_y,
                      "baseline": baseline, "focal_length": focal, "point": list(point),
                      "disparity": left_x - right_x,
                      "depth_error_per_pixel": x * x / (baseline * focal)})
    return cases


def stereo_matching_case() -> dict:
    left = [5, 9, 2, 7, 3, 8, 1, 6, 4, 0, 9, 3, 7, 2, 8, 5]
    right = left[2:] + [0, 0]

    def cost(u: int, d: int, power: int) -> int:
        return sum(abs(left[u + i] - right[u + i - d]) ** power for i in (-1, 0, 1))

    return {"left": left, "right": right, "max_disparity": 4, "half_width": 1,
            "sad_u6": [cost(6, d, 1) for d in range(5)],
            "ssd_u6": [cost(6, d, 2) for d in range(5)],
            "sad_u9": [cost(9, d, 1) for d in range(5)],
            "disparity_5_to_13": [2] * 9}


def infrared_cases() -> list[dict]:
    return [{"spot_position": x, "focal_length": f, "baseline": b, "range": f * b / x}
            for x, f, b in ((0.2e-3, 0.01, 0.02), (2.5e-3, 0.01, 0.02), (1e-4, 0.02, 0.015))]


def book_part_cases() -> dict:
    return {
        # ADXL202: duty 62.5 % is +1 g, 50 % is 0 g, 12.5 % per g.
        "adxl202": [{"duty": duty, "g": (duty * 100.0 - 50.0) / 12.5}
                    for duty in (0.625, 0.5, 0.375, 0.55)],
        # Murata ENC-03J: 1.35 V at rest, 0.67 mV per deg/s.
        "murata": [{"voltage": v, "deg_per_s": (v - 1.35) * 1000.0 / 0.67}
                   for v in (1.417, 1.283, 1.551, 1.35)],
        "sagnac": {"rate": math.pi / 180.0, "fiber_length": 1000.0, "coil_diameter": 0.1,
                   "wavelength": 850e-9, "phase": 0.043035, "phase_as_printed": 0.013698},
        "inclinometer": {"force": [-0.854705865, 0.0, 9.769332736], "pitch_deg": 5.0,
                         "roll_deg": 0.0},
        "compass": {"field": [math.cos(-math.pi / 6), math.sin(-math.pi / 6)],
                    "heading_deg": 30.0},
        "encoder_resolution_deg": 360.0 / 4096.0,
    }


def arc_pose(pose: tuple[float, float, float], right: float, left: float,
             track: float) -> tuple[float, float, float]:
    """Exact pose after wheel distances (right, left) via the turning circle's centre."""
    x, y, theta = pose
    turn = (right - left) / track
    if right == left:
        return x + right * math.cos(theta), y + right * math.sin(theta), theta
    radius = track * (right + left) / (2.0 * (right - left))
    centre_x, centre_y = x - radius * math.sin(theta), y + radius * math.cos(theta)
    end = theta + turn
    return centre_x + radius * math.sin(end), centre_y - radius * math.cos(end), end


def odometry_sequences() -> list[dict]:
    sequences = []
    specs = [
        (4096, 0.1, 0.5, [(0, 0), (4000, 5000), (8000, 9000), (9000, 8000), (9000, 9000)]),
        (1000, 0.05, 0.3, [(10, 10), (110, 60), (110, 160), (-40, 10), (-40, -40), (0, 0)]),
        (360, 0.2, 0.8, [(0, 0), (90, 90), (90, 270), (450, 630), (450, 270)]),
    ]
    for n0, radius, track, counts in specs:
        pose = (0.0, 0.0, 0.0)
        poses = [list(pose)]
        for (l0, r0), (l1, r1) in zip(counts[:-1], counts[1:], strict=True):
            right = (r1 - r0) * 2.0 * math.pi * radius / n0
            left = (l1 - l0) * 2.0 * math.pi * radius / n0
            pose = arc_pose(pose, right, left, track)
            poses.append(list(pose))
        sequences.append({"ticks_per_revolution": n0, "wheel_radius": radius,
                          "track_width": track, "ticks": [list(c) for c in counts],
                          "poses": poses})
    return sequences


def dead_reckoning_sequences() -> list[dict]:
    sequences = []
    for dt, speeds, rates in (
        (0.1, [0.0, 0.5, 1.0, 1.0, 1.0, 0.5, 0.0], [0.0, 0.2, 0.4, 0.4, 0.0, -0.3, -0.3]),
        (0.02, [1.0] * 6, [1.0] * 6),
        (0.5, [-0.2, -0.4, 0.3, 0.8], [1.5, -0.5, 0.0, 2.0]),
    ):
        psi, x, y = [0.0], [0.0], [0.0]
        for i in range(1, len(speeds)):
            psi.append(psi[-1] + (rates[i - 1] + rates[i]) * dt / 2.0)
            x.append(x[-1] + (speeds[i - 1] * math.cos(psi[-2])
                              + speeds[i] * math.cos(psi[-1])) * dt / 2.0)
            y.append(y[-1] + (speeds[i - 1] * math.sin(psi[-2])
                              + speeds[i] * math.sin(psi[-1])) * dt / 2.0)
        sequences.append({"dt": dt, "speeds": speeds, "yaw_rates": rates,
                          "poses": [[a, b, c] for a, b, c in zip(x, y, psi, strict=True)]})
    return sequences


def odometry_vectors() -> dict:
    n1, n2, r, d, n0 = 5000, 4000, 0.1, 0.5, 4096
    return {
        "increment": {"right_ticks": n1, "left_ticks": n2, "wheel_radius": r,
                      "track_width": d, "ticks_per_revolution": n0,
                      "turn_deg": 360.0 * (n1 - n2) * r / (d * n0),
                      "distance": (n1 + n2) / 2.0 * 2.0 * math.pi * r / n0},
        "radius_error": {"distance": 6.0, "wheel_radius": 0.1, "radius_error": 0.001,
                         "track_width": 0.5, "heading_error_deg": 6.875493541569879,
                         "heading_error_deg_book": 7.2},
        "gaussian_peak": {"sigma": 0.1, "correct": 1.0 / (math.sqrt(2.0 * math.pi) * 0.1),
                          "as_printed": 1.0 / (math.sqrt(2.0) * 0.1)},
        "tick_sequences": odometry_sequences(),
        "dead_reckoning": dead_reckoning_sequences(),
    }


def main() -> None:
    sensing = {
        "encoder": encoder_cases(),
        "wheel_speed": wheel_speed_cases(),
        "time_of_flight": time_of_flight_cases(),
        "laser_pulse": laser_pulse_cases(),
        "stereo": stereo_cases(),
        "stereo_matching": stereo_matching_case(),
        "infrared": infrared_cases(),
        "book_parts": book_part_cases(),
    }
    (HERE / "sensing.json").write_text(json.dumps(sensing, indent=1) + "\n")
    (HERE / "odometry.json").write_text(json.dumps(odometry_vectors(), indent=1) + "\n")


if __name__ == "__main__":
    main()
