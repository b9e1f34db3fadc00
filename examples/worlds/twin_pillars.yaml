# Two pillars side by side on the way to the goal, 0.30 m apart: too narrow a gap for the
# 0.36 m robot, and so symmetric about the start's line that avoiding either pulls it as much
# to one side as the other.
ib2c: 1
world: twin_pillars
walls:
  - {from: [-3.0, -2.5], to: [4.5, -2.5]}
  - {from: [4.5, -2.5], to: [4.5, 2.5]}
  - {from: [4.5, 2.5], to: [-3.0, 2.5]}
  - {from: [-3.0, 2.5], to: [-3.0, -2.5]}
cylinders:
  - {center: [0.8, 0.5], radius: 0.35}
  - {center: [0.8, -0.5], radius: 0.35}
start: [-2.0, 0.0, 0.0]
goals: [[3.2, 0.0]]
goal_tolerance: 0.25
