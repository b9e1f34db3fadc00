# A corridor 1.0 m deep between the wall a robot starts facing and the one behind it, running
# 6 m to its left (+y) and closed at both ends: a platform that works on the wall it faces (a
# shelf, a machine) slides along it without turning away.
ib2c: 1
world: side_corridor
walls:
  - {from: [0.55, -0.6], to: [0.55, 5.6]}
  - {from: [-0.55, -0.6], to: [-0.55, 5.6]}
  - {from: [-0.55, 5.6], to: [0.55, 5.6]}
  - {from: [-0.55, -0.6], to: [0.55, -0.6]}
start: [0.12, 0.0, 0.1]
