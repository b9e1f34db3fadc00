# A 1.0 m deep corridor running 5 m to the left (+y) of a robot that starts facing its front
# wall: a base that can only drive forward and turn would have to turn by 90° first, which the
# corridor's depth does not allow for a 0.5 m long body. Closed at both ends.
ib2c: 1
world: side_corridor
walls:
  - {from: [0.55, -0.6], to: [0.55, 5.6]}
  - {from: [-0.55, -0.6], to: [-0.55, 5.6]}
  - {from: [-0.55, 5.6], to: [0.55, 5.6]}
  - {from: [-0.55, -0.6], to: [0.55, -0.6]}
start: [0.12, 0.0, 0.1]
