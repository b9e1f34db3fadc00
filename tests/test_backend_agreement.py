import math

import pytest

from ib2c.designer.robot_description import RobotSpec
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.world_description import WorldSpec

# Both backends drive the chassis with the same force-limited velocity servo, so on a free
# run they agree to the first tick's acceleration: 2 cm and 0.05 rad over 2 s.
POSITION_TOLERANCE = 0.02
HEADING_TOLERANCE = 0.05


def robot(kind: str, **drive) -> RobotSpec:
    return RobotSpec.model_validate({"robot": "r", "drive": {"kind": kind, **drive},
                                     "body": {"radius": 0.18, "mass": 4.0},
                                     "sensors": {"laser": {"type": "laser", "sigma": 0.0,
                                                           "resolution": 0.0}}})


def run(backend_name, spec, body_velocity, seconds=2.0):
    world = WorldSpec.model_validate({"world": "w", "walls": [{"from": [3, -2], "to": [3, 2]}]})
    backend = make_backend(backend_name, spec, world, 0.02)
    try:
        backend.reset(0)
        readings = {}
        for _ in range(round(seconds / 0.02)):
            readings = backend.step(backend.drive.inverse(*body_velocity))
        return backend.pose(), readings["laser.min"]
    finally:
        backend.close()


@pytest.mark.parametrize("spec", [
    robot("differential", track_width=0.3, wheel_radius=0.05),
    robot("mecanum", half_length=0.15, half_width=0.12, wheel_radius=0.04),
], ids=["differential", "mecanum"])
@pytest.mark.parametrize("velocity", [(0.5, 0.0, 0.0), (0.0, 0.0, 1.0), (0.3, 0.0, 0.5)],
                         ids=["straight", "turn", "arc"])
def test_pymunk_and_pybullet_agree(spec, velocity):
    (x1, y1, h1), laser1 = run("pymunk", spec, velocity)
    (x2, y2, h2), laser2 = run("pybullet", spec, velocity)
    assert math.hypot(x1 - x2, y1 - y2) < POSITION_TOLERANCE
    assert abs(math.remainder(h1 - h2, 2 * math.pi)) < HEADING_TOLERANCE
    assert laser1 == pytest.approx(laser2, abs=POSITION_TOLERANCE + 0.01)


def test_straight_run_matches_the_commanded_distance():
    (x, y, heading), laser = run("pybullet", robot("differential", track_width=0.3,
                                                   wheel_radius=0.05), (0.5, 0.0, 0.0))
    assert x == pytest.approx(1.0, abs=0.01) and abs(y) < 1e-3
    assert laser == pytest.approx(3.0 - 0.05 - 1.0, abs=0.02)  # wall face at 2.95 m


def test_urdf_is_generated_for_every_drive_kind():
    from ib2c.runtime.backends.urdf import robot_urdf
    from tests.test_robot_description import DRIVES

    for kind, params in DRIVES.items():
        spec = RobotSpec.model_validate({"robot": kind, "drive": {"kind": kind, **params},
                                         "body": {"radius": 0.3}})
        text = robot_urdf(spec)
        assert text.count("_wheel\" type=\"continuous\"") >= 2
        if kind in ("synchro", "omni_steered", "tricycle", "ackermann"):
            assert "_steer\"" in text
