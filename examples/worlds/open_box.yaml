# A 6 m x 6 m box with one pillar; the goal lies behind the robot.
ib2c: 1
world: open_box
walls:
  - {from: [-3, -3], to: [3, -3]}
  - {from: [3, -3], to: [3, 3]}
  - {from: [3, 3], to: [-3, 3]}
  - {from: [-3, 3], to: [-3, -3]}
cylinders:
  - {center: [1.5, 1.5], radius: 0.3}
start: [0.0, 0.0, 0.0]
goals: [[-2.0, 1.0]]
