# expect: clean
# Its inputs and outputs are the firmware's names for examples/hardware/robot.yaml (readings
# `sonar`, `bumper`; commands `left`, `right` [rad/s]), so the C++ controller generated with
# `ib2c generate examples/hardware/network.yaml --lang cpp --serial -o DIR` drives the robot
# over the serial link with no Python on the robot's computer.
ib2c: 1
network: sonar_cruise
doc: Cruises ahead, slows down before what the sonar sees and stops there or at a bump.
dt: 0.02
robot: robot.yaml

inputs:
  sonar:  {unit: m, range: [0, 4]}
  bumper: {unit: "1", range: [0, 1]}

params:
  rate: 6.0

behaviours:
  stop:
    stimulation: 1
    inputs: {d: sonar, b: bumper}
    params: {d_stop: 0.3, d_slow: 1.0}
    outputs: {left: 0, right: 0}
    rating: max(ramp(d, d_slow, d_stop), b)
    activity: iota * rating

  cruise:
    stimulation: 1
    inhibition: [stop]
    outputs: {left: rate, right: rate}
    rating: 0
    activity: iota

  fuse:
    fusion: maximum
    channels: [stop, cruise]
    fuse: [left, right]
    stimulation: 1

outputs:
  left:  {from: fuse.left, unit: rad/s}
  right: {from: fuse.right, unit: rad/s}
