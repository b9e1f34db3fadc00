# An iRobot Create 2 driven through its Open Interface (docs/create2.md):
#   ib2c run NET.yaml --robot examples/hardware/create2/robot.yaml --protocol create2 \
#       --port /dev/ttyUSB0
# Geometry from the OI specification: 72 mm wheels 235 mm apart, 508.8 encoder counts per wheel
# turn, at most 500 mm/s per wheel (13.88 rad/s on a 36 mm radius).
ib2c: 1
robot: create2
doc: iRobot Create 2 (Roomba 600 base), two bumper switches, four cliff sensors, wheel drops, encoders.
drive: {kind: differential, track_width: 0.235, wheel_radius: 0.036}
body: {shape: circle, radius: 0.171, mass: 3.6, height: 0.092}
limits: {max_speed: 0.5, max_omega: 4.25, max_wheel_rate: 13.88}
sensors:
  # The bumper's two switches; a hit straight ahead closes both. Held 0.5 s after release.
  bump_left:         {type: bumper, sector: [0.0, 1.5708], release_cycles: 25}
  bump_right:        {type: bumper, sector: [-1.5708, 0.0], release_cycles: 25}
  cliff_left:        {type: cliff, pose: [0.07, 0.14, 0.0]}
  cliff_front_left:  {type: cliff, pose: [0.155, 0.05, 0.0]}
  cliff_front_right: {type: cliff, pose: [0.155, -0.05, 0.0]}
  cliff_right:       {type: cliff, pose: [0.07, -0.14, 0.0]}
  wheel_drop:        {type: wheel_drop}
  wheels:            {type: encoders, ticks_per_revolution: 508.8}
# Safe mode: the robot itself stops on a cliff or a wheel drop; the host stops on them too.
create2: {mode: safe, packets: [100], stop_on: [cliff, wheel_drop], on_exit: passive}
