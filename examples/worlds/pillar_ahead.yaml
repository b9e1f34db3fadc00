# A 6 m x 4 m room with a pillar on the straight line from the start to the goal, a little to
# its left: the robot has to leave the line to reach the goal.
ib2c: 1
world: pillar_ahead
walls:
  - {from: [-3, -2], to: [3, -2]}
  - {from: [3, -2], to: [3, 2]}
  - {from: [3, 2], to: [-3, 2]}
  - {from: [-3, 2], to: [-3, -2]}
cylinders:
  - {center: [0.0, 0.1], radius: 0.35}
start: [-2.2, 0.0, 0.0]
goals: [[2.2, 0.0]]
goal_tolerance: 0.2
