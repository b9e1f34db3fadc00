"""A URDF for the 3-D backend, generated from a robot description, one layout per drive type.

The chassis (`base_link`, origin at the kinematic centre) is a box or cylinder of the body's
size and mass. Wheels are links on `continuous` joints about their axles; steered wheels sit
under a `steer` link on a `continuous` joint about the vertical (omnidirectional and synchro
drives) or a `revolute` joint limited to ±max_steer (tricycle, Ackermann). Wheels carry no
collision geometry: the chassis glides on the ground and the drive is imposed by the
kinematic constraint (see `pybullet_backend`), so Mecanum rollers are not modelled — they are
approximated by the Mecanum drive's kinematic constraint.

>>> from ib2c.designer.robot_description import RobotSpec
>>> robot = RobotSpec.model_validate({"robot": "r", "drive": {"kind": "differential",
...     "track_width": 0.3, "wheel_radius": 0.05}, "body": {"radius": 0.15}})
>>> [name for name, _, _ in wheel_layout(robot)]
['left', 'right']
>>> robot_urdf(robot).count("<joint ")
2
"""

from __future__ import annotations

import math

from ib2c.designer.robot_description import RobotSpec


def wheel_layout(robot: RobotSpec) -> list[tuple[str, tuple[float, float], bool]]:
    """(name, (x, y) position [m], steered) of every wheel in the body frame."""
    kind = robot.drive.kind
    p = robot.drive_params()
    body = robot.body
    half_width = 0.5 * (float(body.width) if body.shape == "box" else 2.0 * float(body.radius))
    if kind == "differential":
        return [("left", (0.0, 0.5 * p["track_width"]), False),
                ("right", (0.0, -0.5 * p["track_width"]), False)]
    if kind == "tricycle":
        rear = 0.8 * half_width
        return [("front", (p["wheelbase"], 0.0), True), ("rear_left", (0.0, rear), False),
                ("rear_right", (0.0, -rear), False)]
    if kind in ("ackermann", "double_ackermann"):
        half = 0.5 * p["track_width"]
        return [("front_left", (p["wheelbase"], half), True),
                ("front_right", (p["wheelbase"], -half), True),
                ("rear_left", (0.0, half), kind == "double_ackermann"),
                ("rear_right", (0.0, -half), kind == "double_ackermann")]
    if kind == "mecanum":
        length, width = p["half_length"], p["half_width"]
        return [("front_left", (length, width), False), ("front_right", (length, -width), False),
                ("rear_left", (-length, width), False), ("rear_right", (-length, -width), False)]
    if kind == "synchro":
        radius = 0.6 * half_width
        return [(f"wheel{k + 1}", (radius * math.cos(a), radius * math.sin(a)), True)
                for k, a in enumerate((0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0))]
    if kind == "omni_steered":
        d = p["wheel_distance"]
        angles = [p.get(f"wheel_angle{k}", a) for k, a in
                  ((1, 0.5 * math.pi), (2, 7.0 * math.pi / 6.0), (3, 11.0 * math.pi / 6.0))]
        return [(f"wheel{k + 1}", (d * math.cos(a), d * math.sin(a)), True)
                for k, a in enumerate(angles)]
    if kind == "omni_two_steered":
        d = p["wheel_distance"]
        return [("wheel1", (0.0, d), True), ("wheel2", (0.0, -d), True)]
    raise ValueError(f"no wheel layout for drive kind {kind!r}")


RIGID_WHEEL_KINDS = ("tricycle", "ackermann", "double_ackermann", "synchro")
"""Drives with more wheels than commands: their wheels' joints follow the body's motion."""


def wheel_motion(layout: list[tuple[str, tuple[float, float], bool]], vx: float, vy: float,
                 omega: float, steer: list[float], rates: list[float]) -> None:
    """Steering angle and spin rate of every wheel rolling with the body velocity, in place.

    A wheel at (x, y) moves with the rigid body, (vx − ω y, vy + ω x); a steered wheel turns
    along that velocity, folded into [−π/2, π/2] with a signed spin (a steering stop keeps a
    car's wheel from flipping by π when it reverses), a fixed one rolls with its x part. So an
    Ackermann car's front wheels take φ_L and φ_R and its rear wheels the speeds of eq. 2.46
    rather than the virtual centre wheel's command. A wheel at rest keeps its angle.

    Args:
        layout: `wheel_layout` of the robot.
        vx: forward velocity of the kinematic centre [m/s].
        vy: leftward velocity [m/s].
        omega: yaw rate [rad/s].
        steer: every wheel's steering angle [rad], updated.
        rates: every wheel's ground speed [m/s], filled.

    >>> steer, rates = [0.0, 0.0], [0.0, 0.0]
    >>> wheel_motion([("front", (1.0, 0.0), True), ("rear", (0.0, 0.0), False)], -1.0, 0.0,
    ...              -1.0, steer, rates)
    >>> [round(a, 12) for a in steer], [round(v, 12) for v in rates]
    ([0.785398163397, 0.0], [-1.414213562373, -1.0])
    """
    for k, (_, (x, y), steered) in enumerate(layout):
        wheel_vx, wheel_vy = vx - omega * y, vy + omega * x
        if not steered:
            rates[k] = wheel_vx
            continue
        if wheel_vx != 0.0 or wheel_vy != 0.0:
            angle = math.atan2(wheel_vy, wheel_vx)
            steer[k] = angle - math.copysign(math.pi, angle) if abs(angle) > 0.5 * math.pi \
                else angle
        sign = -1.0 if math.cos(steer[k]) * wheel_vx + math.sin(steer[k]) * wheel_vy < 0.0 \
            else 1.0
        rates[k] = sign * math.hypot(wheel_vx, wheel_vy)


def _inertial(mass: float, ixx: float, iyy: float, izz: float, x: float = 0.0, y: float = 0.0,
              z: float = 0.0) -> str:
    return (f'<inertial><origin xyz="{x!r} {y!r} {z!r}"/><mass value="{mass!r}"/>'
            f'<inertia ixx="{ixx!r}" ixy="0" ixz="0" iyy="{iyy!r}" iyz="0" izz="{izz!r}"/>'
            f'</inertial>')


def robot_urdf(robot: RobotSpec) -> str:
    """The URDF text of the robot (deterministic: same description, same text)."""
    body = robot.body
    mass, height = body.mass, body.height
    wheel_radius = robot.drive_params().get("wheel_radius", 0.05)
    z = wheel_radius + 0.5 * height
    cx, cy = body.center
    if body.shape == "circle":
        radius = float(body.radius)  # type: ignore[arg-type]
        geometry = f'<cylinder radius="{radius!r}" length="{height!r}"/>'
        izz = 0.5 * mass * radius * radius
        ixx = mass * (3.0 * radius * radius + height * height) / 12.0
        iyy = ixx
    else:
        length, width = float(body.length), float(body.width)  # type: ignore[arg-type]
        geometry = f'<box size="{length!r} {width!r} {height!r}"/>'
        izz = mass * (length * length + width * width) / 12.0
        ixx = mass * (width * width + height * height) / 12.0
        iyy = mass * (length * length + height * height) / 12.0
    origin = f'<origin xyz="{cx!r} {cy!r} {z!r}"/>'
    parts = [f'<?xml version="1.0"?>\n<robot name="{robot.robot}">',
             f'<link name="base_link">{_inertial(mass, ixx, iyy, izz, cx, cy, z)}'
             f'<visual>{origin}<geometry>{geometry}</geometry></visual>'
             f'<collision>{origin}<geometry>{geometry}</geometry></collision></link>']
    small = 1e-4
    wheel = (f'<visual><origin rpy="{-0.5 * math.pi!r} 0 0"/><geometry>'
             f'<cylinder radius="{wheel_radius!r}" length="0.03"/></geometry></visual>')
    limit = robot.limits.max_steer
    car_like = robot.drive.kind in ("tricycle", "ackermann", "double_ackermann")
    for name, (x, y), steered in wheel_layout(robot):
        parent = "base_link"
        xyz = f"{x!r} {y!r} {wheel_radius!r}"
        if steered:
            joint = "revolute" if car_like else "continuous"
            bounds = f'<limit lower="{-limit!r}" upper="{limit!r}" effort="100" velocity="10"/>' \
                if car_like else ""
            parts.append(f'<link name="{name}_steer">{_inertial(0.05, small, small, small)}</link>')
            parts.append(f'<joint name="{name}_steer" type="{joint}"><parent link="{parent}"/>'
                         f'<child link="{name}_steer"/><origin xyz="{xyz}"/><axis xyz="0 0 1"/>'
                         f'{bounds}</joint>')
            parent, xyz = f"{name}_steer", "0 0 0"
        parts.append(f'<link name="{name}_wheel">{_inertial(0.05, small, small, small)}{wheel}'
                     f'</link>')
        parts.append(f'<joint name="{name}_wheel" type="continuous"><parent link="{parent}"/>'
                     f'<child link="{name}_wheel"/><origin xyz="{xyz}"/><axis xyz="0 1 0"/>'
                     f'</joint>')
    parts.append("</robot>\n")
    return "\n".join(parts)
