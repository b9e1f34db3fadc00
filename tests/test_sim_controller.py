"""The simulation loop's shortcuts change no number: generated controller, cached readings."""

import math

import numpy as np
import pytest

from ib2c.cli.main import main
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.generated_controller import GeneratedController
from ib2c.runtime.readings import Readings
from ib2c.runtime.sensor_suite import Truth
from ib2c.runtime.world_description import load_world

FLAGSHIP = "examples/05_flagship_explorer/network.yaml"
TWO_ROOMS = "examples/worlds/two_rooms.yaml"
FILES = ("trace.mcap", "trace.csv", "inputs.csv", "trajectory.csv")


@pytest.mark.parametrize("network, seconds", [(FLAGSHIP, "6"),
                                              ("examples/06_mapping_explorer/network.yaml", "3"),
                                              ("examples/08_planned_explorer/network.yaml", "3")])
def test_generated_controller_writes_the_interpreters_bytes(tmp_path, network, seconds):
    # The estimate, the compared poses, maps and plans come through `signal`, `map_images` and
    # `plans` of the generated controller: every file must be the interpreter's, byte for byte.
    args = ["sim", network, "--world", TWO_ROOMS, "--seconds", seconds, "--no-plots"]
    for controller in ("interpreter", "python"):
        assert main([*args, "--controller", controller, "-o", str(tmp_path / controller)]) == 0
    for name in FILES:
        assert (tmp_path / "interpreter" / name).read_bytes() == \
            (tmp_path / "python" / name).read_bytes(), name


def test_generated_controller_signals_are_the_interpreters():
    ir = build(FLAGSHIP).ir
    assert ir is not None
    interpreter, generated = Interpreter(ir), GeneratedController(ir)
    keys = [key for key in interpreter.slots.index if "." in key and not key.startswith(
        ("param:", "state:"))]
    rng = np.random.default_rng(3)
    columns = sum(shape[0] if shape else 1 for shape in interpreter.input_shapes)
    checked = 0
    for _ in range(5):
        inputs = list(rng.uniform(0.2, 3.0, columns))
        interpreter.step_values(inputs)
        generated.step_values(inputs)
        assert generated.row() == interpreter.row()
        for key in keys:
            if key in generated.locals:
                a, b = interpreter.signal(key), generated.signal(key)
                assert a == b or (math.isnan(a) and math.isnan(b)), key
                checked += 1
    assert checked > 5 * 50  # module outputs, behaviour outputs and meta signals


def test_cached_sector_clearances_equal_a_fresh_computation():
    # The laser and sonar run at 10 Hz, the loop at 50 Hz: four cycles in five reuse the
    # clearances. Each cycle they must equal what the readings compute from the scans afresh.
    ir = build(FLAGSHIP).ir
    assert ir is not None and ir.robot is not None
    robot = load_robot(ir.robot)
    backend = make_backend("pymunk", robot, load_world(TWO_ROOMS), ir.dt)
    fresh = Readings(robot, backend.world, backend.suite)
    readings = backend.reset(0)
    reused = 0
    for _ in range(40):
        reused += not backend.suite.ranges_updated
        truth = Truth(backend.time, backend.pose(), backend.velocity(), backend.contacts(),
                      backend.cast)
        expected = fresh.compute(truth, ranges_changed=True)
        for name, _ in fresh.sectors:
            assert readings[name] == expected[name], name
        readings = backend.step(np.array([2.0, 4.0]))
    backend.close()
    assert reused >= 30
