# A 5 m square room with one pillar in its middle and four goals on a square around it: a
# round tour an omnidirectional base drives on straight lines while it keeps facing the
# pillar (an inspection: a camera stays on the object while the base moves around it).
ib2c: 1
world: pillar_square
walls:
  - {from: [-2.5, -2.5], to: [2.5, -2.5]}
  - {from: [2.5, -2.5], to: [2.5, 2.5]}
  - {from: [2.5, 2.5], to: [-2.5, 2.5]}
  - {from: [-2.5, 2.5], to: [-2.5, -2.5]}
cylinders:
  - {center: [0.0, 0.0], radius: 0.3}
start: [-1.5, -1.5, 0.3]
goals: [[1.5, -1.5], [1.5, 1.5], [-1.5, 1.5], [-1.5, -1.5]]
goal_tolerance: 0.05
