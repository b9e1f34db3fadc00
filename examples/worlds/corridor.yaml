# A 2 m wide corridor closed by a wall 4 m ahead of the start; a target off to the left.
ib2c: 1
world: corridor
walls:
  - {from: [-0.5, -1.0], to: [4.5, -1.0]}
  - {from: [-0.5, 1.0], to: [4.5, 1.0]}
  - {from: [4.5, -1.0], to: [4.5, 1.0]}
  - {from: [-0.5, -1.0], to: [-0.5, 1.0]}
start: [0.0, 0.0, 0.0]
goals: [[3.5, 0.6]]
goal_tolerance: 0.25
