import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from ib2c.cli.main import main
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import RobotSpec, load_robot
from ib2c.runtime.backends.base import make_backend
from ib2c.runtime.binding import Actuation, BindingError
from ib2c.runtime.simulation import Simulation
from ib2c.runtime.world_description import WorldSpec, load_world


def simulate(network, robot, world, seconds, seed=0, backend="pymunk", **bindings):
    ir = build(network).ir
    sim = Simulation(Interpreter(ir), make_backend(backend, load_robot(robot), load_world(world),
                                                   ir.dt),
                     trace_columns=ir.trace_columns(), network=ir.name, **bindings)
    return sim.run(seconds, seed=seed), sim


def test_robot_stops_before_the_wall_it_drives_at():
    # grouped_drive cruises at 0.3 m/s; its safety group halts it as the front clearance
    # falls towards d_stop = 0.5 m (ramp from 2·d_stop): it must stand still, short of the wall.
    result, sim = simulate("examples/03_grouped_drive/network.yaml",
                           "examples/robots/diff_small.yaml", "examples/worlds/corridor.yaml", 20)
    x_final = result.trajectory[-1, 0]
    wall_face, radius = 4.45, 0.18
    assert result.collisions == 0
    assert 0.3 < wall_face - radius - x_final < 1.0
    assert abs(result.trajectory[-1, 0] - result.trajectory[-50, 0]) < 1e-3
    assert result.trajectory[200, 0] > 1.0  # it did drive first


def test_turn_to_target_converges():
    result, sim = simulate("examples/02_priority_arbitration/network.yaml",
                           "examples/02_priority_arbitration/robot.yaml",
                           "examples/worlds/open_box.yaml", 8)
    x, y, heading = result.trajectory[-1]
    goal = math.atan2(1.0 - y, -2.0 - x)
    assert abs(math.remainder(heading - goal, 2 * math.pi)) < 0.1
    assert math.hypot(x, y) < 0.05  # it turned on the spot


def test_same_seed_gives_bit_identical_files_and_another_seed_does_not(tmp_path):
    args = ["sim", "examples/01_turn_and_stop/network.yaml", "--robot",
            "examples/01_turn_and_stop/robot.yaml", "--world", "examples/worlds/corridor.yaml",
            "--seconds", "4", "--no-plots"]
    for name, seed in (("a", "7"), ("b", "7"), ("c", "8")):
        assert main([*args, "--seed", seed, "-o", str(tmp_path / name)]) == 0
    for file in ("trace.mcap", "trace.csv", "inputs.csv", "trajectory.csv"):
        assert (tmp_path / "a" / file).read_bytes() == (tmp_path / "b" / file).read_bytes()
    assert (tmp_path / "a" / "inputs.csv").read_bytes() != \
        (tmp_path / "c" / "inputs.csv").read_bytes()


@pytest.mark.parametrize("seconds", ["0", "-1", "nan", "inf"])
def test_sim_refuses_a_duration_that_is_not_positive_and_finite(tmp_path, capsys, seconds):
    with pytest.raises(SystemExit) as stop:
        main(["sim", "examples/01_turn_and_stop/network.yaml", "--robot",
              "examples/01_turn_and_stop/robot.yaml", f"--seconds={seconds}", "--no-plots",
              "-o", str(tmp_path)])
    assert stop.value.code == 2
    assert "is not a positive finite number of seconds" in capsys.readouterr().err


def test_sim_reports_a_failing_node_in_one_line(tmp_path, capsys, monkeypatch):
    from ib2c.designer.execution.interpreter import CycleError

    def fail(self, inputs):
        raise CycleError(self.cycle, "stop", ZeroDivisionError("division by zero"))

    monkeypatch.setattr(Interpreter, "step_values", fail)
    assert main(["sim", "examples/01_turn_and_stop/network.yaml", "--robot",
                 "examples/01_turn_and_stop/robot.yaml", "--seconds", "1", "--no-plots",
                 "--controller", "interpreter", "-o", str(tmp_path)]) == 1
    assert capsys.readouterr().err.strip() == (
        "ib2c: cycle 0: node `stop` failed: ZeroDivisionError: division by zero")


def test_trace_replays_through_ib2c_trace(tmp_path):
    assert main(["sim", "examples/01_turn_and_stop/network.yaml", "--robot",
                 "examples/01_turn_and_stop/robot.yaml", "--world",
                 "examples/worlds/corridor.yaml", "--seconds", "3", "-o", str(tmp_path)]) == 0
    assert main(["trace", "examples/01_turn_and_stop/network.yaml", "--inputs",
                 str(tmp_path / "inputs.csv"), "-o", str(tmp_path / "replay.csv")]) == 0
    assert (tmp_path / "replay.csv").read_text() == (tmp_path / "trace.csv").read_text()
    with open(tmp_path / "trace.csv") as stream:
        header = next(csv.reader(stream))
    assert header[:3] == ["cycle", "v", "rot"] and "stop.target_rating" in header
    assert (tmp_path / "trajectory.png").stat().st_size > 10_000


def test_mcap_holds_every_channel(tmp_path):
    from mcap.reader import make_reader

    assert main(["sim", "examples/03_grouped_drive/network.yaml", "--robot",
                 "examples/robots/diff_small.yaml", "--seconds", "1", "--no-plots",
                 "-o", str(tmp_path)]) == 0
    with open(tmp_path / "trace.mcap", "rb") as stream:
        topics = {channel.topic: 0 for channel in make_reader(stream).get_summary().channels
                  .values()}
    assert {"/ib2c/inputs", "/ib2c/outputs", "/ib2c/behaviours", "/ib2c/pose",
            "/ib2c/scan/laser"} <= set(topics)


def test_sensor_rates_hold_readings_between_updates():
    result, _ = simulate("examples/03_grouped_drive/network.yaml",
                         "examples/robots/diff_small.yaml", "examples/worlds/corridor.yaml", 2)
    column = result.readings.index("laser.min")
    laser = np.array([row[column] for row in result.reading_rows])
    # 10 Hz laser, 50 Hz control: a new value at most every fifth cycle.
    changes = np.flatnonzero(np.diff(laser) != 0.0) + 1
    assert len(changes) > 5 and (np.diff(changes) % 5 == 0).all()
    assert len(result.scans) == 20


def test_unbound_input_names_the_readings():
    with pytest.raises(BindingError, match="`distance`.*--bind distance=READING"):
        simulate("examples/01_turn_and_stop/network.yaml", "examples/robots/diff_small.yaml",
                 "examples/worlds/corridor.yaml", 1)


def test_actuation_limits_keep_the_curvature():
    robot = RobotSpec.model_validate({"robot": "r", "drive": {"kind": "differential",
                                                             "track_width": 0.4,
                                                             "wheel_radius": 0.1},
                                      "body": {"radius": 0.25},
                                      "limits": {"max_wheel_rate": 4.0, "max_speed": 2.0}})
    actuation = Actuation(robot, ("v", "omega"))
    left, right = actuation.commands({"v": 1.0, "omega": 1.0})
    # Unlimited: (1 ∓ 0.2)/0.1 = 8 and 12 rad/s; scaled together so the faster wheel is at 4.
    assert (left, right) == pytest.approx((8.0 / 3.0, 4.0))
    # A body command computed already is used as given: v = 0.2 m/s, ω = 0 → 0.2/0.1 = 2 rad/s.
    assert actuation.commands({"v": 1.0, "omega": 1.0}, (0.2, 0.0, 0.0)).tolist() == \
        pytest.approx([2.0, 2.0])
    with pytest.raises(BindingError):
        Actuation(robot, ("speed",))


def test_bumper_reports_contact_and_collisions_are_counted():
    robot = load_robot("examples/robots/diff_small.yaml")
    world = WorldSpec.model_validate({"world": "w", "walls": [{"from": [1, -1], "to": [1, 1]}]})
    backend = make_backend("pymunk", robot, world, 0.02)
    readings = backend.reset(0)
    assert readings["bump"] == 0.0
    for _ in range(150):
        readings = backend.step(backend.drive.inverse(0.3, 0.0, 0.0))
    assert readings["bump"] == 1.0 and backend.collisions >= 1
    assert backend.pose()[0] == pytest.approx(1.0 - 0.05 - 0.18, abs=0.02)


EXPLORER = Path("examples/robots/diff_explorer.yaml")
RAW = """ib2c: 1
network: raw
robot: {robot}
inputs:
  laser: {{unit: m, range: [0, 6], shape: [robot.sensors.laser.beams]}}
  sonar: {{unit: m, shape: [robot.sensors.sonar.count]}}
  wheels: {{unit: "1", shape: [2]}}
  gyro: {{unit: rad/s}}
  field_x: {{unit: T}}
  field_y: {{unit: T}}
  go: {{kind: activity}}
sensing:
  sectors:
    skill: sensing.scan_clearances
    inputs: {{ranges: laser}}
    params: {{first_angle: -robot.sensors.laser.field_of_view / 2,
              angle_increment: robot.sensors.laser.field_of_view / (robot.sensors.laser.beams - 1),
              mount_x: "robot.sensors.laser.pose[0]", body_radius: robot.body.radius}}
behaviours:
  cruise:
    stimulation: go
    inputs: {{f: sectors.front}}
    outputs: {{v: 0.2}}
    rating: ramp(f, 1, 0.3)
    activity: iota
  turn:
    stimulation: 1
    outputs: {{omega: 0.3}}
    rating: 0
    activity: iota
actuation:
  drive:
    skill: kinematics.differential.inverse
    inputs: {{v: cruise.v, omega: turn.omega}}
    params: {{track_width: robot.drive.track_width, wheel_radius: robot.drive.wheel_radius,
              max_wheel_rate: robot.limits.max_wheel_rate}}
outputs:
  left: drive.left
  right: drive.right
"""


def test_raw_vector_readings_in_and_wheel_rates_out(tmp_path):
    from mcap.reader import make_reader

    from ib2c.designer.resolve import build as build_network

    path = tmp_path / "raw.yaml"
    path.write_text(RAW.format(robot=EXPLORER.resolve()))
    ir = build_network(path).ir
    assert ir is not None
    assert main(["sim", str(path), "--world", "examples/worlds/open_box.yaml", "--seconds",
                 "1", "--no-plots", "-o", str(tmp_path / "out")]) == 0
    header = (tmp_path / "out" / "inputs.csv").read_text().splitlines()[0].split(",")
    assert header == ([f"laser[{k}]" for k in range(181)] + [f"sonar[{k}]" for k in range(12)]
                      + ["wheels[0]", "wheels[1]", "gyro", "field_x", "field_y", "go"])
    with open(tmp_path / "out" / "trace.mcap", "rb") as stream:
        messages = [m for _, _, m in make_reader(stream).iter_messages(topics=["/ib2c/inputs"])]
    first = json.loads(messages[-1].data)
    assert len(first["laser"]) == 181 and len(first["sonar"]) == 12 and len(first["wheels"]) == 2
    # the network drives its wheels itself, so the body command recorded is their motion
    trajectory = np.loadtxt(tmp_path / "out" / "trajectory.csv", delimiter=",", skiprows=1)
    assert (np.abs(trajectory[5:, 7] - 0.3) < 1e-9).all()  # omega from the wheel rates
    assert trajectory[-1, 5] > 0.1  # vx from them too


def test_a_vector_input_needs_a_vector_reading_of_its_length(tmp_path):
    robot = EXPLORER.resolve()
    text = RAW.format(robot=robot).replace("shape: [robot.sensors.sonar.count]", "shape: [8]")
    path = tmp_path / "raw.yaml"
    path.write_text(text)
    ir = build(path).ir
    sim_robot = load_robot(EXPLORER)
    backend = make_backend("pymunk", sim_robot, WorldSpec(world="empty"), ir.dt)
    with pytest.raises(BindingError, match="`sonar` is a vector of 8, but reading `sonar`"):
        Simulation(Interpreter(ir), backend, trace_columns=ir.trace_columns(), network=ir.name)
    path.write_text(RAW.format(robot=robot).replace("  gyro: {unit: rad/s}\n",
                                                    "  gyro: {unit: rad/s, shape: [3]}\n"))
    ir = build(path).ir
    with pytest.raises(BindingError, match="`gyro` is a vector of 3, but reading `gyro`.* is "
                                           "a scalar"):
        Simulation(Interpreter(ir), backend, trace_columns=ir.trace_columns(), network=ir.name)


def test_the_command_runs_its_loop_with_the_start_ups_objects_frozen(tmp_path):
    # The collector's full passes in the loop skip what the start-up made (`gc.freeze`).
    import subprocess
    import sys

    program = (
        "import gc, sys\n"
        "import ib2c.runtime.simulation as simulation\n"
        "run = simulation.Simulation.run\n"
        "def counted(self, *args, **kwargs):\n"
        "    print(gc.get_freeze_count() > 1000)\n"
        "    return run(self, *args, **kwargs)\n"
        "import atexit\n"
        "atexit.register(lambda: print(gc.get_freeze_count()))\n"
        "simulation.Simulation.run = counted\n"
        "from ib2c.cli.main import main\n"
        "sys.exit(main(sys.argv[1:]))\n")
    done = subprocess.run(
        [sys.executable, "-c", program, "sim", "examples/05_flagship_explorer/network.yaml",
         "--world", "examples/worlds/two_rooms.yaml", "--seconds", "0.5", "--no-plots",
         "-o", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    # frozen in the loop, and collected as before once it is over
    assert done.stdout.splitlines()[0] == "True" and done.stdout.splitlines()[-1] == "0"
