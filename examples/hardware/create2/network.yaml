# expect: clean
# Cruises until a bumper switch closes, then backs away turning from the touched side for as
# long as the switch reads 1 (it is held 0.5 s after release). Cliffs and wheel drops stop the
# run on the host and, in Safe mode, on the robot itself; the network never has to.
ib2c: 1
network: create2_bump_and_turn
doc: Drives an iRobot Create 2 until it bumps, then backs off turning away from the bump.
dt: 0.02
robot: robot.yaml

inputs:
  bump_left:  {unit: "1", range: [0, 1]}
  bump_right: {unit: "1", range: [0, 1]}

params:
  v_cruise: 0.2
  v_back: -0.1
  turn_rate: 1.2

behaviours:
  back_off:
    stimulation: 1
    inputs: {left: bump_left, right: bump_right}
    outputs:
      v: v_back
      # a left touch turns right (clockwise), a right one left; both: straight back
      omega: turn_rate * (right - left)
    rating: max(left, right)
    activity: iota * rating

  cruise:
    stimulation: 1
    inhibition: [back_off]
    outputs: {v: v_cruise, omega: 0}
    rating: 0
    activity: iota

  fuse:
    fusion: maximum
    channels: [back_off, cruise]
    fuse: [v, omega]
    stimulation: 1

outputs:
  v:     {from: fuse.v, unit: m/s}
  omega: {from: fuse.omega, unit: rad/s}
