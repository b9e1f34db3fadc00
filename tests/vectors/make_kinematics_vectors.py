"""Generate tests/vectors/kinematics.json from the book's closed forms, never from ib2c.

Every expected value is computed here from the formulas of Berns & von Puttkamer ch. 2 (the
corrected forms where the book prints errata), or taken from its worked numbers, along a
route different from the library's: wheel constraints evaluated from the general eq. 2.21
with the wheel parameters (α, β, γ), ICR geometry for the two-steered omnidrive, the radius
form R = l/tan φ for the car-like drives, the chord form for the arc. Run it to rewrite the
file: `python tests/vectors/make_kinematics_vectors.py`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

OUTPUT = Path(__file__).with_name("kinematics.json")
DEG = math.pi / 180.0


def differential_cases() -> list[dict]:
    params = {"track_width": 0.52, "wheel_radius": 0.08}
    d, r = 0.26, 0.08
    cases = []
    for vx, omega in ((0.7, 0.0), (0.4, -1.3), (-0.2, 2.5), (0.0, 1.0)):
        # Eq. 2.23 solved for the wheel rates.
        cases.append({"direction": "inverse", "input": [vx, 0.0, omega],
                      "expected": [(vx - d * omega) / r, (vx + d * omega) / r]})
    for left, right in ((10.0, 12.0), (-3.0, 4.5)):
        cases.append({"direction": "forward", "input": [left, right],
                      "expected": [0.5 * (r * left + r * right), 0.0,
                                   (-r * left + r * right) / (2 * d)]})
    return [dict(case, kind="differential", params=params) for case in cases]


def tricycle_cases() -> list[dict]:
    # Book-derived K9 vector: l = 1 m, φ = 30°, v' = 1 m/s → v = 0.866025404, ω = 0.5.
    params = {"wheelbase": 1.0, "wheel_radius": 0.5}
    radius = 1.0 / math.tan(30 * DEG)  # R = l cot φ
    speed = 1.0 * math.cos(30 * DEG)  # v = v' cos φ
    cases = [{"direction": "forward", "input": [30 * DEG, 2.0],
              "expected": [speed, 0.0, speed / radius]}]
    for vx, omega in ((1.0, 0.4), (0.5, -0.9)):
        # Radius form: R = v/ω, tan φ = l/R, v' = v/cos φ.
        radius = vx / omega
        steer = math.atan(1.0 / radius)
        cases.append({"direction": "inverse", "input": [vx, 0.0, omega],
                      "expected": [steer, vx / math.cos(steer) / 0.5]})
    return [dict(case, kind="tricycle", params=params) for case in cases]


def ackermann_cases(kind: str, lever_factor: float) -> list[dict]:
    params = {"wheelbase": 2.0, "track_width": 1.2, "wheel_radius": 0.3}
    lever = 2.0 * lever_factor
    cases = []
    for steer, spin in ((20 * DEG, 2.0 / 0.3), (-12 * DEG, 5.0)):
        # R = l/tan φ (eq. 2.45; for the double Ackermann the centre turns on R/2, eq. 2.47).
        radius = 2.0 / math.tan(steer) * lever_factor
        speed = 0.3 * spin
        cases.append({"direction": "forward", "input": [steer, spin],
                      "expected": [speed, 0.0, speed / radius]})
    for vx, omega in ((2.0, 0.5), (-1.0, 0.3)):
        radius = vx / omega
        cases.append({"direction": "inverse", "input": [vx, 0.0, omega],
                      "expected": [math.atan(lever / radius), vx / 0.3]})
    return [dict(case, kind=kind, params=params) for case in cases]


def synchro_cases() -> list[dict]:
    params = {"wheel_radius": 0.1}
    cases = [{"direction": "inverse", "input": [0.3, 0.4, 0.0],
              "expected": [math.atan(0.4 / 0.3), 0.5 / 0.1]},
             {"direction": "forward", "input": [-60 * DEG, 4.0],
              "expected": [0.4 * 0.5, -0.4 * math.sqrt(3) / 2, 0.0]}]
    return [dict(case, kind="synchro", params=params) for case in cases]


def omni_steered_cases() -> list[dict]:
    # Eqs. 2.26-2.27 with the book's β; the command is the rolling direction α + β − 90°.
    d, r = 0.35, 0.09
    alphas = (0.0, 120 * DEG, -120 * DEG)
    params = {"wheel_distance": d, "wheel_radius": r, "wheel_angle1": alphas[0],
              "wheel_angle2": alphas[1], "wheel_angle3": alphas[2]}
    cases = []
    for vx, vy, omega in ((0.4, 0.1, 0.6), (-0.2, 0.5, -1.1), (0.3, -0.3, 0.2)):
        steers, rates = [], []
        for a in alphas:
            beta = math.atan2(math.cos(a) * vx + math.sin(a) * vy,
                              math.sin(a) * vx - math.cos(a) * vy - d * omega)
            rates.append((math.sin(a + beta) * vx - math.cos(a + beta) * vy
                          - d * math.cos(beta) * omega) / r)
            direction = a + beta - math.pi / 2
            steers.append(math.atan2(math.sin(direction), math.cos(direction)))
        cases.append({"direction": "inverse", "input": [vx, vy, omega],
                      "expected": steers + rates})
        cases.append({"direction": "forward", "input": steers + rates,
                      "expected": [vx, vy, omega]})
    return [dict(case, kind="omni_steered", params=params) for case in cases]


def mecanum_cases() -> list[dict]:
    # Eq. 2.21 evaluated per wheel with α from the wheel position, β = 90° − α (all wheels
    # roll along +x) and γ = −45° (FL, RR) or +45° (FR, RL).
    a, b, r = 0.3, 0.2, 0.05
    params = {"half_length": a, "half_width": b, "wheel_radius": r}
    wheels = (((a, b), -45 * DEG), ((a, -b), 45 * DEG), ((-a, b), 45 * DEG),
              ((-a, -b), -45 * DEG))
    cases = []
    for vx, vy, omega in ((1.0, 0.0, 0.0), (0.0, 0.6, 0.0), (0.0, 0.0, 1.5), (0.3, -0.4, 0.8)):
        rates = []
        for (x, y), gamma in wheels:
            alpha = math.atan2(y, x)
            beta = math.pi / 2 - alpha
            dist = math.hypot(x, y)
            rolling = (math.sin(alpha + beta + gamma) * vx - math.cos(alpha + beta + gamma) * vy
                       - math.cos(beta + gamma) * dist * omega)
            rates.append(rolling / (r * math.cos(gamma)))
        cases.append({"direction": "inverse", "input": [vx, vy, omega], "expected": rates})
        cases.append({"direction": "forward", "input": rates, "expected": [vx, vy, omega]})
    return [dict(case, kind="mecanum", params=params) for case in cases]


def omni_two_steered_cases() -> list[dict]:
    # Eqs. 2.50-2.52 (book vector R = 5 m, φ = 30°, v = 1 m/s, d = 0.5 m) and one more.
    d, r = 0.5, 0.1
    params = {"wheel_distance": d, "wheel_radius": r}
    cases = []
    for radius, heading, speed in ((5.0, 30 * DEG, 1.0), (2.0, -70 * DEG, 0.6)):
        x_r, y_r = radius * math.cos(heading), radius * math.sin(heading)
        steers, rates = [], []
        for wheel_y in (d, -d):
            angle = math.atan((y_r - wheel_y) / x_r)
            wheel_radius_to_icr = radius * math.cos(heading) / math.cos(angle)
            steers.append(angle - math.pi / 2)  # the wheel rolls perpendicular to the ICR line
            rates.append(speed * wheel_radius_to_icr / radius / r)
        # The centre moves perpendicular to the ICR ray with ω = v/R (CCW about the ICR).
        body = [speed * math.sin(heading), -speed * math.cos(heading), speed / radius]
        cases.append({"direction": "inverse", "input": body, "expected": steers + rates})
        cases.append({"direction": "forward", "input": steers + rates, "expected": body})
    return [dict(case, kind="omni_two_steered", params=params) for case in cases]


def pose_cases() -> list[dict]:
    cases = []
    for start, (vx, vy, omega), dt in (((0.0, 0.0, 0.0), (1.0, 0.0, 0.5), 0.8),
                                       ((1.0, -2.0, 2.0), (0.4, 0.3, -1.2), 0.5),
                                       ((0.5, 0.5, -0.3), (0.7, -0.2, 0.0), 1.5),
                                       ((0.0, 1.0, 1.0), (0.0, 0.0, 2.0), 0.25)):
        # Chord form (eqs. 2.39-2.43) for a frame turned by δ = atan2(vy, vx), speed |v|.
        speed, offset = math.hypot(vx, vy), math.atan2(vy, vx)
        turn = omega * dt
        chord = speed * dt if turn == 0.0 else 2.0 * (speed / omega) * math.sin(turn / 2)
        direction = start[2] + offset + turn / 2
        cases.append({"method": "arc", "pose": list(start), "velocity": [vx, vy, omega],
                      "dt": dt, "expected": [start[0] + chord * math.cos(direction),
                                             start[1] + chord * math.sin(direction),
                                             start[2] + turn]})
    for start, previous, current, dt in (((0.0, 0.0, 0.0), (1.0, 0.0, 0.2), (1.2, 0.0, 0.6), 0.1),
                                         ((2.0, 1.0, 1.0), (0.5, 0.2, -0.4), (0.3, -0.1, 0.1),
                                          0.2)):
        # Eqs. 4.5-4.7 with the lateral speed rotated in.
        heading = start[2] + (previous[2] + current[2]) * dt / 2
        x = start[0] + (previous[0] * math.cos(start[2]) - previous[1] * math.sin(start[2])
                        + current[0] * math.cos(heading) - current[1] * math.sin(heading)) * dt / 2
        y = start[1] + (previous[0] * math.sin(start[2]) + previous[1] * math.cos(start[2])
                        + current[0] * math.sin(heading) + current[1] * math.cos(heading)) * dt / 2
        cases.append({"method": "trapezoid", "pose": list(start), "previous": list(previous),
                      "velocity": list(current), "dt": dt, "expected": [x, y, heading]})
    return cases


def rotation_cases() -> list[dict]:
    cases = []
    for yaw, pitch, roll in ((0.3, -0.2, 0.1), (2.5, 1.1, -2.9)):
        ca, sa = math.cos(yaw), math.sin(yaw)
        cb, sb = math.cos(pitch), math.sin(pitch)
        cg, sg = math.cos(roll), math.sin(roll)
        # Eq. 2.8, row by row.
        matrix = [ca * cb, ca * sb * sg - sa * cg, ca * sb * cg + sa * sg,
                  sa * cb, sa * sb * sg + ca * cg, sa * sb * cg - ca * sg,
                  -sb, cb * sg, cb * cg]
        cases.append({"kind": "rpy", "angles": [yaw, pitch, roll], "expected": matrix})
    for alpha, beta, gamma in ((0.4, 1.0, -0.7), (-2.0, 2.6, 1.3)):
        ca, sa = math.cos(alpha), math.sin(alpha)
        cb, sb = math.cos(beta), math.sin(beta)
        cg, sg = math.cos(gamma), math.sin(gamma)
        # R_z(α) R_x(β) R_z(γ) (eq. 2.6) expanded by hand.
        matrix = [ca * cg - sa * cb * sg, -ca * sg - sa * cb * cg, sa * sb,
                  sa * cg + ca * cb * sg, -sa * sg + ca * cb * cg, -ca * sb,
                  sb * sg, sb * cg, cb]
        cases.append({"kind": "euler_zxz", "angles": [alpha, beta, gamma], "expected": matrix})
    return cases


def build() -> dict:
    drives = (differential_cases() + tricycle_cases() + ackermann_cases("ackermann", 1.0)
              + ackermann_cases("double_ackermann", 0.5) + synchro_cases()
              + omni_steered_cases() + mecanum_cases() + omni_two_steered_cases())
    return {"drives": drives, "pose": pose_cases(), "rotations": rotation_cases()}


def render() -> str:
    return json.dumps(build(), indent=1, sort_keys=True) + "\n"


if __name__ == "__main__":
    OUTPUT.write_text(render())
